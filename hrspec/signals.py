"""Signals: SIGTERM as an exception, and blocks that hold SIGINT/SIGTERM back until they end.

Kept free of heavy imports: the BDD module imports dd under :func:`deferred_signals`.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from typing import Any

__all__ = ["Terminated", "deferred_signals", "handle_termination"]


class Terminated(BaseException):
    """Raised in the main thread when the process receives SIGTERM (see
    :func:`handle_termination`); like :class:`KeyboardInterrupt`, not an ``Exception``."""

    def __init__(self, signum: int = signal.SIGTERM) -> None:
        super().__init__(signum)
        self.signum = signum


_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def deferred_signals() -> Iterator[None]:
    """Hold SIGINT and SIGTERM back until the block ends, then act on the first one received
    (raise :class:`KeyboardInterrupt` / :class:`Terminated` as its handler would). Outside the
    main thread the block runs unprotected."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    received: list[int] = []
    old: dict[int, Any] = {}
    for s in _SIGNALS:
        old[s] = signal.signal(s, lambda signum, frame: received.append(signum))
    try:
        yield
    finally:
        for sig, h in old.items():
            signal.signal(sig, h)
        if received:
            handler = old[received[0]]
            if callable(handler):
                handler(received[0], None)
            elif received[0] == signal.SIGINT and handler == signal.default_int_handler:
                raise KeyboardInterrupt  # pragma: no cover - default_int_handler is callable
            elif received[0] == signal.SIGTERM and handler == signal.SIG_DFL:
                raise Terminated(received[0])


def _raise_terminated(signum, frame) -> None:
    raise Terminated(signum)


@contextlib.contextmanager
def handle_termination() -> Iterator[None]:
    """While the block runs, SIGTERM raises :class:`Terminated`, as SIGINT raises
    :class:`KeyboardInterrupt`, so ``finally`` clauses remove temporary files; the previous
    handler is restored afterwards. Outside the main thread nothing changes."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old_term = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old_term)
