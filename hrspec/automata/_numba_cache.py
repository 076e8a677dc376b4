"""Compiled kernels loaded from numba's cache without numba's compiler set-up.

A process that calls a cached numba function for the first time sets up numba's whole
compiler target first (it imports and registers every implementation numba has: 0.1-0.3 s
of CPU, a quarter of loading hrspec's diagram kernels), although loading machine code from
the cache needs only numba's runtime and the C symbols that machine code calls.
:func:`cache_loads_only` loads the given dispatchers' cached machine code with that much set
up: the runtime (``rtsys.initialize``) and the symbols that numba otherwise registers while
setting up (those of its helper library and math functions are registered when numba is
imported, the hash secret's when ``numba.cpython.hashing`` is).  It relies on numba's
internals, so it is used only with the numba versions it was checked with; a function that
is not in the cache is compiled as usual, with the whole set-up.
"""

from __future__ import annotations

import contextlib
import functools
from collections.abc import Iterator, Sequence
from typing import Any

__all__ = ["cache_loads_only", "CHECKED_NUMBA"]

#: numba versions whose cache loading :func:`cache_loads_only` was checked with.
CHECKED_NUMBA = ("0.68.",)


@contextlib.contextmanager
def cache_loads_only(dispatchers: Sequence[Any]) -> Iterator[bool]:
    """Inside the block, the first call of each of ``dispatchers`` (numba dispatchers with
    ``cache=True``) loads its machine code from numba's cache without numba's compiler
    set-up; yields whether it does (False: another numba version, or its internals differ;
    the calls then load as numba does)."""
    patched: list[Any] = []
    try:
        import numba

        if numba.__version__.startswith(CHECKED_NUMBA):
            import numba.cpython.hashing  # noqa: F401  (registers the hash secret's symbols)
            from numba.core.runtime import rtsys

            for d in dispatchers:
                cache = d._cache
                load = functools.partial(_load, cache)
                if not all(hasattr(cache, n) for n in ("_load_overload",
                                                       "_guard_against_spurious_io_errors")):
                    raise AttributeError("numba's cache is not as checked")
                rtsys.initialize(d.targetctx)
                cache.load_overload = load
                patched.append(cache)
    except Exception:  # noqa: BLE001 - numba's internals are not as checked: numba's loading
        _restore(patched)
        patched = []
    try:
        yield bool(patched)
    finally:
        _restore(patched)


def _load(cache: Any, sig: Any, target_context: Any) -> Any:
    """numba's ``Cache.load_overload`` without its ``target_context.refresh()``; numba's own
    (with the set-up) when loading that way fails."""
    try:
        with cache._guard_against_spurious_io_errors():
            return cache._load_overload(sig, target_context)
    except Exception:  # noqa: BLE001 - whatever went wrong, numba's loading decides
        return type(cache).load_overload(cache, sig, target_context)


def _restore(caches: list[Any]) -> None:
    """numba's own ``load_overload`` back on each of ``caches``."""
    for cache in caches:
        with contextlib.suppress(AttributeError):
            del cache.load_overload
