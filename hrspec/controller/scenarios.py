"""Scenarios of a ``.hrs`` spec: scripted doors and expectations over the play.

An expectation is checked on the layer-0 play with the DFA of its formula
(:func:`hrspec.world.compiled.expectation_formula`) taken from the spec's
:class:`~hrspec.world.compiled.CompiledSpec`. Sharing that object with the controller keeps the
check independent of it: the expectation automata are of formulas no local game is solved for,
and the letters they read are recomputed from the play (:func:`play_labels`), not taken from
the local games.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import cast

from hrspec.automata.ops import co_reachable
from hrspec.controller.environments import script_event
from hrspec.controller.run import RunResult, run_mission
from hrspec.logic.printer import to_str
from hrspec.world import LoadedSpec, Pose, ResolvedScenario, at_atom, holding_atom
from hrspec.world.compiled import CompiledSpec, compile_spec

__all__ = ["ScenarioResult", "run_scenario", "play_labels"]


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
    limit = max(steps, scenario.done_within or 0)
    result = run_mission(spec.with_semantics(semantics), env="script", seed=seed, steps=limit,
                         script=events)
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
    if scenario.done_within is not None:
        if result.controller.finished != "DONE" or result.steps > scenario.done_within:
            return ScenarioResult(scenario.name, False, result.steps,
                                  f"expect done within {scenario.done_within}: "
                                  f"{result.verdict_line.removeprefix('verdict: ')}", result.steps, result)
    if not result.monitors.ok:
        return ScenarioResult(scenario.name, False, result.steps, result.monitors.line(),
                              result.monitors.step, result)
    return ScenarioResult(scenario.name, True, result.steps, run=result)
