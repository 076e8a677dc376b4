"""``hrspec game FILE.json``: solve one small game (format: :mod:`hrspec.formats.jsongame`).

Output (``-o text``): the first line is exactly ``REALIZABLE`` or ``UNREALIZABLE``.  When
realizable, one line per decision of the system strategy met from the initial history:
``VERTEX -> SUCCESSOR``, or ``VERTEX @ MEMORY -> SUCCESSOR`` where the move depends on the
memory (the automaton states ``task=``, ``assume=``, the degeneralisation counter
``count=`` and, for ``aa``, the copy bit ``copy=`` — 1 once the environment has left its
admissible behaviour).  The strategy has no move where a finite-word ``task`` is already
satisfied; for an infinite-word ``objective`` (LTL, e.g. a patrol ``G F r1 & G F r2``) it
keeps moving, and ``task=`` is the state of the objective's Büchi automaton.
When unrealizable: ``env region:`` (vertices from which the environment wins),
``env strategy:`` lines (its counter-strategy from the initial history) and ``reason:``
(one sentence).  ``-o dot`` draws the product game with both players' values and the
strategy.  For ``naive`` the printed strategy ignores the blocking of ``def:SolAA``
(which would stop it at once: the move that falsifies the assumption is the one it
makes).  Letters are the labels of every visited vertex (system and environment).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import textwrap
from collections import defaultdict

from hrspec.cli._status import GameStatus, Status
from hrspec.cli.check import add_warning_options
from hrspec.diagnostics import GAME_WARNINGS
from hrspec.errors import HrspecError
from hrspec.games.arena import SYSTEM
from hrspec.formats.jsongame import JsonGame, load_game
from hrspec.solver.assume_admissible import CONCEPTS, AASolution, Memory, solve_assume_admissible

__all__ = ["register", "run", "solve_json_game", "format_text"]


_EPILOG = textwrap.dedent("""\
    game file (JSON):
      {"vertices": [{"id": "s0", "player": "sys" | "env", "labels": ["atom", ...]}, ...],
       "edges": [["s0", "e"], ...],
       "initial": "s0" (or a path ["s0", "e", ...]),
       "task": "LTLf"  or  "objective": "LTL",
       "assumption": "LTL" (optional), "exits": ["x", ...] (optional)}

    Letters are the labels of every visited vertex, the initial vertex's first. Give exactly
    one of "task" (LTLf: holds once a non-empty prefix of the play satisfies it) and
    "objective" (LTL in the recurrence class, e.g. "G F r1 & G F r2", "G (req -> F grant)",
    "G safe & G F goal": holds when the infinite play satisfies it). "assumption" (LTL, same
    class) is the environment's; the play ends at an exit, where the assumption counts as
    satisfied.""")


def register(subparsers) -> None:
    """Add the ``game`` subcommand."""
    p = subparsers.add_parser("game", help="solve one small JSON game (AA, winning, cooperative, naive)",
                              description=__doc__.split("\n\n")[0], epilog=_EPILOG,
                              formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", metavar="FILE.json", help="the game (see hrspec.formats.jsongame)")
    p.add_argument("--concept", choices=CONCEPTS, default=None,
                   help="solution concept (default: aa with an assumption, else winning)")
    p.add_argument("-o", "--output", choices=("text", "dot"), default="text")
    p.add_argument("--next", dest="next_mode", choices=("strong", "weak"), default=None,
                   help="read a bare X in the task as X[!] (strong) or WX (weak)")
    add_warning_options(p, GAME_WARNINGS)
    p.set_defaults(func=run)


def _automata(game: JsonGame):
    """``(task automaton, assumption DBA or None)``: a DFA for a ``task``, a DBA for an
    ``objective``; translation errors name the file and the field."""
    from hrspec.translators.ltl2dba import ltl_to_dba

    def translate(field_name, translator, formula):
        try:
            return translator(formula)
        except HrspecError as exc:
            raise type(exc)(f"{game.source}: {field_name}: {exc}") from None

    if game.task is not None:
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa

        task = translate("task", ltlf_to_dfa, game.task)
    else:
        task = translate("objective", ltl_to_dba, game.objective)
    dba = None if game.assumption is None else translate("assumption", ltl_to_dba, game.assumption)
    return task, dba


def solve_json_game(game: JsonGame, concept: str | None = None) -> AASolution:
    """Solve a loaded JSON game (letters: every visited vertex)."""
    dfa, dba = _automata(game)
    return solve_assume_admissible(game.arena, dfa, dba, concept=concept, initial=game.initial,
                                   exits=game.exits, read="all")


def _grouped(sol: AASolution, pairs) -> list[str]:
    names = sol.game.source.names
    by_vertex: dict[int, list[tuple[Memory, int]]] = defaultdict(list)
    order: list[int] = []
    for m, w in pairs:
        v = sol.game.base[m.vertex]
        if v not in by_vertex:
            order.append(v)
        by_vertex[v].append((m, w))
    lines = []
    for v in order:
        items = by_vertex[v]
        targets = {w for _, w in items}
        if len(targets) == 1:
            lines.append(f"{names[v]} -> {names[items[0][1]]}")
        else:
            for m, w in items:
                lines.append(f"{names[v]} @ {sol.strategy.describe(m)} -> {names[w]}")
    return lines


def _env_decisions(sol: AASolution) -> list[tuple[Memory, int]]:
    st = sol.strategy
    g = sol.game
    seen = set(m for m in sol.initial if m in sol.env_region)
    todo = list(seen)
    out = []
    while todo:
        m = todo.pop(0)
        p = m.vertex
        if g.tail[p] or g.done[p]:
            continue
        if g.arena.owner[p] == SYSTEM:
            nxt = list(g.moves[p])
        else:
            w = sol.env_strategy.get(m)
            if w is None:
                continue
            out.append((m, w))
            nxt = [w]
        for w in nxt:
            m2 = st.advance(m, w)
            if m2 in sol.env_region and m2 not in seen:
                seen.add(m2)
                todo.append(m2)
    return out


def format_text(sol: AASolution) -> str:
    """The text output (see the module docstring)."""
    names = sol.game.source.names
    if sol.realizable:
        st = sol.strategy
        if sol.concept == "naive":  # show what the unsafe strategy does, even where Sol blocks
            st = dataclasses.replace(st, blocking=False)
        lines = ["REALIZABLE"] + _grouped(sol, st.decisions(sol.initial))
    else:
        region = sorted({sol.game.base[m.vertex] for m in sol.env_region if m.copy == 0
                         and not sol.game.tail[m.vertex]})
        lines = ["UNREALIZABLE", "env region: " + ", ".join(names[v] for v in region)]
        lines += ["env strategy: " + ln for ln in _grouped(sol, _env_decisions(sol))]
        lines.append(f"reason: {sol.reason}")
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec game``; as ltlsynt, exit 0 when realizable, 1 when unrealizable, 2 on bad
    input (or a warning made an error)."""
    from hrspec.diagnostics import WarningPolicy, game_warning_category

    policy = WarningPolicy.from_flags(args.warning_flags, GAME_WARNINGS, strict=args.strict,
                                      quiet=args.quiet)
    game = load_game(args.file, next_mode=args.next_mode)
    failed = False
    for w in game.warnings:
        category = game_warning_category(w)
        level = policy.level(category)
        if level is not None:
            flag = category if level == "warning" else f"error={category}"
            print(f"{level}: {w} [-W {flag}]", file=sys.stderr)
            failed = failed or level == "error"
    if failed:
        return Status.ERROR
    sol = solve_json_game(game, args.concept)
    if args.output == "dot":
        from hrspec.render.dot import product_game_dot

        sys.stdout.write(product_game_dot(sol, title=game.source))
    else:
        sys.stdout.write(format_text(sol))
    return GameStatus.REALIZABLE if sol.realizable else GameStatus.UNREALIZABLE
