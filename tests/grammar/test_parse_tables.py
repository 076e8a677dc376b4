"""The parsers run from generated tables (:mod:`hrspec.grammar._lalr`: formulas in both
dialects, ``.hrs`` specs) parse exactly as lark's LALR parsers of the ``.lark`` grammars do: same trees (positions included), same errors
(kind, position, offending token, expected terminals); and the committed tables are those
``scripts/gen_parse_tables.py`` generates from the grammars."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from lark import Token as LarkToken
from lark import Tree as LarkTree
from lark.exceptions import UnexpectedCharacters as LarkCharacters
from lark.exceptions import UnexpectedToken as LarkUnexpectedToken

from hrspec.grammar import _lalr
from hrspec.grammar._load import lalr

ROOT = Path(__file__).resolve().parents[2]
GRAMMARS = ("formula", "formula_lydia", "hrs")
FORMULA_GRAMMARS = ("formula", "formula_lydia")

# Pieces of both dialects, near-misses and characters no terminal starts with; joined with
# or without blanks so that the lexers' longest-match and keyword boundaries are exercised.
PIECES = ["a", "b1", "x.y", "_z", "Door2", "F", "G", "X", "X[!]", "X [!]", "WX", "N", "U", "R",
          "V", "W", "M", "&", "&&", "|", "||", "!", "~", "->", "=>", "<->", "<=>", "<>", "[]",
          "^", "xor", "(", ")", ",", "true", "True", "TRUE", "false", "False", "1", "0", "tt",
          "ff", "last", "end", '"q"', '"a\\"b"', '""', "'s'", "''", '"', "'", "F1", "Fa",
          "Ub", "AND", "Xa", "X1", "WXa", "Nx", "lasty", "endx", "at(", "2a", "$", "[", "-",
          "<", "=", "é", "\n", "\t", "\r\n"]
# Pieces of .hrs specs: keywords, names, punctuation, maps, formula lines, comments.
HRS_PIECES = ["spec", "world", "floor", "map", "legend", "room", "door", "stair", "item", "start",
              "in", "assume", "forall d in doors:", "task", "(ltl)", "semantics", "whole",
              "next", "weak", "scenario", "env", "open", "close", "expect", "eventually",
              "always", "never", "done", "within", "visits", "at least 2 within 9", "during",
              "at", "s", "w1", "f1.hall", "a_b", "{", "}", "(", ")", ":", ";", "=", "..", "3",
              "12", '"""\n#.#\n"""', '"""', '"', "F at(hall)", "G !x -> F y", "// note",
              "/", "#", ".", "\n", "\t", "\x0b", "é"]
BUILDING = (ROOT / "hrspec" / "data" / "robot_building.hrs").read_text(encoding="utf-8")


def _gen():
    spec = importlib.util.spec_from_file_location("gen_parse_tables",
                                                  ROOT / "scripts" / "gen_parse_tables.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    return gen


def _lark_shape(node):
    if isinstance(node, LarkTree):
        return ("tree", str(node.data), node.meta.line, node.meta.column,
                tuple(_lark_shape(c) for c in node.children))
    assert isinstance(node, LarkToken)
    return ("token", node.type, node.value, node.start_pos, node.line, node.column)


def _our_shape(node):
    if isinstance(node, _lalr.Tree):
        return ("tree", node.data, node.line, node.column,
                tuple(_our_shape(c) for c in node.children))
    assert isinstance(node, _lalr.Token)
    return ("token", node.type, node.value, node.start_pos, node.line, node.column)


def _lark_result(name, text):
    try:
        return _lark_shape(lalr(name).parse(text, on_error=None))
    except LarkCharacters as exc:
        return ("characters", exc.pos_in_stream, exc.line, exc.column, sorted(exc.allowed))
    except LarkUnexpectedToken as exc:
        t = exc.token
        return ("token-error", (t.type, t.value, t.start_pos, t.line, t.column),
                sorted(exc.expected))


def _our_result(name, text):
    try:
        return _our_shape(_lalr.parser_for(name).parse(text))
    except _lalr.UnexpectedCharacters as exc:
        return ("characters", exc.pos_in_stream, exc.line, exc.column, sorted(exc.allowed))
    except _lalr.UnexpectedToken as exc:
        t = exc.token
        return ("token-error", (t.type, t.value, t.start_pos, t.line, t.column),
                sorted(exc.expected))


def _joined(pieces, size=12):
    return st.lists(st.tuples(st.sampled_from(pieces), st.sampled_from(["", " ", "  ", "\n"])),
                    max_size=size).map(lambda parts: "".join(p + s for p, s in parts))


texts = _joined(PIECES)


@pytest.mark.parametrize("name", FORMULA_GRAMMARS)
@settings(max_examples=400, deadline=None)
@given(text=texts)
def test_same_trees_and_errors_as_lark_on_generated_texts(name, text):
    assert _our_result(name, text) == _lark_result(name, text)


@settings(max_examples=300, deadline=None)
@given(text=_joined(HRS_PIECES, 30))
def test_same_spec_trees_and_errors_as_lark_on_generated_texts(text):
    assert _our_result("hrs", text) == _lark_result("hrs", text)


@settings(max_examples=150, deadline=None)
@given(data=st.data())
def test_same_spec_trees_and_errors_as_lark_on_the_building_cut_and_patched(data):
    """The bundled spec with a slice cut out and a piece put in its place."""
    start = data.draw(st.integers(0, len(BUILDING)))
    end = data.draw(st.integers(start, min(len(BUILDING), start + 40)))
    patch = data.draw(st.sampled_from(["", *HRS_PIECES]))
    text = BUILDING[:start] + patch + BUILDING[end:]
    assert _our_result("hrs", text) == _lark_result("hrs", text)


@pytest.mark.parametrize("name", GRAMMARS)
@settings(max_examples=200, deadline=None)
@given(text=st.text(alphabet="aFGXUW[]!&|-<>()\"', \n1", max_size=14))
def test_same_trees_and_errors_as_lark_on_random_characters(name, text):
    assert _our_result(name, text) == _lark_result(name, text)


@pytest.mark.parametrize("name, text, kind", [
    ("formula", "G (req -> F grant)", "tree"), ("formula", "a b", "token-error"),
    ("formula", "a )", "token-error"), ("formula", "(a", "token-error"),
    ("formula", "at(f1.hall, \"R 1\") U\n  X[!] b", "tree"), ("formula", "$", "characters"),
    ("formula_lydia", "a & b U c", "tree"), ("formula_lydia", "true & end", "tree"),
    ("formula_lydia", "A", "characters"),
    ("hrs", BUILDING, "tree"), ("hrs", "spec s world w {", "token-error"),
    ("hrs", "spec s\ntask w: F a }", "token-error"), ("hrs", "\t", "token-error"),
    ("hrs", "spec s\x0b", "characters"),  # a vertical tab: no terminal of hrs.lark reads it
])
def test_same_results_on_known_texts(name, text, kind):
    ours = _our_result(name, text)
    assert ours[0] == kind
    assert ours == _lark_result(name, text)


def test_the_comparison_can_fail():
    assert _our_result("formula", "a U b") != _lark_result("formula", "a R b")
    assert _our_result("formula", "a b") != _lark_result("formula", "a  b")


@pytest.mark.parametrize("name", GRAMMARS)
def test_committed_tables_are_generated_from_the_grammar(name):
    committed = _gen().target(name).read_text(encoding="utf-8")
    assert committed == _gen().render(name), \
        "stale parse tables: run python scripts/gen_parse_tables.py"


def test_the_staleness_check_can_fail(tmp_path, monkeypatch):
    gen = _gen()
    assert gen.main(["--check"]) == 0
    stale = tmp_path / "_tables_formula.py"
    stale.write_text(gen.render("formula").replace("START: int = 0", "START: int = 1"))
    monkeypatch.setattr(gen, "target", lambda name: stale if name == "formula"
                        else gen.ROOT / "hrspec" / "grammar" / f"_tables_{name}.py")
    assert gen.main(["--check"]) == 1
