"""Algebra of symbolic DFAs: products, complement, emptiness, equivalence, fused and plain
concatenation; inclusion and equivalence of deterministic Büchi automata with a shortest lasso.

Every operation works on BDD guards (no enumeration of letters) and returns a minimal,
canonically numbered DFA (see :mod:`hrspec.automata.minimize`) over the union of the
operands' atoms.  Words are sequences of letters; a letter is the set of true atoms.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Hashable, Iterable, Sequence
from typing import Literal, TypeVar

from hrspec.automata.bdd import Guard, manager, pick_letter
from hrspec.automata.dfa import DBA, DFA, SymbolicAutomaton
from hrspec.automata.diagram import DiagramEdges, minimize_diagram
from hrspec.automata.diagram import product as diagram_product
from hrspec.automata.minimize import build_unchecked, minimize
from hrspec.errors import LimitExceededError

__all__ = ["product", "complement", "is_empty", "equivalent", "minimize", "concatenate",
           "concatenate_plain", "accepts", "co_reachable", "ignoring", "Word", "Lasso",
           "omega_difference", "omega_equivalent", "MAX_LASSO_SEARCH"]

Word = tuple[frozenset[str], ...]
Lasso = tuple[Word, Word]
BoolOp = Literal["and", "or", "xor", "diff"]
_State = TypeVar("_State", bound=Hashable)  # a state of an automaton being explored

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


def _union_atoms(*autos: SymbolicAutomaton) -> tuple[str, ...]:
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


def _build(atoms: tuple[str, ...], start: _State,
           successors: Callable[[_State], list[tuple[Guard, _State]]],
           accepting: Callable[[_State], bool], label: str,
           max_states: int = 10 ** 6) -> DFA:
    """Explore the deterministic automaton given by ``successors`` (guards partition the
    letters) from ``start`` and return it minimised."""
    bdd = manager()
    ids: dict[_State, int] = {start: 0}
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


def concatenate(a: DFA, b: DFA, *, max_states: int = 10 ** 6) -> DFA:
    """Fused concatenation (docs/semantics.md): ``{ξ·ξ' | ξ ∈ L(a), last(ξ)·ξ' ∈ L(b)}``.

    The last letter of ξ is also the first letter read by ``b``.  ξ must be non-empty (ε has
    no last letter), so ε ∈ L(a) contributes nothing and ε ∈ L(b) never matters; the result
    never accepts ε. More than ``max_states`` states before minimisation raise
    :class:`hrspec.errors.LimitExceededError`.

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

    start: tuple[int, frozenset[int]] = (a.initial, frozenset())
    return _build(_union_atoms(a, b), start, succ,
                  lambda s: bool(s[1] & b.accepting), label, max_states)


def concatenate_plain(a: DFA, b: DFA, *, max_states: int = 10 ** 6) -> DFA:
    """Ordinary concatenation: ``{ξ·ξ' | ξ ∈ L(a), ξ' ∈ L(b)}`` (ε allowed on either side).

    Returns
    -------
    DFA
        Determinised (subset construction on the ``b`` side) and minimal, over the union of
        the atoms; more than ``max_states`` states before minimisation raise
        :class:`hrspec.errors.LimitExceededError`.
    """
    _check(a, b)
    label = f"({a.label}) ; ({b.label})" if a.label or b.label else ""

    def start(p: int, runs: frozenset[int]) -> tuple[int, frozenset[int]]:
        return (p, runs | {b.initial}) if p in a.accepting else (p, runs)

    def succ(s: tuple[int, frozenset[int]]) -> list[tuple[Guard, tuple[int, frozenset[int]]]]:
        p, runs = s
        parts = _refine([(manager().true, ())], a.edges[p])
        for r in sorted(runs):
            parts = _refine(parts, b.edges[r])
        return [(g, start(key[0], frozenset(key[1:]))) for g, key in parts]

    return _build(_union_atoms(a, b), start(a.initial, frozenset()), succ,
                  lambda s: bool(s[1] & b.accepting), label, max_states)


def co_reachable(dfa: DFA) -> frozenset[int]:
    """States from which an accepting state is reachable: a word leads into one iff it is a
    prefix of an accepted word (:meth:`~hrspec.automata.dfa.SymbolicAutomaton.co_reachable`,
    kept by the automaton)."""
    return dfa.co_reachable()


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


# ---------------------------------------------------------------- Büchi inclusion, equivalence

#: The most loop behaviours the search for a shortest lasso explores; beyond it the lasso
#: found along a cycle of the product is returned (a difference, not always a shortest one).
MAX_LASSO_SEARCH = 20_000
#: The most classes of letters (letters no guard of either automaton tells apart) that the
#: search for a shortest lasso works with; beyond it, the same fallback.
MAX_LETTER_CLASSES = 256


class _Product:
    """The reachable part of the synchronous product of two DBAs, in breadth-first order
    (``pairs[j]``; ``rows[j]`` its ``(guard, successor)`` edges; ``tree[j]`` the BFS parent
    and guard), so the tree path to a pair is a shortest word leading there."""

    __slots__ = ("pairs", "rows", "tree", "dist", "atoms")

    def __init__(self, a: DBA, b: DBA, max_states: int) -> None:
        self.atoms = _union_atoms(a, b)
        start = (a.initial, b.initial)
        index = {start: 0}
        self.pairs, self.rows = [start], []
        self.tree: list[tuple[int, Guard] | None] = [None]
        self.dist = [0]
        i = 0
        while i < len(self.pairs):
            p, q = self.pairs[i]
            row = []
            for g, (p2, q2) in _refine(_refine([(manager().true, ())], a.edges[p]), b.edges[q]):
                j = index.get((p2, q2))
                if j is None:
                    if len(self.pairs) >= max_states:
                        raise LimitExceededError(f"the product of the two automata exceeded "
                                                 f"{max_states} states")
                    j = index[(p2, q2)] = len(self.pairs)
                    self.pairs.append((p2, q2))
                    self.tree.append((i, g))
                    self.dist.append(self.dist[i] + 1)
                row.append((g, j))
            self.rows.append(row)
            i += 1

    def prefix(self, j: int) -> Word:
        """A shortest word leading to pair ``j``."""
        out = []
        while self.tree[j] is not None:
            j, g = self.tree[j]  # type: ignore[misc]
            out.append(_letter(g, self.atoms))
        return tuple(reversed(out))


def _shortest_cycle(prod: _Product, t: int, allowed: Callable[[int], bool]) -> list[Guard] | None:
    """The guards of a shortest cycle from pair ``t`` back to it through allowed pairs."""
    parent: dict[int, tuple[int, Guard]] = {}
    queue, k = [t], 0
    while k < len(queue):
        i = queue[k]
        k += 1
        for g, j in prod.rows[i]:
            if not allowed(j) or j in parent:
                continue
            parent[j] = (i, g)
            if j == t:
                guards = []
                while True:
                    i, g = parent[j]
                    guards.append(g)
                    if i == t:
                        return guards[::-1]
                    j = i
            queue.append(j)
    return None


def _cycle_witness(prod: _Product, good: Callable[[int], bool], allowed: Callable[[int], bool]
                   ) -> tuple[int, Lasso] | None:
    """``(length, lasso)`` of a short lasso whose run loops through a good pair and only
    allowed pairs; None when there is none."""
    best: tuple[int, int, list[Guard]] | None = None
    for t in range(len(prod.pairs)):  # breadth-first order: dist never decreases
        if best is not None and prod.dist[t] + 1 >= best[0]:
            break
        if good(t) and allowed(t):
            cycle = _shortest_cycle(prod, t, allowed)
            if cycle is not None and (best is None or prod.dist[t] + len(cycle) < best[0]):
                best = (prod.dist[t] + len(cycle), t, cycle)
    if best is None:
        return None
    loop = tuple(_letter(g, prod.atoms) for g in best[2])
    return best[0], (prod.prefix(best[1]), loop)


def _letter_classes(a: DBA, b: DBA, atoms: tuple[str, ...]) -> list[frozenset[str]] | None:
    """One letter of each class of letters that no guard of ``a`` or ``b`` tells apart (in
    the order of their least letters), or None beyond :data:`MAX_LETTER_CLASSES`."""
    parts: list[tuple[Guard, tuple]] = [(manager().true, ())]
    for aut in (a, b):
        for q in range(aut.num_states):
            guards = [(0, g) for _, g in aut.edges[q]]
            parts = [(g, ()) for g, _ in _refine(parts, guards)]
            if len(parts) > MAX_LETTER_CLASSES:
                return None
    return sorted((_letter(g, atoms) for g, _ in parts),
                  key=lambda x: tuple(v in x for v in atoms))


def _infinitely_often(f: tuple[tuple[int, bool], ...], p: int) -> bool:
    """Whether the run from ``p`` reading the loop again and again (``f[p]``: the state after
    one loop from ``p`` and whether it passed an accepting state) accepts."""
    seen: dict[int, int] = {}
    flags: list[bool] = []
    while p not in seen:
        seen[p] = len(flags)
        p, hit = f[p]
        flags.append(hit)
    return any(flags[seen[p]:])


def _loop_search(a: DBA, b: DBA, prod: _Product, want: Callable[[bool, bool], bool],
                 bound: tuple[int, Lasso]) -> tuple[int, Lasso]:
    """A lasso ``u v^ω`` with ``want(a accepts, b accepts)`` and the fewest letters in u·v,
    if shorter than ``bound`` (else ``bound``): breadth-first over the loops v, identified
    by what one round of v does from every state of ``a`` and of ``b``."""
    letters = _letter_classes(a, b, prod.atoms)
    if letters is None:
        return bound
    best_len, best = bound
    key = (tuple((p, False) for p in range(a.num_states)),
           tuple((q, False) for q in range(b.num_states)))
    frontier: list[tuple[tuple, Word]] = [(key, ())]
    seen = {key}
    m = 0
    while frontier and m + 1 < best_len:
        m += 1
        nxt = []
        for (fa, fb), loop in frontier:
            for x in letters:
                k2 = (_extend(a, fa, x), _extend(b, fb, x))
                if k2 in seen:
                    continue
                if len(seen) >= MAX_LASSO_SEARCH:
                    return best_len, best
                seen.add(k2)
                nxt.append((k2, loop + (x,)))
                for j, (p, q) in enumerate(prod.pairs):
                    if prod.dist[j] + m >= best_len:
                        break
                    if want(_infinitely_often(k2[0], p), _infinitely_often(k2[1], q)):
                        best_len, best = prod.dist[j] + m, (prod.prefix(j), loop + (x,))
                        break
        frontier = nxt
    return best_len, best


def _extend(aut: DBA, f: tuple[tuple[int, bool], ...], letter: frozenset[str]
            ) -> tuple[tuple[int, bool], ...]:
    out = []
    for t, hit in f:
        t2 = aut.step(t, letter)
        out.append((t2, hit or t2 in aut.accepting))
    return tuple(out)


def _tidy(lasso: Lasso) -> Lasso:
    """The same infinite word with the fewest letters: the loop cut to its primitive root,
    then turned back over the prefix's end as far as they agree."""
    prefix, loop = lasso
    n = len(loop)
    for d in range(1, n + 1):
        if n % d == 0 and loop == loop[:d] * (n // d):
            loop = loop[:d]
            break
    while prefix and prefix[-1] == loop[-1]:
        prefix, loop = prefix[:-1], (loop[-1],) + loop[:-1]
    return prefix, loop


def _check_dba(*autos: DBA) -> None:
    for x in autos:
        if not isinstance(x, DBA):
            raise TypeError(f"a DBA is expected, got {type(x).__name__}")


def omega_difference(a: DBA, b: DBA, *, max_states: int = 10 ** 5) -> Lasso | None:
    """A shortest lasso ``(u, v)`` with ``u v^ω`` accepted by ``a`` and not by ``b``, or None
    when ``L(a) ⊆ L(b)``.

    ``L(a) ⊄ L(b)`` iff the product has a reachable cycle through a state accepting for
    ``a`` and avoiding the states accepting for ``b`` (``b`` is deterministic). Shortest
    means fewest letters in ``u·v`` (found among every lasso, not only those that close a
    cycle of the product), unless the search for it exceeds :data:`MAX_LASSO_SEARCH` loop
    behaviours or :data:`MAX_LETTER_CLASSES` letter classes: then the lasso is a shortest
    one along a cycle of the product.

    Raises
    ------
    LimitExceededError
        If the reachable product has more than ``max_states`` states.
    """
    _check_dba(a, b)
    prod = _Product(a, b, max_states)
    found = _cycle_witness(prod, lambda j: prod.pairs[j][0] in a.accepting,
                           lambda j: prod.pairs[j][1] not in b.accepting)
    if found is None:
        return None
    return _tidy(_loop_search(a, b, prod, lambda x, y: x and not y, found)[1])


def omega_equivalent(a: DBA, b: DBA, *, max_states: int = 10 ** 5) -> tuple[bool, Lasso | None]:
    """Whether ``a`` and ``b`` accept the same infinite words; if not, a shortest lasso
    (see :func:`omega_difference`) accepted by exactly one of them.

    Raises
    ------
    LimitExceededError
        If the reachable product has more than ``max_states`` states.
    """
    _check_dba(a, b)
    prod = _Product(a, b, max_states)
    found = [_cycle_witness(prod, lambda j: prod.pairs[j][0] in a.accepting,
                            lambda j: prod.pairs[j][1] not in b.accepting),
             _cycle_witness(prod, lambda j: prod.pairs[j][1] in b.accepting,
                            lambda j: prod.pairs[j][0] not in a.accepting)]
    bounds = [w for w in found if w is not None]
    if not bounds:
        return True, None
    bound = min(bounds, key=lambda w: w[0])
    return False, _tidy(_loop_search(a, b, prod, lambda x, y: x != y, bound)[1])
