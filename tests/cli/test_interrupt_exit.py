"""``python -m hrspec`` ends an interrupted command with its documented status."""

from __future__ import annotations

import subprocess
import sys
import textwrap

PROBE = textwrap.dedent("""
    import ctypes, runpy, sys
    import hrspec.cli

    run_string = ctypes.pythonapi.PyRun_String
    run_string.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.py_object, ctypes.py_object]
    run_string.restype = ctypes.py_object

    def interrupted_inside_c_code(argv=None):
        # as a SIGINT arriving while dd.cudd runs a code string: the interrupt is handled
        try:
            run_string(b"raise KeyboardInterrupt", 257, {}, {})
        except KeyboardInterrupt:
            sys.stderr.write("hrspec compile: interrupted\\n")
            return 130

    hrspec.cli.main = interrupted_inside_c_code
    runpy.run_module("hrspec", run_name="__main__")
""")


def test_handled_interrupt_in_c_code_still_exits_130(tmp_path):
    (tmp_path / "probe.py").write_text(PROBE)
    proc = subprocess.run([sys.executable, "-m", "probe"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr == "hrspec compile: interrupted\n"


# A SIGINT while the console script still imports the command's modules: the import of
# hrspec.cli raises KeyboardInterrupt, as the default SIGINT handler would make it.
CONSOLE_PROBE = textwrap.dedent("""
    import sys

    class Interrupting:
        def find_spec(self, name, path=None, target=None):
            if name == "hrspec.cli":
                raise KeyboardInterrupt

    sys.meta_path.insert(0, Interrupting())
    from hrspec._console import main
    sys.exit(main())
""")


def test_interrupt_while_the_console_script_imports_is_clean(tmp_path):
    (tmp_path / "probe.py").write_text(CONSOLE_PROBE)
    proc = subprocess.run([sys.executable, "probe.py"], cwd=tmp_path, capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 130, proc.stderr
    assert proc.stderr == "hrspec: interrupted\n"


def test_the_console_script_enters_through_the_guarded_entry():
    import tomllib
    from pathlib import Path

    pyproject = Path(__file__).resolve().parents[2] / "pyproject.toml"
    scripts = tomllib.loads(pyproject.read_text())["project"]["scripts"]
    assert scripts == {"hrspec": "hrspec._console:main"}


def _fails_with(monkeypatch, exc: BaseException) -> None:
    import hrspec.cli.ltlf2dfa as command

    def run(args):
        raise exc

    monkeypatch.setattr(command, "run", run)


def test_interrupt_wrapped_by_an_import_is_an_interruption(monkeypatch, capsys):
    from hrspec.cli import main

    wrapped = RuntimeError("Error calling __set_name__ on 'Field' instance")
    wrapped.__cause__ = KeyboardInterrupt()
    _fails_with(monkeypatch, wrapped)
    assert main(["ltlf2dfa", "-f", "a"]) == 130
    assert capsys.readouterr().err == "hrspec ltlf2dfa: interrupted\n"


def test_other_runtime_errors_are_not_swallowed(monkeypatch):
    import pytest

    from hrspec.cli import main

    _fails_with(monkeypatch, RuntimeError("a bug"))
    with pytest.raises(RuntimeError, match="a bug"):
        main(["ltlf2dfa", "-f", "a"])
