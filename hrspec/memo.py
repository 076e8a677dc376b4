"""A bounded memo for answers about objects that are keyed by the objects' ids."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Hashable, Sequence
from typing import Any

__all__ = ["IdentityMemo", "MISSING"]

#: What :meth:`IdentityMemo.get` returns when it holds no answer.
MISSING: Any = object()


class IdentityMemo:
    """The last ``size`` answers, least recently used dropped first.

    A key may contain ``id(obj)`` of objects (arenas, automata, specs) beside plain values.
    Each entry holds those objects (its ``owners``), so that no other object takes their ids
    while the entry lives, and an entry is found only for the very same owners (``is``).
    """

    __slots__ = ("_entries", "size")

    def __init__(self, size: int) -> None:
        self._entries: OrderedDict[Hashable, tuple[tuple, Any]] = OrderedDict()
        self.size = size

    def get(self, key: Hashable, owners: Sequence[object]) -> Any:
        """The answer stored for ``key`` and these ``owners``, else :data:`MISSING`."""
        hit = self._entries.get(key)
        if hit is None or len(hit[0]) != len(owners) or any(
                a is not b for a, b in zip(hit[0], owners)):
            return MISSING
        self._entries.move_to_end(key)
        return hit[1]

    def put(self, key: Hashable, owners: Sequence[object], answer: Any) -> None:
        """Store ``answer`` for ``key`` and ``owners`` (held by the entry)."""
        self._entries[key] = (tuple(owners), answer)
        self._entries.move_to_end(key)
        if len(self._entries) > self.size:
            self._entries.popitem(last=False)

    def clear(self) -> None:
        """Forget every answer."""
        self._entries.clear()

    def __len__(self) -> int:
        return len(self._entries)
