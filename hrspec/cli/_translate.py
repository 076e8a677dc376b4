"""What ``hrspec ltlf2dfa`` and ``hrspec ltl2dba`` share: formula input, output, error places."""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Iterator

from hrspec.automata.export import to_dot, to_hoa, to_json
from hrspec.errors import HrspecError, SpecSyntaxError
from hrspec.grammar.formula import parse_formula
from hrspec.logic.ast import Formula
from hrspec.output import AtomicFile

__all__ = ["add_io_arguments", "read_formula_lines", "read_text", "translate_formulas"]


def add_io_arguments(p: argparse.ArgumentParser, hoa_help: str, stats_help: str) -> None:
    """``-f``/``-F`` (one required), ``-o`` and ``-O``."""
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("-f", "--formula", help="the formula")
    src.add_argument("-F", "--file", help="a file with one formula per line (blank lines and "
                                          "lines starting with '#' are skipped; '-' = stdin)")
    p.add_argument("-o", "--output", choices=["dot", "hoa", "json", "stats"], default="dot",
                   help=f"dot (default), hoa ({hoa_help}), json (JSON Lines with -F), "
                        f"stats ({stats_help})")
    p.add_argument("-O", "--outfile", help="write here instead of standard output")


def read_formula_lines(text: str, source: str, logic: str, next_mode=None
                       ) -> Iterator[tuple[int, str, Formula]]:
    """``(line number, text, formula)`` for every formula line of a file's text.

    Blank lines and lines whose first non-blank character is ``#`` are skipped; line
    endings may be LF or CRLF. Syntax errors name ``source``, the line and the column.
    """
    for number, stripped, column in _formula_lines(text.splitlines()):
        yield number, stripped, parse_formula(stripped, logic=logic, next_mode=next_mode,
                                              source=source, line=number, column=column)


def read_text(path: str) -> tuple[str, str]:
    """``(source name, text)`` of a file, or of standard input for ``-``.

    Read as UTF-8 (a byte-order mark is dropped), at most :data:`hrspec.limits.MAX_INPUT_BYTES`
    bytes; :class:`hrspec.errors.InputError` otherwise.
    """
    from hrspec.limits import read_input

    source = "<stdin>" if path == "-" else path
    return source, read_input(path, source=source)


def _render(aut, fmt: str) -> str:
    if fmt == "dot":
        return to_dot(aut)
    if fmt == "hoa":
        return to_hoa(aut)
    return to_json(aut) + "\n"


def translate_formulas(args: argparse.Namespace, logic: str, translate: Callable,
                       stats: Callable[[object], str], next_mode=None) -> int:
    """Translate ``-f`` or every line of ``-F``, and write the chosen output.

    With ``-F`` each result is written as soon as it is computed (flushed); a line that
    fails (syntax, unsupported formula, a limit) is reported on standard error as
    ``FILE:LINE: message`` and the batch goes on; the exit status is 2 if any line failed.
    ``-O FILE`` receives every good result and replaces FILE's previous content only when the
    batch is over (an interrupted batch leaves FILE as it was).
    """
    if args.max_states < 1:
        raise HrspecError("--max-states must be at least 1")
    if args.formula is not None:
        source = "<formula>"
        batch = [(None, args.formula.strip(), None)]
        formula = parse_formula(args.formula, logic=logic, next_mode=next_mode)
    elif args.file == "-":
        source = "<stdin>"
        batch = _formula_lines(_stdin_lines())  # one at a time: results come as lines do
        formula = None
    else:
        source, text = read_text(args.file)
        batch = _formula_lines(text.splitlines())
        formula = None
    out = AtomicFile(args.outfile) if args.outfile else None
    failed = 0
    try:
        for line, text, column in batch:
            where = f"{source}:{line}: " if line is not None else ""
            try:
                if line is not None:
                    formula = parse_formula(text, logic=logic, next_mode=next_mode,
                                            source=source, line=line, column=column)
                start = time.perf_counter()
                aut = translate(formula, max_states=args.max_states, label=text)
                seconds = time.perf_counter() - start
                if args.output == "stats":
                    chunk = f"{where}{stats(aut)} seconds={seconds:.6f}\n"
                else:
                    chunk = _render(aut, args.output)
            except SpecSyntaxError as exc:
                if line is None:
                    raise
                _report(exc.format())  # FILE:LINE:COL: message, excerpt, hint
                failed += 1
                continue
            except HrspecError as exc:
                if line is None:
                    raise
                _report(f"{where}{exc}")
                failed += 1
                continue
            except RecursionError:
                message = "formula nested too deeply for this translator"
                if line is None:
                    raise HrspecError(message) from None
                _report(f"{where}{message}")
                failed += 1
                continue
            if out is not None:
                out.write(chunk)
            else:
                sys.stdout.write(chunk)
                sys.stdout.flush()
        if out is not None:
            out.commit()
    finally:
        if out is not None:
            out.discard()
    return 2 if failed else 0


def _report(text: str) -> None:
    sys.stderr.write(text + "\n")
    sys.stderr.flush()


def _stdin_lines() -> Iterator[str]:
    """The lines of standard input as they arrive (without their line ends); a line longer
    than :data:`hrspec.limits.MAX_FORMULA_CHARS` ends the batch with an error."""
    from hrspec.limits import MAX_FORMULA_CHARS

    bound = MAX_FORMULA_CHARS + 2  # the longest formula, a CR and an LF
    number = 0
    while True:
        try:
            line = sys.stdin.readline(bound)
        except UnicodeDecodeError as exc:
            raise HrspecError(f"<stdin>: not UTF-8 text ({exc.reason})") from None
        if not line:
            return
        number += 1
        if len(line) == bound and not line.endswith("\n"):
            raise HrspecError(f"<stdin>:{number}: line longer than {MAX_FORMULA_CHARS:,} "
                              "characters (the limit hrspec.limits.MAX_FORMULA_CHARS)")
        yield line.rstrip("\r\n")


def _formula_lines(lines) -> Iterator[tuple[int, str, int]]:
    """``(line number, stripped text, column of its first character)`` of every formula
    line (blank lines and ``#`` comments skipped)."""
    for number, line in enumerate(lines, start=1):
        if number == 1:
            line = line.removeprefix("\ufeff")
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            yield number, stripped, len(line) - len(line.lstrip()) + 1
