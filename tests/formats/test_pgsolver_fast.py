"""The whole-text PGSolver reader gives what the line-by-line reference reader gives: the same
game on well-formed files, and (by handing over) the same error on every other text."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.strategies import games
from hrspec.errors import GameError
from hrspec.formats.pgsolver import parse_pgsolver, parse_pgsolver_reference, write_pgsolver
from hrspec.formats.pgsolver_fast import parse_well_formed

FAST = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _fields(game):
    a = game.arena
    return (a.owner, a.succ_offsets, a.succ_targets, a.pred_offsets, a.pred_sources, a.names,
            a.labels, dict(a._index), game.priorities, game.ids)


def _outcome(parse, text):
    try:
        return _fields(parse(text, "f.pg"))
    except GameError as exc:
        return ("error", str(exc))


@st.composite
def pg_texts(draw):
    """Well-formed PGSolver text in the layouts the format allows."""
    arena, prios = draw(games(max_vertices=12, max_degree=4, max_priority=9))
    n = arena.num_vertices
    gap = draw(st.integers(1, 3))
    ids = [draw(st.integers(0, 2)) + gap * v for v in range(n)] if draw(st.booleans()) else list(range(n))
    ids = sorted(set(ids)) if len(set(ids)) == n else list(range(n))
    lines = write_pgsolver(arena, prios, ids, names=False).splitlines()
    header, rows = lines[0], lines[1:]
    if draw(st.booleans()):
        rows = draw(st.permutations(rows))
    out = []
    for _i, row in enumerate(rows):
        if draw(st.booleans()):
            row = row.replace(" ", draw(st.sampled_from([" ", "  ", "\t", " \t"])))
        if draw(st.integers(0, 3)) == 0:
            label = draw(st.sampled_from(["a", "x y", "", "v;1", str(ids[0]), "\u00e9"]))
            row = row[:-1] + f' "{label}"' + draw(st.sampled_from(["", " "])) + ";"
        row = draw(st.sampled_from(["", " ", "\t"])) + row + draw(st.sampled_from(["", " "]))
        out.append(row)
        if draw(st.integers(0, 5)) == 0:
            out.append(draw(st.sampled_from(["", "  ", "\t"])))
    pre = []
    if draw(st.booleans()):
        pre.append(header)
    if draw(st.booleans()):
        pre.append(f"start {draw(st.sampled_from(ids))};")
    end = draw(st.sampled_from(["\n", "", "\n\n"]))
    return "\n".join(pre + out) + end


@pytest.mark.slow
@FAST
@given(text=pg_texts())
def test_fast_reader_equals_reference_on_well_formed_text(text):
    ref = parse_pgsolver_reference(text, "f.pg")
    assert _fields(parse_pgsolver(text, "f.pg")) == _fields(ref)
    if text.isascii():  # the fast reader reads every such text itself
        assert parse_well_formed(text) is not None


_NOISE = st.sampled_from(list("0123456789 ,;\n\t\"-+xp\r") + ["parity ", "start ", "\u2028", "99999999999"])


@st.composite
def damaged_texts(draw):
    text = draw(pg_texts())
    for _ in range(draw(st.integers(1, 3))):
        i = draw(st.integers(0, len(text)))
        how = draw(st.integers(0, 2))
        if how == 0:
            text = text[:i] + draw(_NOISE) + text[i:]
        elif how == 1:
            text = text[:i] + text[i + 1:]
        else:
            text = text[:i] + draw(_NOISE) + text[i + 1:]
    return text


@pytest.mark.slow
@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=damaged_texts())
def test_fast_reader_equals_reference_on_damaged_text(text):
    assert _outcome(parse_pgsolver, text) == _outcome(parse_pgsolver_reference, text)


def test_fast_reader_reads_a_large_file_itself():
    n = 3000
    text = f"parity {n - 1};\n" + "".join(
        f"{v} {v % 7} {v % 2} {(v + 1) % n},{(v * 7 + 3) % n};\n" for v in range(n))
    fast = parse_well_formed(text)
    assert fast is not None
    assert _fields(fast) == _fields(parse_pgsolver_reference(text))
    assert list(fast.arena.successors(5)) == [6, 38]
