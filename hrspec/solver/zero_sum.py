"""Solutions of zero-sum two-player games and positional strategies.

A :class:`ZeroSumSolution` stores, per vertex, the winner (0 = system / even player,
1 = environment / odd player) and a choice: for a vertex owned by its winner, the
successor the winner's positional strategy takes; ``-1`` elsewhere.
"""

from __future__ import annotations

from array import array
from dataclasses import dataclass, field
from collections.abc import Iterable, Sequence
from typing import Protocol

from hrspec.errors import GameError
from hrspec.games.arena import Arena

__all__ = ["ZeroSumSolution", "PositionalStrategy", "Solver", "ParitySolver", "TargetSolver"]


@dataclass(frozen=True, slots=True)
class PositionalStrategy:
    """A partial positional strategy of one player.

    Parameters
    ----------
    player : int
        0 or 1.
    choice : array('i')
        ``choice[v]`` is the successor taken at ``v``, or -1 where the strategy blocks
        (vertices of the other player, or outside the winning region).
    """

    player: int
    choice: array

    def __post_init__(self) -> None:
        if self.player not in (0, 1):
            raise GameError(f"strategy: player must be 0 or 1, not {self.player!r}")

    def move(self, vertex: int) -> int | None:
        """The successor chosen at ``vertex``, or None where the strategy blocks."""
        if vertex < 0 or vertex >= len(self.choice):
            return None
        s = self.choice[vertex]
        return None if s < 0 else s

    def domain(self) -> list[int]:
        """Vertices where the strategy moves, increasing."""
        return [v for v, s in enumerate(self.choice) if s >= 0]

    def as_dict(self) -> dict[int, int]:
        """``{vertex: successor}`` on the domain."""
        return {v: s for v, s in enumerate(self.choice) if s >= 0}


@dataclass(frozen=True, slots=True)
class ZeroSumSolution:
    """Winning regions and positional strategies of both players.

    Parameters
    ----------
    winner : bytes
        ``winner[v]`` in {0, 1}; the two regions partition the vertices.
    choice : array('i')
        Successor chosen by the winner at vertices it owns, -1 elsewhere.
    owner : bytes
        The arena's owners (to split ``choice`` into the two strategies).
    stats : dict
        Solver statistics (algorithm, iterations, attractor calls, seconds, ...).
    """

    winner: bytes
    choice: array
    owner: bytes
    stats: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        n = len(self.owner)
        if len(self.winner) != n or len(self.choice) != n:
            raise GameError("solution: winner, choice and owner must have one entry per vertex")

    @property
    def win0(self) -> frozenset[int]:
        """Vertices won by player 0 (the system)."""
        return frozenset(v for v, w in enumerate(self.winner) if w == 0)

    @property
    def win1(self) -> frozenset[int]:
        """Vertices won by player 1 (the environment)."""
        return frozenset(v for v, w in enumerate(self.winner) if w == 1)

    def region(self, player: int) -> frozenset[int]:
        """Winning region of ``player``."""
        return self.win0 if player == 0 else self.win1

    def strategy(self, player: int) -> PositionalStrategy:
        """The winning positional strategy of ``player`` on its region."""
        own, win, ch = self.owner, self.winner, self.choice
        out = array("i", [-1]) * len(own)
        for v in range(len(own)):
            if own[v] == player and win[v] == player:
                out[v] = ch[v]
        return PositionalStrategy(player, out)

    @property
    def strategy0(self) -> PositionalStrategy:
        """Player 0's winning strategy (defined on its vertices in ``win0``)."""
        return self.strategy(0)

    @property
    def strategy1(self) -> PositionalStrategy:
        """Player 1's winning strategy (defined on its vertices in ``win1``)."""
        return self.strategy(1)


class Solver(Protocol):
    """A game solver: an arena and an objective's data in, a :class:`ZeroSumSolution` out."""

    def __call__(self, arena: Arena, *args, **kwargs) -> ZeroSumSolution:  # pragma: no cover - protocol
        ...


class ParitySolver(Protocol):
    """The family of parity solvers (``hrspec.solver.parity.PARITY_ALGORITHMS``): max-parity
    priorities per vertex in, both winning regions and strategies out (even = player 0)."""

    def __call__(self, arena: Arena, priorities: Sequence[int]
                 ) -> ZeroSumSolution:  # pragma: no cover - protocol
        ...


class TargetSolver(Protocol):
    """The family of solvers of one player's objective on a vertex set (reachability,
    safety, Büchi, co-Büchi): the set and the player in, both winning regions out."""

    def __call__(self, arena: Arena, target: Iterable[int],
                 player: int = 0) -> ZeroSumSolution:  # pragma: no cover - protocol
        ...
