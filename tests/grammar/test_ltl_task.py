"""``task WORLD (ltl): F`` and ``expect visits F at least N within M``: parsing, resolution and
their positioned errors.

Positions are counted by hand from the texts below, never read back from the parser.
"""

from __future__ import annotations

import pytest

from hrspec.errors import SpecError
from hrspec.grammar.hrs import VisitsStmt, parse_spec
from hrspec.logic import ast as A
from hrspec.world import load_spec
from tests.worlds import TOWER

#  1 spec t
#  2 world w {
#  3   floor f1 {
#  4     map """
#  5       ########
#  6       #a@1bb^#
#  7       ########
#  8     """
#  9     legend {
# 10       a = room alpha
# 11       b = room beta
# 12       1 = door d1
# 13       ^ = stair st in beta
# 14       @ = start in alpha
# 15     }
# 16   }
# 17   floor f2 {
# 18     map """
# 19       #####
# 20       #^cc#
# 21       #####
# 22     """
# 23     legend {
# 24       c = room cellar
# 25       ^ = stair st in cellar
# 26     }
# 27   }
# 28 }
# 29 assume G F open(d1)
HEAD = TOWER  # its line numbers are the ones counted above


def spec_error(tail: str) -> SpecError:
    with pytest.raises(SpecError) as info:
        load_spec(HEAD + tail, "t.hrs")
    return info.value


def first_line(exc: SpecError) -> str:
    return str(exc).splitlines()[0]


def test_an_ltl_top_task_is_resolved_as_ltl_and_a_bare_task_stays_ltlf():
    spec = load_spec(HEAD + "task w (ltl): G F at(f1) & G F at(f2)\ntask f1: F at(beta)\n",
                     "t.hrs")
    top, floor = spec.tasks
    assert (top.context, top.layer, top.logic) == ("w", 2, "ltl")
    assert top.formula == A.and_(A.always(A.eventually(A.atom("at_f1"))),
                                 A.always(A.eventually(A.atom("at_f2"))))
    assert (floor.logic, spec.task_logic("f1"), spec.task_logic("f2")) == ("ltlf", "ltlf", "ltlf")
    assert spec.infinite and spec.task_logic("w") == "ltl"
    bare = load_spec(HEAD + "task w: G F at(f2)\n", "t.hrs")
    assert not bare.infinite and bare.tasks[0].logic == "ltlf"


def test_ltl_reads_x_as_plain_next_but_an_ltl_task_refuses_it():
    parsed = parse_spec(HEAD + "task w (ltl): G F at(f1) & X at(f2)\n", "t.hrs")
    assert parsed.tasks[0].logic == "ltl"  # no bare-X error: X is plain next in LTL
    exc = spec_error("task w (ltl): G F at(f1) & X at(f2)\n")
    assert first_line(exc) == ("t.hrs:30:1: task `G F at(f1) & X at(f2)` is not supported: an "
                               "`(ltl)` top task may not use X")


@pytest.mark.parametrize("context, what", [("f1", "a floor (layer 1)"),
                                           ("alpha", "a room (layer 0)")])
def test_ltl_below_the_top_is_an_error_at_the_task_line(context, what):
    qualified = "f1.alpha" if context == "alpha" else context
    exc = spec_error(f"task f2: true\ntask {context} (ltl): G F at(f1)\n")
    assert first_line(exc) == (f"t.hrs:31:1: `(ltl)` marks the top task only: {qualified} is "
                               f"{what}, whose local plays are finite")


def test_a_formula_without_a_dba_is_refused_naming_the_reason():
    exc = spec_error("task w (ltl): G F at(f1) & F G at(f2)\n")
    line = first_line(exc)
    assert line.startswith("t.hrs:30:1: task `G F at(f1) & F G at(f2)` is not supported: "
                           "F G at(f2) has no deterministic Büchi automaton: it is a "
                           "persistence property")
    assert "deterministic Büchi automaton" in str(exc).splitlines()[-1]  # the hint


def test_an_unknown_task_logic_is_an_error_at_the_word():
    exc = spec_error("task w (ltlf): G F at(f1)\n")
    assert first_line(exc) == "t.hrs:30:9: unknown task logic 'ltlf'; write `(ltl)` or nothing"


def test_visits_expectations_parse_with_their_numbers():
    spec = parse_spec(HEAD + "scenario s {\n  expect visits at(f2) & !open(d1) at least 3 "
                      "within 2000\n}\n", "t.hrs")
    [stmt] = spec.scenarios[0].statements
    assert isinstance(stmt, VisitsStmt)
    assert (stmt.text, stmt.count, stmt.within, stmt.line, stmt.column) == (
        "at(f2) & !open(d1)", 3, 2000, 31, 3)
    loaded = load_spec(HEAD + "scenario s {\n  expect visits at(f2) at least 3 within 2000\n}\n",
                       "t.hrs")
    [visits] = loaded.scenarios[0].visits
    assert (visits.formula, visits.count, visits.within) == (A.atom("at_f2"), 3, 2000)


@pytest.mark.parametrize("statement, message", [
    ("expect visits at(f2)", "t.hrs:31:17: malformed visits expectation"),
    ("expect visits at(f2) at least three within 9",
     "t.hrs:31:33: a count must be a number of at most 18 digits, not 'three'"),
    ("expect visits at(f2) at least 3 within soon",
     "t.hrs:31:42: a step number must be a number of at most 18 digits, not 'soon'"),
    ("expect visits F at(f2) at least 3 within 9",
     "t.hrs:31:3: `expect visits` counts the steps where a condition holds: `F at(f2)` has "
     "temporal operators"),
    ("expect visits at(f9) at least 3 within 9", "t.hrs:31:20: undefined place 'f9'"),
])
def test_bad_visits_forms_are_positioned_errors(statement, message):
    exc = spec_error(f"scenario s {{\n  {statement}\n}}\n")
    assert first_line(exc).startswith(message)


def test_expect_done_is_an_error_with_an_ltl_top_task():
    exc = spec_error("task w (ltl): G F at(f2)\nscenario s {\n  expect done within 9\n}\n")
    assert first_line(exc) == ("t.hrs:32:3: `expect done within` cannot hold: the top task is "
                               "an (ltl) task, so the play never ends DONE")
    load_spec(HEAD + "task w: F at(f2)\nscenario s {\n  expect done within 9\n}\n", "t.hrs")
