"""Direct trace evaluators (hrspec.logic.evaluate) against the reference semantics."""

from __future__ import annotations

import time

import pytest
from hypothesis import given, settings

from hrspec.logic import ast as A
from hrspec.logic.evaluate import holds, holds_lasso
from tests.oracles import ltl_holds_lasso, ltlf_holds
from tests.oracles.strategies import formulas, lassos, traces

a, b, c = A.atom("a"), A.atom("b"), A.atom("c")
E = frozenset()
SA, SB = frozenset({"a"}), frozenset({"b"})


def _drop_last(f: A.Formula) -> A.Formula:
    """``f`` with ``last`` replaced by ``false`` (its value on infinite words)."""
    return A.fold(f, lambda n, kids: A.FALSE if n.op is A.Op.LAST else
                  (A.make(n.op, kids, n.name) if kids else n))


# ---------------------------------------------------------------- holds (finite traces)

@given(formulas(max_depth=4), traces(max_len=7))
@settings(max_examples=800, deadline=None)
def test_holds_matches_oracle(f, w):
    assert holds(f, w) == ltlf_holds(f, w)


@pytest.mark.parametrize("f, expected", [
    (a, False), (A.not_(a), True), (A.TRUE, True), (A.FALSE, False),
    (A.next_(A.TRUE), False), (A.eventually(A.TRUE), False), (A.until(A.TRUE, A.TRUE), False),
    (A.srelease(A.TRUE, A.TRUE), False), (A.wnext(A.FALSE), True), (A.always(A.FALSE), True),
    (A.release(A.FALSE, A.FALSE), True), (A.wuntil(A.FALSE, A.FALSE), True), (A.LAST, True),
    (A.implies(A.always(a), A.eventually(a)), False),
])
def test_empty_trace_rule(f, expected):
    assert holds(f, []) is expected
    assert ltlf_holds(f, []) is expected


def test_strong_and_weak_next_at_the_end():
    # The position after the last letter does not exist: X[!] is false there, WX true, even
    # for arguments that hold on the empty trace.
    assert not holds(A.next_(A.always(a)), [SA])
    assert holds(A.wnext(A.eventually(a)), [E])
    assert holds(A.LAST, [E]) and not holds(A.LAST, [E, E])
    assert holds(A.next_(A.LAST), [E, E])


# ---------------------------------------------------------------- holds_lasso

@given(formulas(max_depth=4, logic="ltl"), lassos(max_prefix=4, max_loop=4))
@settings(max_examples=800, deadline=None)
def test_holds_lasso_matches_oracle(f, uv):
    u, v = uv
    assert holds_lasso(f, u, v) == ltl_holds_lasso(f, u, v)


@given(formulas(max_depth=3, logic="ltlf"), lassos(max_prefix=3, max_loop=3))
@settings(max_examples=300, deadline=None)
def test_holds_lasso_last_is_false(f, uv):
    u, v = uv
    assert holds_lasso(f, u, v) == ltl_holds_lasso(_drop_last(f), u, v)


def test_holds_lasso_examples():
    gf = A.always(A.eventually(a))
    assert holds_lasso(gf, [], [E, SA])
    assert not holds_lasso(gf, [SA, SA], [E])
    assert holds_lasso(A.eventually(A.always(a)), [E, E], [SA])
    assert holds_lasso(A.next_(a), [E], [SA]) and holds_lasso(A.wnext(a), [E], [SA])
    assert not holds_lasso(A.LAST, [], [E]) and holds_lasso(A.not_(A.LAST), [], [E])
    with pytest.raises(ValueError):
        holds_lasso(a, [SA], [])


# ---------------------------------------------------------------- deep formulas

DEPTH = 10_000


def _deep(ctor, leaf=a, depth=DEPTH):
    f = leaf
    for _ in range(depth):
        f = ctor(f)
    return f


def test_deep_formulas_are_fast():
    t0 = time.perf_counter()
    xs = _deep(A.next_)                  # X[!]^10000 a
    assert not holds(xs, [SA] * 100)
    assert holds(xs, [E] * DEPTH + [SA])
    assert holds(_deep(A.wnext), [E] * 100)
    assert holds(_deep(A.not_), [E]) is False  # an even number of negations of a
    assert holds(_deep(A.not_, depth=DEPTH + 1), [E]) is True
    alt = a
    for i in range(DEPTH):
        alt = A.until(b, alt) if i % 2 else A.always(A.or_(alt, c))
    w = [SA, SB, E, SA, E]
    assert holds(alt, w) == ltlf_holds(alt, w)
    holds(alt, w * 100)  # long traces too
    assert not holds_lasso(xs, [], [E])
    assert holds_lasso(xs, [E] * 3, [E, SA])     # position 10000 is in the loop, at SA
    assert holds_lasso(alt, [SB], [SA, E]) == ltl_holds_lasso(alt, [SB], [SA, E])
    assert time.perf_counter() - t0 < 10
