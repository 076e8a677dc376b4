"""A patrol (generalised Büchi objective) as a JSON game: a robot must visit rooms r1 and r2
infinitely often through doors the environment opens; ``hrspec game`` with ``"objective"``.

Expected results are worked out by hand: the door may stay closed forever without an
assumption (unrealizable); with ``G F open`` waiting at each door is AA-winning and locking
(``r1 -> lk``) is dominated; plain winning ignores the assumption.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest

from hrspec.cli import main
from hrspec.errors import GameError
from hrspec.formats.jsongame import JsonGame, load_game, parse_game
from hrspec.solver.assume_admissible import solve_assume_admissible
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.solver import automata as AU
from tests.solver import checker as CK

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "games"
PATROL = FIXTURES / "patrol_gf.json"
BASE = json.loads(PATROL.read_text())


def run(capsys, *argv):
    rc = main(["game", *map(str, argv)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_fixture_is_the_patrol_game():
    g = load_game(PATROL)
    assert g.task is None and str(g.objective) == "G F r1 & G F r2"
    assert str(g.assumption) == "G F open" and g.task_text == "G F r1 & G F r2"
    a = g.arena
    assert {a.names[v]: a.owner[v] for v in range(a.num_vertices)} == {
        "r1": 0, "d1": 1, "o1": 0, "r2": 0, "d2": 1, "o2": 0, "lk": 0}


def test_aa_patrol_waits_at_the_doors_and_never_locks(capsys):
    rc, out, err = run(capsys, PATROL)
    assert rc == 0 and err == ""
    assert out.splitlines() == ["REALIZABLE", "r1 -> d1", "o1 -> r2", "r2 -> d2", "o2 -> r1"]


def test_aa_patrol_strategy_passes_the_independent_checker():
    g = load_game(PATROL)
    task, gf_open = AU.dba_gf2("r1", "r2"), AU.dba_gf("open")
    sol = solve_assume_admissible(g.arena, task, [gf_open], concept="aa", initial=g.initial, read="all")
    assert sol.realizable and sol.game.infinite
    s0 = sol.initial[0].vertex
    lk = sol.game.moves[s0][g.arena.index("lk")]
    assert sol.sys_adm.value[s0] == 0 and (s0, lk) in sol.sys_adm.dominated
    rep = CK.check_aa(g.arena, task, [gf_open], dataclasses.replace(sol.strategy, blocking=False),
                      list(g.initial))
    assert rep.ok, rep.reason
    # the translated objective gives the same strategy as the hand-built automaton
    tr = solve_assume_admissible(g.arena, ltl_to_dba(g.objective), ltl_to_dba(g.assumption), concept="aa",
               initial=g.initial, read="all")

    def moves(s):
        return {(g.arena.names[s.game.base[m.vertex]], g.arena.names[w])
                for m, w in s.strategy.decisions(s.initial)}

    assert moves(tr) == moves(sol) == {("r1", "d1"), ("o1", "r2"), ("r2", "d2"), ("o2", "r1")}
    # Büchi tasks are never done: the blocking strategy keeps patrolling
    m = sol.strategy.start(["r1", "d1", "o1", "r2", "d2", "o2", "r1"])
    assert not sol.won(m) and sol.move(m) == g.arena.index("d1")


@pytest.mark.parametrize("concept,first", [("aa", "REALIZABLE"), ("winning", "UNREALIZABLE"),
                                           ("cooperative", "REALIZABLE"), ("naive", "REALIZABLE")])
def test_patrol_concepts(capsys, concept, first):
    rc, out, _ = run(capsys, PATROL, "--concept", concept)
    assert rc == (0 if first == "REALIZABLE" else 1) and out.splitlines()[0] == first
    if concept == "winning":
        assert "reason: the environment may repeat the cycle r1 -> d1 -> r1 forever (choosing d1 -> r1), " \
               "so the task G F r1 & G F r2 is violated: the concept 'winning' ignores the assumption " \
               "G F open" in out


def test_patrol_without_assumption_is_unrealizable(capsys):
    rc, out, _ = run(capsys, FIXTURES / "patrol_true.json")
    lines = out.splitlines()
    assert rc == 1 and lines[0] == "UNREALIZABLE"
    assert "env strategy: d1 -> r1" in lines
    assert lines[-1] == ("reason: the environment may repeat the cycle r1 -> d1 -> r1 forever "
                         "(choosing d1 -> r1), so the task G F r1 & G F r2 is violated: no "
                         "assumption forbids it")


def test_naive_patrol_strategy_satisfies_the_implication():
    g = load_game(PATROL)
    task, gf_open = AU.dba_gf2("r1", "r2"), AU.dba_gf("open")
    sol = solve_assume_admissible(g.arena, task, [gf_open], concept="naive", initial=g.initial, read="all")
    assert sol.realizable
    rep = CK.check_implication(g.arena, task, [gf_open], sol.strategy, list(g.initial))
    assert rep.ok, rep.reason


def test_dot_output_of_a_patrol(capsys):
    rc, out, _ = run(capsys, PATROL, "-o", "dot")
    assert rc == 0 and out.startswith("digraph") and "penwidth=2" in out and "palegreen" not in out


def test_help_documents_the_objective(capsys):
    with pytest.raises(SystemExit):
        main(["game", "--help"])
    out = capsys.readouterr().out
    assert '"objective": "LTL"' in out and "exactly" in out


def _write(tmp_path, data):
    f = tmp_path / "game.json"
    f.write_text(json.dumps(data))
    return f


@pytest.mark.parametrize("change,drop,message", [
    ({"task": "F r1"}, (), ('objective: give either "task" (LTLf, met by a finite prefix) or '
                            '"objective" (LTL, met by the infinite play), not both')),
    ({}, ("objective",), ("missing field 'task' (LTLf, met by a finite prefix) or 'objective' "
                          "(LTL, met by the infinite play)")),
    ({"objective": "F G r1"}, (), ("objective: F G r1 has no deterministic Büchi automaton: it is a "
                                   "persistence property")),
    ({"objective": "F (r1 W r2)"}, (), "objective: F (r1 W r2) is outside the recurrence class"),
    ({"objective": 3}, (), "objective: the objective must be a string, not a number"),
    ({"objective": ""}, (), "objective: the objective must not be empty"),
    ({"objective": "G F (r1 &"}, (), "objective:1:"),
])
def test_bad_objectives(capsys, tmp_path, change, drop, message):
    data = {k: v for k, v in BASE.items() if k not in drop}
    data.update(change)
    rc, out, err = run(capsys, _write(tmp_path, data))
    assert rc == 2 and out == ""
    assert message in err, err
    assert "Traceback" not in err and err.startswith(str(tmp_path / "game.json"))


def test_objective_reads_bare_x_as_ltl_next(capsys, tmp_path):
    data = dict(BASE, objective="G F (open & X r2)")
    rc, out, err = run(capsys, _write(tmp_path, data))
    assert rc == 0 and out.splitlines()[0] == "REALIZABLE", err


def test_objective_atoms_no_vertex_carries_are_a_warning(capsys, tmp_path):
    rc, out, err = run(capsys, _write(tmp_path, dict(BASE, objective="G F r1 & G F zz")))
    assert rc == 1 and out.splitlines()[0] == "UNREALIZABLE"
    assert "objective: no vertex carries atom 'zz'" in err


def test_json_game_needs_exactly_one_of_task_and_objective():
    g = parse_game(BASE)
    with pytest.raises(GameError, match="exactly one of a task and an objective"):
        JsonGame(g.arena, g.initial, None, None, g.exits)
    with pytest.raises(GameError, match="exactly one of a task and an objective"):
        dataclasses.replace(g, task=g.objective)


def test_patrol_moves_that_depend_on_the_automaton_state_print_the_memory(capsys, tmp_path):
    # from hub the robot alternates between a and b: the move depends on the DBA state
    game = {"vertices": [{"id": "hub", "player": "sys"}, {"id": "a", "player": "sys", "labels": ["a"]},
                         {"id": "b", "player": "sys", "labels": ["b"]}],
            "edges": [["hub", "a"], ["hub", "b"], ["a", "hub"], ["b", "hub"]],
            "initial": "hub", "objective": "G F a & G F b"}
    rc, out, _ = run(capsys, _write(tmp_path, game))
    lines = out.splitlines()
    assert rc == 0 and lines[0] == "REALIZABLE"
    hub = [ln for ln in lines if ln.startswith("hub @ task=")]
    assert len(hub) == 2 and {ln.split(" -> ")[1] for ln in hub} == {"a", "b"}
    assert "a -> hub" in lines and "b -> hub" in lines
