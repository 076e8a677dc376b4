"""Parity games: Zielonka's algorithm and small progress measures.

Convention (as PGSolver): *max*-parity; player 0 (the system) wins a play iff the
largest priority seen infinitely often is even.  Both algorithms run without
Python recursion, so game size is limited by memory only.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Sequence

from hrspec.errors import GameError
from hrspec.games.arena import Arena
from hrspec.solver.attractor import AttractorWorkspace
from hrspec.solver.priority_promotion import priority_promotion, priority_promotion_reference
from hrspec.solver.zero_sum import ZeroSumSolution as Solution

__all__ = ["solve_parity", "zielonka", "zielonka_reference", "zielonka_numpy", "small_progress_measures",
           "compress_priorities", "PARITY_ALGORITHMS", "NUMPY_MIN_VERTICES"]

#: Games with at least this many vertices are solved by the numpy kernel
#: (:func:`hrspec.solver.parity_fast.zielonka_numpy`), which gives the same solution.
NUMPY_MIN_VERTICES = 2000


def _check(arena: Arena, priorities: Sequence[int]) -> None:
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

    Games of at least :data:`NUMPY_MIN_VERTICES` vertices go to the numpy kernel
    (:func:`hrspec.solver.parity_fast.zielonka_numpy`), smaller ones -- and games the kernel
    finds to consist of many small subproblems -- to :func:`zielonka_reference`; both return
    the same solution (the tie-breaking is described in :mod:`hrspec.solver.parity_fast`).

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
    if arena.num_vertices >= NUMPY_MIN_VERTICES:
        _check(arena, priorities)
        from hrspec.solver import parity_fast

        prio = parity_fast.compress_priorities_numpy(priorities)
        sol = parity_fast.zielonka_numpy(arena, prio, bail=True)
        if sol is not None:
            return sol
    return zielonka_reference(arena, priorities)


def zielonka_reference(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with Zielonka's recursive algorithm, run on an explicit stack
    in pure Python (the reference the numpy kernel is tested against).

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
    _check(arena, priorities)
    t0 = time.perf_counter()
    n = arena.num_vertices
    prio = compress_priorities(priorities)
    maxp = max(prio) if n else 0
    buckets: list[list[int]] = [[] for _ in range(maxp + 1)]
    for v in range(n):
        buckets[prio[v]].append(v)
    cnt = [len(b) for b in buckets]
    alive = bytearray([1]) * n
    winner = bytearray(n)
    choice = array("i", [-1]) * n
    owner = arena.owner
    ws = AttractorWorkspace(arena)
    soff, stgt = ws._lists()[:2]
    attract = ws.attract

    def kill(vs: list[int]) -> None:
        for v in vs:
            alive[v] = 0
            cnt[prio[v]] -= 1

    def revive(vs: list[int]) -> None:
        for v in vs:
            alive[v] = 1
            cnt[prio[v]] += 1

    # frame: [phase, p_hint, i, saved_list]
    stack: list[list] = [[0, maxp, 0, None]]
    ret: tuple[list[int], list[int]] = ([], [])
    frames = 0
    max_depth = 1
    while stack:
        fr = stack[-1]
        phase = fr[0]
        if phase == 0:
            frames += 1
            p = fr[1]
            while p >= 0 and cnt[p] == 0:
                p -= 1
            if p < 0:
                ret = ([], [])
                stack.pop()
                continue
            i = p & 1
            U = [v for v in buckets[p] if alive[v]]
            for v in U:
                if owner[v] == i:
                    for w in stgt[soff[v]:soff[v + 1]]:
                        if alive[w]:
                            choice[v] = w
                            break
            A = attract(i, U, alive, choice)
            for v in A:
                winner[v] = i
            kill(A)
            fr[0] = 1
            fr[1] = p
            fr[2] = i
            fr[3] = A
            stack.append([0, p - 1, 0, None])
            if len(stack) > max_depth:
                max_depth = len(stack)
        elif phase == 1:
            i = fr[2]
            A = fr[3]
            revive(A)
            w_own, w_opp = (ret[0], ret[1]) if i == 0 else (ret[1], ret[0])
            if not w_opp:
                merged = _merge(A, w_own)
                ret = (merged, []) if i == 0 else ([], merged)
                stack.pop()
                continue
            B = attract(1 - i, w_opp, alive, choice)
            for v in B:
                winner[v] = 1 - i
            kill(B)
            fr[0] = 2
            fr[3] = B
            stack.append([0, fr[1], 0, None])
            if len(stack) > max_depth:
                max_depth = len(stack)
        else:
            i = fr[2]
            B = fr[3]
            revive(B)
            w_own, w_opp = (ret[0], ret[1]) if i == 0 else (ret[1], ret[0])
            merged = _merge(B, w_opp)
            ret = (w_own, merged) if i == 0 else (merged, w_own)
            stack.pop()
    stats = {"algorithm": "zielonka", "calls": frames, "max_depth": max_depth,
             "attractor_calls": ws.calls, "edges_visited": ws.edges,
             "priorities": maxp + 1 if n else 0, "seconds": time.perf_counter() - t0}
    for v in range(n):
        if owner[v] != winner[v]:
            choice[v] = -1
    return Solution(bytes(winner), choice, owner, stats)


def _spm_even(arena: Arena, prio: list[int]) -> tuple[bytearray, array]:
    """Small progress measures for player 0; returns (won-by-0 mask, player-0 choices)."""
    n = arena.num_vertices
    maxp = max(prio) if n else 0
    top_odd = maxp if maxp & 1 else maxp - 1
    odds = list(range(top_odd, 0, -2))  # tuple positions: highest odd priority first
    k = len(odds)
    bound = [0] * k
    for p in prio:
        if p & 1:
            bound[(top_odd - p) // 2] += 1
    TOP = None
    zero = (0,) * k
    rho: list = [zero] * n
    owner = arena.owner
    soff, stgt = arena.succ_offsets, arena.succ_targets
    poff, psrc = arena.pred_offsets, arena.pred_sources

    def keep(p: int) -> int:
        # number of leading tuple positions with odd priority >= p
        if p > top_odd:
            return 0
        return (top_odd - p) // 2 + 1

    def prog(v: int, m) -> tuple | None:
        if m is TOP:
            return TOP
        p = prio[v]
        kk = keep(p)
        if not (p & 1):
            return m[:kk] + (0,) * (k - kk)
        head = list(m[:kk])
        j = kk - 1
        while j >= 0:
            if head[j] < bound[j]:
                head[j] += 1
                return tuple(head) + (0,) * (k - kk)
            head[j] = 0
            j -= 1
        return TOP

    def less(a, b) -> bool:  # a < b with TOP largest
        if a is TOP:
            return False
        if b is TOP:
            return True
        return a < b

    work = list(range(n))
    queued = bytearray([1]) * n
    while work:
        v = work.pop()
        queued[v] = 0
        cur = rho[v]
        if cur is TOP:
            continue
        best = None
        first = True
        for w in stgt[soff[v]:soff[v + 1]]:
            m = prog(v, rho[w])
            if first:
                best = m
                first = False
            elif owner[v] == 0:
                if less(m, best):
                    best = m
            else:
                if less(best, m):
                    best = m
        if less(cur, best):
            rho[v] = best
            for u in psrc[poff[v]:poff[v + 1]]:
                if not queued[u] and rho[u] is not TOP:
                    queued[u] = 1
                    work.append(u)
    won = bytearray(n)
    choice = array("i", [-1]) * n
    for v in range(n):
        if rho[v] is not TOP:
            won[v] = 1
            if owner[v] == 0:
                best_w, best = -1, TOP
                for w in stgt[soff[v]:soff[v + 1]]:
                    m = prog(v, rho[w])
                    if best_w < 0 or less(m, best):
                        best_w, best = w, m
                choice[v] = best_w
    return won, choice


def small_progress_measures(arena: Arena, priorities: Sequence[int]) -> Solution:
    """Solve a max-parity game with Jurdziński's small progress measures (both players).

    Player 0's region and strategy come from progress measures on the game, player
    1's from progress measures on the dual game (priorities + 1, owners swapped).
    Exponential in the number of odd priorities; meant for cross-checking.
    """
    _check(arena, priorities)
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
    _check(arena, priorities)
    from hrspec.solver import parity_fast

    return parity_fast.zielonka_numpy(arena, parity_fast.compress_priorities_numpy(priorities))


PARITY_ALGORITHMS = {"zielonka": zielonka, "zielonka-ref": zielonka_reference,
                     "zielonka-numpy": zielonka_numpy, "pp": priority_promotion,
                     "pp-ref": priority_promotion_reference, "spm": small_progress_measures}


def solve_parity(arena: Arena, priorities: Sequence[int], algorithm: str = "zielonka") -> Solution:
    """Solve a max-parity game (even = player 0 = system wins).

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
    algorithm : {"zielonka", "zielonka-ref", "zielonka-numpy", "pp", "pp-ref", "spm"}
        ``zielonka`` (the numpy kernel on large games, else pure Python), ``zielonka-ref``
        (always pure Python), ``zielonka-numpy`` (always numpy) -- all three give the same
        solution --, ``pp`` (priority promotion on numpy arrays,
        :mod:`hrspec.solver.priority_promotion`), ``pp-ref`` (the same search in pure Python)
        or ``spm``.
    """
    try:
        fn = PARITY_ALGORITHMS[algorithm]
    except KeyError:
        raise GameError(f"unknown parity algorithm {algorithm!r} (choose from {', '.join(PARITY_ALGORITHMS)})") from None
    return fn(arena, priorities)
