"""Running a mission: the controller against an environment, with monitors and a trace."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import Enum

from hrspec.controller.algorithm import Controller, StepRecord
from hrspec.controller.assumptions import AssumptionReport, check_assumptions
from hrspec.controller.environments import Environment, ScriptEvent, make_environment
from hrspec.controller.laps import LassoWatch, TopLaps, check_top, top_laps
from hrspec.controller.monitors import MonitorReport, check_play
from hrspec.world.problem import WorldProblem
from hrspec.world import LoadedSpec, Pose, open_atom
from hrspec.world.compiled import CompiledSpec

__all__ = ["Verdict", "RunResult", "run_mission", "solves_text", "trace_of", "trace_json",
           "verdict_of", "verdict_line", "stuck_reason"]


class Verdict(Enum):
    """How a run ended; the value is the word ``hrspec run`` prints after ``verdict:``."""

    DONE = "DONE"
    STUCK = "STUCK"
    RUNNING = "RUNNING"
    ASSUMPTION_BROKEN = "ASSUMPTION BROKEN"

    @property
    def status(self) -> int:
        """The exit status of ``hrspec run`` for this verdict when the monitors hold
        (:func:`hrspec.controller.status.run_status`)."""
        from hrspec.controller.status import run_status

        return int(run_status(self.name, True))


@dataclass(frozen=True, slots=True)
class RunResult:
    """A finished (or step-limited) run.

    ``verdict`` is how it ended; ``verdict_line`` the line ``hrspec run`` prints for it
    (``verdict: STUCK (layer 1, context f1: ...)``, in the spec's own terms) and
    ``internal`` the controller's own reason over the local games' encodings (``-v``).
    """

    spec: LoadedSpec
    env: str
    seed: int
    problem: WorldProblem
    controller: Controller
    records: tuple[StepRecord, ...]
    verdict: Verdict
    verdict_line: str
    monitors: MonitorReport
    assumptions: AssumptionReport = AssumptionReport(True)
    internal: str = ""
    laps: TopLaps | None = None  # an (ltl) top task: its laps and recorded lasso

    def __post_init__(self) -> None:
        if not isinstance(self.verdict, Verdict):
            raise TypeError(f"verdict must be a Verdict, not {type(self.verdict).__name__}")
        if not self.verdict_line.startswith(f"verdict: {self.verdict.value}"):
            raise ValueError(f"verdict line {self.verdict_line!r} is not about {self.verdict}")

    @property
    def steps(self) -> int:
        return len(self.controller.play) - 1

    @property
    def status(self) -> int:
        """The exit status of ``hrspec run`` (:func:`hrspec.controller.status.run_status`)."""
        from hrspec.controller.status import run_status

        lasso = self.laps.lasso if self.laps is not None else None
        proved = lasso is not None and lasso.confirmed and lasso.accepting
        return int(run_status(self.verdict.name, self.monitors.ok, accepting_lasso=proved))

    # ------------------------------------------------------------------ notebook display
    def _repr_text(self) -> str:
        """The three lines ``hrspec run`` prints: summary, verdict, monitors."""
        return (f"{self.spec.name}: {self.steps} steps, {solves_text(self.problem)} "
                f"(env {self.env}, seed {self.seed})\n{self.verdict_line}\n{self.monitors.line()}")

    def _repr_pretty_(self, p, cycle: bool) -> None:
        """IPython's text display."""
        p.text(self._repr_text())


def solves_text(problem: WorldProblem) -> str:
    """``13 local solves`` or ``8 local solves (+5 shared)`` (congruent contexts)."""
    shared = f" (+{problem.reused} shared)" if problem.reused else ""
    return f"{problem.solves} local solves{shared}"


def verdict_of(controller: Controller, assumptions: AssumptionReport | None = None) -> Verdict:
    """How the play of ``controller`` ended: ASSUMPTION BROKEN when the environment broke an
    assumption within the play and the play did not end DONE."""
    broken = assumptions is not None and not assumptions.ok
    if controller.finished == "DONE":
        return Verdict.DONE
    if broken and assumptions.step <= len(controller.play) - 1:  # type: ignore[union-attr]
        return Verdict.ASSUMPTION_BROKEN
    if controller.finished == "STUCK":
        return Verdict.STUCK
    return Verdict.RUNNING


def stuck_reason(controller: Controller, records: Sequence[StepRecord] = (), *,
                 internal: bool = False) -> str:
    """Why the play got stuck, in the spec's terms (tasks and assumptions as written, with
    ``file:line``; places and doors by name); with ``internal``, the controller's own reason
    over the local games' encodings. Empty when the play is not stuck."""
    if controller.stuck_at is None:
        return ""
    layer, context, reason, cause = controller.stuck_at
    if internal:
        return reason
    from hrspec.controller.wording import Wording

    spec = controller.problem.spec  # type: ignore[attr-defined]
    words = Wording(spec)
    text = words.reason(layer, context, reason)
    if cause == "environment" and records:
        changed = _door_changes(spec, controller.play[-1][0], records[-1].x)
        if changed:
            text += f" ({changed} at step {records[-1].k + 1})"
    return text


def _door_changes(spec: LoadedSpec, before, after) -> str:
    """``d2 closed, d3 opened``: the doors whose state differs between two env states."""
    parts = []
    for d in sorted(spec.world.doors):
        was, now = open_atom(d) in before, open_atom(d) in after
        if was != now:
            parts.append(f"{d} {'opened' if now else 'closed'}")
    return ", ".join(parts)


def verdict_line(controller: Controller, assumptions: AssumptionReport | None = None,
                 records: Sequence[StepRecord] = (), laps: TopLaps | None = None) -> str:
    """``verdict: DONE`` | ``verdict: STUCK (layer L, context C: reason)`` |
    ``verdict: RUNNING (step limit)`` (with an ``(ltl)`` top task, ``verdict: RUNNING (step
    limit; top task accepting 17 times, last at step 1912)``, :meth:`TopLaps.note`); when the
    environment broke an assumption,
    ``verdict: ASSUMPTION BROKEN (assume … (file:line): what the environment did)`` instead of
    STUCK or RUNNING when it broke it within the play, else appended. The reason is in the
    spec's terms (:func:`stuck_reason`)."""
    verdict = verdict_of(controller, assumptions)
    broken = assumptions is not None and not assumptions.ok
    note = f" (but {assumptions.line()})" if broken else ""  # type: ignore[union-attr]
    if verdict is Verdict.DONE:
        return "verdict: DONE" + note
    if verdict is Verdict.ASSUMPTION_BROKEN:
        return f"verdict: ASSUMPTION BROKEN ({assumptions.line()})"  # type: ignore[union-attr]
    if verdict is Verdict.STUCK and controller.stuck_at is not None:
        layer, context = controller.stuck_at[:2]
        name = controller.problem.world.name if context is None else context  # type: ignore[attr-defined]
        return (f"verdict: STUCK (layer {layer}, context {name}: "
                f"{stuck_reason(controller, records)})" + note)
    if verdict is Verdict.STUCK:
        return "verdict: STUCK" + note
    if laps is not None:
        return f"verdict: RUNNING (step limit; {laps.note()})" + note
    return "verdict: RUNNING (step limit)" + note


def run_mission(spec: LoadedSpec, *, env: str = "random", seed: int = 0, steps: int = 500,
                concept: str = "aa", script: Sequence[ScriptEvent] = (), replan: bool = False,
                progress: Callable[[StepRecord], None] | None = None,
                share: bool = True, semantics: str | None = None,
                compiled: CompiledSpec | None = None) -> RunResult:
    """Run Algorithm 1 on the spec's world for at most ``steps`` steps.

    ``env`` is ``random``, ``admissible``, ``spiteful`` or ``script`` (with ``script`` events);
    ``share=False`` solves every context itself (no congruent-context sharing);
    ``semantics`` (``"whole"`` or ``"prefix"``) is how tasks read local plays, by default the
    spec's own; ``compiled`` the spec's automata (:func:`hrspec.world.compiled.compile_spec`),
    shared by runs of one spec so that each formula is translated once (compiled here when None).
    """
    doors = tuple(spec.world.doors)
    environment: Environment = make_environment(env, doors, seed, script, spec.assumptions)
    problem = WorldProblem(spec, concept=concept, open_doors=environment.initial(), share=share,
                           semantics=semantics, compiled=compiled)
    controller = Controller(problem, replan=replan)
    records = []
    watch = LassoWatch() if spec.infinite else None
    for k in range(steps):
        if controller.finished:
            break
        record = controller.step(frozenset(open_atom(d) for d in environment.next(k)))
        records.append(record)
        if watch is not None:
            watch.observe(controller, environment)
        if progress is not None:
            progress(record)
    finished = controller.finished or "RUNNING"
    kept = check_assumptions(spec, [x for x, _ in controller.play], environment,
                             [y for _, y in controller.play])
    stuck = (controller.stuck_at[0], controller.stuck_at[1], controller.stuck_at[3]) \
        if controller.stuck_at else None
    admissible = kept.ok and (kept.decided or env in ("random", "admissible"))
    report = check_play(spec, problem.layering, controller.play, finished, records=records,
                        admissible=admissible, stuck=stuck, semantics=problem.semantics)
    laps = None
    if watch is not None:
        laps = top_laps(spec, problem.layering, controller.play, watch.repeat)
        if report.ok:
            report = check_top(spec, laps, admissible,
                               stopped_at_start=finished == "STUCK" and len(controller.play) == 1)
    return RunResult(spec, env, seed, problem, controller, tuple(records),
                     verdict_of(controller, kept), verdict_line(controller, kept, records, laps),
                     report, kept, stuck_reason(controller, records, internal=True), laps)


def _cell(y: Pose) -> dict:
    return {"floor": y.cell.floor, "row": y.cell.row, "col": y.cell.col}


def _doors(x: frozenset[str], doors: Sequence[str]) -> list[str]:
    return [d for d in doors if open_atom(d) in x]


def trace_of(result: RunResult) -> dict:
    """The run as a JSON-ready dict: every step's open doors, robot cell, held items and each
    layer's context, state, target, re-solve flag and local history length."""
    doors = sorted(result.spec.world.doors)
    play = result.controller.play
    steps = []
    for k, (x, y) in enumerate(play):
        entry = {"k": k, "open": _doors(x, doors), "cell": _cell(y), "held": sorted(y.held)}
        if k < len(result.records):
            entry["layers"] = [
                {"layer": s.layer, "context": s.context, "state": str(s.state),
                 "target": None if s.target is None else str(s.target), "resolved": s.resolved,
                 "history": s.history_length, "won": s.won, "done": s.done, "stuck": s.stuck}
                for s in result.records[k].layers]
        else:
            entry["layers"] = []
        steps.append(entry)
    out = {"spec": result.spec.name, "env": result.env, "seed": result.seed,
            "verdict": result.verdict_line.removeprefix("verdict: "),
            "monitors": result.monitors.line().removeprefix("monitors: "),
            "assumptions": result.assumptions.line(),
            "doors": doors, "solves": result.problem.solves, "shared": result.problem.reused,
            "steps": steps}
    if result.laps is not None:
        out["laps"] = result.laps.as_json()
    return out


def trace_json(result: RunResult) -> str:
    """:func:`trace_of` as deterministic JSON text (no timings)."""
    return json.dumps(trace_of(result), indent=1, sort_keys=True) + "\n"
