"""Python's cyclic garbage collector paused around allocation-heavy work.

Each full pass of the collector walks every live object of the process; after the compiled
kernels are loaded (numba brings some 180,000 objects) a synthesis of a whole building spends
about a third of its time in those passes, while the work itself makes little cyclic garbage.
Reference counting still frees everything else at once; cycles made meanwhile are collected
at the next pass after the pause.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["collector_paused"]


@contextmanager
def collector_paused() -> Iterator[None]:
    """Disable the cyclic collector inside the block (re-enabled after it, also on an
    exception, if it was enabled before; nested pauses keep it off until the outermost
    ends)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
