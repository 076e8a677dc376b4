"""Zero-sum strategies as text tables and DOT drawings."""

from __future__ import annotations

from hrspec.games.arena import Arena
from hrspec.solver.zero_sum import PositionalStrategy, ZeroSumSolution

__all__ = ["strategy_table", "strategy_dot"]


def strategy_table(arena: Arena, strategy: PositionalStrategy) -> str:
    """Strategy as a text table ``vertex -> successor``, one line per vertex of its domain."""
    names = arena.names
    lines = [f"# strategy of player {strategy.player}"]
    for v, s in enumerate(strategy.choice):
        if s >= 0:
            lines.append(f"{names[v]} -> {names[s]}")
    return "\n".join(lines) + "\n"


def _q(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def strategy_dot(arena: Arena, solution: ZeroSumSolution | None = None, priorities=None,
                 title: str = "game") -> str:
    """DOT drawing of an arena: circles for player 0, boxes for player 1.

    With a solution, player 0's region is filled blue, player 1's red, and the
    strategies' edges are bold.  With priorities they appear in the vertex labels.
    """
    lines = [f"digraph {_q(title)} {{", "  node [style=filled, fillcolor=white];"]
    off, tgt = arena.succ_offsets, arena.succ_targets
    for v in range(arena.num_vertices):
        shape = "circle" if arena.owner[v] == 0 else "box"
        label = arena.names[v] if priorities is None else f"{arena.names[v]}\n{priorities[v]}"
        attrs = [f"shape={shape}", f"label={_q(label)}"]
        if solution is not None:
            attrs.append("fillcolor=lightblue" if solution.winner[v] == 0 else "fillcolor=lightcoral")
        lines.append(f"  v{v} [{', '.join(attrs)}];")
    for v in range(arena.num_vertices):
        chosen = solution.choice[v] if solution is not None and solution.owner[v] == solution.winner[v] else -1
        for t in tgt[off[v]:off[v + 1]]:
            extra = " [style=bold, penwidth=2]" if t == chosen else ""
            lines.append(f"  v{v} -> v{t}{extra};")
    lines.append("}")
    return "\n".join(lines) + "\n"
