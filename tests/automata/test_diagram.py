"""Shared transition diagrams against the per-pair representation and the reference
semantics."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata import ops
from hrspec.automata.bdd import evaluate
from hrspec.automata.dfa import DFA
from hrspec.automata.diagram import Diagram, DiagramEdges, from_rows, minimize_diagram
from hrspec.automata.minimize import minimize
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ABC = ("a", "b", "c")


def letters(atoms):
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def per_pair(d: DFA) -> DFA:
    """The same automaton with its rows as a plain tuple (validated constructor)."""
    return DFA(d.atoms, d.initial, d.accepting, tuple(d.edges), d.label)


@SETTINGS
@given(formulas(ABC, max_depth=4))
def test_diagram_agrees_with_its_rows(f):
    d = ltlf_to_dfa(f)
    assert isinstance(d.edges, DiagramEdges)
    p = per_pair(d)
    assert p == d and d == p
    assert d.num_edges == p.num_edges
    for q in range(d.num_states):
        assert d.successors(q) == p.successors(q)
        for letter in letters(d.atoms):
            t = d.step(q, letter)
            assert t == p.step(q, letter)
            assert evaluate(d.guard(q, t), letter, d.atoms)


@SETTINGS
@given(formulas(ABC, max_depth=4))
def test_minimising_the_rows_gives_the_same_numbered_automaton(f):
    d = ltlf_to_dfa(f)
    m = minimize(per_pair(d))
    assert m == d
    if m.diagram.atoms == d.diagram.atoms:  # canonical: same levels, same diagram
        assert m.diagram == d.diagram
    assert minimize(d).diagram == d.diagram


@SETTINGS
@given(formulas(ABC, max_depth=4), st.permutations(ABC))
def test_numbering_does_not_depend_on_the_diagram_order(f, order):
    d = ltlf_to_dfa(f)
    levels = tuple(a for a in order if a in d.atoms)
    other = from_rows(levels, list(d.edges))
    m, acc = minimize_diagram(other, d.initial, d.accepting.__contains__)
    assert m.atoms == levels
    assert acc == d.accepting
    assert DiagramEdges(m) == d.edges


@SETTINGS
@given(formulas(("a", "b"), max_depth=3), formulas(("b", "c"), max_depth=3),
       st.lists(traces(ABC, max_len=5), max_size=12))
def test_products_of_diagrams_in_disagreeing_orders(f, g, ws):
    a, b = ltlf_to_dfa(f), ltlf_to_dfa(g)
    # b's diagram in the reverse order: the product must rebuild it
    rb = from_rows(tuple(reversed(b.edges.diagram.atoms)), list(b.edges))
    b2 = DFA(b.atoms, b.initial, b.accepting, DiagramEdges(rb), b.label)
    for op, fn in (("and", lambda x, y: x and y), ("or", lambda x, y: x or y),
                   ("xor", lambda x, y: x != y), ("diff", lambda x, y: x and not y)):
        want = ops.product(per_pair(a), per_pair(b), op)
        got = ops.product(a, b2, op, levels=("c", "b", "a"))
        assert got == want
        for w in ws + [()]:
            assert got.accepts(w) == fn(ltlf_holds(f, w), ltlf_holds(g, w))


def test_shared_diagram_of_a_conjunction_of_eventualities():
    n = 8
    d = ltlf_to_dfa(" & ".join(f"F p{i}" for i in range(n)))
    assert d.num_states == 2 ** n
    assert d.num_edges == 3 ** n  # one (state, target) pair per pair of nested subsets
    # hash-consed across states: a node per (set of remaining atoms, first atom tested)
    assert len(d.edges.diagram.nodes) == n * 2 ** (n - 1)


def test_diagram_edges_sequence_behaviour():
    d = ltlf_to_dfa("a U b")
    rows = tuple(d.edges)
    assert len(d.edges) == len(rows) == d.num_states
    assert d.edges[-1] == rows[-1] and d.edges[0:2] == rows[0:2]
    assert d.edges == rows and rows == d.edges and hash(d.edges) == hash(rows)
    with pytest.raises(IndexError):
        d.edges[len(rows)]
    with pytest.raises(TypeError):
        DiagramEdges(rows)
    assert d.diagram is d.edges.diagram
    assert DiagramEdges(per_pair(d).diagram) == d.edges  # built from the rows


@pytest.mark.parametrize("nodes, roots, msg", [
    (((2, -1, -2),), (0, -1), "level"),
    (((0, -1, -1),), (0, -1), "equal children"),
    (((0, -1, -2), (0, -1, -2)), (0, -1), "duplicate"),
    (((1, -1, -2), (1, 0, -1)), (1, -1), "greater level"),
    (((0, -1, -5),), (0, -1), "leaf state"),
    (((0, -1, -2),), (3, -1), "root"),
])
def test_invalid_diagrams_are_rejected(nodes, roots, msg):
    with pytest.raises(ValueError, match=msg):
        Diagram(("a", "b"), nodes, roots)


def test_valid_diagram_and_automaton_checks():
    dg = Diagram(("b", "a"), ((1, -1, -2), (0, 0, -2)), (1, -2))
    dfa = DFA(("a", "b"), 0, frozenset({1}), DiagramEdges(dg))
    assert dfa.accepts([{"a"}]) and dfa.accepts([{"b"}]) and not dfa.accepts([set()])
    with pytest.raises(ValueError, match="atoms"):
        DFA(("a", "c"), 0, frozenset(), DiagramEdges(dg))
    with pytest.raises(ValueError, match="distinct"):
        Diagram(("a", "a"), (), (-1,))


@pytest.mark.parametrize("k", [1, 5, 30, pytest.param(120, marks=pytest.mark.slow)])
def test_refinement_of_long_chains(k):
    """A chain splits one state per round (the incremental refinement path)."""
    text = "X[!] " * k + "a"
    small = ltlf_to_dfa(text, label="chain")
    assert small.num_states == k + 3  # k + 1 positions, an accepting and a rejecting sink
    big = ltlf_to_dfa("(" + text + ") | (" + "X[!] " * (k + 1) + "(a & !a))", minimal=False,
                      label="chain")
    assert minimize(big) == minimize(per_pair(big)) == small
    assert small.accepts([set()] * k + [{"a"}]) and not small.accepts([set()] * (k + 1))
