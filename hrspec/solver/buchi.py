"""Büchi, co-Büchi and generalised Büchi games (nested attractors)."""

from __future__ import annotations

import time
from array import array
from collections.abc import Iterable, Sequence

from hrspec.errors import GameError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.solver.attractor import AttractorWorkspace, vertex_mask
from hrspec.solver.zero_sum import ZeroSumSolution

__all__ = ["solve_buchi", "solve_cobuchi", "solve_generalized_buchi", "degeneralize"]


def _buchi(arena: Arena, mask: bytearray, player: int, algorithm: str) -> ZeroSumSolution:
    """``player`` wins iff the play visits ``mask`` infinitely often."""
    t0 = time.perf_counter()
    n = arena.num_vertices
    opp = 1 - player
    owner = arena.owner
    soff, stgt = arena.succ_offsets, arena.succ_targets
    alive = bytearray([1]) * n
    winner = bytearray([player]) * n
    choice = array("i", [-1]) * n
    ws = AttractorWorkspace(arena)
    live = list(range(n))
    rounds = 0
    while True:
        rounds += 1
        seeds = [v for v in live if mask[v]]
        attr = ws.attract(player, seeds, alive, choice)
        if len(attr) == len(live):
            break
        in_r = ws.stamp
        mark = ws.mark
        trap = [v for v in live if mark[v] != in_r]
        for v in trap:
            if owner[v] == opp:
                for w in stgt[soff[v]:soff[v + 1]]:
                    if alive[w] and mark[w] != in_r:
                        choice[v] = w
                        break
        lost = ws.attract(opp, trap, alive, choice)
        for v in lost:
            winner[v] = opp
            alive[v] = 0
        live = [v for v in live if alive[v]]
    for v in live:
        if mask[v] and owner[v] == player:
            for w in stgt[soff[v]:soff[v + 1]]:
                if alive[w]:
                    choice[v] = w
                    break
    for v in range(n):
        if owner[v] != winner[v]:
            choice[v] = -1
    stats = {"algorithm": algorithm, "rounds": rounds, "attractor_calls": ws.calls,
             "edges_visited": ws.edges, "seconds": time.perf_counter() - t0}
    return ZeroSumSolution(bytes(winner), choice, owner, stats)


def solve_buchi(arena: Arena, target: Iterable[int], player: int = 0) -> ZeroSumSolution:
    """Büchi game: ``player`` wins plays visiting ``target`` infinitely often."""
    if player not in (0, 1):
        raise GameError(f"player must be 0 or 1, not {player!r}")
    return _buchi(arena, vertex_mask(arena, target), player, "buchi")


def solve_cobuchi(arena: Arena, target: Iterable[int], player: int = 0) -> ZeroSumSolution:
    """Co-Büchi game: ``player`` wins plays that eventually stay in ``target`` forever.

    Solved as the opponent's Büchi game on the complement of ``target``.
    """
    if player not in (0, 1):
        raise GameError(f"player must be 0 or 1, not {player!r}")
    mask = vertex_mask(arena, target)
    comp = bytearray(1 - b for b in mask)
    return _buchi(arena, comp, 1 - player, "cobuchi")


def degeneralize(arena: Arena, sets: Sequence[Iterable[int]]) -> tuple[Arena, list[int], int]:
    """Counter product for generalised Büchi ``∧_j GF sets[j]``.

    Vertex ``(v, j)`` (id ``v * k + j``) waits for ``sets[j]``; leaving a vertex of
    ``sets[j]`` at counter ``j`` moves the counter to ``j + 1 mod k``.

    Returns
    -------
    (Arena, list of int, int)
        The product arena, its Büchi set ``{(v, k-1) : v ∈ sets[k-1]}`` and ``k``.
    """
    masks = [vertex_mask(arena, s) for s in sets]
    k = len(masks)
    if k == 0:
        masks = [bytearray([1]) * arena.num_vertices]
        k = 1
    n = arena.num_vertices
    succs: list[list[int]] = []
    owners = []
    names = []
    labels = []
    for v in range(n):
        sv = arena.successors(v)
        for j in range(k):
            j2 = (j + 1) % k if masks[j][v] else j
            succs.append([w * k + j2 for w in sv])
            owners.append(arena.owner[v])
            names.append(f"{arena.names[v]}|{j}")
            labels.append(arena.labels[v])
    off, tgt = csr_from_lists(succs)
    prod = Arena.from_csr(owners, off, tgt, names, labels)
    target = [v * k + (k - 1) for v in range(n) if masks[k - 1][v]]
    return prod, target, k


def solve_generalized_buchi(arena: Arena, sets: Sequence[Iterable[int]], player: int = 0
                            ) -> tuple[ZeroSumSolution, Arena, ZeroSumSolution]:
    """Generalised Büchi game: ``player`` wins plays visiting every set infinitely often.

    Winning strategies need memory (a counter), so the game is solved on the
    :func:`degeneralize` product, where strategies are positional.

    Returns
    -------
    (ZeroSumSolution, Arena, ZeroSumSolution)
        Regions on ``arena`` (vertex ``v`` is won iff ``(v, 0)`` is won; ``choice`` is
        -1 everywhere), the product arena, and the product's full solution.
    """
    prod, target, k = degeneralize(arena, sets)
    psol = _buchi(prod, vertex_mask(prod, target), player, "generalized buchi")
    n = arena.num_vertices
    winner = bytes(psol.winner[v * k] for v in range(n))
    stats = dict(psol.stats)
    stats["sets"] = k
    return ZeroSumSolution(winner, array("i", [-1]) * n, arena.owner, stats), prod, psol
