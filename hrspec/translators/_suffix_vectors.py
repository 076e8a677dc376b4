"""The suffix vectors of a progression: which combinations of state-variable values the
suffixes of words realise (the exact care set of :mod:`hrspec.translators.ltlf2dfa`).

Every state variable of a progression stands for a property of the rest of the word, false
on the empty word, and its substitute says how its value on ``a·ξ`` follows from the letter
``a`` and the values on ``ξ``.  Read backwards, the substitutes are a deterministic
automaton over value vectors: from the all-false vector (the empty suffix), a letter maps
the vector of ``ξ`` to that of ``a·ξ``.  Its reachable vectors are exactly those some
suffix realises, so two state BDDs that agree on them denote the same suffix language:
identifying states modulo this set makes the progression explore only the minimal DFA's
states.  The set is usually small (its size is that of the reverse language's minimal
DFA), but it can be exponential, hence the limits.

Vectors are integers: bit ``p`` is the value of the state variable at position ``p`` (slot
``#s<p>``, level ``base + p`` of the manager).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["SuffixSystem", "suffix_system", "holds"]

_LEAF_LEVEL = 2 ** 31 - 1  # level CUDD reports for the constants


@dataclass(frozen=True, slots=True)
class SuffixSystem:
    """The backward automaton of a progression's state variables, restricted to the
    vectors suffixes realise.

    Attributes
    ----------
    vectors : list of int
        The realised vectors, the empty suffix's (0) first.
    steps : list of list of int
        ``steps[c][i]``: the index of the vector of ``a·ξ`` when ``ξ`` has vector ``i`` and
        ``a`` is a letter of class ``c``.
    nodes : list of (int, int, int)
        A decision diagram over the atom levels whose leaves are the letter classes
        (``~c``), children first.
    root : int
        Its root.
    """

    vectors: list[int]
    steps: list[list[int]]
    nodes: list[tuple[int, int, int]]
    root: int

    def __post_init__(self) -> None:
        if not self.vectors or self.vectors[0] != 0:
            raise ValueError("the empty suffix's vector comes first")


def suffix_system(bdd: Any, subst: dict[str, Any], natoms: int, base: int,
                  max_vectors: int, max_classes: int) -> SuffixSystem | None:
    """The vectors of the state variables' values that some suffix realises and how the
    letters map them; ``None`` when there are more than ``max_vectors`` of them or the
    substitutes split the letters into more than ``max_classes`` classes.

    Parameters
    ----------
    bdd : dd.cudd.BDD
        The manager: atoms on levels below ``natoms``, state variable ``p`` on level
        ``base + p``; its reordering is off.
    subst : dict of str to Function
        State variable name (``#s<p>``) -> its substitute (over atoms, the letter, and
        state variables, the rest of the word), for every state variable.
    """
    names = list(subst)
    funcs: dict[Any, int] = {}
    slot = [funcs.setdefault(subst[n], len(funcs)) for n in names]
    split = _letter_diagram(list(funcs), natoms, max_classes)
    if split is None:
        return None
    nodes, root, classes = split
    dst = [int(n[2:]) for n in names]
    moves = [_compile(bdd, [tup[i] for i in slot], dst, base) for tup in classes]
    del classes
    nbits = max(dst, default=0) + 1
    limit = min(max_vectors, _MAX_MOVES // max(1, len(moves)))
    if nbits * len(moves) <= _SMALL_STEPS:
        closed = _closure(bdd, moves, base, limit)
    else:
        closed = _closure_batch(bdd, moves, base, limit, nbits)
    if closed is None:
        return None
    return SuffixSystem(closed[0], closed[1], nodes, root)


_Move = tuple[int, list[tuple[int, int, int]], list[tuple[int, Any]]]


def _move(bdd: Any, move: _Move, x: int, base: int) -> int:
    """The vector of ``a·ξ`` for a letter ``a`` of ``move``'s class and ``ξ`` of vector ``x``."""
    y, lits, gens = move
    for d, s, pol in lits:
        if ((x >> s) & 1) != pol:
            y |= d
    for d, g in gens:
        if holds(g, x, base, bdd):
            y |= d
    return y


def _closure(bdd: Any, moves: list[_Move], base: int, limit: int
             ) -> tuple[list[int], list[list[int]]] | None:
    """The vectors reachable from 0 by ``moves`` (breadth first) and the steps between
    them (see :class:`SuffixSystem`); ``None`` beyond ``limit`` vectors."""
    index = {0: 0}
    order = [0]
    steps: list[list[int]] = [[] for _ in moves]
    i = 0
    while i < len(order):
        x = order[i]
        i += 1
        for m, out in zip(moves, steps):
            y = _move(bdd, m, x, base)
            j = index.get(y)
            if j is None:
                if len(order) >= limit:
                    return None
                j = index[y] = len(order)
                order.append(y)
            out.append(j)
    return order, steps


_SMALL_STEPS = 2048  # literals per vector up to which vectors are moved one by one
_MAX_MOVES = 2 * 10 ** 6  # vectors times letter classes, at most


def _closure_batch(bdd: Any, moves: list[_Move], base: int, limit: int, nbits: int
                   ) -> tuple[list[int], list[list[int]]] | None:
    """:func:`_closure` for many literals: breadth first by layers, each move applied to a
    whole layer as numpy arrays (one row per vector, one column per bit)."""
    import numpy as np  # only here: importing it costs more than most translations

    arrays = []
    for ones, lits, gens in moves:
        row = np.array([(ones >> b) & 1 for b in range(nbits)], dtype=bool)
        dst = np.array([d.bit_length() - 1 for d, _, _ in lits], dtype=np.intp)
        src = np.array([s for _, s, _ in lits], dtype=np.intp)
        pol = np.array([p for _, _, p in lits], dtype=bool)
        arrays.append((row, dst, src, ~pol, [(d.bit_length() - 1, g) for d, g in gens]))
    index = {0: 0}
    order = [0]
    rows = [np.zeros(nbits, dtype=bool)]
    steps: list[list[int]] = [[] for _ in moves]
    start = 0
    while start < len(order):
        end = len(order)
        layer = np.array(rows[start:end])
        for (row, dst, src, pol, gens), out in zip(arrays, steps):
            y = np.tile(row, (end - start, 1))
            y[:, dst] = layer[:, src] == pol
            for d, g in gens:
                y[:, d] = [holds(g, order[i], base, bdd) for i in range(start, end)]
            weights = np.packbits(y, axis=1, bitorder="little")
            for r in range(end - start):
                x = int.from_bytes(weights[r].tobytes(), "little")
                j = index.get(x)
                if j is None:
                    if len(order) >= limit:
                        return None
                    j = index[x] = len(order)
                    order.append(x)
                    rows.append(y[r])
                out.append(j)
        start = end
    return order, steps


def _letter_diagram(funcs: list[Any], natoms: int, limit: int
                    ) -> tuple[list[tuple[int, int, int]], int, list[tuple]] | None:
    """The joint split of ``funcs`` by their atom levels: a diagram whose leaves ``~c``
    are the distinct tuples of cofactors (``classes[c]``, BDDs over state variables only),
    its root, and the classes; ``None`` beyond ``limit`` classes."""
    table: dict[tuple[int, int, int], int] = {}
    nodes: list[tuple[int, int, int]] = []
    ref: dict[tuple, int] = {}
    classes: list[tuple] = []
    stack = [tuple(funcs)]
    while stack:
        tup = stack[-1]
        if tup in ref:
            stack.pop()
            continue
        top = min((u.level for u in tup), default=natoms)
        if top >= natoms:
            if len(classes) >= limit:
                return None
            ref[tup] = ~len(classes)
            classes.append(tup)
            stack.pop()
            continue
        lo, hi = _cofactors(tup, top)
        rlo, rhi = ref.get(lo), ref.get(hi)
        if rlo is None or rhi is None:
            if rhi is None:
                stack.append(hi)
            if rlo is None:
                stack.append(lo)
            continue
        stack.pop()
        if rlo == rhi:
            ref[tup] = rlo
            continue
        key = (top, rlo, rhi)
        k = table.get(key)
        if k is None:
            k = table[key] = len(nodes)
            nodes.append(key)
        ref[tup] = k
    return nodes, ref[tuple(funcs)], classes


def _cofactors(tup: tuple, top: int) -> tuple[tuple, tuple]:
    lo: list[Any] = []
    hi: list[Any] = []
    for u in tup:
        if u.level == top:
            a, b = u.low, u.high
            if u.negated:
                a, b = ~a, ~b
            lo.append(a)
            hi.append(b)
        else:
            lo.append(u)
            hi.append(u)
    return tuple(lo), tuple(hi)


def _compile(bdd: Any, gs: list[Any], dst: list[int], base: int
             ) -> tuple[int, list[tuple[int, int, int]], list[tuple[int, Any]]]:
    """One letter class's step as ``(ones, literals, general)``: the bits that are set
    whatever the vector, ``(bit mask, source position, value that leaves it clear)`` for
    substitutes that are one literal, ``(bit mask, BDD)`` for the others."""
    ones = 0
    lits: list[tuple[int, int, int]] = []
    gens: list[tuple[int, Any]] = []
    true, false = bdd.true, bdd.false
    for g, p in zip(gs, dst):
        d = 1 << p
        if g == true:
            ones |= d
        elif g == false:
            continue
        else:
            lo, hi = g.low, g.high
            if g.negated:
                lo, hi = ~lo, ~hi
            if lo == false and hi == true:
                lits.append((d, g.level - base, 0))
            elif lo == true and hi == false:
                lits.append((d, g.level - base, 1))
            else:
                gens.append((d, g))
    return ones, lits, gens


def holds(u: Any, x: int, base: int, bdd: Any) -> bool:
    """The value of ``u`` (over state variables) at vector ``x``."""
    while u.level != _LEAF_LEVEL:
        lo, hi = u.low, u.high
        if u.negated:
            lo, hi = ~lo, ~hi
        u = hi if (x >> (u.level - base)) & 1 else lo
    return u == bdd.true
