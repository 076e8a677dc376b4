"""PGSolver reader/writer golden tests, CLI tests, arenas and product games."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from tests.strategies import games
from hrspec.cli import main
from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, arena_from_game_graph
from hrspec.formats.pgsolver import parse_pgsolver, write_pgsolver
from hrspec.games.product import build_product_game
from hrspec.solver.objectives import Buchi, Reach
from hrspec.solver.objectives import solve_zero_sum as solve_objective
from hrspec.solver.parity import zielonka

GAME = 'parity 3;\n0 2 0 1,2 "a";\n1 1 1 0;\n2 3 1 2,0;\n3 0 0 3;\n'


@pytest.mark.parametrize("text, message", [
    ("0 1 0 1;\n1 x 1 0;\n", "<t>:2: priority 'x' is not an integer"),
    ("0 1 0 1;\n1 2.5 1 0;\n", "<t>:2: priority '2.5' is not an integer"),
    ("0 1 0 0;\n\n0 2 1 0;\n", "<t>:3: duplicate vertex id 0 (first defined on line 1)"),
    ("0 1 0 1;\n1 1 1 7;\n", "<t>:2: vertex 1 has successor 7, which is not defined"),
    ("0 1 0 1;\n1 1 1 ;\n", "<t>:2: vertex 1 has no successors"),
    ("0 1 0 1;\n1 1 ;\n", "<t>:2: malformed line (expected 'id priority owner successors;'): '1 1 ;'"),
    ("0 1 0 1\n", "<t>:1: malformed line (missing ';'): '0 1 0 1'"),
    ("0 1 2 0;\n", "<t>:1: owner 2 must be 0 or 1"),
    ("0 -1 0 0;\n", "<t>:1: priority -1 is negative"),
    ("0 1 0 0,,0;\n", "<t>:1: vertex 0 has an empty successor in '0,,0'"),
    ("parity 0;\n0 1 0 0;\n1 1 0 0;\n", "<t>:3: vertex id 1 exceeds the header's maximum id 0"),
    ("0 1 0 0;\nparity 3;\n", "<t>:2: 'parity' header must come first and only once"),
    ("", "<t>: no vertices"),
    ("a 1 0 0;\n", "<t>:1: vertex id 'a' is not an integer"),
])
def test_pgsolver_bad_input_messages(text, message):
    with pytest.raises(GameError) as exc:
        parse_pgsolver(text, "<t>")
    assert str(exc.value) == message


def test_pgsolver_parse_keeps_ids_names_and_dedups():
    g = parse_pgsolver("parity 10;\n10 4 1 3,3 \"x y\";\nstart 3;\n3 1 0 10,3;\n", "<t>")
    assert g.ids == (3, 10)
    assert g.arena.names == ("3", "x y")
    assert list(g.priorities) == [1, 4]
    assert list(g.arena.successors(1)) == [0]
    assert sorted(g.arena.successors(0)) == [0, 1]


@settings(max_examples=40, deadline=None)
@given(g=games(max_vertices=40))
def test_pgsolver_round_trip(g):
    arena, prios = g
    back = parse_pgsolver(write_pgsolver(arena, prios))
    assert back.arena.owner == arena.owner
    assert list(back.priorities) == prios
    for v in range(arena.num_vertices):
        assert list(back.arena.successors(v)) == list(arena.successors(v))


def _expected_solution(text):
    g = parse_pgsolver(text)
    sol = zielonka(g.arena, g.priorities)
    return g, sol


def test_cli_solve_prints_pgsolver_solution(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", str(f)]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == "paritysol 3;"
    g, sol = _expected_solution(GAME)
    # hand-checked: 2 (odd, loops on priority 3) is won by 1; 0 -> 1 -> 0 sees max 2: won by 0
    assert out[1:] == ["0 0 1;", "1 0 -;", "2 1 2;", "3 0 3;"]
    for line in out[1:]:
        vid, winner, strat = line.rstrip(";").split()
        v = g.ids.index(int(vid))
        assert int(winner) == sol.winner[v]
        if g.arena.owner[v] == sol.winner[v]:
            assert int(strat) in [g.ids[w] for w in g.arena.successors(v)]
        else:
            assert strat == "-"


@pytest.mark.parametrize("algorithm", ["zielonka", "spm"])
def test_cli_solve_is_deterministic_and_verifies(tmp_path, capsys, algorithm):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", "--verify", "-a", algorithm, str(f)]) == 0
    first = capsys.readouterr().out
    assert main(["solve", "--verify", "-a", algorithm, str(f)]) == 0
    assert capsys.readouterr().out == first


def test_cli_solve_dot_colours_both_regions(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(GAME)
    assert main(["solve", "-o", "dot", str(f)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("digraph")
    assert out.count("fillcolor=lightblue") == 3 and out.count("fillcolor=lightcoral") == 1
    assert "v2 -> v2 [style=bold" in out


def test_cli_solve_bad_input_exits_2_without_traceback(tmp_path, capsys):
    f = tmp_path / "bad.pg"
    f.write_text("0 1 0 1;\n1 1 1 5;\n")
    assert main(["solve", str(f)]) == 2
    err = capsys.readouterr().err
    assert err.strip() == f"{f}:2: vertex 1 has successor 5, which is not defined"
    assert main(["solve", str(tmp_path / "missing.pg")]) == 2
    assert "cannot read" in capsys.readouterr().err


# ---------------------------------------------------------------- arenas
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


def test_strategy_table_and_dot():
    from hrspec.solver.solution import strategy_table

    a = Arena.from_edges([("a", 0), ("b", 1)], [("a", "b"), ("a", "a"), ("b", "a")])
    sol = solve_objective(a, Buchi({a.index("b")}))
    assert strategy_table(a, sol.strategy0) == "# strategy of player 0\na -> b\n"
    assert sol.strategy1.move(1) is None and sol.strategy0.move(0) == 1
