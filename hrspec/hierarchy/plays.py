"""Abstract plays, timescales, projected plays and local projected plays (paper Sec. 3–4).

A play is a sequence of letters ``(x, y)`` (environment state, system state) of layer 0.
A :class:`Layering` gives the one-step abstraction maps α_s^l, α_e^l (l ≥ 1) and the
context restrictions r^l_ν. Equation labels refer to the paper:

* :func:`abstract_play` — ``(equ:pil)``: ``x^l(k) = α_e^{l↑}(x(k), y(k-1))``, ``y^l(k) = α_s^{l↑}(y(k))``;
* :func:`timescale` — ``(equ:kappa)``: the times at which ``y^l`` changes, starting with 0
  (the identity at layer 0);
* :func:`projected_play` — ``(equ:projpi)``;
* :func:`local_projected_plays` — ``(equ:pld)`` and ``(def:plPdm)``: the local plays of each
  context visited at layer ``l``, consecutive ones overlapping by one letter whose environment
  part is restricted to the context being left.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

__all__ = [
    "Layering",
    "ExplicitLayering",
    "alpha_s_up",
    "alpha_e_up",
    "abstract_play",
    "timescale",
    "projected_play",
    "kappa_between",
    "local_projected_plays",
]

Letter = tuple[Any, Any]


class Layering(Protocol):
    """Abstraction maps of a layering with layers ``0 .. top``."""

    @property
    def top(self) -> int:
        """The highest layer L."""

    def alpha_s(self, layer: int, y: Hashable) -> Hashable:
        """α_s^l : Y^{l-1} → Y^l (``layer`` ≥ 1)."""

    def alpha_e(self, layer: int, x: Hashable, y: Hashable) -> Hashable:
        """α_e^l : X^{l-1} × Y^{l-1} → X^l (``layer`` ≥ 1)."""

    def restrict(self, layer: int, context: Hashable, x: Hashable) -> Hashable:
        """r^l_ν : X^l → X^l_ν (the identity at the top layer)."""


@dataclass(frozen=True, slots=True)
class ExplicitLayering:
    """A layering given by Python callables (for small explicit games and tests).

    ``alpha_s[l-1]`` and ``alpha_e[l-1]`` are the maps of layer ``l``; ``restrict[l]`` is r^l
    (``restrict`` may be shorter than ``top + 1``: missing layers restrict to the identity).
    """

    alpha_s_maps: tuple[Callable[[Hashable], Hashable], ...]
    alpha_e_maps: tuple[Callable[[Hashable, Hashable], Hashable], ...]
    restrict_maps: tuple[Callable[[Hashable, Hashable], Hashable], ...] = field(default=())

    def __post_init__(self) -> None:
        if len(self.alpha_s_maps) != len(self.alpha_e_maps):
            raise ValueError("alpha_s and alpha_e need one map per layer above 0")

    @property
    def top(self) -> int:
        return len(self.alpha_s_maps)

    def alpha_s(self, layer: int, y: Hashable) -> Hashable:
        return self.alpha_s_maps[layer - 1](y)

    def alpha_e(self, layer: int, x: Hashable, y: Hashable) -> Hashable:
        return self.alpha_e_maps[layer - 1](x, y)

    def restrict(self, layer: int, context: Hashable, x: Hashable) -> Hashable:
        if layer >= self.top or layer >= len(self.restrict_maps):
            return x
        return self.restrict_maps[layer](context, x)


def alpha_s_up(layering: Layering, layer: int, y: Hashable) -> Hashable:
    """α_s^{l↑}: the layer-``layer`` abstraction of a layer-0 system state (``equ:Rup:y``)."""
    for l in range(1, layer + 1):
        y = layering.alpha_s(l, y)
    return y


def alpha_e_up(layering: Layering, layer: int, x: Hashable, y: Hashable) -> Hashable:
    """α_e^{l↑}(x, y) with the intermediate system states abstracted alongside (``equ:Rup:x``)."""
    for l in range(1, layer + 1):
        x, y = layering.alpha_e(l, x, y), layering.alpha_s(l, y)
    return x


def abstract_play(layering: Layering, play: Sequence[Letter], layer: int) -> list[Letter]:
    """π^l of a layer-0 play (``equ:pil``); the environment part reads the previous system state."""
    if not play:
        return []
    x0, y0 = play[0]
    out = [(alpha_e_up(layering, layer, x0, y0), alpha_s_up(layering, layer, y0))]
    for k in range(1, len(play)):
        x, y = play[k]
        out.append((alpha_e_up(layering, layer, x, play[k - 1][1]), alpha_s_up(layering, layer, y)))
    return out


def timescale(abstract: Sequence[Letter], layer: int | None = None) -> list[int]:
    """κ^l (``equ:kappa``): 0 and every time at which the system state changes; the identity
    at layer 0 (every step of the play is an event there)."""
    if not abstract:
        return []
    if layer == 0:
        return list(range(len(abstract)))
    kappa = [0]
    for k in range(1, len(abstract)):
        if abstract[k][1] != abstract[k - 1][1]:
            kappa.append(k)
    return kappa


def projected_play(layering: Layering, play: Sequence[Letter], layer: int) -> list[Letter]:
    """π̆^l (``equ:projpi``): the abstract play sampled at the times of κ^l."""
    abstract = abstract_play(layering, play, layer)
    return [abstract[k] for k in timescale(abstract, layer)]


def kappa_between(kappa_low: Sequence[int], kappa_high: Sequence[int]) -> list[int]:
    """κ^{l+1}_l (``equ:kappallp1``): positions in κ^l of the events of κ^{l+1}."""
    index = {k: m for m, k in enumerate(kappa_low)}
    try:
        return [index[k] for k in kappa_high]
    except KeyError as exc:  # Lemma lem:kappallp1 guarantees inclusion
        raise ValueError(f"time {exc.args[0]} of the upper timescale is not an event below") from None


def local_projected_plays(layering: Layering, play: Sequence[Letter], layer: int, *,
                          own_first: bool = False) -> list[tuple[Hashable, list[Letter]]]:
    """The sequence π̆↓^l of local projected plays of layer ``layer`` (``def:plPdm``).

    Returns ``(context, local play)`` pairs, one per state of π̆^{l+1}; at the top layer the
    whole projected play with context ``None``. The environment part of each letter at time
    ``κ^l(m)`` is restricted to the context ``y^{l+1}(κ^l(m) - 1)`` (``equ:pld``), so the letter
    shared by two consecutive local plays is restricted to the context being left. With
    ``own_first`` the first letter of each local play is restricted to that play's own context
    instead (hrspec's reading: a context reads its own variables, see ``docs/semantics.md``);
    the previous play keeps its last letter restricted to the context left.
    """
    abstract = abstract_play(layering, play, layer)
    kappa = timescale(abstract, layer)
    if layer >= layering.top:
        return [(None, [abstract[k] for k in kappa])]
    upper = abstract_play(layering, play, layer + 1)
    kappa_up = timescale(upper, layer + 1)
    local: list[Letter] = []
    for _m, k in enumerate(kappa):
        context = upper[k - 1][1] if k > 0 else upper[0][1]
        x, y = abstract[k]
        local.append((layering.restrict(layer, context, x), y))
    marks = kappa_between(kappa, kappa_up)
    out: list[tuple[Hashable, list[Letter]]] = []
    for i, start in enumerate(marks):
        end = marks[i + 1] if i + 1 < len(marks) else len(local) - 1
        context = upper[kappa_up[i]][1]
        piece = local[start:end + 1]
        if own_first and i > 0:
            x, y = abstract[kappa[start]]
            piece[0] = (layering.restrict(layer, context, x), y)
        out.append((context, piece))
    return out
