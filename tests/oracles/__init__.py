"""Test oracles: brute-force reference semantics (formulas, games, assume-admissible games).

The semantics in :mod:`tests.oracles.semantics` are written directly from the
textbook definitions and share no code with :mod:`hrspec` (they only read the
fields ``op``, ``args`` and ``name`` of formula nodes), so that they can judge
hrspec's translators, NNF and simplifier.
"""

from tests.oracles.semantics import ltl_holds_lasso, ltlf_holds

__all__ = ["ltlf_holds", "ltl_holds_lasso"]
