"""Strongly connected components against mutual reachability computed by brute force."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.graphs import strongly_connected_components


@st.composite
def graphs(draw):
    n = draw(st.integers(0, 9))
    succ = [draw(st.lists(st.integers(0, n - 1), max_size=4)) if n else [] for _ in range(n)]
    live = draw(st.one_of(st.none(), st.lists(st.booleans(), min_size=n, max_size=n)))
    return succ, live


def _reach(succ, live):
    n = len(succ)
    alive = [live is None or live[v] for v in range(n)]
    out = []
    for v in range(n):
        seen = {v} if alive[v] else set()
        todo = list(seen)
        while todo:
            u = todo.pop()
            for w in succ[u]:
                if alive[w] and w not in seen:
                    seen.add(w)
                    todo.append(w)
        out.append(seen)
    return alive, out


@settings(max_examples=300, deadline=None)
@given(graphs())
def test_components_are_mutual_reachability_classes_in_reverse_topological_order(graph):
    succ, live = graph
    alive, reach = _reach(succ, live)
    comps = strongly_connected_components(succ, live)
    listed = [v for c in comps for v in c]
    assert sorted(listed) == [v for v in range(len(succ)) if alive[v]]
    where = {v: i for i, c in enumerate(comps) for v in c}
    for u in where:
        for v in where:
            assert (where[u] == where[v]) == (v in reach[u] and u in reach[v])
    for u in where:
        for w in succ[u]:
            if w in where:
                assert where[w] <= where[u]  # an edge never leads to a later component
