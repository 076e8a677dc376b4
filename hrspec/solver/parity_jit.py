"""Zielonka's algorithm compiled with numba, equal to the pure-Python reference.

:func:`zielonka_compiled` performs the computation of
:func:`hrspec.solver.parity.zielonka_reference` step for step -- the same recursion on an
explicit stack, the same FIFO attractors, the same choices and the same small-to-large
region merges (the tie-breaking is listed in :mod:`hrspec.solver.parity_fast`) -- so both
return the same :class:`~hrspec.solver.solution.Solution`, statistics included.

The kernel is compiled on its first call and the machine code is cached on disk
(``numba``'s ``cache=True``), so later processes only load it.  Regions are singly linked
lists threaded through one ``next`` array: every vertex is in at most one list that is
still needed, so concatenation is constant time.
"""

from __future__ import annotations

import time
from array import array

import numba
import numpy as np

from hrspec.games.arena import Arena
from hrspec.solver.parity_fast import compress_priorities_numpy
from hrspec.solver.zero_sum import ZeroSumSolution as Solution

__all__ = ["zielonka_compiled", "warm_up", "loaded"]

_jit = numba.njit(cache=True, nogil=True)


#: Per-vertex ``flags``: the owner (bit 0) and whether the vertex is in the subgame.
_ALIVE = 2
#: Low half of a vertex's ``tag`` when it is in the attractor being computed (otherwise the
#: number of its successors not yet in it); the high half is the attractor's stamp.
_IN = (1 << 32) - 1


@_jit
def _live_successors(u, flags, soff, stgt):
    c = 0
    for f in range(soff[u], soff[u + 1]):
        if flags[stgt[f]] & _ALIVE:
            c += 1
    return c


@_jit
def _attract(player, nseeds, queue, tag, counters, flags, soff, stgt, poff, psrc, choice):
    """Attractor of ``player`` to ``queue[:nseeds]`` in the subgame, in FIFO order in
    ``queue``; returns its size.  ``counters``: stamp, attractor calls, edges visited."""
    counters[0] += 1
    counters[1] += 1
    base = counters[0] << 32
    q = 0
    for k in range(nseeds):
        v = queue[k]
        if tag[v] != base | _IN:
            tag[v] = base | _IN
            queue[q] = v
            q += 1
    head = 0
    while head < q:
        v = queue[head]
        head += 1
        counters[2] += poff[v + 1] - poff[v]
        for e in range(poff[v], poff[v + 1]):
            u = psrc[e]
            t = tag[u]
            fl = flags[u]
            if t == base | _IN or not fl & _ALIVE:
                continue
            if fl & 1 == player:
                tag[u] = base | _IN
                choice[u] = v
                queue[q] = u
                q += 1
                continue
            if t >> 32 != counters[0]:
                c = _live_successors(u, flags, soff, stgt) - 1
            else:
                c = (t & _IN) - 1
            if c == 0:
                tag[u] = base | _IN
                queue[q] = u
                q += 1
            else:
                tag[u] = base | c
    return q


@_jit
def _settle(player, q, queue, nxt, flags, winner, prio, cnt):
    """Give ``queue[:q]`` to ``player``, remove it from the subgame and thread it into a
    list; returns (head, tail)."""
    for k in range(q):
        v = queue[k]
        winner[v] = player
        flags[v] &= ~_ALIVE
        cnt[prio[v]] -= 1
        if k:
            nxt[queue[k - 1]] = v
    nxt[queue[q - 1]] = -1
    return queue[0], queue[q - 1]


@_jit
def _revive(head, size, nxt, flags, prio, cnt):
    v = head
    for _ in range(size):
        flags[v] |= _ALIVE
        cnt[prio[v]] += 1
        v = nxt[v]


@_jit
def _merge(lists, a, b, nxt):
    """``lists[a] := lists[a] + lists[b]``, longer first (the reference's merge); rows are
    (head, tail, size)."""
    if lists[a, 2] < lists[b, 2]:
        for c in range(3):
            lists[a, c], lists[b, c] = lists[b, c], lists[a, c]
    if lists[b, 2]:
        if lists[a, 2]:
            nxt[lists[a, 1]] = lists[b, 0]
            lists[a, 1] = lists[b, 1]
            lists[a, 2] += lists[b, 2]
        else:
            lists[a] = lists[b]


@_jit
def _top_attractor(i, bucket, queue, tag, counters, flags, soff, stgt, poff, psrc, choice):
    """Phase 0 after finding the top priority: the attractor of its live vertices (in
    ``bucket``) for its player ``i``; returns its size (in ``queue``)."""
    k = 0
    for v in bucket:
        if flags[v] & _ALIVE:
            queue[k] = v
            k += 1
            if flags[v] & 1 == i:
                for f in range(soff[v], soff[v + 1]):
                    if flags[stgt[f]] & _ALIVE:
                        choice[v] = stgt[f]
                        break
    return _attract(i, k, queue, tag, counters, flags, soff, stgt, poff, psrc, choice)


@_jit
def _compress(pr, top):
    """:func:`hrspec.solver.parity.compress_priorities` for priorities ``0..top``; returns
    the compressed priorities and their maximum."""
    remap = np.full(top + 1, -1, np.int64)
    for p in pr:
        remap[p] = 0
    cur = -1
    for p in range(top + 1):
        if remap[p] == 0:
            if cur < 0:
                cur = p & 1
            elif (cur & 1) != (p & 1):
                cur += 1
            remap[p] = cur
    out = np.empty(pr.size, np.int64)
    for v in range(pr.size):
        out[v] = remap[pr[v]]
    return out, max(cur, 0)


@_jit
def _buckets(prio, maxp):
    """The vertices by priority, increasing within each (``byprio``), and where each
    priority's vertices start (``bstart``)."""
    bstart = np.zeros(maxp + 2, np.int64)
    for p in prio:
        bstart[p + 1] += 1
    for p in range(maxp + 1):
        bstart[p + 1] += bstart[p]
    fill = bstart[:-1].copy()
    byprio = np.empty(prio.size, np.int64)
    for v in range(prio.size):
        byprio[fill[prio[v]]] = v
        fill[prio[v]] += 1
    return byprio, bstart


@_jit
def _solve(soff, stgt, poff, psrc, owner, prio, maxp):
    """The reference's loop; returns (winner, choice, [calls, max depth, attractor calls,
    edges visited])."""
    n = owner.size
    byprio, bstart = _buckets(prio, maxp)
    cnt = np.diff(bstart)
    flags = owner | _ALIVE
    winner = np.zeros(n, np.uint8)
    choice = np.full(n, -1, np.int32)
    nxt = np.full(n, -1, np.int32)
    queue = np.empty(n, np.int32)
    tag = np.zeros(n, np.int64)
    counters = np.zeros(3, np.int64)
    # frames: phase, priority (hint), player, list head, tail, size; ret: lists rows 0, 1
    fr = np.zeros((n + 2, 6), np.int64)
    ret = np.zeros((3, 3), np.int64)
    fr[0, 1] = maxp
    top, frames, depth = 0, 0, 1
    while top >= 0:
        phase, i = fr[top, 0], fr[top, 2]
        if phase == 0:
            frames += 1
            p = fr[top, 1]
            while p >= 0 and cnt[p] == 0:
                p -= 1
            if p < 0:
                ret[:2] = 0
                top -= 1
                continue
            i = p & 1
            q = _top_attractor(i, byprio[bstart[p]:bstart[p + 1]], queue, tag, counters, flags,
                               soff, stgt, poff, psrc, choice)
            h, t = _settle(i, q, queue, nxt, flags, winner, prio, cnt)
            fr[top, 0], fr[top, 1], fr[top, 2], fr[top, 3], fr[top, 4], fr[top, 5] = 1, p, i, h, t, q
            top += 1
            fr[top, 0], fr[top, 1] = 0, p - 1
        elif phase == 1:
            _revive(fr[top, 3], fr[top, 5], nxt, flags, prio, cnt)
            if ret[1 - i, 2] == 0:
                ret[2] = fr[top, 3:6]
                _merge(ret, 2, i, nxt)
                ret[i] = ret[2]
                top -= 1
                continue
            v = ret[1 - i, 0]
            for k in range(ret[1 - i, 2]):
                queue[k] = v
                v = nxt[v]
            q = _attract(1 - i, ret[1 - i, 2], queue, tag, counters, flags, soff, stgt, poff,
                         psrc, choice)
            h, t = _settle(1 - i, q, queue, nxt, flags, winner, prio, cnt)
            fr[top, 0], fr[top, 3], fr[top, 4], fr[top, 5] = 2, h, t, q
            top += 1
            fr[top, 0], fr[top, 1] = 0, fr[top - 1, 1]
        else:
            _revive(fr[top, 3], fr[top, 5], nxt, flags, prio, cnt)
            ret[2] = fr[top, 3:6]
            _merge(ret, 2, 1 - i, nxt)
            ret[1 - i] = ret[2]
            top -= 1
        depth = max(depth, top + 1)
    for v in range(n):
        if owner[v] != winner[v]:
            choice[v] = -1
    return winner, choice, np.array([frames, depth, counters[1], counters[2]])


def _csr(a: array) -> np.ndarray:
    """An arena's array('i') as an int32 numpy array (no copy)."""
    return np.frombuffer(a, dtype=np.int32) if len(a) else np.zeros(0, np.int32)


def zielonka_compiled(arena: Arena, priorities: np.ndarray) -> Solution:
    """Zielonka's algorithm in compiled code; the same result as the reference.

    Parameters
    ----------
    arena : Arena
    priorities : numpy array of int64
        One non-negative priority per vertex (checked by the caller).

    Returns
    -------
    Solution
        As :func:`hrspec.solver.parity.zielonka_reference` returns it.
    """
    t0 = time.perf_counter()
    n = arena.num_vertices
    if n == 0:
        return Solution(b"", array("i"), b"", {"algorithm": "zielonka", "calls": 1,
                                               "max_depth": 1, "attractor_calls": 0,
                                               "edges_visited": 0, "priorities": 0,
                                               "seconds": time.perf_counter() - t0})
    top = int(priorities.max())
    if top <= 4 * n + 64:
        prio, maxp = _compress(priorities, top)
    else:
        prio = compress_priorities_numpy(priorities)
        maxp = int(prio.max())
    owner = np.frombuffer(arena.owner, dtype=np.uint8)
    winner, choice, st = _solve(_csr(arena.succ_offsets), _csr(arena.succ_targets),
                                _csr(arena.pred_offsets), _csr(arena.pred_sources), owner, prio,
                                maxp)
    stats = {"algorithm": "zielonka", "calls": int(st[0]), "max_depth": int(st[1]),
             "attractor_calls": int(st[2]), "edges_visited": int(st[3]),
             "priorities": maxp + 1, "seconds": time.perf_counter() - t0}
    out = array("i")
    out.frombytes(choice.tobytes())
    return Solution(winner.tobytes(), out, bytes(arena.owner), stats)


def loaded() -> bool:
    """Whether the kernel's machine code is in this process (compiled or loaded)."""
    return bool(_solve.signatures)


def warm_up() -> float:
    """Compile (or load from the cache) the kernel by solving a two-vertex game; returns the
    CPU seconds it took."""
    t0 = time.process_time()
    zielonka_compiled(Arena.from_csr([0, 1], [0, 1, 2], [1, 0]), np.array([0, 1], np.int64))
    return time.process_time() - t0
