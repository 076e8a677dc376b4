"""Reduced local games (door states quotiented, one door chosen at a time) against the explicit
ones: the same realizability, winning starts, AA values, moves and options, on the reference
spec, random worlds and generated buildings with several doors per wall; door classes against
brute-force enumeration."""

from __future__ import annotations

import dataclasses
import itertools
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.world.problem import WorldProblem
from hrspec.errors import HrspecError
from hrspec.world.arenas import (Stay, assumed_doors, explicit_moves, local_arena,
                                 local_assumptions, marked_arena, reduced_arena)
from hrspec.world.envclasses import env_classes, signature
from hrspec.logic.ast import and_
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.world import contexts, load_reference_spec, load_spec, local_game, open_atom, post
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.model import closed_atom
from tests.worlds import random_world

SETTINGS = settings(max_examples=12, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def _kept(s, history, x):
    found = s._after_env(history, x, -1)
    if found is None:
        return None
    _, after = found
    return [y for y, q in s._successors(after) if s._keeps(after, q)]


def _same_step(se, sr, history, x, where, step=-1) -> object:
    """Both strategies answer the environment's ``x`` after ``history`` (at ``step``) alike;
    returns the explicit strategy's move."""
    a, b = se.move(history, x, step), sr.move(history, x, step)
    assert (a is None) == (b is None), (where, history, x, a, b)
    assert (se.cause, se.realizable) == (sr.cause, sr.realizable), (where, history, x)
    # the other answers from fresh copies (the strategies' memories replay stays by step)
    se, sr = (dataclasses.replace(s, _memory=None, _seen=(), _read=()) for s in (se, sr))
    assert se.options(history, x) == sr.options(history, x), (where, history, x)
    assert se.alternatives(history, x) == sr.alternatives(history, x), (where, history, x)
    kept = _kept(se, history, x)
    assert kept == _kept(sr, history, x), (where, history, x)
    if a != b and step <= 0:  # two AA-winning moves of equal value, each kept by both
        assert a in kept and b in kept, (where, history, x, a, b, kept)
    return a


def compare(spec, rng: random.Random, plays: int = 2, length: int = 4,
            games: str = "reduced") -> int:
    """Every local game of layers 0 and 1, every target: explicit and reduced (or
    ``games``) solutions agree; returns the number of compared answers."""
    w = spec.world
    explicit = WorldProblem(spec, games="explicit", share=False)
    reduced = WorldProblem(spec, games=games, share=False)
    n = 0
    for layer in (0, 1):
        for ctx in contexts(w, layer):
            g = local_game(w, layer, ctx)
            for target in [None, ctx, *post(w, layer, ctx)]:
                where = (layer, ctx, target)
                se, sr = explicit._solve(layer, ctx, target), reduced._solve(layer, ctx, target)
                assert se.realizable == sr.realizable, where
                ste, strr = se.solution.strategy, sr.solution.strategy
                starts = [(x, y) for (kind, x, y) in se.ids
                          if kind == "env" and not isinstance(y, Stay) and not g.is_exit(y)]
                for x, y in starts:
                    pe = ste.game.initial[se.ids[("env", x, y)]]
                    vr = sr.vertices.start(x, y)
                    assert vr is not None, (where, x, y)
                    pr = strr.game.initial[vr]
                    assert (ste._at(pe, 0) in se.solution.env_region) == \
                        (strr._at(pr, 0) in sr.solution.env_region), (where, x, y)
                    assert ste.sys_value[pe] == strr.sys_value[pr], (where, x, y)
                for _ in range(plays):
                    x, y = rng.choice(starts)
                    history = [(x, y)]
                    for step in range(length):
                        x2 = rng.choice(list(g.env_moves(x, y)))
                        a = _same_step(se, sr, history, x2, where, step)
                        n += 1
                        if a is None or g.is_exit(a):
                            break
                        if layer == 0 or a != y:  # above layer 0 a stay adds no letter
                            history = history + [(x2, a)]
                        x, y = x2, a
    return n


@pytest.mark.parametrize("games, seed", [("reduced", 0), ("marked", 1)])
def test_the_reference_spec_solves_alike_and_explicit(games, seed):
    assert compare(load_reference_spec(), random.Random(seed), plays=4, games=games) > 100


@pytest.mark.slow
@pytest.mark.parametrize("games", ["reduced", "marked"])
@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_random_worlds_solve_alike_and_explicit(games, seed):
    spec = load_spec(random_world(random.Random(seed)).text, "<random world>")
    compare(spec, random.Random(seed), games=games)


@pytest.mark.slow
@pytest.mark.parametrize("games", ["reduced", "marked"])
@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([(1, 2, 2, 2), (1, 2, 3, 3), (1, 3, 3, 2), (2, 2, 3, 2), (1, 4, 3, 2),
                        (2, 2, 2, 2)]),
       st.sampled_from(["reach", "patrol"]), st.integers(0, 3))
def test_buildings_with_several_doors_per_wall_solve_alike(games, size, mission, seed):
    f, r, c, k = size
    spec = building_spec(BuildingParams(f, r, c, doors_per_wall=k, seed=seed, mission=mission))
    compare(spec, random.Random(seed), plays=1, games=games)


def test_a_marked_path_is_one_door_state_and_passes_the_marks_of_its_open_doors():
    """Every path of a marked arena's environment move chooses every door of the move; it
    passes the mark of conjunct i iff the door state leaves door i open (at a floor: not
    closed), and ends at the system vertex of the letter's signature."""
    spec = building_spec(BuildingParams(1, 4, 3, doors_per_wall=2))
    w = spec.world
    rng = random.Random(3)
    checked = 0
    for layer in (0, 1):
        ctx = contexts(w, layer)[0]
        doors = assumed_doors(w, layer, local_assumptions(spec, layer, ctx))
        arena, vertices, g = marked_arena(w, layer, ctx, doors, frozenset(), stays=True)
        assert len(vertices.marks) == arena.num_vertices and vertices.k == len(doors)
        for (kind, (_, bits, _), y), v in sorted(vertices.ids.items(), key=lambda kv: kv[1]):
            base = y.state if isinstance(y, Stay) else y
            if kind != "env" or g.is_exit(base):
                continue
            room = ctx if layer == 0 else str(base)
            here = sorted(w.room_doors(room))
            for _ in range(3):
                opened = {d for d in here if rng.random() < 0.5}
                x = frozenset(open_atom(d) for d in opened)
                if layer == 1:
                    x |= {closed_atom(d) for d in here if d not in opened}
                path = vertices.after_env(v, x | (bits & frozenset(g.env_atoms)
                                                  - {open_atom(d) for d in w.doors}
                                                  - {closed_atom(d) for d in w.doors}))
                assert path is not None and arena.owner[path[-1]] == 0
                met = set().union(*(vertices.marks[u] for u in path))
                want = {i for i, d in enumerate(doors)
                        if d in opened or (layer == 1 and d not in here)}
                assert met == want, (layer, room, sorted(opened))
                assert all(arena.owner[u] == 1 for u in path[:-1])
                checked += 1
    assert checked > 20


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_a_marked_arena_says_alone_only_where_the_environment_wins_everywhere(seed):
    from hrspec.solver.aa_genbuchi import genbuchi_region

    rng = random.Random(seed)
    spec = load_spec(random_world(rng).text, "<random world>")
    w = spec.world
    for layer in (0, 1):
        for ctx in contexts(w, layer):
            doors = assumed_doors(w, layer, local_assumptions(spec, layer, ctx))
            if doors is None:
                continue
            arena, vertices, g = marked_arena(w, layer, ctx, doors, frozenset(), stays=True)
            n = arena.num_vertices
            at_exit = [v in vertices.states and g.is_exit(_base(vertices.states[v][2]))
                       for v in range(n)]
            sets = [bytes(1 if d in vertices.marks[v] else 0 for v in range(n))
                    for d in range(vertices.k)]
            if vertices.alone:  # exits (and the sinks after them) count as won
                region = genbuchi_region(arena, sets, 1, bytes(at_exit))
                assert all(region[v] for v in range(n) if not at_exit[v]), (layer, ctx)


def _base(y):
    return y.state if isinstance(y, Stay) else y


def test_a_room_with_many_doors_keeps_no_automaton_state_marked():
    spec = building_spec(BuildingParams(1, 4, 5, doors_per_wall=4))
    w = spec.world
    room = max(contexts(w, 0), key=lambda r: len(w.room_doors(r)))
    doors = assumed_doors(w, 0, local_assumptions(spec, 0, room))
    assert len(doors) == 8
    arena, vertices, g = marked_arena(w, 0, room, doors, frozenset(), stays=True)
    dba = ltl_to_dba(and_(*local_assumptions(spec, 0, room)))
    reduced, _, _ = reduced_arena(w, 0, room, dba, frozenset(), stays=True)
    # a door chain (two vertices per door) per signature, no copy per DBA state
    assert arena.num_vertices < 30 * len(g.inside)
    assert 3 * arena.num_vertices < reduced.num_vertices


def test_an_unrealizable_marked_game_is_solved_again_reduced_for_its_reason():
    for seed in range(60):
        spec = load_spec(random_world(random.Random(seed)).text, "<random world>")
        marked = WorldProblem(spec, games="marked", share=False)
        reduced = WorldProblem(spec, games="reduced", share=False)
        for layer in (0, 1):
            for ctx in contexts(spec.world, layer):
                before = marked.solves
                s = marked._solve(layer, ctx, None)
                assert marked.solves == before + 1  # a solve again is no second solve
                if not s.realizable:
                    assert (layer, ctx) in marked._unmarked
                    r = reduced._solve(layer, ctx, None)
                    assert s.reason == r.reason and s.reason
                    return
    pytest.fail("no unrealizable local game in 60 random worlds")


def test_only_g_f_door_conjuncts_are_marked():
    from hrspec.grammar.formula import parse_formula

    def parse_ltl(text):
        return parse_formula(text, logic="ltl")

    spec = load_reference_spec()
    w = spec.world
    d = sorted(w.doors)[0]
    assert assumed_doors(w, 0, (parse_ltl(f"G F open_{d}"),)) == (d,)
    assert assumed_doors(w, 1, (parse_ltl(f"G F !closed_{d}"),)) == (d,)
    for text in (f"G F !closed_{d}", f"F G open_{d}", f"G (open_{d} -> F open_{d})",
                 "G F open_nodoor"):
        assert assumed_doors(w, 0, (parse_ltl(text),)) is None, text
    assert assumed_doors(w, 1, (parse_ltl(f"G F open_{d}"),)) is None
    assert assumed_doors(w, 0, ()) is None


def _brute_classes(dba, state, doors, rest, groups, observed, require):
    """``{(target, signature): [door sets]}`` by enumerating every door state."""
    out: dict = {}
    for n in range(len(doors) + 1):
        for opened in itertools.combinations(sorted(doors), n):
            opened = frozenset(opened)
            if require is not None and not opened & set(require):
                continue
            x = frozenset(open_atom(d) for d in opened)
            if observed:
                x |= {closed_atom(d) for d in doors if d not in opened}
            key = (dba.step(state, x | rest), signature(groups, opened))
            out.setdefault(key, []).append(opened)
    return out


def _order(opened: frozenset, doors, observed: bool) -> tuple:
    """The members' order: doors sorted, each door's variable (``open_d``, or ``closed_d``
    when observed) false before true."""
    return tuple((d in opened) != observed for d in sorted(doors))


@SETTINGS
@given(st.integers(0, 2**32 - 1))
def test_door_classes_are_those_of_brute_force_enumeration(seed):
    rng = random.Random(seed)
    spec = load_spec(random_world(rng).text, "<random world>")
    w = spec.world
    layer = rng.choice((0, 1))
    ctx = rng.choice(contexts(w, layer))
    conjuncts = local_assumptions(spec, layer, ctx)
    if not conjuncts:
        return
    dba = ltl_to_dba(and_(*conjuncts))
    rooms = [ctx] if layer == 0 else list(w.floor(ctx).rooms)
    doors = tuple(sorted(w.room_doors(rng.choice(rooms))))
    if not doors:
        return
    groups = tuple((d,) for d in doors if rng.random() < 0.4)
    if len(doors) > 1 and rng.random() < 0.5:
        groups += (doors[:2],)
    require = doors[:1] if rng.random() < 0.3 else None
    held = [a for a in local_game(w, layer, ctx).env_atoms if a.startswith("holding_")]
    rest = frozenset(a for a in held if rng.random() < 0.5)
    state = rng.randrange(dba.num_states)
    got = env_classes(dba, state, doors, rest, groups, observed=layer == 1, require=require)
    want = _brute_classes(dba, state, doors, rest, groups, layer == 1, require)
    assert {(t, sig) for t, sig, _ in got} == set(want)
    for t, sig, members in got:
        everyone = sorted(want[(t, sig)], key=lambda m: _order(m, doors, layer == 1))
        assert list(members) == everyone[:2]


def test_a_room_with_many_doors_is_small_reduced():
    spec = building_spec(BuildingParams(1, 4, 5, doors_per_wall=4))
    w = spec.world
    room = max(contexts(w, 0), key=lambda r: len(w.room_doors(r)))
    assert len(w.room_doors(room)) == 8
    conjuncts = local_assumptions(spec, 0, room)
    dba = ltl_to_dba(and_(*conjuncts))
    arena, vertices, g = reduced_arena(w, 0, room, dba, frozenset(), stays=True)
    assert explicit_moves(w, 0, room) == len(g.inside) << 16
    # two env states at most per DBA state and signature, a door diagram per DBA state
    assert arena.num_vertices < 40 * len(g.inside) * dba.num_states
    with pytest.raises(HrspecError):
        local_arena(w, 0, room, max_env_moves=explicit_moves(w, 0, room) // 2)


def test_games_must_be_a_known_kind():
    with pytest.raises(HrspecError, match="games must be one of"):
        WorldProblem(load_reference_spec(), games="symbolic")


def test_a_signature_over_too_many_door_groups_fails_with_a_message():
    from hrspec.errors import LimitExceededError
    from hrspec.world.envclasses import MAX_GROUPS, DoorClasses

    groups = tuple((f"g{i}",) for i in range(MAX_GROUPS + 1))
    with pytest.raises(LimitExceededError, match="groups of doors"):
        DoorClasses(None).cells(groups)
    assert len(DoorClasses(None).cells(groups[:3])) == 8


def test_dba_states_that_share_a_door_diagram_keep_their_own_targets():
    """A floor's door diagrams are built once per guard shape over the targets' ranks; every
    path still ends at the class of the DBA state the explicit letter leads to."""
    from hrspec.world.arenas import _REDUCED

    spec = building_spec(BuildingParams(1, 4, 3, doors_per_wall=2))
    w = spec.world
    ctx = next(iter(contexts(w, 1)))
    dba = ltl_to_dba(and_(*local_assumptions(spec, 1, ctx)))
    b = _REDUCED[1](w, ctx, dba, frozenset(), None)
    b.build(True, 10**6)
    roots = [k for k in b.memo if k[0] == "root"]
    ranked = [k for k in b.memo if k[0] == "ranked"]
    assert len(ranked) < len(roots)  # several DBA states share one diagram
    assert len({k[1] for k in roots}) == dba.num_states
    vertices = b.vertices()
    rng = random.Random(0)
    checked = 0
    for (kind, (p, bits, _), y), v in sorted(vertices.ids.items(), key=lambda kv: kv[1]):
        room = str(y.state if isinstance(y, Stay) else y)
        if kind != "env" or g_exit(b, y):
            continue
        doors = sorted(w.room_doors(room))
        for _ in range(4):
            opened = {d for d in doors if rng.random() < 0.5}
            x = frozenset(open_atom(d) if d in opened else closed_atom(d) for d in doors)
            path = vertices.after_env(v, x | (bits & b.hold))
            assert path is not None
            t = vertices.states[path[-1]][1][0]
            assert t == dba.step(p, x | (bits & b.hold)), (p, sorted(opened))
            checked += 1
    assert checked > 0


def g_exit(b, y) -> bool:
    """Whether ``y`` is an exit of the local game ``b`` reduces."""
    return b.g.is_exit(y.state if isinstance(y, Stay) else y)
