"""Reference semantics of LTLf (finite traces) and LTL (lasso words).

Written from the definitions (De Giacomo & Vardi 2013 for LTLf; the standard
semantics of LTL on infinite words), by quantifying over positions.  No code
is shared with :mod:`hrspec`: formulas are only read through their ``op``,
``args`` and ``name`` fields, and operators are recognised by the *name* of
``op`` (``"AND"``, ``"UNTIL"``, ...).

The empty trace follows docs/syntax.md ("The empty trace"): on ε atoms are false, the Boolean
connectives are classical, ``X[!]``, ``F``, ``U``, ``M`` are false and ``WX``,
``G``, ``R``, ``W``, ``last``, ``true`` are true.

Evaluation is bottom-up over an explicit stack (no recursion), one truth
vector per distinct subformula, so deep formulas are fine.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

__all__ = ["ltlf_holds", "ltl_holds_lasso", "Trace", "Letter"]

Letter = frozenset[str]
Trace = Sequence[Letter]

_BOOLEAN = {"TRUE", "FALSE", "ATOM", "NOT", "AND", "OR", "IMPLIES", "IFF"}
_KNOWN = _BOOLEAN | {"LAST", "NEXT", "WNEXT", "EVENTUALLY", "ALWAYS",
                     "UNTIL", "RELEASE", "WUNTIL", "SRELEASE"}

# Truth on the empty trace of each temporal operator / constant (docs/syntax.md, "The empty trace").
_EMPTY = {"NEXT": False, "EVENTUALLY": False, "UNTIL": False, "SRELEASE": False,
          "WNEXT": True, "ALWAYS": True, "RELEASE": True, "WUNTIL": True,
          "LAST": True}


def _opname(f: Any) -> str:
    name = f.op.name
    if name not in _KNOWN:
        raise ValueError(f"oracle does not know operator {name}")
    return name


def _subformulas(root: Any) -> list[Any]:
    """Distinct nodes of ``root``, children before parents (explicit stack)."""
    order: list[Any] = []
    seen: set[int] = set()
    stack: list[tuple[Any, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        if done:
            order.append(node)
            continue
        if id(node) in seen:
            continue
        seen.add(id(node))
        stack.append((node, True))
        for child in node.args:
            if id(child) not in seen:
                stack.append((child, False))
    return order


def _boolean(name: str, node: Any, kids: list[Callable[[int], bool]],
             letter: Callable[[int], Iterable[str]], p: int) -> bool:
    if name == "TRUE":
        return True
    if name == "FALSE":
        return False
    if name == "ATOM":
        return node.name in letter(p)
    if name == "NOT":
        return not kids[0](p)
    if name == "AND":
        return all(k(p) for k in kids)
    if name == "OR":
        return any(k(p) for k in kids)
    if name == "IMPLIES":
        return (not kids[0](p)) or kids[1](p)
    if name == "IFF":
        return kids[0](p) == kids[1](p)
    raise AssertionError(name)


def _check_trace(trace: Trace) -> tuple[frozenset[str], ...]:
    letters = tuple(trace)
    for a in letters:
        if not isinstance(a, (set, frozenset)):
            raise TypeError(f"a letter is a (frozen)set of atom names, got {a!r}")
    return tuple(frozenset(a) for a in letters)


def ltlf_holds(f: Any, trace: Trace, i: int = 0) -> bool:
    """Whether the finite trace ``trace`` satisfies ``f`` at position ``i``.

    Parameters
    ----------
    f : Formula
        Any formula (all operators, ``last`` included).
    trace : sequence of frozenset of str
        Letters; a letter is the set of atoms that are true there.
    i : int
        Position, ``0 <= i <= len(trace)``; ``i == len(trace)`` evaluates the
        empty suffix, i.e. the empty-trace rule of docs/syntax.md.

    Returns
    -------
    bool
    """
    letters = _check_trace(trace)
    n = len(letters)
    if not 0 <= i <= n:
        raise ValueError(f"position {i} outside 0..{n}")
    if i == n:
        return _holds_empty(f)
    val: dict[int, list[bool]] = {}
    for node in _subformulas(f):
        name = _opname(node)
        vecs = [val[id(c)] for c in node.args]
        kids = [v.__getitem__ for v in vecs]
        row: list[bool] = []
        for p in range(n):
            if name in _BOOLEAN:
                row.append(_boolean(name, node, kids, letters.__getitem__, p))
                continue
            rng = range(p, n)  # the positions j with p <= j < n
            if name == "LAST":
                b = p + 1 == n
            elif name == "NEXT":
                b = p + 1 < n and kids[0](p + 1)
            elif name == "WNEXT":
                b = p + 1 >= n or kids[0](p + 1)
            elif name == "EVENTUALLY":
                b = any(kids[0](j) for j in rng)
            elif name == "ALWAYS":
                b = all(kids[0](j) for j in rng)
            elif name == "UNTIL":  # exists j: psi@j and phi on [p, j)
                b = any(kids[1](j) and all(kids[0](k) for k in range(p, j)) for j in rng)
            elif name == "RELEASE":  # forall j: psi@j or phi somewhere in [p, j)
                b = all(kids[1](j) or any(kids[0](k) for k in range(p, j)) for j in rng)
            elif name == "WUNTIL":  # forall j: phi@j or psi somewhere in [p, j]
                b = all(kids[0](j) or any(kids[1](k) for k in range(p, j + 1)) for j in rng)
            elif name == "SRELEASE":  # exists j: phi@j and psi on [p, j]
                b = any(kids[0](j) and all(kids[1](k) for k in range(p, j + 1)) for j in rng)
            else:  # pragma: no cover
                raise AssertionError(name)
            row.append(b)
        val[id(node)] = row
    return val[id(f)][i]


def _holds_empty(f: Any) -> bool:
    """The empty-trace rule of docs/syntax.md (compositional through Booleans)."""
    val: dict[int, bool] = {}
    for node in _subformulas(f):
        name = _opname(node)
        if name in _EMPTY:
            val[id(node)] = _EMPTY[name]
        else:
            kids = [(lambda _p, b=val[id(c)]: b) for c in node.args]  # noqa: B008
            val[id(node)] = _boolean(name, node, kids, lambda _p: (), 0)
    return val[id(f)]


def ltl_holds_lasso(f: Any, prefix: Trace, loop: Trace) -> bool:
    """Whether the infinite word ``prefix · loop^ω`` satisfies the LTL formula ``f``.

    ``NEXT`` and ``WNEXT`` are both plain next on infinite words; ``last`` has no
    meaning there and raises.

    Parameters
    ----------
    f : Formula
        An LTL formula without ``last``.
    prefix : sequence of frozenset of str
        The finite prefix u (may be empty).
    loop : sequence of frozenset of str
        The repeated part v (non-empty).

    Returns
    -------
    bool

    Raises
    ------
    ValueError
        If ``loop`` is empty or ``f`` contains ``last``.
    """
    u = _check_trace(prefix)
    v = _check_trace(loop)
    if not v:
        raise ValueError("the loop of a lasso must be non-empty")
    letters = u + v
    n = len(letters)
    start = len(u)

    def pos(p: int, k: int) -> int:
        """The canonical position of p + k on the infinite word."""
        q = p + k
        if q < n:
            return q
        return start + (q - start) % len(v)

    # Within `horizon` steps from any position every reachable position has been
    # visited, so quantifiers over k >= 0 can be cut off there.
    horizon = n + 1
    val: dict[int, list[bool]] = {}
    for node in _subformulas(f):
        name = _opname(node)
        if name == "LAST":
            raise ValueError("'last' is not an LTL operator (infinite words have no last position)")
        vecs = [val[id(c)] for c in node.args]
        kids = [v_.__getitem__ for v_ in vecs]
        row: list[bool] = []
        for p in range(n):
            if name in _BOOLEAN:
                row.append(_boolean(name, node, kids, letters.__getitem__, p))
                continue
            ks = range(horizon)
            if name in ("NEXT", "WNEXT"):
                b = kids[0](pos(p, 1))
            elif name == "EVENTUALLY":
                b = any(kids[0](pos(p, k)) for k in ks)
            elif name == "ALWAYS":
                b = all(kids[0](pos(p, k)) for k in ks)
            elif name == "UNTIL":
                b = any(kids[1](pos(p, k)) and all(kids[0](pos(p, m)) for m in range(k))
                        for k in ks)
            elif name == "RELEASE":
                b = all(kids[1](pos(p, k)) or any(kids[0](pos(p, m)) for m in range(k))
                        for k in ks)
            elif name == "WUNTIL":
                b = all(kids[0](pos(p, k)) or any(kids[1](pos(p, m)) for m in range(k + 1))
                        for k in ks)
            elif name == "SRELEASE":
                b = any(kids[0](pos(p, k)) and all(kids[1](pos(p, m)) for m in range(k + 1))
                        for k in ks)
            else:  # pragma: no cover
                raise AssertionError(name)
            row.append(b)
        val[id(node)] = row
    return val[id(f)][0]
