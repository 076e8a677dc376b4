"""A brute-force oracle for games: the winner by enumerating positional strategies (no
solver code used). Random games are drawn by :func:`tests.strategies.games`."""

from __future__ import annotations

import itertools

from hrspec.games.arena import Arena

__all__ = ["lasso", "all_positional", "oracle_winner"]


def lasso(start: int, move: dict[int, int]) -> tuple[list[int], list[int]]:
    """Prefix and cycle of the play from ``start`` where every vertex moves by ``move``."""
    seen: dict[int, int] = {}
    path: list[int] = []
    v = start
    while v not in seen:
        seen[v] = len(path)
        path.append(v)
        v = move[v]
    i = seen[v]
    return path[:i], path[i:]


def all_positional(arena: Arena, player: int):
    """Every positional strategy of ``player`` as a dict vertex -> successor."""
    mine = [v for v in range(arena.num_vertices) if arena.owner[v] == player]
    options = [list(arena.successors(v)) for v in mine]
    for pick in itertools.product(*options):
        yield dict(zip(mine, pick))


def oracle_winner(arena: Arena, wins0) -> list[int]:
    """Winner per vertex by enumerating positional strategies of both players.

    ``wins0(prefix, cycle)`` says whether player 0 wins the lasso play.  Correct for
    objectives where both players have positional winning strategies.
    """
    n = arena.num_vertices
    won0 = [False] * n
    strategies1 = list(all_positional(arena, 1))
    for s0 in all_positional(arena, 0):
        ok = [True] * n
        for s1 in strategies1:
            move = {**s0, **s1}
            for v in range(n):
                if ok[v]:
                    pre, cyc = lasso(v, move)
                    if not wins0(pre, cyc):
                        ok[v] = False
            if not any(ok):
                break
        for v in range(n):
            won0[v] = won0[v] or ok[v]
    return [0 if w else 1 for w in won0]
