"""Runtime monitors of the paper's theorems, computed from the raw play alone.

The monitors never look at the controller's own histories nor at the automata it plays on.
Every local play is recomputed from the raw layer-0 play (:mod:`hrspec.hierarchy.plays`), each
letter is labelled with the world's atoms, and membership in a task is decided by the set
definitions with the direct trace evaluator :mod:`hrspec.logic.evaluate`:

* ``thm:SoundnessRecursivePlay`` — every finished local play of a context ν (the next local
  play is in ν') is correct: its last letter (the *exit letter*) belongs to ν', and its *inside
  part* (every letter but the exit letter) is in φ_ν under the ``whole`` reading, or has a
  non-empty prefix in φ_ν under the ``prefix`` reading; the current local play of every layer
  and the top play are *possibly winning*: a prefix of a word in φ (or, under ``prefix``,
  already with a non-empty prefix in φ). A task that cannot be met from the play's initial
  letter on is a property of the problem, not of the controller: it only requires the play to
  stop there (STUCK at step 0);
* ``lem:SoundnessRecursivePlay:A`` — every change of the layer-l state (l ≥ 1) at a step k is the
  answer the layer-l strategy gave at that step (read from the step records);
* ``thm:FiniteWinningPlays`` — on a DONE play against an admissible environment, every layer's
  current local play and the top play satisfy their tasks (``whole``: the whole play,
  ``prefix``: a non-empty prefix of it);
* ``thm:GotStuck`` — a play that ended without DONE ended STUCK; the reported layer is the
  topmost layer without a move at the last step, the play is in the reported context there,
  and the reported cause agrees with the records (``"environment"``: the same layer, context
  and target were winning at the previous step; ``"unrealizable"``: the strategy was not
  winning at the last step).

A failure is reported at the earliest layer-0 step at which it shows (for a local play that is
no longer possibly winning, the step of the letter that made it so).

What the monitors share with the controller, and why they stay independent of it: they take the
tasks as *formulas* from the :class:`~hrspec.world.LoadedSpec` and the letters' labels from the
world's local game graphs (:func:`hrspec.world.local_game`, the labelling every consumer reads
the world's atoms with). They take nothing from the spec's
:class:`~hrspec.world.compiled.CompiledSpec`: not the task DFAs, not the φ·ψ automata the local
games are solved for. A finished local play is split by the definition itself (the exit letter
must belong to the next context; the inside part, or a non-empty prefix of it, must satisfy φ),
and each part is judged by the trace evaluator, so an error in a translator, in the fused
concatenation or in the compile stage cannot hide itself by being checked against its own
output. ``tests/controller/test_monitors.py`` checks that this module imports neither the
translators nor the automata nor :mod:`hrspec.hierarchy.specs`.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass

from hrspec.errors import LimitExceededError
from hrspec.hierarchy.plays import Layering, abstract_play, alpha_s_up, local_projected_plays, timescale
from hrspec.logic.ast import Formula
from hrspec.logic.evaluate import can_extend, holds, prefix_holds
from hrspec.logic.printer import to_str
from hrspec.world import LoadedSpec, context_of, local_game


__all__ = ["MonitorReport", "check_play"]

_SEMANTICS = ("whole", "prefix")
_CAUSES = ("unrealizable", "environment", "system")
_VERDICTS = ("DONE", "STUCK", "RUNNING")

_SOUND = "thm:SoundnessRecursivePlay"
_LEMMA_A = "lem:SoundnessRecursivePlay:A"
_FINITE = "thm:FiniteWinningPlays"
_STUCK = "thm:GotStuck"
_LAYER_NAMES = {0: "cell layer", 1: "room layer", 2: "floor layer"}
_MISSING = object()


@dataclass(frozen=True, slots=True)
class MonitorReport:
    """``ok`` or the first failed theorem with the step (layer-0 time) where it failed."""

    ok: bool
    theorem: str = ""
    step: int = -1
    detail: str = ""

    def __post_init__(self) -> None:
        if self.ok and (self.theorem or self.detail):
            raise ValueError("a passing report names no theorem and no detail")
        if not self.ok and not self.theorem:
            raise ValueError("a failing report names the theorem that failed")

    def line(self) -> str:
        """``monitors: ok`` or ``monitors: FAILED (theorem, step k: detail)``."""
        if self.ok:
            return "monitors: ok"
        return f"monitors: FAILED ({self.theorem}, step {self.step}: {self.detail})"


class _Spec:
    """The spec's tasks as formulas and the labels of local letters."""

    def __init__(self, spec: LoadedSpec, semantics: str, top: int) -> None:
        self.spec = spec
        self.world = spec.world
        self.top = top
        self.semantics = semantics

    def name(self, layer: int, context: Hashable) -> str:
        return self.world.name if layer >= self.top else str(context)

    def task(self, layer: int, context: Hashable) -> Formula:
        return self.spec.task(self.name(layer, context))

    def task_text(self, layer: int, context: Hashable) -> str:
        """The task as the user wrote it, with its place in the spec (or ``true``)."""
        name = self.name(layer, context)
        for t in self.spec.tasks:
            if t.context == name:
                source = getattr(self.spec.spec, "source", "")
                where = f" ({source}:{t.line})" if source else f" (line {t.line})"
                return f"task {name}: {t.text}{where}"
        return f"task {name}: {to_str(self.spec.task(name))} (no task line)"

    def context_name(self, layer: int, context: Hashable) -> str:
        kind = {0: "room", 1: "floor"}.get(layer, "building")
        return f"{kind} {self.name(layer, context)}"

    def word(self, layer: int, context: Hashable, piece: Sequence[tuple]) -> list[frozenset[str]]:
        """The labels of a local play (the world's atoms of each letter)."""
        g = local_game(self.world, layer, self.name(layer, context))
        env = frozenset(g.env_atoms)
        return [g.label(frozenset(x) & env, y) for x, y in piece]

    def met(self, task: Formula, word: Sequence[frozenset[str]]) -> bool:
        """Whether ``word`` satisfies ``task`` under the semantics (prefix: a non-empty prefix)."""
        if self.semantics == "prefix":
            return any(prefix_holds(task, word)[1:])
        return holds(task, word)

    def possible(self, task: Formula, word: Sequence[frozenset[str]]) -> bool:
        """Whether ``word`` is possibly winning for ``task``."""
        if self.semantics == "prefix" and any(prefix_holds(task, word)[1:]):
            return True
        return can_extend(task, word)


class _Failures:
    """The failures found so far; the report is the earliest one."""

    def __init__(self) -> None:
        self.found: list[tuple[int, int, str, str]] = []

    def add(self, theorem: str, step: int, detail: str) -> None:
        self.found.append((step, len(self.found), theorem, detail))

    def report(self) -> MonitorReport:
        if not self.found:
            return MonitorReport(True)
        step, _, theorem, detail = min(self.found)
        return MonitorReport(False, theorem, step, detail)


def _check_inputs(layering: Layering, play: Sequence[tuple], verdict: str, records: Sequence,
                  semantics: str) -> None:
    if layering.top != 2:
        raise ValueError(f"a world has layers 0 (cells), 1 (rooms) and 2 (floors), not 0..{layering.top}")
    if verdict not in _VERDICTS:
        raise ValueError(f"verdict must be one of {', '.join(_VERDICTS)}, not {verdict!r}")
    if semantics not in _SEMANTICS:
        raise ValueError(f"semantics must be one of {', '.join(_SEMANTICS)}, not {semantics!r}")
    if not play:
        raise ValueError("the play is empty: it has at least the initial letter")
    for i, record in enumerate(records):
        if record.k != i:
            raise ValueError(f"record {i} is of step {record.k}: records must be steps 0, 1, ...")
        if len(record.layers) != layering.top + 1:
            raise ValueError(f"record {i} has {len(record.layers)} layer statuses, not "
                             f"{layering.top + 1}")
        if record.y is not None:
            if i + 1 >= len(play) or play[i + 1][1] != record.y:
                raise ValueError(f"record {i}'s move is not y({i + 1}) of the play")
        elif i != len(records) - 1:
            raise ValueError(f"record {i} ends the play but is not the last record")
    moved = sum(1 for r in records if r.y is not None)
    if records and moved != len(play) - 1:
        raise ValueError(f"the records have {moved} moves but the play has {len(play) - 1}")


def _piece_times(layering: Layering, play: Sequence[tuple], layer: int) -> list[list[int]]:
    """The layer-0 time of every letter of every local play of ``layer`` (aligned with
    :func:`local_projected_plays`)."""
    kappa = timescale(abstract_play(layering, play, layer), layer)
    if layer >= layering.top:
        return [kappa]
    kappa_up = timescale(abstract_play(layering, play, layer + 1), layer + 1)
    index = {k: m for m, k in enumerate(kappa)}
    marks = [index[k] for k in kappa_up]
    out = []
    for i, start in enumerate(marks):
        end = marks[i + 1] if i + 1 < len(marks) else len(kappa) - 1
        out.append(kappa[start:end + 1])
    return out


def _first_hopeless(s: _Spec, task: Formula, word: Sequence[frozenset[str]], where: str,
                    times: Sequence[int]) -> tuple[int, str] | None:
    """``(time, note)``: the layer-0 time of the first letter after which ``word`` is no longer
    possibly winning, and a note when that is already its first letter; None when it still is
    possibly winning (that only gets lost, never regained, as a word grows, so a bisection
    finds it)."""
    if _possible(s, task, word, where, times[len(word) - 1]):
        return None
    lo, hi = 1, len(word)  # word[:hi] is hopeless; find the shortest hopeless prefix
    while lo < hi:
        mid = (lo + hi) // 2
        if _possible(s, task, word[:mid], where, times[mid - 1]):
            lo = mid + 1
        else:
            hi = mid
    note = ""
    if hi == 1:
        note = (" from the initial letter on" if times[0] == 0 else
                f" from its first letter on (the context was entered at step {times[0]})")
    return times[hi - 1], note


def _check_local_plays(s: _Spec, layering: Layering, play: Sequence[tuple],
                       failures: _Failures, verdict: str, admissible: bool) -> None:
    done = verdict == "DONE" and admissible
    # A task that its context's play cannot meet from the initial letter on is a property of
    # the problem, not of the controller: Algorithm 1 has UnReal at step 0 and stops there.
    stopped_at_start = verdict == "STUCK" and len(play) == 1
    for layer in range(layering.top, -1, -1):
        pieces = local_projected_plays(layering, play, layer, own_first=True)
        times = _piece_times(layering, play, layer)
        if layer >= layering.top and s.spec.infinite:
            continue  # an (ltl) top task: hrspec.controller.laps reads the infinite top play
        for m, (context, piece) in enumerate(pieces):
            task = s.task(layer, context)
            here = s.context_name(layer, context)
            finished = m + 1 < len(pieces)
            if finished:
                target = s.name(layer, pieces[m + 1][0])
                where = f"{_LAYER_NAMES[layer]}, {here} -> {target}"
                owner = context_of(s.world, layer, piece[-1][1])
                if owner != target:
                    failures.add(_SOUND, times[m][-1], f"{where}: the exit letter is in {owner},"
                                 f" not in {target}")
                    continue
                inside = s.word(layer, context, piece[:-1])
                if s.met(task, inside):
                    continue
                hopeless = _first_hopeless(s, task, inside, where, times[m])
                if hopeless is not None:
                    failures.add(_SOUND, hopeless[0], f"{where}: the local play can no longer "
                                 f"satisfy {s.task_text(layer, context)}{hopeless[1]}")
                    continue
                reading = ("no non-empty prefix of the local play before the exit letter "
                           "satisfies" if s.semantics == "prefix" else
                           "the local play before the exit letter does not satisfy")
                failures.add(_SOUND, times[m][-1], f"{where}: {reading} "
                             f"{s.task_text(layer, context)} (the exit letter does not count)")
                continue
            word = s.word(layer, context, piece)
            where = (f"{_LAYER_NAMES[layer]}, {here}" if layer < layering.top
                     else f"top layer, {here}")
            play_name = "local play" if layer < layering.top else "projected play"
            hopeless = _first_hopeless(s, task, word, where, times[m])
            if hopeless is not None and not (stopped_at_start and hopeless[0] == 0):
                failures.add(_SOUND, hopeless[0], f"{where}: the {play_name} can no longer "
                             f"satisfy {s.task_text(layer, context)}{hopeless[1]}")
            elif done and not s.met(task, word):
                failures.add(_FINITE, len(play) - 1, f"{where}: DONE but the {play_name} does "
                             f"not satisfy {s.task_text(layer, context)}")


def _possible(s: _Spec, task: Formula, word: Sequence[frozenset[str]], where: str,
              step: int) -> bool:
    try:
        return s.possible(task, word)
    except LimitExceededError as exc:
        raise LimitExceededError(f"monitor of {where} at step {step}: {exc}") from None


def _check_answers(s: _Spec, layering: Layering, play: Sequence[tuple], records: Sequence,
                   failures: _Failures) -> None:
    top = layering.top
    for record in records:
        if record.y is None:
            continue
        k = record.k
        for layer in range(1, top + 1):
            before = alpha_s_up(layering, layer, play[k][1])
            after = alpha_s_up(layering, layer, play[k + 1][1])
            if before == after:
                continue
            answer = getattr(record.layers[top - layer], "answer", _MISSING)
            if answer is _MISSING:
                continue
            if answer != after:
                said = "no move" if answer is None else ("stay" if answer == before else
                                                         f"{answer}")
                failures.add(_LEMMA_A, k, f"the {_LAYER_NAMES[layer]} moved from {before} to "
                             f"{after} but its strategy answered {said} at that step")


def _check_stuck(s: _Spec, layering: Layering, play: Sequence[tuple], verdict: str,
                 records: Sequence, stuck: tuple | None, failures: _Failures) -> None:
    top = layering.top
    last = len(play) - 1
    ended = bool(records) and records[-1].y is None
    if verdict == "RUNNING":
        if ended:
            failures.add(_STUCK, last, "the play ended but the verdict is RUNNING")
        return
    if records and not ended:
        failures.add(_STUCK, last, f"the verdict is {verdict} but the play did not end")
    if verdict == "DONE":
        return
    if stuck is None:
        failures.add(_STUCK, last, "STUCK without a layer")
        return
    if len(stuck) not in (2, 3):
        raise ValueError(f"stuck is (layer, context) or (layer, context, cause), not {stuck!r}")
    layer, context = stuck[0], stuck[1]
    cause = stuck[2] if len(stuck) == 3 else None
    if not isinstance(layer, int) or not 0 <= layer <= top:
        failures.add(_STUCK, last, f"STUCK at layer {layer!r}, which is not a layer")
        return
    here = None if layer >= top else alpha_s_up(layering, layer + 1, play[-1][1])
    if here != context:
        failures.add(_STUCK, last, f"STUCK in {s.context_name(layer, context)} but the play is "
                     f"in {s.context_name(layer, here)} at the {_LAYER_NAMES[layer]}")
    if cause is not None and cause not in _CAUSES:
        failures.add(_STUCK, last, f"unknown cause {cause!r} (one of {', '.join(_CAUSES)})")
        return
    if not records:
        return
    statuses = {st.layer: st for st in records[-1].layers}
    stuck_layers = [l for l in range(top, -1, -1) if statuses[l].stuck]
    if not stuck_layers:
        failures.add(_STUCK, last, "STUCK but no layer is without a move at the last step")
        return
    topmost = stuck_layers[0]
    if topmost != layer:
        failures.add(_STUCK, last, f"STUCK reported at the {_LAYER_NAMES[layer]}, but the "
                     f"topmost layer without a move is the {_LAYER_NAMES[topmost]}")
        return
    if stuck_layers != list(range(layer, -1, -1)):
        failures.add(_STUCK, last, f"a layer below the {_LAYER_NAMES[layer]} still has a move")
    status = statuses[layer]
    if status.context != context:
        failures.add(_STUCK, last, f"STUCK reported in {s.context_name(layer, context)}, the "
                     f"record says {s.context_name(layer, status.context)}")
    realizable = getattr(status, "realizable", _MISSING)
    if cause == "unrealizable" and realizable is not _MISSING and realizable:
        failures.add(_STUCK, last, f"cause 'unrealizable', but the {_LAYER_NAMES[layer]}'s "
                     f"strategy in {s.context_name(layer, context)} wins from its history")
    elif cause == "environment":
        prev = {st.layer: st for st in records[-2].layers}.get(layer) if len(records) > 1 else None
        if prev is None:
            failures.add(_STUCK, last, "cause 'environment' at the first step: no earlier "
                         "winning history to leave")
        elif (prev.context != context or prev.target != status.target
              or not getattr(prev, "realizable", True)):
            failures.add(_STUCK, last, f"cause 'environment', but at the previous step the "
                         f"{_LAYER_NAMES[layer]} did not play a winning strategy for the same "
                         f"context and target (context {prev.context}, target {prev.target}, "
                         f"winning {getattr(prev, 'realizable', '?')})")


def check_play(spec: LoadedSpec, layering: Layering, play: Sequence[tuple], verdict: str, *,
               records: Sequence = (), admissible: bool = False,
               stuck: tuple | None = None, semantics: str = "whole") -> MonitorReport:
    """Check the theorems on a play of the controller.

    Parameters
    ----------
    spec : LoadedSpec
    layering : Layering
        The world's layering (α_s, α_e, r), with layers 0 (cells), 1 (rooms), 2 (floors).
    play : sequence of (x, y)
        The layer-0 play, initial letter first.
    verdict : {"DONE", "STUCK", "RUNNING"}
    records : sequence of StepRecord
        The controller's step records (step 0 first); needed by ``lem:SoundnessRecursivePlay:A``
        and by the layer and cause checks of ``thm:GotStuck``.
    admissible : bool
        Whether the environment played inside the assumption (enables ``thm:FiniteWinningPlays``).
    stuck : (layer, context, cause) or (layer, context), optional
        What the controller reported for a STUCK play; ``cause`` is ``"unrealizable"``, ``"environment"`` or ``"system"``.
    semantics : {"whole", "prefix"}
        How a task reads a local play.

    Returns
    -------
    MonitorReport
        ``ok``, or the failure at the earliest step.

    Raises
    ------
    ValueError
        For inconsistent inputs (records that do not match the play, an unknown verdict or
        semantics).
    LimitExceededError
        If deciding whether a play can still satisfy its task exceeds the evaluator's bound.
    """
    records = tuple(records)
    _check_inputs(layering, play, verdict, records, semantics)
    s = _Spec(spec, semantics, layering.top)
    failures = _Failures()
    _check_local_plays(s, layering, play, failures, verdict, admissible)
    _check_answers(s, layering, play, records, failures)
    _check_stuck(s, layering, play, verdict, records, stuck, failures)
    return failures.report()
