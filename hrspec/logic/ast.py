"""Immutable, hash-consed formula AST shared by LTL and LTLf.

Nodes are interned: two structurally equal formulas are the same object, so
``==`` (structural) is an identity test and formulas are cheap dictionary keys.
Build formulas with the constructor functions (:func:`atom`, :func:`and_`, ...);
``And``/``Or`` are n-ary and flattened, nothing else is rewritten.
"""

from __future__ import annotations

import enum
import re
import threading
from collections.abc import Callable, Hashable, Iterable, Iterator
from typing import TypeVar

__all__ = [
    "Op",
    "Formula",
    "TRUE",
    "FALSE",
    "LAST",
    "atom",
    "not_",
    "and_",
    "or_",
    "implies",
    "iff",
    "next_",
    "wnext",
    "eventually",
    "always",
    "until",
    "release",
    "wuntil",
    "srelease",
    "make",
    "postorder",
    "fold",
    "atoms_of",
    "shape",
    "size",
    "ATOM_RE",
    "TEMPORAL_OPS",
]

ATOM_RE = re.compile(r"[a-z_][a-z0-9_.]*\Z")


class Op(enum.Enum):
    """Operators. ``NEXT`` is strong next ``X[!]`` (plain ``X`` in LTL), ``WNEXT`` weak next."""

    TRUE = "true"
    FALSE = "false"
    LAST = "last"
    ATOM = "atom"
    NOT = "!"
    AND = "&"
    OR = "|"
    IMPLIES = "->"
    IFF = "<->"
    NEXT = "X[!]"
    WNEXT = "WX"
    EVENTUALLY = "F"
    ALWAYS = "G"
    UNTIL = "U"
    RELEASE = "R"
    WUNTIL = "W"
    SRELEASE = "M"

    def __repr__(self) -> str:
        return f"Op.{self.name}"


ARITY = {
    Op.TRUE: 0, Op.FALSE: 0, Op.LAST: 0, Op.ATOM: 0,
    Op.NOT: 1, Op.NEXT: 1, Op.WNEXT: 1, Op.EVENTUALLY: 1, Op.ALWAYS: 1,
    Op.IMPLIES: 2, Op.IFF: 2, Op.UNTIL: 2, Op.RELEASE: 2, Op.WUNTIL: 2, Op.SRELEASE: 2,
}
TEMPORAL_OPS = frozenset({Op.NEXT, Op.WNEXT, Op.EVENTUALLY, Op.ALWAYS, Op.UNTIL,
                          Op.RELEASE, Op.WUNTIL, Op.SRELEASE, Op.LAST})

_TABLE: dict[tuple[Op, tuple[int, ...], str | None], Formula] = {}
_LOCK = threading.Lock()


class Formula:
    """A formula node: operator, children and (for atoms) a name.

    Do not instantiate directly; use the constructor functions, which intern.
    """

    __slots__ = ("op", "args", "name", "_hash", "_id", "__weakref__")

    op: Op
    args: tuple[Formula, ...]
    name: str | None
    _hash: int
    _id: int

    def __new__(cls, op: Op, args: tuple[Formula, ...] = (), name: str | None = None) -> Formula:
        key = (op, tuple(id(a) for a in args), name)
        node = _TABLE.get(key)
        if node is not None:
            return node
        _validate(op, args, name)
        with _LOCK:
            node = _TABLE.get(key)
            if node is None:
                node = object.__new__(cls)
                object.__setattr__(node, "op", op)
                object.__setattr__(node, "args", args)
                object.__setattr__(node, "name", name)
                object.__setattr__(node, "_hash", hash(key))
                object.__setattr__(node, "_id", len(_TABLE))
                _TABLE[key] = node
        return node

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError("Formula is immutable")

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        return self is other

    def __reduce__(self) -> tuple[type[Formula], tuple[Op, tuple[Formula, ...], str | None]]:
        return (Formula, (self.op, self.args, self.name))

    def __copy__(self) -> Formula:
        return self

    def __deepcopy__(self, memo: dict[int, object]) -> Formula:
        return self

    @property
    def uid(self) -> int:
        """Creation index of the node; unique per process, stable within a run."""
        return self._id

    def __repr__(self) -> str:
        from hrspec.logic.printer import to_str

        text = to_str(self)
        if len(text) > 200:
            text = text[:197] + "..."
        return f"Formula({text!r})"

    def __str__(self) -> str:
        from hrspec.logic.printer import to_str

        return to_str(self)

    # Python operators build formulas, for API convenience.
    def __and__(self, other: Formula) -> Formula:
        return and_(self, other)

    def __or__(self, other: Formula) -> Formula:
        return or_(self, other)

    def __invert__(self) -> Formula:
        return not_(self)

    def __rshift__(self, other: Formula) -> Formula:
        return implies(self, other)


def _validate(op: Op, args: tuple[Formula, ...], name: str | None) -> None:
    if not isinstance(op, Op):
        raise TypeError(f"not an operator: {op!r}")
    for a in args:
        if not isinstance(a, Formula):
            raise TypeError(f"formula argument expected, got {type(a).__name__}")
    if op is Op.ATOM:
        if not isinstance(name, str) or not name:
            raise ValueError("an atom needs a non-empty name")
    elif name is not None:
        raise ValueError(f"{op.name} takes no name")
    if op in (Op.AND, Op.OR):
        if len(args) < 2:
            raise ValueError(f"{op.name} needs at least two arguments")
    elif len(args) != ARITY[op]:
        raise ValueError(f"{op.name} takes {ARITY[op]} argument(s), got {len(args)}")


TRUE = Formula(Op.TRUE)
FALSE = Formula(Op.FALSE)
LAST = Formula(Op.LAST)


def atom(name: str) -> Formula:
    """The atomic proposition ``name``."""
    return Formula(Op.ATOM, (), name)


def not_(f: Formula) -> Formula:
    return Formula(Op.NOT, (f,))


def _nary(op: Op, args: Iterable[Formula]) -> Formula:
    flat: list[Formula] = []
    for a in args:
        if a.op is op:
            flat.extend(a.args)
        else:
            flat.append(a)
    if len(flat) == 1:
        return flat[0]
    if not flat:
        return TRUE if op is Op.AND else FALSE
    return Formula(op, tuple(flat))


def and_(*args: Formula) -> Formula:
    """N-ary conjunction (nested conjunctions are flattened; no argument gives ``true``)."""
    return _nary(Op.AND, args)


def or_(*args: Formula) -> Formula:
    """N-ary disjunction (nested disjunctions are flattened; no argument gives ``false``)."""
    return _nary(Op.OR, args)


def implies(a: Formula, b: Formula) -> Formula:
    return Formula(Op.IMPLIES, (a, b))


def iff(a: Formula, b: Formula) -> Formula:
    return Formula(Op.IFF, (a, b))


def next_(f: Formula) -> Formula:
    """Strong next ``X[!] f`` (plain ``X f`` in LTL)."""
    return Formula(Op.NEXT, (f,))


def wnext(f: Formula) -> Formula:
    """Weak next ``WX f``."""
    return Formula(Op.WNEXT, (f,))


def eventually(f: Formula) -> Formula:
    return Formula(Op.EVENTUALLY, (f,))


def always(f: Formula) -> Formula:
    return Formula(Op.ALWAYS, (f,))


def until(a: Formula, b: Formula) -> Formula:
    return Formula(Op.UNTIL, (a, b))


def release(a: Formula, b: Formula) -> Formula:
    return Formula(Op.RELEASE, (a, b))


def wuntil(a: Formula, b: Formula) -> Formula:
    return Formula(Op.WUNTIL, (a, b))


def srelease(a: Formula, b: Formula) -> Formula:
    return Formula(Op.SRELEASE, (a, b))


def make(op: Op, args: tuple[Formula, ...], name: str | None = None) -> Formula:
    """Rebuild a node of operator ``op`` over ``args`` (n-ary ops are flattened)."""
    if op is Op.AND:
        return and_(*args)
    if op is Op.OR:
        return or_(*args)
    return Formula(op, tuple(args), name)


def postorder(root: Formula) -> Iterator[Formula]:
    """Each distinct node of the DAG once, children before parents (no recursion)."""
    seen: set[int] = set()
    stack: list[tuple[Formula, bool]] = [(root, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            yield node
            continue
        if id(node) in seen:
            continue
        seen.add(id(node))
        stack.append((node, True))
        for child in reversed(node.args):
            if id(child) not in seen:
                stack.append((child, False))


T = TypeVar("T")


def fold(root: Formula, fn: Callable[[Formula, tuple[T, ...]], T],
         memo: dict[Formula, T] | None = None) -> T:
    """Bottom-up evaluation: ``fn(node, results_of_children)``, each node once (no recursion)."""
    results: dict[Formula, T] = {} if memo is None else memo
    for node in postorder(root):
        if node not in results:
            results[node] = fn(node, tuple(results[c] for c in node.args))
    return results[root]


def atoms_of(root: Formula) -> frozenset[str]:
    """Names of the atoms occurring in ``root``."""
    return frozenset(n.name for n in postorder(root) if n.op is Op.ATOM)  # type: ignore[misc]


def shape(root: Formula, rename: Callable[[str], Hashable]) -> tuple:
    """``root``'s DAG as a flat tuple, children first: for each distinct node, its
    operator's name, its atom's name mapped by ``rename`` (``""`` for other nodes) and its
    children's positions.  Two formulas have equal shapes exactly when one is the other
    with its atoms renamed, as far as ``rename`` tells atoms apart."""
    at: dict[int, int] = {}
    out: list[tuple[str, Hashable, tuple[int, ...]]] = []
    for node in postorder(root):
        name = node.name
        at[id(node)] = len(out)
        out.append((node.op.name, "" if name is None else rename(name),
                    tuple(at[id(c)] for c in node.args)))
    return tuple(out)


def size(root: Formula) -> int:
    """Number of distinct nodes of the formula DAG."""
    return sum(1 for _ in postorder(root))
