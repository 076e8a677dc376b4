"""The PGSolver reader and writer: golden messages on bad input, ids and names kept, round trips."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from hrspec.errors import GameError
from hrspec.formats.pgsolver import parse_pgsolver, write_pgsolver
from tests.strategies import games


@pytest.mark.parametrize("text, message", [
    ("0 1 0 1;\n1 x 1 0;\n", "<t>:2: priority 'x' is not an integer"),
    ("0 1 0 1;\n1 2.5 1 0;\n", "<t>:2: priority '2.5' is not an integer"),
    ("0 1 0 0;\n\n0 2 1 0;\n", "<t>:3: duplicate vertex id 0 (first defined on line 1)"),
    ("0 1 0 1;\n1 1 1 7;\n", "<t>:2: vertex 1 has successor 7, which is not defined"),
    ("0 1 0 1;\n1 1 1 ;\n", "<t>:2: vertex 1 has no successors"),
    ("0 1 0 1;\n1 1 ;\n", "<t>:2: malformed line (expected 'id priority owner successors;'): '1 1 ;'"),
    ("0 1 0 1\n", "<t>:1: malformed line (missing ';'): '0 1 0 1'"),
    ("0 1 2 0;\n", "<t>:1: owner 2 must be 0 or 1"),
    ("0 -1 0 0;\n", "<t>:1: priority -1 is negative"),
    ("0 1 0 0,,0;\n", "<t>:1: vertex 0 has an empty successor in '0,,0'"),
    ("parity 0;\n0 1 0 0;\n1 1 0 0;\n", "<t>:3: vertex id 1 exceeds the header's maximum id 0"),
    ("0 1 0 0;\nparity 3;\n", "<t>:2: 'parity' header must come first and only once"),
    ("", "<t>: no vertices"),
    ("a 1 0 0;\n", "<t>:1: vertex id 'a' is not an integer"),
])
def test_pgsolver_bad_input_messages(text, message):
    with pytest.raises(GameError) as exc:
        parse_pgsolver(text, "<t>")
    assert str(exc.value) == message


def test_pgsolver_parse_keeps_ids_names_and_dedups():
    g = parse_pgsolver("parity 10;\n10 4 1 3,3 \"x y\";\nstart 3;\n3 1 0 10,3;\n", "<t>")
    assert g.ids == (3, 10)
    assert g.arena.names == ("3", "x y")
    assert list(g.priorities) == [1, 4]
    assert list(g.arena.successors(1)) == [0]
    assert sorted(g.arena.successors(0)) == [0, 1]


@settings(max_examples=40, deadline=None)
@given(g=games(max_vertices=40))
def test_pgsolver_round_trip(g):
    arena, prios = g
    back = parse_pgsolver(write_pgsolver(arena, prios))
    assert back.arena.owner == arena.owner
    assert list(back.priorities) == prios
    for v in range(arena.num_vertices):
        assert list(back.arena.successors(v)) == list(arena.successors(v))
