"""``hrspec ltl2dba`` command line."""

from __future__ import annotations

import json

import pytest

from hrspec.formats.automaton import from_json
from hrspec.cli import main
from hrspec.grammar.formula import parse_formula
from tests.oracles.semantics import ltl_holds_lasso


def test_formula_stats(capsys):
    assert main(["ltl2dba", "-f", "G F a & G F b", "--stats"]) == 0
    out = capsys.readouterr().out
    assert "states=3" in out and "accepting=1" in out and "atoms=2" in out


def test_json_round_trips_and_matches_the_reference(capsys):
    assert main(["ltl2dba", "-f", "G (r -> F g)", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["kind"] == "dba" and data["atoms"] == ["g", "r"]
    aut = from_json(data)
    f = parse_formula("G (r -> F g)", logic="ltl")
    r, g = frozenset({"r"}), frozenset({"g"})
    for prefix, loop in [((), (r,)), ((), (r, g)), ((r,), (frozenset(),)), ((), (frozenset(),))]:
        assert aut.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop)


def test_hoa_and_dot(capsys):
    assert main(["ltl2dba", "-f", "G F a", "-H"]) == 0
    hoa = capsys.readouterr().out
    assert hoa.startswith("HOA: v1") and "Acceptance: 1 Inf(0)" in hoa and "States: 2" in hoa
    assert main(["ltl2dba", "-f", "G F a"]) == 0
    dot = capsys.readouterr().out
    assert dot.startswith("digraph") and "doublecircle" in dot


def test_file_json_lines_crlf_comments(tmp_path, capsys):
    src = tmp_path / "assume.ltl"
    src.write_bytes(b"# doors\r\nG F open1\r\n\r\n   G (req -> F grant)\r\n  # more\r\nG safe\r\n")
    out = tmp_path / "out.jsonl"
    assert main(["ltl2dba", "-F", str(src), "--json", "-O", str(out)]) == 0
    lines = out.read_text().splitlines()
    assert len(lines) == 3
    kinds = [json.loads(line)["kind"] for line in lines]
    assert kinds == ["dba"] * 3
    assert [json.loads(line)["atoms"] for line in lines] == [["open1"], ["grant", "req"], ["safe"]]


def test_file_unsupported_names_file_and_line(tmp_path, capsys):
    src = tmp_path / "bad.ltl"
    src.write_text("G F a\n\nF G p\n")
    assert main(["ltl2dba", "-F", str(src), "--stats"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == (f"{src}:3: F G p has no deterministic Büchi automaton: "
                           "it is a persistence property")
    assert "Traceback" not in err


def test_file_syntax_error_names_file_line_column(tmp_path, capsys):
    src = tmp_path / "bad.ltl"
    src.write_text("G F a\n  G (a &\n")
    assert main(["ltl2dba", "-F", str(src)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{src}:2:")
    assert "Traceback" not in err


@pytest.mark.parametrize("argv", [
    ["ltl2dba", "-f", "F G p"],
    ["ltl2dba", "-f", "G F (a"],
    ["ltl2dba", "-f", "last & a"],
    ["ltl2dba", "-F", "/nonexistent/file.ltl"],
    ["ltl2dba", "-f", "G (r1 -> F g1) & G (r2 -> F g2)", "--max-states", "2"],
    ["ltl2dba", "-f", "G F a", "--max-states", "0"],
])
def test_bad_input_exit_2_without_traceback(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.strip() and "Traceback" not in err


def test_formula_and_file_are_exclusive(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["ltl2dba", "-f", "a", "-F", "x"])
    assert exc.value.code == 2


# ----------------------------------------------------------- Spot-style options and --word

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from hrspec.automata.words import format_lasso  # noqa: E402
from hrspec.logic.printer import to_str  # noqa: E402
from tests.strategies import lassos  # noqa: E402
from tests.strategies import recurrence  # noqa: E402


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(recurrence(1), st.lists(lassos(("a", "b", "c"), 3, 3), min_size=1, max_size=6))
def test_word_lines_match_the_lasso_semantics(capsys, f, ls):
    argv = ["ltl2dba", "-f", to_str(f, "ltl")]
    for prefix, loop in ls:
        argv += ["--word", format_lasso(prefix, loop) + "^w"]
    assert main(argv) == 0, capsys.readouterr().err
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == len(ls)
    for line, (prefix, loop) in zip(lines, ls):
        shown, verdict = line.rsplit(": ", 1)
        assert shown == format_lasso(prefix, loop)
        assert verdict == ("accepted" if ltl_holds_lasso(f, prefix, loop) else "rejected")


def test_a_finite_word_is_not_a_lasso(capsys):
    assert main(["ltl2dba", "-f", "G F a", "--word", "{a} {}"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("<word>:1:7: a lasso needs a loop")


def test_spot_flags_and_the_old_scheme(tmp_path, capsys):
    assert main(["ltl2dba", "-f", "G F a", "-H"]) == 0
    new = capsys.readouterr().out
    assert main(["ltl2dba", "-f", "G F a", "-o", "hoa"]) == 0
    old, err = capsys.readouterr()
    assert old == new and "-o hoa is deprecated, use -H" in err
    dest = tmp_path / "a.json"
    assert main(["ltl2dba", "-f", "G F a", "--json", "-o", str(dest)]) == 0
    assert json.loads(dest.read_text())["kind"] == "dba"
    assert main(["ltl2dba", "-f", "G F a & G F b", "--stats=%s %A %a"]) == 0
    assert capsys.readouterr().out == "3 1 1\n"


def test_the_default_state_limit_is_the_translators():
    from hrspec.cli import ltl2dba as cli
    from hrspec.translators import ltl2dba as translator

    assert cli.DEFAULT_MAX_STATES == translator.DEFAULT_MAX_STATES
