"""A guard whose sum of products is too large fails with a message instead of running on."""

import pytest

import hrspec.automata.guards as export
from hrspec.automata.bdd import var
from hrspec.errors import LimitExceededError


def _implications(n: int):
    g = var("r")
    for i in range(n):
        g = g & (~var(f"p{i}") | var(f"q{i}"))
    return g


def test_guard_cubes_stop_at_the_limit(monkeypatch):
    # r & (!p0 | q0) & … & (!p7 | q7) has an irredundant cover of 2^8 = 256 cubes
    assert len(export.guard_cubes(_implications(8), ())) == 256
    monkeypatch.setattr(export, "MAX_GUARD_CUBES", 100)
    with pytest.raises(LimitExceededError, match="MAX_GUARD_CUBES"):
        export.guard_cubes(_implications(8), ())
    assert len(export.guard_cubes(_implications(6), ())) == 64  # 64 ≤ 100: still written
