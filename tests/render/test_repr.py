"""Notebook display: text fallbacks, and SVG through Graphviz (:func:`hrspec.render.to_svg`,
None without ``dot``)."""

from __future__ import annotations

import shutil

import pytest

from hrspec.games.arena import Arena
from hrspec.grammar.formula import parse_formula
from hrspec.render import to_svg
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa


class Printer:
    """The part of IPython's pretty printer that ``_repr_pretty_`` uses."""

    def __init__(self) -> None:
        self.out = ""

    def text(self, s: str) -> None:
        self.out += s


def pretty(obj) -> str:
    p = Printer()
    obj._repr_pretty_(p, False)
    return p.out


def no_dot(monkeypatch) -> None:
    real = shutil.which
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: None if name == "dot" else real(name, *a, **k))


@pytest.fixture
def dfa():
    return ltlf_to_dfa(parse_formula("F a", logic="ltlf"))


@pytest.fixture
def arena():
    return Arena.from_edges([("s0", 0, ["start"]), ("e", 1, []), ("g", 0, ["goal"])],
                            [("s0", "e"), ("e", "s0"), ("e", "g"), ("g", "g")])


def test_dfa_text_lists_states_and_edges(dfa):
    text = pretty(dfa)
    assert text.splitlines()[0] == "DFA 'F a': 2 states, 3 edges, initial 0, accepting 1"
    assert "  atoms: a" in text
    assert "-> 0 --[!a]--> 0" in text and "--[a]--> 1" in text and "1 --[true]--> 1" in text


def test_dba_text(monkeypatch):
    dba = ltl_to_dba(parse_formula("G F a", logic="ltl"))
    text = pretty(dba)
    assert text.startswith("DBA 'G F a': 2 states")
    no_dot(monkeypatch)
    assert to_svg(dba) is None


def test_dfa_svg_none_without_dot(dfa, monkeypatch):
    no_dot(monkeypatch)
    assert to_svg(dfa) is None


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz not installed")
def test_dfa_svg_with_dot(dfa):
    svg = to_svg(dfa)
    assert svg is not None and "<svg" in svg


def test_arena_text_and_svg(arena, monkeypatch):
    text = pretty(arena)
    assert text.splitlines()[0] == "Arena: 3 vertices (2 system, 1 environment), 4 edges"
    assert "  s0 [sys] {start} -> e" in text
    assert "  e [env] {} -> s0, g" in text
    no_dot(monkeypatch)
    assert to_svg(arena) is None


def test_arena_text_is_truncated():
    names = [(f"v{i}", i % 2, []) for i in range(50)]
    edges = [(f"v{i}", f"v{(i + 1) % 50}") for i in range(50)]
    text = Arena.from_edges(names, edges)._repr_text()
    assert text.endswith("  ... 10 more vertices")


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz not installed")
def test_arena_svg_with_dot(arena):
    assert "<svg" in to_svg(arena)


def test_run_result_text_and_svg(monkeypatch):
    from hrspec.controller.run import run_mission
    from hrspec.world import load_reference_spec

    result = run_mission(load_reference_spec(), env="random", seed=1)
    lines = pretty(result).splitlines()
    assert lines[0].startswith("robot_building: 42 steps")
    assert lines[1:] == ["verdict: DONE", "monitors: ok"]
    no_dot(monkeypatch)  # the play's picture is drawn by hrspec itself
    svg = to_svg(result)
    assert svg.startswith("<svg") and "verdict: DONE" in svg
