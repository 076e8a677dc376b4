"""``hrspec check FILE.hrs``: parse and check a spec, print a one-line summary and warnings
(under ``--semantics prefix`` also about tasks their first letter already meets)."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from typing import TYPE_CHECKING

from hrspec.cli import add_semantics_option
from hrspec.cli._status import Status
from hrspec.diagnostics import SPEC_WARNINGS, flag_help

if TYPE_CHECKING:
    from hrspec.world.build import LoadedSpec

__all__ = ["register", "run", "add_next_option", "add_warning_options"]


def add_next_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--next strong|weak`` (``args.next_mode``, None when not given)."""
    parser.add_argument(
        "--next", dest="next_mode", choices=("strong", "weak"), default=None,
        help="read a bare X in the spec's tasks and expectations as X[!] (strong) or WX (weak). "
             "Default: the spec's `next` line, else a bare X is an error")


def add_warning_options(parser: argparse.ArgumentParser,
                        known: Mapping[str, str] = SPEC_WARNINGS) -> None:
    """Add ``-W NAME``, ``--strict`` and ``-q`` (:class:`hrspec.diagnostics.WarningPolicy`)."""
    parser.add_argument("-W", dest="warning_flags", action="append", default=[],
                        metavar="[no-|error=]NAME", help=flag_help(known))
    parser.add_argument("--strict", action="store_true",
                        help="make every warning an error (exit 2), as -W error")
    parser.add_argument("-q", "--quiet", action="store_true",
                        help="do not print warnings (those made errors are still printed)")


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``check`` subcommand."""
    p = subparsers.add_parser("check", help="check a .hrs spec and summarise it",
                              description="Parse and check a .hrs spec. Prints a one-line "
                              "summary and warnings on stderr (exit 0), or every error (exit 2). "
                              "Each warning ends with its name, [-W NAME].")
    p.add_argument("file", help="the .hrs file")
    add_warning_options(p)
    add_semantics_option(p)
    add_next_option(p)
    p.add_argument("--solve", action="store_true",
                   help="also solve the local game of every task above the cell layer; a task "
                        "no strategy can enforce (e.g. demanding an observed holding(...) above "
                        "layer 0) is an error and the exit status is 1")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="with --solve, also print the solver's reason in its internal encoding")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec check``; returns the exit status (:data:`hrspec.cli._status.EXIT_STATUS`)."""
    from hrspec.diagnostics import WarningPolicy
    from hrspec.world import load_spec_file, prefix_warnings

    policy = WarningPolicy.from_flags(args.warning_flags, SPEC_WARNINGS, strict=args.strict,
                                      quiet=args.quiet)
    loaded = load_spec_file(args.file, next_mode=args.next_mode).with_semantics(args.semantics)
    warnings = list(loaded.warnings)
    if loaded.semantics == "prefix":
        warnings += prefix_warnings(loaded)
    failed = False
    lines = []
    for w in sorted(warnings, key=lambda w: (w.line, w.column)):
        level = policy.level(w.category)
        if level is not None:
            lines.append(w.format(level))
            failed = failed or level == "error"
    if failed:
        for line in lines:
            print(line, file=sys.stderr)
        return Status.ERROR
    print(loaded.summary())
    if loaded.infinite:
        print(_infinite_line(loaded))
    for line in lines:
        print(line, file=sys.stderr)
    if args.solve and _unrealizable(loaded, args.file, args.verbose):
        return Status.FAILED
    return Status.OK


def _infinite_line(loaded: LoadedSpec) -> str:
    """What an ``(ltl)`` top task means for a run: its automaton, and that it never ends."""
    from hrspec.world import TOP_LAYER
    from hrspec.world.compiled import compile_spec

    name = loaded.world.name
    dba = compile_spec(loaded).task_automaton(TOP_LAYER, name)
    states = f"{dba.num_states} state" + ("" if dba.num_states == 1 else "s")
    return (f"top task {name} (ltl): a deterministic Büchi automaton of {states}; the top "
            f"layer is never done, so a run ends at its step limit (verdict RUNNING)")


def _unrealizable(loaded: LoadedSpec, source: str, verbose: bool) -> bool:
    """Print every task above the cell layer that its local game cannot enforce, in the
    spec's terms; whether there was one."""
    from hrspec.controller.wording import Wording
    from hrspec.world.problem import task_realizability

    words = Wording(loaded)
    found = task_realizability(loaded)
    for task, sentence in found:
        why = words.reason(task.layer, task.context, sentence.split(": ", 1)[-1])
        print(f"{source}:{task.line}:{task.column}: error: task `{task.text}` of {task.context} "
              f"(layer {task.layer}) cannot be enforced from every state of its context: {why}",
              file=sys.stderr)
        if verbose:
            print(f"  internal: {sentence}", file=sys.stderr)
    return bool(found)
