"""The solvers of one player's objective on a vertex set (the
:class:`~hrspec.solver.zero_sum.TargetSolver` family: reachability, safety, Büchi, co-Büchi),
their parity encodings and the cooperative games, against a brute-force oracle."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.solver.attractor import solve_reachability, solve_safety
from hrspec.solver.buchi import solve_buchi, solve_cobuchi
from hrspec.solver.objectives import (Buchi, CoBuchi, Parity, Reach, Safety, as_parity,
                                      solve_cooperative, solve_zero_sum)
from hrspec.solver.parity import PARITY_ALGORITHMS, solve_parity
from hrspec.solver.verify import verify
from hrspec.solver.zero_sum import TargetSolver
from tests.oracles.games import oracle_winner
from tests.strategies import games

TARGET_SOLVERS: dict[type, TargetSolver] = {Reach: solve_reachability, Safety: solve_safety,
                                            Buchi: solve_buchi, CoBuchi: solve_cobuchi}
PARITY = sorted(PARITY_ALGORITHMS)
FAST = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _partition(sol, n):
    assert sol.win0 | sol.win1 == frozenset(range(n))
    assert not (sol.win0 & sol.win1)


def _max_parity_wins0(prios):
    return lambda pre, cyc: max(prios[v] for v in cyc) % 2 == 0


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
def test_target_solvers_match_oracle(kind, player, g):
    arena, prios = g
    t = _target(prios)
    sol = TARGET_SOLVERS[kind](arena, t, player)
    assert solve_zero_sum(arena, kind(t, player)).winner == sol.winner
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
    sol = TARGET_SOLVERS[kind](arena, _target(prios), player)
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


