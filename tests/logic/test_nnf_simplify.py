"""NNF and simplification against the reference semantics (tests/oracles)."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from hrspec.errors import UnsupportedFormulaError
from hrspec.logic import ast as A
from hrspec.logic.nnf import empty_trace_value, is_nnf, nnf, simplify
from tests.oracles import ltl_holds_lasso, ltlf_holds
from tests.strategies import formulas, lassos, traces

a, b, c = A.atom("a"), A.atom("b"), A.atom("c")
T, F_ = A.TRUE, A.FALSE
X, WX, Fe, G = A.next_, A.wnext, A.eventually, A.always
U, R, Wu, M = A.until, A.release, A.wuntil, A.srelease
NOT, AND, OR = A.not_, A.and_, A.or_


def tree_size(f: A.Formula) -> int:
    """Number of nodes of the formula as a tree (shared nodes counted each time)."""
    total, stack = 0, [f]
    while stack:
        g = stack.pop()
        total += 1
        stack.extend(g.args)
    return total


# ---------------------------------------------------------------- semantics, LTLf

@pytest.mark.slow
@given(formulas(max_depth=4), traces(max_len=5))
@settings(max_examples=500, deadline=None)
def test_nnf_preserves_ltlf(f, w):
    g = nnf(f)
    assert is_nnf(g)
    assert ltlf_holds(g, w) == ltlf_holds(f, w)


@pytest.mark.slow
@given(formulas(max_depth=4), traces(max_len=5))
@settings(max_examples=500, deadline=None)
def test_simplify_preserves_ltlf(f, w):
    g = simplify(f)
    assert ltlf_holds(g, w) == ltlf_holds(f, w)
    assert tree_size(g) <= tree_size(f)


@pytest.mark.slow
@given(formulas(max_depth=4))
@settings(max_examples=300, deadline=None)
def test_empty_trace_value_matches_oracle(f):
    assert empty_trace_value(f) == ltlf_holds(f, ())
    assert ltlf_holds(simplify(f), ()) == ltlf_holds(f, ())
    assert ltlf_holds(nnf(f), ()) == ltlf_holds(f, ())


@pytest.mark.slow
@given(formulas(max_depth=4))
@settings(max_examples=300, deadline=None)
def test_simplify_is_idempotent_and_keeps_nnf(f):
    s = simplify(f)
    assert simplify(s) is s
    n = simplify(nnf(f))
    assert is_nnf(n)
    assert nnf(n) is n


# ---------------------------------------------------------------- semantics, LTL

@pytest.mark.slow
@given(formulas(max_depth=4, logic="ltl"), lassos(max_prefix=3, max_loop=3))
@settings(max_examples=400, deadline=None)
def test_nnf_preserves_ltl(f, uv):
    u, v = uv
    g = nnf(f, "ltl")
    assert is_nnf(g)
    assert all(n.op is not A.Op.WNEXT for n in A.postorder(g))
    assert ltl_holds_lasso(g, u, v) == ltl_holds_lasso(f, u, v)


@pytest.mark.slow
@given(formulas(max_depth=4, logic="ltl"), lassos(max_prefix=3, max_loop=3))
@settings(max_examples=400, deadline=None)
def test_simplify_preserves_ltl(f, uv):
    u, v = uv
    g = simplify(f, "ltl")
    assert ltl_holds_lasso(g, u, v) == ltl_holds_lasso(f, u, v)
    assert tree_size(g) <= tree_size(f)


# ---------------------------------------------------------------- hand-derived results

NNF_CASES = [
    (NOT(NOT(a)), a),
    (NOT(AND(a, b)), OR(NOT(a), NOT(b))),
    (NOT(OR(a, NOT(b))), AND(NOT(a), b)),
    (A.implies(a, b), OR(NOT(a), b)),
    (NOT(A.implies(a, b)), AND(a, NOT(b))),
    (A.iff(a, b), OR(AND(a, b), AND(NOT(a), NOT(b)))),
    (NOT(A.iff(a, b)), OR(AND(a, NOT(b)), AND(NOT(a), b))),
    (NOT(X(a)), WX(NOT(a))),
    (NOT(WX(a)), X(NOT(a))),
    (NOT(Fe(a)), G(NOT(a))),
    (NOT(G(a)), Fe(NOT(a))),
    (NOT(U(a, b)), R(NOT(a), NOT(b))),
    (NOT(R(a, b)), U(NOT(a), NOT(b))),
    (NOT(Wu(a, b)), M(NOT(a), NOT(b))),
    (NOT(M(a, b)), Wu(NOT(a), NOT(b))),
    (NOT(A.LAST), X(T)),
    (A.LAST, A.LAST),
    (NOT(T), F_),
    (NOT(F_), T),
    (NOT(G(A.implies(a, Fe(b)))), Fe(AND(a, G(NOT(b))))),
]


@pytest.mark.parametrize("f, expected", NNF_CASES, ids=str)
def test_nnf_cases(f, expected):
    assert nnf(f) is expected


def test_nnf_ltl_weak_next_is_next():
    assert nnf(WX(a), "ltl") is X(a)
    assert nnf(NOT(WX(a)), "ltl") is X(NOT(a))
    assert nnf(NOT(X(a)), "ltl") is X(NOT(a))
    assert nnf(NOT(X(a)), "ltlf") is WX(NOT(a))


def test_last_is_rejected_in_ltl():
    with pytest.raises(UnsupportedFormulaError):
        nnf(Fe(A.LAST), "ltl")
    with pytest.raises(UnsupportedFormulaError):
        simplify(Fe(A.LAST), "ltl")
    with pytest.raises(ValueError):
        nnf(a, "ctl")  # type: ignore[arg-type]


SIMPLIFY_BOTH = [  # the same result in LTLf and LTL
    (AND(a, T), a),
    (AND(a, F_, b), F_),
    (OR(a, T), T),
    (OR(F_, a), a),
    (AND(a, b, a), AND(a, b)),
    (AND(a, NOT(a)), F_),
    (OR(NOT(b), a, b), T),
    (AND(a, OR(a, b)), a),
    (OR(b, AND(c, b)), b),
    (NOT(NOT(a)), a),
    (NOT(T), F_),
    (A.implies(F_, a), T),
    (A.implies(a, F_), NOT(a)),
    (A.implies(T, a), a),
    (A.implies(a, a), T),
    (A.iff(a, a), T),
    (A.iff(a, F_), NOT(a)),
    (A.iff(T, b), b),
    (X(F_), F_),
    (WX(T), T),
    (Fe(F_), F_),
    (G(T), T),
    (Fe(Fe(a)), Fe(a)),
    (G(G(a)), G(a)),
    (Fe(Fe(Fe(Fe(a)))), Fe(a)),
    (U(T, a), Fe(a)),
    (U(a, F_), F_),
    (R(F_, a), G(a)),
    (R(a, T), T),
    (Wu(a, T), T),
    (Wu(T, a), T),
    (Wu(a, F_), G(a)),
    (M(a, F_), F_),
    (M(F_, a), F_),
    (M(a, T), Fe(a)),
    (U(a, U(a, b)), U(a, b)),
    (U(U(a, b), b), U(a, b)),
    (R(a, R(a, b)), R(a, b)),
    (Fe(U(a, b)), Fe(b)),
    (G(R(a, b)), G(b)),
    (Fe(M(a, NOT(a))), F_),          # F (a & !a)
    (G(Wu(a, NOT(a))), T),           # G (a | !a)
    (AND(G(AND(a, T)), Fe(OR(F_, b))), AND(G(a), Fe(b))),
]


@pytest.mark.parametrize("f, expected", SIMPLIFY_BOTH, ids=str)
def test_simplify_both_logics(f, expected):
    assert simplify(f) is expected
    assert simplify(f, "ltl") is expected


SIMPLIFY_SPLIT = [  # (input, LTLf result, LTL result): rules that differ on ε / finite traces
    (U(a, T), Fe(T), T),             # a U true is false on ε
    (R(a, F_), G(F_), F_),           # a R false is true on ε
    (Fe(T), Fe(T), T),
    (G(F_), G(F_), F_),
    (X(T), X(T), T),
    (WX(F_), A.LAST, F_),
    (WX(a), WX(a), X(a)),
    (U(F_, a), a, a),                # a is false on ε
    (U(F_, G(a)), U(F_, G(a)), G(a)),  # G a is true on ε, so no rewrite in LTLf
    (U(b, b), b, b),
    (U(G(b), G(b)), U(G(b), G(b)), G(b)),
    (R(T, G(a)), G(a), G(a)),        # G a is true on ε
    (R(T, a), R(T, a), a),
    (Wu(F_, G(a)), G(a), G(a)),
    (Wu(b, b), Wu(b, b), b),
    (M(T, a), a, a),
    (M(b, b), b, b),
    (M(G(b), G(b)), M(G(b), G(b)), G(b)),
]


@pytest.mark.parametrize("f, ltlf, ltl", SIMPLIFY_SPLIT, ids=str)
def test_simplify_logic_specific(f, ltlf, ltl):
    assert simplify(f, "ltlf") is ltlf
    assert simplify(f, "ltl") is ltl


# ---------------------------------------------------------------- deep formulas

DEPTH = 10_000


def test_deep_negations():
    f = a
    for _ in range(DEPTH + 1):
        f = NOT(f)
    assert nnf(f) is NOT(a)
    assert simplify(f) is NOT(a)


def test_deep_until_chain():
    f = b
    for _ in range(DEPTH):
        f = U(a, f)
    assert simplify(f) is U(a, b)
    g = nnf(NOT(f))
    assert g.op is A.Op.RELEASE
    assert A.size(g) == DEPTH + 4  # R-chain plus !a, !b, a, b


def test_deep_mixed_chain():
    f = a
    for i in range(DEPTH):
        f = X(f) if i % 3 == 0 else (NOT(f) if i % 3 == 1 else A.implies(b, f))
    g = nnf(f)
    assert is_nnf(g)
    simplify(g)
    simplify(f, "ltl")


def test_wide_conjunction():
    atoms = [A.atom(f"p{i}") for i in range(DEPTH)]
    f = AND(*atoms, *atoms)
    assert simplify(f) is AND(*atoms)
    assert nnf(NOT(AND(*atoms))) is OR(*[NOT(p) for p in atoms])
