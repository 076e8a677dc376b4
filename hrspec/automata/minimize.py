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
from hrspec.automata.dfa import DBA, DFA, Edges, SymbolicAutomaton
from hrspec.automata.diagram import DiagramEdges, minimize_diagram, split_blocks

__all__ = ["minimize", "reachable", "canonical", "partition_refinement", "build_unchecked"]

Aut = TypeVar("Aut", bound=SymbolicAutomaton)


def build_unchecked(cls: type[Aut], atoms: tuple[str, ...], initial: int,
                    accepting: frozenset[int], edges: Edges, label: str = "") -> Aut:
    """An automaton built without re-validating it (for constructions that are complete and
    deterministic by design); equal to ``cls(atoms, initial, accepting, edges, label)``."""
    return cls.unchecked(atoms, initial, accepting, edges, label)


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


