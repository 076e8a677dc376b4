"""Simulated environments follow the spec's assumption (issue 14, part 4).

The environments' letters are judged by the reference LTL semantics of
``tests/oracles/semantics.py`` on lasso words cut from long runs, never by the automata the
environments are built from.
"""

from __future__ import annotations

import random
from itertools import product

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.controller.environments import (AdmissibleEnv, RandomEnv, ScriptEnv, SpitefulEnv,
                                            driven_components, make_environment, parse_script)
from hrspec.errors import HrspecError, LimitExceededError
from hrspec.logic import ast as A
from hrspec.world import load_spec
from tests.oracles.semantics import ltl_holds_lasso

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


# the assumptions of the issue, each with the doors it reads
ASSUMPTIONS = {
    "G F open(d1)": ("d1",),
    "G (!open(d1) -> X open(d1))": ("d1",),
    "G F (open(d1) & open(d2))": ("d1", "d2"),
    "G (!open(d1) | !open(d2)) & G F open(d1) & G F open(d2)": ("d1", "d2"),
    "forall d in doors: G (!open(d) -> X open(d))": DOORS,
    "forall d in doors: G F open(d)": DOORS,
    "G F (open(d1) & X open(d1)) & G F !open(d1)": ("d1",),
    "G (open(d1) -> X X !open(d1)) & G F open(d1)": ("d1",),
    "G (open(d1) -> X open(d2)) & G F open(d1) & G (open(d2) -> !open(d1))": ("d1", "d2"),
    "open(d2) U open(d1) & G F (open(d1) | open(d2))": ("d1", "d2"),
}
SPECS = {text: spec("assume " + text) for text in ASSUMPTIONS}


def run(env, steps: int) -> list[frozenset[str]]:
    """x(0..steps) as sets of open_* atoms."""
    xs = [env.initial()] + [env.next(k) for k in range(steps)]
    return [frozenset("open_" + d for d in x) for x in xs]


def restrict(word, doors):
    keep = {"open_" + d for d in doors}
    return [x & keep for x in word]


def lassos(word, min_loop: int, window: int = 3):
    """Lasso words cut from a finite run: loops w[a:b] whose wrap-around w[b-1] -> w[a] is a
    real step of the run (w[a:a+window] == w[b:b+window]); one from the first half, one from
    the second, each as long as possible."""
    out = []
    n = len(word) - window
    for lo, hi in ((0, n // 2), (n // 2, n)):
        best = None
        for a in range(lo, hi):
            for b in range(n, a + min_loop - 1, -1):
                if word[a:a + window] == word[b:b + window]:
                    if best is None or b - a > best[1] - best[0]:
                        best = (a, b)
                    break
        assert best is not None, "no repeated window to close a lasso"
        a, b = best
        out.append((word[:a], word[a:b]))
    return out


def conjunction(s):
    return A.and_(*[a.formula for a in s.assumptions])


# --------------------------------------------------------------------------- the assumption holds

@settings(max_examples=25, deadline=None)
@given(text=st.sampled_from(sorted(ASSUMPTIONS)), kind=st.sampled_from(["random", "admissible"]),
       seed=st.integers(0, 10**6), bound=st.integers(0, 5))
def test_driven_environments_keep_the_assumption(text, kind, seed, bound):
    s = SPECS[text]
    env = make_environment(kind, DOORS, seed, assumptions=s.assumptions, bound=bound)
    word = restrict(run(env, 300), ASSUMPTIONS[text])
    f = conjunction(s)
    for prefix, loop in lassos(word, min_loop=3 * (bound + 2)):
        assert ltl_holds_lasso(f, prefix, loop), (text, kind, len(prefix), len(loop))


@settings(max_examples=20, deadline=None)
@given(text=st.sampled_from(sorted(ASSUMPTIONS)), seed=st.integers(0, 10**6),
       bound=st.integers(0, 5), steps=st.integers(0, 40))
def test_admissible_commits_to_a_future_that_keeps_the_assumption(text, seed, bound, steps):
    """The continuation is what the environment then plays, and the whole word (play plus
    continuation) satisfies the assumption: so no prefix of the play is without a model, i.e.
    no move of the play was dominated for the assumption."""
    s = SPECS[text]
    env = make_environment("admissible", DOORS, seed, assumptions=s.assumptions, bound=bound)
    played = [frozenset(x) for x in [env.initial()] + [env.next(k) for k in range(steps)]]
    prefix, loop = env.continuation(steps)
    assert loop
    ahead = [env.next(k) for k in range(steps, steps + len(prefix) + 3 * len(loop))]
    assert ahead == (list(prefix) + list(loop) * 3)[:len(ahead)]
    atoms = lambda xs: [frozenset("open_" + d for d in x) for x in xs]  # noqa: E731
    assert ltl_holds_lasso(conjunction(s), atoms(played) + atoms(prefix), atoms(loop))
    # asked about an earlier or a later step, it gives the same word
    word = played + ahead
    for n in (steps - 1, steps + 2):
        if n < 0:
            continue
        pre, lp = env.continuation(n)
        unrolled = (list(pre) + list(lp) * (len(word) + 3))[:len(word) - n - 1]
        assert unrolled == word[n + 1:], n


def extendable(f, prefix, doors) -> bool:
    """Brute force: some loop of one to three letters over ``doors`` continues ``prefix`` into
    a model of ``f`` (enough for the assumptions above)."""
    letters = [frozenset("open_" + d for d, on in zip(doors, bits) if on)
               for bits in product((0, 1), repeat=len(doors))]
    loops = [lp for n in (1, 2, 3) for lp in product(letters, repeat=n)]
    return any(ltl_holds_lasso(f, prefix, list(lp)) for lp in loops)


@pytest.mark.parametrize("text", [t for t in ASSUMPTIONS if not t.startswith("forall")])
@pytest.mark.parametrize("kind", ["random", "admissible"])
def test_no_move_leaves_the_assumption_without_a_model(text, kind):
    s = SPECS[text]
    f = conjunction(s)
    for seed in range(3):
        env = make_environment(kind, DOORS, seed, assumptions=s.assumptions, bound=2)
        word = restrict(run(env, 12), ASSUMPTIONS[text])
        for k in range(len(word)):
            assert extendable(f, word[:k + 1], ASSUMPTIONS[text]), (seed, k, word[:k + 1])


# --------------------------------------------------------------------------- admissible is stingy

@pytest.mark.parametrize("seed", range(8))
def test_admissible_opens_each_recurrent_door_once_every_bound_plus_one_steps(seed):
    s = SPECS["forall d in doors: G F open(d)"]
    bound = 4
    env = AdmissibleEnv(DOORS, seed, bound=bound, assumptions=s.assumptions)
    word = [env.initial()] + [env.next(k) for k in range(60)]
    assert word[0] == frozenset()
    for d in DOORS:
        times = [k for k, x in enumerate(word) if d in x]
        assert 1 <= times[0] <= bound + 1
        assert all(b - a == bound + 1 for a, b in zip(times, times[1:])), (d, times)


def test_admissible_phases_differ_across_doors_for_some_seed():
    s = SPECS["forall d in doors: G F open(d)"]
    firsts = set()
    for seed in range(10):
        env = AdmissibleEnv(DOORS, seed, assumptions=s.assumptions)
        word = [env.initial()] + [env.next(k) for k in range(8)]
        firsts.add(tuple(min(k for k, x in enumerate(word) if d in x) for d in DOORS))
    assert any(len(set(f)) > 1 for f in firsts)


def test_admissible_recovers_every_closed_door_at_the_next_step_and_no_sooner():
    s = SPECS["forall d in doors: G (!open(d) -> X open(d))"]
    env = AdmissibleEnv(DOORS, 5, assumptions=s.assumptions)
    word = [env.initial()] + [env.next(k) for k in range(30)]
    for d in DOORS:
        states = [d in x for x in word]
        assert all(a != b for a, b in zip(states, states[1:])), (d, states)


def test_admissible_opens_both_doors_together_for_a_joint_recurrence():
    s = SPECS["G F (open(d1) & open(d2))"]
    env = AdmissibleEnv(DOORS, 3, bound=3, assumptions=s.assumptions)
    word = [env.initial()] + [env.next(k) for k in range(40)]
    assert all(x in (frozenset(), frozenset({"d1", "d2"})) for x in word)
    joint = [k for k, x in enumerate(word) if x]
    assert joint and all(b - a == 4 for a, b in zip(joint, joint[1:]))


def test_unconstrained_doors_stay_closed_under_admissible_and_move_under_random():
    s = SPECS["G F open(d1)"]
    adm = run(AdmissibleEnv(DOORS, 0, assumptions=s.assumptions), 50)
    assert all(x <= {"open_d1"} for x in adm)
    rnd = run(RandomEnv(DOORS, 0, assumptions=s.assumptions), 50)
    assert {"open_d3"} <= set().union(*rnd) and any("open_d3" not in x for x in rnd)


def test_a_door_read_only_with_robot_atoms_is_kept_recurrently_open():
    s = spec("assume G (at(a) -> F open(d2))")
    for env in (AdmissibleEnv(DOORS, 1, bound=3, assumptions=s.assumptions),
                RandomEnv(DOORS, 1, bound=3, assumptions=s.assumptions)):
        word = [env.initial()] + [env.next(k) for k in range(60)]
        times = [k for k, x in enumerate(word) if "d2" in x]
        assert times[0] <= 4 and all(b - a <= 4 for a, b in zip(times, times[1:]))


# ------------------------------------------------------------------- no assumption: as before

class _LegacyRandom:
    """The ``random`` environment before issue 14, written out (G F open(d) per door)."""

    def __init__(self, doors, seed, p=0.25, bound=6):
        self.doors = tuple(sorted(doors))
        self.rng = random.Random(seed)
        self.p, self.bound = p, bound
        self.open = set(self.doors)
        self.closed_for = dict.fromkeys(self.doors, 0)

    def initial(self):
        return frozenset(self.doors)

    def next(self, k):
        for d in self.doors:
            if self.rng.random() < self.p:
                self.open ^= {d}
            if d not in self.open:
                self.closed_for[d] += 1
                if self.closed_for[d] > self.bound:
                    self.open.add(d)
            if d in self.open:
                self.closed_for[d] = 0
        return frozenset(self.open)


class _LegacyAdmissible:
    """The ``admissible`` environment before issue 14: one open step in every bound + 1."""

    def __init__(self, doors, seed, bound=6):
        self.doors = tuple(sorted(doors))
        rng = random.Random(seed)
        self.bound = bound
        self.phase = {d: rng.randrange(bound + 1) for d in self.doors}

    def initial(self):
        return frozenset()

    def next(self, k):
        return frozenset(d for d in self.doors if (k + self.phase[d]) % (self.bound + 1) == 0)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 10**6), kind=st.sampled_from(["random", "admissible"]),
       doors=st.lists(st.sampled_from(["d1", "d2", "d10", "hall_door", "x"]), min_size=0,
                      max_size=5, unique=True))
def test_without_assumptions_every_door_is_recurrent_as_before(seed, kind, doors):
    new = make_environment(kind, doors, seed)
    old = (_LegacyRandom if kind == "random" else _LegacyAdmissible)(doors, seed)
    assert new.initial() == old.initial()
    for k in range(120):
        assert new.next(k) == old.next(k), k


# --------------------------------------------------------------------------- structure and errors

def test_conjuncts_sharing_doors_form_one_component():
    s = spec("assume G F (open(d1) & open(d2))\nassume G F open(d3)\n"
             "assume G (!open(d2) | !open(d4))")
    comps = driven_components(DOORS, s.assumptions)
    assert [c.doors for c in comps] == [("d1", "d2", "d4"), ("d3",)]


def test_a_component_too_large_to_enumerate_is_named():
    s = spec("assume G F (open(d1) & open(d2) & open(d3))")
    with pytest.raises(LimitExceededError, match=r"\{d1, d2, d3\}"):
        driven_components(DOORS, s.assumptions, max_doors=2)
    with pytest.raises(LimitExceededError, match=r"\{d1, d2, d3\}.*transitions"):
        driven_components(DOORS, s.assumptions, max_transitions=10)


def test_an_unsatisfiable_assumption_cannot_be_followed():
    s = spec("assume G !open(d1)\nassume G F open(d1)")
    with pytest.raises(HrspecError, match="cannot satisfy"):
        make_environment("admissible", DOORS, 0, assumptions=s.assumptions)


def test_steps_are_asked_in_turn():
    env = make_environment("random", DOORS, 0)
    env.next(0)
    with pytest.raises(HrspecError, match="in turn"):
        env.next(5)


def test_same_seed_same_play_and_seeds_differ():
    s = SPECS["G (!open(d1) | !open(d2)) & G F open(d1) & G F open(d2)"]
    plays = [run(make_environment("random", DOORS, seed, assumptions=s.assumptions), 40)
             for seed in (7, 7, 8)]
    assert plays[0] == plays[1] != plays[2]


def test_known_futures_of_the_rule_breakers():
    env = SpitefulEnv(DOORS, closed=["d2"])
    assert env.continuation(10) == ((), (frozenset({"d1", "d3", "d4"}),))
    script = ScriptEnv(DOORS, parse_script("close d1 during 2..4\nopen d1 during 3..3"))
    for n in range(-1, 7):
        prefix, loop = script.continuation(n)
        future = [script.next(k) for k in range(n, n + len(prefix) + 3)]
        assert future == list(prefix) + list(loop) * 3
    assert RandomEnv(DOORS, 0).continuation(0) is None


# ------------------------------------------------------------ door scripts = scenario env lines
def _oracle_open(lines, k):
    """Which doors are open at step k, read from the lines' words (the last line covering k
    decides; a door no line covers is open)."""
    state = {d: True for d in DOORS}
    for action, door, rng in lines:
        if rng is None or (rng[0] == "at" and rng[1] == k) \
                or (rng[0] == "during" and rng[1] <= k <= rng[2]):
            state[door] = action == "open"
    return {d for d, is_open in state.items() if is_open}


def _line(action, door, rng):
    tail = "" if rng is None else f" at {rng[1]}" if rng[0] == "at" else f" during {rng[1]}..{rng[2]}"
    return f"{action} {door}{tail}"


_env_lines = st.lists(st.tuples(
    st.sampled_from(["open", "close"]), st.sampled_from(DOORS),
    st.one_of(st.none(), st.tuples(st.just("at"), st.integers(0, 12)),
              st.tuples(st.just("during"), st.integers(0, 6), st.integers(0, 6))
              .map(lambda t: ("during", min(t[1:]), max(t[1:]))))), max_size=6)


@given(_env_lines, st.booleans())
@settings(max_examples=60, deadline=None)
def test_a_script_reads_every_env_line_a_scenario_accepts(lines, with_env):
    prefix = "env " if with_env else ""
    text = "\n".join(prefix + _line(*ln) + (";" if with_env else "") for ln in lines)
    env = ScriptEnv(DOORS, parse_script(text))
    got = [env.initial()] + [env.next(k) for k in range(14)]
    assert [set(x) for x in got] == [_oracle_open(lines, k) for k in range(15)]


@given(_env_lines)
@settings(max_examples=8, deadline=None)
def test_a_scenario_and_a_script_of_the_same_lines_play_the_same_doors(lines):
    from hrspec.controller.scenarios import run_scenario
    from hrspec.world import open_atom

    body = "\n".join("  env " + _line(*ln) for ln in lines)
    loaded = load_spec(WORLD.replace("ASSUME", "") + "scenario s {\n" + body + "\n}\n", "s.hrs")
    played = run_scenario(loaded, loaded.scenarios[0], steps=10).run.controller.play
    assert played, "the play has at least its initial letter"
    for k, (x, _) in enumerate(played):
        assert {d for d in DOORS if open_atom(d) in x} == _oracle_open(lines, k), k


@pytest.mark.parametrize("line, column, message", [
    ("shut d1", 1, "expected '[env] open|close DOOR"),
    ("env", 1, "expected '[env] open|close DOOR"),
    ("close d1 from 2..3", 1, "expected '[env] open|close DOOR"),
    ("close d1 at 3 4", 1, "expected '[env] open|close DOOR"),
    ("  close d1 during 5..2", 19, "empty step range 5..2"),
    ("close d1 during 3", 17, "step range must be two whole numbers A..B"),
    ("close d1 at x", 13, "a step must be a whole number K"),
    ("close d1 at " + "9" * 5000, 13, "a step must be a whole number K (of at most 18 digits)"),
    ("close d1 during 1.." + "9" * 19, 17, "step range must be two whole numbers A..B"),
])
def test_a_bad_script_line_is_named_with_its_position(line, column, message):
    from hrspec.errors import SpecSyntaxError

    with pytest.raises(SpecSyntaxError) as info:
        parse_script("# a comment\n\n" + line, "doors.txt")
    assert str(info.value).startswith(f"doors.txt:3:{column}: {message}")


def test_script_comments_and_semicolons():
    events = parse_script("close d1 // shut for good\nclose d2 during 0..5\nopen d2 at 3;  # once\n")
    env = ScriptEnv(DOORS, events)
    doors = [set(env.initial())] + [set(env.next(k)) for k in range(8)]
    assert [("d2" in x) for x in doors] == [False, False, False, True, False, False, True, True, True]
    assert all("d1" not in x and {"d3", "d4"} <= x for x in doors)
