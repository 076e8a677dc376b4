"""Strongly connected components of a directed graph on ``0 .. n-1``.

Shared by the LTL → DBA translator (live states) and the generalised Büchi values of the
assume-admissible solver. The solver's own checker (:mod:`hrspec.solver.verify`) keeps a
separate implementation, so that it does not share a fault with what it checks.
"""

from __future__ import annotations

from collections.abc import Sequence

__all__ = ["strongly_connected_components"]


def strongly_connected_components(succ: Sequence[Sequence[int]],
                                  live: Sequence[int] | None = None) -> list[list[int]]:
    """The strongly connected components of the graph ``v -> succ[v]`` restricted to the
    vertices with ``live[v]`` true (all when ``live`` is None), each listed once, in reverse
    topological order (a component comes after every component it has an edge into).

    Iterative Tarjan: roots in increasing order, successors in the order given, so the
    result is deterministic.
    """
    n = len(succ)
    index = [-1] * n
    low = [0] * n
    on = bytearray(n)
    stack: list[int] = []
    out: list[list[int]] = []
    counter = 0
    for root in range(n):
        if index[root] >= 0 or (live is not None and not live[root]):
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on[root] = 1
        while work:
            v, i = work[-1]
            ss = succ[v]
            if i < len(ss):
                work[-1] = (v, i + 1)
                w = ss[i]
                if live is not None and not live[w]:
                    continue
                if index[w] < 0:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on[w] = 1
                    work.append((w, 0))
                elif on[w]:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on[w] = 0
                    comp.append(w)
                    if w == v:
                        break
                out.append(comp)
    return out
