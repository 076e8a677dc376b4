"""The assumption monitor names the assumption a scripted or spiteful environment broke, the
doors and the step (issue 14, part 4).

Expected verdicts come from the reference LTL semantics (``tests/oracles/semantics.py``) on the
environment's whole word, which the tests rebuild from the script events themselves.
"""

from __future__ import annotations

from itertools import product
from math import gcd

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.controller.environments import (FOREVER, Environment, ScriptEnv, ScriptEvent,
                                            SpitefulEnv, make_environment, parse_script)
from hrspec.logic import ast as A
from hrspec.world import load_spec
from tests.oracles.semantics import ltl_holds_lasso
from tests.strategies import formulas, lassos

pytest.importorskip("hrspec.logic.evaluate")
from hrspec.controller.assumptions import (AssumptionReport, check_assumptions,  # noqa: E402
                                           holds_lasso3)

WORLD = '''spec doors
world w {
  floor f1 {
    map """
      #######
      #a@1bb#
      #2###3#
      #cc4gg#
      #######
    """
    legend {
      a = room a
      b = room b
      c = room c
      g = room g
      1 = door d1
      2 = door d2
      3 = door d3
      4 = door d4
      @ = start in a
    }
  }
}
ASSUME
task f1: F at(g)
'''
DOORS = ("d1", "d2", "d3", "d4")


def spec(assume: str):
    return load_spec(WORLD.replace("ASSUME", assume), "doors.hrs")


def line_of(s, needle: str) -> int:
    """1-based line of the spec text that contains ``needle``."""
    return next(n for n, text in enumerate(WORLD.replace("ASSUME", s).splitlines(), 1)
                if needle in text)


def atoms(xs):
    return [frozenset("open_" + d for d in x) for x in xs]


def play(env, steps: int):
    return atoms([env.initial()] + [env.next(k) for k in range(steps)])


def judge(assume: str, env, steps: int) -> AssumptionReport:
    return check_assumptions(spec(assume), play(env, steps), env)


# --------------------------------------------------------------------------- named violations

def test_spiteful_breaks_every_door_of_a_forall_recurrence_from_the_start():
    assume = "assume forall d in doors: G F open(d)"
    r = judge(assume, make_environment("spiteful", DOORS), 12)
    assert not r.ok and r.decided
    assert r.text == "forall d in doors: G F open(d)"
    assert (r.source, r.lineno, r.column) == ("doors.hrs", line_of(assume, "assume"), 1)
    assert r.doors == DOORS and r.step == 0
    assert r.line() == (f"assume forall d in doors: G F open(d) (doors.hrs:{r.lineno}): "
                        "d1, d2, d3, d4 stayed closed from step 0")


def test_the_assumption_of_the_one_closed_door_is_named():
    assume = "assume G F open(d1)\nassume G F open(d2)\nassume G F open(d3)"
    r = judge(assume, SpitefulEnv(DOORS, closed=["d2"]), 5)
    assert not r.ok
    assert (r.text, r.lineno, r.doors, r.step) == ("G F open(d2)", line_of(assume, "open(d2)"),
                                                   ("d2",), 0)
    assert r.detail == "d2 stayed closed from step 0"


@pytest.mark.parametrize("steps", [0, 2, 4, 30])
def test_a_scripted_recovery_violation_is_found_at_its_step_whatever_the_play_length(steps):
    """``close d2 during 3..5``: d2 is closed at 3 and 4, so ``G (!open(d2) -> X open(d2))``
    has no model once step 4 is played (the script's future is known before it happens)."""
    assume = "assume forall d in doors: G (!open(d) -> X open(d))"
    env = make_environment("script", DOORS, script=parse_script("close d2 during 3..5"))
    r = judge(assume, env, steps)
    assert not r.ok
    assert (r.text, r.step, r.doors) == ("forall d in doors: G (!open(d) -> X open(d))", 4,
                                         ("d2",))
    assert r.detail == "d2 closed at step 4"


def test_within_a_forall_the_door_that_broke_it_first_is_named():
    env = make_environment("script", DOORS,
                           script=parse_script("close d3 during 8..9\nclose d2 during 3..5"))
    r = judge("assume forall d in doors: G (!open(d) -> X open(d))", env, 12)
    assert (r.step, r.doors, r.detail) == (4, ("d2",), "d2 closed at step 4")


def test_a_door_left_open_forever_breaks_a_recurring_closure():
    env = make_environment("script", DOORS, script=parse_script("close d1 during 0..3"))
    r = judge("assume G F !open(d1)", env, 10)
    assert (r.ok, r.step, r.doors, r.detail) == (False, 4, ("d1",), "d1 stayed open from step 4")


def test_the_earliest_broken_assumption_is_reported_not_the_first_in_the_file():
    assume = "assume G F !open(d1)\nassume G (!open(d2) -> X open(d2))"
    env = make_environment("script", DOORS,
                           script=parse_script("close d1 during 0..9\nclose d2 during 3..5"))
    r = judge(assume, env, 20)
    assert (r.lineno, r.step, r.doors) == (line_of(assume, "open(d2)"), 4, ("d2",))


def test_two_doors_open_together_break_a_mutual_exclusion():
    env = make_environment("script", DOORS, script=parse_script("close d2 during 0..6"))
    r = judge("assume G (!open(d1) | !open(d2))", env, 3)
    assert (r.ok, r.step, r.doors, r.detail) == (False, 7, ("d1", "d2"), "d1, d2 open at step 7")


# --------------------------------------------------------------------------- kept assumptions

def test_a_script_that_keeps_the_assumption_is_not_reported():
    env = make_environment("script", DOORS, script=parse_script("close d2 during 3..3"))
    r = judge("assume forall d in doors: G (!open(d) -> X open(d))", env, 10)
    assert r.ok and r.decided and r.line() == "assumptions: ok"


def test_a_scenario_closing_a_door_for_the_whole_run_breaks_its_recurrence():
    assume = "assume forall d in doors: G F open(d)"
    scenario = "scenario shut {\n  env close d3\n  expect eventually at(g)\n}"
    s = spec(assume + "\n" + scenario)
    action = s.scenarios[0].env[0]
    assert (action.start, action.end) == (None, None)  # a scenario's "whole run"
    env = ScriptEnv(DOORS, [ScriptEvent("d3", False, 0, FOREVER), ScriptEvent("d1", False, 2, 4)])
    r = check_assumptions(s, play(env, 10), env)
    assert (r.ok, r.step, r.doors, r.detail) == (False, 0, ("d3",), "d3 stayed closed from step 0")


def test_a_long_closure_that_ends_after_the_play_is_not_a_violation():
    env = make_environment("script", DOORS, script=parse_script("close d1 during 0..1000"))
    r = judge("assume G F open(d1)", env, 40)
    assert r.ok and r.decided


@pytest.mark.parametrize("assume", [
    "assume forall d in doors: G F open(d)",
    "assume forall d in doors: G (!open(d) -> X open(d))",
    "assume G (!open(d1) | !open(d2)) & G F open(d1) & G F open(d2)"])
def test_driven_environments_are_not_reported(assume):
    s = spec(assume)
    adm = make_environment("admissible", DOORS, 3, assumptions=s.assumptions)
    r = check_assumptions(s, play(adm, 50), adm)
    assert r.ok and r.decided
    rnd = make_environment("random", DOORS, 3, assumptions=s.assumptions)
    r = check_assumptions(s, play(rnd, 50), rnd)
    assert r.ok and not r.decided
    assert r.line() == "assumptions: ok so far (the environment's future is not known)"


class Unknown(Environment):
    """Plays the given door sets, then keeps the last; its future is not known."""

    def __init__(self, letters):
        self.doors = DOORS
        self.letters = [frozenset(x) for x in letters]

    def initial(self):
        return self.letters[0]

    def next(self, k):
        return self.letters[min(k + 1, len(self.letters) - 1)]


def test_without_a_known_future_a_play_no_future_can_mend_is_still_reported():
    xs = [DOORS, DOORS, {"d1"}, {"d1"}, DOORS, DOORS]
    r = judge("assume forall d in doors: G (!open(d) -> X open(d))", Unknown(xs), 5)
    assert (r.ok, r.decided, r.step, r.doors) == (False, True, 3, ("d2", "d3", "d4"))
    r = judge("assume forall d in doors: G F open(d)", Unknown([{"d1"}]), 5)
    assert r.ok and not r.decided


def test_conjuncts_over_robot_atoms_are_left_undecided():
    r = judge("assume G (at(a) -> F open(d1))", make_environment("spiteful", DOORS), 5)
    assert r.ok and not r.decided and r.unchecked == 1
    assert "1 conjunct over the robot's atoms undecided" in r.line()


def robot_run(assume: str, env: str = "spiteful", steps: int = 12):
    """A real run of the spec and the monitor's report on it with the robot's poses."""
    from hrspec.controller.run import run_mission

    s = spec(assume)
    result = run_mission(s, env=env, steps=steps)
    environment = make_environment(env, DOORS, 0, assumptions=s.assumptions)
    xs = [x for x, _ in result.controller.play]
    for k in range(len(xs) - 1):
        environment.next(k)
    return result, check_assumptions(s, xs, environment, [y for _, y in result.controller.play])


def test_a_request_of_the_robot_the_environment_never_answers_is_named():
    """The robot starts in a; spiteful keeps d1 shut forever, so ``G (at(a) -> F open(d1))``
    fails whatever the robot does after step 0."""
    result, r = robot_run("assume G (at(a) -> F open(d1))")
    assert result.controller.play[0][1].cell.row == 1
    assert (r.ok, r.step, r.doors) == (False, 0, ("d1",))
    assert "whatever the robot does next" in r.detail


def test_a_request_the_robot_has_not_made_is_left_undecided():
    result, r = robot_run("assume G (at(g) -> F open(d1))")
    assert all(y.cell.row == 1 and y.cell.col <= 2 for _, y in result.controller.play)
    assert r.ok and not r.decided and r.unchecked == 1


def test_a_robot_conditioned_door_broken_in_the_play_is_named_without_a_known_future():
    """d1 shut while the robot stands in a breaks ``G (at(a) -> open(d1))`` at once, whatever
    either side does later."""
    s = spec("assume G (at(a) -> open(d1))")
    env = Unknown([{"d2"}] * 3)
    from hrspec.controller.run import run_mission

    poses = [y for _, y in run_mission(s, env="spiteful", steps=2).controller.play]
    r = check_assumptions(s, play(env, len(poses) - 1), env, poses)
    assert (r.ok, r.step, r.doors) == (False, 0, ("d1",))


def test_a_door_conditioned_on_the_robot_kept_is_not_reported():
    _, r = robot_run("assume G (at(a) -> !open(d1))")
    assert r.ok and r.decided and r.unchecked == 0


@settings(max_examples=200, deadline=None)
@given(f=formulas(("p", "r"), max_depth=3, logic="ltl"), word=lassos(("p", "r"), 4, 3),
       known=st.integers(0, 4), fill=lassos(("r",), 5, 3))
def test_the_three_valued_reading_is_sound_for_every_completion(f, word, known, fill):
    """Where ``holds_lasso3`` gives a value, every word that agrees on ``p`` everywhere and on
    ``r`` before ``known`` has that value (by the reference semantics); with nothing unknown
    it is the two-valued value."""
    prefix, loop = word
    unknown = frozenset({"r"})
    cut = [(x, frozenset()) if k < known else (x - unknown, unknown)
           for k, x in enumerate(prefix)]
    v = holds_lasso3(f, cut, [(x - unknown, unknown) for x in loop])
    exact = holds_lasso3(f, [(x, frozenset()) for x in prefix],
                         [(x, frozenset()) for x in loop])
    assert exact == ltl_holds_lasso(f, prefix, loop)
    if v is None:
        return
    # a completion: p from the word, r from the word before `known`, from `fill` after
    fpre, floop = fill
    length = max(len(prefix), known + len(fpre))
    period = len(loop) * len(floop) // gcd(len(loop), len(floop))

    def p_at(i):
        return prefix[i] if i < len(prefix) else loop[(i - len(prefix)) % len(loop)]

    def r_at(i):
        if i < known:
            return p_at(i) & unknown
        j = i - known
        return fpre[j] if j < len(fpre) else floop[(j - len(fpre)) % len(floop)]

    letters = [(p_at(i) - unknown) | r_at(i) for i in range(length + period)]
    assert ltl_holds_lasso(f, letters[:length], letters[length:]) == v



def test_a_report_of_a_broken_assumption_needs_its_position():
    with pytest.raises(ValueError):
        AssumptionReport(False, True, text="G F open(d1)", lineno=0, step=3)
    with pytest.raises(ValueError):
        AssumptionReport(False, False, text="G F open(d1)", lineno=2, step=3)


# --------------------------------------------------------------------------- against the oracle

FORMULAS = ["G F open(d1)", "G (!open(d1) -> X open(d1))", "G F (open(d1) & open(d2))",
            "G (!open(d1) | !open(d2))", "G F !open(d2)", "G (open(d1) -> X !open(d1))",
            "G (!open(d1) | !open(d2)) & G F open(d1) & G F open(d2)",
            "G (open(d1) -> X X !open(d1)) & G F open(d1)",
            "G F (open(d1) & X open(d1)) & G F !open(d1)"]


def script_word(events, doors):
    """The script's door sets, rebuilt from the events: a finite part then a constant loop."""
    def state(k):
        s = set(doors)
        for e in events:
            if e.first <= k <= e.last:
                (s.add if e.open else s.discard)(e.door)
        return frozenset(s)

    last = max((e.last for e in events), default=-1)
    return [state(k) for k in range(last + 1)], [state(last + 1)]


def extendable(f, prefix, doors) -> bool:
    letters = [frozenset("open_" + d for d, on in zip(doors, bits) if on)
               for bits in product((0, 1), repeat=len(doors))]
    loops = [lp for n in (1, 2, 3) for lp in product(letters, repeat=n)]
    return any(ltl_holds_lasso(f, prefix, list(lp)) for lp in loops)


events_st = st.lists(st.builds(lambda d, o, a, n: ScriptEvent(d, o, a, a + n),
                               st.sampled_from(["d1", "d2"]), st.booleans(), st.integers(0, 10),
                               st.integers(0, 4)), max_size=4)


@settings(max_examples=60, deadline=None)
@given(formula=st.sampled_from(FORMULAS), events=events_st, steps=st.integers(0, 16))
def test_script_verdicts_agree_with_the_reference_semantics(formula, events, steps):
    s = spec("assume " + formula)
    f = s.assumptions[0].formula
    env = ScriptEnv(DOORS, events)
    r = check_assumptions(s, play(env, steps), env)
    fin, loop = script_word(events, DOORS)
    full = atoms(fin) + atoms(loop)
    word = atoms(fin)
    assert r.ok == ltl_holds_lasso(f, word, atoms(loop))
    if r.ok:
        assert r.decided
        return
    reads = tuple(sorted({a[len("open_"):] for a in A.atoms_of(f)}))
    assert r.text == formula and set(r.doors) <= set(reads) and r.doors
    at = lambda k: full[min(k, len(full) - 1)]  # noqa: E731  (the loop is one letter)
    if "stayed" in r.detail:
        # the blamed doors kept one state from the step on, and not from the step before ...
        for d in r.doors:
            want = "open_" + d in atoms(loop)[0]
            assert f"stayed {'open' if want else 'closed'}" in r.detail
            assert all((("open_" + d) in at(k)) == want for k in range(r.step, len(full) + 2))
        if r.step > 0:
            assert any(("open_" + d in at(r.step - 1)) != ("open_" + d in at(r.step))
                       for d in r.doors)
        # ... and had they followed some short pattern instead, the assumption would hold
        keep = atoms(loop)[0] - {"open_" + d for d in r.doors}
        letters = [keep | {"open_" + d for d, on in zip(r.doors, bits) if on}
                   for bits in product((0, 1), repeat=len(r.doors))]
        assert any(ltl_holds_lasso(f, word, list(lp))
                   for n in (1, 2, 3) for lp in product(letters, repeat=n))
    elif " at step " in r.detail:
        # the first step after which the play has no model
        longer = (full + atoms(loop) * (r.step + 1))[:r.step + 1]
        assert not extendable(f, longer, reads)
        if r.step > 0:
            assert extendable(f, longer[:-1], reads)
    else:
        pytest.fail(f"no door named: {r.detail}")
