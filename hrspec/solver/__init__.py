"""hrspec.solver: attractors, Büchi, co-Büchi, generalised Büchi and parity games; strategies."""

from hrspec.solver.attractor import AttractorWorkspace, attractor, solve_reachability, solve_safety
from hrspec.solver.buchi import degeneralize, solve_buchi, solve_cobuchi, solve_generalized_buchi
from hrspec.solver.objectives import (Buchi, CoBuchi, Objective, Parity, Reach, Safety, as_parity,
                                      solve_cooperative, solve_zero_sum)
from hrspec.solver.parity import PARITY_ALGORITHMS, small_progress_measures, solve_parity, zielonka
from hrspec.solver.solution import strategy_table
from hrspec.solver.verify import Verdict, verify
from hrspec.solver.zero_sum import PositionalStrategy, Solver, ZeroSumSolution

__all__ = ["AttractorWorkspace", "attractor", "solve_reachability", "solve_safety", "degeneralize",
           "solve_buchi", "solve_cobuchi", "solve_generalized_buchi", "Buchi", "CoBuchi", "Objective",
           "Parity", "Reach", "Safety", "as_parity", "solve_zero_sum", "solve_cooperative",
           "PARITY_ALGORITHMS", "small_progress_measures", "solve_parity", "zielonka",
           "PositionalStrategy", "ZeroSumSolution", "Solver", "strategy_table",
           "Verdict", "verify"]
