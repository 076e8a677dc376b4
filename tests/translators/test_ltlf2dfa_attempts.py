"""LTLf → DFA: Boolean combinations of independent requirements skip the one-progression
attempt that would run over its budget (and only those), with automata that accept per the
reference semantics."""

from __future__ import annotations

import random

import pytest

from hrspec.grammar.formula import parse_formula
from hrspec.translators import ltlf2dfa as L
from tests.oracles.semantics import ltlf_holds


def _conj(template: str, n: int, op: str = "&") -> str:
    return f" {op} ".join(f"({template.format(i=i)})" for i in range(1, n + 1))


CASES = [
    _conj("F p{i}", 7), _conj("F p{i}", 6), _conj("G p{i}", 10), _conj("G F p{i}", 9),
    _conj("F G p{i}", 8), _conj("p{i} R q{i}", 8), _conj("G(p{i} -> F q{i})", 7),
    _conj("G(p{i} -> F q{i})", 6), _conj("G p{i}", 8, "|"), _conj("F p{i}", 10, "|"),
    _conj("G(p{i} -> F q{i})", 7) + " & G(p1 -> F p7)",
]


def _attempt_fails(f) -> bool:
    L._PARTS.clear()
    try:
        L._minimal(f, 10 ** 6, L._scan(f)[0], budget=L._TRY_BUDGET)
    except L._OverBudget:
        return True
    return False


@pytest.mark.parametrize("text", CASES)
def test_an_attempt_is_skipped_only_when_it_would_run_over(text):
    f = parse_formula(text, logic="ltlf")
    temporal = L._scan(f)[1]
    if L._likely_over(f, temporal):
        assert _attempt_fails(f)


def test_independent_liveness_is_skipped_and_invariants_are_not():
    def skipped(text):
        f = parse_formula(text, logic="ltlf")
        return L._likely_over(f, L._scan(f)[1])

    assert skipped(_conj("F p{i}", 7)) and skipped(_conj("G(p{i} -> F q{i})", 7))
    assert not skipped(_conj("G p{i}", 10)) and not skipped(_conj("G F p{i}", 9))
    assert not skipped(_conj("F p{i}", 10, "|")) and not skipped(_conj("F p{i}", 6))


@pytest.mark.parametrize("text", CASES)
def test_automata_accept_per_reference(text):
    f = parse_formula(text, logic="ltlf")
    dfa = L.ltlf_to_dfa(f)
    rng = random.Random(text)
    atoms = sorted(dfa.atoms)
    for _ in range(200):
        word = tuple(frozenset(a for a in atoms if rng.random() < 0.5)
                     for _ in range(rng.randint(0, 6)))
        assert dfa.accepts(word) == ltlf_holds(f, word), (text, word)
