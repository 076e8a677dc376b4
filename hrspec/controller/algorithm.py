"""The dynamic hierarchical strategy of the paper's Algorithm 1 (``def:F``).

At every step the controller senses the next layer-0 environment state, computes each layer's
local environment state bottom-up (``equ:F:plxd``), decides each layer's strategy top-down
(``equ:F:flk``) with the predicates ``Win``, ``Done``, ``GotStuck`` (``equ:F:Win`` …
``equ:F:GotStuck``) and ``UnReal`` (``equ:F:UnReal``), plays the layer-0 move (``equ:F:yk``)
and updates the local histories (``equ:F:LH``). Local games are solved through a
:class:`HierarchicalProblem`, which also caches solutions by (layer, context, target).

Two rules keep every play sound where layers run at different speeds (see ``docs``):

* the *gate*: a layer-0 move that changes the state of a layer l ≥ 1 is played only when
  layer l's strategy answers that state at this step (``equ:F:nu``,
  ``lem:SoundnessRecursivePlay:A``); otherwise another move of layer 0 that keeps its play
  possibly winning (waiting first);
* *committed requests*: a layer keeps its target while the layer above answers "stay", and the
  layer above answers the target the layer below is heading for when that keeps it winning.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field

from hrspec.hierarchy.plays import alpha_e_up, alpha_s_up
from hrspec.hierarchy.protocols import HierarchicalProblem, Letter, LocalStrategy

__all__ = ["LocalStrategy", "HierarchicalProblem", "LayerStatus", "StepRecord", "Controller"]


@dataclass(frozen=True, slots=True)
class LayerStatus:
    """One layer's state after deciding its strategy at one step: ``answer`` is the state
    its strategy answered (the next state it asks for; its own state for "stay"; None for no
    move), ``realizable`` whether that strategy wins from the local history."""

    layer: int
    context: Hashable
    state: Hashable
    target: Hashable | None
    history_length: int
    resolved: bool
    won: bool
    done: bool
    stuck: bool
    replanned: bool = False
    answer: Hashable | None = None
    realizable: bool = True


@dataclass(frozen=True, slots=True)
class StepRecord:
    """What happened at one step k: the sensed ``x(k+1)``, the move ``y(k+1)`` (None when the
    play ended) and every layer's status, top layer first."""

    k: int
    x: Hashable
    y: Hashable | None
    layers: tuple[LayerStatus, ...]
    seconds: float
    solve_seconds: float


@dataclass(slots=True)
class _Layer:
    context: Hashable = None
    target: Hashable | None = None
    strategy: LocalStrategy | None = None
    history: list[Letter] = field(default_factory=list)


class Controller:
    """Runs Algorithm 1 one step at a time.

    Parameters
    ----------
    problem : HierarchicalProblem
        The local games, specifications and solver.
    replan : bool
        When ``f^l_{νν'}`` is unrealizable, ask the layer above for another move before
        declaring the play stuck (beyond the paper: see ``docs``).
    """

    def __init__(self, problem: HierarchicalProblem, *, replan: bool = False) -> None:
        self.problem = problem
        self.replan = replan
        self.top = problem.layering.top
        x0, y0 = problem.initial
        self.play: list[Letter] = [(x0, y0)]
        self.layers = [_Layer() for _ in range(self.top + 1)]
        for l, layer in enumerate(self.layers):
            layer.context = self._context(l, y0)
            x_l = self._local_env(l, x0, y0, layer.context)
            layer.history = [(x_l, alpha_s_up(problem.layering, l, y0))]
        self.finished: str | None = None
        self.stuck_at: tuple[int, Hashable, str, str] | None = None
        self.solve_seconds = 0.0
        self.solves = 0
        self.replans = 0
        self.waits = 0  # moves the gate replaced
        self._banned: list[set] = [set() for _ in range(self.top + 1)]
        self._entered = [True] * (self.top + 1)  # context entered since the layer last solved

    def replan_flags(self, layer: int) -> tuple[bool, frozenset]:
        """Whether ``layer``'s context was entered since the layer last solved, and the
        targets ``--replan`` has banned at that layer."""
        return self._entered[layer], frozenset(self._banned[layer])

    def _context(self, layer: int, y: Hashable) -> Hashable:
        if layer >= self.top:
            return None
        return alpha_s_up(self.problem.layering, layer + 1, y)

    def _local_env(self, layer: int, x: Hashable, y_prev: Hashable, context: Hashable) -> Hashable:
        lay = self.problem.layering
        x_l = alpha_e_up(lay, layer, x, y_prev)
        return x_l if layer >= self.top else lay.restrict(layer, context, x_l)

    def _solve(self, layer: int, context: Hashable, target: Hashable | None) -> LocalStrategy:
        start = time.perf_counter()
        strategy = self.problem.strategy(layer, context, target, self.layers[layer].history[0])
        self.solve_seconds += time.perf_counter() - start
        self.solves += 1
        return strategy

    def step(self, x_new: Hashable) -> StepRecord:
        """One round of Algorithm 1 with the sensed environment state ``x_new`` = x(k+1)."""
        if self.finished is not None:
            raise RuntimeError(f"the play has ended ({self.finished})")
        started = time.perf_counter()
        solve_before = self.solve_seconds
        k = len(self.play) - 1
        xs = [self._local_env(l, x_new, self.play[-1][1], self.layers[l].context)
              for l in range(self.top + 1)]
        statuses: list[LayerStatus] = []
        answers: list[Hashable | None] = [None] * (self.top + 1)
        done_above = True
        stuck_above = False
        requested: Hashable | None = None
        upper: LocalStrategy | None = None
        f: LocalStrategy | None = None
        for l in range(self.top, -1, -1):
            layer = self.layers[l]
            history = layer.history
            resolved = False
            h: LocalStrategy | None = None
            if l == self.top:
                if layer.strategy is None:
                    layer.strategy = self._solve(l, None, None)
                    resolved = True
                f = h = layer.strategy
            elif stuck_above:
                f = None
            elif done_above:
                f, resolved = self._strategy(l, layer, None)
                h = f
            else:
                f, resolved = self._strategy(l, layer, self._target(l, layer, requested))
            won = bool(f.won(history)) if f is not None else False
            move = f.move(history, xs[l], k, self._heading(l)) if f is not None else None
            replanned = False
            if (move is None and self.replan and f is not None and h is None
                    and not f.realizable and upper is not None):
                found = self._replan(l, layer, upper, xs[l + 1], xs[l], k)
                if found is not None:
                    f, move = found
                    replanned = resolved = True
                    self._readopt(l + 1, upper, xs[l + 1], k, answers, statuses)
            done = done_above and won and h is not None and move is None
            stuck = not done and move is None
            if stuck and not stuck_above and self.stuck_at is None:
                self.stuck_at = (l, layer.context, *self._why(f, resolved, k))
            answers[l] = move
            statuses.append(LayerStatus(l, layer.context, history[-1][1], layer.target,
                                        len(history), resolved, won, done, stuck, replanned,
                                        move, bool(f.realizable) if f is not None else False))
            requested = move
            done_above, stuck_above = done, stuck
            upper = f
        y_new = None
        if done_above:
            self.finished = "DONE"
        elif not stuck_above:
            y_new, stuck_layer = self._gate(answers, f, x_new, xs[0], k)
            if stuck_layer is not None:
                for l in range(stuck_layer + 1):
                    i = self.top - l
                    statuses[i] = dataclasses.replace(
                        statuses[i], stuck=True,
                        realizable=statuses[i].realizable and l != stuck_layer)
                stuck_above = True
        if stuck_above:
            self.finished = "STUCK"
        elif y_new is not None:
            self._advance(x_new, y_new)
        return StepRecord(k, x_new, y_new, tuple(statuses), time.perf_counter() - started,
                          self.solve_seconds - solve_before)

    def _why(self, f: LocalStrategy | None, resolved: bool, k: int) -> tuple[str, str]:
        """``(reason, cause)`` of a layer without a move (``equ:F:GotStuck``)."""
        if f is None:
            return "no strategy", "unrealizable"
        cause = getattr(f, "cause", "") or ("unrealizable" if not f.realizable else "system")
        if cause == "unrealizable" and not resolved:
            cause = "system"  # the strategy won from an earlier history: a refused move left it
        if cause == "unrealizable":
            return f.reason or "the local specification has no winning strategy from here", cause
        if cause == "environment":
            return (f"the environment's move at step {k + 1} left the strategy's winning "
                    f"region"), cause
        return ("no move keeps the local specification possible (the layers above did not "
                "allow the robot's move)"), cause

    def _target(self, l: int, layer: _Layer, requested: Hashable | None) -> Hashable | None:
        """The target of layer ``l``'s game: the layer above's answer, except that a "stay"
        answer (the context itself) or a replaced target keeps the target already pursued in
        this context; the gate still lets the play change context only when the layer above
        answers that context (:meth:`_gate`)."""
        kept = (layer.target is not None and layer.target != layer.context
                and not self._entered[l])
        if kept and (requested == layer.context or requested in self._banned[l]):
            return layer.target
        return requested

    def _heading(self, l: int) -> Hashable | None:
        """The context the layer below ``l`` is heading for (its target in the context it
        has not left since it was set), or None."""
        if l == 0:
            return None
        below = self.layers[l - 1]
        if below.target is None or below.target == below.context or self._entered[l - 1]:
            return None
        return below.target

    def _gate(self, answers: Sequence[Hashable | None], f0: LocalStrategy | None,
              x_new: Hashable, x0: Hashable, k: int) -> tuple[Hashable | None, int | None]:
        """``(move, None)``: the layer-0 move to play — the strategy's own move when every
        layer whose state it changes answered exactly that state at this step (``equ:F:nu``,
        ``lem:SoundnessRecursivePlay:A``) and every context it enters admits its first letter,
        else the best other move of layer 0 that passes (waiting is one). ``(None, l)`` when
        there is none: layer ``l`` is stuck (a context its target needs can be entered by no
        first letter at all, or, with ``l`` = 0, no move passes)."""
        lay = self.problem.layering
        y_k = self.play[-1][1]
        ups = [alpha_s_up(lay, j, y_k) for j in range(self.top + 1)]
        admits = getattr(self.problem, "admits", None)
        barred: list[tuple[int, Hashable, Hashable]] = []

        def allowed(y: Hashable) -> bool:
            for j in range(1, self.top + 1):
                yj = alpha_s_up(lay, j, y)
                if yj == ups[j]:
                    continue
                if answers[j] != yj:
                    return False
                new = self._context(j - 1, y)
                letter = (self._local_env(j - 1, x_new, y_k, new), alpha_s_up(lay, j - 1, y))
                if admits is not None and not admits(j - 1, new, letter):
                    if not admits(j - 1, new, letter, any_env=True):
                        barred.append((j - 1, new, letter[1]))
                    return False
            return True

        if answers[0] is not None and allowed(answers[0]):
            return answers[0], None
        if barred:
            l, new, at = barred[0]
            self.stuck_at = (l, self.layers[l].context,
                             f"its target {new} cannot be entered: the first letter of a local "
                             f"play entering at {at} violates the task of {new}, whatever the "
                             f"environment does", "unrealizable")
            return None, l
        options = getattr(f0, "options", None)
        if options is not None:
            for y in options(self.layers[0].history, x0, k):
                if allowed(y):
                    self.waits += 1
                    return y, None
        self.stuck_at = (0, self.layers[0].context,
                         "the layers above do not allow the move of the cell layer now, and "
                         "no other move keeps its specification possible", "system")
        return None, 0

    def _readopt(self, l: int, upper: LocalStrategy, x_upper: Hashable, k: int,
                 answers: list, statuses: list) -> None:
        """After a replan below, ask layer ``l`` again with the new target as its preferred
        move: its answer (recorded) is the replanned target when that keeps it winning."""
        move = upper.move(self.layers[l].history, x_upper, k, self._heading(l))
        answers[l] = move
        i = self.top - l
        statuses[i] = dataclasses.replace(statuses[i], answer=move)

    def _replan(self, l: int, layer: _Layer, upper: LocalStrategy, x_upper: Hashable,
                x_here: Hashable, k: int) -> tuple[LocalStrategy, Hashable] | None:
        """``--replan``: the first other non-dominated move of the layer above whose local
        game below is realizable and has a move now; None when there is none. The layer
        above adopts it (:meth:`_readopt`, :meth:`_heading`)."""
        above = self.layers[l + 1]
        alternatives = getattr(upper, "alternatives", None)
        if alternatives is None:
            return None
        here = above.history[-1][1]
        for target in alternatives(above.history, x_upper, k):
            if target in (layer.target, here) or target in self._banned[l]:
                continue
            strategy = self._solve(l, layer.context, target)
            move = strategy.move(layer.history, x_here, k)
            if move is not None and strategy.realizable:
                self._banned[l].add(layer.target)
                layer.strategy, layer.target = strategy, target
                self._entered[l] = False
                self.replans += 1
                return strategy, move
        return None

    def _strategy(self, l: int, layer: _Layer, target: Hashable | None) -> tuple[LocalStrategy, bool]:
        if layer.strategy is not None and layer.target == target and not self._entered[l]:
            return layer.strategy, False
        layer.strategy = self._solve(l, layer.context, target)
        layer.target = target
        self._entered[l] = False
        return layer.strategy, True

    def _advance(self, x_new: Hashable, y_new: Hashable) -> None:
        lay = self.problem.layering
        y_prev = self.play[-1][1]
        self.play.append((x_new, y_new))
        for l in range(self.top + 1):
            layer = self.layers[l]
            y_l_prev = alpha_s_up(lay, l, y_prev)
            y_l = alpha_s_up(lay, l, y_new)
            if l > 0 and y_l == y_l_prev:
                continue  # no event at this layer: projected plays record changes only
            new_context = self._context(l, y_new)
            letter = (self._local_env(l, x_new, y_prev, new_context), y_l)
            if new_context != layer.context:  # the new context reads its own variables
                self._banned[l].clear()
                layer.history = [letter]
                layer.context = new_context
                self._entered[l] = True
            else:
                layer.history.append(letter)
