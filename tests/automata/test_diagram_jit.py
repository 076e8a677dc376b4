"""The compiled product walk and minimisation (:mod:`hrspec.automata.diagram_jit`) give
exactly what the pure-Python paths of :mod:`hrspec.automata.diagram` give (the reference,
itself checked against the trace semantics in ``test_diagram.py``): the same states, nodes,
numbering and accepting states, on random diagrams of random (also unsorted) level orders;
and every result is checked against a brute-force oracle on all letters."""

from __future__ import annotations

import itertools
import random

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata import diagram as D
from hrspec.errors import LimitExceededError

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ATOMS = ("a", "b", "c", "d")


def interpreted_kernels():
    """A fresh copy of :mod:`hrspec.automata.diagram_jit` whose kernels are plain Python
    (numba's ``DISABLE_JIT`` while the copy's decorators run): the kernels' own code, without
    the 20-50 s of CPU that compiling them takes in a fresh checkout."""
    import importlib.util

    import numba

    spec = importlib.util.find_spec("hrspec.automata.diagram_jit")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    saved = numba.config.DISABLE_JIT
    numba.config.DISABLE_JIT = True
    try:
        spec.loader.exec_module(mod)
    finally:
        numba.config.DISABLE_JIT = saved
    assert not hasattr(mod._mix, "py_func")  # plain functions, not dispatchers
    return mod


@pytest.fixture(scope="module",
                params=["interpreted", pytest.param("compiled", marks=pytest.mark.compiles)])
def jit(request):
    """The kernels these tests compare with the Python paths, as the process's loaded kernels:
    their code interpreted (every run) and compiled (``--runslow``).  Switched off after them,
    so that the modules that follow exercise the pure-Python paths, as in a process that
    never loads them."""
    if request.param == "compiled":
        mod = D.load_kernels()
        assert mod is not None and hasattr(mod._mix, "py_func")
    else:
        mod = interpreted_kernels()
        D._JIT_STATE[:] = [mod]
    with np.errstate(over="ignore"):  # the hashes wrap around in uint64, as machine code does
        yield mod
    D._JIT_STATE[:] = [None]


def random_diagram(rng: random.Random, atoms: tuple[str, ...], n: int) -> D.Diagram:
    """A random reduced, hash-consed diagram with ``n`` states over levels ``atoms``; some
    states are sinks (their root their own leaf), as the pruned product looks for."""
    table = D.NodeTable()
    targets = list(range(n))

    def build(level: int, stop: float) -> int:
        if level == len(atoms) or rng.random() < stop:
            return ~rng.choice(targets)
        return table.mk(level, build(level + 1, stop + 0.2), build(level + 1, stop + 0.2))

    roots = [~q if rng.random() < 0.2 else build(0, 0.0) for q in range(n)]
    return D.Diagram(atoms, tuple(table.nodes), tuple(roots))


def letters(atoms):
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def accepted(d: D.Diagram, initial: int, acc, word) -> bool:
    q = initial
    for letter in word:
        q = d.step(q, letter)
    return q in acc


def words(atoms, max_len):
    ls = letters(atoms)
    for k in range(max_len + 1):
        yield from itertools.product(ls, repeat=k)


def levels(draw_perm, atoms):
    return tuple(a for a in draw_perm if a in atoms)


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 9), st.permutations(ATOMS[:3]),
       st.booleans(), st.booleans())
def test_minimisation_is_the_reference_one(jit, seed, n, order, merge, canonical):
    rng = random.Random(seed)
    d = random_diagram(rng, tuple(order), n)
    acc = [rng.random() < 0.5 for _ in range(n)]
    initial = rng.randrange(n)
    want = D._minimize_py(d, initial, acc.__getitem__, merge, canonical)
    got = D._minimize_jit(jit, d, initial, acc.__getitem__, merge, canonical)
    assert got == want
    assert type(got[0]) is D.Diagram or not canonical
    m, macc = got
    accs = {q for q in range(n) if acc[q]}
    for w in words(order, 3):  # the oracle: same language
        assert accepted(m, 0, macc, w) == accepted(d, initial, accs, w)


@SETTINGS
@given(st.integers(0, 2 ** 32), st.integers(1, 7), st.integers(1, 7),
       st.permutations(ATOMS), st.sampled_from(("and", "or", "xor")), st.booleans())
def test_products_are_the_reference_ones(jit, seed, n, m, order, op, shared):
    rng = random.Random(seed)
    a_atoms = levels(order, ("a", "b", "c"))
    b_atoms = levels(order, ("b", "c", "d") if shared else ("d",))
    a = random_diagram(rng, a_atoms, n)
    b = random_diagram(rng, b_atoms, m)
    acc_a = frozenset(q for q in range(n) if rng.random() < 0.5)
    acc_b = frozenset(q for q in range(m) if rng.random() < 0.5)
    atoms, b2 = D._product_levels(a, b, order)
    want = D._product_pruned_py(a, acc_a, b2, acc_b, op, atoms, 10 ** 6)
    got = D._product_pruned_jit(jit, a, acc_a, b2, acc_b, op, atoms, 10 ** 6)
    assert got == want
    assert isinstance(got[0], D.Diagram) and got[0].num_nodes == len(want[0].nodes)
    d, acc = got
    f = {"and": bool.__and__, "or": bool.__or__, "xor": bool.__xor__}[op]
    final = {q for q, x in enumerate(acc) if x}
    for w in words(order, 2):  # the oracle: the product's language
        assert accepted(d, 0, final, w) == f(accepted(a, 0, acc_a, w), accepted(b, 0, acc_b, w))
    # a result made from arrays feeds the next kernel as it is
    again = D._minimize_jit(jit, d, 0, acc.__getitem__, True, False)
    assert again == D._minimize_py(want[0], 0, acc.__getitem__, True, False)


def test_the_state_limit_holds_in_the_kernel(jit):
    rng = random.Random(7)
    a = random_diagram(rng, ("a", "b"), 6)
    b = random_diagram(rng, ("c",), 6)
    full = D._product_pruned_py(a, frozenset(), b, frozenset(), "xor", ("a", "b", "c"), 10 ** 6)
    k = full[0].num_states - 1
    for fn in (D._product_pruned_py, lambda *x: D._product_pruned_jit(jit, *x)):
        with pytest.raises(LimitExceededError):
            fn(a, frozenset(), b, frozenset(), "xor", ("a", "b", "c"), k)


def test_large_steps_use_the_kernels_once_loaded(jit, monkeypatch):
    rng = random.Random(3)
    a = random_diagram(rng, ATOMS, 40)
    monkeypatch.setattr(D, "JIT_MIN_NODES", 1)
    assert D._kernels(10) is jit
    m, acc = D.minimize_diagram(a, 0, lambda q: q % 3 == 0)
    assert (m, acc) == D._minimize_py(a, 0, lambda q: q % 3 == 0, True, True)
    monkeypatch.setattr(D, "JIT_MIN_NODES", 10 ** 9)
    assert D._kernels(10 ** 6) is None


def test_a_process_loads_the_kernels_only_after_enough_python_work():
    import subprocess
    import sys

    code = """
import random, sys
from hrspec.automata import diagram as D
from tests.automata.test_diagram_jit import random_diagram
d = random_diagram(random.Random(5), ("a", "b", "c", "d", "e", "f", "g"), 400)
assert d.num_nodes >= D.JIT_COUNT_NODES, d.num_nodes
first = D.minimize_diagram(d, 0, lambda q: q % 2 == 0)
before = "hrspec.automata.diagram_jit" in sys.modules
D._PY_SECONDS[0] = D.JIT_LOAD_AFTER  # as after that much Python work
second = D.minimize_diagram(d, 0, lambda q: q % 2 == 0)
import importlib.util
try:  # hidden from numba while it loaded the kernels, scipy imports normally afterwards
    import scipy.linalg
    scipy_ok = True
except ImportError:
    scipy_ok = importlib.util.find_spec("scipy") is None
print(before, D._cache_ready(), "hrspec.automata.diagram_jit" in sys.modules, first == second,
      scipy_ok)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    before, ready, after, same, scipy_ok = out
    assert before == "False" and same == "True" and scipy_ok == "True"
    assert after == ready  # loaded exactly when the cache makes loading cheap


def test_work_counted_before_a_new_start_does_not_load_the_kernels():
    import subprocess
    import sys

    code = """
import random, sys
from hrspec.automata import diagram as D
from tests.automata.test_diagram_jit import random_diagram
d = random_diagram(random.Random(5), ("a", "b", "c", "d", "e", "f", "g"), 400)
D._PY_SECONDS[0] = D.JIT_LOAD_AFTER  # as after that much Python work in earlier formulas
D.new_python_work()
D.minimize_diagram(d, 0, lambda q: q % 2 == 0)
print("hrspec.automata.diagram_jit" in sys.modules, 0 < D._PY_SECONDS[0] < D.JIT_LOAD_AFTER)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "True"]


def test_each_translation_counts_its_own_python_work(monkeypatch):
    from hrspec.grammar.formula import parse_formula
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    monkeypatch.setattr(D, "_PY_SECONDS", [D.JIT_LOAD_AFTER / 2])
    ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))
    assert D._PY_SECONDS == [0.0]  # started afresh; a small formula adds no large step
