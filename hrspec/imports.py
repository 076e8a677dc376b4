"""Importing a third-party package with one of its optional dependencies out of sight."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["module_hidden"]


@contextmanager
def module_hidden(name: str) -> Iterator[None]:
    """Inside the block an import of the top-level module ``name`` fails as if it were not
    installed, unless it is imported already; afterwards it imports as usual.

    For packages that import an optional dependency at their own import only to offer what
    hrspec does not use (dd's graph exports import networkx; numba looks for a BLAS through
    scipy), when that import costs more than the rest.  The hiding is process-wide: another
    thread that imports ``name`` inside the block finds it missing too."""
    hide = name not in sys.modules
    if hide:
        sys.modules[name] = None  # type: ignore[assignment]
    try:
        yield
    finally:
        if hide and name in sys.modules and sys.modules[name] is None:
            del sys.modules[name]
