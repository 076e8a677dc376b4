"""Infinite-word (Büchi / generalised Büchi) system tasks: checks (a), (b), (d) of
docs/design.md ("Solver checks") on random small games, and the fast paths against their references.

Tasks are DBAs: patrols ``G F a & G F b`` (a generalised Büchi condition degeneralised by
the automaton's own round-robin state, hand-built and translated by ``ltl2dba``),
``G F g``, ``G (a -> F b)``, ``G !b & G F g`` and random DBAs.  The strategies are judged
by the independent checker of :mod:`tests.solver.checker`.
"""

from __future__ import annotations

import itertools
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.games.arena import Arena
from hrspec.games.product import build_product_game
from hrspec.solver import assume_admissible as aa
from hrspec.solver.assume_admissible import Memory, solve_assume_admissible
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.reference_product import build_product_game_reference
from tests.solver.strategies import PATROL, TRANSLATED, arenas, assumptions, buchi_tasks, door_rings, game_fields, random_arena, Table

SETTINGS = settings(max_examples=300, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])










def _solve(arena, task, dbas, concept, exits, blocking=False, read="all"):
    return solve_assume_admissible(arena, task, dbas, concept=concept, initial=0, exits=exits, read=read,
                 blocking=blocking)


def _checker_game(arena, task, dbas, exits):
    dbl = list(dbas or [])
    cp = CK.build(arena, task, dbl, [CK.start_node(arena, task, dbl, 0)], exits)
    return dbl, cp, CK.compute_values(cp, bool(dbl), buchi_task=True)


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks(), assumptions())
def test_d_aa_strategies_for_buchi_tasks_pass_the_independent_checker(game, task, dbas):
    arena, exits = game
    sol = _solve(arena, task, dbas, "aa", exits)
    assert sol.game.infinite
    if sol.realizable:
        rep = CK.check_aa(arena, task, dbas, sol.strategy, [0], exits)
        assert rep.ok, rep.reason
    # In copy 1 only Φ_1^adm is left: the system always has an admissible strategy.
    assert all(Memory(p, 1) not in sol.env_region for p in range(sol.game.num_vertices))


@SETTINGS
@given(door_rings(), st.sampled_from([AU.dba_gf2("a", "b"), AU.dba_response("a", "b"),
                                      AU.dba_safe_gf("b", "g"), TRANSLATED[PATROL]]),
       st.sampled_from([None, [AU.dba_gf("e")], [AU.dba_gf2()], [TRANSLATED["G F g"]]]))
def test_d_on_door_rings(game, task, dbas):
    arena, exits = game
    sol = _solve(arena, task, dbas, "aa", exits)
    if sol.realizable:
        rep = CK.check_aa(arena, task, dbas, sol.strategy, [0], exits)
        assert rep.ok, rep.reason
    win = _solve(arena, task, dbas, "winning", exits)
    assert not win.realizable or sol.realizable
    if dbas is None:
        assert sol.realizable == win.realizable


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks(), assumptions())
def test_buchi_values_agree_with_the_checker(game, task, dbas):
    arena, exits = game
    sol = _solve(arena, task, dbas, "aa", exits)
    _, _, val = _checker_game(arena, task, dbas, exits)
    g = sol.game
    for p in range(g.num_vertices):
        if g.tail[p]:
            continue
        node = (g.base[p], g.task_state[p], tuple(s[p] for s in g.assumption_states))
        assert sol.sys_adm.value[p] == val.v1[node], (node, "system value")
        assert sol.env_adm.value[p] == val.v2[node], (node, "environment value")


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks(), assumptions())
def test_concepts_for_buchi_tasks_are_ordered_and_their_strategies_win(game, task, dbas):
    arena, exits = game
    res = {c: _solve(arena, task, dbas, c, exits) for c in ("aa", "winning", "cooperative", "naive")}
    aa_, win, coop, naive = res["aa"], res["winning"], res["cooperative"], res["naive"]
    assert not win.realizable or aa_.realizable
    assert not aa_.realizable or coop.realizable
    assert not win.realizable or naive.realizable
    if win.realizable:
        rep = CK.check_implication(arena, task, dbas, win.strategy, [0], exits, use_assumption=False)
        assert rep.ok, rep.reason
    if naive.realizable:
        rep = CK.check_implication(arena, task, dbas, naive.strategy, [0], exits)
        assert rep.ok, rep.reason
    if coop.realizable:
        rep = CK.check_cooperative(arena, task, dbas, coop.strategy, [0], exits)
        assert rep.ok, rep.reason
    else:
        _, _, val = _checker_game(arena, task, dbas, exits)
        assert val.v1[CK.start_node(arena, task, list(dbas or []), 0)] == -1
    for s in res.values():
        assert s.realizable == (not s.reason)
        g = s.game
        assert not any(g.done[p] and not (g.tail[p] or g.base[p] in exits) for p in range(g.num_vertices))


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks())
def test_a_without_assumption_aa_is_winning_for_buchi_tasks(game, task):
    arena, exits = game
    win = _solve(arena, task, None, "winning", exits)
    for dbas in (None, [AU.dba_true()]):
        assert _solve(arena, task, dbas, "aa", exits).realizable == win.realizable


@pytest.mark.slow
@SETTINGS
@given(arenas(), buchi_tasks(), assumptions())
def test_sol_blocks_only_where_the_task_cannot_hold_any_more(game, task, dbas):
    """With a Büchi task the blocking strategy never stops because of "done" (before an
    exit) and never enters a state from which no play satisfies the task."""
    arena, exits = game
    raw = _solve(arena, task, dbas, "aa", exits)
    sol = _solve(arena, task, dbas, "aa", exits, blocking=True)
    dbl, cp, val = _checker_game(arena, task, dbas, exits)
    start = (CK.start_node(arena, task, dbl, 0), sol.strategy.start([0]))
    seen = {start}
    todo = [start]
    while todo:
        node, mem = todo.pop()
        v = node[0]
        if node in cp.exits:
            assert sol.strategy.choose(mem) is None
            continue
        if arena.owner[v] == 0:
            w = sol.strategy.choose(mem)
            r = raw.strategy.choose(mem)
            if w is None:
                assert r is None or val.v1[CK.next_node(arena, task, dbl, node, r)] < 0
                continue
            assert w == r
            assert val.v1[CK.next_node(arena, task, dbl, node, w)] >= 0
            moves = [w]
        else:
            moves = list(arena.successors(v))
        for w in moves:
            nxt = (CK.next_node(arena, task, dbl, node, w), sol.strategy.advance(mem, w))
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
        assert not sol.strategy.won(mem)




def test_b_environment_controls_its_assumption_buchi_tasks():
    """(b) for patrol tasks: where the environment wins its assumption alone everywhere,
    AA-realizable = realizable for ``ζ ⇒ φ`` (naive), and the AA strategy is admissible."""
    rng = random.Random(20261214)
    hits = wins = 0
    for _ in range(800):
        arena = random_arena(rng)
        task = rng.choice([AU.dba_gf2("a", "b"), AU.dba_response("a", "b"), AU.dba_safe_gf("b", "g"),
                           TRANSLATED[PATROL]])
        dbas = rng.choice([[AU.dba_gf("e")], [AU.dba_gf2()], [AU.dba_gf("e1"), AU.dba_gf("e2")]])
        _, _, val = _checker_game(arena, task, dbas, frozenset())
        if any(x != 1 for x in val.v2.values()):
            continue
        hits += 1
        sol = _solve(arena, task, dbas, "aa", frozenset())
        naive = _solve(arena, task, dbas, "naive", frozenset())
        assert sol.realizable == naive.realizable
        if sol.realizable:
            wins += 1
            rep = CK.check_aa(arena, task, dbas, sol.strategy, [0])
            assert rep.ok, rep.reason
    assert hits >= 30 and wins >= 5, (hits, wins)


def test_brute_force_finds_no_aa_strategy_the_solver_misses_for_patrols():
    """Completeness for Büchi tasks: brute force over the strategies positional on the
    checker's product × copy bit, each judged by the checker."""
    rng = random.Random(11)
    checked = found = 0
    for _ in range(500):
        arena = random_arena(rng, 6, ("a", "b", "g", "e"))
        task = rng.choice([AU.dba_gf2("a", "b"), AU.dba_response("a", "b"), AU.dba_gf("g")])
        dbas = [AU.dba_gf("e")]
        _, cp, val = _checker_game(arena, task, dbas, frozenset())
        keys, options = [], []
        for node in cp.nodes:
            if cp.owner[node] != CK.SYS:
                continue
            opts = [w for w in arena.successors(node[0])
                    if val.v1[CK.next_node(arena, task, dbas, node, w)] >= val.v1[node]]
            for c in (0, 1):
                keys.append((node, c))
                options.append(opts)
        total = 1
        for o in options:
            total *= len(o)
        if total > 64:
            continue
        checked += 1
        sol = _solve(arena, task, dbas, "aa", frozenset())
        exists = any(CK.check_aa(arena, task, dbas, Table(arena, task, dbas, val, dict(zip(keys, combo))),
                                 [0]).ok for combo in itertools.product(*options))
        found += exists
        assert sol.realizable == exists, (arena.owner, [list(arena.successors(v))
                                                        for v in range(arena.num_vertices)],
                                          arena.labels, task.label)
    assert checked >= 100 and found >= 10, (checked, found)


@pytest.mark.slow
@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(arenas(), buchi_tasks(), st.sampled_from([None, [AU.dba_gf("e")],
                                                 [AU.dba_gf("e1"), AU.dba_gf("e2")]]),
       st.sampled_from(["all", "env", "sys"]), st.booleans())
def test_fused_product_game_with_a_dba_task_equals_the_reference(game, task, dbas, read, two_inits):
    arena, exits = game
    inits = [0, arena.num_vertices - 1] if two_inits else [0]
    fast = build_product_game(arena, task, dbas, initial=inits, exits=exits, read=read)
    ref = build_product_game_reference(arena, task, dbas, initial=inits, exits=exits, read=read)
    assert game_fields(fast) + (fast.accept, fast.infinite) == game_fields(ref) + (ref.accept, ref.infinite)
    assert fast.infinite and ref.infinite


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(arenas(), buchi_tasks(), assumptions(), st.sampled_from(["all", "env"]))
def test_aa_parity_game_of_a_buchi_task_has_b1_at_priority_4(game, task, dbas, read):
    arena, exits = game
    g = build_product_game(arena, task, dbas, initial=[0], exits=exits, read=read)
    s1, s2 = aa.system_admissibility(g), aa.environment_admissibility(g)
    _, prio = aa.aa_parity_game(g, s1, s2)
    n = g.num_vertices
    for p in range(n):
        assert (prio[p] == 4) == bool(g.accept[p])
        assert prio[n + p] == (2 if g.accept[p] or s1.value[p] < 0 or p in s1.help else 1)


def test_a_dfa_task_keeps_accept_equal_to_done():
    a = Arena.from_edges([("x", 0, {"g"}), ("y", 1)], [("x", "y"), ("y", "x")])
    g = build_product_game(a, AU.dfa_eventually("g"), [AU.dba_gf("e")], initial=[0], read="all")
    assert not g.infinite and g.accept is g.done


def test_letters_of_a_buchi_task_start_with_the_initial_vertex():
    """``G a`` holds on ``a^ω`` only if the first letter (the initial vertex) carries ``a``."""
    arena = Arena.from_edges([("s", 0), ("t", 0, {"a"})], [("s", "t"), ("t", "t")])
    ga = TRANSLATED["G a"]
    assert not solve_assume_admissible(arena, ga, initial="s", read="all").realizable
    assert solve_assume_admissible(arena, ga, initial="t", read="all").realizable
    # with read="env" no vertex is read at all: no letter, no accepting visit
    assert not solve_assume_admissible(arena, ga, initial="t", read="env").realizable


@pytest.mark.parametrize("accepting_at_exit", [True, False])
def test_an_exit_satisfies_a_buchi_task_iff_the_dba_accepts_there(accepting_at_exit):
    labels = {"a"} if accepting_at_exit else set()
    arena = Arena.from_edges([("s", 0, {"a"}), ("x", 0, labels)], [("s", "x"), ("x", "x")])
    sol = solve_assume_admissible(arena, AU.dba_gf("a"), initial="s", exits=["x"], read="all")
    assert sol.realizable == accepting_at_exit
    assert sol.won(["s", "x"]) == accepting_at_exit and not sol.won(["s"])


def test_the_environment_ending_the_play_at_a_rejecting_exit_is_explained():
    arena = Arena.from_edges([("s", 1, {"a"}), ("x", 0), ("t", 0, {"a"})],
                             [("s", "x"), ("s", "t"), ("x", "x"), ("t", "t")])
    sol = solve_assume_admissible(arena, AU.dba_gf("a"), initial="s", exits=["x"], read="all")
    assert not sol.realizable
    assert sol.reason == ("the environment can force the play to end at exit x, where the task "
                          "G F a does not hold")
