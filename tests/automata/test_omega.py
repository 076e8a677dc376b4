"""Büchi inclusion with a shortest lasso (``ops.omega_difference``) and plain concatenation
(``ops.concatenate_plain``), against brute force over the reference semantics."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.automata import ops
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltl_holds_lasso, ltlf_holds
from tests.strategies import c_as_b, formulas, lassos_by_size, recurrence

SETTINGS = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@SETTINGS
@given(recurrence(1), recurrence(1))
def test_difference_is_a_shortest_lasso_of_a_minus_b(f, g):
    f, g = c_as_b(f), c_as_b(g)
    w = ops.omega_difference(ltl_to_dba(f), ltl_to_dba(g))
    brute = next(((u, v) for u, v in lassos_by_size(3)
                  if ltl_holds_lasso(f, u, v) and not ltl_holds_lasso(g, u, v)), None)
    if w is None:
        assert brute is None
        return
    u, v = w
    assert v and ltl_holds_lasso(f, u, v) and not ltl_holds_lasso(g, u, v)
    size = len(u) + len(v)
    assert size == len(brute[0]) + len(brute[1]) if brute is not None else size > 3


@pytest.mark.parametrize("a, b, included", [
    ("G F a & G F b", "G F a", True), ("G a", "G F a", True), ("G F a", "G a", False),
    ("G (r -> F g)", "G F g", False), ("false", "G F a", True),
])
def test_inclusion_examples(a, b, included):
    w = ops.omega_difference(ltl_to_dba(parse_formula(a, logic="ltl")),
                             ltl_to_dba(parse_formula(b, logic="ltl")))
    assert (w is None) == included


def test_shorter_than_any_lasso_along_a_product_cycle():
    """u (v) = {a} ({a} {}): the product run on it closes its cycle only after more letters,
    so the best lasso along a cycle of the product has 4 letters even in shortest form."""
    f, g = parse_formula("G F a", logic="ltl"), parse_formula("G (a -> X X a)", logic="ltl")
    a, b = ltl_to_dba(f), ltl_to_dba(g)
    u, v = ops.omega_difference(a, b)
    assert len(u) + len(v) == 3
    assert ltl_holds_lasso(f, u, v) and not ltl_holds_lasso(g, u, v)
    prod = ops._Product(a, b, 100)
    _, cycle = ops._cycle_witness(prod, lambda j: prod.pairs[j][0] in a.accepting,
                                  lambda j: prod.pairs[j][1] not in b.accepting)
    assert sum(map(len, ops._tidy(cycle))) == 4


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(("a", "b"), max_depth=2), formulas(("a", "b"), max_depth=2))
def test_plain_concatenation_matches_the_split_definition(f, g):
    aut = ops.concatenate_plain(ltlf_to_dfa(f), ltlf_to_dfa(g))
    letters = [frozenset(c) for r in range(3) for c in itertools.combinations("ab", r)]
    for n in range(5):
        for w in itertools.product(letters, repeat=n):
            split = any(ltlf_holds(f, w[:k]) and ltlf_holds(g, w[k:]) for k in range(n + 1))
            assert aut.accepts(w) == split, w


def test_limits_and_types():
    from hrspec.errors import LimitExceededError

    a = ltlf_to_dfa(parse_formula("F a & F b & F c"))
    with pytest.raises(LimitExceededError):
        ops.concatenate(a, a, max_states=2)
    with pytest.raises(LimitExceededError):
        ops.concatenate_plain(a, a, max_states=2)
    d = ltl_to_dba(parse_formula("G F a & G F b & G F c", logic="ltl"))
    with pytest.raises(LimitExceededError):
        ops.omega_equivalent(d, d, max_states=2)
    with pytest.raises(TypeError):
        ops.omega_difference(a, d)
