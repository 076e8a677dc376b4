"""The compiled kernels (:func:`hrspec.controller.synth.load_compiled`) give exactly what the
pure-Python paths give: the same product games, values, AA parity games, solutions, offline
synthesis reports and runs.

Each check computes the same thing twice in one process, once with the kernels and once with
them switched off (their ``loaded()`` answering False, which is what every caller asks), and
compares every field; the product is also checked against the independent reference
construction of ``tests/solver/reference_product.py``.
"""

from __future__ import annotations

import contextlib

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.controller.run import run_mission, trace_json
from hrspec.controller.synth import load_compiled, synthesize
from hrspec.games import product_jit
from hrspec.games.product import build_product_game
from hrspec.solver import admissibility_jit, parity_jit
from hrspec.solver import assume_admissible as aa
from hrspec.solver.admissibility import admissibility
from hrspec.solver.objectives import Buchi, Reach
from hrspec.world import load_reference_spec, load_spec
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.problem import CongruentStrategy, WorldProblem
from tests.solver import automata as AU
from tests.solver.reference_product import build_product_game_reference
from tests.solver.strategies import arenas, game_fields, tasks
from tests.worlds import worlds

SETTINGS = settings(max_examples=120, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

KERNELS = (product_jit, admissibility_jit, parity_jit)


@pytest.fixture(scope="module", autouse=True)
def _kernels():
    """The kernels loaded for these tests; switched off after them, so that the test modules
    that follow exercise the pure-Python paths, as in a process that never loads them."""
    assert load_compiled()
    yield
    for k in KERNELS:
        k.loaded = lambda: False  # type: ignore[method-assign]


@contextlib.contextmanager
def _without_kernels():
    """The pure-Python paths, as in a process that never loaded the kernels."""
    saved = [k.loaded for k in KERNELS]
    for k in KERNELS:
        k.loaded = lambda: False  # type: ignore[method-assign]
    try:
        yield
    finally:
        for k, f in zip(KERNELS, saved):
            k.loaded = f  # type: ignore[method-assign]


def _both(fn):
    """``(fn() with the kernels, fn() without)``."""
    assert all(k.loaded() for k in KERNELS)
    aa._ALONE.clear()  # environment_always_wins computes again
    fast = fn()
    aa._ALONE.clear()
    with _without_kernels():
        slow = fn()
    return fast, slow


def _product_fields(g) -> tuple:
    return (*game_fields(g), tuple(g.moves), g.accept, g.infinite, g.stopped, g.merged, g.exits)


def _solution_fields(s) -> tuple:
    st_ = s.strategy
    parity = {k: v for k, v in s.stats.get("parity_stats", {}).items() if k != "seconds"}
    return (s.concept, s.realizable, s.reason, st_.table, list(st_.table.items()), st_.switch,
            list(st_.sys_value), s.initial, s.env_region, s.env_strategy,
            list(s.env_strategy.items()), s.sys_adm, s.env_adm, _product_fields(s.game),
            s.stats.get("product_vertices"), s.stats.get("parity_vertices"), parity)


ONE_OR_NONE = st.sampled_from([None, "gf_e", "gf2"])


def _assumption(kind):
    return {None: None, "gf_e": [AU.dba_gf("e")], "gf2": AU.dba_gf2()}[kind]


@SETTINGS
@given(arenas(), tasks(), ONE_OR_NONE, st.sampled_from(["all", "env", "sys"]), st.booleans(),
       st.booleans(), st.booleans())
def test_compiled_product_equals_python_and_reference(game, dfa, kind, read, two, merge, stop):
    arena, exits = game
    dbas = _assumption(kind)
    inits = [0, arena.num_vertices - 1] if two else [0]
    fast, slow = _both(lambda: build_product_game(arena, dfa, dbas, initial=inits, exits=exits,
                                                  read=read, merge=merge,
                                                  stop_when_done=stop))
    assert _product_fields(fast) == _product_fields(slow)
    assert fast == slow
    if not merge and not stop:
        ref = build_product_game_reference(arena, dfa, dbas, initial=inits, exits=exits,
                                           read=read)
        assert game_fields(fast) == game_fields(ref)


def test_compiled_product_errors_and_fallback_equal_python(monkeypatch):
    from hrspec.errors import GameError, LimitExceededError
    from hrspec.games.arena import Arena

    a = Arena.from_csr([0, 1, 0], [0, 1, 2, 3], [1, 2, 0], ["a", "b", "c"],
                       [{"g"}, {"e"}, set()])
    dfa, dbas = AU.dfa_eventually("g"), [AU.dba_gf("e")]
    for kwargs, error in (({"initial": []}, GameError), ({"initial": [0], "exits": [9]}, GameError),
                          ({"initial": [7]}, GameError),
                          ({"initial": [0], "read": "all", "max_vertices": 2},
                           LimitExceededError)):
        def build():
            try:
                build_product_game(a, dfa, dbas, **kwargs)
            except error as exc:
                return str(exc)
            raise AssertionError("no error")
        fast, slow = _both(build)
        assert fast == slow
    monkeypatch.setattr(product_jit, "MAX_TABLE", 1)  # too large a table: the Python path
    fast, slow = _both(lambda: build_product_game(a, dfa, dbas, initial=[0, 2], merge=True))
    assert _product_fields(fast) == _product_fields(slow)


@SETTINGS
@given(arenas(exits=False), st.data(), st.sampled_from(["reach", "buchi"]), st.integers(0, 1))
def test_compiled_admissibility_equals_python(game, data, kind, player):
    arena, _ = game
    target = frozenset(data.draw(st.sets(st.integers(0, arena.num_vertices - 1))))
    objective = (Reach if kind == "reach" else Buchi)(target, player)
    fast, slow = _both(lambda: admissibility(arena, objective))
    assert fast == slow


@SETTINGS
@given(arenas(), tasks(), ONE_OR_NONE, st.sampled_from(["aa", "winning", "cooperative"]),
       st.booleans(), st.booleans())
def test_compiled_solutions_equal_python(game, dfa, kind, concept, prune, merge):
    arena, exits = game
    dbas = _assumption(kind)
    fast, slow = _both(lambda: aa.solve_assume_admissible(
        arena, dfa, dbas, concept=concept, initial={0, arena.num_vertices - 1}, exits=exits,
        prune_done=prune, merge=merge))
    assert _solution_fields(fast) == _solution_fields(slow)
    if concept == "aa":
        g = fast.game
        s1, s2 = aa.system_admissibility(g), aa.environment_admissibility(g)
        got, expected = _both(lambda: aa.aa_parity_game(g, s1, s2, full=True))
        assert got[0] == expected[0] and got[0].names == expected[0].names
        assert list(got[1]) == list(expected[1])


def _solved(problem: WorldProblem) -> dict:
    """Every game of the problem's cache: its own solve's fields, or the key it shares."""
    out = {}
    for key, strategy in problem.cache.items():
        if isinstance(strategy, CongruentStrategy):
            out[key] = ("shared", strategy.base.layer, strategy.base.context,
                        strategy.base.target)
        else:
            out[key] = _solution_fields(strategy.solution)
    return out


def _synthesis(spec):
    problem = WorldProblem(spec)
    report = synthesize(spec, problem=problem, compiled=False)
    return report.to_dict(), _solved(problem)


def test_synthesis_of_the_reference_spec_and_buildings_is_the_same_with_kernels():
    for spec in (load_reference_spec(), building_spec(BuildingParams(2, 4, 3)),
                 building_spec(BuildingParams(2, 4, 3, mission="patrol"))):
        fast, slow = _both(lambda: _synthesis(spec))
        assert fast == slow


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_synthesis_of_random_worlds_is_the_same_with_kernels(plan):
    spec = load_spec(plan.text, "random.hrs")
    fast, slow = _both(lambda: _synthesis(spec))
    assert fast == slow


def test_runs_are_the_same_with_kernels():
    spec = load_reference_spec()
    building = building_spec(BuildingParams(2, 4, 3))
    for s, env, seed in ((spec, "random", 0), (spec, "spiteful", 1), (spec, "admissible", 2),
                         (building, "random", 0)):
        fast, slow = _both(lambda: trace_json(run_mission(s, env=env, seed=seed, steps=300)))
        assert fast == slow
