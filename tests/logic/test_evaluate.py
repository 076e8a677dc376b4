"""Direct trace evaluators (hrspec.logic.evaluate) against the reference semantics."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings

from hrspec.logic import ast as A
from hrspec.errors import LimitExceededError
from hrspec.logic.evaluate import can_extend, holds, holds_lasso, prefix_holds, witness
from tests.oracles import ltl_holds_lasso, ltlf_holds
from tests.strategies import formulas, lassos, traces

a, b, c = A.atom("a"), A.atom("b"), A.atom("c")
E = frozenset()
SA, SB = frozenset({"a"}), frozenset({"b"})


def _drop_last(f: A.Formula) -> A.Formula:
    """``f`` with ``last`` replaced by ``false`` (its value on infinite words)."""
    return A.fold(f, lambda n, kids: A.FALSE if n.op is A.Op.LAST else
                  (A.make(n.op, kids, n.name) if kids else n))


# ---------------------------------------------------------------- holds (finite traces)

@pytest.mark.slow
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

@pytest.mark.slow
@given(formulas(max_depth=4, logic="ltl"), lassos(max_prefix=4, max_loop=4))
@settings(max_examples=800, deadline=None)
def test_holds_lasso_matches_oracle(f, uv):
    u, v = uv
    assert holds_lasso(f, u, v) == ltl_holds_lasso(f, u, v)


@pytest.mark.slow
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


# ---------------------------------------------------------------- prefix_holds

@pytest.mark.slow
@given(formulas(max_depth=4), traces(max_len=6))
@settings(max_examples=600, deadline=None)
def test_prefix_holds_matches_oracle(f, w):
    assert prefix_holds(f, w) == [ltlf_holds(f, w[:i]) for i in range(len(w) + 1)]


# ---------------------------------------------------------------- can_extend / witness

ALPHABET = [frozenset(s) for r in range(3) for s in itertools.combinations("ab", r)]


def _extendable_by_brute_force(f, w, up_to):
    """Whether some continuation over atoms {a, b} of length <= up_to satisfies f."""
    return any(ltlf_holds(f, tuple(w) + v)
               for n in range(up_to + 1) for v in itertools.product(ALPHABET, repeat=n))


@pytest.mark.slow
@given(formulas(atoms=("a", "b"), max_depth=3), traces(atoms=("a", "b"), max_len=3))
@settings(max_examples=400, deadline=None)
def test_witness_against_brute_force(f, w):
    v = witness(f, w)
    assert can_extend(f, w) == (v is not None)
    if v is not None:
        # A "yes" comes with a continuation the reference semantics accepts ...
        assert all(letter <= {"a", "b"} for letter in v)
        assert ltlf_holds(f, tuple(w) + tuple(v))
        # ... and it is a shortest one: nothing shorter works.
        assert not _extendable_by_brute_force(f, w, len(v) - 1) if v else True
    else:
        # A "no": no continuation up to length 4 satisfies the formula.
        assert not _extendable_by_brute_force(f, w, 4)


@given(formulas(atoms=("a", "b"), max_depth=3), traces(atoms=("a", "b"), max_len=3))
@settings(max_examples=300, deadline=None)
def test_can_extend_finds_every_short_extension(f, w):
    if _extendable_by_brute_force(f, w, 3):
        assert can_extend(f, w)


def test_can_extend_examples():
    ward, exit_ = A.atom("at.ward"), A.atom("at.exit")
    task = A.and_(A.always(A.not_(ward)), A.eventually(exit_))
    W, X_ = frozenset({"at.ward"}), frozenset({"at.exit"})
    assert can_extend(task, []) and can_extend(task, [E, E])
    assert not can_extend(task, [E, W])
    assert witness(task, [E]) == [X_]
    assert witness(task, [X_]) == []
    # Needs at least three more letters.
    assert witness(A.next_(A.next_(A.next_(a))), [E]) == [E, E, SA]
    # Unsatisfiable on finite traces but no contradiction in any single letter.
    assert not can_extend(A.always(A.eventually(A.and_(a, A.not_(A.LAST)))), [E])
    assert can_extend(A.always(A.eventually(A.and_(a, A.not_(A.LAST)))), [])  # G holds on ε
    assert not can_extend(A.and_(A.eventually(a), A.always(A.not_(a))), [E])
    # The empty trace: G false holds only there.
    assert witness(A.always(A.FALSE), []) == []
    assert not can_extend(A.always(A.FALSE), [E])
    # WX at the end of the trace is true, X[!] needs one more letter.
    assert witness(A.wnext(a), [E]) == [] and witness(A.next_(a), [E]) == [SA]
    # last: only the end of the trace.
    assert witness(A.and_(A.eventually(A.and_(a, A.LAST)), A.always(A.not_(b))), [SB]) is None
    assert witness(A.eventually(A.and_(a, A.LAST)), [SA, E]) == [SA]


def test_can_extend_limit():
    many = A.and_(*(A.eventually(A.and_(A.atom(f"p{i}"), A.next_(A.always(A.not_(A.atom(f"p{i}"))))))
                    for i in range(12)))
    with pytest.raises(LimitExceededError, match="max_states"):
        can_extend(many, [], max_states=50)
    with pytest.raises(ValueError):
        can_extend(a, [], max_states=0)


# ---------------------------------------------------------------- deep formulas

DEPTH = 10_000


def _deep(ctor, leaf=a, depth=DEPTH):
    f = leaf
    for _ in range(depth):
        f = ctor(f)
    return f


@pytest.mark.slow
def test_deep_formulas():
    """10,000 nested operators: no recursion limit, same answers as the oracle."""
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


@pytest.mark.slow
def test_deep_formulas_extension():
    xs = _deep(A.next_)
    assert can_extend(xs, [E] * 10) and len(witness(xs, [E] * 10)) == DEPTH - 9
    assert not can_extend(A.and_(xs, A.always(A.not_(a))), [E])
    nots = _deep(A.not_, leaf=A.eventually(a), depth=DEPTH + 1)   # = G !a
    assert not can_extend(nots, [SA]) and witness(nots, [E]) == []
    w = [SA, SB, E, SA, E]
    assert prefix_holds(_deep(A.wnext), w) == [True] * 6
    chain = a
    for i in range(DEPTH):
        chain = A.and_(b, A.next_(chain)) if i % 2 else A.or_(c, A.wnext(chain))
    assert prefix_holds(chain, w) == [ltlf_holds(chain, w[:i]) for i in range(6)]
    assert not can_extend(chain, w)      # the first letter has no b
    v = witness(chain, [])
    assert len(v) == 2 and ltlf_holds(chain, v)


def test_module_examples():
    import doctest

    import hrspec.logic.evaluate as module

    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
