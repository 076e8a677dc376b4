"""``hrspec compile [FILE.hrs] -O DIR``: DOT and JSON of every automaton and local game, plus
``DIR/index.html`` (with SVG pictures when Graphviz's ``dot`` is installed)."""

from __future__ import annotations

import argparse
from pathlib import Path

from hrspec.cli import add_semantics_option

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``compile`` subcommand."""
    p = subparsers.add_parser(
        "compile", help="write every task DFA, assumption DBA, local game and φ·ψ automaton",
        description="Write DOT and JSON for every task DFA, assumption DBA, local game graph "
        "and φ·ψ automaton of a .hrs spec into DIR, plus DIR/index.html listing them (with "
        "SVG pictures when Graphviz's dot is installed). Output is byte-identical across runs.")
    p.add_argument("file", nargs="?", default=None,
                   help="the .hrs file (default: the bundled robot_building.hrs)")
    p.add_argument("-O", "--output", required=True, metavar="DIR", help="output directory")
    add_semantics_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec compile``; returns the exit status."""
    import shutil

    from hrspec.hierarchy.compile import compile_spec
    from hrspec.world import load_reference_spec, load_spec_file

    loaded = load_reference_spec() if args.file is None else load_spec_file(args.file)
    loaded = loaded.with_semantics(args.semantics)
    paths = compile_spec(loaded, Path(args.output))
    parts = {k: sum(1 for p in paths if p.parent.name == k and p.suffix == ".json")
             for k in ("tasks", "assumptions", "games", "concat")}
    svg = "with SVG" if shutil.which("dot") else "no SVG (dot not found)"
    print(f"{loaded.name}: wrote {len(paths)} files to {args.output}: {parts['tasks']} task DFAs, "
          f"{parts['assumptions']} assumption DBAs, {parts['games']} local games, "
          f"{parts['concat']} φ·ψ automata, index.html {svg}")
    return 0
