"""Scenarios of a ``.hrs`` spec: scripted doors and expectations over the play.

An expectation is checked on the layer-0 play with the DFA of its formula
(:func:`hrspec.world.compiled.expectation_formula`) taken from the spec's
:class:`~hrspec.world.compiled.CompiledSpec`, the object the run's world problem takes its task
and assumption automata from. Sharing it keeps the check independent of the controller: the
expectation automata are of formulas no local game is solved for, and the letters they read are
recomputed from the play (:func:`play_labels`), not taken from the local games.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

from hrspec.automata.ops import co_reachable
from hrspec.controller.environments import script_event
from hrspec.controller.run import RunResult, run_mission
from hrspec.logic.ast import Formula
from hrspec.logic.evaluate import holds
from hrspec.logic.printer import to_str
from hrspec.world import LoadedSpec, Pose, ResolvedScenario, at_atom, holding_atom
from hrspec.world.build import ResolvedVisits
from hrspec.world.compiled import CompiledSpec, compile_spec

__all__ = ["ScenarioResult", "run_scenario", "play_labels", "visit_steps", "visits_failure"]


@dataclass(frozen=True, slots=True)
class ScenarioResult:
    """Whether a scenario passed; when not, the failed expectation and the step."""

    name: str
    passed: bool
    steps: int
    failure: str = ""
    step: int = -1
    run: RunResult | None = None

    def line(self) -> str:
        if self.passed:
            return f"PASS {self.name} ({self.steps} steps)"
        return f"FAIL {self.name}: {self.failure} (step {self.step})"


def play_labels(result: RunResult) -> list[frozenset[str]]:
    """The atoms true at every time of the layer-0 play (robot place, held items, open doors)."""
    world = result.spec.world
    out = []
    for x, y in result.controller.play:
        pose = cast(Pose, y)
        room = world.room_of(pose.cell)
        out.append(frozenset(cast(frozenset, x)) | {at_atom(room), at_atom(pose.cell.floor)}
                   | {holding_atom(i) for i in pose.held})
    return out


def visit_steps(formula: Formula, word: Sequence[frozenset[str]]) -> list[int]:
    """The steps of ``word`` that are *visits* of the condition ``formula``: it holds there and
    not at the step before (step 0 counts when it holds there)."""
    out, before = [], False
    for k, letter in enumerate(word):
        now = holds(formula, (letter,))
        if now and not before:
            out.append(k)
        before = now
    return out


def visits_failure(visits: ResolvedVisits, word: Sequence[frozenset[str]]) -> str | None:
    """Why ``expect visits F at least N within M`` fails on the play's labels ``word`` (steps
    0 … M count), or None when it holds."""
    found = [k for k in visit_steps(visits.formula, word) if k <= visits.within]
    if len(found) >= visits.count:
        return None
    ended = "" if len(word) - 1 >= visits.within else f", the play ended at step {len(word) - 1}"
    seen = f"{len(found)} visit" + ("" if len(found) == 1 else "s")
    last = f", the last at step {found[-1]}" if found else ""
    return (f"expect visits {visits.text} at least {visits.count} within {visits.within}: "
            f"{seen}{last}{ended}")


def run_scenario(spec: LoadedSpec, scenario: ResolvedScenario, *, seed: int = 0,
                 steps: int = 500, semantics: str | None = None,
                 compiled: CompiledSpec | None = None) -> ScenarioResult:
    """Run the controller with the scenario's door script and check its expectations.

    ``semantics`` (``"whole"`` or ``"prefix"``) is the task semantics of the run; None: the
    spec's own (:attr:`LoadedSpec.semantics`). ``compiled`` is the spec's compiled automata
    (:func:`hrspec.world.compiled.compile_spec`; built here when None), shared by the
    scenarios of one spec so that each formula is translated once.

    Raises
    ------
    ValueError
        If ``compiled`` is of another spec.
    """
    if compiled is None:
        compiled = compile_spec(spec)
    elif not compiled.matches(spec):
        raise ValueError(f"the compiled automata are of spec {compiled.spec.name!r}, not of "
                         f"{spec.name!r}")
    events = [script_event(a.action, a.door, a.start, a.end) for a in scenario.env]
    limit = max(steps, scenario.done_within or 0, *(v.within for v in scenario.visits))
    result = run_mission(spec.with_semantics(semantics), env="script", seed=seed, steps=limit,
                         script=events, compiled=compiled)
    word = play_labels(result)
    for e in scenario.expectations:
        dfa = compiled.expectation_dfa(e)
        alive = co_reachable(dfa)
        q = dfa.initial
        failed_at = None
        for k, letter in enumerate(word):
            q = dfa.step(q, letter)
            if q not in alive:
                failed_at = k
                break
        if failed_at is None and q not in dfa.accepting:
            failed_at = len(word) - 1
        if failed_at is not None:
            return ScenarioResult(scenario.name, False, result.steps,
                                  f"expect {e.kind} {to_str(e.formula)}", failed_at, result)
    for v in scenario.visits:
        failure = visits_failure(v, word)
        if failure is not None:
            return ScenarioResult(scenario.name, False, result.steps, failure,
                                  min(v.within, len(word) - 1), result)
    if scenario.done_within is not None:
        if result.controller.finished != "DONE" or result.steps > scenario.done_within:
            return ScenarioResult(scenario.name, False, result.steps,
                                  f"expect done within {scenario.done_within}: "
                                  f"{result.verdict_line.removeprefix('verdict: ')}", result.steps, result)
    if not result.monitors.ok:
        return ScenarioResult(scenario.name, False, result.steps, result.monitors.line(),
                              result.monitors.step, result)
    return ScenarioResult(scenario.name, True, result.steps, run=result)
