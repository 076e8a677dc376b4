"""Infinite top tasks (``task WORLD (ltl): ...``): runs against every environment kind, judged
by an independent oracle, and monitors that fail when the guarantee fails.

The oracle reads the raw layer-0 play through the tests' own geometry
(``tests/worlds.py``: which floor each cell is on, the top letters of
``local_plays``), counts the laps of ``G F a & G F b`` by its round-robin definition (a lap ends
at the letter that completes the goals in conjunct order; goals a letter meets are completed
together, in order) and decides a recorded lasso with the reference LTL semantics of
``tests/oracles/semantics.py`` on the per-step word — one letter per layer-0 step, not the
projected play the code reads (the two agree because the task is X-free).
"""

from __future__ import annotations

import dataclasses
import random
import re

import networkx as nx
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from hrspec.controller import laps as laps_module
from hrspec.controller.laps import TopLaps, rejecting_sinks, top_laps
from hrspec.controller.run import run_mission, trace_of
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.world import WorldLayering, load_spec
from hrspec.world.problem import WorldStrategy
from tests.oracles.semantics import ltl_holds_lasso
from tests.worlds import (
    ENV_KINDS, TOWER, check_tasks, geometry_of_plan, local_plays, random_world, run_env)

PATROL = "G F at(f1) & G F at(f2)"
GOALS = ("at_f1", "at_f2")
STEPS = 160


def infinite_plan(seed: int):
    """A random two-floor world whose top task is the patrol ``G F at(f1) & G F at(f2)``."""
    plan = random_world(random.Random(seed), floors=2)
    text = re.sub(r"^task w: .*$", f"task w (ltl): {PATROL}", plan.text, flags=re.M)
    assert text != plan.text
    return dataclasses.replace(plan, text=text)


def oracle_top(geo, play):
    """The top letters of the play (one per floor change and at step 0) with their steps."""
    floors = [geo.floor(geo.room(y)) for _, y in play]
    times = [0] + [k for k in range(1, len(play)) if floors[k] != floors[k - 1]]
    [letters] = [letters for layer, _, letters, _ in local_plays(geo, play) if layer == 2]
    assert len(letters) == len(times)
    return letters, times, floors


def oracle_laps(letters, times, goals=GOALS) -> list[int]:
    phase, out = 0, []
    for letter, k in zip(letters, times):
        while phase < len(goals) and goals[phase] in letter:
            phase += 1
        if phase == len(goals):
            out.append(k)
            phase = 0
    return out


def oracle_lasso(formula, play, floors, start: int, period: int) -> bool:
    """The task on the per-step word π(0..start) (π(start+1..start+period))^ω, after checking
    that the recorded play does repeat."""
    for k in range(start + period, len(play)):
        assert play[k] == play[k - period], f"the play does not repeat at step {k}"
    word = [frozenset({f"at_{f}"}) for f in floors]
    return ltl_holds_lasso(formula, word[:start + 1], word[start + 1:start + period + 1])


def check_infinite_run(plan, env: str, seed: int) -> list[str]:
    spec = load_spec(plan.text, "random.hrs")
    result = run_env(spec, plan, env, seed=seed, steps=STEPS)
    geo = geometry_of_plan(plan)
    play = result.controller.play
    problems = []
    if result.controller.finished == "DONE":
        problems.append("an infinite top task ended DONE")
    if not result.monitors.ok:
        problems.append(result.monitors.line())
    for v in check_tasks(spec, play, result.verdict_line, geometry=geo):
        problems.append(f"{result.verdict_line}, but {v}")
    laps = result.laps
    assert isinstance(laps, TopLaps)
    letters, times, floors = oracle_top(geo, play)
    expected = oracle_laps(letters, times)
    if list(laps.accepting_steps) != expected:
        problems.append(f"laps {laps.accepting_steps}, the oracle counts {expected}")
    if laps.sink_step is not None:
        problems.append(f"a rejecting sink at step {laps.sink_step} of a task that has none")
    if laps.lasso is not None:
        lasso = laps.lasso
        truth = oracle_lasso(spec.task("w"), play, floors, lasso.start, lasso.period)
        if lasso.accepting != truth:
            problems.append(f"lasso from {lasso.start}, period {lasso.period}: the run says "
                            f"{lasso.accepting}, the oracle {truth}")
        if env == "admissible" and result.verdict.name == "RUNNING" and not truth:
            problems.append("against an admissible environment the infinite play fails")
    if result.verdict.name == "RUNNING":
        note = result.verdict_line
        if f"accepting {len(expected)} times" not in note and len(expected) > 1:
            problems.append(f"the verdict line does not count the laps: {note}")
    return problems


ENVS = (*ENV_KINDS, "spiteful")


#: Worlds whose runs do patrol (many random floor tasks make a run STUCK at once), with and
#: without an item, short and long laps.
FIXED_WORLDS = (2000, 2002, 2004, 2009, 2013, 2027, 2032)


@pytest.mark.parametrize("env", ENVS)
@pytest.mark.parametrize("world_seed", FIXED_WORLDS)
def test_infinite_top_tasks_on_fixed_worlds(world_seed, env):
    plan = infinite_plan(world_seed)
    problems = check_infinite_run(plan, env, world_seed)
    assert not problems, "\n".join(problems) + "\n" + plan.text


@pytest.mark.slow
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10 ** 6), st.sampled_from(ENVS), st.integers(0, 50))
def test_infinite_top_tasks_on_random_worlds(world_seed, env, seed):
    plan = infinite_plan(world_seed)
    problems = check_infinite_run(plan, env, seed)
    assert not problems, "\n".join(problems) + "\n" + plan.text


def test_the_oracle_counts_laps_by_hand():
    a, b, n = frozenset({"at_f1"}), frozenset({"at_f2"}), frozenset()
    assert oracle_laps([a, n, b, b, a, b, a], [0, 3, 5, 6, 9, 12, 20]) == [5, 12]
    assert oracle_laps([a | b, b, a | b], [0, 1, 2]) == [0, 2]
    assert oracle_laps([b, b], [0, 4]) == []


# --------------------------------------------------------------------------- a hand world

def hand(task: str):
    return load_spec(TOWER + f"task w (ltl): {task}\n", "tower.hrs")


def test_a_patrol_is_never_done_and_proves_its_lasso():
    spec = hand(PATROL)
    result = run_mission(spec, env="admissible", steps=120)
    assert result.verdict.name == "RUNNING" and result.steps == 120
    assert result.monitors.ok
    lasso = result.laps.lasso
    assert lasso is not None and lasso.confirmed and lasso.accepting
    assert result.status == 0  # a proved accepting lasso
    assert result.verdict_line.startswith(
        f"verdict: RUNNING (step limit; top task accepting {result.laps.count} times, last at "
        f"step {result.laps.last}; lasso from step {lasso.start}, period {lasso.period}")
    trace = trace_of(result)
    assert trace["laps"]["accepting_steps"] == list(result.laps.accepting_steps)
    random_run = run_mission(spec, env="random", steps=60)
    assert random_run.laps.lasso is None and random_run.status == 4  # RUNNING


def _staying(original):
    def move(self, history, x_new, step=-1, prefer=None):
        if self.layer == 2:
            original(self, history, x_new, step, prefer)
            return history[-1][1]  # the top layer always answers "stay"
        return original(self, history, x_new, step, prefer)
    return move


def test_a_top_layer_that_never_moves_fails_the_lasso_monitor(monkeypatch):
    monkeypatch.setattr(WorldStrategy, "move", _staying(WorldStrategy.move))
    result = run_mission(hand(PATROL), env="admissible", steps=80)
    assert result.laps.lasso is not None and not result.laps.lasso.accepting
    assert not result.monitors.ok
    assert result.monitors.theorem == "thm:FiniteWinningPlays"
    assert result.status == 1


def _heading_to(floor, original):
    def move(self, history, x_new, step=-1, prefer=None):
        answer = original(self, history, x_new, step, prefer)
        return floor if self.layer == 2 else answer
    return move


def test_a_wrong_top_move_into_a_rejecting_sink_fails_the_monitor(monkeypatch):
    spec = hand("G F at(f1) & G !at(f2)")
    honest = run_mission(spec, env="admissible", steps=40)
    assert honest.monitors.ok and honest.laps.sink_step is None
    monkeypatch.setattr(WorldStrategy, "move", _heading_to("f2", WorldStrategy.move))
    result = run_mission(spec, env="admissible", steps=40)
    entered = next(k for k, (_, y) in enumerate(result.controller.play) if y.cell.floor == "f2")
    assert result.laps.sink_step == entered
    assert not result.monitors.ok
    assert (result.monitors.theorem, result.monitors.step) == ("thm:SoundnessRecursivePlay",
                                                              entered)


def test_a_wrong_state_abstraction_is_caught_by_the_lasso_check(monkeypatch):
    monkeypatch.setattr(laps_module, "controller_key", lambda controller: 0)
    result = run_mission(hand(PATROL), env="script", steps=30)  # no events: doors open
    lasso = result.laps.lasso
    assert lasso is not None and not lasso.confirmed
    assert result.monitors.theorem == "recorded lasso"


def test_top_laps_reads_the_projected_play_with_the_automaton():
    spec = hand(PATROL)
    result = run_mission(spec, env="random", steps=50, seed=3)
    layering = WorldLayering(spec.world)
    again = top_laps(spec, layering, result.controller.play)
    assert again.accepting_steps == result.laps.accepting_steps
    floors = [y.cell.floor for _, y in result.controller.play]
    times = [0] + [k for k in range(1, len(floors)) if floors[k] != floors[k - 1]]
    letters = [frozenset({f"at_{floors[k]}"}) for k in times]
    assert list(again.accepting_steps) == oracle_laps(letters, times)


@pytest.mark.parametrize("text", ["G F a & G F b", "G !a & G F b", "G (a -> F b)",
                                  "F a & G F b", "a U b", "G F a & G !b", "false"])
def test_rejecting_sinks_are_the_states_that_reach_no_accepting_state(text):
    dba = ltl_to_dba(parse_formula(text, logic="ltl"))
    graph = nx.DiGraph()
    graph.add_nodes_from(range(dba.num_states))
    graph.add_edges_from((q, t) for q in range(dba.num_states) for t in dba.successors(q))
    expected = {q for q in graph if not ({q} | nx.descendants(graph, q)) & dba.accepting}
    assert rejecting_sinks(dba) == expected
