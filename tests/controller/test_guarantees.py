"""Regression tests of issue 14: the guarantees a user reads off a run.

Each test states what a user sees in the play itself (the cells the robot visits, the doors the
environment opens), the verdict and ``monitors: ok``, on a small spec that has the shape of one
hole of issue 14. None of them reads the controller's own bookkeeping or the monitors' verdict
alone: the expected values come from the spec as a user reads it.

At commit 3e924b3 (before the fixes) every test below fails; each docstring says how.
"""

from __future__ import annotations

import re

import pytest

from hrspec.controller.environments import ScriptEvent
from hrspec.controller.run import run_mission
from hrspec.world import load_spec

# --------------------------------------------------------------------------- helpers


def rooms_of_play(result) -> list[str]:
    """The room of every letter of the layer-0 play."""
    world = result.spec.world
    return [world.room_of(y.cell) for _, y in result.controller.play]


def room_sequence(result) -> list[str]:
    """The rooms in the order the robot entered them (repeats removed)."""
    out: list[str] = []
    for room in rooms_of_play(result):
        if not out or out[-1] != room:
            out.append(room)
    return out


def entries(result, source: str, target: str) -> list[int]:
    """The steps k at which the robot moved from room ``source`` (at k-1) into ``target`` (at k)."""
    rooms = rooms_of_play(result)
    return [k for k in range(1, len(rooms)) if rooms[k - 1] == source and rooms[k] == target]


def door_open(result, k: int, door: str) -> bool:
    """Whether ``door`` is open in the environment's state x(k) of the play."""
    return f"open_{door}" in result.controller.play[k][0]


def stuck_cause(result) -> str:
    """The cause the controller gives for STUCK (the fourth field of ``stuck_at``)."""
    stuck_at = result.controller.stuck_at
    assert stuck_at is not None, result.verdict_line
    assert len(stuck_at) == 4, f"stuck_at has no cause: {stuck_at!r}"
    return stuck_at[3]


# --------------------------------------------------------------------------- part 1: the gate

# gamma | alpha | beta in a row; the floor may enter beta only while d2 is (seen) open.
GATE = load_spec('''spec gate
world w {
  floor f1 {
    map """
      ###########
      #gg2a@a1bb#
      #gg#aaa#bb#
      ###########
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
assume G F (open(d1) & open(d2))
task f1: F at(beta) & G (at(beta) -> open(d2))
task w: true
''', "gate.hrs")

# d2 closes at step 2, when the robot has made its first move towards beta, and opens again
# (together with d1, so the assumption G F (open(d1) & open(d2)) still holds) at step 21.
GATE_SCRIPT = (ScriptEvent("d2", False, 2, 20),)


@pytest.mark.parametrize("replan", [False, True])
def test_the_robot_enters_beta_only_while_the_floor_task_allows_it(replan):
    """Part 1 (equ:F:nu): at 3e924b3 the floor strategy answers *stay* at step 1 (entering beta
    with d2 closed would violate ``G (at(beta) -> open(d2))``), the sticky request keeps the cell
    layer's target beta, the robot enters beta at step 2 with d2 closed, and the run ends
    ``STUCK (layer 1, ...)`` with ``monitors: FAILED (thm:SoundnessRecursivePlay, step 2 ...)``.
    """
    result = run_mission(GATE, env="script", script=GATE_SCRIPT, steps=60, replan=replan)
    into_beta = entries(result, "f1.alpha", "f1.beta")
    assert into_beta, room_sequence(result)
    for k in into_beta:
        assert door_open(result, k, "d2"), f"entered beta at step {k} with d2 closed"
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"


# Room a has doors d1 (to b), d2 (to c) and d5 (to a dead end e). The floor prefers c (its
# liveness G F (open(d2) & open(d4)) is not local to room a, so the room game for "exit into c"
# is unrealizable and --replan switches the cell layer to b); the floor task lets the robot
# into b only while d5 is open, and the robot needs several steps to reach d1.
REPLAN = load_spec('''spec replan_late
world w {
  floor f1 {
    map """
      #############
      #eeeeeeeeeee#
      ###5#########
      #a@aaaaa1bbb#
      #2#########3#
      #ccccc4ggggg#
      #############
    """
    legend {
      a = room a
      b = room b
      c = room c
      e = room e
      g = room g
      1 = door d1
      2 = door d2
      3 = door d3
      4 = door d4
      5 = door d5
      @ = start in a
    }
  }
}
assume G F open(d1)
assume G F open(d3)
assume G F (open(d3) & open(d5))
assume G F (open(d2) & open(d4))
task f1: F at(g) & (!at(b) W (at(b) & open(d5)))
task w: true
''', "replan_late.hrs")

# d2 opens at step 2 only (the floor then asks for c, the cell layer replans to b at step 1);
# d5 is closed during 3..12, while the robot walks to d1.
REPLAN_SCRIPT = (ScriptEvent("d2", False, 0, 1000), ScriptEvent("d2", True, 2, 2),
                 ScriptEvent("d5", False, 3, 12))


def test_a_replanned_exit_is_checked_at_the_step_the_robot_takes_it():
    """Part 1, ``--replan``: at 3e924b3 the replan to b happens at step 1 (d5 open), the robot
    walks on while d5 closes and enters b at step 6 with d5 closed; ``monitors: FAILED
    (thm:SoundnessRecursivePlay, step 6 ...)`` and STUCK at layer 1."""
    result = run_mission(REPLAN, env="script", script=REPLAN_SCRIPT, steps=60, replan=True)
    into_b = entries(result, "f1.a", "f1.b")
    assert into_b, room_sequence(result)
    assert door_open(result, into_b[0], "d5"), f"entered b at step {into_b[0]} with d5 closed"
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"
    assert room_sequence(result)[-1] == "f1.g"


# --------------------------------------------------------------------------- part 2: exit letters

EXIT_LETTER = '''spec exit_letter
world w {
  floor f1 {
    map """
      ##########
      #aaa@1bbb#
      #aaaa#bbb#
      ##########
    """
    legend {
      a = room alpha
      b = room beta
      1 = door d1
      @ = start in alpha
    }
  }
}
assume G F open(d1)
task alpha: F at(beta)
task f1: FLOOR_TASK
task w: true
'''


@pytest.mark.parametrize("semantics", [None, "whole", "prefix"])
@pytest.mark.parametrize("env,seed", [("random", s) for s in range(8)]
                         + [("admissible", s) for s in range(3)])
def test_a_room_task_met_only_by_the_exit_letter_is_never_done(env, seed, semantics):
    """Part 2 (equ:PhiallR): ``at(beta)`` holds in room alpha's local play only at its exit
    letter, which belongs to beta, so ``task alpha: F at(beta)`` cannot be met inside alpha (in
    either semantics). At 3e924b3 the run ends DONE on random seeds 0, 2, 5, 6, 7 with
    ``monitors: ok`` (the exit letter counted); ``semantics=`` did not exist (TypeError)."""
    spec = load_spec(EXIT_LETTER.replace("FLOOR_TASK", "F at(beta)"), "exit_letter.hrs")
    kwargs = {} if semantics is None else {"semantics": semantics}
    result = run_mission(spec, env=env, seed=seed, steps=80, **kwargs)
    assert result.verdict_line != "verdict: DONE", room_sequence(result)
    assert result.verdict_line.startswith("verdict: STUCK (layer 0, context f1.alpha"), result.verdict_line
    assert stuck_cause(result) == "unrealizable"
    assert result.monitors.ok, result.monitors.line()


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(4)]
                         + [("admissible", s) for s in range(4)])
def test_a_room_below_a_done_floor_does_not_walk_out_to_meet_its_task(env, seed):
    """Part 2 (h^l never wins by leaving): the floor task ``true`` is Done at k=0, so room alpha
    plays h^0, which must never leave alpha; its task ``F at(beta)`` needs beta, so the
    honest verdict is STUCK with cause ``unrealizable`` (a system move, not the environment).
    At 3e924b3 the robot walks into beta and the run ends DONE on every seed."""
    spec = load_spec(EXIT_LETTER.replace("FLOOR_TASK", "true"), "done_above.hrs")
    result = run_mission(spec, env=env, seed=seed, steps=80)
    assert set(rooms_of_play(result)) == {"f1.alpha"}, room_sequence(result)
    assert result.verdict_line.startswith("verdict: STUCK (layer 0, context f1.alpha"), result.verdict_line
    assert "environment left" not in result.verdict_line
    assert stuck_cause(result) == "unrealizable"
    assert result.monitors.ok, result.monitors.line()


# --------------------------------------------------------------------------- part 3: safety tasks

WARD = load_spec('''spec ward
world w {
  floor ground {
    map """
      ###########
      #hh@1ww2s^#
      #hhh#ww#ss#
      ##3######4#
      #ccccccccc#
      ###########
    """
    legend {
      h = room hall
      w = room ward
      s = room stairs
      c = room corr
      1 = door d1
      2 = door d2
      3 = door d3
      4 = door d4
      ^ = stair st in stairs
      @ = start in hall
    }
  }
  floor up {
    map """
      #####
      #^uu#
      #####
    """
    legend {
      u = room top
      ^ = stair st in top
    }
  }
}
assume forall d in doors: G F open(d)
task w: F at(up)
task ground: G !at(ward)
''', "ward.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(8)])
def test_an_avoid_task_keeps_the_robot_out_of_the_ward(env, seed):
    """Part 3 (whole-play tasks): ``task ground: G !at(ward)`` constrains the whole local play of
    floor ground. At 3e924b3 the robot walks hall -> ward -> stairs on random seed 2, DONE,
    ``monitors: ok`` (under the prefix reading the first letter already meets the task)."""
    result = run_mission(WARD, env=env, seed=seed, steps=300)
    assert "ground.ward" not in rooms_of_play(result), room_sequence(result)
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"
    assert room_sequence(result)[-1] == "up.top"


def test_the_prefix_reading_stays_selectable():
    """Part 3: ``semantics="prefix"`` keeps the paper's reading, under which ``G !at(ward)`` holds
    after the first letter: the run is still sound (monitors ok) and ends DONE. At 3e924b3
    ``run_mission`` has no ``semantics`` parameter (TypeError)."""
    result = run_mission(WARD, env="random", seed=2, steps=300, semantics="prefix")
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"


# --------------------------------------------------------------------------- part 4: environments

RECOVER = load_spec(EXIT_LETTER.replace("assume G F open(d1)",
                                        "assume forall d in doors: G (!open(d) -> X open(d))")
                    .replace("task alpha: F at(beta)\n", "").replace("FLOOR_TASK", "F at(beta)"),
                    "recover.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(6)]
                         + [("admissible", s) for s in range(6)])
def test_simulated_environments_meet_a_door_recovery_assumption(env, seed):
    """Part 4: with ``G (!open(d) -> X open(d))`` a closed door is open at the next step. At
    3e924b3 ``random`` keeps d1 closed for several steps on seeds 1 and 3 and ``admissible``
    on every seed (both are hard-wired to ``G F open(d)``)."""
    result = run_mission(RECOVER, env=env, seed=seed, steps=80)
    xs = [x for x, _ in result.controller.play]
    for k in range(len(xs) - 1):
        assert "open_d1" in xs[k] or "open_d1" in xs[k + 1], f"d1 closed at steps {k} and {k + 1}"
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"


@pytest.mark.parametrize("seed", range(5))
def test_the_admissible_environment_meets_a_joint_liveness_assumption(seed):
    """Part 4: ``G F (open(d1) & open(d2))`` asks both doors open together, which the floor task
    of the gate spec needs to enter beta. At 3e924b3 ``admissible`` opens each door on its own
    phase; on seeds 0, 1, 3, 4 they are never open together and the run is RUNNING at the
    step limit with ``monitors: ok``."""
    result = run_mission(GATE, env="admissible", seed=seed, steps=200)
    xs = [x for x, _ in result.controller.play]
    assert any({"open_d1", "open_d2"} <= x for x in xs)
    assert result.monitors.ok, result.monitors.line()
    assert result.verdict_line == "verdict: DONE"
    for k in entries(result, "f1.alpha", "f1.beta"):
        assert door_open(result, k, "d2")


# --------------------------------------------------------------------------- entering a context

# The only way up lands in up.ward, which the task of floor up forbids: the mission cannot be
# met under the whole reading (the first letter of floor up's local play is in the ward).
STAIR_INTO_WARD = load_spec('''spec stair_into_ward
world w {
  floor ground {
    map """
      ########
      #h@1ss^#
      ########
    """
    legend {
      h = room hall
      s = room stairs
      1 = door d1
      ^ = stair st in stairs
      @ = start in hall
    }
  }
  floor up {
    map """
      ########
      #^ww2tt#
      ########
    """
    legend {
      w = room ward
      t = room top
      2 = door d2
      ^ = stair st in ward
    }
  }
}
assume forall d in doors: G F open(d)
task w: F at(up)
task up: G !at(ward)
''', "stair_into_ward.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(3)]
                         + [("admissible", s) for s in range(3)])
def test_the_robot_does_not_take_a_stair_into_a_room_the_next_floor_forbids(env, seed):
    """Part 3, found by the random worlds: the gate lets the robot change floors whenever the
    building layer answers ``up``, although floor up's own task is violated by the first letter
    of its local play (at(ward)). At 6fb897e..3a587fb the robot takes the stair into the ward,
    the run ends ``STUCK (layer 1, context up: ... unrealizable)`` and ``monitors: FAILED
    (thm:SoundnessRecursivePlay, ...)``. Expected: the robot never stands in the ward and the
    run ends STUCK with a reason (the mission is unrealizable), monitors ok."""
    result = run_mission(STAIR_INTO_WARD, env=env, seed=seed, steps=120)
    assert "up.ward" not in rooms_of_play(result), room_sequence(result)
    assert result.verdict_line.startswith("verdict: STUCK ("), result.verdict_line
    assert result.monitors.ok, result.monitors.line()


START_VIOLATES = load_spec(EXIT_LETTER.replace("task alpha: F at(beta)\n", "")
                           .replace("FLOOR_TASK", "F at(beta) & G !at(alpha)"), "start.hrs")


def test_a_task_the_start_letter_violates_is_reported_unrealizable_not_unsound():
    """Found by the random worlds: floor f1's task ``G !at(alpha)`` is false at time 0 (the
    robot starts in alpha), so nothing the controller does can meet it; the honest result is
    STUCK (layer 1, unrealizable) at step 0, and no theorem is violated by the controller. At
    3a587fb the verdict is right but ``monitors: FAILED (thm:SoundnessRecursivePlay, step 0 ...)``."""
    result = run_mission(START_VIOLATES, env="random", seed=0, steps=40)
    assert result.steps == 0
    assert result.verdict_line.startswith("verdict: STUCK (layer 1, context f1"), result.verdict_line
    assert stuck_cause(result) == "unrealizable"
    assert result.monitors.ok, result.monitors.line()


# --------------------------------------------------------------------------- livelocks

# alpha | beta | gamma in a row; d2 (beta|gamma) is assumed to reopen at the next step.
RECOVER_EXIT = load_spec('''spec recover_exit
world w {
  floor f1 {
    map """
      ############
      #a@a1bb2ccc#
      ############
    """
    legend {
      a = room alpha
      b = room beta
      c = room gamma
      1 = door d1
      2 = door d2
      @ = start in alpha
    }
  }
}
assume G F open(d1)
assume G (!open(d2) -> X open(d2))
task f1: F at(gamma)
task w: true
''', "recover_exit.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(6)]
                         + [("admissible", s) for s in range(6)])
def test_a_door_that_always_reopens_is_passed(env, seed):
    """Found by the random worlds (issue 14, part 6: no run of an assumption-satisfying
    environment against a realizable mission may end neither DONE nor STUCK). At 0a016a5 the
    robot enters beta next to d1 and waits there for good on admissible seeds 0, 2, 5 and random
    seeds 1, 4 (``RUNNING (step limit)``, every layer realizable): the first letter of beta's
    local play has its doors restricted to alpha's, so beta's room game reads d2 as closed
    there (in every failing run d2 was open at the entry step and is closed at the next one);
    then, with d2 closed at the next step too, the assumption automaton of
    ``G (!open(d2) -> X open(d2))`` sees it broken, and from then on any move of the room
    strategy wins (the environment has lost), so it waits. With ``G F open(d2)`` every seed
    ends DONE."""
    result = run_mission(RECOVER_EXIT, env=env, seed=seed, steps=300)
    assert result.verdict_line == "verdict: DONE", (result.verdict_line, room_sequence(result))
    assert result.monitors.ok, result.monitors.line()
    xs = [x for x, _ in result.controller.play]
    assert all("open_d2" in a or "open_d2" in b for a, b in zip(xs, xs[1:]))


# The box is upstairs, in the room after the landing, but floor up may be entered (at the
# landing) only with the box in hand: the mission cannot be met, and waiting changes nothing.
BOX_UPSTAIRS = load_spec('''spec box_upstairs
world w {
  floor ground {
    map """
      ########
      #h@1ss^#
      ########
    """
    legend {
      h = room hall
      s = room stairs
      1 = door d1
      ^ = stair st in stairs
      @ = start in hall
    }
  }
  floor up {
    map """
      ########
      #^aa2bB#
      ########
    """
    legend {
      a = room landing
      b = room store
      2 = door d2
      ^ = stair st in landing
      B = item box in store
    }
  }
}
assume forall d in doors: G F open(d)
task w: F at(up)
task up: G (at(landing) -> holding(box))
''', "box_upstairs.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(3)]
                         + [("admissible", s) for s in range(3)])
def test_an_entry_refused_for_good_ends_stuck_not_running(env, seed):
    """Found by the random worlds at f4406af (the gate refuses an entry whose first letter the
    entered context's task rejects): the first letter of floor up's play would be at(landing)
    without the box, and ``holding(box)`` is an observed (environment) atom of the floor layer,
    so the refusal looks temporary; but only the robot picks the box up, and the box is behind
    the refused entry. The robot waits at the stair for good: ``RUNNING (step limit)`` with
    every layer realizable. Expected: STUCK with a reason (issue 14, part 6: an
    assumption-satisfying environment, and the play ends neither DONE nor STUCK)."""
    result = run_mission(BOX_UPSTAIRS, env=env, seed=seed, steps=200)
    assert "up.landing" not in rooms_of_play(result), room_sequence(result)
    assert result.verdict_line.startswith("verdict: STUCK ("), result.verdict_line
    assert result.monitors.ok, result.monitors.line()


# --------------------------------------------------------------------------- broken assumptions


def _said(result) -> str:
    """Everything ``hrspec run`` prints about the run's outcome: verdict and monitors lines."""
    return result.verdict_line + "\n" + result.monitors.line()


def test_a_scripted_environment_that_breaks_the_assumption_is_named():
    """Part 4: d1 closed at steps 0..5 breaks ``G (!open(d1) -> X open(d1))`` (recover.hrs:18)
    at step 1. At 3e924b3 and still at 6842a04 the run says ``verdict: DONE``, ``monitors: ok``."""
    result = run_mission(RECOVER, env="script", script=[ScriptEvent("d1", False, 0, 5)], steps=50)
    said = _said(result)
    assert "recover.hrs:18" in said, said
    assert re.search(r"step [01]\b", said), said


def test_spiteful_doors_are_named_instead_of_running():
    """Part 4: spiteful keeps every door shut, which breaks ``G F (open(d1) & open(d2))``
    (gate.hrs:20); the verdict says so instead of RUNNING. At 3e924b3 and still at 6842a04:
    ``verdict: RUNNING (step limit)``, ``monitors: ok``."""
    result = run_mission(GATE, env="spiteful", steps=50)
    assert not result.verdict_line.startswith("verdict: RUNNING"), result.verdict_line
    assert "gate.hrs:20" in _said(result), _said(result)


# Floor up may be entered at the landing only while d2 is seen open, but the robot arrives by
# the stair from another floor, where it sees none of up's doors: no entry letter can ever show
# d2 open.
DOOR_UPSTAIRS = load_spec(BOX_UPSTAIRS.spec.text.replace("spec box_upstairs", "spec door_upstairs")
                          .replace("#^aa2bB#", "#^aa2bb#").replace("      B = item box in store\n", "")
                          .replace("task up: G (at(landing) -> holding(box))",
                                   "task up: G (at(landing) -> open(d2))"), "door_upstairs.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(3)]
                         + [("admissible", s) for s in range(3)])
def test_an_entry_no_letter_can_open_ends_stuck_not_running(env, seed):
    """Found by the random worlds at 614887d (worlds 5103, 5118, 5202, 5234 of the sweep's
    generator): 6b4dc4f ends STUCK an entry refused for good when what the task rejects is the
    robot's own doing (at, holding), but here it is a door atom: the refusal looks temporary,
    yet the first letter of a floor entered by a stair observes no door of that floor, so
    ``open(d2)`` never holds there. The robot waits at the stair: ``RUNNING (step limit)``.
    Expected: STUCK with a reason, the landing never entered."""
    result = run_mission(DOOR_UPSTAIRS, env=env, seed=seed, steps=200)
    assert "up.landing" not in rooms_of_play(result), room_sequence(result)
    assert result.verdict_line.startswith("verdict: STUCK ("), result.verdict_line
    assert result.monitors.ok, result.monitors.line()


# --------------------------------------------------------------------------- steps inside a room

# beta (start) | gamma, whose stair is three cells from d2; the floor task asks d1 (a door of
# beta, not of gamma) open when the robot enters gamma, which the joint assumption allows.
CROSS_TO_STAIR = load_spec('''spec cross_to_stair
world w {
  floor ground {
    map """
      ############
      #aa1b@2ccc^#
      ############
    """
    legend {
      a = room alpha
      b = room beta
      c = room gamma
      1 = door d1
      2 = door d2
      ^ = stair st in gamma
      @ = start in beta
    }
  }
  floor up {
    map """
      #####
      #^tt#
      #####
    """
    legend {
      t = room top
      ^ = stair st in top
    }
  }
}
assume forall d in doors: G F open(d)
assume G F (open(d1) & open(d2))
task w: F at(up)
task ground: G (at(gamma) -> open(d1))
''', "cross_to_stair.hrs")


@pytest.mark.parametrize("env,seed", [("random", s) for s in range(3)]
                         + [("admissible", s) for s in range(3)])
def test_walking_inside_a_room_adds_no_letter_to_the_floor_play(env, seed):
    """Found by the random worlds (issue 14, part 3: a task is judged on the local play of its
    context). Floor ground's local play has a letter per room change only: [beta, gamma
    (entered while d1 and d2 are seen open), exit letter up.top], which meets ``G (at(gamma) ->
    open(d1))``. At 54a5b48 the robot enters gamma as it should, and then, while it walks the
    three cells to the stair, the floor game reads each step in gamma as a letter of its own
    (a stay move, observing gamma's doors, where d1 is not seen), finds its task lost and the run
    ends ``STUCK (layer 1, context ground: no move keeps the local specification possible (the
    layers above did not allow the robot's move))`` with cause ``system`` on every seed, although
    no layer refused anything (fixed in 26940f6). At 3e924b3 the runs end DONE, but the robot
    enters gamma with d1 closed on random seed 1 and admissible seeds 0, 1 (part 1). Expected:
    DONE, gamma entered only with d1 open."""
    result = run_mission(CROSS_TO_STAIR, env=env, seed=seed, steps=200)
    for k in entries(result, "ground.beta", "ground.gamma"):
        assert door_open(result, k, "d1")
    assert result.verdict_line == "verdict: DONE", result.verdict_line
    assert room_sequence(result)[-1] == "up.top"
    assert result.monitors.ok, result.monitors.line()
