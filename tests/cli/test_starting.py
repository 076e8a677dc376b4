"""``hrspec.cli.starting``: a command's start-up runs with the cyclic collector paused, and
what it leaves alive is moved out of the collector's reach."""

from __future__ import annotations

import gc

import pytest

from hrspec.cli import starting


@pytest.fixture(autouse=True)
def _restore_collector():
    enabled = gc.isenabled()
    yield
    gc.unfreeze()
    if enabled:
        gc.enable()


def test_the_collector_is_paused_inside_and_running_after():
    gc.enable()
    with starting():
        inside = gc.isenabled()
    assert not inside and gc.isenabled()


def test_what_the_start_up_leaves_alive_is_frozen():
    gc.enable()
    gc.unfreeze()
    with starting():
        kept = [[i] for i in range(1000)]
    assert gc.get_freeze_count() >= len(kept)
    first = kept[0]
    assert gc.is_tracked(first) and not any(o is first for o in gc.get_objects())


def test_a_paused_collector_stays_paused_and_errors_pass_through():
    gc.disable()
    with pytest.raises(KeyError):
        with starting():
            raise KeyError("x")
    assert not gc.isenabled()
