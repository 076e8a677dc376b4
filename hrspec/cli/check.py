"""``hrspec check FILE.hrs``: parse and check a spec, print a one-line summary and warnings
(under ``--semantics prefix`` also about tasks their first letter already meets)."""

from __future__ import annotations

import argparse
import sys

from hrspec.cli import add_semantics_option

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``check`` subcommand."""
    p = subparsers.add_parser("check", help="check a .hrs spec and summarise it",
                              description="Parse and check a .hrs spec. Prints a one-line "
                              "summary (exit 0) and warnings on stderr, or every error (exit 2).")
    p.add_argument("file", help="the .hrs file")
    p.add_argument("-q", "--quiet", action="store_true", help="do not print warnings")
    add_semantics_option(p)
    p.add_argument("--solve", action="store_true",
                   help="also solve the local game of every task above the cell layer and warn "
                        "about tasks no strategy can enforce (e.g. demanding an observed "
                        "holding(...) above layer 0)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec check``; returns the exit status."""
    from hrspec.world import load_spec_file, prefix_warnings

    loaded = load_spec_file(args.file).with_semantics(args.semantics)
    print(loaded.summary())
    if not args.quiet:
        warnings = list(loaded.warnings)
        if loaded.semantics == "prefix":
            warnings += prefix_warnings(loaded)
        for w in sorted(warnings, key=lambda w: (w.line, w.column)):
            print(w.format(), file=sys.stderr)
    if args.solve:
        from hrspec.controller.world_problem import task_realizability

        for task, sentence in task_realizability(loaded):
            print(f"{args.file}:{task.line}:{task.column}: warning: {sentence}", file=sys.stderr)
    return 0
