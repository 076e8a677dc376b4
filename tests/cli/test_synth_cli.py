"""``hrspec synth``: table, JSON, output file and exit status."""

from __future__ import annotations

import json

from hrspec.cli import main
from hrspec.controller.synth import needed_games
from hrspec.world import load_reference_spec, reference_spec_text

BAD = reference_spec_text().replace("task f2:       F at(storage)",
                                    "task f2:       F at(storage) & F holding(bottle)")


def test_bundled_spec_is_realizable_everywhere(capsys):
    assert main(["synth"]) == 0
    out = capsys.readouterr().out
    games = len(needed_games(load_reference_spec()))
    assert f"robot_building: {games} local games" in out
    assert f"every local game is realizable ({games})" in out
    rows = [line.split() for line in out.splitlines()[2:5]]
    assert [r[0] for r in rows] == ["2", "1", "0"]
    assert sum(int(r[3]) for r in rows) == games


def test_unrealizable_games_are_named_and_exit_1(tmp_path, capsys):
    path = tmp_path / "bad.hrs"
    path.write_text(BAD)
    assert main(["synth", str(path)]) == 1
    out = capsys.readouterr().out
    assert "local games are not realizable:" in out
    assert "  floor f2, its task:" in out
    assert "holding_bottle" in out


def test_an_unrealizable_room_game_names_the_items_in_hand(tmp_path, capsys):
    path = tmp_path / "no_d3.hrs"
    path.write_text(reference_spec_text().replace("assume forall d in doors: G F open(d)",
                                                  "assume G F open(d1) & G F open(d2)"))
    assert main(["synth", str(path)]) == 1
    out = capsys.readouterr().out
    assert "  room f2.storage, target f2.office, holding bottle: " in out
    assert "  room f2.storage, target f2.office: " in out


def test_json_and_output_file_agree_and_are_deterministic(tmp_path, capsys):
    out_file = tmp_path / "report.json"
    assert main(["synth", "--json", "-o", str(out_file)]) == 0
    printed = capsys.readouterr().out
    assert printed == out_file.read_text()
    data = json.loads(printed)
    assert data["games"] == len(data["results"]) == len(needed_games(load_reference_spec()))
    assert data["unrealizable"] == 0 and "seconds" not in data
    assert main(["synth", "--json"]) == 0
    assert capsys.readouterr().out == printed
    assert main(["synth", "--json", "--timings"]) == 0
    assert json.loads(capsys.readouterr().out)["seconds"] >= 0


def test_no_share_solves_every_game(capsys):
    assert main(["synth", "--json", "--no-share"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["shared"] == 0 and data["solves"] == data["games"]


def test_bad_input_exits_2_without_traceback(tmp_path, capsys):
    assert main(["synth", str(tmp_path / "missing.hrs")]) == 2
    err = capsys.readouterr().err
    assert "no such file" in err and "Traceback" not in err
    bad = tmp_path / "syntax.hrs"
    bad.write_text("spec x\nworld {\n")
    assert main(["synth", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:" in err and "Traceback" not in err


def test_unwritable_output_fails_before_solving(tmp_path, capsys):
    target = tmp_path / "no" / "such" / "dir" / "r.json"
    assert main(["synth", "-o", str(target)]) == 2
    assert capsys.readouterr().out == ""
