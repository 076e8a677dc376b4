"""Fuzzing every text input: each gives a result or an HrspecError, never another exception.

Formulas (random token soup, random text, mutations of valid formulas), ``.hrs`` specs
(mutations of the bundled example), PGSolver files and JSON games (random documents and
mutations of valid ones).  The longer run is ``benchmarks/fuzz/run.py``.
"""

from __future__ import annotations

import json

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import HrspecError
from hrspec.formats.jsongame import decode_json, parse_game
from hrspec.formats.pgsolver import parse_pgsolver
from hrspec.grammar.formula import parse_formula
from hrspec.logic.printer import to_str
from hrspec.world import load_spec, reference_spec_text

FAST = settings(max_examples=120, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])
SPEC = reference_spec_text()

TOKENS = ["a", "b", "p1", "at(f1.hall)", '"q r"', "true", "false", "last", "tt", "ff", "!",
          "~", "&", "&&", "|", "||", "->", "=>", "<->", "<=>", "X", "X[!]", "WX", "N", "F", "G",
          "U", "R", "V", "W", "M", "(", ")", " ", ",", "[", "]", "\n", "\t", "#", "X[", "A", "1"]
VALID_FORMULAS = ["G (req -> F grant)", "F a & G !b", "(a U b) R X[!] c", "!(p1 <-> WX q)",
                  "G F at(f1.hall) & F holding(bottle)", "a W (b M c)", "last | N a"]


def mutations(seed: str) -> st.SearchStrategy[str]:
    """Texts made from ``seed`` by deleting, inserting, replacing and repeating slices."""
    def apply(ops):
        text = seed
        for kind, pos, length, insert in ops:
            pos %= len(text) + 1
            if kind == 0:
                text = text[:pos] + text[pos + length:]
            elif kind == 1:
                text = text[:pos] + insert + text[pos:]
            elif kind == 2:
                text = text[:pos] + insert + text[pos + length:]
            else:
                text = text[:pos] + text[pos:pos + length] * 3 + text[pos + length:]
        return text

    op = st.tuples(st.integers(0, 3), st.integers(0, 10 ** 6), st.integers(0, 40),
                   st.text(alphabet=st.characters(codec="utf-8"), max_size=8)
                   | st.sampled_from(TOKENS))
    return st.lists(op, min_size=1, max_size=6).map(apply)


def _formula_ok(text: str, logic: str) -> None:
    try:
        f = parse_formula(text, logic=logic, next_mode="strong" if logic == "ltlf" else None)
    except HrspecError:
        return
    # what parses prints and parses back to the same formula
    assert parse_formula(to_str(f), logic=logic, next_mode="strong" if logic == "ltlf" else None) is f


@FAST
@given(st.lists(st.sampled_from(TOKENS), max_size=30).map("".join),
       st.sampled_from(["ltl", "ltlf"]))
def test_formula_token_soup(text, logic):
    _formula_ok(text, logic)


@settings(max_examples=50, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.text(max_size=60), st.sampled_from(["ltl", "ltlf"]))
def test_formula_random_text(text, logic):
    _formula_ok(text, logic)


@FAST
@given(st.sampled_from(VALID_FORMULAS).flatmap(mutations), st.sampled_from(["ltl", "ltlf"]))
def test_formula_mutations(text, logic):
    _formula_ok(text, logic)


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(mutations(SPEC))
def test_spec_mutations(text):
    try:
        load_spec(text, "fuzz.hrs")
    except HrspecError:
        pass


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(SPEC.splitlines()), max_size=60).map("\n".join))
def test_spec_line_shuffles(text):
    try:
        load_spec(text, "fuzz.hrs")
    except HrspecError:
        pass


PG = 'parity 3;\nstart 0;\n0 2 0 1,2 "a";\n1 1 1 0;\n2 3 1 2,0;\n3 0 0 3;\n'
PG_TOKENS = ["parity", "start", "0", "1", "2", "3", "-1", "2147483648", "99999999999", ",", ";",
             " ", "\n", '"x"', "+4", "007"]


def _pg_ok(text: str) -> None:
    from hrspec.solver.parity import zielonka

    try:
        game = parse_pgsolver(text, "fuzz.pg")
    except HrspecError:
        return
    zielonka(game.arena, game.priorities)


@FAST
@given(mutations(PG))
def test_pgsolver_mutations(text):
    _pg_ok(text)


@FAST
@given(st.lists(st.sampled_from(PG_TOKENS), max_size=40).map("".join))
def test_pgsolver_token_soup(text):
    _pg_ok(text)


GAME = {"vertices": [{"id": "s0", "player": "sys", "labels": ["g"]},
                     {"id": "e", "player": "env", "labels": []}, {"id": "x", "player": "sys"}],
        "edges": [["s0", "e"], ["e", "s0"], ["e", "x"]], "initial": "s0", "task": "F g",
        "assumption": "G F g", "exits": ["x"]}
JSON_VALUES = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=5)
    | st.sampled_from(["s0", "e", "x", "sys", "env", "F g", "G F g", "g"]),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(
        st.sampled_from(["id", "player", "labels", "vertices", "edges", "initial", "task",
                         "objective", "assumption", "exits", "other"]), inner, max_size=4),
    max_leaves=20)


def _game_ok(data) -> None:
    try:
        parse_game(data, source="fuzz.json")
    except HrspecError:
        pass


@FAST
@given(JSON_VALUES)
def test_json_random_documents(data):
    _game_ok(data)


@FAST
@given(st.lists(st.tuples(st.sampled_from(["vertices", "edges", "initial", "task", "exits",
                                           "assumption", "objective"]), JSON_VALUES), max_size=3))
def test_json_field_replacements(changes):
    game = json.loads(json.dumps(GAME))
    for key, value in changes:
        game[key] = value
    _game_ok(game)


@FAST
@given(mutations(json.dumps(GAME)))
def test_json_text_mutations(text):
    try:
        data = decode_json(text, "fuzz.json")
    except HrspecError:
        return
    _game_ok(data)
