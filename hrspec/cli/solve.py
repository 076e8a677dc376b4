"""``hrspec solve``: solve a PGSolver parity game file."""

from __future__ import annotations

import argparse
import sys

from hrspec.formats.pgsolver import format_solution, read_pgsolver
from hrspec.solver.objectives import Parity
from hrspec.solver.parity import PARITY_ALGORITHMS, solve_parity
from hrspec.solver.verify import verify

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``solve`` subcommand."""
    p = subparsers.add_parser(
        "solve", help="solve a parity game in PGSolver format",
        description="Solve a max-parity game (PGSolver format; even priorities are won by "
                    "player 0). Prints PGSolver's solution format: 'paritysol N;' then "
                    "'vertex winner strategy;' per vertex ('-' where the winner does not own the vertex).")
    p.add_argument("file", help="PGSolver file ('-' for standard input)")
    p.add_argument("-o", "--output", choices=["sol", "dot", "stats"], default="sol",
                   help="sol: PGSolver solution (default); dot: the game with both regions coloured; "
                        "stats: solver statistics")
    p.add_argument("-a", "--algorithm", choices=sorted(PARITY_ALGORITHMS), default="zielonka",
                   help="parity algorithm (default zielonka)")
    p.add_argument("--verify", action="store_true",
                   help="check both strategies by solving the one-player games they induce")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec solve``; returns the exit status (1 if --verify fails)."""
    game = read_pgsolver(args.file)  # "-": standard input, bounded like every input
    sol = solve_parity(game.arena, game.priorities, args.algorithm)
    status = 0
    if args.verify:
        prios = tuple(game.priorities)
        for player in (0, 1):
            verdict = verify(game.arena, sol.strategy(player), sol.region(player), Parity(prios, player))
            if not verdict:
                print(f"verification failed for player {player}: {verdict.reason}", file=sys.stderr)
                status = 1
    if args.output == "sol":
        sys.stdout.write(format_solution(game, sol.winner, sol.choice))
    elif args.output == "dot":
        from hrspec.render.dot import strategy_dot

        sys.stdout.write(strategy_dot(game.arena, sol, game.priorities, title=args.file))
    else:
        st = sol.stats
        keys = [k for k in st if k != "seconds"]
        print(f"vertices {game.arena.num_vertices}")
        print(f"edges {game.arena.num_edges}")
        print(f"win0 {len(sol.win0)}")
        print(f"win1 {len(sol.win1)}")
        for k in keys:
            print(f"{k} {st[k]}")
    return status


