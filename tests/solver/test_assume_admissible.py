"""Checks (a), (b), (d) of docs/design.md ("Solver checks") on random small games.

The strategies returned by :func:`hrspec.solver.assume_admissible.solve_assume_admissible` are judged by the independent
checker of :mod:`tests.solver.checker` (own product, own values, own cycle analysis).
"""

from __future__ import annotations

import pytest
import random

from hypothesis import HealthCheck, given, settings

from hrspec.games.arena import Arena
from hrspec.solver.assume_admissible import Memory, solve_assume_admissible
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import ATOMS, arenas, assumptions, tasks









def _solve(arena, dfa, dbas, concept, exits, blocking=False):
    return solve_assume_admissible(arena, dfa, dbas, concept=concept, initial=0, exits=exits, read="all",
                 blocking=blocking)


SETTINGS = settings(max_examples=200, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumptions())
def test_d_aa_strategies_pass_the_independent_checker(game, dfa, dbas):
    arena, exits = game
    sol = _solve(arena, dfa, dbas, "aa", exits)
    if sol.realizable:
        rep = CK.check_aa(arena, dfa, dbas, sol.strategy, [0], exits)
        assert rep.ok, rep.reason
    # Every winning memory of copy 1 exists: the system always has an admissible strategy.
    n = sol.game.num_vertices
    assert all(Memory(p, 1) not in sol.env_region for p in range(n))


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumptions())
def test_values_agree_with_the_checker(game, dfa, dbas):
    arena, exits = game
    sol = _solve(arena, dfa, dbas, "aa", exits)
    dbl = list(dbas or [])
    cp = CK.build(arena, dfa, dbl, [CK.start_node(arena, dfa, dbl, 0)], exits)
    val = CK.compute_values(cp, bool(dbl))
    g = sol.game
    for p in range(g.num_vertices):
        if g.tail[p]:
            continue
        node = (g.base[p], g.task_state[p], tuple(s[p] for s in g.assumption_states))
        if node not in val.v1:
            continue  # a counter combination the checker does not distinguish / unreachable
        assert sol.sys_adm.value[p] == val.v1[node], (node, "system value")
        assert sol.env_adm.value[p] == val.v2[node], (node, "environment value")


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumptions())
def test_concepts_are_ordered_and_their_strategies_win(game, dfa, dbas):
    arena, exits = game
    aa = _solve(arena, dfa, dbas, "aa", exits)
    win = _solve(arena, dfa, dbas, "winning", exits)
    coop = _solve(arena, dfa, dbas, "cooperative", exits)
    naive = _solve(arena, dfa, dbas, "naive", exits)
    # winning ⇒ AA-winning ⇒ cooperatively winning; winning ⇒ naive.
    assert not win.realizable or aa.realizable
    assert not aa.realizable or coop.realizable
    assert not win.realizable or naive.realizable
    if win.realizable:
        rep = CK.check_implication(arena, dfa, dbas, win.strategy, [0], exits, use_assumption=False)
        assert rep.ok, rep.reason
    if naive.realizable:
        rep = CK.check_implication(arena, dfa, dbas, naive.strategy, [0], exits)
        assert rep.ok, rep.reason
    for s in (aa, win, coop, naive):
        assert s.realizable == (not s.reason)


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks())
def test_a_without_assumption_aa_is_winning(game, dfa):
    arena, exits = game
    win = _solve(arena, dfa, None, "winning", exits)
    for dbas in (None, [AU.dba_true()]):
        aa = _solve(arena, dfa, dbas, "aa", exits)
        assert aa.realizable == win.realizable


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumptions())
def test_sol_blocks_only_where_def_solaa_says(game, dfa, dbas):
    """The blocking strategy never enters a state of system value -1, and it differs from
    the AA strategy only by blocking (done, value -1 ahead, outside the winning region)."""
    arena, exits = game
    raw = _solve(arena, dfa, dbas, "aa", exits)
    sol = _solve(arena, dfa, dbas, "aa", exits, blocking=True)
    dbl = list(dbas or [])
    cp = CK.build(arena, dfa, dbl, [CK.start_node(arena, dfa, dbl, 0)], exits)
    val = CK.compute_values(cp, bool(dbl))
    # explore every play consistent with the blocking strategy
    start = (CK.start_node(arena, dfa, dbl, 0), sol.strategy.start([0]))
    seen = {start}
    todo = [start]
    while todo:
        node, mem = todo.pop()
        v = node[0]
        if arena.owner[v] == 0:
            w = sol.strategy.choose(mem)
            r = raw.strategy.choose(mem)
            if w is None:
                assert node in cp.done or node in cp.exits or r is None or \
                    val.v1[CK.next_node(arena, dfa, dbl, node, r)] < 0
                continue
            assert w == r
            moves = [w]
        else:
            if node in cp.exits:
                continue
            moves = list(arena.successors(v))
        for w in moves:
            n2 = CK.next_node(arena, dfa, dbl, node, w)
            if arena.owner[v] == 0:
                assert val.v1[n2] >= 0, "the possibly winning strategy left the prefix closure"
            if node in cp.exits:
                continue
            nxt = (n2, sol.strategy.advance(mem, w))
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    if sol.realizable:
        assert cp  # realizable: the initial state has value >= 0
        assert val.v1[start[0]] >= 0


def test_b_environment_controls_its_assumption():
    """(b): where the environment wins its assumption from every reachable state, AA-
    realizability equals realizability of ``ζ ⇒ φ`` (GR(1)-style), with an admissible
    strategy."""
    rng = random.Random(20261213)
    hits = 0
    for _ in range(600):
        n = rng.randint(2, 7)
        owners = [rng.randint(0, 1) for _ in range(n)]
        succs = [sorted(set(rng.randrange(n) for _ in range(rng.randint(1, 3)))) for _ in range(n)]
        labels = [frozenset(rng.sample(ATOMS, rng.randint(0, 2))) for _ in range(n)]
        off, tgt = [0], []
        for s in succs:
            tgt.extend(s)
            off.append(len(tgt))
        arena = Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)
        dfa = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")])
        dbas = rng.choice([[AU.dba_gf("e")], [AU.dba_gf2()], [AU.dba_gf("e1"), AU.dba_gf("e2")]])
        cp = CK.build(arena, dfa, dbas, [CK.start_node(arena, dfa, dbas, 0)], frozenset())
        val = CK.compute_values(cp, True)
        if any(x != 1 for x in val.v2.values()):
            continue
        hits += 1
        aa = _solve(arena, dfa, dbas, "aa", frozenset())
        naive = _solve(arena, dfa, dbas, "naive", frozenset())
        assert aa.realizable == naive.realizable, (succs, owners, labels)
        if aa.realizable:
            rep = CK.check_aa(arena, dfa, dbas, aa.strategy, [0])
            assert rep.ok, rep.reason
    assert hits >= 30, f"only {hits} games where the environment controls its assumption"
