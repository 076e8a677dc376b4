"""Messages in the user's terms: STUCK reasons, ``check --solve`` errors, assumptions that
``run`` could not use, the top task's name, the bare-``X`` hint and ``next``, warning names.

Every check looks for the user's own text (formulas as written, with ``file:line``; places and
doors by name) and for the absence of the internal encodings (mangled atoms ``at_f1_hall``,
observed doors ``closed_d1``, context atoms ``"ctx:f2"``, vertices ``env(...|...)``, automaton
labels ``(...) · ... [whole]``); the internal form appears only under ``-v``.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hrspec.cli import main
from hrspec.controller.wording import Wording, user_atoms
from hrspec.diagnostics import GAME_WARNINGS, SPEC_WARNINGS, WarningPolicy
from hrspec.errors import HrspecError, SpecError
from hrspec.logic import ast as A
from hrspec.world import load_spec, reference_spec_text

ROOT = Path(__file__).resolve().parents[2]
INTERNAL = re.compile(r"\b(?:at|open|closed|holding)_[a-z0-9_]+|ctx:|\b(?:env|sys)\(|·|\[whole\]"
                      r"|\[prefix\]|#")
F1_TASK = "task f1:       holding(bottle) -> F at(kitchen)"
F1_LINE = 52
ASSUME_LINE = 44


def write(tmp_path: Path, text: str, name: str = "robot_building.hrs") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def run_cli(capsys, *argv) -> tuple[int, str, str]:
    status = main([str(a) for a in argv])
    out = capsys.readouterr()
    return status, out.out, out.err


def verdict(out: str) -> str:
    return next(ln for ln in out.splitlines() if ln.startswith("verdict: "))


# --------------------------------------------------------------------------- STUCK


def test_stuck_names_the_task_as_written_with_its_line(tmp_path, capsys):
    path = write(tmp_path, reference_spec_text().replace(F1_TASK, "task f1: F holding(bottle)"))
    status, out, _ = run_cli(capsys, "run", path)
    line = verdict(out)
    assert status == 3 and line.startswith("verdict: STUCK (layer 1, context f1: ")
    assert f"`F holding(bottle)` of f1 ({path}:{F1_LINE})" in line
    assert "f1.hall" in line and "a move into f2" in line
    assert not INTERNAL.search(line), line
    assert "internal:" not in out
    status, out, _ = run_cli(capsys, "run", path, "-v")
    internal = next(ln for ln in out.splitlines() if ln.startswith("internal: "))
    assert status == 3 and verdict(out) == line
    assert "holding_bottle" in internal and '"ctx:f2"' in internal


def test_stuck_names_the_assumption_as_written_and_the_doors(tmp_path, capsys):
    path = write(tmp_path, reference_spec_text())
    status, out, _ = run_cli(capsys, "run", path, "--concept", "winning")
    line = verdict(out)
    assert status == 3
    assert (f"ignores the assumption `forall d in doors: G F open(d)` for d1, d2 "
            f"({path}:{ASSUME_LINE})") in line
    assert f"`holding(bottle) -> F at(kitchen)` of f1 ({path}:{F1_LINE})" in line
    assert "d2 closed" in line and "robot waiting" in line
    assert not INTERNAL.search(line), line


def test_stuck_without_an_assumption_says_what_the_environment_may_do(tmp_path, capsys):
    text = reference_spec_text().replace("assume forall d in doors: G F open(d)", "")
    path = write(tmp_path, text)
    status, out, _ = run_cli(capsys, "run", path, "--env", "spiteful")
    line = verdict(out)
    assert status == 3 and "forever" in line and "d2 closed" in line
    assert "no assumption forbids it" in line and not INTERNAL.search(line), line


def test_the_trace_carries_the_users_verdict(tmp_path, capsys):
    import json

    path = write(tmp_path, reference_spec_text().replace(F1_TASK, "task f1: F holding(bottle)"))
    trace = tmp_path / "t.json"
    run_cli(capsys, "run", path, "--trace", trace)
    text = json.loads(trace.read_text())["verdict"]
    assert text.startswith("STUCK (layer 1") and not INTERNAL.search(text)


# --------------------------------------------------------------------------- check rejects what run would


BAD = reference_spec_text().replace("assume forall d in doors: G F open(d)",
                                    "assume forall d in doors: G (!open(d) -> F G open(d))")


@pytest.mark.parametrize("command", ["check", "run", "test", "compile"])
def test_an_assumption_run_cannot_use_is_rejected_at_its_line(tmp_path, capsys, command):
    path = write(tmp_path, BAD)
    argv = [command, path] + (["-O", tmp_path / "out"] if command == "compile" else [])
    status, out, err = run_cli(capsys, *argv)
    assert status == 2 and out == ""
    first = err.splitlines()[0]
    assert first == (f"{path}:{ASSUME_LINE}:1: assumption `forall d in doors: G (!open(d) -> "
                     f"F G open(d))` is not supported: G (open(d) | F G open(d)): neither it "
                     f"nor its negation has a deterministic Büchi automaton, and it is not a "
                     f"conjunction or disjunction; assumptions must be Boolean combinations of "
                     f"safety, recurrence (G F) and persistence (F G) properties")
    assert "G F open(d)" in err and "F G open(d)" in err  # the hint names shapes that work


def test_an_assumption_without_forall_is_checked_too():
    text = reference_spec_text().replace("assume forall d in doors: G F open(d)",
                                         "assume G F open(d1) & G (open(d1) -> F G open(d2))")
    with pytest.raises(SpecError) as info:
        load_spec(text, "s.hrs")
    assert str(info.value).startswith(f"s.hrs:{ASSUME_LINE}:1: assumption `G F open(d1) & G "
                                      f"(open(d1) -> F G open(d2))` is not supported: G "
                                      f"(!open(d1) | F G open(d2)): neither")


def test_persistence_and_boolean_combinations_load():
    for formula in ("forall d in doors: F G open(d)", "G F open(d1) & F G open(d2)",
                    "forall d in doors: G F open(d) | F G open(d)", "G open(d1) | F G open(d3)"):
        spec = load_spec(reference_spec_text().replace(
            "assume forall d in doors: G F open(d)", f"assume {formula}"), "s.hrs")
        assert len(spec.assumptions) == 1


def test_recurrence_assumptions_still_load():
    for formula in ("G F open(d1) & G F open(d2)", "G (!open(d1) -> F open(d1))",
                    "G F (open(d1) & open(d2))", "F open(d3)"):
        spec = load_spec(reference_spec_text().replace(
            "assume forall d in doors: G F open(d)", f"assume {formula}"), "s.hrs")
        assert len(spec.assumptions) == 1


# --------------------------------------------------------------------------- the top task


def test_the_top_task_is_named_after_the_world():
    text = reference_spec_text().replace("world building {", "world tower {")
    with pytest.raises(SpecError) as info:
        load_spec(text, "s.hrs")
    message = str(info.value)
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if ln.startswith("task building:"))
    assert message.startswith(f"s.hrs:{line}:6: there is no context 'building': the top-layer "
                              f"task is named after the world, here 'tower'")
    assert "write `task tower: ...`" in message
    assert message.count("s.hrs:") == 1  # one error, not also "undefined context"
    spec = load_spec(text.replace("task building:", "task tower:"), "s.hrs")
    assert [t.layer for t in spec.tasks if t.context == "tower"] == [2]


def test_a_floor_called_building_is_still_a_floor():
    text = reference_spec_text().replace("floor f1 {", "floor building {").replace(
        "world building {", "world tower {").replace("task f1:", "task building:", 1)
    text = text.replace("task building: F (at(f2) & F at(f1))", "task tower: F at(f2)")
    spec = load_spec(text, "s.hrs")
    assert {t.context: t.layer for t in spec.tasks}["building"] == 1


def test_a_missing_top_task_says_how_it_is_named():
    text = "\n".join(ln for ln in reference_spec_text().splitlines()
                     if not ln.startswith("task building:"))
    spec = load_spec(text, "s.hrs")
    (w,) = [w for w in spec.warnings if "layer 2" in w.message]
    assert "`task building: ...`" in w.message and w.category == "missing-task"


# --------------------------------------------------------------------------- bare X and next


BARE_X = reference_spec_text().replace("task f2:       F at(storage)",
                                       "task f2:       F (at(office) & X at(storage))")


def test_bare_x_hint_offers_what_works_for_a_spec(tmp_path, capsys):
    path = write(tmp_path, BARE_X)
    status, _, err = run_cli(capsys, "check", path)
    assert status == 2 and "bare 'X' is ambiguous on finite traces" in err
    hint = err.splitlines()[-1]
    assert "`next strong`" in hint and "`next weak`" in hint and "--next" in hint
    for command in ("check", "run", "compile", "test"):
        assert command in hint


@pytest.mark.parametrize("command", ["check", "run", "compile", "test"])
def test_next_flag_on_every_spec_command(tmp_path, capsys, command):
    path = write(tmp_path, BARE_X)
    argv = [command, path, "--next", "strong"]
    if command == "compile":
        argv += ["-O", tmp_path / "out"]
    if command == "run":
        argv += ["--steps", "2"]
    status, _, err = run_cli(capsys, *argv)
    assert "bare 'X'" not in err and status != 2, err


def _next_op(spec) -> A.Op:
    f = next(t.formula for t in spec.tasks if t.context == "f2")
    ops = set()
    A.fold(f, lambda node, args: ops.add(node.op) or node)
    (op,) = ops & {A.Op.NEXT, A.Op.WNEXT}
    return op


def test_next_line_and_flag():
    for word, op in (("strong", A.Op.NEXT), ("weak", A.Op.WNEXT)):
        text = BARE_X.replace("task building:", f"next {word}\ntask building:")
        spec = load_spec(text, "s.hrs")
        assert spec.spec.next is not None and spec.spec.next.mode == word
        assert _next_op(spec) is op
        other = "weak" if word == "strong" else "strong"
        assert _next_op(load_spec(text, "s.hrs", next_mode=other)) is not op  # the flag wins
    assert _next_op(load_spec(BARE_X, "s.hrs", next_mode="weak")) is A.Op.WNEXT


def test_next_line_after_the_tasks_still_applies():
    spec = load_spec(BARE_X + "next weak\n", "s.hrs")
    assert _next_op(spec) is A.Op.WNEXT


@pytest.mark.parametrize("extra,message", [
    ("next strict\n", "unknown next 'strict'; choose strong or weak"),
    ("next weak\nnext strong\n", "a second next line (the first is at"),
])
def test_bad_next_lines(extra, message):
    with pytest.raises(SpecError) as info:
        load_spec(reference_spec_text() + extra, "s.hrs")
    assert message in str(info.value)


def test_assumptions_keep_plain_next():
    text = reference_spec_text().replace("assume forall d in doors: G F open(d)",
                                         "assume forall d in doors: G (!open(d) -> X open(d))")
    for mode in (None, "weak"):
        spec = load_spec(text, "s.hrs", next_mode=mode)
        ops = set()
        A.fold(spec.assumptions[0].formula, lambda node, args: ops.add(node.op) or node)
        assert A.Op.NEXT in ops and A.Op.WNEXT not in ops


# --------------------------------------------------------------------------- warnings


def test_every_spec_warning_has_a_documented_name(tmp_path, capsys):
    status, _, err = run_cli(capsys, "check", write(tmp_path, reference_spec_text()))
    lines = err.splitlines()
    assert status == 0 and lines and all(ln.endswith("[-W missing-task]") for ln in lines)
    dsl = (ROOT / "docs" / "dsl.md").read_text(encoding="utf-8")
    section = dsl[dsl.index("## Warnings"):dsl.index("## Error messages")]
    for name in (*SPEC_WARNINGS, *GAME_WARNINGS):
        assert f"`{name}`" in section, name


def test_w_no_name_silences_one_category(tmp_path, capsys):
    # a room with no door nor stair: unreachable, and without a task
    text = reference_spec_text().replace("      #hhh@hhhhhh#\n      ############",
                                         "      #hhh@hhhhhh#\n      ############\n"
                                         "      #zzz########\n      ############")
    text = text.replace("      h = room hall\n", "      h = room hall\n      z = room attic\n")
    path = write(tmp_path, text)
    status, _, err = run_cli(capsys, "check", path)
    names = {re.search(r"\[-W (.*)\]$", ln).group(1) for ln in err.splitlines()}
    assert status == 0 and names == {"missing-task", "unreachable-room"}
    status, _, err = run_cli(capsys, "check", path, "-W", "no-missing-task")
    assert status == 0 and err.splitlines() and all(
        ln.endswith("[-W unreachable-room]") and "attic" in ln for ln in err.splitlines())
    status, _, err = run_cli(capsys, "check", path, "-W", "no-missing-task", "-W", "missing-task")
    assert "[-W missing-task]" in err  # a later flag wins
    status, out, err = run_cli(capsys, "check", path, "-W", "error=unreachable-room",
                               "-W", "no-missing-task")
    assert status == 2 and out == "" and err.splitlines() and all(
        ": error: " in ln and ln.endswith("[-W error=unreachable-room]") for ln in err.splitlines())
    status, _, err = run_cli(capsys, "check", path, "-q")
    assert status == 0 and err == ""
    status, _, err = run_cli(capsys, "check", path, "-q", "--strict")
    assert status == 2 and err  # -q does not hide what --strict made errors


def test_prefix_warnings_have_their_own_name(tmp_path, capsys):
    text = reference_spec_text().replace(F1_TASK, "task f1: G !at(lab)")
    path = write(tmp_path, text)
    status, _, err = run_cli(capsys, "check", path, "--semantics", "prefix",
                             "-W", "no-missing-task")
    assert status == 0 and err.splitlines() and all(
        ln.endswith("[-W prefix-vacuous]") for ln in err.splitlines())
    status, _, err = run_cli(capsys, "check", path, "--semantics", "prefix",
                             "-W", "no-missing-task", "-W", "no-prefix-vacuous")
    assert status == 0 and err == ""


def test_unknown_warning_names_are_errors(tmp_path, capsys):
    status, out, err = run_cli(capsys, "check", write(tmp_path, reference_spec_text()),
                               "-W", "no-missing-tasks")
    assert status == 2 and out == ""
    assert "unknown warning 'missing-tasks'" in err and "missing-task" in err


def test_warning_policy_reads_flags_in_order():
    known = tuple(SPEC_WARNINGS)
    p = WarningPolicy.from_flags(["error", "no-missing-task"], known)
    assert p.level("missing-task") is None and p.level("unreachable-room") == "error"
    p = WarningPolicy.from_flags(["error=missing-task", "missing-task"], known)
    assert p.level("missing-task") == "warning"
    p = WarningPolicy.from_flags([], known, quiet=True)
    assert all(p.level(n) is None for n in known)
    with pytest.raises(HrspecError):
        WarningPolicy.from_flags(["error=nope"], known)
    with pytest.raises(ValueError):
        p.level("nope")


# --------------------------------------------------------------------------- the wording itself


def test_user_atoms_spell_the_dsl():
    spec = load_spec(reference_spec_text(), "s.hrs")
    atoms = user_atoms(spec)
    assert atoms["at_f1_kitchen"] == "at(kitchen)" and atoms["at_f2"] == "at(f2)"
    assert atoms["open_d1"] == "open(d1)" and atoms["closed_d1"] == "!open(d1)"
    assert atoms["holding_bottle"] == "holding(bottle)"
    words = Wording(spec)
    f = A.and_(A.always(A.eventually(A.not_(A.atom("closed_d1")))), A.atom("at_f1_hall"))
    assert words.formula(f) == "G F open(d1) & at(hall)"
    assert words.atoms_in("it depends on holding_bottle and !closed_d2") == \
        "it depends on holding(bottle) and open(d2)"


def test_rooms_of_the_same_name_stay_qualified():
    text = reference_spec_text().replace("o = room office", "o = room hall").replace(
        "in office", "in hall")
    atoms = user_atoms(load_spec(text, "s.hrs"))
    assert atoms["at_f1_hall"] == "at(f1.hall)" and atoms["at_f2_hall"] == "at(f2.hall)"


def test_gate_reasons_name_the_task_and_the_cell():
    words = Wording(load_spec(reference_spec_text(), "s.hrs"))
    text = words.reason(0, "f1.lab", "its target f2.office cannot be entered: the first letter "
                        "of a local play entering at f2:1,1+bottle violates the task of f2, "
                        "whatever the environment does")
    assert "entering at f2.office@1,1 holding bottle violates the task `F at(storage)` of f2 " \
           "(s.hrs:50)" in text


def test_an_environment_move_is_told_in_words():
    from types import SimpleNamespace

    from hrspec.controller.run import stuck_reason
    from hrspec.world import Pose

    spec = load_spec(reference_spec_text(), "s.hrs")
    start = Pose(spec.world.start)
    reason = "the environment's move at step 4 left the strategy's winning region"
    controller = SimpleNamespace(problem=SimpleNamespace(spec=spec),
                                 stuck_at=(0, "f1.hall", reason, "environment"),
                                 play=[(frozenset({"open_d1", "open_d2"}), start)] * 4)
    records = [SimpleNamespace(x=frozenset({"open_d1", "open_d3"}), k=3)]
    assert stuck_reason(controller, records) == f"{reason} (d2 closed, d3 opened at step 4)"
    assert stuck_reason(controller, records, internal=True) == reason
    controller.stuck_at = (0, "f1.hall", reason, "unrealizable")
    assert stuck_reason(controller, records) == reason
