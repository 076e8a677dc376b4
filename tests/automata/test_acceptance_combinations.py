"""Acceptance combinations of state pairs (the facts the LTLf translator gives its leaf
automata) against explicit letter-by-letter exploration of the pair graph, and translations
whose temporal operators run over leaf automata against the reference semantics."""

from __future__ import annotations

import itertools

from hypothesis import HealthCheck, given, settings

from hrspec.automata.diagram import acceptance_combinations
from hrspec.translators import ltlf2dfa
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

SETTINGS = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
AB = ("a", "b")
BC = ("b", "c")


def letters(atoms):
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def brute_mask(x, p, y, q, alphabet):
    """Combinations of acceptance reached from ``(p, q)``, explored letter by letter."""
    seen = {(p, q)}
    stack = [(p, q)]
    mask = 0
    while stack:
        s, t = stack.pop()
        mask |= 1 << (2 * (s in x.accepting) + (t in y.accepting))
        for letter in alphabet:
            nxt = (x.step(s, letter), y.step(t, letter))
            if nxt not in seen:
                seen.add(nxt)
                stack.append(nxt)
    return mask


@SETTINGS
@given(formulas(AB, max_depth=3), formulas(BC, max_depth=3))
def test_masks_agree_with_explicit_exploration(f, g):
    x, y = ltlf_to_dfa(f), ltlf_to_dfa(g)
    alphabet = letters(("a", "b", "c"))
    for u, v in ((x, y), (x, x)):
        sa, sb = range(u.num_states), range(v.num_states)
        got = acceptance_combinations(u.diagram, u.accepting, v.diagram, v.accepting, sa, sb)
        assert set(got) == {(p, q) for p in sa for q in sb}
        for (p, q), mask in got.items():
            assert mask == brute_mask(u, p, v, q, alphabet), (p, q)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(("a", "b", "c"), max_depth=4),
       formulas(("a", "b", "c"), max_depth=4),
       traces(("a", "b", "c"), max_len=6))
def test_operators_over_leaf_automata_with_facts(f, g, trace):
    """``f U g``, ``f R g``, ``f W g`` with the operands as leaf automata (budget 1: every
    temporal operator runs over the automata of its operands, with their facts)."""
    from hrspec.logic import ast as A

    old = ltlf2dfa._TRY_BUDGET
    ltlf2dfa._TRY_BUDGET = 1
    try:
        for h in (A.until(f, g), A.release(f, g), A.wuntil(f, g)):
            dfa = ltlf2dfa.ltlf_to_dfa(h)
            assert dfa.accepts(trace) == ltlf_holds(h, trace)
    finally:
        ltlf2dfa._TRY_BUDGET = old
