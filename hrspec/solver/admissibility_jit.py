"""Values and admissibility of reachability and Büchi objectives, compiled with numba.

:func:`admissibility_arrays` computes what :func:`hrspec.solver.admissibility.admissibility`
computes for :class:`~hrspec.solver.objectives.Reach` and
:class:`~hrspec.solver.objectives.Buchi`: the regions a player wins alone and with help
(unique sets, so any correct algorithm gives the same values), the dominated moves and the
help states. :mod:`hrspec.solver.admissibility` uses it once :func:`loaded` is true.
"""

from __future__ import annotations

import time
from array import array

import numba
import numpy as np

__all__ = ["admissibility_arrays", "environment_reaches", "loaded", "warm_up"]

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _attractor(player, seeds, alive, owner, soff, stgt, poff, psrc):
    """The attractor of ``player`` to the alive vertices of mask ``seeds`` inside the
    subgame ``alive``, as a mask."""
    n = owner.shape[0]
    inside = np.zeros(n, np.uint8)
    count = np.full(n, -1, np.int64)
    queue = np.empty(n, np.int64)
    q = 0
    for v in range(n):
        if seeds[v] and alive[v]:
            inside[v] = 1
            queue[q] = v
            q += 1
    head = 0
    while head < q:
        v = queue[head]
        head += 1
        for e in range(poff[v], poff[v + 1]):
            u = psrc[e]
            if inside[u] or not alive[u]:
                continue
            if owner[u] == player:
                inside[u] = 1
                queue[q] = u
                q += 1
                continue
            if count[u] < 0:
                c = 0
                for f in range(soff[u], soff[u + 1]):
                    if alive[stgt[f]]:
                        c += 1
                count[u] = c
            count[u] -= 1
            if count[u] == 0:
                inside[u] = 1
                queue[q] = u
                q += 1
    return inside


@_jit
def _backreach(seeds, poff, psrc):
    """Vertices with a path (length >= 0) into mask ``seeds``."""
    n = seeds.shape[0]
    seen = np.zeros(n, np.uint8)
    queue = np.empty(n, np.int64)
    q = 0
    for v in range(n):
        if seeds[v]:
            seen[v] = 1
            queue[q] = v
            q += 1
    head = 0
    while head < q:
        v = queue[head]
        head += 1
        for e in range(poff[v], poff[v + 1]):
            u = psrc[e]
            if not seen[u]:
                seen[u] = 1
                queue[q] = u
                q += 1
    return seen


@_jit
def _regions(buchi, player, target, owner, soff, stgt, poff, psrc):
    """``(won alone, won with help)`` masks of ``player`` for reaching ``target`` or, with
    ``buchi``, visiting it infinitely often."""
    n = owner.shape[0]
    everywhere = np.ones(n, np.uint8)
    if not buchi:
        return _attractor(player, target, everywhere, owner, soff, stgt, poff, psrc), \
            _backreach(target, poff, psrc)
    alive = everywhere.copy()
    while True:
        won = _attractor(player, target, alive, owner, soff, stgt, poff, psrc)
        trap = np.zeros(n, np.uint8)
        found = False
        for v in range(n):
            if alive[v] and not won[v]:
                trap[v] = 1
                found = True
        if not found:
            break
        lost = _attractor(1 - player, trap, alive, owner, soff, stgt, poff, psrc)
        for v in range(n):
            if lost[v]:
                alive[v] = 0
    z = everywhere
    while True:  # some play visits the target infinitely often
        seeds = np.zeros(n, np.uint8)
        for t in range(n):
            if target[t]:
                for f in range(soff[t], soff[t + 1]):
                    if z[stgt[f]]:
                        seeds[t] = 1
                        break
        z2 = _backreach(seeds, poff, psrc)
        if (z2 == z).all():
            return alive, z
        z = z2


@_jit
def _judge(player, won, helped, owner, soff, stgt):
    """``(values, dominated move sources, their targets, help states)`` from the regions:
    value 1 won alone, 0 won with help, -1 lost; a move of ``player`` is dominated when it
    enters a lower value; a help state is the other player's, of value 0, with at least two
    successors of value 0 or 1.  Moves in successor order, states in increasing order."""
    n = owner.shape[0]
    val = np.empty(n, np.int8)
    for v in range(n):
        val[v] = 1 if won[v] else (0 if helped[v] else -1)
    count = 0
    for v in range(n):
        if owner[v] == player:
            for e in range(soff[v], soff[v + 1]):
                if val[stgt[e]] < val[v]:
                    count += 1
    dsrc = np.empty(count, np.int64)
    dtgt = np.empty(count, np.int64)
    k = 0
    for v in range(n):
        if owner[v] == player:
            for e in range(soff[v], soff[v + 1]):
                if val[stgt[e]] < val[v]:
                    dsrc[k] = v
                    dtgt[k] = stgt[e]
                    k += 1
    helps = np.empty(n, np.int64)
    h = 0
    for v in range(n):
        if owner[v] != player and val[v] == 0:
            good = 0
            for e in range(soff[v], soff[v + 1]):
                if val[stgt[e]] >= 0:
                    good += 1
            if good >= 2:
                helps[h] = v
                h += 1
    return val, dsrc, dtgt, helps[:h]


@_jit
def _reaches(seeds, initial, ends, owner, soff, stgt, poff, psrc):
    """Whether every vertex that plays from ``initial`` reach (``ends`` end them) is in the
    environment's attractor to ``seeds``."""
    n = owner.shape[0]
    won = _attractor(1, seeds, np.ones(n, np.uint8), owner, soff, stgt, poff, psrc)
    seen = np.zeros(n, np.uint8)
    queue = np.empty(n, np.int64)
    q = 0
    for v in initial:
        if not seen[v]:
            seen[v] = 1
            queue[q] = v
            q += 1
    head = 0
    while head < q:
        v = queue[head]
        head += 1
        if not won[v]:
            return False
        if not ends[v]:
            for f in range(soff[v], soff[v + 1]):
                w = stgt[f]
                if not seen[w]:
                    seen[w] = 1
                    queue[q] = w
                    q += 1
    return True


def environment_reaches(arena, seeds, initial, exits) -> bool:
    """Whether the environment can force, from every vertex that plays from ``initial``
    reach (exits end them), a vertex of ``seeds`` (the last steps of
    :func:`hrspec.solver.assume_admissible.environment_always_wins`)."""
    n = arena.num_vertices
    mask = np.zeros(n, np.uint8)
    mask[np.fromiter(seeds, np.int64, len(seeds))] = 1
    ends = np.zeros(n, np.uint8)
    if exits:
        ends[np.fromiter(exits, np.int64, len(exits))] = 1
    return bool(_reaches(mask, np.array(sorted(set(initial)), np.int64), ends,
                         np.frombuffer(arena.owner, np.uint8), _np(arena.succ_offsets),
                         _np(arena.succ_targets), _np(arena.pred_offsets),
                         _np(arena.pred_sources)))


def _np(a: array) -> np.ndarray:
    return np.frombuffer(a, np.int32) if len(a) else np.zeros(0, np.int32)


def admissibility_arrays(arena, target: frozenset[int], player: int, buchi: bool
                         ) -> tuple[array, frozenset[tuple[int, int]], frozenset[int]]:
    """``(values, dominated moves, help states)`` of ``player`` for reaching ``target``
    (``buchi`` False) or visiting it infinitely often, as
    :func:`hrspec.solver.admissibility.admissibility` gives them."""
    n = arena.num_vertices
    mask = np.zeros(n, np.uint8)
    if target:
        mask[np.fromiter(target, np.int64, len(target))] = 1
    owner = np.frombuffer(arena.owner, np.uint8)
    soff, stgt = _np(arena.succ_offsets), _np(arena.succ_targets)
    won, helped = _regions(buchi, player, mask, owner, soff, stgt, _np(arena.pred_offsets),
                           _np(arena.pred_sources))
    val, dsrc, dtgt, helps = _judge(player, won, helped, owner, soff, stgt)
    dominated = frozenset(zip(dsrc.tolist(), dtgt.tolist()))
    out = array("b")
    out.frombytes(val.tobytes())
    return out, dominated, frozenset(helps.tolist())


def loaded() -> bool:
    """Whether the kernels' machine code is in this process (compiled or loaded)."""
    if not _LOADED and all(k.signatures for k in (_regions, _reaches, _judge)):
        _LOADED.append(True)  # they stay loaded
    return bool(_LOADED)


_LOADED: list = []


def warm_up() -> float:
    """Compile (or load from the cache) the kernels on a one-vertex game; returns the CPU
    seconds it took."""
    from hrspec.games.arena import Arena

    t0 = time.process_time()
    one = Arena.from_csr([0], [0, 1], [0])
    admissibility_arrays(one, frozenset({0}), 0, False)
    admissibility_arrays(one, frozenset({0}), 1, True)
    environment_reaches(one, {0}, [0], ())
    return time.process_time() - t0
