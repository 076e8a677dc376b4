"""Zielonka's algorithm over numpy CSR arrays, equal to the pure-Python reference.

:func:`zielonka_arrays` performs exactly the computation of
:func:`hrspec.solver.parity.zielonka_reference`: the same recursion, the same attractors
and the same choices, so both return the same :class:`~hrspec.solver.solution.Solution`
(winners, strategies and statistics).  The tie-breaking both follow:

* the vertices of one priority are taken in increasing index order;
* a top-priority vertex of the attracting player moves to its first live successor
  (in the arena's successor order);
* an attractor is a FIFO queue: the seeds in the given order, then each vertex in the
  order it was attracted.  A vertex of the attracting player moves to the queue vertex
  that attracted it (the earliest one in queue order among its successors); an opponent
  vertex is attracted when the last of its live successors is processed;
* regions are concatenated longer-first (the reference's small-to-large merge).

Each attractor is computed level by level (one BFS layer per numpy step); a layer
reproduces the FIFO order by sorting the discovery events by edge position.  Layers with
few edges are processed by a plain loop, which gives the same result.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Sequence

import numpy as np

from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import ZeroSumSolution as Solution

__all__ = ["zielonka_arrays", "compress_priorities_numpy", "PromotionSearch", "SMALL_LAYER"]

#: Attractor layers with fewer predecessor edges than this use the plain loop.
SMALL_LAYER = 48

_EMPTY = np.zeros(0, dtype=np.int64)


def _np(a, dtype) -> np.ndarray:
    """A numpy array of ``a`` (no copy for array('i') / bytes when the dtype matches)."""
    if isinstance(a, array) and a.typecode == "i" and a.itemsize == 4:
        out = np.frombuffer(a, dtype=np.int32) if len(a) else np.zeros(0, np.int32)
    elif isinstance(a, (bytes, bytearray)):
        out = np.frombuffer(a, dtype=np.uint8) if len(a) else np.zeros(0, np.uint8)
    else:
        out = np.asarray(a)
    return out.astype(dtype, copy=False)


def _segments(starts: np.ndarray, lens: np.ndarray) -> np.ndarray:
    """Concatenation of the index ranges ``starts[k] .. starts[k] + lens[k] - 1``."""
    tot = int(lens.sum())
    if tot == 0:
        return _EMPTY
    shift = starts - (np.cumsum(lens) - lens)
    return np.repeat(shift, lens) + np.arange(tot)


class _Attractors:
    """Attractors inside the live subgame, with the reference's FIFO tie-breaking."""

    def __init__(self, arena: Arena, alive: np.ndarray, small: int) -> None:
        n = arena.num_vertices
        self.owner = _np(arena.owner, np.uint8)
        self.soff = _np(arena.succ_offsets, np.int64)
        self.stgt = _np(arena.succ_targets, np.int64)
        self.poff = _np(arena.pred_offsets, np.int64)
        self.psrc = _np(arena.pred_sources, np.int64)
        self.alive = alive
        self.mark = np.zeros(n, dtype=np.int64)
        self.rem = np.zeros(n, dtype=np.int64)
        self.cstamp = np.zeros(n, dtype=np.int64)
        self.stamp = 0
        self.calls = 0
        self.edges = 0
        self.small = small

    def first_live_successor(self, xs: np.ndarray) -> np.ndarray:
        """For each vertex of ``xs``, its first live successor (each has one)."""
        s0 = self.soff[xs]
        idx = _segments(s0, self.soff[xs + 1] - s0)
        live = np.flatnonzero(self.alive[self.stgt[idx]])
        seg0 = np.cumsum(self.soff[xs + 1] - s0) - (self.soff[xs + 1] - s0)
        return self.stgt[idx[live[np.searchsorted(live, seg0)]]]

    def attract(self, player: int, seeds: np.ndarray, choice: np.ndarray) -> np.ndarray:
        """Attractor of ``player`` to the distinct live ``seeds``, in FIFO order."""
        self.stamp += 1
        self.calls += 1
        self.mark[seeds] = self.stamp
        layers = [seeds]
        layer = seeds
        while layer.size:
            lens = self.poff[layer + 1] - self.poff[layer]
            tot = int(lens.sum())
            self.edges += tot
            if tot == 0:
                break
            if tot < self.small:
                layer = self._layer_loop(player, layer, choice)
            else:
                layer = self._layer_numpy(player, layer, lens, choice)
            layers.append(layer)
        return layers[0] if len(layers) == 1 else np.concatenate(layers)

    def _fresh_counts(self, us: np.ndarray) -> None:
        """Start the counters of ``us`` at their number of live successors."""
        st = self.stamp
        fresh = us[self.cstamp[us] != st]
        if fresh.size:
            s0 = self.soff[fresh]
            lens = self.soff[fresh + 1] - s0
            live = self.alive[self.stgt[_segments(s0, lens)]].astype(np.int64)
            self.rem[fresh] = np.add.reduceat(live, np.cumsum(lens) - lens)
            self.cstamp[fresh] = st

    def _layer_numpy(self, player: int, layer: np.ndarray, lens: np.ndarray,
                     choice: np.ndarray) -> np.ndarray:
        st = self.stamp
        eidx = _segments(self.poff[layer], lens)
        u = self.psrc[eidx]
        pos = np.flatnonzero(self.alive[u] & (self.mark[u] != st))
        if pos.size == 0:
            return _EMPTY
        u = u[pos]
        # (vertex, position) keys are distinct: sorting them groups each vertex's
        # occurrences in edge order, whatever the sorting algorithm.
        m = u.size
        keys = np.sort(u * m + np.arange(m))
        us = keys // m
        order = keys - us * m
        gstart = np.flatnonzero(np.r_[True, us[1:] != us[:-1]])
        gsize = np.diff(np.r_[gstart, us.size])
        gu = us[gstart]
        mine = self.owner[gu] == player
        need = np.ones(gu.size, dtype=np.int64)
        opp = ~mine
        if opp.any():
            ou = gu[opp]
            self._fresh_counts(ou)
            need[opp] = self.rem[ou]
        found = need <= gsize
        late = opp & ~found
        if late.any():
            self.rem[gu[late]] -= gsize[late]
        at = order[gstart[found] + need[found] - 1]
        srt = np.argsort(at)
        at = at[srt]
        new = u[at]
        self.mark[new] = st
        won = mine[found][srt]
        if won.any():
            src = np.repeat(layer, lens)
            choice[new[won]] = src[pos[at[won]]]
        return new

    def _layer_loop(self, player: int, layer: np.ndarray, choice: np.ndarray) -> np.ndarray:
        """:meth:`_layer_numpy` as a plain loop (the reference's FIFO, for small layers)."""
        soff, stgt, poff, psrc, owner = self.soff, self.stgt, self.poff, self.psrc, self.owner
        st = self.stamp
        mark, rem, cstamp, alive = self.mark, self.rem, self.cstamp, self.alive
        out: list[int] = []
        for v in layer.tolist():
            for u in psrc[poff[v]:poff[v + 1]].tolist():
                if mark[u] == st or not alive[u]:
                    continue
                if owner[u] == player:
                    mark[u] = st
                    choice[u] = v
                    out.append(u)
                    continue
                if cstamp[u] != st:
                    cstamp[u] = st
                    c = int(np.count_nonzero(alive[stgt[soff[u]:soff[u + 1]]])) - 1
                else:
                    c = int(rem[u]) - 1
                if c == 0:
                    mark[u] = st
                    out.append(u)
                else:
                    rem[u] = c
        return np.array(out, dtype=np.int64)


def _merge(a: tuple[list, int], b: tuple[list, int]) -> tuple[list, int]:
    """The reference's small-to-large merge on chunked vertex lists ``(chunks, size)``."""
    if a[1] < b[1]:
        a, b = b, a
    return a[0] + b[0], a[1] + b[1]


def _flat(w: tuple[list, int]) -> np.ndarray:
    return w[0][0] if len(w[0]) == 1 else np.concatenate(w[0])


#: With ``bail=True``, :func:`zielonka_arrays` gives up after this many recursive calls if
#: their attractors average fewer predecessor edges than :data:`BAIL_EDGES` (a game of many
#: small subproblems, where the plain loops are faster).
BAIL_CALLS = 256
BAIL_EDGES = 2048


class _Recursion:
    """The recursion of :func:`hrspec.solver.parity.zielonka_reference` on numpy arrays;
    regions are chunked vertex lists ``(chunks, size)``."""

    def __init__(self, arena: Arena, prio: np.ndarray | Sequence[int], small: int) -> None:
        n = arena.num_vertices
        self.pr = pr = np.asarray(prio, dtype=np.int64)
        self.maxp = int(pr.max()) if n else 0
        self.byprio = np.argsort(pr, kind="stable")
        self.bstart = np.r_[0, np.cumsum(np.bincount(pr, minlength=self.maxp + 1))]
        self.cnt = np.bincount(pr, minlength=self.maxp + 1).astype(np.int64)
        self.alive = np.ones(n, dtype=bool)
        self.winner = np.zeros(n, dtype=np.uint8)
        self.choice = np.full(n, -1, dtype=np.int64)
        self.ws = _Attractors(arena, self.alive, small)
        self.owner = self.ws.owner
        self.ret: tuple = (([], 0), ([], 0))
        self.frames = 0
        self.max_depth = 1

    def take(self, player: int, vs: np.ndarray) -> None:
        self.winner[vs] = player
        self.alive[vs] = False
        np.subtract.at(self.cnt, self.pr[vs], 1)

    def revive(self, vs: np.ndarray) -> None:
        self.alive[vs] = True
        np.add.at(self.cnt, self.pr[vs], 1)

    def enter(self, fr: list) -> bool:
        self.frames += 1
        p = _top(self.cnt, fr[1])
        if p < 0:
            self.ret = (([], 0), ([], 0))
            return False
        i = p & 1
        b = self.byprio[self.bstart[p]:self.bstart[p + 1]]
        U = b[self.alive[b]]
        own = U[self.owner[U] == i]
        if own.size:
            self.choice[own] = self.ws.first_live_successor(own)
        A = self.ws.attract(i, U, self.choice)
        self.take(i, A)
        fr[:] = [1, p, i, A]
        return True

    def after_first(self, fr: list) -> bool:
        i, A = fr[2], fr[3]
        self.revive(A)
        w_own, w_opp = self.ret if i == 0 else self.ret[::-1]
        if not w_opp[1]:
            merged = _merge(([A], A.size), w_own)
            self.ret = (merged, ([], 0)) if i == 0 else (([], 0), merged)
            return False
        B = self.ws.attract(1 - i, _flat(w_opp), self.choice)
        self.take(1 - i, B)
        fr[0], fr[3] = 2, B
        return True

    def after_second(self, fr: list) -> None:
        i, B = fr[2], fr[3]
        self.revive(B)
        w_own, w_opp = self.ret if i == 0 else self.ret[::-1]
        merged = _merge(([B], B.size), w_opp)
        self.ret = (w_own, merged) if i == 0 else (merged, w_own)

    def run(self, bail: bool) -> bool:
        """Run the recursion; False if ``bail`` and the game is one of many small
        subproblems."""
        stack: list[list] = [[0, self.maxp, 0, None]]
        ws = self.ws
        while stack:
            fr = stack[-1]
            if fr[0] == 0:
                if bail and self.frames + 1 == BAIL_CALLS and ws.edges < BAIL_EDGES * ws.calls:
                    return False
                pushed = self.enter(fr)
                child = fr[1] - 1
            elif fr[0] == 1:
                pushed = self.after_first(fr)
                child = fr[1]
            else:
                self.after_second(fr)
                pushed = False
            if pushed:
                stack.append([0, child, 0, None])
                self.max_depth = max(self.max_depth, len(stack))
            else:
                stack.pop()
        return True


def zielonka_arrays(arena: Arena, prio: np.ndarray | Sequence[int], *, small: int = SMALL_LAYER,
                   bail: bool = False) -> Solution | None:
    """Zielonka's algorithm on numpy arrays; the same result as the reference.

    Parameters
    ----------
    arena : Arena
    prio : array or sequence of int
        Compressed priorities (:func:`hrspec.solver.parity.compress_priorities`), checked
        by the caller.
    small : int
        Attractor layers with fewer predecessor edges use a plain loop (any value gives the
        same result).
    bail : bool
        Return None on a game of many small subproblems (see :data:`BAIL_CALLS`).

    Returns
    -------
    Solution or None
        As :func:`hrspec.solver.parity.zielonka_reference` returns it.
    """
    t0 = time.perf_counter()
    n = arena.num_vertices
    rec = _Recursion(arena, prio, small)
    if not rec.run(bail):
        return None
    choice, winner = rec.choice, rec.winner
    choice[rec.owner != winner] = -1
    stats = {"algorithm": "zielonka", "calls": rec.frames, "max_depth": rec.max_depth,
             "attractor_calls": rec.ws.calls, "edges_visited": rec.ws.edges,
             "priorities": rec.maxp + 1 if n else 0, "seconds": time.perf_counter() - t0}
    out = array("i")
    out.frombytes(choice.astype(np.int32).tobytes())
    return Solution(winner.tobytes(), out, bytes(arena.owner), stats)


def _top(cnt: np.ndarray, p: int) -> int:
    """The largest priority ``<= p`` that some live vertex has, or -1."""
    while p >= 0:
        if cnt[p]:
            return p
        lo = max(0, p - 255)
        nz = np.flatnonzero(cnt[lo:p])
        if nz.size:
            return lo + int(nz[-1])
        p = lo - 1
    return -1


def compress_priorities_numpy(priorities: np.ndarray | Sequence[int]) -> np.ndarray:
    """:func:`hrspec.solver.parity.compress_priorities` on a numpy array."""
    pr = _np(priorities, np.int64) if isinstance(priorities, array) else np.asarray(priorities, np.int64)
    if pr.size == 0:
        return pr
    distinct, inverse = np.unique(pr, return_inverse=True)
    parity = distinct & 1
    steps = np.r_[0, (parity[1:] != parity[:-1]).astype(np.int64)]
    remap = parity[0] + np.cumsum(steps)
    return remap[inverse]


def _first_per_vertex(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct values of ``u`` and the position of each one's first occurrence, in
    order of that position."""
    m = u.size
    keys = np.sort(u * m + np.arange(m))
    us = keys // m
    head = np.flatnonzero(np.concatenate(([True], us[1:] != us[:-1])))
    pos = keys[head] - us[head] * m
    order = np.argsort(pos)
    return us[head][order], pos[order]


class PromotionSearch:
    """Priority promotion (:func:`hrspec.solver.priority_promotion.priority_promotion`) on
    numpy arrays: regions, layered region attractors, promotions and dominions."""

    def __init__(self, arena: Arena, prio: np.ndarray) -> None:
        n = arena.num_vertices
        self.n = n
        self.prio = prio
        self.maxp = int(prio.max()) if n else -1
        self.byp = np.argsort(prio, kind="stable")
        self.bstart = np.concatenate(([0], np.cumsum(np.bincount(prio, minlength=self.maxp + 1))))
        self.region = prio.copy()
        self.strategy = np.full(n, -1, dtype=np.int64)
        self.solved = np.zeros(n, dtype=bool)
        self.winner = np.zeros(n, dtype=np.uint8)
        self.choice = np.full(n, -1, dtype=np.int64)
        self.regions: list[list[np.ndarray]] = [[] for _ in range(self.maxp + 1)]
        self.att = _Attractors(arena, np.ones(n, dtype=bool), SMALL_LAYER)
        self.owner = self.att.owner
        self.promotions = 0
        self.dominions = 0

    def bucket(self, p: int) -> np.ndarray:
        b = self.byp[self.bstart[p]:self.bstart[p + 1]]
        return b[~self.solved[b] & (self.region[b] == p)]

    def members(self, p: int) -> np.ndarray:
        chunks = self.regions[p]
        vs = chunks[0] if len(chunks) == 1 else np.concatenate(chunks) if chunks else _EMPTY
        return vs[~self.solved[vs] & (self.region[vs] == p)]

    def escapes(self, vs: np.ndarray, p: int) -> np.ndarray:
        """Per vertex of ``vs``: whether it has an unsolved successor in a region below ``p``."""
        a = self.att
        s0 = a.soff[vs]
        lens = a.soff[vs + 1] - s0
        w = a.stgt[_segments(s0, lens)]
        low = (~self.solved[w] & (self.region[w] < p)).astype(np.int64)
        return np.add.reduceat(low, np.cumsum(lens) - lens) > 0 if vs.size else np.zeros(0, bool)

    def attract(self, p: int, layer: np.ndarray) -> None:
        """Grow region ``p`` from ``layer`` inside the subgame of regions ``<= p``."""
        pl = p & 1
        a, region, strategy = self.att, self.region, self.strategy
        while layer.size:
            lens = a.poff[layer + 1] - a.poff[layer]
            eidx = _segments(a.poff[layer], lens)
            u = a.psrc[eidx]
            ok = np.flatnonzero(~self.solved[u] & (region[u] <= p))
            if ok.size == 0:
                return
            gu, first = _first_per_vertex(u[ok])
            src = np.repeat(layer, lens)[ok[first]]
            ru = region[gu]
            mine = self.owner[gu] == pl
            keep = (ru == p) & mine
            keep &= strategy[gu] == -1
            strategy[gu[keep]] = src[keep]
            grab = (ru < p) & mine
            region[gu[grab]] = p
            strategy[gu[grab]] = src[grab]
            opp = np.flatnonzero((ru < p) & ~mine)
            if opp.size:
                forced = opp[~self.escapes(gu[opp], p)]
                region[gu[forced]] = p
                strategy[gu[forced]] = -1
                grab[forced] = True
            layer = gu[grab]
            if layer.size:
                self.regions[p].append(layer)

    def reset(self, p: int) -> None:
        chunks = self.regions[p]
        if chunks:
            vs = np.concatenate(chunks)
            vs = vs[~self.solved[vs] & (self.region[vs] == p)]
            self.region[vs] = self.prio[vs]
            self.strategy[vs] = -1
        self.regions[p] = []

    def setup(self, p: int) -> bool:
        self.reset(p)
        seeds = self.bucket(p)
        if seeds.size == 0:
            return False
        self.strategy[seeds] = -1
        self.regions[p] = [seeds]
        self.attract(p, seeds)
        return True

    def status(self, p: int) -> int:
        """-2 if region ``p`` is open, -1 if it is a dominion, else the region to promote to."""
        pl = p & 1
        top = self.bucket(p)
        mine = self.owner[top] == pl
        if np.any(self.strategy[top[mine]] == -1) or np.any(self.escapes(top[~mine], p)):
            return -2
        vs = self.members(p)
        theirs = vs[self.owner[vs] != pl]
        a = self.att
        s0 = a.soff[theirs]
        w = a.stgt[_segments(s0, a.soff[theirs + 1] - s0)]
        r = self.region[w[~self.solved[w]]]
        higher = r[r > p]
        return int(higher.min()) if higher.size else -1

    def promote(self, low: int, high: int) -> None:
        moved = self.members(low)
        self.region[moved] = high
        self.regions[high].append(moved)
        self.regions[low] = []
        self.attract(high, moved)
        self.promotions += 1

    def dominion(self, p: int) -> None:
        """Solve region ``p`` for its player, then its attractor in the unsolved game."""
        pl = p & 1
        dom = self.members(p)
        mine = dom[self.owner[dom] == pl]
        self.choice[mine] = self.strategy[mine]
        self.att.alive[:] = ~self.solved
        won = self.att.attract(pl, dom, self.choice)
        self.solved[won] = True
        self.winner[won] = pl
        self.dominions += 1

    def run(self) -> None:
        p = self.maxp
        while p >= 0:
            if not self.setup(p):
                p -= 1
                continue
            while True:
                res = self.status(p)
                if res == -2:
                    p -= 1
                    break
                if res == -1:
                    self.dominion(p)
                    p = self.maxp
                    break
                self.promote(p, res)
                p = res
        if not self.solved.all():
            raise RuntimeError("priority promotion left vertices unsolved")

    def solution(self, stats: dict) -> Solution:
        self.choice[self.owner != self.winner] = -1
        out = array("i")
        out.frombytes(self.choice.astype(np.int32).tobytes())
        return Solution(self.winner.tobytes(), out, self.owner.tobytes(), stats)
