"""Arenas: construction from edges and from game graphs (errors, limits, a door example), and
the fast internal paths, which give exactly what the checked paths give."""

from __future__ import annotations

from array import array

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, arena_from_game_graph, csr_from_lists
from hrspec.solver.objectives import Reach
from hrspec.solver.objectives import solve_zero_sum as solve_objective

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def csr_arenas(draw, max_vertices=12):
    n = draw(st.integers(1, max_vertices))
    owners = draw(st.lists(st.integers(0, 1), min_size=n, max_size=n))
    succs = [sorted(set(draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=4))))
             for _ in range(n)]
    labels = [draw(st.frozensets(st.sampled_from(("a", "b", "c")), max_size=2)) for _ in range(n)]
    return owners, succs, [f"v{i}" for i in range(n)], labels


def _fields(a: Arena):
    return (a.owner, a.succ_offsets, a.succ_targets, a.pred_offsets, a.pred_sources, a.names,
            a.labels, dict(a._index))


@FAST
@given(csr_arenas())
def test_trusted_constructor_equals_the_validating_one(data):
    owners, succs, names, labels = data
    off, tgt = csr_from_lists(succs)
    checked = Arena.from_csr(owners, off, tgt, names, labels)
    trusted = Arena.trusted(bytes(owners), off, tgt, names, labels)
    assert trusted == checked
    assert _fields(trusted) == _fields(checked)
    assert type(trusted.names) is tuple and type(trusted.labels) is tuple
    for v, nm in enumerate(names):
        assert trusted.index(nm) == v
    # With the predecessor CSR supplied, it is stored as given.
    pred = (checked.pred_offsets, checked.pred_sources)
    again = Arena.trusted(bytes(owners), off, tgt, tuple(names), tuple(labels), pred=pred)
    assert again == checked and again.pred_offsets is checked.pred_offsets


@FAST
@given(csr_arenas())
def test_trusted_with_owner_equals_with_owner(data):
    owners, succs, names, labels = data
    off, tgt = csr_from_lists(succs)
    a = Arena.from_csr(owners, off, tgt, names, labels)
    flipped = bytes(1 - o for o in owners)
    checked = a.with_owner(flipped)
    trusted = a.with_owner_trusted(flipped)
    assert trusted == checked
    assert _fields(trusted) == _fields(checked)
    assert trusted.index(names[-1]) == len(names) - 1


def test_trusted_constructor_is_a_plain_arena():
    off, tgt = array("i", [0, 1, 2]), array("i", [1, 0])
    a = Arena.trusted(b"\x00\x01", off, tgt, ["x", "y"], [frozenset({"p"}), frozenset()])
    assert a.num_vertices == 2 and a.num_edges == 2
    assert list(a.predecessors(0)) == [1] and a.has_edge(0, 1)
    assert a.with_owner([1, 1]).owner == b"\x01\x01"


def _naive_attractor(n, owner, succs, alive, player, seeds):
    attr = set(seeds)
    changed = True
    while changed:
        changed = False
        for u in range(n):
            if u in attr or not alive[u]:
                continue
            live = [w for w in succs[u] if alive[w]]
            if (owner[u] == player and any(w in attr for w in live)) or \
                    (owner[u] != player and live and all(w in attr for w in live)):
                attr.add(u)
                changed = True
    return attr


@FAST
@given(csr_arenas(), st.integers(0, 1), st.data())
def test_subgame_attractor_matches_a_fixpoint(data, player, draw):
    from hrspec.solver.attractor import AttractorWorkspace

    owners, succs, names, labels = data
    n = len(owners)
    off, tgt = csr_from_lists(succs)
    a = Arena.trusted(bytes(owners), off, tgt, names, labels)
    alive = bytearray(draw.draw(st.lists(st.integers(0, 1), min_size=n, max_size=n)))
    # keep the subgame serial: drop vertices without alive successors until none is left
    changed = True
    while changed:
        changed = False
        for v in range(n):
            if alive[v] and not any(alive[w] for w in succs[v]):
                alive[v] = 0
                changed = True
    live = [v for v in range(n) if alive[v]]
    seeds = sorted(set(draw.draw(st.lists(st.sampled_from(live), max_size=3)))) if live else []
    ws = AttractorWorkspace(a)
    for mask in (alive, [bool(x) for x in alive]):  # any truthy mask works
        choice = array("i", [-1]) * n
        got = ws.attract(player, seeds, mask, choice)
        assert set(got) == _naive_attractor(n, owners, succs, alive, player, seeds)
        assert got[:len(seeds)] == seeds and len(got) == len(set(got))
        for u in got:
            if owners[u] == player and u not in seeds:
                assert alive[choice[u]] and choice[u] in succs[u] and choice[u] in got


@FAST
@given(st.lists(st.lists(st.integers(0, 50), max_size=4), max_size=12))
def test_csr_from_lists_matches_a_loop(succs):
    off, tgt = csr_from_lists(succs)
    exp_off, exp_tgt = [0], []
    for lst in succs:
        exp_tgt.extend(lst)
        exp_off.append(len(exp_tgt))
    assert off == array("i", exp_off) and tgt == array("i", exp_tgt)
    assert off.typecode == tgt.typecode == "i"


@FAST
@given(csr_arenas())
def test_workspace_lists_mirror_the_csr(data):
    from hrspec.solver.attractor import AttractorWorkspace

    owners, succs, names, labels = data
    off, tgt = csr_from_lists(succs)
    a = Arena.from_csr(owners, off, tgt, names, labels)
    ws = AttractorWorkspace(a)
    lists = ws._lists()
    assert lists == (list(a.succ_offsets), list(a.succ_targets), list(a.pred_offsets),
                     list(a.pred_sources))
    assert ws._lists() is lists  # built once per workspace


@FAST
@given(csr_arenas())
def test_reverse_csr_lists_sorted_predecessors(data):
    from hrspec.games.arena import reverse_csr

    owners, succs, _, _ = data
    n = len(owners)
    off, tgt = csr_from_lists(succs)
    for o, t in ((off, tgt), (list(off), list(tgt))):
        poff, psrc = reverse_csr(n, o, t)
        for v in range(n):
            assert list(psrc[poff[v]:poff[v + 1]]) == [u for u in range(n) if v in succs[u]]
        assert poff[n] == len(tgt)


# ---------------------------------------------------------------- construction

def test_from_edges_errors():
    with pytest.raises(GameError, match="duplicate vertex 'a'"):
        Arena.from_edges([("a", 0), ("a", 1)], [])
    with pytest.raises(GameError, match="unknown target vertex 'z'"):
        Arena.from_edges([("a", 0)], [("a", "z")])
    with pytest.raises(GameError, match="duplicate edge"):
        Arena.from_edges([("a", 0)], [("a", "a"), ("a", "a")])
    with pytest.raises(GameError, match="vertex 'b' has no successor"):
        Arena.from_edges([("a", 0), ("b", 1)], [("a", "b")])
    with pytest.raises(GameError, match="owner must be 0"):
        Arena.from_edges([("a", 3)], [("a", "a")])


def test_door_example_reachability():
    a = Arena.from_edges(
        [("s0", 0), ("e", 1), ("so", 0), ("g", 0, {"goal"}), ("lk", 0)],
        [("s0", "e"), ("s0", "lk"), ("e", "so"), ("e", "s0"), ("so", "g"), ("so", "e"), ("g", "g"),
         ("lk", "lk")])
    sol = solve_objective(a, Reach({a.index("g")}))
    assert sol.win0 == {a.index("so"), a.index("g")}  # the door may stay closed forever
    assert sol.strategy0.move(a.index("so")) == a.index("g")
    assert sol.strategy1.move(a.index("e")) == a.index("s0")


def test_game_graph_arena_and_limit():
    # x: door open (1) / closed (0), chosen by the env; y: robot position 0..2, moves through open door
    def env(x, y):
        return [0, 1]

    def sys(x, y):
        return [y, min(y + 1, 2)] if x else [y]

    arena, index = arena_from_game_graph([(0, 0)], env, sys, lambda x, y: {f"at{y}"} | ({"open"} if x else set()))
    assert arena.owner[0] == 1 and arena.names[0] == "env(0,0)"
    v = index[("sys", 1, 0)]
    assert arena.owner[v] == 0
    assert sorted(arena.names[w] for w in arena.successors(v)) == ["env(1,0)", "env(1,1)"]
    assert len(index) == arena.num_vertices == 12
    with pytest.raises(LimitExceededError):
        arena_from_game_graph([(0, 0)], env, sys, max_vertices=5)
    with pytest.raises(GameError, match="the system has no move"):
        arena_from_game_graph([(0, 0)], env, lambda x, y: [])
    looped, _ = arena_from_game_graph([(0, 0)], env, lambda x, y: [], dead_ends="loop")
    assert all(looped.successors(v) for v in range(looped.num_vertices))
