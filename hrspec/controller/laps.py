"""Infinite top plays: the laps of an ``(ltl)`` top task, its monitors and recorded lassos.

A spec whose top task is written ``task WORLD (ltl): F`` has an infinite-word top task: the top
layer is never done and a run ends at its step limit (verdict RUNNING). The top task is read on
the top layer's projected play π̆^L (one letter per change of floor, the first letter at step 0;
:func:`hrspec.hierarchy.plays.local_projected_plays`). When that play is finite — the robot
stays on one floor for good — it is read with its last letter repeated forever. The task is
X-free (the DSL refuses X there), so this reading agrees with the per-step reading the top game
is solved for (a stay reads the current letter again): an X-free LTL formula cannot tell a word
from one with letters repeated.

:func:`top_laps` reads a play with the task's deterministic Büchi automaton (translated here
from the formula, not taken from the solver's product):

* **laps** — the positions of π̆^L after which the automaton is in an accepting state, as the
  layer-0 steps where they happen (``accepting_steps``): ``top task accepting 17 times, last at
  step 1912``;
* **rejecting sink** — the first step whose letter takes the automaton into a state from which no
  accepting state is reachable (``sink_step``; the play can no longer satisfy the task:
  ``thm:SoundnessRecursivePlay``).

**Recorded lassos.** :class:`LassoWatch` watches a run for a *repeated state*: after step k the
state is the pair (controller state, environment state), where the controller state is the
last letter (x(k), y(k)) and, for every layer, its context, target, strategy (the solved game
object), the strategy's memory (product vertex and copy bit, with the environment state it last
read and whether the local history grew since), the state of its task automaton on the local
history and the controller's entered and replan flags (:func:`controller_key`); the
environment state is defined for deterministic environments only (:func:`environment_key`):
``spiteful`` (stateless), ``script`` after its last scripted step (stateless from then on), and
``admissible`` after its first step (its door automata's states and deadlines relative to
now; its random choices are all made when it is created). ``random`` has none. Equal states at
steps i < j mean the controller and the environment make the same choices from j as from i,
so the infinite play is π(0..i−1)·(π(i..j−1))^ω: a *lasso*. :func:`top_laps` then decides the
top task on that infinite play exactly, with the direct LTL lasso semantics
(:func:`hrspec.logic.evaluate.holds_lasso`, not the automaton), after checking that the
recorded play after step j does repeat the loop.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import Any

from hrspec.automata.dfa import DBA
from hrspec.controller.monitors import MonitorReport
from hrspec.hierarchy.plays import Layering, abstract_play, local_projected_plays, timescale
from hrspec.logic.ast import Formula
from hrspec.logic.evaluate import holds_lasso
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.world import LoadedSpec, local_game

__all__ = ["Lasso", "TopLaps", "top_laps", "check_top", "LassoWatch", "controller_key",
           "environment_key", "rejecting_sinks"]


@dataclass(frozen=True, slots=True)
class Lasso:
    """A recorded lasso: the play is π(0..start−1)·(π(start..start+period−1))^ω.

    ``accepting`` is whether the infinite play satisfies the top task (exactly, by the LTL
    lasso semantics); ``confirmed`` whether the recorded play after ``start + period``
    repeats the loop (False: the state abstraction was wrong; a monitor failure).
    """

    start: int
    period: int
    accepting: bool
    confirmed: bool = True

    def __post_init__(self) -> None:
        if self.start < 0 or self.period < 1:
            raise ValueError(f"a lasso needs start >= 0 and period >= 1, not {self.start}, "
                             f"{self.period}")


@dataclass(frozen=True, slots=True)
class TopLaps:
    """What an infinite top play did: where its task's automaton accepted, where (if ever) it
    entered a rejecting sink, and the recorded lasso (None when none was found)."""

    accepting_steps: tuple[int, ...]
    sink_step: int | None = None
    lasso: Lasso | None = None

    def __post_init__(self) -> None:
        if list(self.accepting_steps) != sorted(self.accepting_steps):
            raise ValueError("accepting steps must be in increasing order")

    @property
    def count(self) -> int:
        """How often the top task's automaton was in an accepting state."""
        return len(self.accepting_steps)

    @property
    def last(self) -> int | None:
        """The step of the last acceptance (None: never)."""
        return self.accepting_steps[-1] if self.accepting_steps else None

    def note(self) -> str:
        """``top task accepting 17 times, last at step 1912`` (and the lasso, when recorded)."""
        times = "once" if self.count == 1 else f"{self.count} times"
        text = (f"top task accepting {times}, last at step {self.last}" if self.count else
                "top task never accepting")
        lasso = self.lasso
        if lasso is not None and lasso.confirmed:
            verdict = "satisfies" if lasso.accepting else "violates"
            text += (f"; lasso from step {lasso.start}, period {lasso.period}: the infinite "
                     f"play {verdict} the top task")
        return text

    def as_json(self) -> dict:
        """The laps as a JSON-ready dict (``--trace``)."""
        lasso = self.lasso
        return {"accepting_steps": list(self.accepting_steps), "count": self.count,
                "last": self.last, "sink_step": self.sink_step,
                "lasso": None if lasso is None else {
                    "start": lasso.start, "period": lasso.period, "accepting": lasso.accepting,
                    "confirmed": lasso.confirmed}}


def rejecting_sinks(dba: DBA) -> frozenset[int]:
    """The states of ``dba`` from which no accepting state is reachable."""
    reach = set(dba.accepting)
    preds: dict[int, set[int]] = {q: set() for q in range(dba.num_states)}
    for q in range(dba.num_states):
        for t in dba.successors(q):
            preds[t].add(q)
    todo = list(reach)
    while todo:
        q = todo.pop()
        for p in preds[q]:
            if p not in reach:
                reach.add(p)
                todo.append(p)
    return frozenset(q for q in range(dba.num_states) if q not in reach)


def _top_word(spec: LoadedSpec, layering: Layering, play: Sequence[tuple]
              ) -> tuple[list[frozenset[str]], list[int]]:
    """The labels of the top projected play and the layer-0 step of each letter."""
    top = layering.top
    [(_, piece)] = local_projected_plays(layering, play, top, own_first=True)
    kappa = timescale(abstract_play(layering, play, top), top)
    g = local_game(spec.world, top, spec.world.name)
    env = frozenset(g.env_atoms)
    return [g.label(frozenset(x) & env, y) for x, y in piece], list(kappa)


def top_laps(spec: LoadedSpec, layering: Layering, play: Sequence[tuple],
             repeat: tuple[int, int] | None = None, dba: DBA | None = None) -> TopLaps:
    """Read the play's top projected play with the top task's DBA (see the module docstring).

    Parameters
    ----------
    spec : LoadedSpec
        A spec with an ``(ltl)`` top task (:attr:`LoadedSpec.infinite`).
    layering : Layering
        The world's layering.
    play : sequence of (x, y)
        The layer-0 play, initial letter first.
    repeat : (i, j), optional
        Steps i < j after which the run's state was the same (:class:`LassoWatch`).
    dba : DBA, optional
        The top task's automaton (default: translated from the formula here).

    Raises
    ------
    ValueError
        If the spec's top task is not an ``(ltl)`` task, or ``repeat`` is not within the play.
    """
    if not spec.infinite:
        raise ValueError(f"the top task of {spec.name} is not an (ltl) task")
    formula = spec.task(spec.world.name)
    dba = ltl_to_dba(formula) if dba is None else dba
    word, times = _top_word(spec, layering, play)
    sinks = rejecting_sinks(dba)
    q, accepting, sink = dba.initial, [], None
    for letter, k in zip(word, times):
        q = dba.step(q, letter)
        if q in dba.accepting:
            accepting.append(k)
        if sink is None and q in sinks:
            sink = k
    lasso = None if repeat is None else _lasso(formula, play, word, times, repeat)
    return TopLaps(tuple(accepting), sink, lasso)


def _lasso(formula: Formula, play: Sequence[tuple], word: Sequence[frozenset[str]],
           times: Sequence[int], repeat: tuple[int, int]) -> Lasso:
    """The top task decided on the lasso of ``repeat`` (the projected letters of steps up to
    i, then those of steps i+1 … j repeated; the last letter repeated without a loop event)."""
    i, j = repeat
    if not 0 <= i < j < len(play):
        raise ValueError(f"repeat {repeat} is not within the play of {len(play)} letters")
    period = j - i
    confirmed = all(play[k] == play[k - period] for k in range(j, len(play)))
    prefix = [w for w, k in zip(word, times) if k <= i]
    loop = [w for w, k in zip(word, times) if i < k <= j]
    if not loop:
        loop = [prefix[-1]]
    return Lasso(i, period, holds_lasso(formula, prefix, loop), confirmed)


def _task_text(spec: LoadedSpec) -> str:
    name = spec.world.name
    for t in spec.tasks:
        if t.context == name:
            return f"task {name} (ltl): {t.text} ({spec.spec.source}:{t.line})"
    raise ValueError(f"{spec.name} has no top task")  # pragma: no cover - spec.infinite


def check_top(spec: LoadedSpec, laps: TopLaps, admissible: bool, *,
              stopped_at_start: bool = False) -> MonitorReport:
    """The monitors of an infinite top play (:func:`top_laps`).

    * ``thm:SoundnessRecursivePlay`` — the top play's automaton never enters a rejecting sink
      (the top play stays possibly winning);
    * ``thm:FiniteWinningPlays``, infinite-play case — on a recorded lasso against an
      environment that keeps its assumptions (``admissible``), the infinite play satisfies
      the top task;
    * ``recorded lasso`` — the recorded play after the repeated state repeats the loop (a
      wrong lasso would make the previous check meaningless).

    A task that cannot be met from the initial letter on is a property of the problem, not of
    the controller: with ``stopped_at_start`` (the play ended STUCK at step 0) a sink at step 0
    is no failure.
    """
    where = f"top layer, building {spec.world.name}"
    if laps.sink_step is not None and not (stopped_at_start and laps.sink_step == 0):
        return MonitorReport(False, "thm:SoundnessRecursivePlay", laps.sink_step,
                             f"{where}: the projected play can no longer satisfy "
                             f"{_task_text(spec)} (its automaton entered a rejecting sink)")
    lasso = laps.lasso
    if lasso is None:
        return MonitorReport(True)
    j = lasso.start + lasso.period
    if not lasso.confirmed:
        return MonitorReport(False, "recorded lasso", j,
                             f"the run's state at step {j} repeated that of step {lasso.start}, "
                             f"but the play after step {j} does not repeat the loop")
    if admissible and not lasso.accepting:
        return MonitorReport(False, "thm:FiniteWinningPlays", j,
                             f"{where}: against an environment that keeps its assumptions the "
                             f"infinite play (lasso from step {lasso.start}, period "
                             f"{lasso.period}) violates {_task_text(spec)}")
    return MonitorReport(True)


# ----------------------------------------------------------------------------- run states

def _strategy_key(strategy: Any, history: list) -> Hashable:
    """What a local strategy's future answers depend on besides the letters it is given."""
    return None if strategy is None else strategy.run_key(history)


def controller_key(controller: Any) -> Hashable:
    """The controller's state after its last step (see the module docstring): two steps with
    equal keys, fed the same environment states from then on, play the same moves."""
    layers = tuple(
        (layer.context, layer.target, _strategy_key(layer.strategy, layer.history),
         *controller.replan_flags(l))
        for l, layer in enumerate(controller.layers))
    return (controller.play[-1], controller.finished, layers)


def environment_key(environment: Any, k: int) -> Hashable | None:
    """The state of a deterministic environment that has given x(0) … x(k), or None when it
    is not deterministic from here (``random``; a script before its last scripted step)."""
    from hrspec.controller.environments import AdmissibleEnv, ScriptEnv, SpitefulEnv

    if isinstance(environment, SpitefulEnv):
        return ("spiteful",)
    if isinstance(environment, ScriptEnv):
        future = environment.continuation(k)
        return ("script",) if future is not None and not future[0] else None
    if isinstance(environment, AdmissibleEnv) and k >= 1:
        return ("admissible", environment.snapshot())
    return None


class LassoWatch:
    """Records the first repeated (controller, environment) state of a run.

    Call :meth:`observe` after every step; ``repeat`` is then ``(i, j)``, the first steps
    i < j with equal states, or None.
    """

    __slots__ = ("seen", "repeat")

    def __init__(self) -> None:
        self.seen: dict[Hashable, int] = {}
        self.repeat: tuple[int, int] | None = None

    def observe(self, controller: Any, environment: Any) -> None:
        """Note the state after the controller's last step."""
        if self.repeat is not None or controller.finished is not None:
            return
        k = len(controller.play) - 1
        env = environment_key(environment, k)
        if env is None:
            return
        key = (controller_key(controller), env)
        first = self.seen.setdefault(key, k)
        if first != k:
            self.repeat = (first, k)
