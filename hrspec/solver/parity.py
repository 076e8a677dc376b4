"""Parity games: Zielonka's algorithm and small progress measures.

Convention (as PGSolver): *max*-parity; player 0 (the system) wins a play iff the
largest priority seen infinitely often is even.  Both algorithms run without
Python recursion, so game size is limited by memory only.
"""

from __future__ import annotations

import importlib
import sys
import time
from array import array
from collections.abc import Sequence
from typing import TYPE_CHECKING

from hrspec.errors import GameError
from hrspec.games.arena import Arena
from hrspec.solver.attractor import AttractorWorkspace
from hrspec.solver.priority_promotion import (priority_promotion, priority_promotion_jit,
                                              priority_promotion_reference)
from hrspec.solver.zero_sum import ZeroSumSolution as Solution

if TYPE_CHECKING:
    import numpy as np

__all__ = ["solve_parity", "zielonka", "zielonka_reference", "zielonka_numpy", "zielonka_jit",
           "small_progress_measures", "compress_priorities", "check_priorities", "PARITY_ALGORITHMS",
           "NUMPY_MIN_VERTICES"]

#: Games with at least this many vertices are solved by the numpy kernel
#: (:func:`hrspec.solver.parity_fast.zielonka_arrays`), which gives the same solution.
NUMPY_MIN_VERTICES = 2000


def check_priorities(arena: Arena, priorities: Sequence[int]) -> None:
    """GameError unless ``priorities`` holds one non-negative int per vertex of ``arena``."""
    if len(priorities) != arena.num_vertices:
        raise GameError(f"parity game: {len(priorities)} priorities for {arena.num_vertices} vertices")
    if isinstance(priorities, array) and priorities.typecode in "bhilq" and len(priorities):
        if min(priorities) < 0:
            raise GameError(f"parity game: priority {min(priorities)!r} is not a non-negative integer")
        return
    for p in priorities:
        if not isinstance(p, int) or p < 0:
            raise GameError(f"parity game: priority {p!r} is not a non-negative integer")


def compress_priorities(priorities: Sequence[int]) -> list[int]:
    """Smallest priorities with the same order and parity (equivalent parity condition)."""
    distinct = sorted(set(priorities))
    remap: dict[int, int] = {}
    cur = -1
    for p in distinct:
        if cur < 0:
            cur = p & 1
        elif (cur & 1) != (p & 1):
            cur += 1
        remap[p] = cur
    return [remap[p] for p in priorities]


def _merge(a: list[int], b: list[int]) -> list[int]:
    """Union of two disjoint lists, extending the longer one (small-to-large)."""
    if len(a) < len(b):
        a, b = b, a
    a.extend(b)
    return a


def zielonka(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with Zielonka's recursive algorithm.

    Once the compiled kernel (:func:`zielonka_jit`) has been loaded in this process, every
    game goes to it.  Before that, games of at least :data:`NUMPY_MIN_VERTICES` vertices go
    to the numpy kernel (:func:`hrspec.solver.parity_fast.zielonka_arrays`), smaller ones --
    and games the numpy kernel finds to consist of many small subproblems -- to
    :func:`zielonka_reference`.  All of them return the same solution (the tie-breaking is
    described in :mod:`hrspec.solver.parity_fast`).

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
    jit = sys.modules.get("hrspec.solver.parity_jit")
    if jit is not None and jit.loaded():
        return zielonka_jit(arena, priorities)
    if arena.num_vertices >= NUMPY_MIN_VERTICES:
        check_priorities(arena, priorities)
        from hrspec.solver import parity_fast

        prio = parity_fast.compress_priorities_numpy(priorities)
        sol = parity_fast.zielonka_arrays(arena, prio, bail=True)
        if sol is not None:
            return sol
    return zielonka_reference(arena, priorities)


class _Recursion:
    """Zielonka's recursion in pure Python on an explicit stack of frames
    ``[phase, priority, player, vertex list]``; ``ret`` is the last call's pair of regions."""

    def __init__(self, arena: Arena, prio: list[int]) -> None:
        n = arena.num_vertices
        self.prio = prio
        self.maxp = max(prio) if n else 0
        self.buckets: list[list[int]] = [[] for _ in range(self.maxp + 1)]
        for v in range(n):
            self.buckets[prio[v]].append(v)
        self.cnt = [len(b) for b in self.buckets]
        self.alive = bytearray([1]) * n
        self.winner = bytearray(n)
        self.choice = array("i", [-1]) * n
        self.owner = arena.owner
        self.ws = AttractorWorkspace(arena)
        self.soff, self.stgt = arena.succ_offsets.tolist(), arena.succ_targets.tolist()
        self.ret: tuple[list[int], list[int]] = ([], [])
        self.frames = 0
        self.max_depth = 1

    def take(self, player: int, vs: list[int]) -> None:
        """Give ``vs`` to ``player`` and remove it from the subgame."""
        alive, cnt, prio, winner = self.alive, self.cnt, self.prio, self.winner
        for v in vs:
            winner[v] = player
            alive[v] = 0
            cnt[prio[v]] -= 1

    def revive(self, vs: list[int]) -> None:
        alive, cnt, prio = self.alive, self.cnt, self.prio
        for v in vs:
            alive[v] = 1
            cnt[prio[v]] += 1

    def enter(self, fr: list) -> bool:
        """Phase 0: attract to the top priority; False if the subgame is empty."""
        self.frames += 1
        p, cnt, alive = fr[1], self.cnt, self.alive
        while p >= 0 and cnt[p] == 0:
            p -= 1
        if p < 0:
            self.ret = ([], [])
            return False
        i = p & 1
        U = [v for v in self.buckets[p] if alive[v]]
        soff, stgt, owner, choice = self.soff, self.stgt, self.owner, self.choice
        for v in U:
            if owner[v] == i:
                for w in stgt[soff[v]:soff[v + 1]]:
                    if alive[w]:
                        choice[v] = w
                        break
        A = self.ws.attract(i, U, alive, choice)
        self.take(i, A)
        fr[:] = [1, p, i, A]
        return True

    def after_first(self, fr: list) -> bool:
        """Phase 1: False if the player of the top priority wins the whole subgame."""
        i, A = fr[2], fr[3]
        self.revive(A)
        w_own, w_opp = self.ret if i == 0 else self.ret[::-1]
        if not w_opp:
            merged = _merge(A, w_own)
            self.ret = (merged, []) if i == 0 else ([], merged)
            return False
        B = self.ws.attract(1 - i, w_opp, self.alive, self.choice)
        self.take(1 - i, B)
        fr[0], fr[3] = 2, B
        return True

    def after_second(self, fr: list) -> None:
        i, B = fr[2], fr[3]
        self.revive(B)
        w_own, w_opp = self.ret if i == 0 else self.ret[::-1]
        merged = _merge(B, w_opp)
        self.ret = (w_own, merged) if i == 0 else (merged, w_own)

    def run(self) -> None:
        stack: list[list] = [[0, self.maxp, 0, None]]
        while stack:
            fr = stack[-1]
            if fr[0] == 0:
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


def zielonka_reference(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with Zielonka's recursive algorithm, run on an explicit stack
    in pure Python (the reference the numpy and compiled kernels are tested against).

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
    check_priorities(arena, priorities)
    t0 = time.perf_counter()
    n = arena.num_vertices
    rec = _Recursion(arena, compress_priorities(priorities))
    rec.run()
    stats = {"algorithm": "zielonka", "calls": rec.frames, "max_depth": rec.max_depth,
             "attractor_calls": rec.ws.calls, "edges_visited": rec.ws.edges,
             "priorities": rec.maxp + 1 if n else 0, "seconds": time.perf_counter() - t0}
    owner, winner, choice = arena.owner, rec.winner, rec.choice
    for v in range(n):
        if owner[v] != winner[v]:
            choice[v] = -1
    return Solution(bytes(winner), choice, owner, stats)


class _Measures:
    """Progress measures for player 0: tuples with one counter per odd priority (highest
    first); ``None`` is the top element."""

    def __init__(self, prio: list[int]) -> None:
        maxp = max(prio) if prio else 0
        self.prio = prio
        self.top_odd = maxp if maxp & 1 else maxp - 1
        self.k = len(range(self.top_odd, 0, -2))
        self.bound = [0] * self.k
        for p in prio:
            if p & 1:
                self.bound[(self.top_odd - p) // 2] += 1
        self.zero = (0,) * self.k

    def keep(self, p: int) -> int:
        """The number of leading tuple positions with odd priority >= ``p``."""
        return 0 if p > self.top_odd else (self.top_odd - p) // 2 + 1

    def prog(self, v: int, m: tuple | None) -> tuple | None:
        """The least measure at ``v`` that is progressive towards a successor measured ``m``."""
        if m is None:
            return None
        p = self.prio[v]
        kk = self.keep(p)
        pad = (0,) * (self.k - kk)
        if not (p & 1):
            return m[:kk] + pad
        head = list(m[:kk])
        j = kk - 1
        while j >= 0:
            if head[j] < self.bound[j]:
                head[j] += 1
                return tuple(head) + pad
            head[j] = 0
            j -= 1
        return None

    @staticmethod
    def less(a: tuple | None, b: tuple | None) -> bool:
        """``a < b`` with ``None`` the largest."""
        if a is None:
            return False
        return b is None or a < b


def _spm_best(arena: Arena, ms: _Measures, rho: list, v: int) -> tuple[int, tuple | None]:
    """The successor of ``v`` its owner picks (least measure for player 0, greatest for
    player 1; the first in successor order on ties) and the measure it gives ``v``."""
    soff, stgt = arena.succ_offsets, arena.succ_targets
    best_w, best = -1, None
    for w in stgt[soff[v]:soff[v + 1]]:
        m = ms.prog(v, rho[w])
        if best_w < 0 or (ms.less(m, best) if arena.owner[v] == 0 else ms.less(best, m)):
            best_w, best = w, m
    return best_w, best


def _spm_even(arena: Arena, prio: list[int]) -> tuple[bytearray, array]:
    """Small progress measures for player 0; returns (won-by-0 mask, player-0 choices)."""
    n = arena.num_vertices
    ms = _Measures(prio)
    rho: list[tuple | None] = [ms.zero] * n
    poff, psrc = arena.pred_offsets, arena.pred_sources
    work = list(range(n))
    queued = bytearray([1]) * n
    while work:
        v = work.pop()
        queued[v] = 0
        if rho[v] is None:
            continue
        best = _spm_best(arena, ms, rho, v)[1]
        if ms.less(rho[v], best):
            rho[v] = best
            for u in psrc[poff[v]:poff[v + 1]]:
                if not queued[u] and rho[u] is not None:
                    queued[u] = 1
                    work.append(u)
    won = bytearray(n)
    choice = array("i", [-1]) * n
    for v in range(n):
        if rho[v] is not None:
            won[v] = 1
            if arena.owner[v] == 0:
                choice[v] = _spm_best(arena, ms, rho, v)[0]
    return won, choice


def small_progress_measures(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with Jurdziński's small progress measures (both players).

    Player 0's region and strategy come from progress measures on the game, player
    1's from progress measures on the dual game (priorities + 1, owners swapped).
    Exponential in the number of odd priorities; meant for cross-checking.
    """
    check_priorities(arena, priorities)
    t0 = time.perf_counter()
    n = arena.num_vertices
    prio = compress_priorities(priorities)
    won0, ch0 = _spm_even(arena, prio)
    dual = arena.with_owner(bytes(1 - o for o in arena.owner))
    won1, ch1 = _spm_even(dual, [p + 1 for p in prio])
    winner = bytearray(n)
    choice = array("i", [-1]) * n
    owner = arena.owner
    for v in range(n):
        if won0[v] == won1[v]:
            raise RuntimeError("small progress measures: the two players' regions overlap or leave a gap")
        if won0[v]:
            if owner[v] == 0:
                choice[v] = ch0[v]
        else:
            winner[v] = 1
            if owner[v] == 1:
                choice[v] = ch1[v]
    stats = {"algorithm": "spm", "seconds": time.perf_counter() - t0}
    return Solution(bytes(winner), choice, owner, stats)


def zielonka_numpy(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Zielonka's algorithm on the numpy kernel whatever the game's size (same solution as
    :func:`zielonka_reference`)."""
    check_priorities(arena, priorities)
    return _on_arrays(arena, priorities)


def _on_arrays(arena: Arena, priorities: Sequence[int] | np.ndarray) -> Solution:
    from hrspec.solver import parity_fast

    sol = parity_fast.zielonka_arrays(arena, parity_fast.compress_priorities_numpy(priorities))
    if sol is None:  # only with bail=True
        raise RuntimeError("zielonka_arrays gave up without bail")
    return sol


def zielonka_jit(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Zielonka's algorithm compiled with numba (:mod:`hrspec.solver.parity_jit`), same
    solution as :func:`zielonka_reference`; the numpy kernel where numba is not installed.

    The first call in a process loads the compiled code (compiling it once per
    installation); :func:`zielonka` then uses it for every game.
    """
    import numpy as np

    if isinstance(priorities, array) and priorities.typecode in "bhilq" and len(priorities):
        prio = np.frombuffer(priorities, dtype=f"i{priorities.itemsize}").astype(np.int64)
        if prio.size != arena.num_vertices or prio.min() < 0:
            check_priorities(arena, priorities)
    else:
        check_priorities(arena, priorities)
        if priorities and max(priorities) >= 2 ** 63:
            return zielonka_reference(arena, priorities)
        prio = np.asarray(priorities, dtype=np.int64)
    try:
        jit = importlib.import_module("hrspec.solver.parity_jit")
    except ImportError:
        return _on_arrays(arena, prio)
    return jit.zielonka_compiled(arena, prio)


PARITY_ALGORITHMS = {"zielonka": zielonka, "zielonka-ref": zielonka_reference,
                     "zielonka-numpy": zielonka_numpy, "zielonka-jit": zielonka_jit,
                     "pp": priority_promotion, "pp-ref": priority_promotion_reference,
                     "pp-jit": priority_promotion_jit, "spm": small_progress_measures}


def solve_parity(arena: Arena, priorities: Sequence[int], algorithm: str = "zielonka") -> Solution:
    """Solve a max-parity game (even = player 0 = system wins).

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
    algorithm : {"zielonka", "zielonka-ref", "zielonka-numpy", "zielonka-jit", "pp", "pp-ref", "pp-jit", "spm"}
        ``zielonka`` (the compiled kernel once loaded, else the numpy kernel on large games
        and pure Python on small ones, see :func:`zielonka`), ``zielonka-ref`` (always pure
        Python), ``zielonka-numpy`` (always numpy), ``zielonka-jit`` (compiled with numba)
        -- all four give the same solution --, ``pp`` (priority promotion on numpy arrays,
        :mod:`hrspec.solver.priority_promotion`), ``pp-ref`` (the same search in pure Python),
        ``pp-jit`` (``pp-ref``'s search compiled with numba, the same solution as ``pp-ref``)
        or ``spm``.
    """
    try:
        fn = PARITY_ALGORITHMS[algorithm]
    except KeyError:
        raise GameError(f"unknown parity algorithm {algorithm!r} (choose from {', '.join(PARITY_ALGORITHMS)})") from None
    return fn(arena, priorities)
