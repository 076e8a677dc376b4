"""Admissibility data refuse values other than -1, 0 and 1 whatever sequence holds them
(an ``array('b')`` is checked as bytes)."""

from __future__ import annotations

from array import array

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hrspec.errors import GameError
from hrspec.solver.admissibility import Admissibility


@given(st.lists(st.sampled_from([-1, 0, 1]), max_size=12),
       st.one_of(st.none(), st.sampled_from([-2, 2, -128, 127]), st.integers(-128, 127)),
       st.integers(0, 12),
       st.sampled_from(["b", "h", "list"]))
def test_values_are_checked_one_by_one(values, other, at, kind):
    if other is not None:  # one value that may be bad, anywhere
        values = values[:at] + [other] + values[at:]
    held = list(values) if kind == "list" else array(kind, values)
    if all(v in (-1, 0, 1) for v in values):
        assert list(Admissibility(0, held, frozenset(), frozenset()).value) == values
    else:
        with pytest.raises(GameError, match="values must be"):
            Admissibility(0, held, frozenset(), frozenset())
