"""Independent check that a strategy wins: solve the one-player game it induces.

The check shares no code with the solvers: it builds the graph of the plays
consistent with the strategy, keeps what is reachable from the claimed region,
and searches (with an iterative Tarjan SCC pass per priority) for a cycle the
opponent could repeat forever and that violates the objective.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from hrspec.games.arena import Arena
from hrspec.solver.objectives import Objective, as_parity
from hrspec.solver.zero_sum import PositionalStrategy

__all__ = ["Verdict", "verify", "bad_cycle_reachable"]


@dataclass(frozen=True, slots=True)
class Verdict:
    """Outcome of :func:`verify`: ``ok`` and, when not ok, a reason naming a vertex."""

    ok: bool
    reason: str = ""

    def __bool__(self) -> bool:
        return self.ok


def _sccs(nodes: list[int], succ: dict[int, list[int]]) -> list[list[int]]:
    """Strongly connected components of the graph ``succ`` restricted to ``nodes`` (iterative Tarjan)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    on: set[int] = set()
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on.add(root)
        while work:
            v, i = work[-1]
            ss = succ[v]
            if i < len(ss):
                work[-1] = (v, i + 1)
                w = ss[i]
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on.add(w)
                    work.append((w, 0))
                elif w in on:
                    low[v] = min(low[v], index[w])
            else:
                work.pop()
                if work:
                    u = work[-1][0]
                    low[u] = min(low[u], low[v])
                if low[v] == index[v]:
                    comp = []
                    while True:
                        w = stack.pop()
                        on.discard(w)
                        comp.append(w)
                        if w == v:
                            break
                    out.append(comp)
    return out


def bad_cycle_reachable(succ: dict[int, list[int]], priority: dict[int, int], bad_parity: int) -> int | None:
    """A vertex on a cycle whose largest priority has parity ``bad_parity``, or None.

    ``succ`` is a graph on its keys (all successors are keys).
    """
    for q in sorted({p for p in priority.values() if p % 2 == bad_parity}, reverse=True):
        nodes = [v for v in succ if priority[v] <= q]
        sub = {v: [w for w in succ[v] if priority[w] <= q] for v in nodes}
        for comp in _sccs(nodes, sub):
            if len(comp) == 1 and comp[0] not in sub[comp[0]]:
                continue
            hit = [v for v in comp if priority[v] == q]
            if hit:
                return min(hit)
    return None


def verify(arena: Arena, strategy: PositionalStrategy, region: Iterable[int], objective: Objective) -> Verdict:
    """Check that ``strategy`` wins ``objective`` for its player from every vertex of ``region``.

    Parameters
    ----------
    arena : Arena
    strategy : PositionalStrategy
        Must belong to ``objective.player``.
    region : iterable of int
        The vertices claimed winning.
    objective : Objective

    Returns
    -------
    Verdict
        Not ok if the strategy blocks or takes a non-edge on a reachable vertex, or if
        the opponent can reach a cycle violating the objective.
    """
    player = objective.player
    if strategy.player != player:
        return Verdict(False, f"strategy of player {strategy.player} for an objective of player {player}")
    garena, prio = as_parity(arena, objective)
    names = arena.names
    region = sorted(set(region))
    succ: dict[int, list[int]] = {}
    todo = list(region)
    for v in todo:
        succ.setdefault(v, [])
    while todo:
        v = todo.pop()
        all_succ = list(garena.successors(v))
        if garena.owner[v] == player and all_succ == list(arena.successors(v)):
            m = strategy.move(v)
            if m is None:
                return Verdict(False, f"the strategy blocks at reachable vertex {names[v]!r}")
            if m not in all_succ:
                return Verdict(False, f"the strategy moves {names[v]!r} -> {names[m]!r}, which is not an edge")
            nxt = [m]
        else:
            nxt = all_succ  # opponent's choice, or an absorbing vertex of the parity encoding
        succ[v] = nxt
        for w in nxt:
            if w not in succ:
                succ[w] = []
                todo.append(w)
    bad = bad_cycle_reachable(succ, {v: prio[v] for v in succ}, 1 - player)
    if bad is not None:
        return Verdict(False, f"the opponent can repeat a losing cycle through {names[bad]!r}")
    return Verdict(True)
