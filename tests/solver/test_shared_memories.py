"""Strategies share the memory objects of the first product vertices
(``hrspec.solver.assume_admissible._memory``): each equals the memory made directly, is the
same object when asked again, and bad copy bits are refused as :class:`Memory` refuses
them."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.errors import GameError
from hrspec.solver.assume_admissible import _SHARED_KEYS, Memory, _memory


@settings(max_examples=200, deadline=None)
@given(st.integers(-3, _SHARED_KEYS), st.integers(0, 1))
def test_shared_memory_equals_a_new_one(vertex, copy):
    mem = _memory(vertex, copy)
    assert type(mem) is Memory
    assert (mem.vertex, mem.copy) == (vertex, copy)
    assert mem == Memory(vertex, copy) and hash(mem) == hash(Memory(vertex, copy))
    again = _memory(vertex, copy)
    assert again == mem
    assert (again is mem) == (0 <= 2 * vertex + copy < _SHARED_KEYS)


@given(st.integers(0, 100), st.one_of(st.sampled_from([-1, 2, 3]),
                                      st.integers().filter(lambda c: c not in (0, 1))))
def test_bad_copy_bit_is_refused(vertex, copy):
    with pytest.raises(GameError, match="copy bit"):
        _memory(vertex, copy)
