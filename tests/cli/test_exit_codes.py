"""Outcomes are exit statuses: ``hrspec run`` (one per verdict), ``test``, ``check --solve``,
``check --strict`` / ``-W``, and the table ``scripts/gen_cli_docs.py`` renders from
:mod:`hrspec.cli._status`.

The spec ``LINE``: floor f1 is beta | d1 | alpha (start) | d2 | gamma, and the only stair to f2
stands in gamma; the building's task is to reach f2 and f1's task is ``G !at(beta)``.  The
controller walks right, through d2, up the stair: DONE.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from hrspec.cli import main
from hrspec.cli._status import EXIT_STATUS, GameStatus, RunStatus, Status, run_status
from hrspec.controller.run import Verdict
from tests.cli.helpers import run_cli, write

ROOT = Path(__file__).resolve().parents[2]

LINE = """\
spec line
world w {
  floor f1 {
    map \"\"\"
      ############
      #bb1a@a2gg^#
      ############
    \"\"\"
    legend {
      b = room beta
      a = room alpha
      g = room gamma
      1 = door d1
      2 = door d2
      ^ = stair st in gamma
      @ = start in alpha
    }
  }
  floor f2 {
    map \"\"\"
      #####
      #^cc#
      #####
    \"\"\"
    legend {
      c = room cellar
      ^ = stair st in cellar
    }
  }
}
assume forall d in doors: G F open(d)
task w: F at(f2)
task f1: G !at(beta)
"""


# --------------------------------------------------------------------------- hrspec run


def test_done_is_0(tmp_path, capsys):
    status, out, _ = run_cli(capsys, "run", write(tmp_path, LINE), "--seed", "1")
    assert out[1] == "verdict: DONE" and out[2] == "monitors: ok"
    assert status == 0 == RunStatus.DONE


def test_stuck_is_3(tmp_path, capsys):
    # without the assumption the doors may stay shut forever: gamma and the stair are out of reach
    text = LINE.replace("assume forall d in doors: G F open(d)\n", "")
    status, out, _ = run_cli(capsys, "run", write(tmp_path, text), "--env", "spiteful")
    assert out[1].startswith("verdict: STUCK (layer 1, context f1: ") and out[2] == "monitors: ok"
    assert status == 3 == RunStatus.STUCK


def test_step_limit_is_4(tmp_path, capsys):
    status, out, _ = run_cli(capsys, "run", write(tmp_path, LINE), "--steps", "1")
    assert out[0].startswith("line: 1 steps,")
    assert out[1] == "verdict: RUNNING (step limit)" and out[2] == "monitors: ok"
    assert status == 4 == RunStatus.RUNNING


def test_broken_assumption_is_5(tmp_path, capsys):
    status, out, _ = run_cli(capsys, "run", write(tmp_path, LINE), "--env", "spiteful",
                             "--steps", "20")
    path = tmp_path / "s.hrs"
    assert out[1] == (f"verdict: ASSUMPTION BROKEN (assume forall d in doors: G F open(d) "
                      f"({path}:31): d1, d2 stayed closed from step 0)")
    assert out[2] == "monitors: ok"
    assert status == 5 == RunStatus.ASSUMPTION_BROKEN


def _walk_into_beta(monkeypatch) -> None:
    """Make the controller's layer-0 move walk from the start through d1 into beta (which f1's
    task forbids) whatever its strategies answer."""
    from hrspec.controller import algorithm
    from hrspec.world import Cell, Pose

    path = {Cell("f1", 1, 5): Cell("f1", 1, 4), Cell("f1", 1, 4): Cell("f1", 1, 2)}
    honest = algorithm.Controller._gate

    def wrong(self, answers, f0, x_new, x0, k):
        y = self.play[-1][1]
        if y.cell in path and "open_d1" in x_new:
            return Pose(path[y.cell], y.held), None
        return honest(self, answers, f0, x_new, x0, k)

    monkeypatch.setattr(algorithm.Controller, "_gate", wrong)


def test_a_failed_monitor_is_1_whatever_the_verdict(tmp_path, capsys, monkeypatch):
    script = tmp_path / "open.txt"
    script.write_text("open d1\nopen d2\n")
    spec = write(tmp_path, LINE)
    _walk_into_beta(monkeypatch)
    trace = tmp_path / "t.json"
    status, out, _ = run_cli(capsys, "run", spec, "--env", f"script:{script}", "--trace", str(trace))
    rooms = {(s["cell"]["row"], s["cell"]["col"]) for s in json.loads(trace.read_text())["steps"]}
    assert (1, 2) in rooms  # the robot did walk into beta
    assert out[2].startswith("monitors: FAILED (lem:SoundnessRecursivePlay:A, step 1: the room "
                             "layer moved from f1.alpha to f1.beta but its strategy answered")
    assert status == 1 == RunStatus.MONITORS_FAILED
    monkeypatch.undo()
    status, out, _ = run_cli(capsys, "run", spec, "--env", f"script:{script}")
    assert status == 0 and out[2] == "monitors: ok"  # the honest controller on the same script


def test_bad_input_is_2(tmp_path, capsys):
    status, out, err = run_cli(capsys, "run", write(tmp_path, LINE.replace("G !at(beta)",
                                                                          "G !at(betta)")))
    assert status == 2 and out == [] and "undefined place 'betta'" in err


def test_verdicts_map_to_statuses_in_one_place():
    for verdict in Verdict:
        assert run_status(verdict.name, True) == RunStatus[verdict.name] == verdict.status
        assert run_status(verdict.name, False) == RunStatus.MONITORS_FAILED
    assert sorted(RunStatus[v.name] for v in Verdict) == [0, 3, 4, 5]
    with pytest.raises(KeyError):
        run_status("ERROR", True)


# --------------------------------------------------------------------------- test, check, game


def test_test_is_0_or_1(tmp_path, capsys):
    passing = LINE + "scenario up {\n  expect done within 40\n}\n"
    status, out, _ = run_cli(capsys, "test", write(tmp_path, passing))
    assert status == 0 and out[-1] == "1 passed, 0 failed"
    failing = LINE + "scenario lost {\n  env close d2\n  expect done within 40\n}\n"
    status, out, _ = run_cli(capsys, "test", write(tmp_path, failing, "f.hrs"))
    assert status == 1 and out[-1] == "0 passed, 1 failed"


def test_check_solve_is_1_when_a_task_is_unenforceable(tmp_path, capsys):
    from hrspec.world import reference_spec_text

    status, _, err = run_cli(capsys, "check", "--solve", "-q",
                             write(tmp_path, reference_spec_text(), "robot_building.hrs"))
    assert status == 0 and err == ""
    # f1's task cannot hold on a local play of f1 that starts in beta (arriving from f2 there
    # is impossible, but --solve asks for every state of the context)
    status, out, err = run_cli(capsys, "check", "--solve", "-q", write(tmp_path, LINE))
    assert status == 1 and out[0].startswith("line: 2 floors")
    assert (f"{tmp_path / 's.hrs'}:33:1: error: task `G !at(beta)` of f1 (layer 1) cannot be "
            f"enforced from every state of its context: no play from f1.beta") in err


def test_strict_and_w_error_make_warnings_errors(tmp_path, capsys):
    path = write(tmp_path, LINE)
    status, out, err = run_cli(capsys, "check", path)
    assert status == 0 and out and "warning: " in err
    for flags in (["--strict"], ["-W", "error"], ["-W", "error=missing-task"]):
        status, out, err = run_cli(capsys, "check", path, *flags)
        assert status == 2 and out == [], flags
        assert err and all(": error: " in ln and ln.endswith("[-W error=missing-task]")
                           for ln in err.splitlines())
    status, _, err = run_cli(capsys, "check", path, "-W", "error=unreachable-room")
    assert status == 0 and ": warning: " in err  # no room is unreachable
    status, _, err = run_cli(capsys, "check", path, "--strict", "-W", "no-missing-task")
    assert status == 0 and err == ""
    status, _, err = run_cli(capsys, "check", path, "-W", "error", "-W", "no-error")
    assert status == 0 and ": warning: " in err


def test_game_follows_ltlsynt(capsys):
    fixtures = ROOT / "tests" / "fixtures" / "games"
    assert main(["game", str(fixtures / "door_gf.json")]) == GameStatus.REALIZABLE == 0
    assert capsys.readouterr().out.startswith("REALIZABLE\n")
    assert main(["game", str(fixtures / "door_true.json")]) == GameStatus.UNREALIZABLE == 1
    assert capsys.readouterr().out.startswith("UNREALIZABLE\n")
    assert main(["game", str(fixtures / "nothing-here.json")]) == GameStatus.ERROR == 2


# --------------------------------------------------------------------------- the docs table


def _gen_cli_docs():
    spec = importlib.util.spec_from_file_location("gen_cli_docs", ROOT / "scripts" / "gen_cli_docs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_cli_reference_renders_each_commands_exit_statuses():
    table = _gen_cli_docs()._status_table
    rows = [ln for ln in table("run") if ln.startswith("| ") and ln[2].isdigit()]
    assert table("run")[0] == "Exit status:"
    codes = [int(ln.split("|")[1]) for ln in rows]
    assert codes == sorted({*map(int, RunStatus), Status.INTERRUPTED, Status.TERMINATED})
    assert any("STUCK" in ln for ln in rows if ln.startswith("| 3 |"))
    assert "| 1 | UNREALIZABLE |" in table("game")
    assert table("no-such-command") == []


def test_status_tables_are_sorted_and_name_real_commands():
    from hrspec.cli import build_parser

    names = set(next(a for a in build_parser()._actions if hasattr(a, "choices")
                     and isinstance(a.choices, dict)).choices)
    assert set(EXIT_STATUS) <= names
    for command, rows in EXIT_STATUS.items():
        codes = [code for code, _ in rows]
        assert codes == sorted(set(codes)) and 0 in codes and 2 in codes, command


def test_every_command_has_an_exit_status_table():
    from hrspec.cli import build_parser

    names = set(next(a for a in build_parser()._actions if hasattr(a, "choices")
                     and isinstance(a.choices, dict)).choices)
    assert names == set(EXIT_STATUS), "add the new command's rows to hrspec.cli._status"
