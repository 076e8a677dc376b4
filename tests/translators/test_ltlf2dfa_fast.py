"""LTLf → DFA: the paths added for speed (variable planning, expansions modulo valid facts,
monolithic-first with a budget before compositional products) against the reference."""

from __future__ import annotations

import itertools
import random

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.grammar.formula import parse_formula
from hrspec.translators import ltlf2dfa as L
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

SETTINGS = settings(max_examples=80, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _until(n):
    s = f"p{n}"
    for i in range(n - 1, 0, -1):
        s = f"p{i} U ({s})"
    return s


def _seqf(n):
    s = f"F p{n}"
    for i in range(n - 1, 0, -1):
        s = f"F(p{i} & X[!] {s})"
    return s


def _same(d1, d2):
    assert (d1.atoms, d1.num_states, d1.accepting) == (d2.atoms, d2.num_states, d2.accepting)
    for r1, r2 in zip(d1.edges, d2.edges):
        assert [t for t, _ in r1] == [t for t, _ in r2]
        assert all(g1 == g2 for (_, g1), (_, g2) in zip(r1, r2))


def _words(atoms, rng, count=300, max_len=7):
    letters = [frozenset(c) for r in range(len(atoms) + 1)
               for c in itertools.combinations(atoms, r)]
    out = [()]
    for _ in range(count):
        out.append(tuple(rng.choice(letters) for _ in range(rng.randint(1, max_len))))
    return out


@pytest.mark.parametrize("make,n", [(_until, 2), (_until, 4), (_until, 5),
                                    (_seqf, 2), (_seqf, 3), (_seqf, 4)])
def test_chains_against_reference(make, n):
    f = parse_formula(make(n), logic="ltlf")
    dfa = ltlf_to_dfa(f)
    assert dfa.num_states == n + 1  # one state per pending stage, plus a sink / done state
    rng = random.Random(n)
    # words biased towards the atoms in order, so that acceptance is often reached
    words = _words(dfa.atoms, rng)
    for k in range(1, 2 * n):
        words.append(tuple(frozenset({f"p{min(n, 1 + i // 2)}"}) for i in range(k)))
    for w in words:
        assert dfa.accepts(w) == ltlf_holds(f, w), (make(n), w)


def test_long_chains_are_small_and_fast_enough():
    # sizes from the languages: p1 U (... U pn) and F(p1 & X[!] F(... F pn)) need n+1 states
    assert ltlf_to_dfa(_until(20)).num_states == 21
    assert ltlf_to_dfa(_seqf(16)).num_states == 17


@SETTINGS
@given(formulas(("a", "b", "c"), max_depth=4))
def test_budget_fallback_gives_identical_automata(f):
    """Compositional products (budget exhausted at once) and monolithic translation give
    the same canonical automaton."""
    mono = ltlf_to_dfa(f, compositional=False)
    old = L._TRY_BUDGET
    try:
        L._TRY_BUDGET = 0
        comp = ltlf_to_dfa(f)
        L._TRY_BUDGET = 10 ** 6
        first = ltlf_to_dfa(f)
    finally:
        L._TRY_BUDGET = old
    _same(mono, comp)
    _same(mono, first)


def test_max_states_still_enforced_with_budget():
    from hrspec.errors import LimitExceededError

    with pytest.raises(LimitExceededError, match="max_states"):
        ltlf_to_dfa(" & ".join(f"F p{i}" for i in range(8)), max_states=100)


# More than six atoms: the levels follow the order of first occurrence (not sorted), so the
# canonical numbering orders new targets by lightest diagram paths; checked against the
# guards' own least letters (guard_key) and the reference semantics.
_LEFT = ("z", "y", "x", "w")
_RIGHT = ("v", "u", "t", "s")


def _many_atoms(f, g):
    from hrspec.logic import ast as A

    mention = A.make(A.Op.OR, tuple(A.atom(a) for a in _LEFT + _RIGHT))  # every atom occurs
    return A.make(A.Op.AND, (f, g, A.eventually(mention)))


@SETTINGS
@given(formulas(_LEFT, max_depth=3), formulas(_RIGHT, max_depth=3),
       traces(_LEFT + _RIGHT, max_len=5))
def test_unsorted_levels_accept_per_reference_and_number_canonically(f, g, trace):
    from hrspec.automata.bdd import guard_key

    formula = _many_atoms(f, g)
    dfa = L.ltlf_to_dfa(formula)
    assert dfa.edges.diagram.atoms != tuple(sorted(dfa.atoms))  # the path under test
    assert dfa.accepts(trace) == ltlf_holds(formula, trace)
    expected = {0: 0}
    for q in range(dfa.num_states):
        row = dfa.edges[q]
        fresh = sorted((guard_key(gd, dfa.atoms), t) for t, gd in row if t not in expected)
        for _, t in fresh:
            expected[t] = len(expected)
    assert expected == {q: q for q in range(dfa.num_states)}
    _same(dfa, L.ltlf_to_dfa(formula, compositional=False))


@SETTINGS
@given(formulas(("a", "b", "c"), max_depth=4))
def test_stats_count_the_progression(f):
    """The unminimised automaton has exactly the explored states."""
    stats = L.TranslationStats()
    raw = L.ltlf_to_dfa(f, minimal=False, stats=stats)
    assert len(stats.progressions) == 1
    assert stats.explored_states == raw.num_states
    assert stats.products == []


def test_stats_count_products_of_parts():
    text = " & ".join(f"G (p{i} -> q{i})" for i in range(20))  # too large to try whole
    stats = L.TranslationStats()
    dfa = ltlf_to_dfa(text, stats=stats)
    assert dfa.num_states == 2
    assert len(stats.products) == 19  # 20 parts, combined two at a time
    assert len(stats.progressions) == 20


def test_text_is_not_a_formula():
    with pytest.raises(TypeError, match="parse_formula"):
        L.ltlf_to_dfa("F a")
