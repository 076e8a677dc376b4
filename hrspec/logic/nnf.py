"""Negation normal form and meaning-preserving simplification of formulas.

Both functions work for LTLf (finite traces, the empty trace included, with the
ε rule of docs/syntax.md) and for LTL (infinite words); rules that hold in only
one of the two logics are applied only under the matching ``logic``.  Both are
iterative (:func:`hrspec.logic.ast.fold`), so formulas of any depth are fine.

>>> from hrspec.grammar.formula import parse_formula
>>> str(nnf(parse_formula("!(a U X[!] b)")))
'!a R WX !b'
>>> str(simplify(parse_formula("F F (true U a) & G true")))
'F a'
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

from hrspec.errors import UnsupportedFormulaError
from hrspec.logic import ast as A
from hrspec.logic.ast import FALSE, LAST, TRUE, Formula, Op

__all__ = ["nnf", "simplify", "is_nnf", "empty_trace_value"]

Logic = Literal["ltl", "ltlf"]

# Dual of each operator under negation (finite and infinite traces alike).
_DUAL = {Op.AND: Op.OR, Op.OR: Op.AND, Op.NEXT: Op.WNEXT, Op.WNEXT: Op.NEXT,
         Op.EVENTUALLY: Op.ALWAYS, Op.ALWAYS: Op.EVENTUALLY, Op.UNTIL: Op.RELEASE,
         Op.RELEASE: Op.UNTIL, Op.WUNTIL: Op.SRELEASE, Op.SRELEASE: Op.WUNTIL}

# Truth on the empty trace of the temporal operators (docs/syntax.md).
_EMPTY_TEMPORAL = {Op.NEXT: False, Op.EVENTUALLY: False, Op.UNTIL: False, Op.SRELEASE: False,
                   Op.WNEXT: True, Op.ALWAYS: True, Op.RELEASE: True, Op.WUNTIL: True,
                   Op.LAST: True}

_NON_EMPTY = A.eventually(TRUE)   # LTLf: the trace is not empty
_EMPTY = A.always(FALSE)          # LTLf: the trace is empty


def _check_logic(logic: str) -> None:
    if logic not in ("ltl", "ltlf"):
        raise ValueError(f"logic must be 'ltl' or 'ltlf', not {logic!r}")


def _no_last(f: Formula) -> None:
    raise UnsupportedFormulaError(
        "'last' is only meaningful on finite traces (LTLf); it cannot occur in an LTL formula")


def empty_trace_value(f: Formula) -> bool:
    """Whether the empty trace ε satisfies ``f`` (the ε rule of docs/syntax.md).

    Atoms are false on ε, Boolean connectives are classical, ``X[!]``, ``F``,
    ``U``, ``M`` are false and ``WX``, ``G``, ``R``, ``W``, ``last`` are true.

    Parameters
    ----------
    f : Formula

    Returns
    -------
    bool
    """
    return A.fold(f, _eps_step)


def _eps_step(node: Formula, kids: tuple[bool, ...]) -> bool:
    op = node.op
    if op in _EMPTY_TEMPORAL:
        return _EMPTY_TEMPORAL[op]
    if op is Op.TRUE:
        return True
    if op in (Op.FALSE, Op.ATOM):
        return False
    if op is Op.NOT:
        return not kids[0]
    if op is Op.AND:
        return all(kids)
    if op is Op.OR:
        return any(kids)
    if op is Op.IMPLIES:
        return (not kids[0]) or kids[1]
    if op is Op.IFF:
        return kids[0] == kids[1]
    raise AssertionError(op)  # pragma: no cover


# ----------------------------------------------------------------------------- NNF

def nnf(f: Formula, logic: Logic = "ltlf") -> Formula:
    """Negation normal form: the same formula with ``!`` only in front of atoms.

    ``->`` and ``<->`` are eliminated; negation is pushed through the dual pairs
    ``&``/``|``, ``X[!]``/``WX``, ``F``/``G``, ``U``/``R``, ``W``/``M``; ``!true``
    is ``false``, ``!last`` is ``X[!] true``.  In ``"ltl"`` weak next is plain
    next, so every ``WX`` becomes ``X``.  The result is equivalent to ``f`` on
    every finite trace (ε included) in ``"ltlf"`` and on every infinite word in
    ``"ltl"``.

    Parameters
    ----------
    f : Formula
    logic : {"ltlf", "ltl"}

    Returns
    -------
    Formula
        In NNF (see :func:`is_nnf`); ``<->`` may duplicate subformulas, which the
        hash-consed DAG shares.

    Raises
    ------
    UnsupportedFormulaError
        If ``logic == "ltl"`` and ``f`` contains ``last``.
    """
    _check_logic(logic)
    ltl = logic == "ltl"

    def step(node: Formula, kids: tuple[tuple[Formula, Formula], ...]) -> tuple[Formula, Formula]:
        # Returns (nnf of node, nnf of !node).
        op = node.op
        if op is Op.TRUE:
            return TRUE, FALSE
        if op is Op.FALSE:
            return FALSE, TRUE
        if op is Op.ATOM:
            return node, A.not_(node)
        if op is Op.LAST:
            if ltl:
                _no_last(node)
            return LAST, A.next_(TRUE)
        if op is Op.NOT:
            pos, neg = kids[0]
            return neg, pos
        if op is Op.IMPLIES:
            (p1, n1), (p2, n2) = kids
            return A.or_(n1, p2), A.and_(p1, n2)
        if op is Op.IFF:
            (p1, n1), (p2, n2) = kids
            return (A.or_(A.and_(p1, p2), A.and_(n1, n2)),
                    A.or_(A.and_(p1, n2), A.and_(n1, p2)))
        if ltl and op is Op.WNEXT:
            op = Op.NEXT
        dual = _DUAL[op]
        if ltl and dual is Op.WNEXT:
            dual = Op.NEXT
        pos_args = tuple(k[0] for k in kids)
        neg_args = tuple(k[1] for k in kids)
        return A.make(op, pos_args), A.make(dual, neg_args)

    return A.fold(f, step)[0]


def is_nnf(f: Formula) -> bool:
    """Whether ``f`` has no ``->``/``<->`` and ``!`` only directly on atoms."""
    for node in A.postorder(f):
        if node.op in (Op.IMPLIES, Op.IFF):
            return False
        if node.op is Op.NOT and node.args[0].op is not Op.ATOM:
            return False
    return True


# ----------------------------------------------------------------------- simplify

def simplify(f: Formula, logic: Logic = "ltlf") -> Formula:
    """An equivalent, usually smaller formula.

    Applies, bottom-up and to a fixpoint at each node: constant folding
    (``a & false``, ``!true``, ``F false``, ``G true``, ``X[!] false``,
    ``WX true``, ``a U false``, ``a R true``, ...), flattening, removal of
    duplicate and complementary operands (``a & !a``), absorption
    (``a & (a | b)``), and temporal idempotence (``F F a``, ``G G a``,
    ``a U (a U b)``, ``F (a U b)``, ``G (a R b)``, ``true U a`` = ``F a``,
    ``false R a`` = ``G a``, ...).  In ``"ltlf"`` a rule is used only where it
    also holds on the empty trace (``a U true`` becomes ``F true``, which is
    false on ε, not ``true``); in ``"ltl"`` weak next becomes ``X`` and
    ``F true``, ``G false``, ``X true`` fold to constants.  Operands are never
    reordered, and an NNF formula stays in NNF.

    Parameters
    ----------
    f : Formula
    logic : {"ltlf", "ltl"}

    Returns
    -------
    Formula
        Equivalent to ``f`` on every finite trace (ε included) in ``"ltlf"``, on
        every infinite word in ``"ltl"``.

    Raises
    ------
    UnsupportedFormulaError
        If ``logic == "ltl"`` and ``f`` contains ``last``.
    """
    _check_logic(logic)
    simp = _Simplifier(logic == "ltl")
    return A.fold(f, simp.node)


class _Simplifier:
    """Local rewrite rules; ``node`` is the fold step."""

    def __init__(self, ltl: bool) -> None:
        self.ltl = ltl
        self.eps: dict[Formula, bool] = {}

    def eps_of(self, f: Formula) -> bool:
        return A.fold(f, _eps_step, self.eps)

    def node(self, node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if node.op is Op.LAST and self.ltl:
            _no_last(node)
        return self.close(A.make(node.op, kids, node.name) if kids else node)

    def close(self, current: Formula) -> Formula:
        """Rewrite the top of ``current`` (whose children are simplified) to a fixpoint."""
        while True:
            nxt = self.step(current)
            if nxt is current:
                return current
            current = nxt

    def fix(self, lhs_eps: bool, rhs: Formula) -> Formula | None:
        """``rhs`` if it may replace a formula that equals it on non-empty traces
        and has value ``lhs_eps`` on ε; None if the ε values differ (LTLf)."""
        if self.ltl or self.eps_of(rhs) == lhs_eps:
            return rhs
        if rhs is TRUE:       # lhs is false on ε
            return _NON_EMPTY
        if rhs is FALSE:      # lhs is true on ε
            return _EMPTY
        return None

    def step(self, f: Formula) -> Formula:
        """One rewrite at the top of ``f`` (``f`` itself when no rule applies)."""
        rule = _RULES.get(f.op)
        return f if rule is None else rule(self, f)

    def negation(self, f: Formula) -> Formula:
        (x,) = f.args
        if x is TRUE:
            return FALSE
        if x is FALSE:
            return TRUE
        if x.op is Op.NOT:
            return x.args[0]
        return f

    def implication(self, f: Formula) -> Formula:
        x, y = f.args
        if x is TRUE:
            return y
        if x is FALSE or y is TRUE or x is y:
            return TRUE
        if y is FALSE:
            return A.not_(x)
        return f

    def equivalence(self, f: Formula) -> Formula:
        x, y = f.args
        if x is y:
            return TRUE
        for p, q in ((x, y), (y, x)):
            if p is TRUE:
                return q
            if p is FALSE:
                return A.not_(q)
        return f

    def next_(self, f: Formula) -> Formula:
        """``X[!]`` and ``WX``."""
        op, ltl = f.op, self.ltl
        if ltl and op is Op.WNEXT:
            return A.next_(f.args[0])
        (x,) = f.args
        if x is FALSE and op is Op.NEXT:
            return FALSE
        if x is TRUE and op is Op.WNEXT:
            return TRUE
        if x is TRUE and ltl:          # X true on infinite words
            return TRUE
        if x is FALSE and ltl:         # X false on infinite words
            return FALSE
        if x is FALSE:                 # WX false is last (LTLf)
            return LAST
        return f

    def eventually(self, f: Formula) -> Formula:
        (x,) = f.args
        if x is FALSE:
            return FALSE
        if x is TRUE and self.ltl:
            return TRUE
        if x.op is Op.EVENTUALLY:                       # F F a = F a
            return x
        if x.op in (Op.UNTIL, Op.SRELEASE):             # F (a U b) = F b, F (a M b) = F (a & b)
            inner = x.args[1] if x.op is Op.UNTIL else self.close(A.and_(*x.args))
            return A.eventually(inner)
        return f

    def always(self, f: Formula) -> Formula:
        (x,) = f.args
        if x is TRUE:
            return TRUE
        if x is FALSE and self.ltl:
            return FALSE
        if x.op is Op.ALWAYS:                           # G G a = G a
            return x
        if x.op in (Op.RELEASE, Op.WUNTIL):             # G (a R b) = G b, G (a W b) = G (a | b)
            inner = x.args[1] if x.op is Op.RELEASE else self.close(A.or_(*x.args))
            return A.always(inner)
        return f

    def until(self, f: Formula) -> Formula:
        x, y = f.args
        if y is FALSE:
            return FALSE
        if x is TRUE:
            return A.eventually(y)
        if y is TRUE or x is FALSE or x is y:            # = y on non-empty traces
            return self.fix(False, y) or f
        if y.op is Op.UNTIL and y.args[0] is x:          # a U (a U b) = a U b
            return y
        if x.op is Op.UNTIL and x.args[1] is y:          # (a U b) U b = a U b
            return x
        if y.op is Op.EVENTUALLY and (x is TRUE or x is y.args[0]):
            return y
        return f

    def release(self, f: Formula) -> Formula:
        x, y = f.args
        if y is TRUE:
            return TRUE
        if x is FALSE:
            return A.always(y)
        if y is FALSE or x is TRUE or x is y:             # = y on non-empty traces
            return self.fix(True, y) or f
        if y.op is Op.RELEASE and y.args[0] is x:         # a R (a R b) = a R b
            return y
        if x.op is Op.RELEASE and x.args[1] is y:         # (a R b) R b = a R b
            return x
        return f

    def weak_until(self, f: Formula) -> Formula:
        x, y = f.args
        if y is TRUE or x is TRUE:
            return TRUE
        if y is FALSE:
            return A.always(x)
        if x is FALSE or x is y:                          # = y on non-empty traces
            return self.fix(True, y) or f
        return f

    def strong_release(self, f: Formula) -> Formula:
        x, y = f.args
        if y is FALSE or x is FALSE:
            return FALSE
        if y is TRUE:
            return A.eventually(x)
        if x is TRUE or x is y:                           # = y on non-empty traces
            return self.fix(False, y) or f
        return f

    def junction(self, f: Formula) -> Formula:
        conj = f.op is Op.AND
        unit, zero = (TRUE, FALSE) if conj else (FALSE, TRUE)
        other = Op.OR if conj else Op.AND
        out: list[Formula] = []
        seen: set[Formula] = set()
        for x in f.args:
            if x is zero:
                return zero
            if x is unit or x in seen:
                continue
            seen.add(x)
            out.append(x)
        for x in out:
            if x.op is Op.NOT and x.args[0] in seen:          # a & !a, a | !a
                return zero
        # absorption: a & (a | b) = a, a | (a & b) = a
        kept = [x for x in out if not (x.op is other and any(y in seen for y in x.args))]
        result = A.and_(*kept) if conj else A.or_(*kept)
        return result


# The rewrite rules of each operator (atoms, constants and last have none).
_RULES: dict[Op, Callable[[_Simplifier, Formula], Formula]] = {
    Op.NOT: _Simplifier.negation, Op.AND: _Simplifier.junction, Op.OR: _Simplifier.junction,
    Op.IMPLIES: _Simplifier.implication, Op.IFF: _Simplifier.equivalence,
    Op.NEXT: _Simplifier.next_, Op.WNEXT: _Simplifier.next_,
    Op.EVENTUALLY: _Simplifier.eventually, Op.ALWAYS: _Simplifier.always,
    Op.UNTIL: _Simplifier.until, Op.RELEASE: _Simplifier.release,
    Op.WUNTIL: _Simplifier.weak_until, Op.SRELEASE: _Simplifier.strong_release,
}
