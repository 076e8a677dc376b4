"""``hrspec run``, ``test`` and ``check`` on a spec with an ``(ltl)`` top task: the verdict
line, the exit statuses, the trace, and ``expect visits`` scenarios."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest
from hypothesis import given, strategies as st

from hrspec.cli._status import RunStatus, run_status
from hrspec.controller.scenarios import visit_steps
from hrspec.logic import ast as A
from tests.worlds import TOWER
from tests.cli.helpers import run_cli, write


PATROL = TOWER + "task w (ltl): G F at(f1) & G F at(f2)\n"


def floor_changes(trace: dict) -> list[int]:
    floors = [s["cell"]["floor"] for s in trace["steps"]]
    return [k for k in range(1, len(floors)) if floors[k] != floors[k - 1]]


def test_a_random_environment_runs_to_the_step_limit_with_the_laps(tmp_path, capsys):
    out_json = tmp_path / "t.json"
    status, out, _ = run_cli(capsys, "run", write(tmp_path, PATROL), "--steps", "40",
                             "--trace", str(out_json))
    trace = json.loads(out_json.read_text(encoding="utf-8"))
    # the top play is f1 at step 0, then one letter per floor change; a lap ends on f2 after f1
    changes = floor_changes(trace)
    laps = [k for i, k in enumerate(changes) if i % 2 == 0]  # arrivals on f2
    assert trace["laps"]["accepting_steps"] == laps and laps
    assert out[1] == (f"verdict: RUNNING (step limit; top task accepting {len(laps)} times, "
                      f"last at step {laps[-1]})")
    assert out[2] == "monitors: ok"
    assert status == 4 == RunStatus.RUNNING


def test_a_proved_accepting_lasso_exits_0(tmp_path, capsys):
    status, out, _ = run_cli(capsys, "run", write(tmp_path, PATROL), "--steps", "60",
                             "--env", "admissible")
    assert "; lasso from step " in out[1]
    assert out[1].endswith(": the infinite play satisfies the top task)")
    assert status == 0
    assert run_status("RUNNING", True, accepting_lasso=True) == RunStatus.DONE
    assert run_status("RUNNING", False, accepting_lasso=True) == RunStatus.MONITORS_FAILED
    assert run_status("STUCK", True, accepting_lasso=True) == RunStatus.STUCK


def test_check_names_the_top_task_automaton(tmp_path, capsys):
    status, out, _ = run_cli(capsys, "check", "-q", write(tmp_path, PATROL))
    assert status == 0
    assert out[1] == ("top task w (ltl): a deterministic Büchi automaton of 3 states; the top "
                      "layer is never done, so a run ends at its step limit (verdict RUNNING)")


def test_visits_scenarios_pass_and_fail(tmp_path, capsys):
    text = PATROL + """scenario often {
  expect visits at(f2) at least 3 within 40
}
scenario never {
  env close d1
  expect visits at(f2) at least 1 within 30
}
"""
    status, out, _ = run_cli(capsys, "test", write(tmp_path, text))
    assert out[0].startswith("PASS often (")
    # d1 stays closed: the robot never leaves alpha (the assumption is broken, but the
    # expectation is what fails first)
    assert out[1] == "FAIL never: expect visits at(f2) at least 1 within 30: 0 visits (step 30)"
    assert out[-1] == "1 passed, 1 failed" and status == 1


@given(st.lists(st.sampled_from([frozenset(), frozenset({"p"}), frozenset({"p", "q"})]),
                min_size=1, max_size=12))
def test_visit_steps_are_the_rising_edges_of_the_condition(word):
    steps = visit_steps(A.atom("p"), word)
    truth = ["p" in letter for letter in word]
    expected = [k for k in range(len(word)) if truth[k] and (k == 0 or not truth[k - 1])]
    assert steps == expected


@pytest.mark.parametrize("condition, count", [("at(f2) at least 2 within 0", 0)])
def test_a_visit_count_beyond_what_the_window_allows_fails(tmp_path, capsys, condition, count):
    text = PATROL + f"scenario s {{\n  expect visits {condition}\n}}\n"
    status, out, _ = run_cli(capsys, "test", write(tmp_path, text))
    assert out[0] == (f"FAIL s: expect visits at(f2) at least 2 within 0: {count} visits "
                      f"(step 0)")
    assert status == 1


def test_the_picture_draws_one_numbered_mark_per_lap_and_the_lasso(tmp_path, capsys):
    svg_path = tmp_path / "play.svg"
    status, _, _ = run_cli(capsys, "run", write(tmp_path, PATROL), "--steps", "60", "--env",
                           "admissible", "--svg", str(svg_path), "--trace",
                           str(tmp_path / "t.json"))
    trace = json.loads((tmp_path / "t.json").read_text(encoding="utf-8"))
    root = ET.fromstring(svg_path.read_text(encoding="utf-8"))
    ns = "{http://www.w3.org/2000/svg}"
    marks = [int(e.get("data-k")) for e in root.iter(f"{ns}line") if e.get("class") == "lap"]
    assert marks == trace["laps"]["accepting_steps"] and marks
    lasso = [e for e in root.iter(f"{ns}rect") if e.get("class") == "lasso"]
    assert len(lasso) == 1 and status == 0
