"""``hrspec generate building``: write a generated ``.hrs`` building (see :mod:`hrspec.world.generate`)."""

from __future__ import annotations

import argparse
import sys
from hrspec.output import write_text

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``generate`` subcommand (one kind of world: ``building``)."""
    p = subparsers.add_parser("generate", help="generate a .hrs world of a given size",
                              description="Generate a .hrs world for benchmarks.")
    kinds = p.add_subparsers(dest="kind", metavar="KIND")
    b = kinds.add_parser("building", help="floors of C×C-cell rooms in a serpentine layout",
                         description="A building of F floors, each with R rooms of C×C cells in a "
                         "serpentine grid, K doors on every wall between adjacent rooms, stairs "
                         "alternating ends between consecutive floors, the assumption G F open(d) "
                         "for every door, and a reach, patrol or patrol-forever mission.")
    b.add_argument("--floors", type=int, required=True, metavar="F")
    b.add_argument("--rooms", type=int, required=True, metavar="R", help="rooms per floor (2..52)")
    b.add_argument("--cells", type=int, required=True, metavar="C", help="room side in cells (>= 2)")
    b.add_argument("--doors-per-wall", type=int, default=1, metavar="K", help="default 1 (K <= C)")
    b.add_argument("--doors", default="adjacent", choices=("adjacent", "serpentine"),
                   help="doors on every wall between grid-adjacent rooms (default) or only "
                        "between rooms consecutive along the serpentine")
    b.add_argument("--seed", type=int, default=0, metavar="S", help="door positions (default 0)")
    b.add_argument("--mission", default="reach", choices=("reach", "patrol", "patrol-forever"),
                   help="reach a target cell on the top floor, visit one room per floor and "
                        "return, or patrol those rooms and the start room forever (an (ltl) "
                        "top task G F at(f1) & ... & G F at(fF); needs 2+ floors) (default reach)")
    b.add_argument("-O", "--output", metavar="FILE.hrs", help="output file (default stdout)")
    b.set_defaults(func=run)
    p.set_defaults(func=lambda args: (p.print_help(sys.stderr), 2)[1])


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec generate building``; returns the exit status."""
    from hrspec.world.generate import BuildingParams, generate_building
    from hrspec.world.build import load_spec

    params = BuildingParams(args.floors, args.rooms, args.cells, args.doors_per_wall, args.seed,
                            args.mission, args.doors)
    text = generate_building(params)
    loaded = load_spec(text, args.output or "<stdout>")  # never write an invalid spec
    if args.output:
        write_text(args.output, text)
        print(loaded.summary(), file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0
