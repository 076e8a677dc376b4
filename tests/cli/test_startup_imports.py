"""What a run's start-up imports: ``dd`` without ``networkx`` (see :mod:`hrspec.automata.bdd`),
and the monitors without the translators they check."""

from __future__ import annotations

import subprocess
import sys

import pytest


def _modules_after(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sys.modules))"],
                         capture_output=True, text=True, check=True).stdout
    return set(out.split())


def test_a_run_does_not_import_networkx():
    loaded = _modules_after("import hrspec.cli, hrspec.controller.run\n"
                            "hrspec.cli.build_parser()")
    assert "dd.cudd" in loaded
    assert "networkx" not in loaded


def test_networkx_still_imports_after_hrspec():
    pytest.importorskip("networkx")
    loaded = _modules_after("import hrspec.automata.bdd\nimport networkx\n"
                            "assert networkx.DiGraph")
    assert "networkx" in loaded


def test_monitors_import_no_translator():
    loaded = _modules_after("import hrspec.controller.monitors")
    assert not {m for m in loaded if m.startswith("hrspec.translators")}


def _command_modules(*argv: str) -> set[str]:
    """The modules loaded by a whole ``hrspec`` run with ``argv`` (its output discarded)."""
    code = ("import contextlib, io, sys\nfrom hrspec.cli import main\n"
            "with contextlib.redirect_stdout(io.StringIO()):\n"
            f"    status = main({list(argv)!r})\n"
            "assert status == 0, status\n"
            "print(' '.join(sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    return set(out.split())


@pytest.mark.parametrize("syntax", ["spot", "lydia"])
def test_a_one_formula_translation_imports_no_lark_numba_or_networkx(syntax):
    loaded = _command_modules("ltlf2dfa", "-f", "G (a -> F b)", "--syntax", syntax)
    assert "hrspec.translators.ltlf2dfa" in loaded
    assert "hrspec.grammar.formula" in loaded
    assert not {m for m in loaded if m.split(".")[0] in ("lark", "numba", "networkx")}


def test_reading_a_spec_imports_no_lark():
    from pathlib import Path

    spec = Path(__file__).resolve().parents[2] / "hrspec" / "data" / "robot_building.hrs"
    loaded = _command_modules("check", str(spec))
    assert "hrspec.grammar.hrs" in loaded
    assert not {m for m in loaded if m.split(".")[0] == "lark"}


def test_the_output_format_decides_which_writer_is_imported():
    dot = _command_modules("ltlf2dfa", "-f", "F a")
    hoa = _command_modules("ltlf2dfa", "-f", "F a", "-H")
    stats = _command_modules("ltlf2dfa", "-f", "F a", "--stats")
    assert "hrspec.render.dot" in dot and "hrspec.formats.automaton" not in dot
    assert "hrspec.games" not in dot  # drawing an automaton needs no game module
    assert "hrspec.formats.automaton" in hoa and "hrspec.render.dot" not in hoa
    assert not {"hrspec.render.dot", "hrspec.formats.automaton"} & stats


def test_a_run_imports_only_its_own_command_module():
    loaded = _command_modules("ltlf2dfa", "-f", "F a")
    commands = {m for m in loaded if m.startswith("hrspec.cli.") and "._" not in m}
    assert commands == {"hrspec.cli.ltlf2dfa"}


def _frozen_at_exit(code: str) -> tuple[str, str]:
    """What a child running ``code`` reports, at its very end, on whether the objects alive at
    exit were frozen (out of the cyclic collector's reach), and its standard error."""
    probe = ("import atexit, gc, sys\n"
             "atexit.register(lambda: print('frozen' if gc.get_freeze_count() else 'not'))\n")
    res = subprocess.run([sys.executable, "-c", probe + code], capture_output=True, text=True,
                         check=True)
    return res.stdout.split()[-1], res.stderr


def test_a_command_leaves_the_collector_out_of_the_shutdown():
    frozen, stderr = _frozen_at_exit(
        "import contextlib, io\nfrom hrspec.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['ltlf2dfa', '-f', 'G (a -> F b)', '--word', '{a} {b}'])")
    assert frozen == "frozen"
    assert stderr == ""  # in particular no BDD node left referenced at CUDD's shutdown


def test_importing_the_cli_alone_changes_nothing_at_exit():
    assert _frozen_at_exit("import hrspec.cli")[0] == "not"


def test_a_one_formula_run_to_standard_output_leaves_file_writing_and_dd_extras_out():
    loaded = _command_modules("ltlf2dfa", "-f", "F a")
    assert "hrspec.output" not in loaded  # pathlib, tempfile, json: only for -o FILE
    assert not {"ply", "astutils", "shelve"} & loaded  # dd's parser and file formats


def test_an_output_file_is_still_written(tmp_path):
    out = tmp_path / "a.dot"
    loaded = _command_modules("ltlf2dfa", "-f", "F a", "-o", str(out))
    assert "hrspec.output" in loaded
    assert out.read_text().startswith("digraph")


@pytest.mark.parametrize("columns", ["40", "100", "bad", None])
def test_help_texts_are_wrapped_as_argparse_wraps_them(monkeypatch, columns):
    """The parsers learn the terminal's width without shutil; the help of every command is
    what argparse's own formatter (asking shutil) writes."""
    import argparse

    from hrspec.cli import _command_modules, build_parser

    if columns is None:
        monkeypatch.delenv("COLUMNS", raising=False)
    else:
        monkeypatch.setenv("COLUMNS", columns)

    def helps() -> list[str]:
        parser = build_parser()
        subparsers = next(a for a in parser._actions
                          if isinstance(a, argparse._SubParsersAction))
        return [parser.format_help()] + [subparsers.choices[name].format_help()
                                         for name in _command_modules()
                                         if name in subparsers.choices]

    ours = helps()
    monkeypatch.setattr("hrspec.cli._Parser._get_formatter", argparse.ArgumentParser._get_formatter)
    assert ours == helps()
    assert len(ours) > 10
