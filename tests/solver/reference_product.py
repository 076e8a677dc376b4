"""The step-by-step product-game construction (exits, then product, then degeneralisation),
kept as the reference that :func:`hrspec.games.product.build_product_game` (one fused pass)
must equal.  Its middle step, the plain product of an arena with automata (:func:`product`), is
written here the readable way."""

from __future__ import annotations

from array import array
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.games.product import (DeterministicAutomaton, FrozenTask, ProductGame,
                                  assumption_automata, read_mask)
from hrspec.solver.buchi import degeneralize

__all__ = ["build_product_game_reference", "Product", "product"]


def _mask(n: int, members: Iterable[int]) -> bytearray:
    m = bytearray(n)
    for v in members:
        m[v] = 1
    return m


@dataclass(frozen=True, slots=True)
class Product:
    """The reachable product of an arena with automata.

    Parameters
    ----------
    arena : Arena
        The product arena (owners and labels copied from the base vertices; names
        ``"base|q1,q2,..."``).
    base : array('i')
        Product vertex -> arena vertex.
    states : tuple of array('i')
        Per automaton, product vertex -> automaton state.
    source : Arena
        The original arena.
    automata : tuple
        The automata, in order.
    read : bytes
        Mask over ``source`` vertices whose labels are read.
    index : dict
        ``(arena vertex, (q1, ..., qk))`` -> product vertex.
    initial : tuple of int
        Product vertices of the initial arena vertices.
    """

    arena: Arena
    base: array
    states: tuple[array, ...]
    source: Arena
    automata: tuple
    read: bytes
    index: dict = field(compare=False, repr=False)
    initial: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        n = self.arena.num_vertices
        if len(self.base) != n or any(len(s) != n for s in self.states):
            raise GameError("product: base and state arrays need one entry per product vertex")
        if len(self.states) != len(self.automata):
            raise GameError("product: one state array per automaton")

    def vertex(self, v: int, qs: Sequence[int]) -> int | None:
        """The product vertex ``(v, qs)``, or None if it is not reachable."""
        return self.index.get((v, tuple(qs)))

    def accepting(self, i: int = 0) -> frozenset[int]:
        """Product vertices that read a letter and put automaton ``i`` in an accepting state.

        For a DBA this is the Büchi set of the product; for a DFA, reaching it means
        the history read so far is accepted.
        """
        acc = self.automata[i].accepting
        st = self.states[i]
        rd, base = self.read, self.base
        return frozenset(p for p in range(len(st)) if st[p] in acc and rd[base[p]])

    def in_accepting(self, i: int = 0) -> frozenset[int]:
        """Product vertices whose automaton-``i`` component is accepting (read or not)."""
        acc = self.automata[i].accepting
        st = self.states[i]
        return frozenset(p for p in range(len(st)) if st[p] in acc)


def product(arena: Arena, automata: Sequence[DeterministicAutomaton] | DeterministicAutomaton,
            initial: Iterable[int], *, read: str | Iterable[int] = "env",
            max_vertices: int = 5_000_000) -> Product:
    """Build the product of ``arena`` with ``automata`` from the ``initial`` arena vertices.

    Parameters
    ----------
    arena : Arena
    automata : automaton or sequence of automata
        Deterministic and complete (``step`` defined on every letter).
    initial : iterable of int
        Initial arena vertices; each reads its own label first (if selected by ``read``).
    read : {"env", "sys", "all"} or set of int
        Whose labels the automata read (see the module docstring).
    max_vertices : int
        Raise :class:`LimitExceededError` when more product vertices are reachable.
    """
    auts = (automata,) if isinstance(automata, DeterministicAutomaton) else tuple(automata)
    k = len(auts)
    rmask = read_mask(arena, read)
    labels = arena.labels
    caches: list[dict] = [{} for _ in auts]

    def advance(v: int, qs: tuple[int, ...]) -> tuple[int, ...]:
        if not rmask[v]:
            return qs
        lab = labels[v]
        out = []
        for i in range(k):
            key = (qs[i], lab)
            c = caches[i]
            q = c.get(key)
            if q is None:
                q = c[key] = auts[i].step(qs[i], lab)
            out.append(q)
        return tuple(out)

    index: dict[tuple[int, tuple[int, ...]], int] = {}
    keys: list[tuple[int, tuple[int, ...]]] = []
    n = arena.num_vertices

    def add(key: tuple[int, tuple[int, ...]]) -> int:
        p = index.get(key)
        if p is None:
            if len(keys) >= max_vertices:
                raise LimitExceededError(f"product: more than {max_vertices} reachable vertices")
            p = index[key] = len(keys)
            keys.append(key)
        return p

    q0 = tuple(a.initial for a in auts)
    inits = []
    for v in initial:
        if not isinstance(v, int) or not 0 <= v < n:
            raise GameError(f"product: initial vertex {v!r} is not a vertex")
        inits.append(add((v, advance(v, q0))))
    if not inits:
        raise GameError("product: no initial vertex")
    soff, stgt = arena.succ_offsets, arena.succ_targets
    succs: list[list[int]] = []
    head = 0
    while head < len(keys):
        v, qs = keys[head]
        succs.append([add((w, advance(w, qs))) for w in stgt[soff[v]:soff[v + 1]]])
        head += 1
    base = array("i", (key[0] for key in keys))
    states = tuple(array("i", (key[1][i] for key in keys)) for i in range(k))
    owners = bytes(arena.owner[key[0]] for key in keys)
    names = [f"{arena.names[key[0]]}|{','.join(map(str, key[1]))}" for key in keys]
    plabels = [labels[key[0]] for key in keys]
    off, tgt = csr_from_lists(succs)
    parena = Arena.from_csr(owners, off, tgt, names, plabels)
    return Product(parena, base, states, arena, auts, rmask, index, tuple(inits))




def build_product_game_reference(arena: Arena, task, assumption=None, *, initial: Iterable[int],
                       exits: Iterable[int] = (), read: str | Iterable[int] = "env",
                       max_vertices: int = 5_000_000) -> ProductGame:
    """:func:`build_product_game` the straightforward way (arena, product, degeneralisation
    as separate validated steps); kept to cross-check the fused construction in tests.

    Build the product game of an arena, a task DFA and assumption DBAs.

    Parameters
    ----------
    arena : Arena
    task : DFA or DBA
        Finite-word task (satisfied once the letters read so far are accepted) or
        infinite-word task (Büchi on the vertices that read a letter into an accepting
        state, and on tails where the DBA accepts).
    assumption : None, DBA or sequence of DBA
        Büchi assumptions, all to hold (a conjunction); None means ``true``.
    initial : iterable of int
        Initial vertices of ``arena`` (each reads its own label first).
    exits : iterable of int
        Vertices where the play ends (their edges are ignored).
    read : {"env", "sys", "all"} or iterable of int
        Whose labels the automata read (see :mod:`hrspec.games.product`).
    max_vertices : int
        Size limit of the product.

    Returns
    -------
    ProductGame
    """
    dbas = assumption_automata(assumption)
    for a in (task, *dbas):
        if not all(hasattr(a, x) for x in ("initial", "accepting", "step", "num_states")):
            raise GameError(f"not a deterministic automaton: {a!r}")
    n0 = arena.num_vertices
    ex = sorted(set(exits))
    for x in ex:
        if not isinstance(x, int) or not 0 <= x < n0:
            raise GameError(f"exit {x!r} is not a vertex of the arena")
    # Augmented arena: each exit leads to its own absorbing tail vertex, which reads nothing.
    tail_of = {x: n0 + i for i, x in enumerate(ex)}
    succs = [[tail_of[v]] if v in tail_of else list(arena.successors(v)) for v in range(n0)]
    succs += [[n0 + i] for i in range(len(ex))]
    used = set(arena.names)
    names = list(arena.names)
    for x in ex:
        nm = f"{arena.names[x]}#end"
        while nm in used:
            nm += "'"
        used.add(nm)
        names.append(nm)
    owners = bytes(arena.owner) + bytes(arena.owner[x] for x in ex)
    labels = list(arena.labels) + [frozenset() for _ in ex]
    off, tgt = csr_from_lists(succs)
    aug = Arena.from_csr(owners, off, tgt, names, labels)
    rmask = read_mask(arena, read)
    reads = [v for v in range(n0) if rmask[v]]
    inits = sorted(set(initial))
    infinite = isinstance(task, DBA)
    prod = product(aug, (task if infinite else FrozenTask(task), *dbas), inits, read=reads,
                   max_vertices=max_vertices)
    pa = prod.arena
    n = pa.num_vertices
    is_tail = bytes(1 if prod.base[p] >= n0 else 0 for p in range(n))
    exit_of = {n0 + i: x for i, x in enumerate(ex)}
    pbase = array("i", (exit_of.get(b, b) for b in prod.base))
    if infinite:
        in_acc = prod.in_accepting(0)
        b1 = prod.accepting(0) | {p for p in in_acc if is_tail[p]}
        accept = bytes(1 if p in b1 else 0 for p in range(n))
        done = bytes(1 if p in in_acc and (is_tail[p] or pbase[p] in tail_of) else 0
                     for p in range(n))
    else:
        done = accept = bytes(1 if prod.states[0][p] in task.accepting else 0 for p in range(n))
    sets = []
    for i in range(len(dbas)):
        acc = prod.accepting(i + 1)
        sets.append([p for p in range(n) if p in acc or is_tail[p]])
    k = len(sets)
    init_map = dict(zip(inits, prod.initial))
    if k <= 1:
        garena = pa
        goal = bytes([1]) * n if k == 0 else bytes(1 if x else 0 for x in _mask(n, sets[0]))
        gbase, gstates = pbase, prod.states
        counter = array("i", [0]) * n
        gtail = is_tail
    else:
        garena, target, k = degeneralize(pa, sets)
        m = garena.num_vertices
        goal = bytes(_mask(m, target))
        gbase = array("i", (pbase[v // k] for v in range(m)))
        gstates = tuple(array("i", (s[v // k] for v in range(m))) for s in prod.states)
        counter = array("i", (v % k for v in range(m)))
        done = bytes(done[v // k] for v in range(m))
        accept = bytes(accept[v // k] for v in range(m))
        gtail = bytes(is_tail[v // k] for v in range(m))
        init_map = {v: p * k for v, p in init_map.items()}
    soff, stgt = garena.succ_offsets, garena.succ_targets
    moves = tuple({gbase[w]: w for w in stgt[soff[p]:soff[p + 1]]} if not gtail[p] else {}
                  for p in range(garena.num_vertices))
    return ProductGame(garena, arena, gbase, gstates[0], tuple(gstates[1:]), counter, done, goal,
                       gtail, frozenset(ex), init_map, moves, task, dbas, bytes(rmask), accept,
                       infinite)


