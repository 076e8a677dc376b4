"""Floor assumptions read on observed doors (``observed_assumption``), against the lasso
oracle of ``tests/oracles/semantics.py``: equal meaning when every door is observed, and weaker
when some are not (whatever the unobserved doors did, the original formula implies the reading)."""

from __future__ import annotations

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from hrspec.grammar.formula import parse_formula
from hrspec.world import observed_assumption
from tests.oracles.semantics import ltl_holds_lasso
from tests.strategies import formulas

DOORS = ("a", "b")
ATOMS = tuple(f"open_{d}" for d in DOORS)

# per door and position: open, closed, or (partial letters only) not observed
full_views = st.lists(st.sampled_from(("open", "closed")), min_size=2, max_size=2)
partial_views = st.lists(st.sampled_from(("open", "closed", "unseen")), min_size=2, max_size=2)


def _observed(view) -> frozenset[str]:
    return frozenset(f"{v}_{d}" for d, v in zip(DOORS, view) if v != "unseen")


def _completion(view, guess) -> frozenset[str]:
    """A full letter agreeing with ``view`` where it observes, ``guess`` elsewhere."""
    return frozenset(f"open_{d}" for d, v, g in zip(DOORS, view, guess)
                     if v == "open" or (v == "unseen" and g))


def _lasso(views):
    return st.tuples(st.lists(views, max_size=3), st.lists(views, min_size=1, max_size=3))


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(formulas(ATOMS, max_depth=3, logic="ltl"), _lasso(full_views))
def test_same_meaning_when_every_door_is_observed(f, lasso):
    prefix, loop = lasso
    full = [_completion(v, (False, False)) for v in prefix], [_completion(v, (False, False))
                                                              for v in loop]
    seen = [_observed(v) for v in prefix], [_observed(v) for v in loop]
    assert ltl_holds_lasso(f, *full) == ltl_holds_lasso(observed_assumption(f), *seen)


@pytest.mark.slow
@settings(max_examples=1000, deadline=None)
@given(formulas(ATOMS, max_depth=3, logic="ltl"), _lasso(partial_views), st.data())
@example(parse_formula("open_a -> X open_b", logic="ltl"),
         ([["unseen", "unseen"], ["unseen", "closed"]], [["closed", "closed"]]), None)
def test_weaker_when_doors_are_not_observed(f, lasso, data):
    prefix, loop = lasso
    guess = st.tuples(st.booleans(), st.booleans())
    pick = (lambda: (False, False)) if data is None else (lambda: data.draw(guess))
    full = [_completion(v, pick()) for v in prefix], [_completion(v, pick()) for v in loop]
    if ltl_holds_lasso(f, *full):
        seen = [_observed(v) for v in prefix], [_observed(v) for v in loop]
        assert ltl_holds_lasso(observed_assumption(f), *seen)


def test_gf_open_reads_not_seen_closed():
    f = parse_formula("G F open_d1 & G (open_d2 -> X !open_d2)", logic="ltl")
    assert observed_assumption(f) == parse_formula(
        "G F !closed_d1 & G (!open_d2 | X !open_d2)", logic="ltl")
