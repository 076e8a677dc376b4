"""The parity solvers (the :class:`~hrspec.solver.zero_sum.ParitySolver` family of
``PARITY_ALGORITHMS``): one suite every member passes, against a brute-force oracle, with
strategies checked by the independent verifier."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.solver.objectives import Parity
from hrspec.solver.parity import PARITY_ALGORITHMS, compress_priorities, solve_parity, zielonka
from hrspec.solver.verify import verify
from hrspec.solver.zero_sum import ParitySolver
from tests.oracles.games import oracle_winner
from tests.strategies import games

SOLVERS: dict[str, ParitySolver] = dict(PARITY_ALGORITHMS)
PARITY = sorted(SOLVERS)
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
    sol = SOLVERS[algorithm](arena, prios)
    assert list(sol.winner) == oracle_winner(arena, _max_parity_wins0(prios))


@pytest.mark.parametrize("algorithm", PARITY)
@FAST
@given(g=games(max_vertices=6, max_degree=3, max_priority=3))
def test_parity_matches_oracle_dense(algorithm, g):
    arena, prios = g
    assert list(SOLVERS[algorithm](arena, prios).winner) == oracle_winner(arena, _max_parity_wins0(prios))


@pytest.mark.parametrize("algorithm", PARITY)
@FAST
@given(g=games(max_vertices=100, max_degree=4, max_priority=6))
def test_parity_solver_strategies_verify_and_regions_partition(algorithm, g):
    arena, prios = g
    sol = SOLVERS[algorithm](arena, prios)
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
    sols = [SOLVERS[a](arena, prios) for a in PARITY]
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


@pytest.mark.parametrize("algorithm", PARITY)
@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(g=games(max_vertices=12, max_degree=3, max_priority=4))
def test_solve_parity_runs_the_named_member_of_the_family(algorithm, g):
    arena, prios = g
    assert solve_parity(arena, prios, algorithm).winner == SOLVERS[algorithm](arena, prios).winner


# ---------------------------------------------------------------- big / deep games
@pytest.mark.slow
def test_zielonka_without_recursion_on_many_priorities():
    import sys

    from hrspec.games.arena import Arena

    n = 1500  # a path down to a self-loop, priority = position: stack depth n
    arena = Arena.from_csr([v % 2 for v in range(n)], list(range(n + 1)), [0] + list(range(n - 1)))
    sol = zielonka(arena, list(range(n)))
    assert sol.stats["max_depth"] > sys.getrecursionlimit()
    assert sol.win0 == frozenset(range(n))  # every play ends in the loop on priority 0
    assert verify(arena, sol.strategy(0), sol.win0, Parity(tuple(range(n))))
