"""Objectives as values, one dispatching zero-sum solve, parity encodings and cooperative games."""

from __future__ import annotations

from array import array
from dataclasses import dataclass

from hrspec.errors import GameError
from hrspec.games.arena import Arena
from hrspec.solver.attractor import solve_reachability, solve_safety, vertex_mask
from hrspec.solver.buchi import solve_buchi, solve_cobuchi
from hrspec.solver.parity import solve_parity
from hrspec.solver.zero_sum import ZeroSumSolution

__all__ = ["Reach", "Safety", "Buchi", "CoBuchi", "Parity", "Objective", "solve_zero_sum",
           "as_parity", "solve_cooperative"]


def _player(p: int) -> None:
    if p not in (0, 1):
        raise GameError(f"objective: player must be 0 or 1, not {p!r}")


@dataclass(frozen=True, slots=True)
class Reach:
    """``player`` wins plays that visit ``target`` (``F target``)."""

    target: frozenset[int]
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "target", frozenset(self.target))
        _player(self.player)


@dataclass(frozen=True, slots=True)
class Safety:
    """``player`` wins plays that never leave ``safe`` (``G safe``)."""

    safe: frozenset[int]
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "safe", frozenset(self.safe))
        _player(self.player)


@dataclass(frozen=True, slots=True)
class Buchi:
    """``player`` wins plays that visit ``target`` infinitely often (``GF target``)."""

    target: frozenset[int]
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "target", frozenset(self.target))
        _player(self.player)


@dataclass(frozen=True, slots=True)
class CoBuchi:
    """``player`` wins plays that eventually stay in ``target`` (``FG target``)."""

    target: frozenset[int]
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "target", frozenset(self.target))
        _player(self.player)


@dataclass(frozen=True, slots=True)
class Parity:
    """Max-parity: ``player`` wins iff the largest priority seen infinitely often has
    ``player``'s parity (even for player 0)."""

    priorities: tuple[int, ...]
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "priorities", tuple(self.priorities))
        _player(self.player)
        for p in self.priorities:
            if not isinstance(p, int) or p < 0:
                raise GameError(f"parity objective: priority {p!r} is not a non-negative integer")


Objective = Reach | Safety | Buchi | CoBuchi | Parity


def solve_zero_sum(arena: Arena, objective: Objective, algorithm: str = "zielonka"
                   ) -> ZeroSumSolution:
    """Solve the zero-sum game of ``objective`` on ``arena``.

    ``algorithm`` selects the parity algorithm for :class:`Parity` objectives.
    """
    if isinstance(objective, Reach):
        return solve_reachability(arena, objective.target, objective.player)
    if isinstance(objective, Safety):
        return solve_safety(arena, objective.safe, objective.player)
    if isinstance(objective, Buchi):
        return solve_buchi(arena, objective.target, objective.player)
    if isinstance(objective, CoBuchi):
        return solve_cobuchi(arena, objective.target, objective.player)
    if isinstance(objective, Parity):
        return solve_parity(arena, objective.priorities, algorithm)
    raise GameError(f"unknown objective {objective!r}")


def _sinks(arena: Arena, mask) -> Arena:
    off, tgt = arena.succ_offsets, arena.succ_targets
    new_off = array("i", [0])
    new_tgt = array("i")
    for v in range(arena.num_vertices):
        if mask[v]:
            new_tgt.append(v)
        else:
            new_tgt.extend(tgt[off[v]:off[v + 1]])
        new_off.append(len(new_tgt))
    return Arena.from_csr(arena.owner, new_off, new_tgt, arena.names, arena.labels)


def as_parity(arena: Arena, objective: Objective) -> tuple[Arena, list[int]]:
    """An equivalent max-parity game (even = player 0) of ``objective``.

    Reachability targets and unsafe vertices become absorbing (self-loop) vertices,
    so the returned arena may differ from ``arena`` in its edges (never its vertices).
    """
    n = arena.num_vertices
    p = objective.player
    good = lambda level: 2 * level + p  # noqa: E731 - priority won by `player`
    bad = lambda level: 2 * level + 1 - p  # noqa: E731
    if isinstance(objective, Reach):
        m = vertex_mask(arena, objective.target)
        return _sinks(arena, m), [good(1) if m[v] else bad(0) for v in range(n)]
    if isinstance(objective, Safety):
        m = vertex_mask(arena, objective.safe)
        return _sinks(arena, bytearray(1 - b for b in m)), [good(0) if m[v] else bad(1) for v in range(n)]
    if isinstance(objective, Buchi):
        m = vertex_mask(arena, objective.target)
        return arena, [good(1) if m[v] else bad(0) for v in range(n)]
    if isinstance(objective, CoBuchi):
        m = vertex_mask(arena, objective.target)
        return arena, [good(0) if m[v] else bad(1) for v in range(n)]
    if isinstance(objective, Parity):
        if len(objective.priorities) != n:
            raise GameError(f"parity objective: {len(objective.priorities)} priorities for {n} vertices")
        return arena, list(objective.priorities)
    raise GameError(f"unknown objective {objective!r}")


def solve_cooperative(arena: Arena, objective: Objective, algorithm: str = "zielonka"
                      ) -> ZeroSumSolution:
    """The cooperative game: both players help ``objective.player``.

    Returns a :class:`ZeroSumSolution` of the one-player game where ``objective.player``
    owns every vertex: ``winner[v] == player`` iff some play from ``v`` satisfies
    the objective, and ``choice`` gives a witness move at every such vertex.
    """
    one = arena.with_owner(bytes([objective.player]) * arena.num_vertices)
    sol = solve_zero_sum(one, objective, algorithm)
    stats = dict(sol.stats)
    stats["cooperative"] = True
    return ZeroSumSolution(sol.winner, sol.choice, sol.owner, stats)
