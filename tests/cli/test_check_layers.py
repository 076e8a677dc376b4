"""CLI: ``hrspec check`` and ``hrspec layers`` via hrspec.cli.main, plus text-format robustness."""

from __future__ import annotations



from hrspec.cli import main
from hrspec.world import load_spec, reference_spec_text

REF = reference_spec_text()


def write(tmp_path, name, text, newline="\n"):
    p = tmp_path / name
    p.write_bytes(text.replace("\n", newline).encode("utf-8"))
    return str(p)


def test_check_ok(tmp_path, capsys):
    path = write(tmp_path, "rb.hrs", REF)
    assert main(["check", path]) == 0
    out, err = capsys.readouterr()
    assert out.strip() == ("robot_building: 2 floors, 5 rooms, 3 doors, 1 stair, 1 item, 4 tasks, "
                           "1 assumption, 1 scenario")
    assert "warning: context f1.hall (room, layer 0) has no task" in err
    assert "Traceback" not in err


def test_check_errors_exit_2(tmp_path, capsys):
    bad = REF.replace("#kkkk1llll^#", "#kkkk1llxl^#").replace("task f1:", "task f11:")
    path = write(tmp_path, "bad.hrs", bad)
    assert main(["check", path]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert f"{path}:9:15: unknown glyph 'x' in the map of floor f1" in err
    assert f"{path}:52:6: undefined context 'f11'" in err
    assert "Traceback" not in err


def test_check_missing_file(tmp_path, capsys):
    assert main(["check", str(tmp_path / "nope.hrs")]) == 2
    assert "cannot read file" in capsys.readouterr().err


def test_layers(tmp_path, capsys):
    path = write(tmp_path, "rb.hrs", REF)
    assert main(["layers", path, "-v"]) == 0
    out = capsys.readouterr().out
    assert "layer 0" in out and "layer 1" in out and "layer 2" in out
    assert "  context f1.kitchen\n    env: open_d1, open_d2\n    inside: 8 cells" in out
    assert "  context f1\n    env: closed_d1, closed_d2, holding_bottle, open_d1, open_d2\n" in out
    assert "exits: f2.office" in out
    assert main(["layers", path]) == 0  # without -v, in the DSL's words
    out = capsys.readouterr().out
    assert "  context f1.kitchen\n    env: open(d1), open(d2)\n    inside: 8 cells" in out
    assert ("  context f1\n    env: open(d1), open(d2) (each seen open, seen closed or not "
            "seen); holding(bottle) (observed)\n") in out
    assert "  context building\n    env: holding(bottle) (observed)\n" in out


def test_crlf_and_no_final_newline_and_tabs_outside_maps(tmp_path, capsys):
    base = load_spec(REF, "a.hrs")
    for text in (REF.replace("\n", "\r\n"), REF.rstrip("\n"), REF.replace("task f1:       ", "task\tf1:\t"),
                 REF.replace("\n", "\r")):
        loaded = load_spec(text, "b.hrs")
        assert loaded.summary() == base.summary()
        assert {t.context: t.formula for t in loaded.tasks} == {t.context: t.formula for t in base.tasks}
        assert sorted(loaded.world.rooms) == sorted(base.world.rooms)


def test_crlf_error_positions_unchanged(tmp_path, capsys):
    bad = REF.replace("#kkkk1llll^#", "#kkkk1llxl^#")
    path = write(tmp_path, "bad.hrs", bad, newline="\r\n")
    assert main(["check", path]) == 2
    assert ":9:15: unknown glyph 'x'" in capsys.readouterr().err


def test_tab_in_map_rejected_with_position(tmp_path, capsys):
    bad = REF.replace("      #kkkk#lllll#", "      #kkkk#\tllll#")
    path = write(tmp_path, "tab.hrs", bad)
    assert main(["check", path]) == 2
    assert f"{path}:10:13: tab in map row" in capsys.readouterr().err


def _big_floor(name: str, size: int, stair: str | None, start: bool) -> str:
    rows = ["#" * size]
    inner = size - 2
    for _r in range(1, size - 1):
        row = "#" + "a" * inner + "#"
        rows.append(row)
    rows.append("#" * size)
    if stair:
        rows[1] = "#^" + rows[1][2:]
    if start:
        rows[2] = "#@" + rows[2][2:]
    legend = ["      a = room big"]
    if stair:
        legend.append(f"      ^ = {stair}")
    if start:
        legend.append("      @ = start in big")
    body = "\n".join("      " + r for r in rows)
    return (f"  floor {name} {{\n    map \"\"\"\n{body}\n    \"\"\"\n    legend {{\n"
            + "\n".join(legend) + "\n    }\n  }\n")


def test_200x200_map_checks():
    text = "spec big\nworld w {\n" + _big_floor("f1", 200, None, True) + "}\ntask f1: F at(big)\n"
    loaded = load_spec(text, "big.hrs")
    assert len(loaded.world.rooms["f1.big"].cells) == 198 * 198


def test_20_floor_building_checks():
    floors = []
    for i in range(20):
        # stair s{i} links floor i and i+1: each floor has the stair down (glyph v) and up (^)
        rows = ["##########", "#aaaaaaaa#", "#aaaaaaaa#", "##########"]
        legend = ["      a = room r"]
        if i > 0:
            rows[1] = "#v" + rows[1][2:]
            legend.append(f"      v = stair s{i - 1} in r")
        if i < 19:
            rows[2] = rows[2][:-2] + "^#"
            legend.append(f"      ^ = stair s{i} in r")
        if i == 0:
            rows[2] = "#@" + rows[2][2:]
            legend.append("      @ = start in r")
        body = "\n".join("      " + r for r in rows)
        floors.append(f"  floor g{i} {{\n    map \"\"\"\n{body}\n    \"\"\"\n    legend {{\n"
                      + "\n".join(legend) + "\n    }\n  }\n")
    text = "spec tall\nworld w {\n" + "".join(floors) + "}\ntask w: F at(g19)\n"
    loaded = load_spec(text, "tall.hrs")
    assert len(loaded.world.floors) == 20 and len(loaded.world.stairs) == 19
    assert not [w for w in loaded.warnings if "unreachable" in w.message]
