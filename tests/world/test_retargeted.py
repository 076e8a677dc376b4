"""A congruent context's base strategy (``hrspec.world.problem._retargeted``) is what
``dataclasses.replace`` makes: every field kept but the target and the empty memos."""

from __future__ import annotations

import dataclasses

from hypothesis import given
from hypothesis import strategies as st

from hrspec.world.problem import WorldStrategy, _retargeted

FIELDS = [f.name for f in dataclasses.fields(WorldStrategy)]


@given(st.lists(st.integers(), min_size=len(FIELDS), max_size=len(FIELDS)),
       st.one_of(st.none(), st.text(max_size=3)))
def test_retargeted_is_replace(values, target):
    base = WorldStrategy(**dict(zip(FIELDS, values)))
    expect = dataclasses.replace(base, target=target, _memory=None, _seen=(), _read=())
    got = _retargeted(base, target)
    assert [getattr(got, f) for f in FIELDS] == [getattr(expect, f) for f in FIELDS]
    assert got == expect
