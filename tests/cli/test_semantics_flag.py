"""``--semantics whole|prefix`` on ``hrspec check``, ``compile``, ``run`` and ``test``.

The spec: floor f1 has rooms alpha (start) and ward, and the only stair to f2 stands in the
ward; the building's task is to reach f2 and f1's task is ``G !at(ward)``.  Read as a whole
(the default) f1's task forbids the ward, so the stair is out of reach: the floor game is
unrealizable and the run is STUCK.  Read by prefix (the paper's reading) the first letter, in
alpha, already meets ``G !at(ward)``: the robot walks through the ward up the stair, DONE.
"""

from __future__ import annotations

import json

import pytest

from hrspec.formats.automaton import from_json
from hrspec.cli import main
from hrspec.world import Cell, load_spec
from tests.cli.helpers import write

STAIR_WARD = """\
spec stair_ward
world w {
  floor f1 {
    map \"\"\"
      ########
      #a@1ww^#
      ########
    \"\"\"
    legend {
      a = room alpha
      w = room ward
      1 = door d1
      ^ = stair st in ward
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
task f1: G !at(ward)
scenario up {
  expect done within 40
}
"""
TASK_LINE = 31  # `task f1: G !at(ward)`


def with_line(word: str) -> str:
    return STAIR_WARD.replace("task w:", f"semantics {word}\ntask w:")


def prefix_warning_lines(err: str) -> list[str]:
    return [ln for ln in err.splitlines() if "under `semantics prefix`" in ln]


# --------------------------------------------------------------------------- check


def test_check_warns_under_prefix_only(tmp_path, capsys):
    path = write(tmp_path, STAIR_WARD)
    for argv in (["check", path], ["check", path, "--semantics", "whole"]):
        assert main(argv) == 0
        out, err = capsys.readouterr()
        assert not prefix_warning_lines(err)
        assert "semantics" not in out
    assert main(["check", path, "--semantics", "prefix"]) == 0
    out, err = capsys.readouterr()
    assert out.strip().endswith(", semantics prefix")
    (line,) = prefix_warning_lines(err)
    assert line.startswith(f"{path}:{TASK_LINE}:1: warning: under `semantics prefix`, task f1 "
                           f"(`G !at(ward)`) is met by the first letter")
    assert "write `semantics whole`" in line


def test_check_warnings_stay_in_file_order(tmp_path, capsys):
    assert main(["check", write(tmp_path, STAIR_WARD), "--semantics", "prefix"]) == 0
    err = capsys.readouterr().err
    lines = [int(ln.split(":")[1]) for ln in err.splitlines() if ": warning: " in ln]
    assert lines == sorted(lines) and TASK_LINE in lines and len(lines) > 1


def test_check_spec_line_and_flag(tmp_path, capsys):
    prefix = write(tmp_path, with_line("prefix"), "p.hrs")
    assert main(["check", prefix]) == 0
    assert len(prefix_warning_lines(capsys.readouterr().err)) == 1
    assert main(["check", prefix, "--semantics", "whole"]) == 0
    out, err = capsys.readouterr()
    assert not prefix_warning_lines(err) and "semantics" not in out
    whole = write(tmp_path, with_line("whole"), "w.hrs")
    assert main(["check", whole, "--semantics", "prefix"]) == 0
    assert len(prefix_warning_lines(capsys.readouterr().err)) == 1
    assert main(["check", prefix, "-q"]) == 0
    assert capsys.readouterr().err == ""


def test_check_reports_a_bad_line(tmp_path, capsys):
    path = write(tmp_path, with_line("paper"))
    assert main(["check", path]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert f"{path}:30:11: unknown semantics 'paper'; choose whole or prefix" in err


@pytest.mark.parametrize("command", ["check", "compile", "run", "test"])
def test_flag_value_is_checked(tmp_path, capsys, command):
    argv = [command, write(tmp_path, STAIR_WARD), "--semantics", "paper"]
    if command == "compile":
        argv += ["-O", str(tmp_path / "out")]
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert "invalid choice: 'paper'" in capsys.readouterr().err


# --------------------------------------------------------------------------- run


def run(tmp_path, capsys, text: str, *flags: str) -> tuple[int, list[str], dict]:
    trace = tmp_path / "t.json"
    code = main(["run", write(tmp_path, text), "--steps", "60", "--trace", str(trace), *flags])
    return code, capsys.readouterr().out.splitlines(), json.loads(trace.read_text())


def _rooms_visited(trace: dict) -> set[str]:
    world = load_spec(STAIR_WARD, "s.hrs").world
    return {world.room_of(Cell(s["cell"]["floor"], s["cell"]["row"], s["cell"]["col"]))
            for s in trace["steps"]}


def test_run_whole_is_stuck_prefix_walks_through_the_ward(tmp_path, capsys):
    code, out, trace = run(tmp_path, capsys, STAIR_WARD)
    assert code == 3  # STUCK
    assert out[1].startswith("verdict: STUCK (layer 1, context f1")
    assert f"`G !at(ward)` of f1 ({tmp_path / 's.hrs'}:{TASK_LINE})" in out[1]
    assert "at_f1_ward" not in out[1] and "ctx:" not in out[1] and "env(" not in out[1]
    assert out[2] == "monitors: ok"
    assert _rooms_visited(trace) == {"f1.alpha"}
    code, out, trace = run(tmp_path, capsys, STAIR_WARD, "--semantics", "whole")
    assert out[1].startswith("verdict: STUCK (layer 1, context f1")
    code, out, trace = run(tmp_path, capsys, STAIR_WARD, "--semantics", "prefix")
    assert code == 0
    assert out[1] == "verdict: DONE"
    assert out[2] == "monitors: ok"
    assert _rooms_visited(trace) == {"f1.alpha", "f1.ward", "f2.cellar"}


def test_run_flag_overrides_the_spec_line(tmp_path, capsys):
    _, out, _ = run(tmp_path, capsys, with_line("prefix"))
    assert out[1] == "verdict: DONE"
    _, out, _ = run(tmp_path, capsys, with_line("prefix"), "--semantics", "whole")
    assert out[1].startswith("verdict: STUCK")
    _, out, _ = run(tmp_path, capsys, with_line("whole"), "--semantics", "prefix")
    assert out[1] == "verdict: DONE"


# --------------------------------------------------------------------------- test


def test_scenarios_run_under_the_chosen_semantics(tmp_path, capsys):
    path = write(tmp_path, STAIR_WARD)
    assert main(["test", path]) == 1
    out = capsys.readouterr().out
    assert out.startswith("FAIL up: expect done within 40: STUCK")
    assert main(["test", path, "--semantics", "prefix"]) == 0
    assert capsys.readouterr().out.startswith("PASS up (")
    assert main(["test", write(tmp_path, with_line("prefix"), "p.hrs"), "--semantics",
                 "whole"]) == 1
    capsys.readouterr()


# --------------------------------------------------------------------------- compile

# A local play of f1 that leaves for f2 after passing through the ward: alpha, ward, then the
# exit letter in f2.  Its inside part (alpha, ward) violates G !at(ward); its prefix (alpha)
# does not.
THROUGH_WARD = [
    {"at_f1", "at_f1_alpha", "ctx:f1"},
    {"at_f1", "at_f1_ward", "ctx:f1"},
    {"at_f2", "at_f2_cellar", "ctx:f2"},
]
AROUND_WARD = [THROUGH_WARD[0], THROUGH_WARD[2]]


def compiled_f1_to_f2(tmp_path, capsys, name: str, *flags: str):
    out = tmp_path / name
    assert main(["compile", write(tmp_path, STAIR_WARD), "-O", str(out), *flags]) == 0
    capsys.readouterr()
    return from_json((out / "concat" / "l1_f1__f2.json").read_text(encoding="utf-8"))


def test_compile_writes_the_chosen_reading(tmp_path, capsys):
    whole = compiled_f1_to_f2(tmp_path, capsys, "w", "--semantics", "whole")
    default = compiled_f1_to_f2(tmp_path, capsys, "d")
    prefix = compiled_f1_to_f2(tmp_path, capsys, "p", "--semantics", "prefix")
    assert not whole.accepts(THROUGH_WARD) and not default.accepts(THROUGH_WARD)
    assert prefix.accepts(THROUGH_WARD)
    for dfa in (whole, default, prefix):
        assert dfa.accepts(AROUND_WARD)
        assert not dfa.accepts(THROUGH_WARD[:2])  # never left f1
