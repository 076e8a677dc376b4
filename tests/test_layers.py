"""The package layer order: no import against it, and docs/design.md draws the real graph."""

from __future__ import annotations

import importlib.util
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def _script():
    spec = importlib.util.spec_from_file_location("import_graph", ROOT / "scripts" / "import_graph.py")
    assert spec and spec.loader
    module = importlib.util.module_from_spec(spec)
    sys.modules["import_graph"] = module
    spec.loader.exec_module(module)
    return module


GRAPH = _script()


def test_no_import_goes_against_the_layer_order():
    assert GRAPH.violations() == []


def test_every_package_has_a_place_in_the_order():
    units = {GRAPH.unit_of(p) for p in GRAPH.source_files()}
    assert units <= set(GRAPH.ORDER)
    assert len(GRAPH.ORDER) == len(set(GRAPH.ORDER))


def test_design_page_shows_the_current_graph():
    text = (ROOT / "docs" / "design.md").read_text(encoding="utf-8")
    assert GRAPH.render() in text, "run python scripts/import_graph.py"


@pytest.mark.parametrize("source, bad", [
    ("from hrspec.world import World\n", True),
    ("def f():\n    import hrspec.controller.run\n", True),
    ("from ..world.model import Cell\n", True),
    ("from . import arenas\n", False),
    ("from hrspec.solver import zero_sum\n", False),
    ("from hrspec import errors\n", False),
])
def test_the_check_sees_every_kind_of_import(tmp_path, monkeypatch, source, bad):
    pkg = tmp_path / "hrspec"
    for unit in ("hierarchy", "world", "controller", "solver"):
        (pkg / unit).mkdir(parents=True)
        (pkg / unit / "__init__.py").write_text("")
    (pkg / "errors.py").write_text("")
    (pkg / "hierarchy" / "probe.py").write_text(textwrap.dedent(source))
    monkeypatch.setattr(GRAPH, "ROOT", tmp_path)
    monkeypatch.setattr(GRAPH, "PACKAGE", pkg)
    found = GRAPH.violations()
    assert bool(found) is bad, found
    if bad:
        assert found[0].startswith("hrspec/hierarchy/probe.py:")
