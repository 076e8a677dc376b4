"""Minimisation of symbolic DFAs by partition refinement, and canonical state numbering.

:func:`minimize` refines on the automaton's shared transition diagram
(:func:`hrspec.automata.diagram.minimize_diagram`); the helpers below work on per-pair rows.

Two deterministic automata with the same language get the same minimal automaton with the
same numbering.  Canonical numbering: breadth-first from the initial state (number 0); the
targets a state discovers are numbered in :func:`hrspec.automata.bdd.guard_key` order of
their (merged) guards, i.e. by least satisfying letter over the sorted atoms; each row
``edges[q]`` is sorted by target number.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from typing import TypeVar

from hrspec.automata.bdd import Guard, guard_key, manager
from hrspec.automata.dfa import DBA, DFA, SymbolicAutomaton
from hrspec.automata.diagram import (Diagram, DiagramEdges, _canonical_nodes, _fresh_dfs,
                                     _merge_orders, _refine, _relabel, from_rows,
                                     minimize_diagram, split_blocks)
from hrspec.errors import LimitExceededError

__all__ = ["minimize", "reachable", "canonical", "partition_refinement", "build_unchecked",
           "minimize_unnumbered", "product_pruned"]

Aut = TypeVar("Aut", bound=SymbolicAutomaton)


def build_unchecked(cls: type[Aut], atoms: tuple[str, ...], initial: int,
                    accepting: frozenset[int], edges: tuple, label: str = "") -> Aut:
    """An automaton built without re-validating it (for constructions that are complete and
    deterministic by design); equal to ``cls(atoms, initial, accepting, edges, label)``."""
    obj = object.__new__(cls)
    object.__setattr__(obj, "atoms", atoms)
    object.__setattr__(obj, "initial", initial)
    object.__setattr__(obj, "accepting", accepting)
    object.__setattr__(obj, "edges", edges)
    object.__setattr__(obj, "label", label)
    object.__setattr__(obj, "_cache", {})
    return obj


def partition_refinement(n: int, initial: Sequence[Hashable], predecessors: Sequence[Sequence[int]],
                         signature: Callable[[int, list[int]], Hashable]) -> list[int]:
    """The coarsest partition of ``0..n-1`` that refines ``initial`` and in which states of a
    block have equal signatures.

    Parameters
    ----------
    n : int
        Number of states.
    initial : sequence
        ``initial[q]``: the class of ``q`` in the starting partition (e.g. accepting or not).
    predecessors : sequence of sequences of int
        ``predecessors[q]``: states with an edge into ``q``.
    signature : callable
        ``signature(q, block_of)``: a hashable value that depends only on ``q`` and on the
        block numbers ``block_of[t]`` of its successors ``t``.

    Returns
    -------
    list of int
        ``block_of[q]`` for every state (block numbers are arbitrary).
    """
    labels: dict[Hashable, int] = {}
    block_of = [labels.setdefault(initial[q], len(labels)) for q in range(n)]
    members: dict[int, list[int]] = {b: [] for b in labels.values()}
    for q in range(n):
        members[block_of[q]].append(q)
    sig: list[Hashable] = [None] * n
    dirty: set[int] | range = range(n)
    fresh = len(members)
    while dirty:
        touched: set[int] = set()
        for q in dirty:
            sig[q] = signature(q, block_of)
            touched.add(block_of[q])
        moved, fresh = split_blocks(members, block_of, sig, touched, fresh)
        dirty = {p for q in moved for p in predecessors[q]}
    return block_of


# --- DFA / DBA level -----------------------------------------------------------------------


def reachable(aut: Aut) -> list[int]:
    """States reachable from the initial state, in canonical BFS order (edges by guard_key)."""
    order = [aut.initial]
    seen = {aut.initial}
    i = 0
    while i < len(order):
        q = order[i]
        i += 1
        fresh = [(t, g) for t, g in aut.edges[q] if t not in seen]
        if len(fresh) > 1:
            fresh.sort(key=lambda e: guard_key(e[1], aut.atoms))
        for t, _ in fresh:
            seen.add(t)
            order.append(t)
    return order


def _quotient(aut: Aut, block_of: dict[int, int], cls: type[Aut] | None = None) -> Aut:
    """The automaton on blocks (states mapped to blocks must be mutually equivalent),
    restricted to what is reachable and canonically numbered."""
    bdd = manager()
    cls = cls or type(aut)
    atoms = aut.atoms
    rep: dict[int, int] = {}
    for q, b in block_of.items():
        rep.setdefault(b, q)
    merged_rows: dict[int, list[tuple[int, Guard]]] = {}

    def row(b: int) -> list[tuple[int, Guard]]:
        r = merged_rows.get(b)
        if r is None:
            acc: dict[int, Guard] = {}
            for t, g in aut.edges[rep[b]]:
                tb = block_of[t]
                acc[tb] = acc[tb] | g if tb in acc else g
            r = list(acc.items())
            merged_rows[b] = r
        return r

    start = block_of[aut.initial]
    new_id = {start: 0}
    order = [start]
    edges = []
    i = 0
    while i < len(order):
        b = order[i]
        i += 1
        r = row(b)
        fresh = [(tb, g) for tb, g in r if tb not in new_id]
        if len(fresh) > 1:
            fresh.sort(key=lambda e: guard_key(e[1], atoms))
        for tb, _ in fresh:
            new_id[tb] = len(order)
            order.append(tb)
        edges.append(tuple(sorted((new_id[tb], g) for tb, g in r)))
    acc_states = frozenset(new_id[b] for b in order if rep[b] in aut.accepting)
    del bdd
    return build_unchecked(cls, atoms, 0, acc_states, tuple(edges), aut.label)


def canonical(aut: Aut) -> Aut:
    """The reachable part of ``aut``, numbered canonically (no merging of states)."""
    return _quotient(aut, {q: q for q in reachable(aut)})


def minimize(aut: DFA) -> DFA:
    """The minimal DFA of the same language, canonically numbered.

    Parameters
    ----------
    aut : DFA
        A complete deterministic automaton on finite words.

    Returns
    -------
    DFA
        Only reachable states, no two equivalent; same atoms and label.
    """
    if isinstance(aut, DBA):
        raise TypeError("minimize works on DFAs (Büchi minimisation is not partition refinement)")
    d, accepting = minimize_diagram(aut.diagram, aut.initial, aut.accepting.__contains__)
    return build_unchecked(type(aut), aut.atoms, 0, accepting, DiagramEdges(d), aut.label)


def minimize_unnumbered(d: Diagram, initial: int,
                        accepting: Callable[[int], bool]) -> tuple[Diagram, frozenset[int]]:
    """The minimal automaton of ``(d, initial, accepting)`` with its initial state 0, the
    others numbered in an order that depends on the diagram's level order (not canonical:
    for intermediate automata, whose numbering nobody sees).

    Returns
    -------
    (Diagram, frozenset of int)
        The reachable, minimal diagram (same levels) and its accepting states.
    """
    n = len(d.roots)
    nodes, roots = d.nodes, d.roots
    acc = [bool(accepting(q)) for q in range(n)]
    block = [int(x) for x in acc]
    keys = [0] * len(nodes)
    table: dict = {}
    _relabel(nodes, block, keys, table)
    _refine(nodes, roots, block, keys, table)
    qnodes = list(table)
    rootkey = [keys[r] if r >= 0 else ~block[~r] for r in roots]
    rep: dict[int, int] = {}
    for q in range(n):
        rep.setdefault(block[q], q)
    new_id = {block[initial]: 0}
    order = [block[initial]]
    done: set[int] = set()
    i = 0
    while i < len(order):
        for b in _fresh_dfs(d.atoms, qnodes, rootkey[rep[order[i]]], new_id, done):
            new_id[b] = len(order)
            order.append(b)
        i += 1
    out = _canonical_nodes(d.atoms, qnodes, [rootkey[rep[b]] for b in order], new_id)
    return out, frozenset(new_id[b] for b in order if acc[rep[b]])


def _product_levels(a: Diagram, b: Diagram, levels: Sequence[str] | None
                    ) -> tuple[tuple[str, ...], Diagram]:
    """The levels of the product of ``a`` and ``b`` (as in
    :func:`hrspec.automata.diagram.product`) and ``b``, rebuilt in ``a``'s order of their
    common atoms when the two disagree."""
    if levels is not None:
        union = set(a.atoms) | set(b.atoms)
        pref = tuple(x for x in levels if x in union)
        if len(pref) == len(union) and all(
                [x for x in pref if x in d.atoms] == list(d.atoms) for d in (a, b)):
            return pref, b
    atoms = _merge_orders(a.atoms, b.atoms)
    if atoms is None:
        common = set(a.atoms) & set(b.atoms)
        ranks = iter([x for x in a.atoms if x in common])
        b = from_rows(tuple(next(ranks) if x in common else x for x in b.atoms),
                      [b.row(q) for q in range(b.num_states)])
        atoms = _merge_orders(a.atoms, b.atoms)
        if atoms is None:  # pragma: no cover - b now follows a's order
            raise AssertionError("orders still disagree")
    return atoms, b


def _absorbing(d: Diagram, accepting: frozenset[int], value: bool | None) -> set[int]:
    """The sinks of ``d`` (a state that every letter leads back to) whose acceptance is
    ``value`` (none when ``value`` is None)."""
    if value is None:
        return set()
    return {q for q, r in enumerate(d.roots) if r == ~q and (q in accepting) == value}


def product_pruned(a: Diagram, acc_a: frozenset[int], b: Diagram, acc_b: frozenset[int],
                   op: str, levels: Sequence[str] | None = None,
                   max_states: int = 10 ** 6) -> tuple[Diagram, list[bool]]:
    """The synchronous product of two automata (initial states 0) for ``op`` in
    ``{"and", "or", "xor"}``: reachable pairs, numbered as found (0 initial), and which
    accept.  A pair with a sink of either side that decides ``op`` (a rejecting sink for
    ``and``, an accepting one for ``or``) is one sink state: the product is not explored
    below it."""
    atoms, b = _product_levels(a, b, levels)
    f = {"and": lambda x, y: x and y, "or": lambda x, y: x or y,
         "xor": lambda x, y: x != y}[op]
    decided = {"and": False, "or": True}.get(op)
    dom_a = _absorbing(a, acc_a, decided)
    dom_b = _absorbing(b, acc_b, decided)
    pos = {x: i for i, x in enumerate(atoms)}
    big = len(atoms)
    alev = [pos[a.atoms[lev]] for lev, _, _ in a.nodes]
    alo = [lo for _, lo, _ in a.nodes]
    ahi = [hi for _, _, hi in a.nodes]
    blev = [pos[b.atoms[lev]] for lev, _, _ in b.nodes]
    blo = [lo for _, lo, _ in b.nodes]
    bhi = [hi for _, _, hi in b.nodes]
    table: dict[tuple[int, int, int], int] = {}
    nodes: list[tuple[int, int, int]] = []
    pairs: list[tuple[int, int] | None] = []
    pair_id: dict[tuple[int, int] | None, int] = {}
    memo: dict[tuple[int, int], int] = {}

    def state(key: tuple[int, int] | None) -> int:
        j = pair_id.get(key)
        if j is None:
            if len(pairs) >= max_states:
                raise LimitExceededError(f"automaton construction exceeded {max_states} states")
            j = pair_id[key] = len(pairs)
            pairs.append(key)
        return j

    state(None if (0 in dom_a or 0 in dom_b) else (0, 0))
    roots: list[int] = []
    i = 0
    while i < len(pairs):
        pq = pairs[i]
        i += 1
        if pq is None:
            roots.append(~pair_id[None])
            continue
        top = (a.roots[pq[0]], b.roots[pq[1]])
        stack = [top]
        while stack:
            key = stack.pop()
            if key in memo:
                continue
            u, v = key
            if (u < 0 and ~u in dom_a) or (v < 0 and ~v in dom_b):
                memo[key] = ~state(None)
                continue
            if u < 0 and v < 0:
                memo[key] = ~state((~u, ~v))
                continue
            lu = alev[u] if u >= 0 else big
            lv = blev[v] if v >= 0 else big
            if lu < lv:
                k0, k1, lev = (alo[u], v), (ahi[u], v), lu
            elif lv < lu:
                k0, k1, lev = (u, blo[v]), (u, bhi[v]), lv
            else:
                k0, k1, lev = (alo[u], blo[v]), (ahi[u], bhi[v]), lu
            r0 = memo.get(k0)
            r1 = memo.get(k1)
            if r0 is None or r1 is None:
                stack.append(key)
                if r1 is None:
                    stack.append(k1)
                if r0 is None:
                    stack.append(k0)
                continue
            if r0 == r1:
                memo[key] = r0
                continue
            t = (lev, r0, r1)
            r = table.get(t)
            if r is None:
                r = table[t] = len(nodes)
                nodes.append(t)
            memo[key] = r
        roots.append(memo[top])
    accepting = [bool(decided) if pq is None else f(pq[0] in acc_a, pq[1] in acc_b)
                 for pq in pairs]
    return Diagram.unchecked(atoms, nodes, roots), accepting
