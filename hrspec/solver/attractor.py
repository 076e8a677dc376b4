"""Attractors, reachability and safety games, in O(|V| + |E|) with counters."""

from __future__ import annotations

import time
from array import array
from collections.abc import Iterable

from hrspec.errors import GameError
from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import ZeroSumSolution

__all__ = ["AttractorWorkspace", "attractor", "reach_within", "solve_reachability", "solve_safety",
           "vertex_mask"]


def vertex_mask(arena: Arena, vertices: Iterable[int]) -> bytearray:
    """A 0/1 mask of a vertex set; GameError on an out-of-range vertex."""
    n = arena.num_vertices
    mask = bytearray(n)
    for v in vertices:
        if not isinstance(v, int) or v < 0 or v >= n:
            raise GameError(f"vertex {v!r} is not a vertex of the arena (0..{n - 1})")
        mask[v] = 1
    return mask


class AttractorWorkspace:
    """Reusable scratch arrays for repeated attractor computations on one arena.

    Parameters
    ----------
    arena : Arena
        The arena; attractors may be restricted to a subgame given by ``alive``.
    """

    __slots__ = ("arena", "mark", "count", "cstamp", "stamp", "calls", "edges", "_csr")

    def __init__(self, arena: Arena) -> None:
        n = arena.num_vertices
        self.arena = arena
        self.mark = [0] * n
        self.count = [0] * n
        self.cstamp = [0] * n
        self.stamp = 0
        self.calls = 0
        self.edges = 0
        self._csr: tuple[list, list, list, list] | None = None

    def _lists(self) -> tuple[list, list, list, list]:
        """The arena's CSR arrays as lists (iterating a list does not box its ints)."""
        csr = self._csr
        if csr is None:
            ar = self.arena
            csr = self._csr = (ar.succ_offsets.tolist(), ar.succ_targets.tolist(),
                               ar.pred_offsets.tolist(), ar.pred_sources.tolist())
        return csr

    def attract(self, player: int, seeds: list[int], alive: bytearray | None,
                choice: array | list | None) -> list[int]:
        """Attractor of ``player`` to ``seeds`` inside the subgame ``alive``.

        Parameters
        ----------
        player : int
            The attracting player.
        seeds : list of int
            Target vertices (all alive).
        alive : bytearray or None
            Subgame mask (None = the whole arena).  The subgame must be serial.
        choice : array or list, optional
            Where to record, for each attracted vertex of ``player`` not in ``seeds``,
            a successor one step closer to the seeds.

        Returns
        -------
        list of int
            The attractor, seeds first, in the order vertices were attracted.
        """
        self.stamp += 1
        self.calls += 1
        if alive is None:
            return self._attract_full(player, seeds, choice)
        st = self.stamp
        mark, count, cstamp = self.mark, self.count, self.cstamp
        owner = self.arena.owner
        soff, stgt, poff, psrc = self._lists()
        alive_at = alive.__getitem__
        queue: list[int] = []
        append = queue.append
        for v in seeds:
            if mark[v] != st:
                mark[v] = st
                append(v)
        edges = 0

        for v in queue:  # the list grows while we iterate: a FIFO queue
            a, b = poff[v], poff[v + 1]
            edges += b - a
            for u in psrc[a:b]:
                if mark[u] == st or not alive[u]:
                    continue
                if owner[u] == player:
                    mark[u] = st
                    if choice is not None:
                        choice[u] = v
                    append(u)
                else:
                    if cstamp[u] != st:
                        cstamp[u] = st
                        # alive successors, minus the edge to v
                        c = len(list(filter(alive_at, stgt[soff[u]:soff[u + 1]]))) - 1
                    else:
                        c = count[u] - 1
                    if c == 0:
                        mark[u] = st
                        append(u)
                    else:
                        count[u] = c
        self.edges += edges
        return queue

    def _attract_full(self, player: int, seeds: list[int], choice) -> list[int]:
        """:meth:`attract` on the whole arena (no subgame mask): counters start at out-degrees."""
        st = self.stamp
        mark, count, cstamp = self.mark, self.count, self.cstamp
        owner = self.arena.owner
        soff, _, poff, psrc = self._lists()
        queue: list[int] = []
        append = queue.append
        for v in seeds:
            if mark[v] != st:
                mark[v] = st
                append(v)
        edges = 0

        for v in queue:  # the list grows while we iterate: a FIFO queue
            a, b = poff[v], poff[v + 1]
            edges += b - a
            for u in psrc[a:b]:
                if mark[u] == st:
                    continue
                if owner[u] == player:
                    mark[u] = st
                    if choice is not None:
                        choice[u] = v
                    append(u)
                else:
                    if cstamp[u] != st:
                        cstamp[u] = st
                        c = soff[u + 1] - soff[u] - 1
                    else:
                        c = count[u] - 1
                    if c == 0:
                        mark[u] = st
                        append(u)
                    else:
                        count[u] = c
        self.edges += edges
        return queue

    def in_last(self, v: int) -> bool:
        """Whether ``v`` belongs to the most recent attractor."""
        return self.mark[v] == self.stamp


def reach_within(arena: Arena, region, starts: Iterable[int], ends) -> bool:
    """Whether every vertex that plays from ``starts`` reach lies in ``region`` (a mask);
    plays stop at the vertices of ``ends``."""
    seen = set(starts)
    todo = list(seen)
    while todo:
        v = todo.pop()
        if not region[v]:
            return False
        if v not in ends:
            for w in arena.successors(v):
                if w not in seen:
                    seen.add(w)
                    todo.append(w)
    return True


def attractor(arena: Arena, player: int, target: Iterable[int]) -> tuple[frozenset[int], dict[int, int]]:
    """Attractor of ``player`` to ``target`` in the whole arena.

    Returns
    -------
    (frozenset, dict)
        The attractor and, for ``player``'s attracted vertices outside ``target``, a
        successor one step closer to ``target``.
    """
    if player not in (0, 1):
        raise GameError(f"player must be 0 or 1, not {player!r}")
    tl = list(target)
    vertex_mask(arena, tl)
    seeds = sorted(set(tl))
    ws = AttractorWorkspace(arena)
    choice = array("i", [-1]) * arena.num_vertices
    attr = ws.attract(player, seeds, None, choice)
    return frozenset(attr), {v: choice[v] for v in attr if choice[v] >= 0}


def _first_in(arena: Arena, v: int, mask) -> int:
    for w in arena.succ_targets[arena.succ_offsets[v]:arena.succ_offsets[v + 1]]:
        if mask[w]:
            return w
    return -1


def solve_reachability(arena: Arena, target: Iterable[int], player: int = 0) -> ZeroSumSolution:
    """Reachability game: ``player`` wins plays that visit ``target``.

    The opponent's strategy (a safety strategy) stays outside the attractor; the
    reacher's strategy, once on the target, moves anywhere (the play is already won).
    """
    t0 = time.perf_counter()
    n = arena.num_vertices
    mask = vertex_mask(arena, target)
    ws = AttractorWorkspace(arena)
    choice = array("i", [-1]) * n
    attr = ws.attract(player, [v for v in range(n) if mask[v]], None, choice)
    opp = 1 - player
    winner = bytearray([opp]) * n
    for v in attr:
        winner[v] = player
    owner = arena.owner
    off, tgt = arena.succ_offsets, arena.succ_targets
    for v in range(n):
        if winner[v] == player:
            if owner[v] == player and mask[v]:
                choice[v] = tgt[off[v]]
        elif owner[v] == opp:
            choice[v] = _first_in(arena, v, _WinnerIs(winner, opp))
    stats = {"algorithm": "attractor", "attractor_calls": ws.calls, "edges_visited": ws.edges,
             "seconds": time.perf_counter() - t0}
    return ZeroSumSolution(bytes(winner), choice, owner, stats)


class _WinnerIs:
    """Mask view ``m[v] == (winner[v] == player)``."""

    __slots__ = ("w", "p")

    def __init__(self, winner, player: int) -> None:
        self.w = winner
        self.p = player

    def __getitem__(self, v: int) -> bool:
        return self.w[v] == self.p


def solve_safety(arena: Arena, safe: Iterable[int], player: int = 0) -> ZeroSumSolution:
    """Safety game: ``player`` wins plays that stay in ``safe`` forever."""
    mask = vertex_mask(arena, safe)
    unsafe = [v for v in range(arena.num_vertices) if not mask[v]]
    sol = solve_reachability(arena, unsafe, 1 - player)
    stats = dict(sol.stats)
    stats["algorithm"] = "attractor (safety)"
    return ZeroSumSolution(sol.winner, sol.choice, sol.owner, stats)
