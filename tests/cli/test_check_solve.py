"""hrspec check --solve: tasks that demand observed holding(...) above layer 0."""

from hrspec.cli import main
from hrspec.world.problem import task_realizability
from hrspec.world import load_reference_spec, load_spec, reference_spec_text


def test_bundled_tasks_are_all_realizable():
    assert task_realizability(load_reference_spec()) == []


def test_demanding_holding_at_the_room_layer_is_reported(tmp_path, capsys):
    text = reference_spec_text().replace("task f2:       F at(storage)",
                                         "task f2:       F at(storage) & F holding(bottle)")
    found = task_realizability(load_spec(text, "bad.hrs"))
    assert [(t.context, t.layer) for t, _ in found] == [("f2", 1)]
    assert "holding_bottle" in found[0][1] and "observed" in found[0][1]
    path = tmp_path / "bad.hrs"
    path.write_text(text)
    assert main(["check", "--solve", str(path)]) == 1
    err = capsys.readouterr().err
    line = next(ln for ln in err.splitlines() if ": error: " in ln)
    task_line = text.splitlines().index(next(ln for ln in text.splitlines()
                                             if ln.startswith("task f2:"))) + 1
    assert line.startswith(f"{path}:{task_line}:1: error: task `F at(storage) & F holding(bottle)` "
                           f"of f2 (layer 1) cannot be enforced")
    assert "holding(bottle)" in line.split("enforced", 1)[1] and "holding_bottle" not in err
    assert main(["check", "--solve", "-v", str(path)]) == 1
    assert "  internal: " in capsys.readouterr().err  # the internal form only under -v


def test_check_solve_exits_0_when_every_task_is_realizable(tmp_path, capsys):
    path = tmp_path / "ok.hrs"
    path.write_text(reference_spec_text())
    assert main(["check", "--solve", "-q", str(path)]) == 0
    assert capsys.readouterr().err == ""
