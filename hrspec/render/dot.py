"""Graphviz DOT text of automata, arenas, strategies, product games and local games.

Every writer quotes its strings with :func:`dot_quote`, the one quoting rule of hrspec's DOT
output. The text is deterministic: vertices and edges come in the order of the object drawn.
:func:`to_dot` picks the writer by the type of its argument.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from hrspec.automata.dfa import SymbolicAutomaton
from hrspec.automata.guards import GuardText

if TYPE_CHECKING:
    from hrspec.games.arena import Arena
    from hrspec.solver.assume_admissible import AASolution

__all__ = ["dot_quote", "automaton_dot", "arena_dot", "strategy_dot", "product_game_dot",
           "local_game_dot", "game_summary_dot", "to_dot"]


def dot_quote(text: str) -> str:
    """``text`` as a DOT double-quoted string (backslash, quote and newline escaped)."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _text(lines: list[str]) -> str:
    return "\n".join(lines + ["}"]) + "\n"


def automaton_dot(aut: SymbolicAutomaton, label: str | None = None) -> str:
    """A DFA or DBA: one edge per (source, target) with its guard, accepting states as
    double circles, an arrow into the initial state, the label (default: the automaton's)
    as graph label."""
    text = GuardText(aut.atoms)
    title = aut.label if label is None else label
    lines = ["digraph automaton {", "  rankdir=LR;",
             f"  label={dot_quote(title)};", '  labelloc="t";',
             '  node [shape=circle];', '  __start [shape=point, label=""];',
             f"  __start -> {aut.initial};"]
    for q in range(aut.num_states):
        shape = "doublecircle" if q in aut.accepting else "circle"
        lines.append(f'  {q} [shape={shape}];')
    for q, row in enumerate(aut.edges):
        for t, g in row:
            lines.append(f"  {q} -> {t} [label={dot_quote(text(g))}];")
    return _text(lines)


def arena_dot(arena: Arena) -> str:
    """An arena: boxes for system vertices, ellipses for environment vertices, each labelled
    with its name and its atoms."""
    from hrspec.games.arena import SYSTEM  # hrspec.games only when a game is drawn

    lines = ["digraph arena {", "  rankdir=LR;", "  node [fontsize=10];"]
    for v in range(arena.num_vertices):
        shape = "box" if arena.owner[v] == SYSTEM else "ellipse"
        label = arena.names[v] + "\n{" + ", ".join(sorted(arena.labels[v])) + "}"
        lines.append(f"  {v} [shape={shape}, label={dot_quote(label)}];")
    for v in range(arena.num_vertices):
        lines.extend(f"  {v} -> {w};" for w in arena.successors(v))
    return _text(lines)


def strategy_dot(arena: Arena, solution: Any = None, priorities: Sequence[int] | None = None,
                 title: str = "game") -> str:
    """A zero-sum game: circles for player 0, boxes for player 1.

    With a solution (``winner``, ``owner`` and ``choice`` per vertex, as
    :func:`hrspec.solver.parity.solve_parity` returns), player 0's region is filled blue,
    player 1's red, and the strategies' edges are bold.  With priorities they appear in the
    vertex labels.
    """
    lines = [f"digraph {dot_quote(title)} {{", "  node [style=filled, fillcolor=white];"]
    off, tgt = arena.succ_offsets, arena.succ_targets
    for v in range(arena.num_vertices):
        shape = "circle" if arena.owner[v] == 0 else "box"
        label = arena.names[v] if priorities is None else f"{arena.names[v]}\n{priorities[v]}"
        attrs = [f"shape={shape}", f"label={dot_quote(label)}"]
        if solution is not None:
            attrs.append("fillcolor=lightblue" if solution.winner[v] == 0 else "fillcolor=lightcoral")
        lines.append(f"  v{v} [{', '.join(attrs)}];")
    for v in range(arena.num_vertices):
        chosen = solution.choice[v] if solution is not None \
            and solution.owner[v] == solution.winner[v] else -1
        for t in tgt[off[v]:off[v + 1]]:
            extra = " [style=bold, penwidth=2]" if t == chosen else ""
            lines.append(f"  v{v} -> v{t}{extra};")
    return _text(lines)


def product_game_dot(sol: AASolution, title: str = "game") -> str:
    """The product game of a ``Sol`` result
    (:func:`hrspec.solver.assume_admissible.solve_assume_admissible`): values
    ``Val=(system, environment)``, the strategy in bold, dominated moves dotted (system) or
    dashed (environment)."""
    from hrspec.games.arena import SYSTEM

    g = sol.game
    v1 = sol.sys_adm.value
    v2 = sol.env_adm.value if sol.env_adm is not None else None
    chosen = {p: g.moves[p][w] for (p, c), w in sol.strategy.table.items() if c == 0}
    lines = [f"digraph {dot_quote(title)} {{",
             f"  label={dot_quote(title + ' (' + sol.concept + ')')};",
             "  node [style=filled, fillcolor=white];"]
    lines += _product_vertices(sol, v1, v2)
    off, tgt = g.arena.succ_offsets, g.arena.succ_targets
    for p in range(g.num_vertices):
        for t in tgt[off[p]:off[p + 1]]:
            attrs = []
            if chosen.get(p) == t:
                attrs.append("style=bold, penwidth=2")
            elif g.arena.owner[p] == SYSTEM and v1[t] < v1[p]:
                attrs.append("style=dotted, color=gray")
            elif v2 is not None and g.arena.owner[p] != SYSTEM and v2[t] < v2[p]:
                attrs.append("style=dashed")
            lines.append(f"  n{p} -> n{t}" + (f" [{', '.join(attrs)}]" if attrs else "") + ";")
    return _text(lines)


def _product_vertices(sol: AASolution, v1: Sequence[int], v2: Sequence[int] | None) -> list[str]:
    from hrspec.games.arena import SYSTEM

    g = sol.game
    names = g.source.names
    env_won = {m.vertex for m in sol.env_region if m.copy == 0}
    starts = {m.vertex for m in sol.initial}
    lines = []
    for p in range(g.num_vertices):
        shape = "ellipse" if g.arena.owner[p] == SYSTEM else "box"
        name = names[g.base[p]] + ("#end" if g.tail[p] else "")
        val = f"Val=({v1[p]},{v2[p]})" if v2 is not None else f"Val={v1[p]}"
        label = f"{name}\n{g.describe(p)}\n{val}"
        fill = "palegreen" if g.done[p] else ("lightcoral" if p in env_won else "lightblue")
        extra = ", peripheries=2" if p in starts else ""
        lines.append(f"  n{p} [shape={shape}, label={dot_quote(label)}, fillcolor={fill}{extra}];")
    return lines


def _local_game_head(name: str, title: str, node: str) -> list[str]:
    return [f"digraph {name} {{", "  rankdir=LR;", f"  label={dot_quote(title)};",
            '  labelloc="t";', f"  node [{node}];", '  edge [arrowsize=0.6];']


def local_game_dot(data: Mapping[str, Any], max_vertices: int) -> str:
    """A local game given as the JSON object ``hrspec compile`` writes for it (boxes:
    environment vertices, green where plays start and red at exits; ellipses: system
    vertices), or a note when it was not built or has more than ``max_vertices`` vertices."""
    lines = _local_game_head("local_game", f"G^{data['layer']}_{data['context']}", "fontsize=10")
    if data.get("truncated") or data["num_vertices"] > max_vertices:
        n = data.get("num_vertices")
        why = (f"{n} vertices: too large to draw (limit {max_vertices}); see the JSON"
               if n is not None else "not built: " + data.get("reason", "too large"))
        lines.append(f"  note [shape=note, label={dot_quote(why)}];")
        return _text(lines)
    for v in data["vertices"]:
        label = f"label={dot_quote('{' + ', '.join(v['env']) + '}' + chr(10) + v['sys'])}"
        if v["owner"] == "env":
            attrs = [label, "shape=box"]
            if v["exit"]:
                attrs += ["style=filled", 'fillcolor="#f4cccc"']
            elif v["initial"]:
                attrs += ["style=filled", 'fillcolor="#d9ead3"']
        else:
            attrs = [label, "shape=ellipse", "fontsize=8"]
        lines.append(f"  {v['id']} [{', '.join(attrs)}];")
    for e in data["edges"]:
        lines.append(f"  {e['from']} -> {e['to']};")
    return _text(lines)


def game_summary_dot(data: Mapping[str, Any]) -> tuple[str, int, int]:
    """``(DOT, nodes, edges)`` of a local game (its ``hrspec compile`` JSON object)
    summarised by system state: one node per state ``y`` (green: where plays start, red:
    exits) and an edge ``y -> y'`` where some system move of the game leads from ``y`` to
    ``y'``."""
    by_id = {v["id"]: v for v in data["vertices"]}
    index: dict[str, int] = {}
    for v in data["vertices"]:
        index.setdefault(v["sys"], len(index))
    start = {v["sys"] for v in data["vertices"] if v["initial"]}
    exits = {v["sys"] for v in data["vertices"] if v["exit"]}
    moves: set[tuple[int, int]] = set()
    for e in data["edges"]:
        a, b = by_id[e["from"]], by_id[e["to"]]
        if a["owner"] == "sys":
            moves.add((index[a["sys"]], index[b["sys"]]))
    title = (f"G^{data['layer']}_{data['context']} by system state "
             f"({data['num_vertices']} vertices in the game)")
    lines = _local_game_head("local_game_summary", title, "fontsize=10, shape=box")
    for y, i in index.items():
        attrs = [f"label={dot_quote(y)}"]
        if y in exits:
            attrs += ["style=filled", 'fillcolor="#f4cccc"']
        elif y in start:
            attrs += ["style=filled", 'fillcolor="#d9ead3"']
        lines.append(f"  {i} [{', '.join(attrs)}];")
    for a, b in sorted(moves):
        lines.append(f"  {a} -> {b};")
    return _text(lines), len(index), len(moves)


def to_dot(obj: Any, **options: Any) -> str:
    """The DOT text of an automaton (:func:`automaton_dot`), an arena (:func:`arena_dot`) or
    a ``Sol`` result (:func:`product_game_dot`); ``options`` go to that writer.

    Raises
    ------
    TypeError
        For any other object.
    """
    if isinstance(obj, SymbolicAutomaton):
        return automaton_dot(obj, **options)
    from hrspec.games.arena import Arena

    if isinstance(obj, Arena):
        return arena_dot(obj, **options)
    from hrspec.solver.assume_admissible import AASolution

    if isinstance(obj, AASolution):
        return product_game_dot(obj, **options)
    raise TypeError(f"no DOT drawing of a {type(obj).__name__}")
