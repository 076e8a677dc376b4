"""Zero-sum solutions: the strategy table of a solved game."""

from __future__ import annotations

from hrspec.games.arena import Arena
from hrspec.solver.objectives import Buchi
from hrspec.solver.objectives import solve_zero_sum as solve_objective


def test_strategy_table_and_dot():
    from hrspec.solver.solution import strategy_table

    a = Arena.from_edges([("a", 0), ("b", 1)], [("a", "b"), ("a", "a"), ("b", "a")])
    sol = solve_objective(a, Buchi({a.index("b")}))
    assert strategy_table(a, sol.strategy0) == "# strategy of player 0\na -> b\n"
    assert sol.strategy1.move(1) is None and sol.strategy0.move(0) == 1
