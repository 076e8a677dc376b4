"""Static checks run with the tests: ruff and mypy with their settings in pyproject.toml, the
80-line bound on functions, and no private name used outside its module or package."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "hrspec"
MAX_FUNCTION_LINES = 80


def _sources() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def test_ruff_reports_nothing():
    result = subprocess.run(
        [sys.executable, "-m", "ruff", "check", "--no-cache", "hrspec", "tests", "benchmarks",
         "scripts"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr


def test_mypy_reports_nothing():
    result = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT,
                            capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stdout + result.stderr


def long_functions(paths: list[Path]) -> list[str]:
    """``file:line name (n lines)`` for every function longer than the bound."""
    found = []
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = (node.end_lineno or node.lineno) - node.lineno + 1
                if n > MAX_FUNCTION_LINES:
                    found.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({n} lines)")
    return found


def test_no_function_is_longer_than_80_lines():
    assert long_functions(_sources()) == []


def private_imports(paths: list[Path]) -> list[str]:
    """Imports of a ``_name`` from another module, or of a ``_module`` from another package."""
    found = []
    for path in paths:
        rel = path.relative_to(ROOT).with_suffix("")
        package = ".".join(rel.parts[:-1])
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules = [node.module]
                names = [a.name for a in node.names]
            elif isinstance(node, ast.Import):
                modules, names = [a.name for a in node.names], []
            else:
                continue
            for module in (m for m in modules if m.split(".")[0] == "hrspec"):
                parts = module.split(".")
                for i, part in enumerate(parts):
                    if _private(part) and ".".join(parts[:i]) != package:
                        found.append(f"{path.relative_to(ROOT)}:{node.lineno} {module}")
                found += [f"{path.relative_to(ROOT)}:{node.lineno} {module}.{n}"
                          for n in names if _private(n)]
    return found


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__")


def test_no_private_name_is_imported_across_modules():
    assert private_imports(_sources()) == []


@pytest.mark.parametrize("source, bad", [
    ("from hrspec.grammar._load import lalr\n", True),
    ("from hrspec.world.layering import _cells\n", True),
    ("import hrspec.cli._status\n", True),
    ("from hrspec.world._private import x\n", False),
    ("from hrspec.world.layering import contexts\n", False),
])
def test_the_private_import_check_can_fail(tmp_path, monkeypatch, source, bad):
    probe = tmp_path / "hrspec" / "world" / "probe.py"
    probe.parent.mkdir(parents=True)
    probe.write_text(source)
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert bool(private_imports([probe])) is bad


def test_the_length_check_can_fail(tmp_path, monkeypatch):
    probe = tmp_path / "hrspec" / "probe.py"
    probe.parent.mkdir(parents=True)
    probe.write_text("def f():\n" + "    x = 1\n" * 80 + "\n\ndef g():\n" + "    x = 1\n" * 79)
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    assert long_functions([probe]) == ["hrspec/probe.py:1 f (81 lines)"]
