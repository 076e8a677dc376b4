"""``LoadedSpec.semantics``, :func:`entry_states` and :func:`prefix_warnings`.

Oracles: entry states are recomputed from layer-0 plays (the first state of each
local play along every play with the doors open); the warning is recomputed from letters
written out by hand for the world below and decided by the reference LTLf semantics of
``tests/oracles/semantics.py``.
"""

from __future__ import annotations

import dataclasses
from collections import deque

import pytest
from hypothesis import given, settings

from hrspec.logic import ast as A
from hrspec.world import (LoadedSpec, ResolvedTask, entry_states, initial_state, load_spec,
                          open_atom, pose_moves, prefix_warnings, reference_spec_text)
from hrspec.world.build import load_spec_file
from hrspec.world.generate import BuildingParams, generate_building
from hrspec.world import contexts, local_game
from hrspec.world.model import Cell, Pose
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

# Floor f1: alpha (start at 6:9), door d1, beta with the stair to f2, door d2, ward.
# Floor f2: the stair lands in cellar.
#  columns of row 6:  # a @ 1 b ^ 2 w w #   (map col 0 = file col 7)
SPEC_LINES = [
    "spec ward",                 # 1
    "world w {",                 # 2
    "  floor f1 {",              # 3
    '    map """',               # 4
    "      ##########",          # 5
    "      #a@1b^2ww#",          # 6
    "      ##########",          # 7
    '    """',                   # 8
    "    legend {",              # 9
    "      a = room alpha",      # 10
    "      b = room beta",       # 11
    "      w = room ward",       # 12
    "      1 = door d1",         # 13
    "      2 = door d2",         # 14
    "      ^ = stair st in beta",  # 15
    "      @ = start in alpha",  # 16
    "    }",                     # 17
    "  }",                       # 18
    "  floor f2 {",              # 19
    '    map """',               # 20
    "      #####",               # 21
    "      #^cc#",               # 22
    "      #####",               # 23
    '    """',                   # 24
    "    legend {",              # 25
    "      c = room cellar",     # 26
    "      ^ = stair st in cellar",  # 27
    "    }",                     # 28
    "  }",                       # 29
    "}",                         # 30
    "assume forall d in doors: G F open(d)",  # 31
]


def spec_text(*tasks: str) -> str:
    return "\n".join(SPEC_LINES + list(tasks)) + "\n"


def load(*tasks: str) -> LoadedSpec:
    return load_spec(spec_text(*tasks), "ward.hrs")


# --------------------------------------------------------------------------- LoadedSpec


def test_default_and_line():
    assert load().semantics == "whole"
    assert load("semantics prefix").semantics == "prefix"
    assert load("semantics whole").semantics == "whole"


def test_with_semantics():
    s = load("task f1: G !at(ward)")
    assert s.with_semantics(None) is s
    assert s.with_semantics("whole") is s
    p = s.with_semantics("prefix")
    assert p.semantics == "prefix" and s.semantics == "whole"
    assert (p.world, p.tasks, p.assumptions, p.warnings) == (s.world, s.tasks, s.assumptions,
                                                            s.warnings)
    assert p.with_semantics("whole").semantics == "whole"
    with pytest.raises(ValueError, match="whole, prefix"):
        s.with_semantics("paper")


def test_constructor_checks_semantics():
    s = load()
    with pytest.raises(ValueError, match="not 'both'"):
        dataclasses.replace(s, semantics="both")


def test_summary_says_prefix_only():
    s = load()
    assert not s.summary().endswith("semantics whole")
    assert "semantics" not in s.summary()
    assert s.with_semantics("prefix").summary() == s.summary() + ", semantics prefix"


def test_load_spec_does_not_warn_about_prefix():
    """The prefix warnings are asked for separately (hrspec check does so under prefix)."""
    s = load("semantics prefix", "task f1: G !at(ward)")
    assert not [w for w in s.warnings if "semantics prefix" in w.message]
    assert len(prefix_warnings(s)) == 1


# --------------------------------------------------------------------------- entry states


def _entries_from_plays(world):
    """Per (layer, context), the first states of local plays along every layer-0 play with all
    doors open and nothing picked up (held items drop out: poses hold nothing)."""
    x = frozenset(open_atom(d) for d in world.doors)
    start = initial_state(world)
    room = world.room_of
    out: dict[tuple[int, str], set] = {}
    out.setdefault((0, room(start.cell)), set()).add(start)
    out.setdefault((1, start.cell.floor), set()).add(room(start.cell))
    out.setdefault((2, world.name), set()).add(start.cell.floor)
    seen = {start}
    queue = deque([start])
    while queue:
        y = queue.popleft()
        for y2 in pose_moves(world, x, y):
            if y2.held:
                continue
            if room(y2.cell) != room(y.cell):
                out.setdefault((0, room(y2.cell)), set()).add(y2)
            if y2.cell.floor != y.cell.floor:
                out.setdefault((1, y2.cell.floor), set()).add(room(y2.cell))
            if y2 not in seen:
                seen.add(y2)
                queue.append(y2)
    return out


def test_entry_states_by_hand():
    w = load().world
    assert entry_states(w, 0, "f1.alpha") == (Pose(Cell("f1", 1, 2), frozenset()),)
    assert set(entry_states(w, 0, "f1.beta")) == {Pose(Cell("f1", 1, 4), frozenset()),
                                                  Pose(Cell("f1", 1, 5), frozenset())}
    assert entry_states(w, 0, "f1.ward") == (Pose(Cell("f1", 1, 7), frozenset()),)
    assert entry_states(w, 0, "f2.cellar") == (Pose(Cell("f2", 1, 1), frozenset()),)
    assert entry_states(w, 1, "f1") == ("f1.alpha", "f1.beta")
    assert entry_states(w, 1, "f2") == ("f2.cellar",)
    assert entry_states(w, 2, "w") == ("f1",)
    with pytest.raises(ValueError):
        entry_states(w, 1, "f1.alpha")


@pytest.mark.parametrize("params", [
    BuildingParams(2, 3, 2, 1), BuildingParams(3, 4, 2, 2), BuildingParams(2, 5, 3, 1),
    BuildingParams(1, 4, 3, 1, mission="patrol"), BuildingParams(2, 6, 2, 1, doors="serpentine")])
def test_entry_states_are_the_first_states_of_local_plays(params, tmp_path):
    path = tmp_path / "g.hrs"
    path.write_text(generate_building(params), encoding="utf-8")
    world = load_spec_file(path).world
    oracle = _entries_from_plays(world)
    for layer in (0, 1, 2):
        for ctx in contexts(world, layer):
            got = set(entry_states(world, layer, ctx))
            assert got == oracle.get((layer, ctx), set()), (layer, ctx)


def test_entry_states_of_the_reference_building():
    world = load_spec(reference_spec_text(), "rb.hrs").world
    oracle = _entries_from_plays(world)
    for layer in (0, 1, 2):
        for ctx in contexts(world, layer):
            assert set(entry_states(world, layer, ctx)) == oracle[(layer, ctx)]


# --------------------------------------------------------------------------- prefix warnings

TASK_LINE = len(SPEC_LINES) + 1


def warned(task: str) -> bool:
    s = load(task)
    ws = prefix_warnings(s)
    assert len(ws) <= 1
    return bool(ws)


@pytest.mark.parametrize("task, expected", [
    ("task f1: G !at(ward)", True),             # entered in alpha: one letter is outside the ward
    ("task f1: G !at(beta)", True),             # alpha again
    ("task f1: G (at(beta) -> open(d2))", True),
    ("task f1: F at(beta)", False),             # met at beta's first letter, and for good
    ("task f1: F at(ward)", False),             # no first letter is in the ward
    ("task f1: at(alpha) | at(beta)", False),   # only the first letter matters
    ("task f1: F at(beta) & G !at(ward)", True),   # met entering by the stair into beta
    ("task f1: F at(ward) & G !at(alpha)", False),  # no first letter is in the ward
    ("task beta: G !open(d2)", True),           # doors closed at the first letter
    ("task beta: F open(d2)", False),
    ("task beta: true", False),
    ("task f1: G !at(ward) | !at(ward)", False),  # met by every first letter, and by every play
    ("task w: G at(f1)", True),                 # the building starts on f1
    ("task w: F (at(f2) & F at(f1))", False),
])
def test_warning_by_hand(task, expected):
    assert warned(task) == expected


def test_warning_text_and_position():
    s = load("task beta: F open(d2)", "   task  f1 :  G !at(ward) // keep out", "task w: G at(f1)")
    ws = prefix_warnings(s)
    assert [(w.line, w.column) for w in ws] == [(TASK_LINE + 1, 4), (TASK_LINE + 2, 1)]
    first = ws[0].format()
    assert first.startswith(f"ward.hrs:{TASK_LINE + 1}:4: warning: under `semantics prefix`")
    assert "task f1 (`G !at(ward)`)" in first
    assert "floor f1 starting in f1.alpha" in first
    assert "write `semantics whole`" in first
    assert "task w (`G at(f1)`)" in ws[1].message and "starting on floor f1" in ws[1].message


def test_warning_for_a_room_entered_in_a_state_that_meets_it():
    """f1's local plays start in alpha and in beta (from the stair): G !at(alpha) is met by a
    play entering at beta."""
    ws = prefix_warnings(load("task f1: G !at(alpha)"))
    assert len(ws) == 1 and "starting in f1.beta" in ws[0].message


# Letters by hand: floor f1 at layer 1 starts in alpha or beta; its own states are alpha, beta,
# ward; the env part is every door open or every door closed.
_OPEN = frozenset({"open_d1", "open_d2"})
_CLOSED = frozenset({"closed_d1", "closed_d2"})
_FIRST = [frozenset({"at_f1", f"at_f1_{r}"}) | x for r in ("alpha", "beta") for x in (_OPEN, _CLOSED)]
_INSIDE = [frozenset({"at_f1", f"at_f1_{r}"}) | x for r in ("alpha", "beta", "ward")
           for x in (_OPEN, _CLOSED)]
_ATOMS = ("at_f1_alpha", "at_f1_beta", "at_f1_ward", "open_d1", "closed_d2")


def test_letters_by_hand_are_the_local_game_s():
    g = local_game(load().world, 1, "f1")
    assert set(g.inside) == {"f1.alpha", "f1.beta", "f1.ward"}
    assert set(g.env_atoms) == _OPEN | _CLOSED


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(formulas(_ATOMS, max_depth=3))
def test_warning_against_the_reference_semantics(f):
    base = load("semantics prefix")
    task = ResolvedTask("f1", 1, f, "T", TASK_LINE, 1)
    s = dataclasses.replace(base, tasks=(task,))
    met_early = [l for l in _FIRST if ltlf_holds(f, [l])]
    expected = bool(A.atoms_of(f)) and any(not ltlf_holds(f, [l, l2])
                                           for l in met_early for l2 in _INSIDE)
    got = prefix_warnings(s)
    assert bool(got) == expected
    if expected:
        # the warned-about play: accepted by the prefix reading, rejected by the whole one
        assert any(ltlf_holds(f, [l]) and not ltlf_holds(f, [l, l2])
                   for l in _FIRST for l2 in _INSIDE)
