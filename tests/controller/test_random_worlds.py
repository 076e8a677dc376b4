"""Random worlds against the guarantees of issue 14, judged by an independent checker.

The worlds, tasks, assumptions and the two scripted environments (``adversary``: a door closes
when the robot stands next to it; ``stingy``: doors open as rarely as the assumptions allow) come
from
``tests/worlds.py``; task truth is decided there from the raw layer-0 play by the
direct LTLf semantics of ``tests/oracles/semantics.py``, without the controller's histories,
:mod:`hrspec.hierarchy.plays` or the monitors. The checker itself is tested first on plays whose
verdict is known by hand, so that it can fail.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from hrspec.controller.environments import ScriptEvent
from hrspec.controller.run import run_mission
from hrspec.world import Pose, load_spec
from hrspec.world.model import Cell
from tests.worlds import (
    ENV_KINDS, assumption_broken, check_tasks, geometry_of_plan, geometry_of_world, local_plays,
    random_world, replan_worlds, run_adversary, run_env, stingy_script, worlds)

# --------------------------------------------------------------------------- the generator


@settings(max_examples=60, deadline=None)
@given(st.one_of(worlds(), replan_worlds()))
def test_generated_worlds_load_with_the_geometry_they_were_drawn_with(plan):
    spec = load_spec(plan.text, "random.hrs")
    world = spec.world
    assert geometry_of_world(world) == geometry_of_plan(plan)
    for d, (rooms, _) in plan.doors.items():
        assert set(world.doors[d].rooms) == set(rooms)
    assert world.room_of(world.start) == plan.start_room
    assert {t.context for t in spec.tasks} >= set(plan.floors)


# --------------------------------------------------------------------------- the checker by hand

HAND = load_spec('''spec hand
world w {
  floor f1 {
    map """
      ##########
      #gg2a@1bb#
      ##########
    """
    legend {
      a = room alpha
      b = room beta
      g = room gamma
      1 = door d1
      2 = door d2
      @ = start in alpha
    }
  }
}
assume G F open(d1)
assume G F open(d2)
task alpha: F open(d2)
task f1: F at(beta) & G !at(gamma) & G (at(beta) -> open(d2))
task w: true
''', "hand.hrs")
A5, A4, B7, G2 = (Pose(Cell("f1", 1, c), frozenset()) for c in (5, 4, 7, 2))
BOTH, ONLY1 = frozenset({"open_d1", "open_d2"}), frozenset({"open_d1"})


def test_the_checker_accepts_a_play_that_meets_every_task():
    play = [(BOTH, A5), (BOTH, B7)]
    assert check_tasks(HAND, play, "DONE") == []


def test_the_checker_reads_the_floor_letter_of_an_entry_from_the_room_left():
    play = [(BOTH, A5), (ONLY1, B7)]  # entered beta while d2 was closed
    (bad,) = check_tasks(HAND, play, "DONE")
    assert (bad.layer, bad.context, bad.finished) == (1, "f1", False)
    (bad,) = check_tasks(HAND, play, "DONE", semantics="prefix")  # no prefix has both
    assert (bad.layer, bad.context) == (1, "f1")


def test_the_checker_leaves_the_exit_letter_out_of_a_finished_play():
    play = [(ONLY1, A5), (BOTH, B7)]  # alpha never saw d2 open before the exit letter
    bad = check_tasks(HAND, play, "STUCK")
    assert [(v.layer, v.context, v.finished) for v in bad] == [(0, "f1.alpha", True)]
    assert check_tasks(HAND, [(BOTH, A5), (BOTH, B7)], "STUCK") == []


AVOID = load_spec(HAND.spec.text.replace("task f1: F at(beta) & G !at(gamma) & ", "task f1: ")
                  .replace("G (at(beta) -> open(d2))", "G !at(gamma)"), "avoid.hrs")


def test_the_checker_judges_an_avoid_task_on_the_whole_play_or_on_a_prefix():
    play = [(BOTH, A5), (BOTH, A4), (BOTH, G2), (BOTH, A4), (BOTH, A5), (BOTH, B7)]
    for spec in (HAND, AVOID):
        whole = check_tasks(spec, play, "DONE")
        assert [(v.layer, v.context) for v in whole] == [(1, "f1")]
    # the prefix reading: the first letter alone meets G !at(gamma), not F at(beta) & G !at(gamma)
    assert check_tasks(AVOID, play, "DONE", semantics="prefix") == []
    assert len(check_tasks(HAND, play, "DONE", semantics="prefix")) == 1
    # the current play is judged only at DONE
    assert check_tasks(HAND, play, "RUNNING") == []


def test_local_plays_overlap_by_one_letter():
    play = [(BOTH, A5), (BOTH, A4), (BOTH, G2), (frozenset({"open_d2"}), A4)]
    plays = local_plays(geometry_of_world(HAND.world), play)
    rooms = [(l, c, len(w), f) for l, c, w, f in plays if l == 0]
    assert rooms == [(0, "f1.alpha", 3, True), (0, "f1.gamma", 2, True), (0, "f1.alpha", 1, False)]
    (floor,) = [w for l, _, w, _ in plays if l == 1]
    assert [sorted(a) for a in floor] == [
        ["at_f1", "at_f1_alpha", "open_d1", "open_d2"],
        ["at_f1", "at_f1_gamma", "open_d1", "open_d2"],
        ["at_f1", "at_f1_alpha", "open_d2"]]  # seen from gamma: d2 is its only door
    (top,) = [w for l, _, w, _ in plays if l == 2]
    assert top == [frozenset({"at_f1"})]


def test_the_first_letter_of_a_room_sees_its_own_doors_or_those_it_shares():
    play = [(BOTH, A5), (BOTH, A4), (BOTH, G2)]  # gamma's only door is d2, alpha has d1 and d2
    geo = geometry_of_world(HAND.world)
    plays = {f: [w for l, c, w, _ in local_plays(geo, play, f) if c == "f1.alpha"][0]
             for f in ("own", "left")}
    assert plays["own"][0] == plays["left"][0]  # time 0: nothing was left
    back = play + [(BOTH, A4)]
    own = [w for l, c, w, _ in local_plays(geo, back, "own") if c == "f1.alpha"][-1]
    left = [w for l, c, w, _ in local_plays(geo, back, "left") if c == "f1.alpha"][-1]
    assert "open_d1" in own[0] and "open_d1" not in left[0] and "open_d2" in left[0]


def test_the_adversary_closes_a_door_when_the_robot_stands_next_to_it():
    plan = random_world(random.Random(3), floors=1)
    spec = load_spec(plan.text, "random.hrs")
    result, events = run_adversary(spec, plan, seed=0, steps=120)
    side = {c: d for d, (_, cells) in plan.doors.items() for c in cells}
    play = result.controller.play
    for e in events:
        assert isinstance(e, ScriptEvent) and not e.open
        y = play[e.first - 1][1].cell
        assert side.get((y.floor, y.row, y.col)) == e.door
        assert all(f"open_{e.door}" not in play[k][0] for k in range(e.first, e.last + 1)
                   if k < len(play))
    assert assumption_broken(plan, play) is None


@pytest.mark.parametrize("world_seed", range(8))
def test_the_stingy_script_opens_doors_only_as_the_assumptions_demand(world_seed):
    plan = random_world(random.Random(world_seed))
    events = stingy_script(plan, seed=1, steps=60)
    spec = load_spec(plan.text, "random.hrs")
    result = run_mission(spec, env="script", script=events, steps=60)
    xs = [x for x, _ in result.controller.play]
    for d in plan.doors:
        if plan.joint and d in plan.joint:
            continue
        share = sum(f"open_{d}" in x for x in xs) / len(xs)
        bound = 0.5 if d in plan.recover else 0.0 if d in plan.free else 1 / 3
        assert share <= bound + 1 / len(xs) + 1e-9, (d, share)
    assert assumption_broken(plan, result.controller.play, window=10) is None


# --------------------------------------------------------------------------- random missions

STEPS = 300


def _run(plan, env, seed, replan, semantics):
    spec = load_spec(plan.text, "random.hrs")
    return spec, run_env(spec, plan, env, seed=seed, steps=STEPS, replan=replan,
                         semantics=semantics)


def gate_violations(plan, result) -> list[str]:
    """Room and floor changes of the play that the layer above did not answer at that step
    (lem:SoundnessRecursivePlay:A): at step k the robot moves from y(k) to y(k+1); if the room
    changes, layer 1's answer recorded at step k must be the new room, and if the floor
    changes, layer 2's answer must be the new floor."""
    geo = geometry_of_plan(plan)
    play, out = result.controller.play, []
    for record in result.records:
        k = record.k
        if record.y is None or k + 1 >= len(play):
            continue
        before, after = geo.room(play[k][1]), geo.room(play[k + 1][1])
        answers = {s.layer: s.answer for s in record.layers}
        if before != after and answers.get(1) != after:
            out.append(f"step {k}: entered {after}, layer 1 answered {answers.get(1)}")
        if geo.floor(before) != geo.floor(after) and answers.get(2) != geo.floor(after):
            out.append(f"step {k}: entered floor {geo.floor(after)}, layer 2 answered "
                       f"{answers.get(2)}")
    return out


def check_run(plan, env, seed, replan, semantics) -> list[str]:
    """Every guarantee of issue 14 that the run breaks (empty when it keeps them all)."""
    spec, result = _run(plan, env, seed, replan, semantics)
    play = result.controller.play
    problems = []
    if not result.monitors.ok:
        problems.append(result.monitors.line())
    for v in check_tasks(spec, play, result.verdict_line, semantics=semantics,
                         geometry=geometry_of_plan(plan)):
        problems.append(f"{result.verdict_line}, but {v}")
    problems += gate_violations(plan, result)
    broken = assumption_broken(plan, play)
    if broken:
        problems.append(f"the {env} environment broke its assumption: {broken}")
    verdict = result.verdict_line.removeprefix("verdict: ")
    stuck_with_reason = verdict.startswith("STUCK (") and verdict.rstrip(")").split(": ", 1)[-1]
    if verdict != "DONE" and not stuck_with_reason:
        problems.append(f"an assumption-satisfying {env} environment, {result.steps} steps: "
                        f"{result.verdict_line}")
    return problems


@pytest.mark.slow
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds(), st.sampled_from(ENV_KINDS), st.integers(0, 50), st.booleans(),
       st.sampled_from(["whole", "prefix"]))
def test_random_missions_keep_every_guarantee(plan, env, seed, replan, semantics):
    problems = check_run(plan, env, seed, replan, semantics)
    assert not problems, "\n".join(problems) + "\n" + plan.text


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(replan_worlds(), st.sampled_from(ENV_KINDS), st.integers(0, 50),
       st.sampled_from(["whole", "prefix"]))
def test_replanning_missions_keep_every_guarantee(plan, env, seed, semantics):
    """Worlds where one exit of the start room is unrealizable for the room game while the
    floor may prefer it: ``--replan`` switches to the other way (about one run in five)."""
    problems = check_run(plan, env, seed, True, semantics)
    assert not problems, "\n".join(problems) + "\n" + plan.text


@pytest.mark.parametrize("env", ["adversary", "stingy"])
@pytest.mark.parametrize("world_seed", range(6))
def test_scripted_doors_on_fixed_worlds(world_seed, env):
    """A fixed set of worlds (a quick, reproducible slice of the random test) against the two
    scripted environments, with and without ``--replan``."""
    plan = random_world(random.Random(1000 + world_seed))
    for replan in (False, True):
        problems = check_run(plan, env, world_seed, replan, "whole")
        assert not problems, "\n".join(problems) + "\n" + plan.text
