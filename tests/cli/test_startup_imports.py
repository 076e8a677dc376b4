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
