"""Emerson–Lei games: both solvers against the brute-force oracle on tiny games."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena
from hrspec.solver import emerson_lei as EL
from tests.oracles import aa_general as OR
from tests.solver.el_strategies import arena_of, objectives, tiny_games, to_condition


@st.composite
def game_and_objective(draw, max_vertices=6):
    owner, succ = draw(tiny_games(max_vertices=max_vertices))
    sets, cond = draw(objectives(len(owner)))
    return owner, succ, sets, cond, draw(st.integers(0, 1))


def _win(sets, cond):
    return lambda inf: OR.holds(cond, sets, inf)


@settings(max_examples=300, deadline=None)
@given(game_and_objective())
def test_regions_match_the_oracle(case):
    owner, succ, sets, cond, player = case
    arena = arena_of(owner, succ)
    obj = EL.EmersonLei(tuple(sets), to_condition(cond), player)
    win = _win(sets, cond)
    w0 = OR.zero_sum(owner, succ, win if player == 0 else (lambda s: not win(s)))
    expected = bytes(0 if v in w0 else 1 for v in range(len(owner)))
    assert EL.emerson_lei_regions(arena, obj) == expected
    for memory in EL.MEMORIES:
        assert EL.solve_emerson_lei(arena, obj, memory=memory).winner == expected, memory
    coop = OR.cooperative(owner, succ, win)
    assert EL.cooperative_region(arena, obj) == bytes(v in coop for v in range(len(owner)))


@settings(max_examples=200, deadline=None)
@given(game_and_objective(max_vertices=5))
def test_oracle_regions_agree_with_positional_strategies(case):
    """The oracle's own check: a vertex won by a positional strategy is in that player's region."""
    owner, succ, sets, cond, _ = case
    win = _win(sets, cond)
    bounds = OR.positional_bounds(owner, succ, win)
    if bounds is None:
        return
    w0 = OR.zero_sum(owner, succ, win)
    assert bounds[0] <= w0
    assert not bounds[1] & w0


class _Follow:
    """An :class:`EL.ELStrategy` seen through the oracle's start/advance/choose."""

    def __init__(self, strategy):
        self.s = strategy

    def start(self, v):
        return self.s.start(v)

    def advance(self, m, w):
        return self.s.advance(m, w)

    def choose(self, m):
        return self.s.choose(m)


def _outcomes_win(owner, succ, strat, player, start, win):
    """Every outcome of ``player``'s strategy from ``start`` satisfies ``win`` (oracle)."""
    root = (start, strat.start(start))
    nodes, edges, todo = {root}, {}, [root]
    while todo:
        node = todo.pop()
        v, m = node
        if owner[v] == player:
            w = strat.choose(m)
            assert w in succ[v], (node, w)
            moves = [w]
        else:
            moves = succ[v]
        edges[node] = [(w, strat.advance(m, w)) for w in moves]
        for x in edges[node]:
            if x not in nodes:
                nodes.add(x)
                todo.append(x)
    bad = OR.find_cycle_set(nodes, lambda x: edges[x], lambda us: frozenset(u[0] for u in us),
                            lambda inf: not win(inf))
    return bad is None


@settings(max_examples=200, deadline=None)
@given(game_and_objective())
def test_strategies_win_from_their_regions(case):
    owner, succ, sets, cond, player = case
    arena = arena_of(owner, succ)
    obj = EL.EmersonLei(tuple(sets), to_condition(cond), player)
    win = _win(sets, cond)
    for memory in EL.MEMORIES:
        sol = EL.solve_emerson_lei(arena, obj, memory=memory)
        for v in range(len(owner)):
            p = sol.winner[v]
            goal = win if p == player else (lambda s: not win(s))
            assert _outcomes_win(owner, succ, _Follow(sol.strategies[p]), p, v, goal), (memory, v, p)


@settings(max_examples=200, deadline=None)
@given(game_and_objective())
def test_simplify_and_negate_keep_the_meaning(case):
    owner, succ, sets, cond, player = case
    n = len(owner)
    obj = EL.EmersonLei(tuple(sets), to_condition(cond), player)
    simple = EL.simplify(obj, n)
    for r in range(1, n + 1):
        for inf in itertools.combinations(range(n), r):
            s = frozenset(inf)
            expected = OR.holds(cond, sets, s)
            assert obj.holds_on(s) == expected
            assert simple.holds_on(s) == expected
            assert EL.EmersonLei(obj.sets, EL.negate(obj.condition)).holds_on(s) != expected


@pytest.mark.parametrize("memory", sorted(EL.MEMORIES))
def test_a_streett_game_needs_memory(memory):
    """``GF a ∧ GF b`` from a system vertex choosing between them: won with memory only."""
    arena = Arena.from_edges([("c", 0), ("a", 1), ("b", 1)],
                             [("c", "a"), ("c", "b"), ("a", "c"), ("b", "c")])
    obj = EL.EmersonLei(({1}, {2}), EL.And((EL.Inf(0), EL.Inf(1))))
    sol = EL.solve_emerson_lei(arena, obj, memory=memory)
    assert sol.winner == bytes(3)
    s = sol.strategies[0]
    m, seen = s.start(0), []
    for _ in range(6):
        w = s.choose(m)
        seen.append(w)
        m = s.advance(s.advance(m, w), 0)
    assert {1, 2} <= set(seen)


def test_bad_objectives_are_game_errors():
    arena = Arena.from_edges([("a", 0)], [("a", "a")])
    with pytest.raises(GameError, match="only 1 sets"):
        EL.EmersonLei(({0},), EL.Inf(1))
    with pytest.raises(GameError, match="not a vertex"):
        EL.emerson_lei_regions(arena, EL.EmersonLei(({5},), EL.Inf(0)))
    with pytest.raises(GameError, match="player"):
        EL.EmersonLei((), EL.TRUE, 2)
    with pytest.raises(GameError, match="not a condition"):
        EL.And(("x",))


def test_too_many_sets_is_a_limit_error():
    n = EL.MAX_SETS + 2
    arena = Arena.from_edges([(f"v{i}", 0) for i in range(n)],
                             [(f"v{i}", f"v{(i + 1) % n}") for i in range(n)])
    obj = EL.EmersonLei(tuple({i} for i in range(n)), EL.And(tuple(EL.Inf(i) for i in range(n))))
    with pytest.raises(LimitExceededError, match="acceptance sets"):
        EL.emerson_lei_regions(arena, obj)
    small = EL.EmersonLei(({0}, {1}), EL.Or((EL.Inf(0), EL.Inf(1))))
    with pytest.raises(LimitExceededError, match="memory-product"):
        EL.solve_emerson_lei(arena, small, max_vertices=3)
    with pytest.raises(GameError, match="unknown Emerson-Lei memory"):
        EL.solve_emerson_lei(arena, small, memory="lar")
