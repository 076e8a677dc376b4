"""The ``hrspec ltlf2dfa`` command."""

from __future__ import annotations

import json

from hrspec.automata.export import from_json
from hrspec.cli import main
from hrspec.translators.ltlf2dfa import ltlf_to_dfa


def test_formula_to_dot(capsys):
    assert main(["ltlf2dfa", "-f", "F a & G b"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("digraph") and "F a & G b" in out


def test_file_to_json_lines_in_order(tmp_path, capsys):
    path = tmp_path / "f.ltlf"
    path.write_bytes(b"# comment\r\nF a\r\n\r\n  G (a -> X b)\r\nb U c\r\n")
    assert main(["ltlf2dfa", "-F", str(path), "--json", "--next", "strong"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 3
    for line, text in zip(lines, ["F a", "G (a -> X[!] b)", "b U c"]):
        back = from_json(json.loads(line))
        assert back.num_states == ltlf_to_dfa(text).num_states
        assert back.accepting == ltlf_to_dfa(text).accepting


def test_stats_and_outfile(tmp_path, capsys):
    path = tmp_path / "f.ltlf"
    path.write_text("F a\nF a & F b\n")
    out = tmp_path / "stats.txt"
    assert main(["ltlf2dfa", "-F", str(path), "--stats", "-O", str(out)]) == 0
    assert capsys.readouterr().out == ""
    rows = out.read_text().splitlines()
    assert rows[0].startswith(f"{path}:1: atoms=1 states=2 ")
    assert rows[1].startswith(f"{path}:2: atoms=2 states=4 edges=")
    assert "seconds=" in rows[1]


def test_hoa(capsys):
    assert main(["ltlf2dfa", "-f", "WX a", "-H"]) == 0
    assert capsys.readouterr().out.startswith("HOA: v1")


def test_syntax_error_in_file_names_file_line_and_column(tmp_path, capsys):
    path = tmp_path / "bad.ltlf"
    path.write_text("F a\n\n# x\nG (a -> X b)\n")
    assert main(["ltlf2dfa", "-F", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:4:9: bare 'X' is ambiguous")
    assert "Traceback" not in err


def test_errors_exit_2(tmp_path, capsys):
    assert main(["ltlf2dfa", "-f", "F a &"]) == 2
    assert capsys.readouterr().err.startswith("<formula>:1:")
    assert main(["ltlf2dfa", "-F", str(tmp_path / "missing.ltlf")]) == 2
    assert "cannot read" in capsys.readouterr().err
    path = tmp_path / "big.ltlf"
    path.write_text("F a\nF a & F b & F c\n")
    assert main(["ltlf2dfa", "-F", str(path), "--max-states", "4"]) == 2
    assert capsys.readouterr().err.startswith(f"{path}:2: ")
