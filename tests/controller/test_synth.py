"""Offline synthesis (:mod:`hrspec.controller.synth`) against the online controller.

The oracle is the controller itself, run independently: every local game a ``run_mission`` asks
for (its problem's cache) must be among the games :func:`synthesize` solved, with the same
realizability answer; and a context's own task is realizable from every start
(:func:`task_realizability`, which solves from every start at once) exactly when every held
item set's game of it is.
"""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from hrspec.controller.run import run_mission
from hrspec.controller.synth import GameResult, needed_games, synthesize
from hrspec.world.problem import WorldProblem, task_realizability
from hrspec.errors import LimitExceededError
from hrspec.world import Pose, holding_atom, load_reference_spec, load_spec, reference_spec_text
from hrspec.world.generate import BuildingParams, building_spec
from tests.worlds import ENV_KINDS, replan_worlds, run_env, worlds


def _answers(report) -> dict:
    return {g.key: g.realizable for g in report.games}


def _assert_covers(report, result) -> None:
    """Every game the run solved is in the report, with the same realizability."""
    answers = _answers(report)
    for key, strategy in result.problem.cache.items():
        assert key in answers, f"the run asked for {key}, which synthesis did not solve"
        assert answers[key] == bool(strategy.solution.realizable), key


def _assert_task_answers(spec, report) -> None:
    unrealizable = {(t.layer, t.context) for t, _ in task_realizability(spec)}
    for task in spec.tasks:
        if task.layer == 0:
            continue
        own = [g for g in report.games if (g.layer, g.context, g.target) ==
               (task.layer, task.context, None)]
        assert own
        assert all(g.realizable for g in own) == ((task.layer, task.context) not in unrealizable)


REFERENCE = load_reference_spec()
REFERENCE_REPORT = synthesize(REFERENCE)


@pytest.mark.parametrize("env", ["random", "admissible", "spiteful"])
@pytest.mark.parametrize("seed", range(4))
def test_a_run_of_the_reference_spec_needs_no_new_solve(env, seed):
    result = run_mission(REFERENCE, env=env, seed=seed)
    _assert_covers(REFERENCE_REPORT, result)


NO_D3 = load_spec(reference_spec_text().replace("assume forall d in doors: G F open(d)",
                                                "assume G F open(d1) & G F open(d2)"), "no_d3.hrs")
NO_D3_REPORT = synthesize(NO_D3)


@pytest.mark.parametrize("env", ["random", "admissible", "spiteful"])
@pytest.mark.parametrize("seed", range(3))
@pytest.mark.parametrize("replan", [False, True])
def test_a_run_with_unrealizable_games_asks_for_none_outside_the_report(env, seed, replan):
    assert not NO_D3_REPORT.ok
    result = run_mission(NO_D3, env=env, seed=seed, replan=replan, steps=200)
    _assert_covers(NO_D3_REPORT, result)
    _assert_task_answers(NO_D3, NO_D3_REPORT)


def test_solving_into_a_problem_leaves_nothing_for_a_run_to_solve():
    problem = WorldProblem(REFERENCE)
    synthesize(REFERENCE, problem=problem)
    before = problem.solves
    item_of = {holding_atom(i): i for i in REFERENCE.world.item_names}
    for env, seed in (("random", 1), ("admissible", 2)):
        result = run_mission(REFERENCE, env=env, seed=seed)
        for layer, ctx, target, held in result.problem.cache:
            y = (Pose(min(REFERENCE.world.rooms[ctx].cells), frozenset(map(item_of.get, held)))
                 if layer == 0 else None)
            problem.strategy(layer, ctx, target, (held if layer else frozenset(), y))
    assert problem.solves == before


def test_reference_task_answers_match_task_realizability():
    _assert_task_answers(REFERENCE, REFERENCE_REPORT)
    assert REFERENCE_REPORT.ok


def test_an_unrealizable_task_is_found_with_its_context_and_target():
    text = reference_spec_text().replace("task f2:       F at(storage)",
                                         "task f2:       F at(storage) & F holding(bottle)")
    spec = load_spec(text, "bad.hrs")
    report = synthesize(spec)
    _assert_task_answers(spec, report)
    bad = report.unrealizable
    assert bad and not report.ok
    assert {(g.layer, g.context) for g in bad if g.target is None} == {(1, "f2")}
    assert all(g.reason for g in bad)
    assert "floor f2, its task" in {g.describe() for g in bad}


def test_enumeration_of_the_reference_spec():
    games = needed_games(REFERENCE)
    w = REFERENCE.world
    # top: one game; each floor and room: own task, stay, each neighbour, with and without
    # the bottle in hand
    rooms = {"f1.kitchen": 2, "f1.lab": 2, "f1.hall": 1, "f2.office": 2, "f2.storage": 1}
    assert len(games) == 1 + 2 * (3 + 3) + 2 * sum(n + 2 for n in rooms.values())
    assert games[0] == (2, w.name, None, ())
    assert (0, "f1.lab", "f2.office", ("bottle",)) in games
    assert len(set(games)) == len(games)


def test_too_many_games_fail_with_a_message():
    with pytest.raises(LimitExceededError, match="local games"):
        needed_games(REFERENCE, max_games=10)


def test_game_result_is_validated():
    with pytest.raises(ValueError):
        GameResult(3, "x", None, (), True, False)
    with pytest.raises(ValueError):
        GameResult(0, "x", None, ("b", "a"), True, False)


def test_sharing_does_not_change_the_answers():
    spec = building_spec(BuildingParams(2, 4, 2))
    shared, alone = synthesize(spec), synthesize(spec, share=False)
    assert shared.shared > 0 and alone.shared == 0
    assert _answers(shared) == _answers(alone)
    assert alone.solves == len(alone.games)
    result = run_mission(spec, env="random", seed=0)
    _assert_covers(shared, result)


def test_the_report_is_deterministic():
    again = synthesize(REFERENCE)
    assert again.to_dict() == REFERENCE_REPORT.to_dict()
    assert "seconds" not in again.to_dict() and "seconds" in again.to_dict(timings=True)


@pytest.mark.slow
@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.one_of(worlds(), replan_worlds()), st.sampled_from(ENV_KINDS), st.integers(0, 20),
       st.booleans(), st.sampled_from(["whole", "prefix"]))
def test_random_worlds_runs_need_no_new_solve(plan, env, seed, replan, semantics):
    spec = load_spec(plan.text, "random.hrs")
    report = synthesize(spec, semantics=semantics)
    result = run_env(spec, plan, env, seed=seed, steps=150, replan=replan, semantics=semantics)
    _assert_covers(report, result)
    _assert_task_answers(spec.with_semantics(semantics), report)


def test_what_the_solves_keep_is_aged_and_a_callers_freeze_is_kept():
    import gc

    spec = load_reference_spec()
    problem = WorldProblem(spec)
    gc.unfreeze()  # what an earlier command's start-up froze (hrspec.cli.starting)
    gc.collect()
    synthesize(spec, problem=problem)
    assert gc.isenabled() and gc.get_freeze_count() == 0
    oldest = {id(o) for o in gc.get_objects(generation=2)}
    assert id(problem.cache) in oldest  # moved without a pass (no collection ran meanwhile)
    kept = [[]]  # a tracked object of the caller's, frozen below
    gc.freeze()
    try:
        synthesize(spec)
        assert gc.get_freeze_count() > 0
        assert all(o is not kept for o in gc.get_objects())  # still frozen, not unfrozen
    finally:
        gc.unfreeze()
    assert any(o is kept for o in gc.get_objects())
