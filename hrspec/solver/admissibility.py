"""Values and admissibility of one player's prefix-independent objective on an arena.

Per player ``i`` with prefix-independent objective ``φi`` (Brenguier, Raskin, Sassolas
2014): ``Val_i = 1`` where ``i`` wins alone, ``0`` where some play satisfies ``φi`` (both
cooperate), ``-1`` elsewhere; a move of ``i`` from ``s`` to ``t`` is *dominated* when
``Val_i(t) < Val_i(s)``; a *help state* of ``i`` is a vertex of the other player with
``Val_i = 0`` and two successors of value ``≥ 0``; and the outcomes of ``i``'s admissible
strategies are ``Φ_i^adm = G ¬D_i ∧ (φi ∨ FG L_i ∨ GF H_i)``.
"""

from __future__ import annotations

import sys
from array import array
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from hrspec.errors import GameError
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena
from hrspec.solver.attractor import AttractorWorkspace, vertex_mask
from hrspec.solver.buchi import solve_buchi
from hrspec.solver.objectives import Buchi, Objective, Reach, solve_cooperative, solve_zero_sum

__all__ = ["Admissibility", "admissibility", "values", "dominated_edges", "help_states"]


def values(arena: Arena, objective: Objective) -> array:
    """``Val`` of ``objective.player`` per vertex: 1 (wins alone), 0 (wins with help), -1.

    Parameters
    ----------
    arena : Arena
    objective : Objective
        A prefix-independent objective (Büchi, reachability on an absorbing set, ...).

    Returns
    -------
    array('b')
    """
    p = objective.player
    if isinstance(objective, (Reach, Buchi)):
        alone, helped = _regions(arena, objective, p)
        return array("b", [1 if w else (0 if c else -1) for w, c in zip(alone, helped)])
    win = solve_zero_sum(arena, objective).winner
    coop = solve_cooperative(arena, objective).winner
    return array("b", (1 if win[v] == p else (0 if coop[v] == p else -1)
                       for v in range(arena.num_vertices)))


def _backreach(arena: Arena, seeds: Iterable[int], n: int) -> bytearray:
    """Vertices with a path (length >= 0) to ``seeds``."""
    poff, psrc = arena.pred_offsets, arena.pred_sources
    seen = bytearray(n)
    queue = []
    for v in seeds:
        if not seen[v]:
            seen[v] = 1
            queue.append(v)
    for v in queue:
        for u in psrc[poff[v]:poff[v + 1]]:
            if not seen[u]:
                seen[u] = 1
                queue.append(u)
    return seen


def _regions(arena: Arena, objective: Reach | Buchi, p: int) -> tuple[bytearray, bytearray]:
    """``(won by p alone, won by p with help)`` as 0/1 masks, for Reach or Büchi.

    The same regions as :func:`solve_zero_sum` and :func:`solve_cooperative` (winning regions are
    unique), without strategies: the cooperative game is graph search.
    """
    n = arena.num_vertices
    mask = vertex_mask(arena, objective.target)
    targets = [v for v in range(n) if mask[v]]
    if isinstance(objective, Reach):
        ws = AttractorWorkspace(arena)
        win = bytearray(n)
        for v in ws.attract(p, targets, None, None):
            win[v] = 1
        return win, (bytearray(win) if all(win) else _backreach(arena, targets, n))
    sol = solve_buchi(arena, targets, p)
    win = bytearray([w == p for w in sol.winner])
    if all(win):  # who wins alone wins with help
        return win, bytearray(win)
    # Some play visits the targets infinitely often iff it reaches a target with a path
    # back into the set: Z = nu Z. backreach(T & EX Z), iterated from Z = V.
    soff, stgt = arena.succ_offsets, arena.succ_targets
    z = bytearray([1]) * n
    while True:
        zget = z.__getitem__
        seeds = [t for t in targets if any(map(zget, stgt[soff[t]:soff[t + 1]]))]
        z2 = _backreach(arena, seeds, n)
        if z2 == z:
            return win, z
        z = z2


def dominated_edges(arena: Arena, val: Sequence[int], player: int) -> frozenset[tuple[int, int]]:
    """Moves ``(s, t)`` of ``player`` (``s`` owned by it) with ``val[t] < val[s]``."""
    owner, off, tgt = arena.owner, arena.succ_offsets, arena.succ_targets
    return frozenset((s, t) for s in range(arena.num_vertices) if owner[s] == player
                     for t in tgt[off[s]:off[s + 1]] if val[t] < val[s])


def help_states(arena: Arena, val: Sequence[int], player: int) -> frozenset[int]:
    """Vertices of the *other* player where ``val == 0`` and two successors have ``val >= 0``."""
    owner, off, tgt = arena.owner, arena.succ_offsets, arena.succ_targets
    out = []
    for s in range(arena.num_vertices):
        if owner[s] != player and val[s] == 0:
            if sum(1 for t in tgt[off[s]:off[s + 1]] if val[t] >= 0) >= 2:
                out.append(s)
    return frozenset(out)


@dataclass(frozen=True, slots=True)
class Admissibility:
    """Values and admissibility data of one player on one arena.

    Parameters
    ----------
    player : int
        0 (system) or 1 (environment).
    value : array('b')
        ``Val`` per vertex, in {-1, 0, 1}.
    dominated : frozenset of (int, int)
        The player's dominated moves ``D``.
    help : frozenset of int
        Help states ``H`` (vertices of the other player).
    """

    player: int
    value: array
    dominated: frozenset[tuple[int, int]]
    help: frozenset[int]

    def __post_init__(self) -> None:
        if self.player not in (SYSTEM, ENVIRONMENT):
            raise GameError(f"admissibility: player must be 0 or 1, not {self.player!r}")
        if _bad_values(self.value):
            raise GameError("admissibility: values must be -1, 0 or 1")

    @property
    def losing(self) -> frozenset[int]:
        """``L = {Val = -1}``."""
        return frozenset(v for v, x in enumerate(self.value) if x < 0)

    def is_dominated(self, s: int, t: int) -> bool:
        """Whether the move ``s -> t`` is dominated for this player."""
        return (s, t) in self.dominated


def _bad_values(value: Sequence[int]) -> bool:
    """Whether some value is not -1, 0 or 1 (an ``array('b')`` read as bytes)."""
    if isinstance(value, array) and value.typecode == "b":
        return bool(value.tobytes().translate(None, b"\x00\x01\xff"))
    return any(x not in (-1, 0, 1) for x in set(value))


def admissibility(arena: Arena, objective: Objective) -> Admissibility:
    """Values, dominated moves and help states of ``objective.player`` for ``objective``."""
    jit = sys.modules.get("hrspec.solver.admissibility_jit")
    if jit is not None and isinstance(objective, (Reach, Buchi)) and jit.loaded():
        vertex_mask(arena, objective.target)  # the same errors
        val, dominated, helps = jit.admissibility_arrays(arena, objective.target,
                                                         objective.player,
                                                         isinstance(objective, Buchi))
        return Admissibility(objective.player, val, dominated, helps)
    val = values(arena, objective)
    p = objective.player
    return Admissibility(p, val, dominated_edges(arena, val, p), help_states(arena, val, p))
