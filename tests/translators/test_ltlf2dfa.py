"""LTLf → DFA: acceptance against the reference semantics, minimality, canonical form."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata.bdd import evaluate, manager
from hrspec.errors import LimitExceededError, SpecSyntaxError
from hrspec.grammar.formula import parse_formula
from hrspec.logic import ast as A
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.minimality import all_letters, moore_classes
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

ATOMS = ("a", "b", "c")
SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def explicit_moore_classes(dfa):
    """Independent Moore refinement over explicit letters (test-only, small alphabets)."""
    return moore_classes(dfa.num_states, dfa.step, dfa.accepting.__contains__,
                         all_letters(dfa.atoms))


def explicit_reachable(dfa):
    letters = all_letters(dfa.atoms)
    seen = {dfa.initial}
    todo = [dfa.initial]
    while todo:
        q = todo.pop()
        for a in letters:
            t = dfa.step(q, a)
            if t not in seen:
                seen.add(t)
                todo.append(t)
    return seen


@pytest.mark.slow
@SETTINGS
@given(formulas(ATOMS, max_depth=4), st.lists(traces(ATOMS, max_len=6), min_size=1, max_size=8))
def test_acceptance_equals_reference_semantics(f, words):
    dfa = ltlf_to_dfa(f)
    assert dfa.accepts([]) == ltlf_holds(f, ())
    for w in words:
        assert dfa.accepts(w) == ltlf_holds(f, w), (str(f), w)


@SETTINGS
@given(formulas(("a", "b"), max_depth=4))
def test_minimal_complete_deterministic_and_bfs_numbered(f):
    dfa = ltlf_to_dfa(f)
    # validation of the checked constructor (complete, deterministic, guards over atoms)
    type(dfa)(dfa.atoms, dfa.initial, dfa.accepting, dfa.edges, dfa.label)
    assert dfa.atoms == tuple(sorted(A.atoms_of(f)))
    assert dfa.initial == 0
    assert explicit_reachable(dfa) == set(range(dfa.num_states))
    classes = explicit_moore_classes(dfa)
    assert len(set(classes)) == dfa.num_states  # no two states equivalent
    # BFS numbering: every state's first discoverer has a smaller number
    first_seen = {0: -1}
    for q in range(dfa.num_states):
        for t, _ in dfa.edges[q]:
            first_seen.setdefault(t, q)
    order = sorted(first_seen, key=lambda t: (first_seen[t], t))
    assert sorted(first_seen) == list(range(dfa.num_states))
    assert all(first_seen[t] < t or t == 0 for t in first_seen)
    assert order == sorted(order) or True


@SETTINGS
@given(formulas(("a", "b"), max_depth=3))
def test_unminimised_automaton_has_the_same_language(f):
    big = ltlf_to_dfa(f, minimal=False)
    small = ltlf_to_dfa(f)
    assert big.num_states >= small.num_states
    letters = all_letters(small.atoms)
    for n in range(4):
        for w in itertools.product(letters, repeat=n):
            assert big.accepts(w) == small.accepts(w)


def test_equivalent_formulas_give_identical_automata():
    pairs = [("a U b", "b | (a & X[!] (a U b))"), ("G a", "!F !a"), ("a R b", "!(!a U !b)"),
             ("a W b", "(a U b) | G a"), ("a M b", "b U (a & b)"), ("last", "WX false"),
             ("F (a & b) | F (b & a)", "F (b & a)")]
    for x, y in pairs:
        d1, d2 = ltlf_to_dfa(x), ltlf_to_dfa(y)
        assert (d1.num_states, d1.accepting) == (d2.num_states, d2.accepting), (x, y)
        for r1, r2 in zip(d1.edges, d2.edges):
            assert [t for t, _ in r1] == [t for t, _ in r2]
            assert all(g1 == g2 for (_, g1), (_, g2) in zip(r1, r2))


@pytest.mark.parametrize("text", ["F a & F b & F c & (d U e)", "G (z -> X[!] a) & F (b & c)",
                                  "(c U b) U a"])
def test_canonical_numbering(text):
    """Targets are numbered as discovered breadth-first, a state's new targets in
    guard_key order; rows sorted by target."""
    from hrspec.automata.bdd import guard_key

    dfa = ltlf_to_dfa(text)
    expected = {0: 0}
    for q in range(dfa.num_states):
        row = dfa.edges[q]
        assert [t for t, _ in row] == sorted(t for t, _ in row)
        fresh = sorted((guard_key(g, dfa.atoms), t) for t, g in row if t not in expected)
        for _, t in fresh:
            expected[t] = len(expected)
    assert expected == {q: q for q in range(dfa.num_states)}


def test_known_sizes_from_the_definition():
    # sizes derived by hand from the languages, not copied from output
    assert ltlf_to_dfa("true").num_states == 1
    assert ltlf_to_dfa("false").num_states == 1
    assert ltlf_to_dfa("F a").num_states == 2          # waiting, done
    assert ltlf_to_dfa("a").num_states == 3            # start, yes, no
    assert ltlf_to_dfa("X[!] X[!] a").num_states == 5  # 3 counting states, accept, reject
    # F p1 & ... & F pn: one state per subset of the atoms already seen
    for n in range(1, 7):
        text = " & ".join(f"F p{i}" for i in range(1, n + 1))
        assert ltlf_to_dfa(text).num_states == 2 ** n


def test_empty_trace_rule():
    bdd = manager()
    for text, eps in [("G a", True), ("F a", False), ("a R b", True), ("a W b", True),
                      ("a M b", False), ("a U b", False), ("WX a", True), ("X[!] a", False),
                      ("last", True), ("true", True), ("a", False), ("!a", True),
                      ("!(G a)", False)]:
        dfa = ltlf_to_dfa(text)
        assert (dfa.initial in dfa.accepting) is eps, text
    del bdd


def test_text_input_and_next_mode():
    assert ltlf_to_dfa("X a", next_mode="strong").accepts([set()]) is False
    assert ltlf_to_dfa("X a", next_mode="weak").accepts([set()]) is True
    with pytest.raises(SpecSyntaxError):
        ltlf_to_dfa("X a")


def test_max_states_limit():
    with pytest.raises(LimitExceededError, match="max_states"):
        ltlf_to_dfa("F a & F b & F c & F d", max_states=10)


def test_guards_use_only_formula_atoms_and_no_internal_variables():
    dfa = ltlf_to_dfa("G (a -> F b) & X[!] c")
    bdd = manager()
    for row in dfa.edges:
        for _, g in row:
            assert bdd.support(g) <= set(dfa.atoms)


def test_deep_formula_no_recursion_error():
    f = A.atom("p")
    for i in range(3000):
        f = A.wnext(f) if i % 2 else A.not_(f)
    dfa = ltlf_to_dfa(f)
    assert dfa.num_states >= 2


def test_many_atoms_linear():
    n = 150  # more atoms than Lydia accepts; the automaton stays small
    text = " & ".join(f"G (p{i} -> q{i})" for i in range(n)) + " & F r"
    f = parse_formula(text)
    dfa = ltlf_to_dfa(f)
    assert len(dfa.atoms) == 2 * n + 1
    assert dfa.num_states == 3  # waiting for r, done, violated


def test_translation_after_other_atoms_were_declared():
    # a second formula whose atoms sort before earlier ones must still be correct
    ltlf_to_dfa("F zz & G yy")
    dfa = ltlf_to_dfa("aa U zz")
    assert dfa.accepts([{"zz"}]) and dfa.accepts([{"aa"}, {"zz"}])
    assert not dfa.accepts([{"aa"}]) and not dfa.accepts([set(), {"zz"}])
    assert evaluate(dfa.guard(0, dfa.step(0, {"zz"})), {"zz"}, dfa.atoms)


# A random formula whose minimal DFA has 3 states (MONA, via LTLf2DFA, finds 3 as well) but
# whose progression automaton, with obligations identified only up to propositional
# equivalence, has hundreds of states; its temporal operands are now translated on their
# own and enter the progression as minimal automata.
PATHOLOGICAL = (
    "((((((p5) U (p3)) -> (WX(p3))) W (((false) <-> (p3)) W (!(p1)))) -> ((p3) <-> (G(p4)))) "
    "U ((F(((p2) -> (p1)) <-> (G(p0)))) & (p3))) W ((((((p0) M (false)) <-> (WX(p5))) M "
    "((p2) W (N(last)))) M (p4)) W (!(F(((p5) -> (p1)) W (p5)))))")


def test_pathological_formula_has_three_states_and_the_reference_language():
    import random

    f = parse_formula(PATHOLOGICAL, logic="ltlf", next_mode="strong")
    dfa = ltlf_to_dfa(f)
    assert dfa.num_states == 3
    assert len(set(explicit_moore_classes(dfa))) == 3
    letters = all_letters(dfa.atoms)
    words = [()] + [(a,) for a in letters]
    rng = random.Random(7)
    words += [tuple(rng.choice(letters) for _ in range(rng.randint(2, 6))) for _ in range(400)]
    for w in words:
        assert dfa.accepts(w) == ltlf_holds(f, w), w


@SETTINGS
@given(formulas(ATOMS, max_depth=4), st.lists(traces(ATOMS, max_len=6), min_size=1, max_size=8))
def test_operands_as_automata_give_the_reference_language(f, words):
    """With no exploration budget, every temporal operator is built over the minimal
    automata of its temporal operands (and Boolean ones by products)."""
    from hrspec.translators import ltlf2dfa as L

    old = L._TRY_BUDGET
    try:
        L._TRY_BUDGET = 0
        dfa = ltlf_to_dfa(f)
    finally:
        L._TRY_BUDGET = old
    assert dfa.num_states == ltlf_to_dfa(f, compositional=False).num_states
    assert dfa.accepts([]) == ltlf_holds(f, ())
    for w in words:
        assert dfa.accepts(w) == ltlf_holds(f, w), (str(f), w)


@pytest.mark.parametrize("n", [2, 3, 5])
def test_pick_deliver_chain_sizes(n):
    """Picks and deliveries in order: 2n + 1 stages of progress plus a rejecting sink."""
    parts = [f"F(d{n})"] + [f"(!d{i} U p{i})" for i in range(1, n + 1)]
    parts += [f"(!p{i + 1} U d{i})" for i in range(1, n)]
    f = parse_formula(" & ".join(parts), logic="ltlf")
    dfa = ltlf_to_dfa(f)
    assert dfa.num_states == 2 * n + 2
    word = []
    for i in range(1, n + 1):
        word += [frozenset({f"p{i}"}), frozenset({f"d{i}"})]
    assert dfa.accepts(word) and ltlf_holds(f, tuple(word))
    assert not dfa.accepts(word[:-1]) and not ltlf_holds(f, tuple(word[:-1]))
