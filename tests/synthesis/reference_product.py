"""The step-by-step product-game construction (exits, then product, then degeneralisation),
kept as the reference that ``hrspec.solver.aa.build_product_game`` (one fused pass) must equal."""

from __future__ import annotations

from array import array
from collections.abc import Iterable

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.games.product import product, read_mask
from hrspec.solver.aa import ProductGame, _as_dbas, _FrozenTask, _mask
from hrspec.solver.buchi import degeneralize

__all__ = ["build_product_game_reference"]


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
    dbas = _as_dbas(assumption)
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
    prod = product(aug, (task if infinite else _FrozenTask(task), *dbas), inits, read=reads,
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


