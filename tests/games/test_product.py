"""The product of an arena with task and assumption automata: labels read, histories mapped,
its limit, and with a translated DFA."""

from __future__ import annotations

import pytest

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, arena_from_game_graph
from hrspec.games.product import build_product_game
from hrspec.solver.objectives import Buchi, Reach
from hrspec.solver.objectives import solve_zero_sum as solve_objective


class CountG:
    """Deterministic automaton: counts letters containing 'g' up to 2 (accepting at 2)."""

    initial = 0
    accepting = frozenset({2})
    num_states = 3

    def step(self, state, letter):
        return min(state + 1, 2) if "g" in letter else state


class Parity2:
    """Tracks whether the last read letter had 'h' (Büchi on state 1)."""

    initial = 0
    accepting = frozenset({1})
    num_states = 2

    def step(self, state, letter):
        return 1 if "h" in letter else 0


def _members(mask):
    return frozenset(p for p, b in enumerate(mask) if b)


def test_product_reads_env_labels_and_maps_histories():
    a = Arena.from_edges(
        [("e0", 1, {"g"}), ("s0", 0, {"g"}), ("e1", 1, set()), ("s1", 0, {"h"})],
        [("e0", "s0"), ("s0", "e1"), ("s0", "e0"), ("e1", "s1"), ("s1", "e0")])
    p = build_product_game(a, CountG(), Parity2(), initial=[a.index("e0")])
    assert p.initial == {a.index("e0"): 0}
    assert (p.base[0], p.task_state[0]) == (a.index("e0"), 1)  # e0's own label is read
    s0 = a.index("s0")
    # sys vertices are not read by default: the counter keeps the env's count
    assert {p.task_state[q] for q in range(p.num_vertices) if p.base[q] == s0} == {1, 2}
    h = [a.index(x) for x in ("e0", "s0", "e0")]
    q = p.vertex_after(h)
    assert p.base[q] == a.index("e0") and p.task_state[q] == 2 and p.assumption_states[0][q] == 0
    assert p.done[q]
    with pytest.raises(GameError, match="not an edge"):
        p.vertex_after([a.index("e0"), a.index("e1")])
    # reading every vertex, s1's 'h' becomes visible (goal: Parity2's Büchi set)
    pall = build_product_game(a, CountG(), Parity2(), initial=[a.index("e0")], read="all")
    assert any(pall.base[q] == a.index("s1") for q in _members(pall.goal))
    assert not _members(p.goal)
    sol = solve_objective(p.arena, Reach(_members(p.done)))
    assert 0 in sol.win0  # the system can return to e0 through s0
    sol = solve_objective(pall.arena, Buchi(_members(pall.goal)))
    assert 0 in sol.win0  # the system forces s1 (via e1, whose only move is s1) again and again


def test_product_limit():
    a = Arena.from_edges([("e", 1, {"g"})], [("e", "e")])
    with pytest.raises(LimitExceededError):
        build_product_game(a, CountG(), initial=[0], max_vertices=1)


def test_product_with_translated_dfa_if_available():
    ltlf = pytest.importorskip("hrspec.translators.ltlf2dfa")
    from hrspec.grammar.formula import parse_formula

    dfa = ltlf.ltlf_to_dfa(parse_formula("F goal", logic="ltlf"))

    def sys(x, y):
        return [min(y + 1, 2)] if x else [y]

    arena, index = arena_from_game_graph([(1, 0)], lambda x, y: [0, 1], sys,
                                         lambda x, y: {"goal"} if y == 2 else set())
    p = build_product_game(arena, dfa, initial=[index[("env", 1, 0)]])
    sol = solve_objective(p.arena, Reach(_members(p.done)))
    assert 0 not in sol.win0  # the environment may keep the door (x) closed
    coop = [q for q in range(p.num_vertices) if p.task_state[q] in dfa.accepting]
    assert coop and all(p.arena.labels[q] == frozenset({"goal"}) for q in coop if p.read[p.base[q]])
