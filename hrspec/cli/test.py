"""``hrspec test``: run the scenarios of a ``.hrs`` spec."""

from __future__ import annotations

import argparse

from hrspec.cli import add_semantics_option
from hrspec.cli._status import Status
from hrspec.cli.check import add_next_option

__all__ = ["register", "run"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("test", help="run a spec's scenarios",
                       description="Run every scenario block of a .hrs spec (scripted doors and "
                                   "expectations); one line per scenario. Exit 1 if one fails.")
    p.add_argument("file", nargs="?", metavar="FILE.hrs", help="the spec (default: bundled example)")
    p.add_argument("--steps", type=int, default=500, help="step limit per scenario (default 500)")
    p.add_argument("--seed", type=int, default=0)
    add_semantics_option(p)
    add_next_option(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec test``; 0 when every scenario passes, 1 when one fails."""
    from hrspec.cli.run import load
    from hrspec.controller.scenarios import run_scenario
    from hrspec.world.compiled import compile_spec

    spec = load(args.file, args.next_mode)
    compiled = compile_spec(spec)
    failed = 0
    for scenario in spec.scenarios:
        result = run_scenario(spec, scenario, seed=args.seed, steps=args.steps,
                              semantics=args.semantics, compiled=compiled)
        print(result.line())
        failed += not result.passed
    print(f"{len(spec.scenarios) - failed} passed, {failed} failed")
    return Status.FAILED if failed else Status.OK
