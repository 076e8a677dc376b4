"""LTL → DBA: acceptance against the reference lasso semantics, sizes, errors."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import LimitExceededError, UnsupportedFormulaError
from hrspec.grammar.formula import parse_formula
from hrspec.logic import ast as A
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.oracles.semantics import ltl_holds_lasso
from tests.strategies import cosafety, lassos, recurrence, safety

ATOMS = ("a", "b", "c")


def P(text: str) -> A.Formula:
    return parse_formula(text, logic="ltl")


def _check(f, prefix, loop):
    dba = ltl_to_dba(f)
    assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
        str(f), prefix, loop)


_SETTINGS = settings(max_examples=200, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.slow
@_SETTINGS
@given(recurrence(2), st.lists(lassos(ATOMS, 3, 3), min_size=1, max_size=8))
def test_random_recurrence_formulas_match_reference(f, words):
    dba = ltl_to_dba(f)
    for prefix, loop in words:
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            str(f), prefix, loop)


def _gf_or_response(depth: int = 1):
    """G F g, G (s -> F g) and G s with random co-safety g and safety s."""
    return st.one_of(
        cosafety(depth).map(lambda g: A.always(A.eventually(g))),
        st.tuples(safety(depth), cosafety(depth)).map(
            lambda t: A.always(A.implies(t[0], A.eventually(t[1])))),
        safety(depth).map(A.always),
        cosafety(depth),
    )


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.one_of(_gf_or_response(1), recurrence(1)), min_size=2, max_size=3),
       st.lists(lassos(ATOMS, 3, 3), min_size=1, max_size=8))
def test_random_conjunctions_match_reference(parts, words):
    """Top-level conjunctions exercise the round-robin phases."""
    f = A.and_(*parts)
    dba = ltl_to_dba(f)
    for prefix, loop in words:
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            str(f), prefix, loop)


@pytest.mark.slow
@settings(max_examples=100, deadline=None)
@given(cosafety(3), st.lists(lassos(ATOMS, 3, 3), min_size=1, max_size=8))
def test_random_cosafety_formulas_match_reference(f, words):
    for prefix, loop in words:
        _check(f, prefix, loop)


@pytest.mark.slow
@settings(max_examples=100, deadline=None)
@given(safety(3), st.lists(lassos(ATOMS, 3, 3), min_size=1, max_size=8))
def test_random_safety_formulas_match_reference(f, words):
    for prefix, loop in words:
        _check(f, prefix, loop)


NAMED = [
    "G F a", "F a", "G a", "G F a & G F b & G F c", "G (a -> F b)", "G (a -> X F b)",
    "G (a -> F b) & G (c -> F !b)", "G F a | G F b", "(G F a) W b", "a U G F b", "G F a M b",
    "(F a) R (F b)", "G (a | F b) & F c", "G (a -> X (b U c))", "X X G F (a & X b)",
    "G F a & G !b", "(a R b) W (G F c)", "G (F a & F !a)", "F a & G b & G F c",
    "G ((a & X !a) -> F c)", "!(F G !a) & G (b -> F c)", "true", "false", "a", "X a",
    "G (!a -> F a)", "G ((a & b) | F a) & G (!c -> F c)", "G (a | F (a | b))",
]


@pytest.mark.parametrize("text", NAMED)
@settings(max_examples=20, deadline=None)
@given(words=st.lists(lassos(ATOMS, 4, 4), min_size=5, max_size=10))
def test_named_formulas_match_reference(text, words):
    f = P(text)
    dba = ltl_to_dba(f)
    for prefix, loop in words:
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            text, prefix, loop)


def _all_lassos(letters, max_prefix, max_loop):
    for lp in range(max_prefix + 1):
        for prefix in itertools.product(letters, repeat=lp):
            for ll in range(1, max_loop + 1):
                for loop in itertools.product(letters, repeat=ll):
                    yield prefix, loop


@pytest.mark.parametrize("text", ["G F a & G F b", "G (a -> F b) & G F c", "(G F a) W b",
                                  "G (a -> X F b)", "(F a) R (F b)"])
def test_exhaustive_small_lassos(text):
    f = P(text)
    dba = ltl_to_dba(f)
    letters = [frozenset(s) for r in range(4) for s in itertools.combinations(ATOMS, r)]
    for prefix, loop in _all_lassos(letters, 1, 2):
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            text, prefix, loop)


# ----------------------------------------------------------------------------- sizes

@pytest.mark.parametrize("n", [1, 2, 3, 5, 8])
def test_gf_conjunction_is_round_robin(n):
    f = A.and_(*[A.always(A.eventually(A.atom(f"p{i}"))) for i in range(n)])
    dba = ltl_to_dba(f)
    # one waiting state per conjunct plus the state entered when a round completes
    # (state-based acceptance needs it: see test_state_based_gf_needs_an_extra_state)
    assert dba.num_states <= n + 1
    assert len(dba.accepting) == 1


def test_gp_has_two_states_including_sink():
    dba = ltl_to_dba(P("G p"))
    assert dba.num_states == 2
    assert len(dba.accepting) == 1


def test_fp_has_at_most_two_states():
    assert ltl_to_dba(P("F p")).num_states <= 2


def test_response_has_two_states():
    assert ltl_to_dba(P("G (r -> F g)")).num_states == 2


def test_liveness_written_as_response_is_small():
    # G (!o -> F o) is G F o; three of them need the round-robin's 3 + 1 states
    assert ltl_to_dba(P("G (!o -> F o)")).num_states == 2
    assert ltl_to_dba(P("G (!o1 -> F o1) & G (!o2 -> F o2) & G (!o3 -> F o3)")).num_states == 4


def test_gf_single_and_disjunction():
    assert ltl_to_dba(P("G F a")).num_states == 2
    assert ltl_to_dba(P("G F a | G F b")).num_states == 2


def _letters(atoms):
    return [frozenset(s) for r in range(len(atoms) + 1) for s in itertools.combinations(atoms, r)]


@pytest.mark.parametrize("text,n", [("G F a", 1), ("G F a & G F b", 2)])
def test_state_based_gf_needs_an_extra_state(text, n):
    """No state-based DBA with n states accepts G F p1 & ... & G F pn (brute force)."""
    f = P(text)
    atoms = sorted(A.atoms_of(f))
    letters = _letters(atoms)
    words = list(_all_lassos(letters, 0, 2))
    truth = [ltl_holds_lasso(f, u, v) for u, v in words]
    for delta in itertools.product(range(n), repeat=n * len(letters)):
        for acc_bits in range(1 << n):
            def accepts(u, v):
                q, seen, visits = 0, {}, []
                for letter in u:
                    q = delta[q * len(letters) + letters.index(letter)]
                while q not in seen:
                    seen[q] = len(visits)
                    hit = False
                    for letter in v:
                        q = delta[q * len(letters) + letters.index(letter)]
                        hit = hit or bool(acc_bits >> q & 1)
                    visits.append(hit)
                return any(visits[seen[q]:])
            assert any(accepts(u, v) != t for (u, v), t in zip(words, truth))
    assert ltl_to_dba(f).num_states == n + 1


def test_deterministic_output_and_bfs_numbering():
    a = ltl_to_dba(P("G (a -> F b) & G F c"))
    b = ltl_to_dba(P("G (a -> F b) & G F c"))
    assert a.initial == 0
    assert a.edges == b.edges and a.accepting == b.accepting
    # BFS: every state > 0 is first reached from a smaller state
    first = {0: -1}
    for q, out in enumerate(a.edges):
        for t, _ in out:
            first.setdefault(t, q)
    assert all(first[t] < t for t in range(1, a.num_states))


def test_atoms_are_the_formulas_atoms_sorted():
    dba = ltl_to_dba(P("G (z -> F b) & (a | !a)"))
    assert dba.atoms == ("a", "b", "z")


def test_max_states():
    f = A.and_(*[A.always(A.implies(A.atom(f"r{i}"), A.eventually(A.atom(f"g{i}"))))
                 for i in range(5)])
    with pytest.raises(LimitExceededError):
        ltl_to_dba(f, max_states=10)


def test_deep_formula_does_not_recurse():
    f = A.atom("a")
    for i in range(10_000):  # a | (c & (b & (c | (a | ...)))) nested 10^4 deep
        f = (A.and_(A.atom("b"), A.or_(A.atom("c"), f)) if i % 2
             else A.or_(A.atom("a"), A.and_(A.atom("c"), f)))
    g = A.always(A.eventually(f))
    dba = ltl_to_dba(g)
    for prefix, loop in [((), (frozenset({"a"}),)), ((), (frozenset(),)),
                         ((), (frozenset({"b", "c"}), frozenset()))]:
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(g, prefix, loop)


def test_long_next_chain():
    f = A.atom("a")
    for _ in range(300):
        f = A.next_(f)
    dba = ltl_to_dba(A.always(f))  # = X^300 G a: 300 free steps, the G a state, the sink
    assert dba.num_states == 302
    assert dba.accepts_lasso([frozenset()] * 300, [frozenset({"a"})])
    assert not dba.accepts_lasso([frozenset()] * 301, [frozenset({"a"})])


# ---------------------------------------------------------------------------- errors

@pytest.mark.parametrize("text,message", [
    ("F G p", "F G p has no deterministic Büchi automaton: it is a persistence property"),
    ("! G F p", "F G !p has no deterministic Büchi automaton: it is a persistence property"),
    ("F G (p & q)",
     "F G (p & q) has no deterministic Büchi automaton: it is a persistence property"),
])
def test_persistence_exact_message(text, message):
    with pytest.raises(UnsupportedFormulaError) as exc:
        ltl_to_dba(P(text))
    assert str(exc.value) == message


def test_persistence_inside_a_disjunction_names_the_subformula():
    with pytest.raises(UnsupportedFormulaError) as exc:
        ltl_to_dba(P("F G p | G F q"))
    assert str(exc.value).startswith(
        "F G p has no deterministic Büchi automaton: it is a persistence property")
    assert "F G p | G F q" in str(exc.value)
    assert exc.value.formula_class == "persistence"


@pytest.mark.parametrize("text,sub,klass", [
    ("F (a W b)", "F (a W b)", "persistence"),
    ("a U G b", "a U G b", "persistence"),
    ("G (a -> F (G b & F c))", "F (G b & F c)", "beyond recurrence"),
    ("(G a) M b", "G a M b", "persistence"),
])
def test_unsupported_names_subformula_and_class(text, sub, klass):
    with pytest.raises(UnsupportedFormulaError) as exc:
        ltl_to_dba(P(text))
    assert str(exc.value).startswith(sub + " is outside the recurrence class")
    assert exc.value.formula_class == klass


def test_trivial_persistence_is_not_an_error():
    assert ltl_to_dba(P("F G (p | !p)")).num_states == 1
    assert ltl_to_dba(P("F G (p & !p)")).accepting == frozenset()


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(recurrence(2), st.permutations(["x", "b", "z"]))
def test_renamed_formulas_share_one_translation(f, names):
    """The translation is cached up to an order-preserving renaming of the atoms; the result
    must equal the direct, uncached translation of the same formula, for every renaming."""
    from hrspec.translators import ltl2dba as M

    f2 = M._renamed(f, dict(zip(ATOMS, names)))
    for g in (f, f2):
        alphabet = tuple(sorted(A.atoms_of(g)))
        direct = M._translate.__wrapped__(g, alphabet, M.DEFAULT_MAX_STATES, M.to_str(g, "ltl"))
        assert ltl_to_dba(g) == direct


def test_shared_translation_with_more_than_ten_atoms():
    """The shared names must sort like the atoms also past ten of them."""
    from hrspec.translators import ltl2dba as M

    f = A.and_(*(A.always(A.eventually(A.atom(f"p{i}"))) for i in range(12)))
    alphabet = tuple(sorted(A.atoms_of(f)))
    dba = ltl_to_dba(f)
    assert dba.num_states == 13
    assert dba == M._translate.__wrapped__(f, alphabet, M.DEFAULT_MAX_STATES, M.to_str(f, "ltl"))


def test_errors_name_the_users_atoms_not_the_shared_ones():
    with pytest.raises(UnsupportedFormulaError, match="door_open"):
        ltl_to_dba(P("G F x & F G door_open"))


@pytest.mark.parametrize("bad", ["G F a", None, 3])
def test_only_formulas_are_translated(bad):
    with pytest.raises(TypeError, match="a Formula is expected") as info:
        ltl_to_dba(bad)
    assert ("parse_formula" in str(info.value)) == isinstance(bad, str)
