"""Zero-sum strategies as text tables (their DOT drawing is :func:`hrspec.render.dot.strategy_dot`)."""

from __future__ import annotations

from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import PositionalStrategy

__all__ = ["strategy_table"]


def strategy_table(arena: Arena, strategy: PositionalStrategy) -> str:
    """Strategy as a text table ``vertex -> successor``, one line per vertex of its domain."""
    names = arena.names
    lines = [f"# strategy of player {strategy.player}"]
    for v, s in enumerate(strategy.choice):
        if s >= 0:
            lines.append(f"{names[v]} -> {names[s]}")
    return "\n".join(lines) + "\n"
