"""LTLf → DFA: Boolean combinations of three or more independent requirements skip the
one-progression attempt, which would explore the product of their states (and only those),
with automata that accept per the reference semantics."""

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


def _minimal_states(f) -> int:
    return L.ltlf_to_dfa(f).num_states


@pytest.mark.parametrize("text", CASES + [_conj("F p{i}", 3), _conj("F p{i}", 2),
                                          _conj("G(p{i} -> F q{i})", 3)])
def test_an_attempt_is_skipped_only_for_a_product_of_eight_states(text):
    f = parse_formula(text, logic="ltlf")
    if L._independent_product(f, L._scan(f)[1]):
        assert _minimal_states(f) >= 8


def test_independent_liveness_is_skipped_and_invariants_are_not():
    def skipped(text):
        f = parse_formula(text, logic="ltlf")
        return L._independent_product(f, L._scan(f)[1])

    assert skipped(_conj("F p{i}", 7)) and skipped(_conj("G(p{i} -> F q{i})", 7))
    assert skipped(_conj("F p{i}", 3)) and skipped(_conj("p{i} R q{i}", 3))
    assert not skipped(_conj("F p{i}", 2)) and not skipped("F p & F q & G(p -> q)")
    assert not skipped(_conj("G p{i}", 10)) and not skipped(_conj("G F p{i}", 9))
    assert not skipped(_conj("F p{i}", 10, "|"))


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


# a Boolean combination of size times atoms over 350 (the counters of n = 1), and binary
# operators over two temporal operands with 15 to 24 state variables: built from parts
LARGE = [
    "(ce <-> ic) & !cs & G(ca <-> ie) & G(cb <-> is) & G((X[!](ce) -> !(ce <-> ca)) & "
    "(X[!](!ce) -> (ce <-> ca))) & G((X[!](cs) -> !(cs <-> cb)) & (X[!](!cs) -> "
    "(cs <-> cb))) & (G(ie -> !X[!](ie)) -> F(ce <-> cs))",
    "((p5 U p3 -> WX p3) W ((false <-> p3) W !p1) -> (p3 <-> G p4)) U "
    "(F((p2 -> p1) <-> G p0) & p3)",
    "(F(p0 & X[!] F(p1 & X[!] F p3)) U G(p2 -> X[!] (p0 | p3))) W "
    "(G F p1 & (p2 U (p0 & X[!] p2)) & F(p3 & X[!] p1))",
]


def _tried(f) -> bool:
    _, temporal, size = L._scan(f)
    return L._worth_trying(f, size, temporal)


@pytest.mark.parametrize("text", LARGE)
def test_large_parts_are_built_from_their_operands_and_accept_per_reference(text):
    f = parse_formula(text, logic="ltlf")
    assert not _tried(f)
    dfa = L.ltlf_to_dfa(f)
    rng = random.Random(text)
    atoms = sorted(dfa.atoms)
    for _ in range(300):
        word = tuple(frozenset(a for a in atoms if rng.random() < 0.5)
                     for _ in range(rng.randint(0, 7)))
        assert dfa.accepts(word) == ltlf_holds(f, word), (text, word)
