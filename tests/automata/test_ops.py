"""Laws of the DFA algebra, checked on explicit words against the reference semantics."""

from __future__ import annotations

import pytest
import itertools

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata import ops
from hrspec.automata.minimize import canonical, minimize
from hrspec.logic import ast as A
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
SMALL = formulas(("a", "b"), max_depth=3)
MIXED = formulas(("a", "b", "c"), max_depth=3)


def letters(atoms):
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def words(atoms, max_len):
    ls = letters(atoms)
    for n in range(max_len + 1):
        yield from itertools.product(ls, repeat=n)


def same_automaton(x, y):
    return (x.atoms, x.initial, x.accepting) == (y.atoms, y.initial, y.accepting) and all(
        [t for t, _ in r1] == [t for t, _ in r2] and all(g == h for (_, g), (_, h) in zip(r1, r2))
        for r1, r2 in zip(x.edges, y.edges)) and x.num_states == y.num_states


@SETTINGS
@given(SMALL, SMALL, st.lists(traces(("a", "b", "c"), max_len=5), max_size=10))
def test_products_and_complement(f, g, ws):
    a, b = ltlf_to_dfa(f), ltlf_to_dfa(g)
    conj, disj = ops.product(a, b, "and"), ops.product(a, b, "or")
    na = ops.complement(a)
    assert conj.atoms == tuple(sorted(set(a.atoms) | set(b.atoms)))
    for w in ws + [()]:
        x, y = ltlf_holds(f, w), ltlf_holds(g, w)
        assert conj.accepts(w) == (x and y)
        assert disj.accepts(w) == (x or y)
        assert na.accepts(w) == (not x)
        assert ops.accepts(a, w) == x


@SETTINGS
@given(SMALL, SMALL)
def test_de_morgan_and_double_complement(f, g):
    a, b = ltlf_to_dfa(f), ltlf_to_dfa(g)
    lhs = ops.complement(ops.product(a, b, "and"))
    rhs = ops.product(ops.complement(a), ops.complement(b), "or")
    assert ops.equivalent(lhs, rhs) == (True, None)
    assert same_automaton(minimize(lhs), rhs)  # both minimal and canonical
    assert same_automaton(ops.complement(ops.complement(a)), a)


@SETTINGS
@given(SMALL, SMALL)
def test_equivalence_counterexample_separates(f, g):
    a, b = ltlf_to_dfa(f), ltlf_to_dfa(g)
    same, w = ops.equivalent(a, b)
    brute = next((w for w in words(("a", "b"), 4) if ltlf_holds(f, w) != ltlf_holds(g, w)), None)
    if same:
        assert w is None and brute is None
    else:
        assert a.accepts(w) != b.accepts(w)
        assert ltlf_holds(f, w) != ltlf_holds(g, w)
        if brute is not None:  # the counterexample is a shortest one
            assert len(w) <= len(brute)


@SETTINGS
@given(MIXED)
def test_emptiness_witness_is_shortest(f):
    a = ltlf_to_dfa(f)
    w = ops.is_empty(a)
    brute = next((w for w in words(a.atoms, 3) if a.accepts(w)), None)
    if w is None:
        assert brute is None
        assert not a.accepting
    else:
        assert a.accepts(w)
        assert brute is None or len(w) == len(brute)


@pytest.mark.slow
@SETTINGS
@given(SMALL, SMALL)
def test_fused_concatenation_against_brute_force_split(f, g):
    a, b = ltlf_to_dfa(f), ltlf_to_dfa(g)
    c = ops.concatenate(a, b)
    for w in words(("a", "b"), 4):
        # w = xi . xi' with xi non-empty, xi in L(f), last(xi) . xi' in L(g)
        expected = any(ltlf_holds(f, w[:i + 1]) and ltlf_holds(g, w[i:]) for i in range(len(w)))
        assert c.accepts(w) == expected, (str(f), str(g), w)


def test_concatenation_epsilon_conventions():
    t = ltlf_to_dfa(A.TRUE)
    fa = ltlf_to_dfa("F a")
    assert not ops.concatenate(t, t).accepts([])
    assert ops.concatenate(t, t).accepts([set()])
    # the shared letter: a·b-parts overlap in one letter
    c = ops.concatenate(ltlf_to_dfa("a & last"), ltlf_to_dfa("a & X[!] b"))
    assert c.accepts([{"a"}, {"b"}]) and not c.accepts([{"a"}, {"a"}, {"b"}])
    assert ops.equivalent(ops.concatenate(fa, t), ltlf_to_dfa("F a"))[0]


@SETTINGS
@given(MIXED)
def test_minimize_is_idempotent_and_matches_translator(f):
    a = ltlf_to_dfa(f)
    assert same_automaton(minimize(a), a)
    assert same_automaton(canonical(a), a)
    big = ltlf_to_dfa(f, minimal=False)
    assert same_automaton(minimize(big), a)
