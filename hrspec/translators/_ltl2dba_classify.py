"""Private helper of :mod:`hrspec.translators.ltl2dba`: normalisation and syntactic classes.

:func:`prepare` turns an LTL formula into the normal form the construction reads (NNF,
simplified, prefix-independent ``G F`` absorbed, ``U``/``M`` with a recurrence argument
rewritten) and rejects formulas outside the syntactic recurrence class with an
:class:`~hrspec.errors.UnsupportedFormulaError` that names the offending subformula.

Syntactic classes (Manna & Pnueli; Černá & Pelánek 2003), on NNF formulas:

* co-safety ``S1 ::= lit | S1 & S1 | S1 | S1 | X S1 | F S1 | S1 U S1 | S1 M S1``
* safety ``P1 ::= lit | P1 & P1 | P1 | P1 | X P1 | G P1 | P1 R P1 | P1 W P1``
* recurrence ``P2 ::= S1 | P1 | P2 & P2 | P2 | P2 | X P2 | G P2 | P2 R P2 | P2 W P2
  | P2 U S1 | S1 M P2``
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from hrspec.automata.bdd import manager, var
from hrspec.errors import UnsupportedFormulaError
from hrspec.logic import ast as A
from hrspec.logic.ast import FALSE, TRUE, Formula, Op
from hrspec.logic.nnf import nnf, simplify
from hrspec.logic.printer import to_str

__all__ = ["prepare", "Prepared", "COS", "SAF", "REC", "is_gf", "is_propositional", "prop_guard"]

COS, SAF, REC = 1, 2, 4
_BOOL = (Op.AND, Op.OR)
_LIT = (Op.TRUE, Op.FALSE, Op.ATOM, Op.NOT)
_MAXLEN = 160


@dataclass(frozen=True, slots=True)
class Prepared:
    """A formula in the construction's normal form.

    Parameters
    ----------
    formula : Formula
        NNF, simplified; ``U``/``M`` nodes with a non-co-safety argument rewritten.
    flags : dict
        For each node of ``formula``: a bit set of ``COS``, ``SAF``, ``REC``.
    """

    formula: Formula
    flags: dict[Formula, int]


def is_gf(f: Formula) -> bool:
    """Whether ``f`` is ``G F g`` (prefix-independent: ``X f``, ``F f``, ``G f`` equal ``f``)."""
    return f.op is Op.ALWAYS and f.args[0].op is Op.EVENTUALLY


def _show(f: Formula) -> str:
    text = to_str(f, logic="ltl")
    return text if len(text) <= _MAXLEN else text[:_MAXLEN - 3] + "..."


def _class_name(flags: int) -> str:
    if flags & COS and flags & SAF:
        return "propositional"
    if flags & COS:
        return "co-safety"
    if flags & SAF:
        return "safety"
    if flags & REC:
        return "recurrence"
    return "unsupported"


def _propositional_constants(f: Formula) -> Formula:
    """Replace each propositional subformula that is valid or unsatisfiable by its constant."""
    bdd = manager()
    guards: dict[Formula, Any] = {}

    def step(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        op = node.op
        if op is Op.ATOM:
            guards[node] = var(node.name)  # type: ignore[arg-type]
            return node
        if op is Op.TRUE or op is Op.FALSE:
            guards[node] = bdd.true if op is Op.TRUE else bdd.false
            return node
        rebuilt = A.make(op, kids, node.name) if kids != node.args else node
        if op in (Op.NOT, Op.AND, Op.OR) and all(k in guards for k in kids):
            if op is Op.NOT:
                g = ~guards[kids[0]]
            else:
                g = bdd.true if op is Op.AND else bdd.false
                for k in kids:
                    g = g & guards[k] if op is Op.AND else g | guards[k]
            if g == bdd.true:
                guards[TRUE] = bdd.true
                return TRUE
            if g == bdd.false:
                guards[FALSE] = bdd.false
                return FALSE
            guards[rebuilt] = g
        return rebuilt

    return A.fold(f, step)


def _persistence_error(sub: Formula, whole: Formula, reason: str, klass: str,
                       exact: bool) -> UnsupportedFormulaError:
    if exact:
        msg = f"{_show(sub)} has no deterministic Büchi automaton: it is a persistence property"
        if sub is not whole:
            msg += f"; ltl2dba cannot translate {_show(whole)}, which contains it"
    else:
        msg = (f"{_show(sub)} is outside the recurrence class that ltl2dba translates: "
               f"{reason}")
        if sub is not whole:
            msg += f" (in {_show(whole)})"
    err = UnsupportedFormulaError(msg)
    err.subformula = sub  # type: ignore[attr-defined]
    err.formula_class = klass  # type: ignore[attr-defined]
    return err


def is_propositional(f: Formula) -> bool:
    """Whether ``f`` has no temporal operator."""
    return all(n.op in _LIT or n.op in _BOOL for n in A.postorder(f))


def prop_guard(f: Formula) -> Any:
    """The BDD of a propositional formula."""
    bdd = manager()

    def step(node: Formula, kids: tuple) -> object:
        op = node.op
        if op is Op.ATOM:
            return var(node.name)  # type: ignore[arg-type]
        if op is Op.TRUE:
            return bdd.true
        if op is Op.FALSE:
            return bdd.false
        if op is Op.NOT:
            return ~kids[0]
        g = bdd.true if op is Op.AND else bdd.false
        for k in kids:
            g = g & k if op is Op.AND else g | k
        return g

    return A.fold(f, step)


def _absorb_into_eventually(kids: tuple[Formula, ...]) -> tuple[Formula, ...]:
    """Drop propositional disjuncts x implied by a propositional y of a disjunct F y
    (``x | F y`` is ``F y`` when x implies y; so ``G (!o -> F o)`` becomes ``G F o``)."""
    targets = [k.args[0] for k in kids
               if k.op is Op.EVENTUALLY and is_propositional(k.args[0])]
    if not targets:
        return kids
    bdd = manager()
    tg = [prop_guard(y) for y in targets]
    keep = []
    for k in kids:
        if k.op is not Op.EVENTUALLY and is_propositional(k):
            g = prop_guard(k)
            if any((g & ~t) == bdd.false for t in tg):
                continue
        keep.append(k)
    return tuple(keep)


def prepare(formula: Formula) -> Prepared:
    """Normal form and classes of an LTL formula, or an error if it is not a recurrence formula.

    Parameters
    ----------
    formula : Formula
        Any LTL formula (``last`` is rejected).

    Returns
    -------
    Prepared

    Raises
    ------
    UnsupportedFormulaError
        Naming the smallest offending subformula (of the NNF) and its class.
    """
    f = simplify(nnf(formula, "ltl"), "ltl")
    f = simplify(_propositional_constants(f), "ltl")
    classifier = _Classifier(f)
    flags = classifier.flags
    step = classifier.step
    out = A.fold(f, step)
    # Re-derive flags of the rewritten DAG (the fold above keyed some on pre-rewrite nodes).
    final: dict[Formula, int] = {}
    for node in A.postorder(out):
        fl = flags.get(node)
        if fl is None:  # pragma: no cover - every constructed node was flagged
            raise AssertionError(f"no class for {node!r}")
        final[node] = fl
    return Prepared(out, final)


class _Classifier:
    """One bottom-up pass of :func:`prepare`: rewrites a node whose operands are already
    rewritten and records the classes (``flags``) of every node it builds."""

    def __init__(self, whole: Formula) -> None:
        self.whole = whole
        self.flags: dict[Formula, int] = {}

    def step(self, node: Formula, kids: tuple[Formula, ...]) -> Formula:
        op = node.op
        if op in _LIT:
            self.flags[node] = COS | SAF | REC
            return node
        if op is Op.OR:
            kids = _absorb_into_eventually(kids)
            if len(kids) == 1:
                return kids[0]
        if op in _BOOL:
            return self._boolean(op, kids)
        if op in (Op.NEXT, Op.WNEXT, Op.EVENTUALLY, Op.ALWAYS) and is_gf(kids[0]):
            return kids[0]  # X G F g = F G F g = G G F g = G F g
        if op is Op.UNTIL and is_gf(kids[1]):
            return kids[1]  # a U G F g = G F g (prefix-independent right argument)
        if op is Op.SRELEASE and is_gf(kids[0]):
            out = A.and_(kids[0], kids[1])  # G F g M b = b U (G F g & b) = G F g & b
            self.flags[out] = REC
            return out
        if op in (Op.NEXT, Op.WNEXT):
            out = A.next_(kids[0])
            self.flags[out] = self.flags[kids[0]]
            return out
        if op is Op.EVENTUALLY:
            return self._eventually(kids[0])
        if op is Op.ALWAYS:
            out = A.always(kids[0])
            fk = self.flags[kids[0]]
            self.flags[out] = (fk & (SAF | REC)) | (REC if fk & COS else 0)
            return out
        if op in (Op.RELEASE, Op.WUNTIL):
            out = A.make(op, kids)
            fa, fb = self.flags[kids[0]], self.flags[kids[1]]
            self.flags[out] = REC | (SAF if fa & SAF and fb & SAF else 0)
            return out
        if op is Op.UNTIL:
            return self._until(kids[0], kids[1])
        if op is Op.SRELEASE:
            return self._srelease(kids[0], kids[1])
        raise UnsupportedFormulaError(  # pragma: no cover - nnf removed everything else
            f"{_show(node)}: operator {op.name} is not supported by ltl2dba")

    def _boolean(self, op: Op, kids: tuple[Formula, ...]) -> Formula:
        out = A.make(op, kids)
        if out.op not in _BOOL:  # flattened to one operand
            return out
        fl = COS | SAF | REC
        for k in kids:
            fl &= self.flags[k]
        self.flags[out] = fl
        return out

    def _eventually(self, k: Formula) -> Formula:
        out = A.eventually(k)
        fk = self.flags[k]
        if fk & COS:
            self.flags[out] = COS | REC
            return out
        inner = k.args[0] if k.op is Op.ALWAYS else None
        exact = inner is not None and is_propositional(inner)
        if fk & SAF:
            raise _persistence_error(
                out, self.whole, f"F is applied to the safety formula {_show(k)}, which makes "
                "a persistence formula (such as F G p, which has no deterministic Büchi "
                "automaton)", "persistence", exact)
        raise _persistence_error(
            out, self.whole, f"F is applied to {_show(k)}, a {_class_name(fk)} formula that "
            "is not co-safety", "beyond recurrence", False)

    def _until(self, a: Formula, b: Formula) -> Formula:
        fa, fb = self.flags[a], self.flags[b]
        if not fb & COS:
            klass = "persistence" if fb & SAF else "beyond recurrence"
            raise _persistence_error(
                A.until(a, b), self.whole,
                f"the right argument of U must be co-safety, but {_show(b)} is "
                f"{_class_name(fb)}", klass, False)
        if fa & COS:
            out = A.until(a, b)
            self.flags[out] = COS | REC
            return out
        # a U b = (a W b) & F b, with F b co-safety
        return self._split(A.wuntil(a, b), A.eventually(b), fa, fb)

    def _srelease(self, a: Formula, b: Formula) -> Formula:
        fa, fb = self.flags[a], self.flags[b]
        if not fa & COS:
            klass = "persistence" if fa & SAF else "beyond recurrence"
            raise _persistence_error(
                A.srelease(a, b), self.whole,
                f"the left argument of M must be co-safety, but {_show(a)} is "
                f"{_class_name(fa)}", klass, False)
        if fb & COS:
            out = A.srelease(a, b)
            self.flags[out] = COS | REC
            return out
        # a M b = (a R b) & F a, with F a co-safety
        return self._split(A.release(a, b), A.eventually(a), fa, fb)

    def _split(self, weak: Formula, goal: Formula, fa: int, fb: int) -> Formula:
        """``weak & goal`` for a strong operator split into its weak form and ``F``."""
        self.flags[weak] = REC | (SAF if fa & SAF and fb & SAF else 0)
        self.flags[goal] = COS | REC
        out = A.and_(weak, goal)
        self.flags[out] = REC
        return out
