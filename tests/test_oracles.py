"""Sanity tests of the reference semantics in tests/oracles (hand-derived facts, docs/syntax.md)."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.logic import ast as A
from tests.oracles import ltl_holds_lasso, ltlf_holds
from tests.oracles.minimality import all_letters, moore_classes
from tests.strategies import formulas, lassos, traces

a, b, c = A.atom("a"), A.atom("b"), A.atom("c")
E = frozenset()
Aa, Bb, AB = frozenset({"a"}), frozenset({"b"}), frozenset({"a", "b"})


def W(*letters: str) -> tuple[frozenset[str], ...]:
    """A trace from strings: W("a", "", "ab") is ({a}, {}, {a, b})."""
    return tuple(frozenset(s) for s in letters)


# ---------------------------------------------------------------- LTLf, by hand

LTLF_FACTS = [
    (a, W("a"), True),
    (a, W(""), False),
    (a, W("", "a"), False),
    (A.not_(a), W(""), True),
    (A.next_(a), W("a"), False),          # strong next: no next position
    (A.wnext(a), W("a"), True),           # weak next: vacuous at the end
    (A.next_(a), W("", "a"), True),
    (A.wnext(a), W("", ""), False),
    (A.next_(A.TRUE), W(""), False),
    (A.next_(A.TRUE), W("", ""), True),
    (A.wnext(A.FALSE), W(""), True),
    (A.wnext(A.FALSE), W("", ""), False),
    (A.LAST, W(""), True),
    (A.LAST, W("", ""), False),
    (A.next_(A.LAST), W("", ""), True),
    (A.next_(A.LAST), W("", "", ""), False),
    (A.eventually(a), W("", "", "a"), True),
    (A.eventually(a), W("", "", ""), False),
    (A.always(a), W("a", "a", ""), False),
    (A.always(a), W("a", "a", "a"), True),
    (A.eventually(A.TRUE), W(""), True),
    (A.always(A.FALSE), W(""), False),
    (A.until(a, b), W("a", "a", "b"), True),
    (A.until(a, b), W("a", "a"), False),
    (A.until(a, b), W("b"), True),
    (A.until(a, b), W("", "b"), False),
    (A.until(a, b), W("a", "", "b"), False),
    (A.release(a, b), W("b", "b"), True),   # b up to the end of the trace
    (A.release(a, b), W("b", "ab", ""), True),
    (A.release(a, b), W("b", "a"), False),  # release needs a & b together
    (A.release(a, b), W("", "ab"), False),
    (A.wuntil(a, b), W("a", "a"), True),
    (A.wuntil(a, b), W("a", ""), False),
    (A.wuntil(a, b), W("a", "b", ""), True),
    (A.srelease(a, b), W("b", "ab"), True),
    (A.srelease(a, b), W("b", "b"), False),
    (A.srelease(a, b), W("a"), False),
    (A.srelease(a, b), W("ab", ""), True),
    (A.and_(a, b, c), W("abc"), True),
    (A.and_(a, b, c), W("ab"), False),
    (A.or_(a, b, c), W("c"), True),
    (A.or_(a, b, c), W(""), False),
    (A.implies(a, b), W(""), True),
    (A.implies(a, b), W("a"), False),
    (A.iff(a, b), W(""), True),
    (A.iff(a, b), W("b"), False),
    (A.always(A.implies(a, A.next_(b))), W("a", "b"), True),
    (A.always(A.implies(a, A.next_(b))), W("b", "a"), False),   # a at the end: no next
    (A.always(A.implies(a, A.wnext(b))), W("b", "a"), True),
    (A.eventually(A.and_(a, A.LAST)), W("", "a"), True),
    (A.eventually(A.and_(a, A.LAST)), W("a", ""), False),
]


@pytest.mark.parametrize("f, trace, expected", LTLF_FACTS, ids=lambda x: str(x))
def test_ltlf_hand_facts(f, trace, expected):
    assert ltlf_holds(f, trace) is expected


def test_ltlf_position_argument():
    assert ltlf_holds(a, W("", "a"), 1)
    assert not ltlf_holds(a, W("", "a"), 0)
    assert ltlf_holds(A.LAST, W("", "", ""), 2)
    # position len(trace) is the empty suffix
    assert not ltlf_holds(A.eventually(A.TRUE), W("a"), 1)
    assert ltlf_holds(A.always(A.FALSE), W("a"), 1)
    with pytest.raises(ValueError):
        ltlf_holds(a, W("a"), 2)
    with pytest.raises(ValueError):
        ltlf_holds(a, W("a"), -1)


# ---------------------------------------------------------------- the empty trace

EMPTY_TABLE = [
    (A.TRUE, True), (A.FALSE, False), (A.LAST, True), (a, False), (A.not_(a), True),
    (A.next_(A.TRUE), False), (A.wnext(A.FALSE), True),
    (A.eventually(A.TRUE), False), (A.always(A.FALSE), True),
    (A.until(A.TRUE, A.TRUE), False), (A.release(A.FALSE, A.FALSE), True),
    (A.wuntil(A.FALSE, A.FALSE), True), (A.srelease(A.TRUE, A.TRUE), False),
    (A.and_(a, A.TRUE), False), (A.or_(a, A.TRUE), True),
    (A.implies(a, b), True), (A.iff(a, b), True), (A.iff(a, A.TRUE), False),
    (A.not_(A.eventually(a)), True), (A.not_(A.always(a)), False),
    (A.not_(A.next_(a)), True), (A.not_(A.wnext(a)), False),
    (A.not_(A.LAST), False), (A.or_(A.eventually(a), A.always(b)), True),
    (A.implies(A.always(a), A.eventually(a)), False),   # valid on non-empty traces only
]


@pytest.mark.parametrize("f, expected", EMPTY_TABLE, ids=lambda x: str(x))
def test_empty_trace_table(f, expected):
    assert ltlf_holds(f, ()) is expected


@given(formulas(max_depth=3))
@settings(max_examples=150, deadline=None)
def test_empty_trace_operators_are_constants(f):
    # On ε the temporal operators do not look at their arguments.
    assert ltlf_holds(A.next_(f), ()) is False
    assert ltlf_holds(A.eventually(f), ()) is False
    assert ltlf_holds(A.until(f, f), ()) is False
    assert ltlf_holds(A.srelease(f, f), ()) is False
    assert ltlf_holds(A.wnext(f), ()) is True
    assert ltlf_holds(A.always(f), ()) is True
    assert ltlf_holds(A.release(f, f), ()) is True
    assert ltlf_holds(A.wuntil(f, f), ()) is True


def test_g_and_f_not_complementary_exhaustive():
    # G a & F !a is unsatisfiable on every finite trace over {a}, ε included.
    f = A.and_(A.always(a), A.eventually(A.not_(a)))
    for n in range(5):
        for word in itertools.product([E, Aa], repeat=n):
            assert not ltlf_holds(f, word)


# ---------------------------------------------------------------- identities, LTLf

def _equiv_ltlf(f, g, trace):
    return ltlf_holds(f, trace) == ltlf_holds(g, trace)


PHI_PSI = st.tuples(formulas(max_depth=2), formulas(max_depth=2))


@given(PHI_PSI, traces())
@settings(max_examples=300, deadline=None)
def test_ltlf_design_identities(pp, trace):
    phi, psi = pp
    assert _equiv_ltlf(A.LAST, A.wnext(A.FALSE), trace)
    assert _equiv_ltlf(A.release(phi, psi),
                       A.not_(A.until(A.not_(phi), A.not_(psi))), trace)
    assert _equiv_ltlf(A.wuntil(phi, psi),
                       A.or_(A.until(phi, psi), A.always(phi)), trace)
    assert _equiv_ltlf(A.srelease(phi, psi), A.until(psi, A.and_(phi, psi)), trace)
    assert _equiv_ltlf(A.next_(phi), A.not_(A.wnext(A.not_(phi))), trace)
    assert _equiv_ltlf(A.eventually(phi), A.until(A.TRUE, phi), trace)
    assert _equiv_ltlf(A.always(phi), A.not_(A.eventually(A.not_(phi))), trace)
    assert _equiv_ltlf(A.always(phi), A.release(A.FALSE, phi), trace)


@given(PHI_PSI, traces(min_len=1))
@settings(max_examples=300, deadline=None)
def test_ltlf_expansion_laws_on_nonempty_traces(pp, trace):
    # These unfoldings fail on ε when psi holds there, so only non-empty traces.
    phi, psi = pp
    assert _equiv_ltlf(A.until(phi, psi),
                       A.or_(psi, A.and_(phi, A.next_(A.until(phi, psi)))), trace)
    assert _equiv_ltlf(A.release(phi, psi),
                       A.and_(psi, A.or_(phi, A.wnext(A.release(phi, psi)))), trace)
    assert _equiv_ltlf(A.eventually(phi), A.or_(phi, A.next_(A.eventually(phi))), trace)
    assert _equiv_ltlf(A.always(phi), A.and_(phi, A.wnext(A.always(phi))), trace)


@given(formulas(max_depth=3), traces())
@settings(max_examples=200, deadline=None)
def test_ltlf_position_is_suffix(f, trace):
    for i in range(len(trace) + 1):
        assert ltlf_holds(f, trace, i) == ltlf_holds(f, trace[i:])


# ---------------------------------------------------------------- LTL on lassos, by hand

LTL_FACTS = [
    (A.always(A.eventually(a)), W(), W("a", ""), True),
    (A.eventually(A.always(a)), W(), W("a", ""), False),
    (A.eventually(A.always(a)), W(""), W("a"), True),
    (A.always(a), W("a", "a"), W("a", ""), False),
    (A.next_(a), W(""), W("a"), True),
    (A.wnext(a), W(""), W("a"), True),          # weak next is plain next on infinite words
    (A.next_(A.next_(a)), W(), W("a", ""), True),
    (A.next_(A.next_(a)), W(), W("", "a", ""), False),
    (A.until(a, b), W("a"), W("a"), False),     # b never comes
    (A.wuntil(a, b), W("a"), W("a"), True),
    (A.until(a, b), W("a", "a"), W("b"), True),
    (A.release(a, b), W(), W("b"), True),       # b forever
    (A.release(a, b), W("b"), W("b", ""), False),
    (A.release(a, b), W("b", "ab"), W(""), True),
    (A.srelease(a, b), W("b"), W("b"), False),
    (A.srelease(a, b), W("b", "b", "ab"), W(""), True),
    (A.eventually(A.next_(A.FALSE)), W(), W("a"), False),
    (A.always(A.wnext(A.TRUE)), W(), W("a"), True),
]


@pytest.mark.parametrize("f, u, v, expected", LTL_FACTS, ids=lambda x: str(x))
def test_ltl_hand_facts(f, u, v, expected):
    assert ltl_holds_lasso(f, u, v) is expected


def test_ltl_rejects_last_and_empty_loop():
    with pytest.raises(ValueError):
        ltl_holds_lasso(A.eventually(A.LAST), W("a"), W("a"))
    with pytest.raises(ValueError):
        ltl_holds_lasso(a, W("a"), W())


@given(formulas(max_depth=3, logic="ltl"), lassos())
@settings(max_examples=200, deadline=None)
def test_ltl_lasso_representation_does_not_matter(f, uv):
    u, v = uv
    expected = ltl_holds_lasso(f, u, v)
    assert ltl_holds_lasso(f, u + v, v) == expected            # unroll once
    assert ltl_holds_lasso(f, u, v + v) == expected            # double the loop
    assert ltl_holds_lasso(f, u + v[:1], v[1:] + v[:1]) == expected   # rotate the loop


@pytest.mark.slow
@given(st.tuples(formulas(max_depth=2, logic="ltl"), formulas(max_depth=2, logic="ltl")),
       lassos())
@settings(max_examples=300, deadline=None)
def test_ltl_identities(pp, uv):
    phi, psi = pp
    u, v = uv

    def eq(f, g):
        return ltl_holds_lasso(f, u, v) == ltl_holds_lasso(g, u, v)

    assert eq(A.release(phi, psi), A.not_(A.until(A.not_(phi), A.not_(psi))))
    assert eq(A.wuntil(phi, psi), A.or_(A.until(phi, psi), A.always(phi)))
    assert eq(A.srelease(phi, psi), A.until(psi, A.and_(phi, psi)))
    assert eq(A.next_(A.not_(phi)), A.not_(A.next_(phi)))
    assert eq(A.wnext(phi), A.next_(phi))
    assert eq(A.until(phi, psi), A.or_(psi, A.and_(phi, A.next_(A.until(phi, psi)))))
    assert eq(A.always(phi), A.not_(A.eventually(A.not_(phi))))
    assert eq(A.eventually(phi), A.until(A.TRUE, phi))


# ---------------------------------------------------------------- strategies

@pytest.mark.slow
@given(formulas(logic="ltl", max_depth=4))
@settings(max_examples=200, deadline=None)
def test_ltl_strategy_has_no_last(f):
    assert all(n.op is not A.Op.LAST for n in A.postorder(f))


def test_ltlf_strategy_covers_every_operator():
    seen: set = set()

    @given(formulas(max_depth=3))
    @settings(max_examples=400, deadline=None)
    def collect(f):
        seen.update(n.op for n in A.postorder(f))

    collect()
    assert seen == set(A.Op)


@given(traces(atoms=("p",), min_len=2, max_len=3), lassos(atoms=("p",), max_prefix=0, max_loop=2))
def test_trace_and_lasso_shapes(t, uv):
    assert 2 <= len(t) <= 3 and all(x <= {"p"} for x in t)
    u, v = uv
    assert u == () and 1 <= len(v) <= 2


def test_moore_classes_by_hand():
    # over the one atom a: 0 -a-> 1, 0 -!a-> 2; 1 and 2 both accept and loop; 3 accepts
    # nothing and loops; 4 reaches 3 or 1 as 0 reaches 2 or 1, so 4 ~ 0 only if 3 ~ 2 (no)
    step = {(0, True): 1, (0, False): 2, (1, True): 1, (1, False): 1, (2, True): 2,
            (2, False): 2, (3, True): 3, (3, False): 3, (4, True): 1, (4, False): 3}
    classes = moore_classes(5, lambda q, a: step[q, "a" in a], lambda q: q in (1, 2),
                            all_letters(("a",)))
    assert classes[1] == classes[2]
    assert len({classes[0], classes[1], classes[3], classes[4]}) == 4
    assert all_letters(("a", "b")) == [frozenset(), {"a"}, {"b"}, {"a", "b"}]
