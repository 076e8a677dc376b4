"""Algebra of symbolic DFAs: products, complement, emptiness, equivalence, fused concatenation.

Every operation works on BDD guards (no enumeration of letters) and returns a minimal,
canonically numbered DFA (see :mod:`hrspec.automata.minimize`) over the union of the
operands' atoms.  Words are sequences of letters; a letter is the set of true atoms.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Hashable, Iterable, Sequence
from typing import Literal

from hrspec.automata.bdd import Guard, manager, pick_letter
from hrspec.automata.dfa import DFA
from hrspec.automata.diagram import DiagramEdges, minimize_diagram
from hrspec.automata.diagram import product as diagram_product
from hrspec.automata.minimize import build_unchecked, minimize
from hrspec.errors import LimitExceededError

__all__ = ["product", "complement", "is_empty", "equivalent", "minimize", "concatenate",
           "accepts", "co_reachable", "ignoring", "Word"]

Word = tuple[frozenset[str], ...]
BoolOp = Literal["and", "or", "xor", "diff"]

_OPS: dict[str, Callable[[bool, bool], bool]] = {
    "and": lambda x, y: x and y,
    "or": lambda x, y: x or y,
    "xor": lambda x, y: x != y,
    "diff": lambda x, y: x and not y,
}


def accepts(a: DFA, word: Sequence[Iterable[str]]) -> bool:
    """Whether ``a`` accepts the finite word (atoms outside ``a.atoms`` are ignored)."""
    return a.accepts(word)


def _check(*autos: DFA) -> None:
    for a in autos:
        if not isinstance(a, DFA):
            raise TypeError(f"a DFA is expected, got {type(a).__name__}")


def _union_atoms(*autos: DFA) -> tuple[str, ...]:
    return tuple(sorted(set().union(*(a.atoms for a in autos))))


def _refine(parts: list[tuple[Guard, tuple]], edges: Iterable[tuple[Hashable, Guard]]
            ) -> list[tuple[Guard, tuple]]:
    """Intersect a partition of the letters with the guards of ``edges``."""
    bdd = manager()
    out = []
    edges = list(edges)
    for g, key in parts:
        for t, h in edges:
            c = g & h
            if c != bdd.false:
                out.append((c, key + (t,)))
    return out


def _build(atoms: tuple[str, ...], start: Hashable,
           successors: Callable[[Hashable], list[tuple[Guard, Hashable]]],
           accepting: Callable[[Hashable], bool], label: str,
           max_states: int = 10 ** 6) -> DFA:
    """Explore the deterministic automaton given by ``successors`` (guards partition the
    letters) from ``start`` and return it minimised."""
    bdd = manager()
    ids: dict[Hashable, int] = {start: 0}
    order = [start]
    rows = []
    i = 0
    while i < len(order):
        s = order[i]
        i += 1
        merged: dict[int, Guard] = {}
        for g, t in successors(s):
            j = ids.get(t)
            if j is None:
                if len(order) >= max_states:
                    raise LimitExceededError(f"automaton construction exceeded {max_states} states")
                j = ids[t] = len(order)
                order.append(t)
            merged[j] = merged[j] | g if j in merged else g
        rows.append(tuple(sorted(merged.items())))
    acc = frozenset(j for j, s in enumerate(order) if accepting(s))
    del bdd
    raw = build_unchecked(DFA, atoms, 0, acc, tuple(rows), label)
    return minimize(raw)


def product(a: DFA, b: DFA, op: BoolOp = "and", *, levels: Sequence[str] | None = None) -> DFA:
    """The synchronous product: accepts the words ``w`` with ``op(w ∈ a, w ∈ b)``.

    Parameters
    ----------
    a, b : DFA
    op : {"and", "or", "xor", "diff"}
        Intersection, union, symmetric difference or ``a`` minus ``b``.
    levels : sequence of str, optional
        A preferred order of the atoms in the result's transition diagram (used when the
        operands' diagrams agree with it; it changes sizes, never the result).

    Returns
    -------
    DFA
        Minimal, over the union of the atoms.
    """
    _check(a, b)
    if op not in _OPS:
        raise ValueError(f"op must be one of {sorted(_OPS)}, not {op!r}")
    f = _OPS[op]
    symbol = {"and": "&", "or": "|", "xor": "xor", "diff": "minus"}[op]
    label = f"({a.label}) {symbol} ({b.label})" if a.label or b.label else ""

    d, pairs = diagram_product(a.diagram, a.initial, b.diagram, b.initial, levels=levels)
    acc_a, acc_b = a.accepting, b.accepting
    m, accepting = minimize_diagram(
        d, 0, lambda j: f(pairs[j][0] in acc_a, pairs[j][1] in acc_b))
    return build_unchecked(DFA, _union_atoms(a, b), 0, accepting, DiagramEdges(m), label)


def complement(a: DFA) -> DFA:
    """The DFA of the complement language (ε included), same atoms and numbering."""
    _check(a)
    accepting = frozenset(range(a.num_states)) - a.accepting
    label = f"!({a.label})" if a.label else ""
    return build_unchecked(DFA, a.atoms, a.initial, accepting, a.edges, label)


def _letter(guard: Guard, atoms: tuple[str, ...]) -> frozenset[str]:
    bits = pick_letter(guard, atoms)
    assert bits is not None
    return frozenset(x for x, v in zip(atoms, bits) if v)


def is_empty(a: DFA) -> Word | None:
    """A shortest accepted word, or None when the language is empty.

    Note that the empty word ``()`` is a witness (falsy but not None): test ``is None``.
    Among shortest words, the one found uses least letters (guard_key order) first.
    """
    _check(a)
    parent: dict[int, tuple[int, Guard] | None] = {a.initial: None}
    order = [a.initial]
    i = 0
    hit = a.initial if a.initial in a.accepting else None
    while hit is None and i < len(order):
        q = order[i]
        i += 1
        for t, g in a.edges[q]:
            if t not in parent:
                parent[t] = (q, g)
                order.append(t)
                if t in a.accepting:
                    hit = t
                    break
    if hit is None:
        return None
    word: list[frozenset[str]] = []
    q = hit
    while parent[q] is not None:
        p, g = parent[q]  # type: ignore[misc]
        word.append(_letter(g, a.atoms))
        q = p
    return tuple(reversed(word))


def equivalent(a: DFA, b: DFA) -> tuple[bool, Word | None]:
    """Whether ``a`` and ``b`` accept the same words; if not, a shortest word accepted by
    exactly one of them."""
    _check(a, b)
    witness = is_empty(product(a, b, "xor"))
    return (witness is None, witness)


def concatenate(a: DFA, b: DFA) -> DFA:
    """Fused concatenation (docs/semantics.md): ``{ξ·ξ' | ξ ∈ L(a), last(ξ)·ξ' ∈ L(b)}``.

    The last letter of ξ is also the first letter read by ``b``.  ξ must be non-empty (ε has
    no last letter), so ε ∈ L(a) contributes nothing and ε ∈ L(b) never matters; the result
    never accepts ε.

    Returns
    -------
    DFA
        Determinised (subset construction on the ``b`` side) and minimal, over the union of
        the atoms.
    """
    _check(a, b)
    label = f"({a.label}) . ({b.label})" if a.label or b.label else ""
    b_init = b.edges[b.initial]

    def succ(s: tuple[int, frozenset[int]]) -> list[tuple[Guard, tuple[int, frozenset[int]]]]:
        p, runs = s
        parts = _refine([(manager().true, ())], a.edges[p])
        for r in sorted(runs):
            parts = _refine(parts, b.edges[r])
        parts = _refine(parts, b_init)
        out = []
        for g, key in parts:
            p2 = key[0]
            nxt = set(key[1:-1])
            if p2 in a.accepting:
                nxt.add(key[-1])
            out.append((g, (p2, frozenset(nxt))))
        return out

    return _build(_union_atoms(a, b), (a.initial, frozenset()), succ,
                  lambda s: bool(s[1] & b.accepting), label)


@functools.lru_cache(maxsize=1024)
def co_reachable(dfa: DFA) -> frozenset[int]:
    """States from which an accepting state is reachable: a word leads into one iff it is a
    prefix of an accepted word."""
    preds: dict[int, list[int]] = {q: [] for q in range(dfa.num_states)}
    for q, out in enumerate(dfa.edges):
        for t, _ in out:
            preds[t].append(q)
    seen = set(dfa.accepting)
    stack = list(seen)
    while stack:
        for p in preds[stack.pop()]:
            if p not in seen:
                seen.add(p)
                stack.append(p)
    return frozenset(seen)


@functools.lru_cache(maxsize=4096)
def ignoring(aut: DFA, atom: str) -> DFA:
    """The DFA that reads a letter containing ``atom`` as no letter at all: it stays where
    it is, and reads every other letter as ``aut`` does (``atom`` itself ignored)."""
    from hrspec.automata.bdd import var

    mark = var(atom)
    edges = []
    for q in range(aut.num_states):
        out: dict[int, Guard] = {t: g & ~mark for t, g in aut.edges[q]}
        out[q] = out[q] | mark if q in out else mark
        edges.append(tuple(sorted(out.items())))
    return minimize(DFA(tuple(sorted(set(aut.atoms) | {atom})), aut.initial, aut.accepting,
                        tuple(edges), aut.label))
