"""Kernels loaded from numba's cache without numba's compiler set-up
(:mod:`hrspec.automata._numba_cache`): the same results as the Python paths, and numba's
own loading whenever the fast path does not apply."""

from __future__ import annotations

import contextlib
import subprocess
import sys
import types

import pytest

from hrspec.automata import _numba_cache as C
from hrspec.automata import diagram as D


def test_another_numba_version_loads_as_numba_does(monkeypatch):
    monkeypatch.setattr(C, "CHECKED_NUMBA", ("0.0.",))
    calls = types.SimpleNamespace(_cache=types.SimpleNamespace())
    with C.cache_loads_only([calls]) as fast:
        assert not fast
    assert vars(calls._cache) == {}


def test_unexpected_internals_load_as_numba_does():
    import numba

    if not numba.__version__.startswith(C.CHECKED_NUMBA):
        pytest.skip("another numba version")
    odd = types.SimpleNamespace(_cache=types.SimpleNamespace())  # no numba internals
    with C.cache_loads_only([odd]) as fast:
        assert not fast
    assert vars(odd._cache) == {}


class _Context:
    refreshed = False

    def refresh(self):
        self.refreshed = True


class _Cache:
    """numba's ``Cache`` as far as the fast loading uses it; loading fails before the
    target context's set-up."""

    def _guard_against_spurious_io_errors(self):
        return contextlib.nullcontext()

    def _load_overload(self, sig, target_context):
        if not target_context.refreshed:
            raise RuntimeError("a symbol the machine code needs is not registered")
        return ("code for", sig)

    def load_overload(self, sig, target_context):  # numba's own: the set-up first
        target_context.refresh()
        with self._guard_against_spurious_io_errors():
            return self._load_overload(sig, target_context)


def test_loading_that_fails_without_the_set_up_is_numbas_own_loading():
    ctx = _Context()
    assert C._load(_Cache(), "sig", ctx) == ("code for", "sig")
    assert ctx.refreshed


def test_loading_without_the_set_up_skips_it():
    class Loads(_Cache):
        def _load_overload(self, sig, target_context):
            return ("code for", sig)

    ctx = _Context()
    assert C._load(Loads(), "sig", ctx) == ("code for", "sig")
    assert not ctx.refreshed


def test_cached_kernels_load_without_the_compiler_and_give_the_python_results():
    if not D._cache_ready():
        pytest.skip("the kernels are not in numba's cache")
    code = """
import random, sys
from hrspec.automata import diagram as D
from tests.automata.test_diagram_jit import random_diagram
d = random_diagram(random.Random(7), ("a", "b", "c", "d", "e"), 60)
e = random_diagram(random.Random(8), ("a", "c", "e", "f"), 40)
D._JIT_STATE[:] = [None]
py = [D.minimize_diagram(d, 0, lambda q: q % 3 == 0),
      D.product_pruned(d, frozenset({1, 2}), e, frozenset({0}), "and")]
import numba
D.JIT_MIN_NODES = 0
D._JIT_STATE.clear()
mod = D.load_kernels()
jit = [D.minimize_diagram(d, 0, lambda q: q % 3 == 0),
       D.product_pruned(d, frozenset({1, 2}), e, frozenset({0}), "and")]
hits = [sum(k.stats.cache_hits.values()) for k in (mod._product, mod._minimize)]
print(py == jit, "numba.np.arraymath" in sys.modules, hits)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split(maxsplit=2)
    same, set_up, hits = out
    assert same == "True"
    assert hits.strip() == "[1, 1]"  # from the cache, not compiled
    import numba

    if numba.__version__.startswith(C.CHECKED_NUMBA):
        assert set_up == "False"  # numba's compiler never set up
