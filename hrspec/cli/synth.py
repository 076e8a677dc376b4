"""``hrspec synth``: solve every local game of a spec offline (the whole building)."""

from __future__ import annotations

import argparse

from hrspec.cli import add_semantics_option, starting
from hrspec.output import check_writable_path, write_text

__all__ = ["register", "run", "summary_text"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "synth", help="solve every local game a run could need (offline synthesis)",
        description="Solve, before any run, every local game the hierarchical controller could "
                    "ask for: every layer, context, target (the context's own task, staying "
                    "inside, or moving to each neighbouring context) and set of items in hand "
                    "when the local play starts; congruent rooms and floors share one solve. "
                    "Exit status 0 when every game is realizable, 1 when some is not (each is "
                    "listed), 2 on bad input. Without FILE, the bundled robot_building.hrs.")
    p.add_argument("file", nargs="?", metavar="FILE.hrs", help="the spec (default: bundled example)")
    p.add_argument("--concept", default="aa", choices=("aa", "winning", "cooperative", "naive"),
                   help="solution concept of the local games (default aa)")
    p.add_argument("--no-share", action="store_true",
                   help="solve every context itself (by default congruent rooms and floors share "
                        "one solve)")
    add_semantics_option(p)
    p.add_argument("--json", action="store_true",
                   help="print the report as JSON (every game) instead of the table")
    p.add_argument("--timings", action="store_true",
                   help="include the CPU seconds in the JSON report (then it differs run to run)")
    p.add_argument("-o", "--output", metavar="OUT.json",
                   help="also write the JSON report to this file")
    p.set_defaults(func=run)


def summary_text(report) -> str:
    """The table ``hrspec synth`` prints: one line per layer, then the unrealizable games."""
    lines = [f"{report.spec}: {len(report.games)} local games, {report.solves} solves "
             f"(+{report.shared} shared), {report.seconds:.3f} s CPU",
             f"{'layer':>5}  {'contexts':>8}  {'targets':>7}  {'games':>6}  {'solved':>6}  "
             f"{'shared':>6}  {'unrealizable':>12}"]
    for row in report.to_dict()["layers"]:
        lines.append(f"{row['layer']:>5}  {row['contexts']:>8}  {row['targets']:>7}  "
                     f"{row['games']:>6}  {row['games'] - row['shared']:>6}  {row['shared']:>6}  "
                     f"{row['unrealizable']:>12}")
    bad = report.unrealizable
    if not bad:
        lines.append(f"every local game is realizable ({len(report.games)})")
    else:
        lines.append(f"{len(bad)} of {len(report.games)} local games are not realizable:")
        lines.extend(f"  {g.describe()}: {g.reason or 'no winning strategy'}" for g in bad)
    return "\n".join(lines) + "\n"


def run(args: argparse.Namespace) -> int:
    import json

    from hrspec.cli.run import load
    from hrspec.controller.synth import synthesize

    if args.output:
        check_writable_path(args.output)  # fail before solving, not after it
    with starting():  # what the solves keep stays alive to the end: kept from the collector
        spec = load(args.file).with_semantics(args.semantics)
        report = synthesize(spec, concept=args.concept, share=not args.no_share)
    text = json.dumps(report.to_dict(timings=args.timings), indent=1, sort_keys=True) + "\n"
    if args.output:
        write_text(args.output, text)
    print(text if args.json else summary_text(report), end="")
    return 0 if report.ok else 1
