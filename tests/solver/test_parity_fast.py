"""The numpy and compiled Zielonka kernels equal the pure-Python reference; priority promotion
agrees on regions (its strategies are checked by the solver suite in tests/solver/test_parity.py)."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tests.strategies import games
from hrspec.errors import GameError
from hrspec.games.arena import Arena
from hrspec.solver.objectives import Parity
from hrspec.solver.parity import (NUMPY_MIN_VERTICES, compress_priorities, solve_parity, zielonka,
                                  zielonka_jit, zielonka_reference)
from hrspec.solver.parity_fast import BAIL_CALLS, compress_priorities_numpy, zielonka_arrays
from hrspec.solver.priority_promotion import (priority_promotion, priority_promotion_jit,
                                              priority_promotion_reference)
from hrspec.solver.verify import verify

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def _stats(sol):
    return {k: v for k, v in sol.stats.items() if k != "seconds"}


@FAST
@given(g=games(max_vertices=60, max_degree=4, max_priority=60), small=st.integers(0, 80))
def test_numpy_kernel_equals_reference(g, small):
    arena, prios = g
    ref = zielonka_reference(arena, prios)
    fast = zielonka_arrays(arena, compress_priorities(prios), small=small)
    assert fast.winner == ref.winner
    assert fast.choice == ref.choice
    assert _stats(fast) == _stats(ref)


def _same(sol, ref) -> bool:
    return (sol.winner, sol.choice, sol.owner, _stats(sol)) == (ref.winner, ref.choice, ref.owner,
                                                                _stats(ref))


@FAST
@given(g=games(max_vertices=60, max_degree=4, max_priority=60))
def test_compiled_kernel_equals_reference(g):
    arena, prios = g
    assert _same(zielonka_jit(arena, prios), zielonka_reference(arena, prios))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(g=games(max_vertices=8, max_degree=3, max_priority=3))
def test_compiled_kernel_on_tiny_games_with_few_priorities(g):
    # one or two priorities, self-loops and single vertices: the recursion's edge cases
    arena, prios = g
    assert _same(zielonka_jit(arena, prios), zielonka_reference(arena, prios))


@pytest.mark.parametrize("n,seed", [(300, 1), (3000, 2), (3000, 3)])
@pytest.mark.parametrize("few", [False, True])
def test_compiled_kernel_on_medium_games_equals_reference(n, seed, few):
    arena, prios = _random_arena(n, seed)
    if few:
        prios = [p % 10 for p in prios]
    ref = zielonka_reference(arena, prios)
    assert _same(zielonka_jit(arena, prios), ref)
    # once the kernel is loaded, the default zielonka gives the same solution
    assert _same(zielonka(arena, prios), ref)


def test_compiled_kernel_on_the_empty_game_and_wide_priorities():
    empty = Arena.from_csr([], [0], [])
    assert _same(zielonka_jit(empty, []), zielonka_reference(empty, []))
    # priorities far above the vertex count (compressed by sorting), and as an array
    from array import array

    arena, prios = _random_arena(200, 7)
    wide = [p * 1_000_003 + 2 ** 40 for p in prios]
    ref = zielonka_reference(arena, wide)
    assert _same(zielonka_jit(arena, wide), ref)
    assert _same(zielonka_jit(arena, array("q", wide)), ref)
    assert _same(zielonka_jit(arena, array("i", prios)), zielonka_reference(arena, prios))
    for bad in (array("i", [-1] + prios[1:]), array("i", prios[1:]), [-1] + prios[1:]):
        with pytest.raises(GameError):
            zielonka_jit(arena, bad)


def test_zielonka_jit_without_numba_uses_the_numpy_kernel(monkeypatch):
    import sys

    arena, prios = _random_arena(500, 6)
    monkeypatch.setitem(sys.modules, "hrspec.solver.parity_jit", None)
    sol = zielonka_jit(arena, prios)
    assert _same(sol, zielonka_reference(arena, prios))
    assert _same(zielonka(arena, prios), sol)


@FAST
@given(g=games(max_vertices=40, max_priority=2 ** 31 - 1))
def test_numpy_compression_equals_reference(g):
    _, prios = g
    assert compress_priorities_numpy(prios).tolist() == compress_priorities(prios)


def _random_arena(n: int, seed: int) -> tuple[Arena, list[int]]:
    import random

    rnd = random.Random(seed)
    succs = [sorted(rnd.sample(range(n), rnd.randint(1, 4))) for _ in range(n)]
    off = [0]
    for s in succs:
        off.append(off[-1] + len(s))
    owners = [rnd.getrandbits(1) for _ in range(n)]
    prios = [rnd.randrange(n) for _ in range(n)]
    return Arena.from_csr(owners, off, [t for s in succs for t in s]), prios


@pytest.mark.parametrize("seed", [1, 2])
def test_default_zielonka_on_a_large_game_equals_reference(seed):
    arena, prios = _random_arena(NUMPY_MIN_VERTICES + 500, seed)
    auto = zielonka(arena, prios)
    ref = zielonka_reference(arena, prios)
    assert (auto.winner, auto.choice, _stats(auto)) == (ref.winner, ref.choice, _stats(ref))


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(g=games(max_vertices=80, max_degree=5, max_priority=80))
def test_priority_promotion_regions_equal_zielonka(g):
    arena, prios = g
    expected = zielonka_reference(arena, prios).winner
    assert priority_promotion(arena, prios).winner == expected
    assert priority_promotion_reference(arena, prios).winner == expected


def _same_pp(sol, ref) -> bool:
    # the compiled search is the reference's: the same winners, strategies and counts
    keep = ("promotions", "dominions")
    return (sol.winner, sol.choice, [sol.stats[k] for k in keep]) == (
        ref.winner, ref.choice, [ref.stats[k] for k in keep])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(g=games(max_vertices=80, max_degree=5, max_priority=80))
def test_compiled_priority_promotion_equals_reference(g):
    arena, prios = g
    ref = priority_promotion_reference(arena, prios)
    assert _same_pp(priority_promotion_jit(arena, prios), ref)
    assert ref.winner == zielonka_reference(arena, prios).winner


@pytest.mark.parametrize("n,seed", [(300, 1), pytest.param(3000, 2, marks=pytest.mark.slow),
                                    pytest.param(3000, 3, marks=pytest.mark.slow)])
@pytest.mark.parametrize("few", [False, True])
def test_compiled_priority_promotion_on_medium_games(n, seed, few):
    arena, prios = _random_arena(n, seed)
    if few:
        prios = [p % 10 for p in prios]
    sol = priority_promotion_jit(arena, prios)
    assert _same_pp(sol, priority_promotion_reference(arena, prios))
    for player in (0, 1):
        assert verify(arena, sol.strategy(player), sol.region(player), Parity(tuple(prios), player))


def test_pp_jit_without_numba_uses_the_numpy_search(monkeypatch):
    import sys

    arena, prios = _random_arena(400, 8)
    monkeypatch.setitem(sys.modules, "hrspec.solver.pp_jit", None)
    sol = priority_promotion_jit(arena, prios)
    assert sol.winner == zielonka_reference(arena, prios).winner
    assert sol.choice == priority_promotion(arena, prios).choice


@pytest.mark.slow
@pytest.mark.parametrize("seed", [3, 4])
@pytest.mark.parametrize("algorithm", ["pp", "pp-ref", "pp-jit"])
def test_priority_promotion_on_a_large_game(seed, algorithm):
    arena, prios = _random_arena(3000, seed)
    assert solve_parity(arena, prios, algorithm).winner == zielonka_reference(arena, prios).winner


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ["zielonka", "pp", "pp-ref", "pp-jit"])
def test_strategies_verify_on_a_large_game(algorithm):
    arena, prios = _random_arena(3000, 5)
    sol = solve_parity(arena, prios, algorithm)
    for player in (0, 1):
        assert verify(arena, sol.strategy(player), sol.region(player), Parity(tuple(prios), player))


@pytest.mark.parametrize("n", [7, 40])
def test_solvers_on_the_ladder_ring(n):
    # ring with self-loops and distinct priorities (quadratically many Zielonka calls);
    # the highest vertex n-1 wins for its player by staying put, and so on downwards
    arena = Arena.from_csr([v % 2 for v in range(n)], list(range(0, 2 * n + 1, 2)),
                           [t for v in range(n) for t in ((v + 1) % n, v)])
    prios = list(range(n))
    ref = zielonka_reference(arena, prios)
    assert ref.winner == bytes(v % 2 for v in range(n))
    assert zielonka_arrays(arena, prios, small=0).choice == ref.choice
    assert _same(zielonka_jit(arena, prios), ref)
    # many tiny subproblems: with bail=True the kernel hands the game back (to the reference)
    bailed = zielonka_arrays(arena, prios, bail=True)
    if ref.stats["calls"] >= BAIL_CALLS:
        assert bailed is None
    else:
        assert bailed.choice == ref.choice
    assert _same_pp(priority_promotion_jit(arena, prios), priority_promotion_reference(arena, prios))
    for pp in (priority_promotion(arena, prios), priority_promotion_reference(arena, prios)):
        assert pp.winner == ref.winner
        assert verify(arena, pp.strategy(0), pp.win0, Parity(tuple(prios), 0))
