"""The ``hrspec ltlf2dfa`` command."""

from __future__ import annotations

import json

from hrspec.formats.automaton import from_json
from hrspec.cli import main
from tests.ltlf_text import ltlf_to_dfa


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


# ----------------------------------------------------------- Spot-style options and --word

import pytest  # noqa: E402
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from hrspec.automata.words import format_word  # noqa: E402
from hrspec.logic.printer import to_str  # noqa: E402
from tests.oracles.semantics import ltlf_holds  # noqa: E402
from tests.strategies import formulas, traces  # noqa: E402


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(formulas(("a", "b"), max_depth=3), st.lists(traces(("a", "b"), max_len=5), min_size=1,
                                                     max_size=6))
def test_word_lines_match_the_trace_semantics(capsys, f, ws):
    texts = ["" if format_word(w) == "ε" else format_word(w) for w in ws]
    argv = ["ltlf2dfa", "-f", to_str(f, "ltlf")]
    for t in texts:
        argv += ["--word", t]
    assert main(argv) == 0
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert len(lines) == len(ws) and "Traceback" not in err
    for line, w in zip(lines, ws):
        shown, verdict = line.rsplit(": ", 1)
        assert shown == format_word(w)
        assert verdict == ("accepted" if ltlf_holds(f, w) else "rejected")


def test_words_after_the_automaton_and_in_batches(tmp_path, capsys):
    assert main(["ltlf2dfa", "-f", "F a", "--stats", "--word", "{b} {a}", "--word", ""]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].startswith("atoms=1 states=2") and out[1:] == ["{b} {a}: accepted",
                                                                 "ε: rejected"]
    src = tmp_path / "f.ltlf"
    src.write_text("F a\n# skip\nG b\n")
    assert main(["ltlf2dfa", "-F", str(src), "--word", "{a,b}"]) == 0
    assert capsys.readouterr().out.splitlines() == [f"{src}:1: {{a,b}}: accepted",
                                                    f"{src}:3: {{a,b}}: accepted"]


def test_unread_atoms_are_noted(capsys):
    assert main(["ltlf2dfa", "-f", "F a", "--word", "{A}"]) == 0
    out, err = capsys.readouterr()
    assert out == "{A}: rejected\n" and "does not read A" in err


def test_bad_word_exit_2_at_the_column(capsys):
    assert main(["ltlf2dfa", "-f", "F a", "--word", "{a} {b"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("<word>:1:7: ") and "Traceback" not in err


@pytest.mark.parametrize("flags, start", [(["-d"], "digraph"), (["--dot"], "digraph"),
                                          (["-H"], "HOA: v1"), (["--hoa"], "HOA: v1"),
                                          (["--json"], "{"), (["--stats"], "atoms=1")])
def test_spot_format_flags(flags, start, capsys):
    assert main(["ltlf2dfa", "-f", "F a", *flags]) == 0
    out, err = capsys.readouterr()
    assert out.startswith(start) and err == ""


@pytest.mark.parametrize("fmt, flag", [("dot", "-d"), ("hoa", "-H"), ("json", "--json"),
                                       ("stats", "--stats")])
def test_old_output_format_still_works_with_a_note(fmt, flag, capsys):
    assert main(["ltlf2dfa", "-f", "F a & G b", "-o", fmt]) == 0
    old, err = capsys.readouterr()
    assert f"-o {fmt} is deprecated, use {flag}" in err and err.count("\n") == 1
    assert main(["ltlf2dfa", "-f", "F a & G b", flag]) == 0
    new = capsys.readouterr().out
    if fmt == "stats":
        old, new = old.split(" seconds=")[0], new.split(" seconds=")[0]
    assert old == new


def test_dash_o_names_a_file(tmp_path, capsys):
    dest = tmp_path / "a.hoa"
    assert main(["ltlf2dfa", "-f", "F a", "-H", "-o", str(dest)]) == 0
    assert capsys.readouterr().out == "" and dest.read_text().startswith("HOA: v1")
    assert main(["ltlf2dfa", "-f", "F a", "-o", str(dest), "-O", str(dest)]) == 2
    assert "two output files" in capsys.readouterr().err
    assert main(["ltlf2dfa", "-f", "F a", "-o", "hoa", "--json"]) == 2
    assert "together" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["ltlf2dfa", "-f", "F a", "-H", "--json"])


def test_stats_format(tmp_path, capsys):
    f = "F a & G b"
    assert main(["ltlf2dfa", "-f", f, "--stats=%f: %s states %e edges %A acc %x atoms %X "
                 "t=%t a=%a d=%d p=%p %%[%F|%L]"]) == 0
    dfa = ltlf_to_dfa(f)
    # F a & G b over {a, b}: from each live state the letters with b split by a
    assert capsys.readouterr().out == (f"{f}: {dfa.num_states} states {dfa.num_edges} edges "
                                       f"{len(dfa.accepting)} acc 2 atoms a,b "
                                       f"t={4 * dfa.num_states} a=1 d=1 p=1 %[|]\n")
    src = tmp_path / "f.ltlf"
    src.write_text("\nF a\n")
    assert main(["ltlf2dfa", "-F", str(src), "--stats=%F:%L %r %R"]) == 0
    name, secs, cpu = capsys.readouterr().out.split()
    assert name == f"{src}:2" and float(secs) >= 0 and float(cpu) >= 0
    assert main(["ltlf2dfa", "-f", f, "--stats=%q"]) == 2
    assert "unknown directive %q at column 1" in capsys.readouterr().err
    assert main(["ltlf2dfa", "-f", f, "--stats=50%"]) == 2
    assert "a lone %" in capsys.readouterr().err
    assert main(["ltlf2dfa", "-f", f, "--stats", "states"]) == 2
    assert "has no %-directive" in capsys.readouterr().err


def test_syntax_option_is_accepted(capsys):
    assert main(["ltlf2dfa", "-f", "F a", "--syntax", "spot", "--stats"]) == 0
    assert capsys.readouterr().out.startswith("atoms=1")


def test_syntax_is_passed_to_the_parser(capsys):
    import inspect

    from hrspec.grammar.formula import parse_formula

    if "syntax" not in inspect.signature(parse_formula).parameters:
        assert main(["ltlf2dfa", "-f", "a", "--syntax", "lydia"]) == 2
        assert "not supported" in capsys.readouterr().err
        return
    text = "G (a -> X b) & F end"  # a bare X and end: both read only in Lydia's syntax
    try:
        expected = ltlf_to_dfa(parse_formula(text, syntax="lydia"))
    except Exception:  # noqa: BLE001 - whatever the dialect rejects, the command must too
        assert main(["ltlf2dfa", "-f", text, "--syntax", "lydia"]) == 2
        return
    assert main(["ltlf2dfa", "-f", text, "--syntax", "lydia", "--json"]) == 0
    got = from_json(json.loads(capsys.readouterr().out))
    from hrspec.automata.ops import equivalent

    assert equivalent(got, expected)[0]
    assert main(["ltlf2dfa", "-f", text, "--syntax", "spot"]) == 2  # bare X in hrspec's syntax
