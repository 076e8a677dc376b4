"""The runtime monitors (hrspec.controller.monitors) can fail, each with the right theorem.

Plays are built by hand on a one-floor world, gamma | alpha | beta in a row:

    ###########
    #gg2a@a1bb#      d2 joins gamma (1,2) and alpha (1,4); d1 joins alpha (1,6) and beta (1,8)
    #gg#aaa#bb#
    ###########

Each test says in the spec's own words why the play violates (or meets) the theorem; the
expected theorem and step are read off the play, never taken from the code under test.
"""

from __future__ import annotations

import ast
import dataclasses
import functools
import itertools
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from hrspec.controller.algorithm import LayerStatus, StepRecord
from hrspec.controller.monitors import MonitorReport, check_play
from hrspec.controller.run import run_mission
from hrspec.world import WorldLayering
from hrspec.hierarchy.plays import alpha_s_up
from hrspec.world import load_reference_spec, load_spec, pose_moves
from hrspec.world.model import Cell, Pose
from tests.oracles.semantics import ltlf_holds

MAP = '''spec mon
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
'''

SOUND, LEMMA_A = "thm:SoundnessRecursivePlay", "lem:SoundnessRecursivePlay:A"
FINITE, STUCK = "thm:FiniteWinningPlays", "thm:GotStuck"


@functools.cache
def spec(*tasks: str):
    return load_spec(MAP + "\n".join(tasks) + "\n", "mon.hrs")


def P(row: int, col: int, *held: str) -> Pose:
    return Pose(Cell("f1", row, col), frozenset(held))


def X(*doors: str) -> frozenset[str]:
    return frozenset(f"open_{d}" for d in doors)


START, A_WEST, A_EAST = P(1, 5), P(1, 4), P(1, 6)   # alpha
B_WEST, G_EAST = P(1, 8), P(1, 2)                   # beta, gamma


def check(s, play, verdict="RUNNING", **kw) -> MonitorReport:
    return check_play(s, WorldLayering(s.world), play, verdict, **kw)


def records_for(s, play, *, end=None, answers=None, realizable=None, targets=None):
    """Step records of ``play`` in which every layer answered the move actually played.

    ``answers`` maps (step, layer) to a different recorded answer, ``realizable`` and
    ``targets`` map (step, layer) to those fields. ``end`` adds a last record without a move
    whose layers have the given ``stuck`` flags (a dict layer -> bool).
    """
    lay = WorldLayering(s.world)
    answers, realizable, targets = answers or {}, realizable or {}, targets or {}
    out = []
    steps = len(play) - 1 + (end is not None)
    for k in range(steps):
        y = play[k][1]
        y_next = play[k + 1][1] if k + 1 < len(play) else None
        layers = []
        for l in (2, 1, 0):
            context = None if l == 2 else alpha_s_up(lay, l + 1, y)
            answer = alpha_s_up(lay, l, y_next) if y_next is not None else None
            stuck = bool(end and end.get(l)) if y_next is None else False
            layers.append(LayerStatus(l, context, alpha_s_up(lay, l, y), targets.get((k, l)), 1,
                                      False, False, False, stuck, False,
                                      answers.get((k, l), answer), realizable.get((k, l), True)))
        out.append(StepRecord(k, play[k + 1][0] if y_next is not None else X(), y_next,
                              tuple(layers), 0.0, 0.0))
    return out


def fails(report: MonitorReport, theorem: str, step: int | None = None, *words: str) -> None:
    assert not report.ok, "the monitors accepted a play that violates " + theorem
    assert report.theorem == theorem, report.line()
    if step is not None:
        assert report.step == step, report.line()
    for w in words:
        assert w in report.detail, report.line()


# ---------------------------------------------------------------- the exit letter never counts

def test_finished_room_play_is_judged_without_its_exit_letter():
    # alpha's task wants d2 open at some point; d2 opens only in the exit letter into beta.
    s = spec("task alpha: F open(d2)")
    play = [(X(), START), (X("d1"), A_EAST), (X("d1", "d2"), B_WEST), (X(), B_WEST)]
    for semantics in ("whole", "prefix"):
        fails(check(s, play, semantics=semantics), SOUND, 2,
              "f1.alpha", "F open(d2)", "mon.hrs:21", "exit letter")
    # The same play with d2 seen open inside alpha is correct.
    good = [(X(), START), (X("d1", "d2"), A_EAST), (X("d1", "d2"), B_WEST), (X(), B_WEST)]
    assert check(s, good).ok and check(s, good, semantics="prefix").ok


def test_a_room_task_about_the_next_room_is_never_met_by_leaving():
    s = spec("task alpha: F at(beta)")
    play = [(X(), START), (X("d1"), A_EAST), (X("d1"), B_WEST)]
    fails(check(s, play), SOUND, 2, "f1.alpha -> f1.beta", "F at(beta)")


# ---------------------------------------------------------------- safety tasks, whole vs prefix

def test_floor_safety_task_fails_when_the_robot_enters_the_room():
    # task f1: G !at(gamma), and the robot walks into gamma at step 2.
    s = spec("task f1: G !at(gamma)")
    play = [(X("d2"), START), (X("d2"), A_WEST), (X("d2"), G_EAST), (X(), G_EAST)]
    fails(check(s, play), SOUND, 2, "room layer, floor f1", "G !at(gamma)")
    # Under the paper's prefix reading the first letter already satisfies the task.
    assert check(s, play, semantics="prefix").ok
    # Walking into beta instead is fine under both readings.
    other = [(X("d1"), START), (X("d1"), A_EAST), (X("d1"), B_WEST)]
    assert check(s, other).ok and check(s, other, semantics="prefix").ok


def test_room_safety_task_is_checked_on_the_whole_inside_part():
    # alpha: G !open(d1); d1 opens at step 1, the robot then leaves by d2 into gamma.
    s = spec("task alpha: G !open(d1)")
    play = [(X(), START), (X("d1"), A_WEST), (X("d2"), G_EAST), (X(), G_EAST)]
    fails(check(s, play), SOUND, 1, "f1.alpha -> f1.gamma", "G !open(d1)")
    assert check(s, play, semantics="prefix").ok
    # The current (unfinished) play: the same violation while the robot is still in alpha.
    fails(check(s, play[:2]), SOUND, 1, "cell layer, room f1.alpha")
    # d1 opening only in the exit letter into beta does not count.
    out_by_d1 = [(X(), START), (X(), A_EAST), (X("d1"), B_WEST)]
    assert check(s, out_by_d1).ok


def test_a_task_hopeless_from_the_initial_letter_needs_stuck_at_step_0():
    # alpha: G open(d1), and d1 is shut in the initial letter: no controller can help that,
    # so stopping at once (UnReal at step 0) is correct; moving on is not.
    s = spec("task alpha: G open(d1)")
    start = [(X(), START)]
    records = records_for(s, start, end={0: True}, realizable={(0, 0): False})
    assert check(s, start, "STUCK", records=records, stuck=(0, "f1.alpha", "unrealizable")).ok
    fails(check(s, start + [(X("d1"), A_EAST)]), SOUND, 0, "initial letter")


def test_entering_a_context_whose_task_is_already_lost_fails():
    # gamma: G !open(d2), but the robot can only enter gamma through d2, seen open on entry.
    s = spec("task gamma: G !open(d2)")
    play = [(X("d2"), START), (X("d2"), A_WEST), (X("d2"), G_EAST)]
    fails(check(s, play), SOUND, 2, "f1.gamma", "first letter", "entered at step 2")


# ---------------------------------------------------------------- lem:SoundnessRecursivePlay:A

def test_a_room_change_must_be_the_room_layers_own_answer():
    s = spec()
    play = [(X("d1"), START), (X("d1"), A_EAST), (X("d1"), B_WEST), (X("d1"), B_WEST)]
    assert check(s, play, records=records_for(s, play)).ok
    # At step 1 the room layer answered "stay in alpha", yet the robot entered beta.
    stay = records_for(s, play, answers={(1, 1): "f1.alpha"})
    fails(check(s, play, records=stay), LEMMA_A, 1, "f1.alpha to f1.beta", "stay")
    other = records_for(s, play, answers={(1, 1): "f1.gamma"})
    fails(check(s, play, records=other), LEMMA_A, 1, "answered f1.gamma")
    none = records_for(s, play, answers={(1, 1): None})
    fails(check(s, play, records=none), LEMMA_A, 1, "no move")
    # Answers at steps without a room change are not constrained by the lemma.
    assert check(s, play, records=records_for(s, play, answers={(0, 1): "f1.gamma"})).ok


def test_a_floor_change_must_be_the_floor_layers_own_answer():
    s = load_reference_spec()
    result = run_mission(s, env="script", script=())   # every door open all the time
    play, records = result.controller.play, list(result.records)
    lay = WorldLayering(s.world)
    verdict = result.controller.finished or "RUNNING"
    assert check_play(s, lay, play, verdict, records=records, admissible=True).ok
    k = next(k for k in range(len(play) - 1)
             if alpha_s_up(lay, 2, play[k][1]) != alpha_s_up(lay, 2, play[k + 1][1]))
    floor_before = alpha_s_up(lay, 2, play[k][1])
    top = records[k].layers[0]
    assert top.layer == 2
    records[k] = dataclasses.replace(records[k], layers=(dataclasses.replace(top, answer=floor_before),)
                                     + records[k].layers[1:])
    fails(check_play(s, lay, play, verdict, records=records, admissible=True), LEMMA_A, k,
          "floor layer")


# ---------------------------------------------------------------- thm:FiniteWinningPlays

def test_done_with_a_task_not_met_fails_against_an_admissible_environment():
    s = spec("task alpha: F open(d2)")
    play = [(X(), START), (X(), A_EAST), (X(), START)]
    fails(check(s, play, "DONE", admissible=True), FINITE, 2, "f1.alpha", "F open(d2)")
    assert check(s, play, "DONE", admissible=False).ok   # no guarantee otherwise
    met = [(X(), START), (X("d2"), A_EAST), (X(), START)]
    assert check(s, met, "DONE", admissible=True).ok
    # Under the prefix reading a non-empty prefix suffices; under the whole reading the
    # whole play must be in the task.
    s2 = spec("task alpha: G !open(d1) & F open(d2)")
    late = [(X("d2"), START), (X("d1"), A_EAST)]
    fails(check(s2, late, "DONE", admissible=True), SOUND, 1)
    assert check(s2, late, "DONE", admissible=True, semantics="prefix").ok


def test_a_truncated_real_play_is_not_done():
    s = load_reference_spec()
    result = run_mission(s, env="script", script=())   # every door open all the time
    assert result.controller.finished == "DONE", result.verdict_line
    play = result.controller.play
    lay = WorldLayering(s.world)
    # Cut the play when the robot is on f2 for the first time: the building task
    # F (at(f2) & F at(f1)) is not met yet.
    k = next(k for k, (_, y) in enumerate(play) if y.cell.floor == "f2")
    report = check_play(s, lay, play[:k + 1], "DONE", admissible=True)
    fails(report, FINITE, k)
    assert check_play(s, lay, play[:k + 1], "RUNNING", admissible=True).ok


# ---------------------------------------------------------------- thm:GotStuck

def stuck_play(s, flags, stuck, *, realizable=None, targets=None, verdict="STUCK", play=None):
    play = play or [(X(), START)]
    records = records_for(s, play, end=flags, realizable=realizable, targets=targets)
    return check(s, play, verdict, records=records, stuck=stuck)


def test_stuck_is_reported_at_the_topmost_layer_without_a_move():
    s = spec()
    assert stuck_play(s, {0: True}, (0, "f1.alpha", "system")).ok
    assert stuck_play(s, {1: True, 0: True}, (1, "f1", "system")).ok
    assert stuck_play(s, {0: True}, (0, "f1.alpha")).ok          # the old 2-tuple, no cause
    fails(stuck_play(s, {0: True}, (1, "f1", "system")), STUCK, 0, "topmost")
    fails(stuck_play(s, {1: True, 0: True}, (0, "f1.alpha", "system")), STUCK, 0, "room layer")
    fails(stuck_play(s, {1: True}, (1, "f1", "system")), STUCK, 0, "below")
    fails(stuck_play(s, {}, (0, "f1.alpha", "system")), STUCK, 0, "no layer")


def test_stuck_is_reported_in_the_context_the_play_is_in():
    s = spec()
    fails(stuck_play(s, {0: True}, (0, "f1.beta", "system")), STUCK, 0, "f1.beta", "f1.alpha")
    fails(stuck_play(s, {0: True}, (0, "f1.beta")), STUCK, 0)


def test_stuck_cause_must_agree_with_the_records():
    s = spec()
    # "unrealizable": the strategy did not win from the history at the last step.
    assert stuck_play(s, {0: True}, (0, "f1.alpha", "unrealizable"),
                      realizable={(0, 0): False}).ok
    fails(stuck_play(s, {0: True}, (0, "f1.alpha", "unrealizable")), STUCK, 0, "unrealizable")
    # "environment": the same layer, context and target were winning one step earlier.
    two = [(X(), START), (X(), A_EAST)]
    tgt = {(0, 0): "f1.beta", (1, 0): "f1.beta"}
    assert stuck_play(s, {0: True}, (0, "f1.alpha", "environment"), play=two, targets=tgt).ok
    fails(stuck_play(s, {0: True}, (0, "f1.alpha", "environment")), STUCK, 0, "first step")
    fails(stuck_play(s, {0: True}, (0, "f1.alpha", "environment"), play=two,
                     targets={(0, 0): "f1.gamma", (1, 0): "f1.beta"}), STUCK, 1, "environment")
    fails(stuck_play(s, {0: True}, (0, "f1.alpha", "environment"), play=two, targets=tgt,
                     realizable={(0, 0): False}), STUCK, 1, "environment")
    # A context change at the previous step: not the same local game.
    moved = [(X("d1"), A_EAST), (X("d1"), B_WEST)]
    fails(stuck_play(s, {0: True}, (0, "f1.beta", "environment"), play=moved), STUCK, 1)
    fails(stuck_play(s, {0: True}, (0, "f1.alpha", "nobody")), STUCK, 0, "unknown cause")


def test_a_play_that_ended_without_done_ended_stuck():
    s = spec()
    fails(stuck_play(s, {0: True}, None, verdict="RUNNING"), STUCK, 0, "RUNNING")
    fails(check(s, [(X(), START)], "STUCK"), STUCK, 0, "without a layer")
    play = [(X(), START), (X(), A_EAST)]
    fails(check(s, play, "STUCK", records=records_for(s, play), stuck=(0, "f1.alpha", "system")),
          STUCK, 1, "did not end")


def test_a_real_stuck_run_passes_and_a_wrong_cause_fails():
    # F at(beta) in alpha is unrealizable: only the exit letter is in beta.
    s = spec("task alpha: F at(beta)")
    result = run_mission(s, env="random", seed=0, steps=30)
    assert result.verdict_line.startswith("verdict: STUCK (layer 0, context f1.alpha")
    layer, context, _, cause = result.controller.stuck_at
    assert cause == "unrealizable"
    lay, play, records = WorldLayering(s.world), result.controller.play, result.records
    assert check_play(s, lay, play, "STUCK", records=records, stuck=(layer, context, cause)).ok
    assert result.monitors.ok
    for wrong in ((layer, context, "environment"), (layer + 1, "f1", cause), (layer, "f1.beta", cause)):
        fails(check_play(s, lay, play, "STUCK", records=records, stuck=wrong), STUCK)


# ---------------------------------------------------------------- the real controller

@pytest.mark.parametrize("env", ["random", "admissible", "spiteful"])
@pytest.mark.parametrize("semantics", ["whole", "prefix"])
def test_the_controller_passes_its_monitors_on_the_bundled_building(env, semantics):
    s = load_reference_spec()
    lay = WorldLayering(s.world)
    for seed in range(3):
        result = run_mission(s, env=env, seed=seed, steps=300, semantics=semantics)
        verdict = result.controller.finished or "RUNNING"
        stuck = result.controller.stuck_at
        report = check_play(s, lay, result.controller.play, verdict, records=result.records,
                            admissible=env != "spiteful", semantics=semantics,
                            stuck=(stuck[0], stuck[1], stuck[3]) if stuck else None)
        assert report.ok, report.line()
        assert result.monitors.ok, result.monitors.line()


# ---------------------------------------------------------------- random plays against an oracle
#
# The oracle cuts the play into rooms itself (no hrspec.hierarchy.plays) and reads each task
# with the reference semantics of tests/oracles; "can still be met" is decided by trying every
# continuation of up to three letters, enough for the tasks below.

ROOM_TASKS = ["F open(d2)", "G !open(d1)", "!open(d1) U open(d2)", "G (open(d1) -> WX open(d2))"]
FLOOR_TASKS = ["G !at(gamma)", "F at(beta)", "!at(beta) U at(gamma)", "true"]
ROOM_OF = {(r, c): room for room, cells in
           {"f1.gamma": [(1, 1), (1, 2), (2, 1), (2, 2)],
            "f1.alpha": [(1, 4), (1, 5), (1, 6), (2, 4), (2, 5), (2, 6)],
            "f1.beta": [(1, 8), (1, 9), (2, 8), (2, 9)]}.items() for r, c in cells}
DOORS_OF = {"f1.gamma": {"d2"}, "f1.alpha": {"d1", "d2"}, "f1.beta": {"d1"}}


def _room(y: Pose) -> str:
    return ROOM_OF[(y.cell.row, y.cell.col)]


def _oracle_pieces(play):
    """(layer, context, letters, finished) of every local play, by hand for this world."""
    rooms = [_room(y) for _, y in play]
    out = []
    start = 0
    for t in range(1, len(play) + 1):
        if t == len(play) or rooms[t] != rooms[start]:
            room = rooms[start]
            letters = []
            for k in range(start, min(t + 1, len(play))):
                # each letter read with the room's own doors (the first one too; the exit
                # letter was decided in this room)
                seen = DOORS_OF[room]
                opened = {f"open_{d}" for d in seen if f"open_{d}" in play[k][0]}
                letters.append(frozenset(opened | {"at_" + rooms[k].replace(".", "_"),
                                                   "at_f1"}))
            out.append((0, room, letters, t < len(play)))
            start = t
    floor = []
    for k in range(len(play)):
        if k == 0 or rooms[k] != rooms[k - 1]:
            before = rooms[k - 1] if k > 0 else rooms[0]
            obs = {f"open_{d}" if f"open_{d}" in play[k][0] else f"closed_{d}"
                   for d in DOORS_OF[before]}
            floor.append(frozenset(obs | {"at_" + rooms[k].replace(".", "_"), "at_f1"}))
    out.append((1, "f1", floor, False))
    return out


def _met(f, word, semantics):
    if semantics == "prefix":
        return any(ltlf_holds(f, word[:n]) for n in range(1, len(word) + 1))
    return ltlf_holds(f, word)


def _extendable(f, word, semantics):
    if semantics == "prefix" and _met(f, word, semantics):
        return True
    from hrspec.logic.ast import atoms_of
    names = sorted(atoms_of(f))
    alphabet = [frozenset(c) for r in range(len(names) + 1) for c in itertools.combinations(names, r)]
    return any(ltlf_holds(f, tuple(word) + v) for n in range(4)
               for v in itertools.product(alphabet, repeat=n))


@st.composite
def random_plays(draw):
    y = START
    play = [(frozenset(), y)]
    for _ in range(draw(st.integers(0, 16))):
        x = frozenset(f"open_{d}" for d in draw(st.sets(st.sampled_from(["d1", "d2"]))))
        moves = pose_moves(spec().world, x, y)
        crossing = [m for m in moves if _room(m) != _room(y)]
        if crossing and draw(st.booleans()):  # through a door half the time it is possible
            y = draw(st.sampled_from(crossing))
        else:
            y = moves[draw(st.integers(0, len(moves) - 1))]
        play.append((x, y))
    return play


@pytest.mark.slow
@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(random_plays(), st.sampled_from(ROOM_TASKS), st.sampled_from(FLOOR_TASKS),
       st.sampled_from(["whole", "prefix"]), st.booleans())
def test_random_plays_are_judged_like_the_oracle(play, room_task, floor_task, semantics, done):
    s = spec(f"task alpha: {room_task}", f"task f1: {floor_task}")
    wrong = False
    for _layer, context, letters, finished in _oracle_pieces(play):
        f = s.task(context)
        if finished:
            wrong |= not _met(f, letters[:-1], semantics)
        elif not _extendable(f, letters, semantics):
            wrong = True
        elif done:
            wrong |= not _met(f, letters, semantics)
    report = check(s, play, "DONE" if done else "RUNNING", admissible=True, semantics=semantics)
    assert report.ok == (not wrong), report.line()
    if not report.ok:
        assert report.theorem in (SOUND, FINITE)


# ---------------------------------------------------------------- inputs and independence

def test_inconsistent_inputs_are_rejected():
    s = spec()
    play = [(X(), START), (X(), A_EAST)]
    with pytest.raises(ValueError, match="verdict"):
        check(s, play, "FINISHED")
    with pytest.raises(ValueError, match="semantics"):
        check(s, play, semantics="suffix")
    with pytest.raises(ValueError, match="move"):
        check(s, play, records=records_for(s, [(X(), START), (X(), A_WEST)]))
    with pytest.raises(ValueError, match="empty"):
        check(s, [])


def test_report_line():
    assert MonitorReport(True).line() == "monitors: ok"
    line = MonitorReport(False, SOUND, 3, "why").line()
    assert line == f"monitors: FAILED ({SOUND}, step 3: why)"
    with pytest.raises(ValueError):
        MonitorReport(False)


@pytest.mark.parametrize("module", ["hrspec/controller/monitors.py", "hrspec/logic/evaluate.py"])
def test_monitors_do_not_import_the_code_they_check(module):
    root = Path(__file__).resolve().parents[2]
    tree = ast.parse((root / module).read_text(encoding="utf-8"))
    imported = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module:
            imported.add(node.module)
        elif isinstance(node, ast.Import):
            imported.update(a.name for a in node.names)
    forbidden = ("hrspec.translators", "hrspec.hierarchy.specs", "hrspec.automata", "dd")
    for name in imported:
        assert not any(name == f or name.startswith(f + ".") for f in forbidden), name
