"""``hrspec run``: the dynamic hierarchical controller on a ``.hrs`` spec."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hrspec.cli import add_semantics_option, starting
from hrspec.cli.check import add_next_option
from hrspec.errors import HrspecError
from hrspec.output import check_writable_path, write_text

__all__ = ["register", "run", "load"]


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run the hierarchical controller on a spec",
                       description="Run Algorithm 1 (dynamic hierarchical controller) on a .hrs "
                                   "spec against a simulated environment. Without FILE, runs the "
                                   "bundled robot_building.hrs. Prints a summary, the verdict "
                                   "(DONE, STUCK, RUNNING or ASSUMPTION BROKEN) and the monitors' "
                                   "line; the exit status tells the verdict (see below).")
    p.add_argument("file", nargs="?", metavar="FILE.hrs", help="the spec (default: bundled example)")
    p.add_argument("--env", default="random", metavar="KIND",
                   help="random | admissible | spiteful | script:FILE (default random)")
    p.add_argument("--steps", type=int, default=500,
                   help="step limit (default 500); a spec whose top task is `task WORLD (ltl): "
                        "...` is never done and always runs to it, then counts the top task's "
                        "laps")
    p.add_argument("--seed", type=int, default=0, help="environment seed (default 0)")
    p.add_argument("--concept", default="aa", choices=("aa", "winning", "cooperative", "naive"),
                   help="solution concept of the local games (default aa)")
    p.add_argument("--replan", action="store_true",
                   help="when a local game is unrealizable for the requested exit, ask the layer "
                        "above for another non-dominated move before declaring STUCK")
    p.add_argument("--no-share", action="store_true",
                   help="solve every context itself (by default congruent rooms and floors share "
                        "one solve)")
    add_semantics_option(p)
    add_next_option(p)
    p.add_argument("-v", "--verbose", action="store_true",
                   help="after a STUCK verdict, also print the controller's reason in the local "
                        "games' internal encoding (atoms, vertices, automaton labels)")
    p.add_argument("--trace", metavar="OUT.json", help="write every step as JSON")
    p.add_argument("--svg", metavar="OUT.svg", help="draw the play")
    p.add_argument("--html", metavar="OUT.html", help="picture and trace in one page")
    p.set_defaults(func=run)


def load(file: str | None, next_mode: str | None = None):
    """The spec of ``file``, or the bundled reference spec (``next_mode``: how a bare ``X``
    reads, over the spec's ``next`` line)."""
    from hrspec.world import load_spec, load_spec_file, reference_spec_text

    if file is None:
        return load_spec(reference_spec_text(), "robot_building.hrs", next_mode=next_mode)
    if not Path(file).is_file():
        raise HrspecError(f"{file}: no such file")
    return load_spec_file(file, next_mode=next_mode)


def _environment(value: str):
    from hrspec.controller.environments import parse_script

    if value.startswith("script:"):
        path = value[len("script:"):]
        from hrspec.limits import read_input

        return "script", parse_script(read_input(path), path)
    if value not in ("random", "admissible", "spiteful"):
        raise HrspecError(f"unknown environment {value!r}; choose random, admissible, spiteful "
                          f"or script:FILE")
    return value, ()


def _progress(record) -> None:
    parts = [f"L{s.layer} {s.state}" + (f"->{s.target}" if s.target is not None else "")
             for s in record.layers]
    sys.stderr.write(f"\rstep {record.k:4d} | " + " | ".join(parts) + "\x1b[K")
    sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec run``; the exit status tells the verdict
    (:func:`hrspec.cli._status.run_status`)."""
    with starting():  # the run's modules and the spec
        from hrspec.controller.run import run_mission, solves_text, trace_json

        if args.steps < 0:
            raise HrspecError("--steps must be non-negative")
        for out in (args.trace, args.svg, args.html):
            if out:
                check_writable_path(out)  # fail before the run, not after it
        spec = load(args.file, args.next_mode).with_semantics(args.semantics)
    kind, script = _environment(args.env)
    live = sys.stderr.isatty()
    try:
        result = run_mission(spec, env=kind, seed=args.seed, steps=args.steps,
                             concept=args.concept, script=script, replan=args.replan,
                             progress=_progress if live else None, share=not args.no_share)
    finally:
        if live:
            sys.stderr.write("\n")
    if args.trace:
        write_text(args.trace, trace_json(result))
    if args.svg or args.html:
        from hrspec.render.picture import render_html, render_svg
        from hrspec.controller.run import trace_of

        trace = trace_of(result)
        if args.svg:
            write_text(args.svg, render_svg(spec.world, trace))
        if args.html:
            write_text(args.html, render_html(spec.world, trace))
    ctl = result.controller
    print(f"{spec.name}: {result.steps} steps, {solves_text(result.problem)}, "
          f"{ctl.solve_seconds:.3f} s solving")
    print(result.verdict_line)
    if args.verbose and result.internal:
        print(f"internal: {result.internal}")
    print(result.monitors.line())
    return result.status
