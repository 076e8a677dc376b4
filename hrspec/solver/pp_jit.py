"""Priority promotion compiled with numba, equal to the pure-Python reference.

:func:`priority_promotion_compiled` runs the search of
:func:`hrspec.solver.priority_promotion.priority_promotion_reference` step for step (the
same region order, stack attractors, promotions and dominions), so both return the same
winners, strategies and statistics.  Regions are growable arrays, one per priority; as in
the reference, a region's list may keep vertices that have since moved to a higher region,
and every use checks the vertex's current region.
"""

from __future__ import annotations

import time
from array import array

import numba
import numpy as np

from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import ZeroSumSolution

__all__ = ["priority_promotion_compiled", "loaded"]

_jit = numba.njit(cache=True, nogil=True)

_OUT = -2  # region of a solved (removed) vertex


@_jit
def _push(bufs, lens, k, v):
    """Append ``v`` to growable array ``k`` (``bufs[k][:lens[k]]``)."""
    if lens[k] == bufs[k].size:
        grown = np.empty(max(8, 2 * bufs[k].size), np.int32)
        grown[:lens[k]] = bufs[k][:lens[k]]
        bufs[k] = grown
    bufs[k][lens[k]] = v
    lens[k] += 1


@_jit
def _escapes(u, p, solved, region, soff, stgt):
    """Whether ``u`` has an unsolved successor in a region below ``p``."""
    for f in range(soff[u], soff[u + 1]):
        w = stgt[f]
        if not solved[w] and region[w] < p:
            return True
    return False


@_jit
def _attract(p, g, regs, rlen, stack, slen):
    """Grow region ``p`` from the stack ``stack[0][:slen[0]]`` inside its subgame."""
    soff, stgt, poff, psrc, owner, region, strategy, solved = g
    pl = p & 1
    while slen[0]:
        slen[0] -= 1
        cur = stack[0][slen[0]]
        for e in range(poff[cur], poff[cur + 1]):
            u = psrc[e]
            ru = region[u]
            if solved[u] or ru > p:
                continue
            if ru == p:
                if owner[u] == pl and strategy[u] == -1:
                    strategy[u] = cur
            elif owner[u] == pl or not _escapes(u, p, solved, region, soff, stgt):
                _push(regs, rlen, p, u)
                region[u] = p
                strategy[u] = cur if owner[u] == pl else -1
                _push(stack, slen, 0, u)


@_jit
def _attract_from_region(p, g, regs, rlen, stack, slen):
    """Attract to region ``p`` from a copy of its vertex list (the reference's
    ``attract(p, list(regions[p]))``)."""
    slen[0] = 0
    for k in range(rlen[p]):
        _push(stack, slen, 0, regs[p][k])
    _attract(p, g, regs, rlen, stack, slen)


@_jit
def _reset(p, g, prio, regs, rlen):
    region, strategy, solved = g[5], g[6], g[7]
    for k in range(rlen[p]):
        v = regs[p][k]
        if solved[v]:
            region[v] = _OUT
        elif region[v] == p:
            region[v] = prio[v]
            strategy[v] = -1
    rlen[p] = 0


@_jit
def _setup(i, p, g, prio, byp, regs, rlen, stack, slen):
    """Rebuild region ``p`` from its vertices at positions ``i``, ``i-1``, ...; False if
    empty."""
    region, strategy, solved = g[5], g[6], g[7]
    if rlen[p]:
        _reset(p, g, prio, regs, rlen)
    while i >= 0 and prio[byp[i]] == p:
        v = byp[i]
        i -= 1
        if region[v] == _OUT:
            continue
        if solved[v]:
            region[v] = _OUT
        elif region[v] == p:
            _push(regs, rlen, p, v)
            strategy[v] = -1
    if rlen[p] == 0:
        return False
    _attract_from_region(p, g, regs, rlen, stack, slen)
    return True


@_jit
def _status(i, p, g, prio, byp, regs, rlen):
    """-2 if region ``p`` is open, -1 if it is a dominion, else the region to promote to."""
    soff, stgt, owner, region, strategy, solved = g[0], g[1], g[4], g[5], g[6], g[7]
    pl = p & 1
    while i >= 0 and prio[byp[i]] == p:
        v = byp[i]
        i -= 1
        if solved[v] or region[v] > p:
            continue
        if owner[v] == pl:
            if strategy[v] == -1:
                return -2
        elif _escapes(v, p, solved, region, soff, stgt):
            return -2
    lowest = -1
    for k in range(rlen[p]):
        v = regs[p][k]
        if owner[v] != pl:
            for f in range(soff[v], soff[v + 1]):
                w = stgt[f]
                r = region[w]
                if not solved[w] and r > p and (lowest == -1 or r < lowest):
                    lowest = r
    return lowest


@_jit
def _promote(low, high, g, regs, rlen, stack, slen):
    region = g[5]
    slen[0] = 0
    for k in range(rlen[low]):
        v = regs[low][k]
        region[v] = high
        _push(regs, rlen, high, v)
        _push(stack, slen, 0, v)
    rlen[low] = 0
    _attract(high, g, regs, rlen, stack, slen)


@_jit
def _dominion(p, g, won, regs, rlen, stack, slen):
    """Solve region ``p`` for its player, then its attractor in the remaining game.
    ``won``: solved flags' partners winner, choice and the out-counters."""
    poff, psrc, owner, strategy, solved = g[2], g[3], g[4], g[6], g[7]
    winner, choice, outcount = won
    pl = p & 1
    slen[0] = 0
    for k in range(rlen[p]):
        v = regs[p][k]
        solved[v], winner[v] = 1, pl
        choice[v] = strategy[v] if owner[v] == pl else -1
        _push(stack, slen, 0, v)
    while slen[0]:
        slen[0] -= 1
        v = stack[0][slen[0]]
        w = winner[v]
        for e in range(poff[v], poff[v + 1]):
            u = psrc[e]
            if solved[u]:
                continue
            if owner[u] != w:
                outcount[u] -= 1
                if outcount[u]:
                    continue
            solved[u], winner[u] = 1, w
            choice[u] = v if owner[u] == w else -1
            _push(stack, slen, 0, u)


@_jit
def _below(i, p, prio, byp):
    while i >= 0 and prio[byp[i]] == p:
        i -= 1
    return i


@_jit
def _run(soff, stgt, poff, psrc, owner, prio, byp, maxp):
    """The reference's search; returns (winner, choice, promotions, dominions)."""
    n = owner.size
    region = prio.copy()
    strategy = np.full(n, -1, np.int32)
    solved = np.zeros(n, np.uint8)
    g = (soff, stgt, poff, psrc, owner, region, strategy, solved)
    won = (np.zeros(n, np.uint8), np.full(n, -1, np.int32), np.diff(soff).astype(np.int64))
    regs = [np.empty(0, np.int32) for _ in range(maxp + 1)]
    rlen = np.zeros(maxp + 1, np.int64)
    stack, slen = [np.empty(n, np.int32)], np.zeros(1, np.int64)
    inverse = np.zeros(maxp + 1, np.int64)
    promotions, dominions = 0, 0
    i = n - 1
    while i >= 0:
        p = prio[byp[i]]
        while i >= 0 and prio[byp[i]] == p and (solved[byp[i]] or region[byp[i]] > p):
            i -= 1
        if i < 0:
            break
        if prio[byp[i]] != p:
            if rlen[p]:
                _reset(p, g, prio, regs, rlen)
            continue
        inverse[p] = i
        if not _setup(i, p, g, prio, byp, regs, rlen, stack, slen):
            i = _below(i, p, prio, byp)
            continue
        while True:
            res = _status(i, p, g, prio, byp, regs, rlen)
            if res == -2:
                i = _below(i, p, prio, byp)
                break
            if res == -1:
                _dominion(p, g, won, regs, rlen, stack, slen)
                dominions += 1
                i = n - 1
                break
            _promote(p, res, g, regs, rlen, stack, slen)
            promotions += 1
            i, p = inverse[res], res
    winner, choice = won[0], won[1]
    for v in range(n):
        if owner[v] != winner[v]:
            choice[v] = -1
    return winner, choice, promotions, dominions


def _csr(a: array) -> np.ndarray:
    return np.frombuffer(a, dtype=np.int32) if len(a) else np.zeros(0, np.int32)


def priority_promotion_compiled(arena: Arena, prio: np.ndarray) -> ZeroSumSolution:
    """Priority promotion in compiled code; the same result as the reference.

    Parameters
    ----------
    arena : Arena
    prio : numpy array of int64
        Compressed priorities (:func:`hrspec.solver.parity.compress_priorities`), checked
        by the caller.

    Returns
    -------
    ZeroSumSolution
        As :func:`hrspec.solver.priority_promotion.priority_promotion_reference` returns
        it (statistics named ``pp``).
    """
    t0 = time.perf_counter()
    n = arena.num_vertices
    owner = np.frombuffer(arena.owner, dtype=np.uint8) if n else np.zeros(0, np.uint8)
    maxp = int(prio.max()) if n else 0
    byp = np.argsort(prio, kind="stable").astype(np.int64)
    winner, choice, promotions, dominions = _run(
        _csr(arena.succ_offsets), _csr(arena.succ_targets), _csr(arena.pred_offsets),
        _csr(arena.pred_sources), owner, prio, byp, maxp)
    out = array("i")
    out.frombytes(choice.tobytes())
    stats = {"algorithm": "pp", "promotions": int(promotions), "dominions": int(dominions),
             "seconds": time.perf_counter() - t0}
    return ZeroSumSolution(winner.tobytes(), out, bytes(arena.owner), stats)


def loaded() -> bool:
    """Whether the search's machine code is in this process (compiled or loaded)."""
    return bool(_run.signatures)
