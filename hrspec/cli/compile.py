"""``hrspec compile [FILE.hrs] -O DIR``: DOT and JSON of every automaton and local game, plus
``DIR/index.html`` (with SVG pictures when Graphviz's ``dot`` is installed)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hrspec.cli import add_semantics_option
from hrspec.cli.check import add_next_option

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``compile`` subcommand."""
    from hrspec.render.graphviz import DOT_MAX_EDGES, DOT_MAX_VERTICES

    p = subparsers.add_parser(
        "compile", help="write every task DFA, assumption DBA, local game and φ·ψ automaton",
        description="Write DOT and JSON for every task DFA, assumption DBA, local game graph "
        "and φ·ψ automaton of a .hrs spec into DIR, plus DIR/index.html listing them (with "
        "SVG pictures when Graphviz's dot is installed) and DIR/.hrspec-manifest.json listing "
        "the files written. Output is byte-identical across runs. The tree is built beside DIR "
        "and swapped in at the end: an interrupted compile leaves DIR as it was. Files in DIR "
        "that hrspec did not write are kept; a non-empty DIR without the manifest is refused "
        "(see --force), and so is a symbolic link inside DIR. Graphviz draws graphs of at most "
        f"{DOT_MAX_VERTICES} vertices and {DOT_MAX_EDGES} edges; a larger local "
        "game is drawn by system state, and whatever is still larger gets a note.")
    p.add_argument("file", nargs="?", default=None,
                   help="the .hrs file (default: the bundled robot_building.hrs)")
    p.add_argument("-O", "--output", required=True, metavar="DIR", help="output directory")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty DIR that has no .hrspec-manifest.json, "
                        "replacing files of the same names (its other files are kept)")
    add_semantics_option(p)
    add_next_option(p)
    p.set_defaults(func=run)


def _progress(text: str) -> None:
    sys.stderr.write(f"\rcompile: {text}\x1b[K")
    sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec compile``; returns the exit status."""
    from hrspec.render.compile_page import write_compile_output
    from hrspec.render.graphviz import find_dot
    from hrspec.world import load_spec, load_spec_file, reference_spec_text

    loaded = (load_spec(reference_spec_text(), "robot_building.hrs", next_mode=args.next_mode)
              if args.file is None else load_spec_file(args.file, next_mode=args.next_mode))
    loaded = loaded.with_semantics(args.semantics)
    live = sys.stderr.isatty()
    try:
        paths = write_compile_output(loaded, Path(args.output), force=args.force,
                             progress=_progress if live else None)
    finally:
        if live:
            sys.stderr.write("\r\x1b[K")
            sys.stderr.flush()
    parts = {k: sum(1 for p in paths if p.parent.name == k and p.suffix == ".json")
             for k in ("tasks", "assumptions", "games", "concat")}
    svg = "with SVG" if find_dot() else "no SVG (dot not found)"
    print(f"{loaded.name}: wrote {len(paths)} files to {args.output}: {parts['tasks']} task DFAs, "
          f"{parts['assumptions']} assumption DBAs, {parts['games']} local games, "
          f"{parts['concat']} φ·ψ automata, index.html {svg}")
    return 0
