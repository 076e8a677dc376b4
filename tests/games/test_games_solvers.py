"""Solvers agree with each other, with a brute-force oracle, and their strategies verify."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from games_strategies import games, oracle_winner
from hrspec.solver.buchi import solve_generalized_buchi
from hrspec.solver.objectives import (Buchi, CoBuchi, Parity, Reach, Safety, as_parity, solve_cooperative,
                                      solve_zero_sum as solve)
from hrspec.solver.parity import PARITY_ALGORITHMS, compress_priorities, solve_parity, zielonka
from hrspec.solver.verify import verify

PARITY = sorted(PARITY_ALGORITHMS)
FAST = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _partition(sol, n):
    assert sol.win0 | sol.win1 == frozenset(range(n))
    assert not (sol.win0 & sol.win1)


def _max_parity_wins0(prios):
    return lambda pre, cyc: max(prios[v] for v in cyc) % 2 == 0


# ---------------------------------------------------------------- parity suite
@pytest.mark.parametrize("algorithm", PARITY)
@FAST
@given(g=games(max_vertices=7, max_degree=2, max_priority=5))
def test_parity_matches_bruteforce_oracle(algorithm, g):
    arena, prios = g
    sol = solve_parity(arena, prios, algorithm)
    assert list(sol.winner) == oracle_winner(arena, _max_parity_wins0(prios))


@pytest.mark.parametrize("algorithm", PARITY)
@FAST
@given(g=games(max_vertices=6, max_degree=3, max_priority=3))
def test_parity_matches_oracle_dense(algorithm, g):
    arena, prios = g
    assert list(solve_parity(arena, prios, algorithm).winner) == oracle_winner(arena, _max_parity_wins0(prios))


@pytest.mark.parametrize("algorithm", PARITY)
@FAST
@given(g=games(max_vertices=100, max_degree=4, max_priority=6))
def test_parity_solver_strategies_verify_and_regions_partition(algorithm, g):
    arena, prios = g
    sol = solve_parity(arena, prios, algorithm)
    _partition(sol, arena.num_vertices)
    for player in (0, 1):
        strat = sol.strategy(player)
        assert verify(arena, strat, sol.region(player), Parity(tuple(prios), player))
        for v in range(arena.num_vertices):
            m = strat.move(v)
            if arena.owner[v] == player and v in sol.region(player):
                assert m is not None and m in arena.successors(v)
            else:
                assert m is None


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(g=games(max_vertices=200, max_degree=5, max_priority=5, min_vertices=50))
def test_parity_solvers_agree_on_larger_games(g):
    arena, prios = g
    sols = [solve_parity(arena, prios, a) for a in PARITY]
    for s in sols[1:]:
        assert s.winner == sols[0].winner


@FAST
@given(g=games(max_vertices=60, max_priority=12), shift=st.integers(0, 3))
def test_priority_compression_and_even_shift_keep_regions(g, shift):
    arena, prios = g
    base = zielonka(arena, prios).winner
    assert zielonka(arena, compress_priorities(prios)).winner == base
    assert zielonka(arena, [p + 2 * shift for p in prios]).winner == base
    # the dual game (owners swapped, priorities + 1) swaps the winners
    dual = arena.with_owner(bytes(1 - o for o in arena.owner))
    assert zielonka(dual, [p + 1 for p in prios]).winner == bytes(1 - w for w in base)


# ---------------------------------------------------------------- other objectives
def _target(prios):
    return frozenset(v for v, p in enumerate(prios) if p % 2 == 0)


ORACLE_PRED = {
    Reach: lambda t: (lambda pre, cyc: any(v in t for v in pre + cyc)),
    Safety: lambda t: (lambda pre, cyc: all(v in t for v in pre + cyc)),
    Buchi: lambda t: (lambda pre, cyc: any(v in t for v in cyc)),
    CoBuchi: lambda t: (lambda pre, cyc: all(v in t for v in cyc)),
}


@pytest.mark.parametrize("kind", [Reach, Safety, Buchi, CoBuchi])
@pytest.mark.parametrize("player", [0, 1])
@FAST
@given(g=games(max_vertices=7, max_degree=2, max_priority=1))
def test_objectives_match_oracle(kind, player, g):
    arena, prios = g
    t = _target(prios)
    sol = solve(arena, kind(t, player))
    pred = ORACLE_PRED[kind](t)
    # player 0 wins exactly the plays that player `player`'s objective does not accept
    expected = oracle_winner(arena, pred if player == 0 else (lambda pre, cyc: not pred(pre, cyc)))
    assert list(sol.winner) == expected


@pytest.mark.parametrize("kind", [Reach, Safety, Buchi, CoBuchi])
@pytest.mark.parametrize("player", [0, 1])
@FAST
@given(g=games(max_vertices=150, max_degree=4, max_priority=3))
def test_objectives_as_parity_same_regions_and_verify(kind, player, g):
    arena, prios = g
    obj = kind(_target(prios), player)
    sol = solve(arena, obj)
    _partition(sol, arena.num_vertices)
    parena, pprios = as_parity(arena, obj)
    for algorithm in PARITY:
        assert solve_parity(parena, pprios, algorithm).winner == sol.winner
    assert verify(arena, sol.strategy(player), sol.region(player), obj)
    opp = 1 - player
    # the opponent's strategy wins the opponent's complementary objective
    comp = {Reach: Safety, Safety: Reach, Buchi: CoBuchi, CoBuchi: Buchi}[kind]
    t = obj.target if kind in (Reach, Buchi, CoBuchi) else obj.safe
    other = frozenset(range(arena.num_vertices)) - t
    assert verify(arena, sol.strategy(opp), sol.region(opp), comp(other, opp))


@pytest.mark.parametrize("kind", [Reach, Safety, Buchi, CoBuchi, Parity])
@FAST
@given(g=games(max_vertices=7, max_degree=2, max_priority=3))
def test_cooperative_matches_oracle(kind, g):
    arena, prios = g
    obj = Parity(tuple(prios)) if kind is Parity else kind(_target(prios))
    pred = _max_parity_wins0(prios) if kind is Parity else ORACLE_PRED[kind](_target(prios))
    sol = solve_cooperative(arena, obj)
    one = arena.with_owner(bytes(arena.num_vertices))
    assert list(sol.winner) == oracle_winner(one, pred)
    assert verify(one, sol.strategy(0), sol.win0, obj)


# ---------------------------------------------------------------- generalised Büchi
def _reach_closure(n, succ):
    reach = [set(succ[v]) for v in range(n)]
    changed = True
    while changed:
        changed = False
        for v in range(n):
            new = set(reach[v])
            for w in reach[v]:
                new |= reach[w]
            if new != reach[v]:
                reach[v] = new
                changed = True
    return reach


def _genbuchi_oracle(arena, sets):
    """Player 1 wins from v iff some positional strategy of player 1 leaves player 0
    no reachable cycle meeting every set (player 1 is positional; player 0 is free)."""
    from games_strategies import all_positional

    n = arena.num_vertices
    won1 = [False] * n
    for s1 in all_positional(arena, 1):
        succ = [[s1[v]] if arena.owner[v] == 1 else list(arena.successors(v)) for v in range(n)]
        reach = _reach_closure(n, succ)
        good = set()
        for v in range(n):
            if v in reach[v]:
                scc = {w for w in reach[v] if v in reach[w]}
                if all(scc & s for s in sets):
                    good.add(v)
        for v in range(n):
            if not (good & (reach[v] | {v})):
                won1[v] = True
    return [1 if w else 0 for w in won1]


@FAST
@given(g=games(max_vertices=6, max_degree=2, max_priority=3), k=st.integers(1, 3))
def test_generalized_buchi_matches_oracle_and_verifies(g, k):
    arena, prios = g
    sets = [frozenset(v for v in range(arena.num_vertices) if (prios[v] >> j) & 1 or prios[v] == 0)
            for j in range(k)]
    sol, prod, psol = solve_generalized_buchi(arena, sets)
    assert list(sol.winner) == _genbuchi_oracle(arena, [set(s) for s in sets])
    target = frozenset(v * k + (k - 1) for v in range(arena.num_vertices) if v in sets[k - 1])
    assert verify(prod, psol.strategy(0), psol.win0, Buchi(target))
    if k == 1:
        assert sol.winner == solve(arena, Buchi(sets[0])).winner


# ---------------------------------------------------------------- big / deep games
def test_zielonka_without_recursion_on_many_priorities():
    import sys

    from hrspec.games.arena import Arena

    n = 1500  # a path down to a self-loop, priority = position: stack depth n
    arena = Arena.from_csr([v % 2 for v in range(n)], list(range(n + 1)), [0] + list(range(n - 1)))
    sol = zielonka(arena, list(range(n)))
    assert sol.stats["max_depth"] > sys.getrecursionlimit()
    assert sol.win0 == frozenset(range(n))  # every play ends in the loop on priority 0
    assert verify(arena, sol.strategy(0), sol.win0, Parity(tuple(range(n))))
