"""The protocols of the hierarchical game the controller plays (Algorithm 1, ``def:F``).

A :class:`HierarchicalProblem` gives the layering, the initial letter and, per (layer, context,
target), a :class:`LocalStrategy` solving that local game; a :class:`~hrspec.hierarchy.plays.Layering`
gives the abstraction maps. :class:`hrspec.world.problem.WorldProblem` is the problem of a
``.hrs`` world; the controller (:mod:`hrspec.controller.algorithm`) needs nothing else.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from typing import Any, Protocol

from hrspec.hierarchy.plays import Layering

__all__ = ["Letter", "Layering", "LocalStrategy", "HierarchicalProblem"]

#: A letter of a play: (environment state, system state). The state types differ from layer to
#: layer (a world's layer 0 has door settings and poses, its upper layers names), so the
#: protocols leave them open.
Letter = tuple[Any, Any]


class LocalStrategy(Protocol):
    """A possibly winning strategy of one local game (``def:SolAA``).

    ``realizable`` says whether the strategy wins from the history of the last :meth:`move`
    call (the paper's ``Sol(G, {γ}, …)``), ``reason`` why not. For ``--replan`` a strategy may
    also offer ``alternatives(history, x_new, step)``: its other moves that keep its value,
    and for lasso detection on infinite plays ``run_key(history)``: a hashable value that
    decides its future answers together with the letters it is then given.
    """

    @property
    def realizable(self) -> bool:
        """Whether the strategy wins from the history of the last :meth:`move` call."""

    @property
    def reason(self) -> str:
        """Why not, in words (empty when realizable)."""

    @property
    def cause(self) -> str:
        """Why there is no move: ``"unrealizable"``, ``"environment"`` or ``"system"``."""

    def move(self, history: Sequence[Letter], x_new: Any, step: int,
             prefer: Hashable | None = None) -> Any:
        """The next system state after ``history`` when the environment moved to ``x_new``
        at time ``step``; ``None`` where the strategy blocks (no move, or the finite-word task
        is already won). Consecutive calls at consecutive steps with an unchanged history
        mean the system stayed (no event at this layer) — strategies with memory may use it.
        ``prefer`` is the context the layer below is heading for: a strategy answers it when
        that keeps it winning. ``cause`` says why there is no move: ``"unrealizable"``,
        ``"environment"`` or ``"system"``."""

    def options(self, history: Sequence[Letter], x_new: Any, step: int) -> list[Any]:
        """The moves that keep the local play possibly winning, best first (the controller
        plays another one when the gate refuses the strategy's move)."""

    def won(self, history: Sequence[Letter]) -> bool:
        """Whether the local history satisfies the context's own task (``Win``)."""


class HierarchicalProblem(Protocol):
    """What the controller needs from a hierarchical reactive game."""

    @property
    def layering(self) -> Layering:
        """The abstraction maps of the problem's layers."""

    @property
    def initial(self) -> Letter:
        """The first letter of every play."""

    def admits(self, layer: int, context: Hashable, letter: Letter) -> bool:
        """Whether a local play of ``context`` starting with ``letter`` can still meet the
        context's task (optional: a problem without it admits every letter)."""

    def strategy(self, layer: int, context: Hashable, target: Hashable | None,
                 start: Letter | None = None) -> LocalStrategy:
        """``h^l`` (``target`` None) or ``f^l_{νν'}`` for ν = ``context`` and ν' = ``target``.

        At the top layer ``context`` is None. ``start`` is the first letter of the local
        history the strategy will be asked about (None: any): an implementation may solve
        only the part of the local game such histories reach. Implementations cache.
        """
