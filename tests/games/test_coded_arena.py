"""The coded exploration (:func:`hrspec.games.arena.arena_from_coded_graph`) and the compiled
predecessor CSR give exactly what the reference paths give: ``arena_from_game_graph`` with the
same move functions, and the predecessor lists read off the successor lists."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import (Arena, _reverse_lists, arena_from_coded_graph,
                                arena_from_game_graph, csr_from_lists, reverse_csr)

FAST = settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def coded_games(draw):
    """Move tables over a few env and system states, each answer without repeats; some env
    answers are one shared tuple (as a memoised move function returns), some fresh each call."""
    nx, ny = draw(st.integers(1, 4)), draw(st.integers(1, 5))
    distinct = st.lists(st.integers(0, nx - 1), max_size=nx, unique=True)
    env = {(x, y): tuple(draw(distinct)) for x in range(nx) for y in range(ny)}
    sys_ = {(x, y): tuple(draw(st.lists(st.integers(0, ny - 1), max_size=ny, unique=True)))
            for x in range(nx) for y in range(ny)}
    shared = draw(st.booleans())
    initial = draw(st.lists(st.tuples(st.integers(0, nx - 1), st.integers(0, ny - 1)),
                            min_size=1, max_size=4))
    return env, sys_, shared, initial


def _moves(env, sys_, shared):
    def env_moves(x, y):
        out = env[(x, y)]
        return out if shared else tuple(list(out))  # a fresh tuple per call

    def sys_moves(x, y):
        return list(sys_[(x, y)])

    return env_moves, sys_moves


def _label(x, y):
    return frozenset({f"x{x}", f"y{y}"} - {"x0"})


def _name(kind, x, y):
    return f"{kind}{x}.{y}"


def _fields(a: Arena):
    return (a.owner, a.succ_offsets, a.succ_targets, a.pred_offsets, a.pred_sources, a.names,
            a.labels, {n: a.index(n) for n in a.names})


@FAST
@given(coded_games(), st.sampled_from(("loop", "error")))
def test_coded_exploration_equals_the_reference(game, dead_ends):
    env, sys_, shared, initial = game
    env_moves, sys_moves = _moves(env, sys_, shared)
    try:
        ref, index = arena_from_game_graph(initial, env_moves, sys_moves, _label,
                                           dead_ends=dead_ends, name=_name, distinct=True)
    except GameError as exc:
        with pytest.raises(GameError, match="has no move") as got:
            arena_from_coded_graph(initial, env_moves, sys_moves, _label, _name,
                                   dead_ends=dead_ends)
        assert str(got.value) == str(exc)
        return
    arena, keys = arena_from_coded_graph(initial, env_moves, sys_moves, _label, _name,
                                         dead_ends=dead_ends)
    assert _fields(arena) == _fields(ref)
    assert keys == list(index)  # the reference numbers its keys in insertion order
    assert all(index[k] == v for v, k in enumerate(keys))


@FAST
@given(coded_games(), st.integers(1, 12))
def test_coded_exploration_limit_as_the_reference(game, limit):
    env, sys_, shared, initial = game
    env_moves, sys_moves = _moves(env, sys_, shared)
    try:
        ref, _ = arena_from_game_graph(initial, env_moves, sys_moves, _label, dead_ends="loop",
                                       name=_name, distinct=True, max_vertices=limit)
    except LimitExceededError:
        with pytest.raises(LimitExceededError, match=f"more than {limit} vertices"):
            arena_from_coded_graph(initial, env_moves, sys_moves, _label, _name,
                                   dead_ends="loop", max_vertices=limit)
        return
    arena, _ = arena_from_coded_graph(initial, env_moves, sys_moves, _label, _name,
                                      dead_ends="loop", max_vertices=limit)
    assert _fields(arena) == _fields(ref)


def test_coded_exploration_bad_input():
    with pytest.raises(GameError, match="no initial state"):
        arena_from_coded_graph([], lambda x, y: (), lambda x, y: (), _label, _name)
    with pytest.raises(GameError, match="coded states"):
        arena_from_coded_graph([(-1, 0)], lambda x, y: (), lambda x, y: (), _label, _name)
    with pytest.raises(GameError, match="dead_ends"):
        arena_from_coded_graph([(0, 0)], lambda x, y: (), lambda x, y: (), _label, _name,
                               dead_ends="stay")
    with pytest.raises(GameError, match="duplicate vertex name"):
        arena_from_coded_graph([(0, 0), (1, 0)], lambda x, y: (x,), lambda x, y: (y,), _label,
                               lambda kind, x, y: "same", dead_ends="loop")


@FAST
@given(st.integers(1, 10).flatmap(lambda n: st.lists(
    st.lists(st.integers(0, n - 1), min_size=1, max_size=4, unique=True), min_size=n,
    max_size=n)))
def test_compiled_predecessors_equal_the_python_ones(succs):
    from hrspec.games import product_jit

    n = len(succs)
    off, tgt = csr_from_lists(succs)
    product_jit.warm_up()
    saved = product_jit.loaded  # a module run before may have switched the kernels off
    product_jit.loaded = lambda: True  # type: ignore[method-assign]
    try:
        fast = reverse_csr(n, off, tgt)  # the kernels are loaded: the compiled path
    finally:
        product_jit.loaded = saved  # type: ignore[method-assign]
    slow = _reverse_lists(n, off, tgt)
    assert fast == slow
    assert fast[0].typecode == slow[0].typecode == "i"
    for v in range(n):
        assert list(slow[1][slow[0][v]:slow[0][v + 1]]) == [u for u in range(n) if v in succs[u]]


@FAST
@given(st.lists(st.text(min_size=1, max_size=3), max_size=8, unique=True), st.data())
def test_lazy_names_are_their_tuple(names, data):
    import pickle

    from hrspec.games.arena import LazyNames

    calls = []

    def make(i):
        calls.append(i)
        return names[i]

    lazy = LazyNames(len(names), make)
    if names:
        i = data.draw(st.integers(-len(names), len(names) - 1))
        assert lazy[i] == names[i]
    assert not names or len(calls) == 1  # one name read, one name made
    with pytest.raises(IndexError):
        lazy[len(names)]
    assert len(lazy) == len(names)
    assert lazy == tuple(names) and tuple(names) == lazy and lazy != list(names)
    assert hash(lazy) == hash(tuple(names)) and list(lazy) == names
    assert lazy[1:] == tuple(names[1:])
    assert pickle.loads(pickle.dumps(lazy)) == tuple(names)
    if names:  # an arena named lazily equals the checked one and finds its vertices by name
        n = len(names)
        off, tgt = csr_from_lists([[(v + 1) % n] for v in range(n)])
        labels = [frozenset()] * n
        trusted = Arena.trusted(bytes(n), off, tgt, LazyNames(n, names.__getitem__), labels)
        checked = Arena.from_csr(bytes(n), off, tgt, names, labels)
        assert trusted == checked
        assert [trusted.index(x) for x in names] == list(range(n)) == [checked.index(x)
                                                                          for x in names]
        with pytest.raises(GameError, match="unknown vertex"):
            trusted.index("#" * 4)  # longer than any name drawn
