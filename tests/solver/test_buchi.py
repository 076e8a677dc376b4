"""Generalised Büchi games (:func:`hrspec.solver.buchi.solve_generalized_buchi`) against a
brute-force oracle over the environment's positional strategies."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.solver.buchi import solve_generalized_buchi
from hrspec.solver.objectives import Buchi, solve_zero_sum
from hrspec.solver.verify import verify
from tests.strategies import games

FAST = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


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
    from tests.oracles.games import all_positional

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
        assert sol.winner == solve_zero_sum(arena, Buchi(sets[0])).winner


