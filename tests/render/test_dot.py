"""hrspec.render: one quoting rule for every DOT writer, to_dot/to_svg by type, the size rule."""

from __future__ import annotations

import re
import shutil

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hrspec.games.arena import Arena
from hrspec.grammar.formula import parse_formula
from hrspec.render import to_dot, to_svg
from hrspec.render.dot import (arena_dot, automaton_dot, dot_quote, game_summary_dot,
                               local_game_dot, strategy_dot)
from hrspec.render.graphviz import DOT_MAX_EDGES, DOT_MAX_VERTICES, fits
from hrspec.translators.ltlf2dfa import ltlf_to_dfa


def unquote(text: str) -> str:
    """A DOT double-quoted string read back: ``\\"`` is a quote, ``\\\\`` a backslash and
    ``\\n`` a line break (how Graphviz reads a label)."""
    assert text[0] == text[-1] == '"'
    out, i = [], 1
    while i < len(text) - 1:
        ch = text[i]
        assert ch != '"', "unescaped quote inside the string"
        if ch == "\\":
            nxt = text[i + 1]
            out.append({"n": "\n"}.get(nxt, nxt))
            i += 2
        else:
            out.append(ch)
            i += 1
    return "".join(out)


@given(st.text(alphabet=st.sampled_from('ab "\\\n{}é'), max_size=30))
def test_dot_quote_reads_back(text):
    quoted = dot_quote(text)
    assert "\n" not in quoted
    assert unquote(quoted) == text


QUOTED = re.compile(r'"(?:[^"\\]|\\.)*"')
NASTY = 'a "quoted" \\ name\nnext'


def _arena() -> Arena:
    return Arena.from_edges([(NASTY, 0, ["p"]), ("e", 1, [])],
                            [(NASTY, "e"), ("e", NASTY), ("e", "e")])


def _game_data() -> dict:
    vertices = [{"id": 0, "owner": "env", "env": [], "sys": NASTY, "initial": True, "exit": False},
                {"id": 1, "owner": "sys", "env": ["d"], "sys": NASTY, "initial": False,
                 "exit": False},
                {"id": 2, "owner": "env", "env": ["d"], "sys": "x", "initial": False, "exit": True}]
    return {"layer": 0, "context": NASTY, "num_vertices": 3, "truncated": False,
            "vertices": vertices, "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 2}]}


class _Solved:
    winner = (0, 1)
    owner = (0, 1)
    choice = (1, -1)


def _writers() -> list[str]:
    dfa = ltlf_to_dfa(parse_formula("F a", logic="ltlf"))
    return [automaton_dot(dfa, label=NASTY), arena_dot(_arena()),
            strategy_dot(_arena(), _Solved(), [2, 1], title=NASTY),
            local_game_dot(_game_data(), 10), game_summary_dot(_game_data())[0]]


def test_every_writer_quotes_by_the_one_rule():
    for text in _writers():
        assert text.startswith("digraph ") and text.endswith("}\n")
        strings = [unquote(q) for q in QUOTED.findall(text)]
        assert any(NASTY in s for s in strings), text
        outside = QUOTED.sub("", text)
        assert '"' not in outside and "\\" not in outside


def test_to_dot_picks_the_writer_by_type():
    dfa = ltlf_to_dfa(parse_formula("a U b", logic="ltlf"))
    assert to_dot(dfa) == automaton_dot(dfa)
    assert to_dot(dfa, label="x") == automaton_dot(dfa, label="x")
    assert to_dot(_arena()) == arena_dot(_arena())
    with pytest.raises(TypeError, match="int"):
        to_dot(3)
    with pytest.raises(TypeError):
        to_svg("not a graph")


def test_size_rule():
    assert fits(DOT_MAX_VERTICES, DOT_MAX_EDGES)
    assert not fits(DOT_MAX_VERTICES + 1, 0) and not fits(0, DOT_MAX_EDGES + 1)
    n = DOT_MAX_VERTICES + 1
    big = Arena.from_edges([(f"v{i}", i % 2, []) for i in range(n)],
                           [(f"v{i}", f"v{(i + 1) % n}") for i in range(n)])
    assert to_svg(big) is None  # beyond the rule, even with Graphviz installed


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot is not installed")
def test_labels_survive_graphviz():
    svg = to_svg(_arena())
    assert svg is not None and "&quot;quoted&quot;" in svg
