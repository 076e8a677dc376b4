"""Parity games: priority promotion (PP).

Priority promotion (Benerecetti, Dell'Erba and Mogavero, 2016) builds, from the highest
priority down, a *region* per priority: the attractor, for the priority's player, of its
vertices inside the subgame of the vertices in no higher region.  A region the opponent
cannot leave inside that subgame is *closed*; if the opponent cannot leave it at all it is a
dominion, which (with its attractor) is solved and removed.  Otherwise the region is
*promoted*: merged into the lowest higher region the opponent can escape to, which grows by
attraction; the regions below it are rebuilt.  The search order follows the PP solver of
the oink collection.  Max-parity convention as in :mod:`hrspec.solver.parity`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import ZeroSumSolution as Solution

__all__ = ["priority_promotion", "priority_promotion_reference", "priority_promotion_jit"]

_OUT = -2  # region of a solved (removed) vertex


class _PP:
    """State of one priority-promotion run (vertices in the order of their priorities)."""

    def __init__(self, arena: Arena, prio: list[int]) -> None:
        n = arena.num_vertices
        self.prio = prio
        self.owner = list(arena.owner)
        self.soff = arena.succ_offsets.tolist()
        self.stgt = arena.succ_targets.tolist()
        self.poff = arena.pred_offsets.tolist()
        self.psrc = arena.pred_sources.tolist()
        self.byp = sorted(range(n), key=prio.__getitem__)
        top = max(prio) if n else 0
        self.regions: list[list[int]] = [[] for _ in range(top + 1)]
        self.region = list(prio)
        self.strategy = [-1] * n
        self.solved = bytearray(n)
        self.winner = bytearray(n)
        self.choice = [-1] * n
        self.outcount = [self.soff[v + 1] - self.soff[v] for v in range(n)]
        self.inverse = [0] * (top + 1)
        self.promotions = 0
        self.dominions = 0

    def succ(self, v: int) -> list[int]:
        return self.stgt[self.soff[v]:self.soff[v + 1]]

    def attract(self, p: int, queue: list[int]) -> None:
        """Grow region ``p`` by attraction from ``queue`` (a stack) inside its subgame."""
        pl = p & 1
        region, strategy, solved, owner = self.region, self.strategy, self.solved, self.owner
        rv = self.regions[p]
        psrc, poff = self.psrc, self.poff
        while queue:
            cur = queue.pop()
            for u in psrc[poff[cur]:poff[cur + 1]]:
                ru = region[u]
                if solved[u] or ru > p:
                    continue
                if ru == p:
                    if owner[u] == pl and strategy[u] == -1:
                        strategy[u] = cur
                elif owner[u] == pl:
                    rv.append(u)
                    region[u] = p
                    strategy[u] = cur
                    queue.append(u)
                elif not any(not solved[w] and region[w] < p for w in self.succ(u)):
                    rv.append(u)
                    region[u] = p
                    strategy[u] = -1
                    queue.append(u)

    def reset(self, p: int) -> None:
        """Return the vertices of region ``p`` to their own priorities."""
        region, prio = self.region, self.prio
        for v in self.regions[p]:
            if self.solved[v]:
                region[v] = _OUT
            elif region[v] == p:
                region[v] = prio[v]
                self.strategy[v] = -1
        self.regions[p] = []

    def setup(self, i: int, p: int) -> bool:
        """Rebuild region ``p`` from its vertices at positions ``i``, ``i-1``, ... ; False if empty."""
        if self.regions[p]:
            self.reset(p)
        rv = self.regions[p]
        byp, prio, region = self.byp, self.prio, self.region
        while i >= 0 and prio[byp[i]] == p:
            v = byp[i]
            i -= 1
            if region[v] == _OUT:
                continue
            if self.solved[v]:
                region[v] = _OUT
            elif region[v] == p:
                rv.append(v)
                self.strategy[v] = -1
        if not rv:
            return False
        self.attract(p, list(rv))
        return True

    def status(self, i: int, p: int) -> int:
        """-2 if region ``p`` is open, -1 if it is a dominion, else the region to promote to."""
        pl = p & 1
        byp, prio, region, solved = self.byp, self.prio, self.region, self.solved
        while i >= 0 and prio[byp[i]] == p:
            v = byp[i]
            i -= 1
            if solved[v] or region[v] > p:
                continue
            if self.owner[v] == pl:
                if self.strategy[v] == -1:
                    return -2
            elif any(not solved[w] and region[w] < p for w in self.succ(v)):
                return -2
        lowest = -1
        for v in self.regions[p]:
            if self.owner[v] != pl:
                for w in self.succ(v):
                    r = region[w]
                    if not solved[w] and r > p and (lowest == -1 or r < lowest):
                        lowest = r
        return lowest

    def promote(self, low: int, high: int) -> None:
        moved = self.regions[low]
        for v in moved:
            self.region[v] = high
        self.regions[high].extend(moved)
        self.regions[low] = []
        self.attract(high, list(moved))
        self.promotions += 1

    def dominion(self, p: int) -> None:
        """Solve region ``p`` for its player, then its attractor in the remaining game."""
        pl = p & 1
        todo: list[int] = []
        for v in self.regions[p]:
            self._solve(v, pl, self.strategy[v] if self.owner[v] == pl else -1, todo)
        self.dominions += 1
        psrc, poff, owner = self.psrc, self.poff, self.owner
        while todo:
            v = todo.pop()
            w = self.winner[v]
            for u in psrc[poff[v]:poff[v + 1]]:
                if self.solved[u]:
                    continue
                if owner[u] == w:
                    self._solve(u, w, v, todo)
                else:
                    self.outcount[u] -= 1
                    if self.outcount[u] == 0:
                        self._solve(u, w, -1, todo)

    def _solve(self, v: int, w: int, move: int, todo: list[int]) -> None:
        self.solved[v] = 1
        self.winner[v] = w
        self.choice[v] = move
        todo.append(v)

    def run(self) -> None:
        n = len(self.prio)
        byp, prio, region, solved = self.byp, self.prio, self.region, self.solved
        i = n - 1
        while i >= 0:
            p = prio[byp[i]]
            while i >= 0 and prio[byp[i]] == p and (solved[byp[i]] or region[byp[i]] > p):
                i -= 1
            if i < 0:
                break
            if prio[byp[i]] != p:
                if self.regions[p]:
                    self.reset(p)
                continue
            self.inverse[p] = i
            if not self.setup(i, p):
                i = self._below(i, p)
                continue
            while True:
                res = self.status(i, p)
                if res == -2:
                    i = self._below(i, p)
                    break
                if res == -1:
                    self.dominion(p)
                    i = n - 1
                    break
                self.promote(p, res)
                i, p = self.inverse[res], res

    def _below(self, i: int, p: int) -> int:
        while i >= 0 and self.prio[self.byp[i]] == p:
            i -= 1
        return i


def priority_promotion_reference(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with priority promotion, in pure Python (attractors as stacks,
    as oink's PP).

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
        Non-negative priority per vertex.

    Returns
    -------
    Solution
        Both winning regions and positional winning strategies (the regions are those of
        every other parity solver; the strategies may differ from Zielonka's).
    """
    from hrspec.solver.parity import check_priorities, compress_priorities

    check_priorities(arena, priorities)
    t0 = time.perf_counter()
    pp = _PP(arena, compress_priorities(priorities))
    pp.run()
    from array import array

    choice = array("i", pp.choice)
    for v in range(arena.num_vertices):
        if arena.owner[v] != pp.winner[v]:
            choice[v] = -1
    stats = {"algorithm": "pp-ref", "promotions": pp.promotions, "dominions": pp.dominions,
             "seconds": time.perf_counter() - t0}
    return Solution(bytes(pp.winner), choice, bytes(arena.owner), stats)


def priority_promotion(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with priority promotion on numpy arrays.

    The search is that of :func:`priority_promotion_reference`; attractors grow layer by
    layer (breadth first), so a vertex's strategy is the first successor, in predecessor-list
    order of the previous layer, that attracted it.

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
        Non-negative priority per vertex.

    Returns
    -------
    Solution
        Both winning regions and positional winning strategies (the regions are those of
        every other parity solver; the strategies may differ from Zielonka's).
    """
    from hrspec.solver import parity_fast
    from hrspec.solver.parity import check_priorities

    check_priorities(arena, priorities)
    t0 = time.perf_counter()
    run = parity_fast.PromotionSearch(arena, parity_fast.compress_priorities_numpy(priorities))
    run.run()
    stats = {"algorithm": "pp", "promotions": run.promotions, "dominions": run.dominions,
             "seconds": time.perf_counter() - t0}
    return run.solution(stats)


def priority_promotion_jit(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with priority promotion compiled with numba
    (:mod:`hrspec.solver.pp_jit`): the solution of :func:`priority_promotion_reference`,
    strategies included; :func:`priority_promotion` where numba is not installed.

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
        Non-negative priority per vertex.

    Returns
    -------
    Solution
        Both winning regions and positional winning strategies.
    """
    import importlib

    from hrspec.solver import parity_fast
    from hrspec.solver.parity import check_priorities

    check_priorities(arena, priorities)
    try:
        jit = importlib.import_module("hrspec.solver.pp_jit")
    except ImportError:
        return priority_promotion(arena, priorities)
    return jit.priority_promotion_compiled(arena, parity_fast.compress_priorities_numpy(priorities))
