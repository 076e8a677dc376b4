"""hrspec.solver: zero-sum games (attractors, Büchi, co-Büchi, generalised Büchi, parity),
values and admissibility, and assume-admissible synthesis (the paper's ``Sol``)."""

from hrspec.solver.admissibility import Admissibility, admissibility, dominated_edges, help_states, values
from hrspec.solver.assume_admissible import (CONCEPTS, AASolution, AAStrategy, Memory, aa_parity_game,
                                             environment_always_wins, solve_assume_admissible)
from hrspec.solver.attractor import AttractorWorkspace, attractor, solve_reachability, solve_safety
from hrspec.solver.buchi import degeneralize, solve_buchi, solve_cobuchi, solve_generalized_buchi
from hrspec.solver.objectives import (Buchi, CoBuchi, Objective, Parity, Reach, Safety, as_parity,
                                      solve_cooperative, solve_zero_sum)
from hrspec.solver.parity import PARITY_ALGORITHMS, small_progress_measures, solve_parity, zielonka
from hrspec.solver.solution import strategy_table
from hrspec.solver.verify import Verdict, verify
from hrspec.solver.zero_sum import ParitySolver, PositionalStrategy, Solver, TargetSolver, ZeroSumSolution

__all__ = ["Admissibility", "admissibility", "dominated_edges", "help_states", "values", "CONCEPTS",
           "AASolution", "AAStrategy", "Memory", "aa_parity_game", "environment_always_wins",
           "solve_assume_admissible", "AttractorWorkspace", "attractor", "solve_reachability",
           "solve_safety", "degeneralize", "solve_buchi", "solve_cobuchi", "solve_generalized_buchi",
           "Buchi", "CoBuchi", "Objective", "Parity", "Reach", "Safety", "as_parity",
           "solve_zero_sum", "solve_cooperative", "PARITY_ALGORITHMS", "small_progress_measures",
           "solve_parity", "zielonka", "ParitySolver", "PositionalStrategy", "Solver", "TargetSolver",
           "ZeroSumSolution", "strategy_table", "Verdict", "verify"]
