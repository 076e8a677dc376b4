"""Congruent local games (:mod:`hrspec.world.congruence`) and their shared solves.

Equal signatures must mean isomorphic local games: the maps of ``state_map`` are checked
here, independently of how the signature is computed, to be a bijection of the arenas'
vertices preserving owners, successor sets and (renamed) labels, carrying the exits of one
target onto the other's, and carrying the task and assumption formulas onto each other.
The controller must play exactly the same with and without sharing.
"""

from __future__ import annotations

import itertools
from collections import defaultdict

import pytest

from hrspec.controller.algorithm import Controller
from hrspec.controller.environments import make_environment
from hrspec.controller.run import verdict_line
from hrspec.world.problem import CongruentStrategy, WorldProblem
from hrspec.world.arenas import local_arena, local_assumptions
from hrspec.world.congruence import congruence, state_map
from hrspec.hierarchy.specs import context_atom
from hrspec.logic import ast as A
from hrspec.world import (
    Cell,
    Pose,
    contexts,
    holding_atom,
    load_reference_spec,
    load_spec,
    local_game,
    open_atom,
    post,
)
from hrspec.world.generate import BuildingParams, building_spec

BUILDINGS = [
    BuildingParams(3, 4, 2, 1, 0, "reach", "adjacent"),
    BuildingParams(4, 2, 3, 1, 1, "patrol", "serpentine"),
    BuildingParams(2, 4, 3, 1, 2, "patrol", "adjacent"),
    BuildingParams(3, 2, 2, 1, 0, "reach", "serpentine"),
    BuildingParams(3, 4, 3, 1, 5, "patrol", "serpentine"),
    BuildingParams(2, 4, 2, 2, 3, "reach", "adjacent"),
]


def _spec(p: BuildingParams | None):
    return load_reference_spec() if p is None else building_spec(p)


# ----------------------------------------------------------------- independent checks

def _rename(f: A.Formula, names: dict[str, str]) -> A.Formula:
    """``f`` with atoms renamed through ``names`` (others kept)."""
    if f.op is A.Op.ATOM:
        return A.atom(names.get(f.name, f.name))
    if not f.args:
        return f
    return A.make(f.op, tuple(_rename(k, names) for k in f.args), f.name)


def _successors(arena, v: int) -> list[int]:
    off = arena.succ_offsets
    return list(arena.succ_targets[off[v]:off[v + 1]])


def _held_sets(world, layer: int):
    """The held-item restrictions WorldProblem solves with: none, nothing held, each item."""
    out = [None, frozenset()]
    out += [frozenset({holding_atom(i)}) for i in sorted(world.items)]
    return out


def _exit_cells(world, layer, ctx, target):
    """The exits (cells at layer 0, rooms at layer 1) of ``ctx``'s game in ``target``."""
    g = local_game(world, layer, ctx)
    if layer == 0:
        return {c for c in g.exits.cells if world.room_of(c) == target}
    return {r for r in g.exits if world.floor_of_room(r) == target}


def check_isomorphic(spec, layer: int, a: tuple, b: tuple) -> int:
    """Check that ``state_map`` of the congruences of ``a = (ctx, target)`` and ``b`` is an
    isomorphism of the local games with their specs; returns the vertices compared."""
    w = spec.world
    (ca, ta), (cb, tb) = a, b
    A_, B_ = congruence(spec, layer, ca, ta), congruence(spec, layer, cb, tb)
    states, atoms = state_map(A_, B_)
    back_states, back_atoms = state_map(B_, A_)
    # the maps are mutually inverse bijections
    assert {v: k for k, v in states.items()} == back_states, (a, b)
    assert {v: k for k, v in atoms.items()} == back_atoms, (a, b)
    assert len(set(atoms.values())) == len(atoms)

    gA, gB = local_game(w, layer, ca), local_game(w, layer, cb)
    if layer == 0:
        inA, inB = set(gA.inside.cells), set(gB.inside.cells)
        exA, exB = set(gA.exits.cells), set(gB.exits.cells)
    else:
        inA, inB, exA, exB = set(gA.inside), set(gB.inside), set(gA.exits), set(gB.exits)
    assert {states[s] for s in inA} == inB, (a, b)
    assert {states[s] for s in exA} == exB, (a, b)

    def mx(x):
        return frozenset(atoms.get(t, t) for t in x)

    def my(y):
        return Pose(states[y.cell], y.held) if layer == 0 else states[y]

    assert mx(gA.env_atoms) == frozenset(gB.env_atoms), (a, b)

    # targets: None <-> None, stay <-> stay, exits of ta onto exits of tb
    if ta is None or tb is None:
        assert ta is None and tb is None, (a, b)
    elif ta == ca or tb == cb:
        assert ta == ca and tb == cb, (a, b)
    else:
        exits_a = _exit_cells(w, layer, ca, ta)
        assert exits_a and {states[s] for s in exits_a} == _exit_cells(w, layer, cb, tb), (a, b)
        assert atoms.get(context_atom(ta)) == context_atom(tb), (a, b)

    # task and assumptions carried onto the other's
    assert _rename(spec.task(ca), atoms) == spec.task(cb), (a, b)
    assert ({_rename(f, atoms) for f in local_assumptions(spec, layer, ca)}
            == set(local_assumptions(spec, layer, cb))), (a, b)

    compared = 0
    for held in _held_sets(w, layer):
        arA, idsA, _ = local_arena(w, layer, ca, held=held)
        arB, idsB, _ = local_arena(w, layer, cb, held=held)
        vmap = {}
        for (kind, x, y), v in idsA.items():
            key = (kind, mx(x), my(y))
            assert key in idsB, (a, b, held, key)
            vmap[v] = idsB[key]
        assert len(idsA) == len(idsB) == arA.num_vertices == arB.num_vertices, (a, b, held)
        assert sorted(vmap.values()) == list(range(arB.num_vertices)), (a, b, held)
        for v, u in vmap.items():
            assert arA.owner[v] == arB.owner[u], (a, b, held, arA.names[v])
            assert {vmap[s] for s in _successors(arA, v)} == set(_successors(arB, u)), (
                a, b, held, arA.names[v])
            assert mx(arA.labels[v]) == arB.labels[u], (a, b, held, arA.names[v])
        compared += len(vmap)
    return compared


def _groups(spec):
    out = defaultdict(list)
    w = spec.world
    for layer in (0, 1):
        for ctx in contexts(w, layer):
            for tgt in list(post(w, layer, ctx)) + [ctx, None]:
                out[congruence(spec, layer, ctx, tgt).signature].append((layer, ctx, tgt))
    return out


# ----------------------------------------------------------------- (a) equal signature => iso

def check_all_groups(spec) -> int:
    """Every pair of (layer, context, target) with equal signatures is isomorphic; returns
    the number of pairs checked."""
    pairs = 0
    for members in _groups(spec).values():
        for (la, ca, ta), (lb, cb, tb) in itertools.combinations(members, 2):
            assert la == lb
            check_isomorphic(spec, la, (ca, ta), (cb, tb))
            pairs += 1
    return pairs


@pytest.mark.parametrize("params", BUILDINGS + [None], ids=lambda p: "reference" if p is None
                         else p.name + f"_seed{p.seed}")
def test_equal_signatures_are_isomorphic_games(params):
    spec = _spec(params)
    pairs = check_all_groups(spec)
    # the top layer has no congruence
    assert congruence(spec, 2, spec.world.name, None) is None
    if params is not None:
        assert pairs >= 1, "no congruent pair: the test would be vacuous"


def test_congruent_groups_occur_at_both_layers():
    sizes = defaultdict(int)
    for p in BUILDINGS:
        for members in _groups(_spec(p)).values():
            if len(members) >= 2:
                sizes[members[0][0]] += 1
    assert sizes[0] >= 10 and sizes[1] >= 2, dict(sizes)


def test_self_congruence_is_identity():
    spec = _spec(BUILDINGS[0])
    for layer in (0, 1):
        for ctx in contexts(spec.world, layer):
            c = congruence(spec, layer, ctx, None)
            states, atoms = state_map(c, c)
            assert all(k == v for k, v in states.items())
            assert all(k == v for k, v in atoms.items())


def test_different_signatures_refuse_a_state_map():
    spec = _spec(BUILDINGS[0])
    a = congruence(spec, 0, "f1.r1", None)
    b = congruence(spec, 1, "f1", None)
    with pytest.raises(ValueError):
        state_map(a, b)


# ----------------------------------------------------------------- (b) hand-written specs

def _floor(name: str, rows: list[str], legend: list[str]) -> str:
    body = "\n".join(f"      {r}" for r in rows)
    leg = "\n".join(f"      {e}" for e in legend)
    return f'  floor {name} {{\n    map """\n{body}\n    """\n    legend {{\n{leg}\n    }}\n  }}\n'


F1 = _floor("f1", ["#######", "#@a#bb#", "#aa1b^#", "#######"],
            ["a = room r1", "b = room r2", "1 = door d1", "@ = start in r1", "^ = stair s in r2"])
F2_SAME = _floor("f2", ["#######", "#aa#bb#", "#aa2b^#", "#######"],
                 ["a = room r1", "b = room r2", "2 = door d2", "^ = stair s in r2"])
# the door between r1 and r2 one row higher
F2_MOVED = _floor("f2", ["#######", "#aa2bb#", "#aa#b^#", "#######"],
                  ["a = room r1", "b = room r2", "2 = door d2", "^ = stair s in r2"])
# an item in r1
F2_ITEM = _floor("f2", ["#######", "#a*#bb#", "#aa2b^#", "#######"],
                 ["a = room r1", "b = room r2", "2 = door d2", "^ = stair s in r2",
                  "* = item key in r1"])


# two doors between r1 and r2 (top and bottom row); on f2 their names sort the other way
# round (e1 is the bottom door), so "the i-th door by name" is not the same door
F1_TWO = _floor("f1", ["#######", "#@a1bb#", "#aa#bb#", "#aa2b^#", "#######"],
                ["a = room r1", "b = room r2", "1 = door d1", "2 = door d2", "@ = start in r1",
                 "^ = stair s in r2"])
F2_TWO_SWAPPED = _floor("f2", ["#######", "#aa2bb#", "#aa#bb#", "#aa1b^#", "#######"],
                        ["a = room r1", "b = room r2", "1 = door e1", "2 = door e2",
                         "^ = stair s in r2"])
F2_TWO_SAME = _floor("f2", ["#######", "#aa1bb#", "#aa#bb#", "#aa2b^#", "#######"],
                     ["a = room r1", "b = room r2", "1 = door e1", "2 = door e2",
                      "^ = stair s in r2"])

# r1 as on F1_TWO, but its two doors lead to two different rooms
F2_SPLIT = _floor("f2", ["#######", "#aa1bb#", "#aa####", "#aa2c^#", "#######"],
                  ["a = room r1", "b = room r2", "c = room r3", "1 = door e1", "2 = door e2",
                   "^ = stair s in r3"])
# as F2_SAME with the stair in r1 (the stair joins f1.r2 and f2.r1)
F2_STAIR_MOVED = _floor("f2", ["#######", "#^a#bb#", "#aa2bb#", "#######"],
                        ["a = room r1", "b = room r2", "2 = door d2", "^ = stair s in r1"])


def _two_floors(f2: str, *tasks: str, f1: str = F1) -> object:
    text = ("spec twins\n\nworld building {\n" + f1 + f2 + "}\n\n"
            "assume forall d in doors: G F open(d)\n" + "".join(f"task {t}\n" for t in tasks))
    return load_spec(text, "twins.hrs")


def _sig(spec, layer, ctx, target=None):
    return congruence(spec, layer, ctx, target).signature


def test_identical_floors_are_congruent():
    spec = _two_floors(F2_SAME)
    for layer, a, b in [
        (0, ("f1.r1", None), ("f2.r1", None)),
        (0, ("f1.r1", "f1.r2"), ("f2.r1", "f2.r2")),
        (0, ("f1.r1", "f1.r1"), ("f2.r1", "f2.r1")),
        (0, ("f1.r2", None), ("f2.r2", None)),
        (0, ("f1.r2", "f1.r1"), ("f2.r2", "f2.r1")),
        (0, ("f1.r2", "f2.r2"), ("f2.r2", "f1.r2")),   # up the stair vs down the stair
        (1, ("f1", None), ("f2", None)),
        (1, ("f1", "f2"), ("f2", "f1")),
    ]:
        assert _sig(spec, layer, *a) == _sig(spec, layer, *b), (a, b)
        assert check_isomorphic(spec, layer, a, b) > 0


def test_mirrored_floors_are_congruent():
    """A generated floor is entered at one end and left at the other, alternating: floor 3
    is floor 2 with its rows of rooms swapped (r1 <-> r8, doors with them). The floor game
    does not see cells, so the two are the same game up to renaming the rooms."""
    spec = building_spec(BuildingParams(4, 8, 2, 1, 0, "reach", "adjacent"))
    assert _sig(spec, 1, "f2", "f3") == _sig(spec, 1, "f3", "f4")
    assert check_isomorphic(spec, 1, ("f2", "f3"), ("f3", "f4")) > 0
    states, _ = state_map(congruence(spec, 1, "f2", "f3"), congruence(spec, 1, "f3", "f4"))
    assert states["f2.r1"] == "f3.r8" and states["f2.r8"] == "f3.r1"  # the rows swapped
    # up or down is not seen, only which end is left by: floor 2 down to 1 is floor 2 up
    # to 3 mirrored; floor 1 has one stair, so it is not floor 2
    assert _sig(spec, 1, "f2", "f3") == _sig(spec, 1, "f3", "f2") == _sig(spec, 1, "f2", "f1")
    assert _sig(spec, 1, "f1", "f2") != _sig(spec, 1, "f2", "f3")


def test_different_targets_or_shapes_are_not_congruent():
    spec = _two_floors(F2_SAME)
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f2.r1", "f2.r2")
    assert _sig(spec, 0, "f1.r1", "f1.r1") != _sig(spec, 0, "f2.r1", "f2.r2")
    assert _sig(spec, 0, "f1.r2", "f1.r1") != _sig(spec, 0, "f2.r2", "f1.r2")
    # r1 (door on its right, no stair) and r2 (door on its left, a stair) differ
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f1.r2", None)


def test_a_moved_door_breaks_the_room_congruence_only():
    spec = _two_floors(F2_MOVED)
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f2.r1", None)
    assert _sig(spec, 0, "f1.r2", None) != _sig(spec, 0, "f2.r2", None)
    # the floors' (room-level) games do not see where the door is on the wall
    assert _sig(spec, 1, "f1", None) == _sig(spec, 1, "f2", None)
    check_isomorphic(spec, 1, ("f1", None), ("f2", None))
    check_isomorphic(spec, 1, ("f1", "f2"), ("f2", "f1"))


def test_an_item_breaks_the_congruence():
    spec = _two_floors(F2_ITEM)
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f2.r1", None)
    assert _sig(spec, 1, "f1", None) != _sig(spec, 1, "f2", None)
    # the other room is unchanged
    assert _sig(spec, 0, "f1.r2", None) == _sig(spec, 0, "f2.r2", None)
    check_isomorphic(spec, 0, ("f1.r2", None), ("f2.r2", None))


def test_tasks_decide_congruence():
    one = _two_floors(F2_SAME, "f2.r1: F at(f2.r2)")
    assert _sig(one, 0, "f1.r1", None) != _sig(one, 0, "f2.r1", None)
    both = _two_floors(F2_SAME, "f1.r1: F at(f1.r2)", "f2.r1: F at(f2.r2)")
    assert _sig(both, 0, "f1.r1", None) == _sig(both, 0, "f2.r1", None)
    check_isomorphic(both, 0, ("f1.r1", None), ("f2.r1", None))
    # the same shape of task about a different place is a different task
    crossed = _two_floors(F2_SAME, "f1.r1: F at(f1.r2)", "f2.r1: G at(f2.r1)")
    assert _sig(crossed, 0, "f1.r1", None) != _sig(crossed, 0, "f2.r1", None)
    floors = _two_floors(F2_SAME, "f1: F at(f1.r2)")
    assert _sig(floors, 1, "f1", None) != _sig(floors, 1, "f2", None)
    floors2 = _two_floors(F2_SAME, "f1: F at(f1.r2)", "f2: F at(f2.r2)")
    assert _sig(floors2, 1, "f1", None) == _sig(floors2, 1, "f2", None)
    check_isomorphic(floors2, 1, ("f1", None), ("f2", None))
    floors3 = _two_floors(F2_SAME, "f1: F at(f1.r2)", "f2: F at(f2.r1)")
    assert _sig(floors3, 1, "f1", None) != _sig(floors3, 1, "f2", None)


def test_an_assumption_on_one_door_breaks_the_congruence():
    text = ("spec twins\n\nworld building {\n" + F1 + F2_SAME + "}\n\n"
            "assume G F open(d1)\nassume G F open(d2) & G F !open(d2)\n")
    spec = load_spec(text, "twins.hrs")
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f2.r1", None)
    assert _sig(spec, 1, "f1", None) != _sig(spec, 1, "f2", None)


def test_door_names_are_tied_to_door_positions():
    same = _two_floors(F2_TWO_SAME, f1=F1_TWO)
    assert _sig(same, 0, "f1.r1", None) == _sig(same, 0, "f2.r1", None)
    _, atoms = state_map(congruence(same, 0, "f1.r1", None), congruence(same, 0, "f2.r1", None))
    assert atoms[open_atom("d1")] == open_atom("e1") and atoms[open_atom("d2")] == open_atom("e2")
    # swapped names: whatever the signatures say, equal ones must come with the right maps
    swapped = _two_floors(F2_TWO_SWAPPED, f1=F1_TWO)
    s1, s2 = congruence(swapped, 0, "f1.r1", None), congruence(swapped, 0, "f2.r1", None)
    if s1.signature == s2.signature:
        _, atoms = state_map(s1, s2)
        assert atoms[open_atom("d1")] == open_atom("e2")
    assert check_all_groups(same) >= 4
    check_all_groups(swapped)


def test_exits_into_different_rooms_are_not_congruent():
    spec = _two_floors(F2_SPLIT, f1=F1_TWO)
    # same cells, same door cells, but the doors of f2.r1 lead to two rooms
    assert _sig(spec, 0, "f1.r1", None) != _sig(spec, 0, "f2.r1", None)
    assert _sig(spec, 1, "f1", None) != _sig(spec, 1, "f2", None)


@pytest.mark.parametrize("variant", ["same", "moved", "item", "two", "swapped", "split",
                                     "stair", "tasks", "assume"])
def test_hand_written_specs_equal_signatures_are_isomorphic(variant):
    spec = {
        "same": lambda: _two_floors(F2_SAME),
        "moved": lambda: _two_floors(F2_MOVED),
        "item": lambda: _two_floors(F2_ITEM, "f2.r1: F holding(key)"),
        "two": lambda: _two_floors(F2_TWO_SAME, f1=F1_TWO),
        "swapped": lambda: _two_floors(F2_TWO_SWAPPED, f1=F1_TWO),
        "split": lambda: _two_floors(F2_SPLIT, f1=F1_TWO),
        "stair": lambda: _two_floors(F2_STAIR_MOVED),
        "tasks": lambda: _two_floors(F2_SAME, "f1.r1: F at(f1.r2)", "f2.r1: F at(f2.r2)",
                                     "f1: F at(f1.r2)", "f2: F at(f2.r2)",
                                     "building: F (at(f2) & F at(f1))"),
        "assume": lambda: load_spec("spec twins\n\nworld building {\n" + F1 + F2_SAME
                                    + "}\n\nassume G F open(d1) & G F open(d2)\n"
                                    "assume G (open(d1) -> X !open(d1))\n", "twins.hrs"),
    }[variant]()
    check_all_groups(spec)


# ----------------------------------------------------------------- (c) the same play

def _drive(spec, seed: int, share: bool, env: str = "random", steps: int = 400):
    """``run_mission``'s loop with a WorldProblem of the given ``share``."""
    environment = make_environment(env, tuple(spec.world.doors), seed)
    problem = WorldProblem(spec, open_doors=environment.initial(), share=share)
    controller = Controller(problem)
    records = []
    for k in range(steps):
        if controller.finished:
            break
        records.append(controller.step(frozenset(open_atom(d) for d in environment.next(k))))
    return problem, controller, records


SHARING = [BuildingParams(4, 2, 3, 1, 1, "patrol", "serpentine"),
           BuildingParams(5, 8, 2, 1, 0, "reach", "adjacent"),  # mirrored floors shared
           BuildingParams(2, 4, 3, 1, 2, "patrol", "adjacent"),
           BuildingParams(3, 4, 3, 1, 5, "patrol", "serpentine")]


@pytest.mark.parametrize("params", SHARING, ids=lambda p: p.name)
@pytest.mark.parametrize("env", ["random", "admissible"])
def test_sharing_does_not_change_the_play(params, env):
    spec = building_spec(params)
    reused = 0
    for seed in (0, 1, 2, 3):
        p1, c1, r1 = _drive(spec, seed, True, env)
        p0, c0, r0 = _drive(spec, seed, False, env)
        assert p0.reused == 0
        reused += p1.reused
        # the same strategies were asked for; each was solved or read from a congruent one
        assert set(p1.cache) == set(p0.cache)
        assert p1.solves + p1.reused == len(p1.cache) and p0.solves == len(p0.cache)
        assert c1.play == c0.play, (seed, env)
        assert c1.finished == c0.finished and c1.stuck_at == c0.stuck_at
        assert verdict_line(c1) == verdict_line(c0)
        strip = [(r.k, r.x, r.y, r.layers) for r in r1]
        assert strip == [(r.k, r.x, r.y, r.layers) for r in r0], (seed, env)
        if p1.reused:
            assert p1.solves < p0.solves
            assert any(isinstance(s, CongruentStrategy) for s in p1.cache.values())
    assert reused > 0, "no solve was shared: the comparison would be vacuous"


@pytest.mark.parametrize("params", [BuildingParams(2, 4, 3, 2, 1, "patrol", "adjacent"),
                                    BuildingParams(3, 4, 2, 2, 0, "patrol", "adjacent"),
                                    BuildingParams(3, 4, 3, 2, 0, "patrol", "adjacent")],
                         ids=lambda p: p.name + f"_seed{p.seed}")
def test_sharing_does_not_change_the_play_two_doors_per_wall(params):
    spec = building_spec(params)
    p1, c1, _ = _drive(spec, 0, True, steps=300)
    _, c0, _ = _drive(spec, 0, False, steps=300)
    assert p1.reused > 0
    assert c1.play == c0.play


def test_congruent_strategy_ignores_atoms_outside_its_context():
    """A letter is read restricted to the context's env atoms before renaming. Found by the
    play comparison above (building_2_4_3_patrol_k2, seed 1, random env seed 0,
    step 23): f1.r4 with target f1.r3 is read from the solve of f2.r4 -> f2.r3; the robot
    came up the stair from f2.r4, so its local history starts with f2.r4's doors."""
    spec = building_spec(BuildingParams(2, 4, 3, 2, 1, "patrol", "adjacent"))
    w = spec.world
    assert local_game(w, 0, "f2.r4").env_atoms == ("open_d2_3", "open_d2_4", "open_d2_7",
                                                    "open_d2_8")
    y = Pose(Cell("f1", 7, 3), frozenset())     # the stair cell of f1.r4
    came_from = frozenset({"open_d2_3", "open_d2_4", "open_d2_7"})  # restricted to f2.r4
    x_new = frozenset({"open_d1_7"})

    def strategy(share: bool):
        problem = WorldProblem(spec, share=share)
        problem.strategy(0, "f2.r4", "f2.r3", (frozenset(), Pose(Cell("f2", 7, 3), frozenset())))
        return problem.strategy(0, "f1.r4", "f1.r3", (came_from, y))

    def answer(share: bool, first: frozenset):
        history = [(first, y), (frozenset(), y), (frozenset({"open_d1_4"}), y)]
        return strategy(share).move(history, x_new, -1)

    assert isinstance(strategy(True), CongruentStrategy)
    # the context's own strategy ignores atoms that are not its env atoms ...
    assert answer(False, came_from) == answer(False, frozenset())
    # ... and the shared one answers as it does
    assert answer(True, frozenset()) == answer(False, frozenset())
    assert answer(True, came_from) == answer(False, came_from)


def test_sharing_with_a_spiteful_environment():
    spec = building_spec(SHARING[0])
    _, c1, _ = _drive(spec, 0, True, "spiteful", steps=150)
    _, c0, _ = _drive(spec, 0, False, "spiteful", steps=150)
    assert c1.play == c0.play and verdict_line(c1) == verdict_line(c0)


# ----------------------------------------------------------------- (d) outside the context

def _some_congruent(layer: int):
    spec = building_spec(SHARING[0])
    problem, _, _ = _drive(spec, 0, True)
    for (l, _ctx, _tgt, _held), s in problem.cache.items():
        if l == layer and isinstance(s, CongruentStrategy):
            return spec, s
    pytest.fail(f"no congruent strategy at layer {layer}")


def test_congruent_strategy_outside_its_context_gives_no_move():
    spec, s = _some_congruent(0)
    w = spec.world
    room = s.context
    inside = sorted(w.rooms[room].cells)
    far = next(r for r in sorted(w.rooms) if r != room and r not in post(w, 0, room))
    outside = min(w.rooms[far].cells)
    doors = frozenset(open_atom(d) for d in w.room_doors(room))
    here = Pose(inside[0], frozenset())
    there = Pose(outside, frozenset())
    for history in ([(doors, there)], [(doors, here), (doors, there)],
                    [(doors, there), (doors, here)]):
        assert s.move(history, doors, -1) is None
        assert s.move(list(history), doors) is None
        assert s.won(history) is False
        assert s.alternatives(history, doors) == ()
    # a cell of another floor that is not even a cell of this world's room
    bogus = Pose(Cell("f9", 0, 0), frozenset())
    assert s.move([(doors, here), (doors, bogus)], doors, -1) is None
    # and afterwards the strategy answers inside as a fresh copy does, with a state of the
    # local game
    fresh = CongruentStrategy(s.base, s.layer, s.context, s.target, s.states, s.atoms,
                              s.env_atoms)
    answer = s.move([(doors, here)], doors, -1)
    assert answer == fresh.move([(doors, here)], doors, -1)
    cells = set(w.rooms[room].cells) | set(local_game(w, 0, room).exits.cells)
    assert answer is not None and answer.cell in cells


def test_congruent_floor_strategy_outside_its_context_gives_no_move():
    spec, s = _some_congruent(1)
    w = spec.world
    floor = s.context
    other = next(f for f in w.floor_names if f != floor and f not in post(w, 1, floor))
    room_here = min(w.floor(floor).rooms)
    room_far = min(w.floor(other).rooms)
    x = frozenset()
    for history in ([(x, room_far)], [(x, room_here), (x, room_far)]):
        assert s.move(history, x, -1) is None
        assert s.won(history) is False
        assert s.alternatives(history, x) == ()
