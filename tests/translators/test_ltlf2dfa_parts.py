"""LTLf → DFA: parts of the same shape (the same formula up to an order-keeping renaming of
its atoms) translated once per process and renamed, against the reference semantics and
against translations that remember nothing."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.logic import ast as A
from hrspec.translators import ltlf2dfa as L
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
ATOMS = ("a", "b", "c")


def renamed(f: A.Formula, names: dict[str, str]) -> A.Formula:
    """``f`` with atom ``x`` replaced by ``names[x]``."""
    if f.op is A.Op.ATOM:
        return A.atom(names[str(f.name)])
    return A.make(f.op, tuple(renamed(k, names) for k in f.args)) if f.args else f


def copies(f: A.Formula, count: int) -> A.Formula:
    """The conjunction of ``count`` copies of ``f``, each over atoms of its own, plus one
    copy whose atoms come in the reverse order (another shape)."""
    parts = [renamed(f, {x: f"{x}{i}" for x in ATOMS}) for i in range(count)]
    parts.append(renamed(f, {"a": "c9", "b": "b9", "c": "a9"}))
    return A.make(A.Op.AND, tuple(parts))


@pytest.fixture
def forgetful(monkeypatch):
    """Translations that remember no part (each part explored afresh)."""
    def translate(f: A.Formula, **options):
        monkeypatch.setattr(L, "_PARTS_MAX", 0)
        L._PARTS.clear()
        try:
            return L.ltlf_to_dfa(f, **options)
        finally:
            monkeypatch.undo()
    return translate


def _same(d1, d2):
    assert (d1.atoms, d1.initial, d1.accepting) == (d2.atoms, d2.initial, d2.accepting)
    assert d1.edges.diagram == d2.edges.diagram


@SETTINGS
@given(f=formulas(ATOMS, max_depth=3), trace=traces(tuple(f"{x}{i}" for x in ATOMS
                                                          for i in (0, 1, 9)), max_len=5))
def test_conjunction_of_renamed_copies_accepts_per_reference(f, trace):
    g = copies(f, 2)
    dfa = L.ltlf_to_dfa(g)
    assert dfa.accepts(trace) == ltlf_holds(g, trace)


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow,
          HealthCheck.function_scoped_fixture])
@given(f=formulas(ATOMS, max_depth=3), count=st.integers(2, 4))
def test_remembered_parts_give_the_same_automaton(f, count, forgetful):
    g = copies(f, count)
    L._PARTS.clear()
    first = L.ltlf_to_dfa(g)   # remembers within the translation
    second = L.ltlf_to_dfa(g)  # every part remembered from the first
    _same(first, forgetful(g))
    _same(second, first)


def test_a_remembered_part_is_its_own_automaton_over_its_atoms():
    order = ["p1", "p2", "q1", "q2"]
    one = A.always(A.implies(A.atom("p1"), A.eventually(A.atom("q1"))))
    two = renamed(one, {"p1": "p2", "q1": "q2"})
    L._PARTS.clear()
    d1, acc1 = L._minimal(one, 10 ** 6, order)
    d2, acc2 = L._minimal(two, 10 ** 6, order)
    assert len(L._PARTS) == 1  # one shape
    assert (d1.atoms, d2.atoms) == (("p1", "q1"), ("p2", "q2"))
    assert (d1.nodes, d1.roots, acc1) == (d2.nodes, d2.roots, acc2)
    L._PARTS.clear()
    fresh, acc = L._minimal(two, 10 ** 6, order)
    assert (fresh, acc) == (d2, acc2)


def test_a_part_over_its_budget_is_remembered_as_such():
    order = [f"p{i}" for i in range(16)]
    wide = A.make(A.Op.AND, tuple(A.eventually(A.atom(f"p{i}")) for i in range(8)))  # 256 states
    L._PARTS.clear()
    for _ in range(2):
        stats = L.TranslationStats()
        with pytest.raises(L._OverBudget):
            L._minimal(wide, 10 ** 6, order, budget=16, stats=stats)
        assert len(stats.progressions) == 1 and stats.progressions[0][0] >= 16
    assert len(L._PARTS) == 1
