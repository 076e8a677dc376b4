"""What the translator commands (``ltlf2dfa``, ``ltl2dba``, ``concat``) share: formula input,
Spot-style output options, ``--word`` membership lines, error places.

Output options follow Spot's scheme: ``-d``/``--dot`` (default), ``-H``/``--hoa``, ``--json``,
``--stats[=FORMAT]``, ``-o FILE``. The older ``-o dot|hoa|json|stats`` still selects a format
(with a deprecation note on standard error) and ``-O FILE`` still names the output file.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar, cast

from hrspec.errors import HrspecError, SpecSyntaxError

if TYPE_CHECKING:
    from hrspec.automata.dfa import DBA, DFA
    from hrspec.automata.words import Lasso, Word
    from hrspec.logic.ast import Formula
    from hrspec.output import AtomicFile

__all__ = ["add_io_arguments", "add_input_arguments", "add_output_arguments",
           "add_syntax_option", "read_formula_lines", "read_text", "translate_formulas",
           "OutputPlan", "output_plan", "render", "parse", "emit", "FORMATS", "STATS_DIRECTIVES"]

FORMATS = ("dot", "hoa", "json", "stats")
_Aut = TypeVar("_Aut", bound="DFA | DBA")  # what a translator command writes
_FLAG = {"dot": "-d", "hoa": "-H", "json": "--json", "stats": "--stats"}

#: ``--stats=FORMAT`` directives (Spot's letters where Spot has them) and what they print.
STATS_DIRECTIVES = {
    "f": "the formula", "F": "the input file name (empty with -f)",
    "L": "the line of the formula in its file (empty with -f)", "s": "states",
    "e": "edges (state pairs with a transition)", "t": "transitions (letters counted)",
    "a": "acceptance sets (1)", "A": "accepting states", "x": "number of atoms",
    "X": "the atoms, comma-separated", "d": "1 if deterministic (always)",
    "p": "1 if complete (always)", "r": "wall-clock seconds of the translation",
    "R": "CPU seconds of the translation", "%": "a single %",
}


def add_input_arguments(p: argparse.ArgumentParser) -> None:
    """``-f FORMULA`` or ``-F FILE`` (one of them required)."""
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("-f", "--formula", help="the formula")
    src.add_argument("-F", "--file", help="a file with one formula per line (blank lines and "
                                          "lines starting with '#' are skipped; '-' = stdin)")


def add_syntax_option(p: argparse.ArgumentParser) -> None:
    """``--syntax spot|lydia`` (``args.syntax``, None when not given)."""
    p.add_argument("--syntax", choices=("spot", "lydia"), default=None,
                   help="formula dialect (docs/syntax.md): spot (default: 1/0, TRUE/FALSE, xor, "
                        "[] and <> accepted) or lydia (end, tt/ff, quoted atoms, Lydia's "
                        "precedence)")


def add_output_arguments(p: argparse.ArgumentParser, hoa_help: str, stats_help: str, *,
                         lasso: bool = False) -> None:
    """``-d``/``-H``/``--json``/``--stats[=FORMAT]``, ``-o FILE``, ``-O FILE``, ``--word``."""
    fmt = p.add_mutually_exclusive_group()
    fmt.add_argument("-d", "--dot", dest="format", action="store_const", const="dot",
                     help="Graphviz DOT (the default)")
    fmt.add_argument("-H", "--hoa", dest="format", action="store_const", const="hoa",
                     help=f"HOA v1 ({hoa_help})")
    fmt.add_argument("--json", dest="format", action="store_const", const="json",
                     help="JSON (JSON Lines with -F)")
    directives = ", ".join(f"%{k} {v}" for k, v in STATS_DIRECTIVES.items()).replace("%", "%%")
    fmt.add_argument("--stats", dest="stats_format", nargs="?", const="", default=None,
                     metavar="FORMAT",
                     help=f"one line of statistics ({stats_help}); --stats=FORMAT prints FORMAT "
                          f"with Spot-like directives: {directives}")
    p.add_argument("-o", "--output", metavar="FILE",
                   help="write to FILE instead of standard output (the older '-o dot|hoa|json|"
                        "stats' still selects a format, with a deprecation note; write ./dot "
                        "for a file of that name)")
    p.add_argument("-O", "--outfile", metavar="FILE", help="the same as -o FILE")
    example = '"{a} ({b} {})"' if lasso else '"{a,b} {b} {}"'
    kind = ("a lasso u (v): u followed by v repeated forever" if lasso
            else "a finite word; \"\" is the empty word")
    p.add_argument("--word", action="append", default=[], metavar="W",
                   help=f"print whether the automaton accepts W, {kind} (letters {{…}} with "
                        f"the true atoms, separated by spaces, e.g. {example}; "
                        "docs/syntax.md); repeatable, one line per word")


def add_io_arguments(p: argparse.ArgumentParser, hoa_help: str, stats_help: str, *,
                     lasso: bool = False) -> None:
    """The input, syntax and output options of a formula translator."""
    add_input_arguments(p)
    add_syntax_option(p)
    add_output_arguments(p, hoa_help, stats_help, lasso=lasso)


@dataclass(frozen=True, slots=True)
class OutputPlan:
    """What to write for each automaton.

    Parameters
    ----------
    format : str or None
        One of :data:`FORMATS`; None: only the ``--word`` lines.
    stats : tuple or None
        The parsed ``--stats=FORMAT`` (literal strings and one-letter directives); None for
        the default statistics line.
    outfile : str or None
        Where to write (None: standard output).
    words : tuple
        ``(text, word)`` of every ``--word``, parsed.
    lasso : bool
        Whether the words are lassos.
    """

    format: str | None
    stats: tuple[tuple[str, str], ...] | None
    outfile: str | None
    words: tuple[tuple[str, Word | Lasso], ...]
    lasso: bool = False

    def __post_init__(self) -> None:
        if self.format is not None and self.format not in FORMATS:
            raise ValueError(f"format must be one of {FORMATS} or None, not {self.format!r}")


def _warn(text: str) -> None:
    sys.stderr.write(text + "\n")
    sys.stderr.flush()


def output_plan(args: argparse.Namespace, command: str, *, lasso: bool = False) -> OutputPlan:
    """The :class:`OutputPlan` of parsed options; the deprecated ``-o FORMAT`` is noted on
    standard error.

    Raises
    ------
    HrspecError
        On conflicting options, an unknown ``--stats`` directive or a bad ``--word``.
    """
    fmt = "stats" if args.stats_format is not None else args.format
    outfile = args.output
    if outfile in FORMATS:
        if fmt is not None:
            raise HrspecError(f"hrspec {command}: -o {outfile} (an output format) and "
                              f"{_FLAG[fmt]} together; use one of them")
        fmt, outfile = outfile, None
        _warn(f"hrspec {command}: note: -o {fmt} is deprecated, use {_FLAG[fmt]} "
              "(-o FILE now names the output file)")
    if outfile is not None and args.outfile is not None:
        raise HrspecError(f"hrspec {command}: two output files (-o {outfile} and "
                          f"-O {args.outfile}); give one")
    outfile = outfile if outfile is not None else args.outfile
    words: tuple[tuple[str, Word | Lasso], ...] = ()
    if args.word:
        from hrspec.automata.words import parse_lasso, parse_word

        read = parse_lasso if lasso else parse_word
        words = tuple((w, read(w)) for w in args.word)
    if fmt is None and not words:
        fmt = "dot"
    stats = _parse_stats(args.stats_format) if args.stats_format else None
    return OutputPlan(fmt, stats, outfile, words, lasso)


def _parse_stats(text: str) -> tuple[tuple[str, str], ...]:
    """``(literal, directive)`` pieces of a ``--stats`` format (directive "" at the end)."""
    pieces: list[tuple[str, str]] = []
    literal: list[str] = []
    i = 0
    while i < len(text):
        c = text[i]
        if c != "%":
            literal.append(c)
            i += 1
            continue
        d = text[i + 1] if i + 1 < len(text) else ""
        if d not in STATS_DIRECTIVES:
            shown = f"%{d}" if d else "a lone % at the end"
            raise HrspecError(f"--stats: unknown directive {shown} at column {i + 1} of the "
                              f"format; known: {', '.join('%' + k for k in STATS_DIRECTIVES)}")
        pieces.append(("".join(literal), d))
        literal = []
        i += 2
    if not pieces:
        raise HrspecError(f"--stats: the format {text!r} has no %-directive (an argument read "
                          "as the format? write --stats=FORMAT, or give the argument before "
                          "--stats)")
    pieces.append(("".join(literal), ""))
    return tuple(pieces)


def _transitions(aut: DFA | DBA) -> int:
    from hrspec.automata.bdd import manager

    bdd, n = manager(), len(aut.atoms)
    return sum(int(bdd.count(g, nvars=n)) if n else 1
               for q in range(aut.num_states) for _, g in aut.edges[q])


def _stats_line(pieces: Sequence[tuple[str, str]], aut: DFA | DBA, info: dict[str, Any]
                ) -> str:
    values = {
        "f": lambda: info["formula"], "F": lambda: info["file"], "L": lambda: info["line"],
        "s": lambda: str(aut.num_states), "e": lambda: str(aut.num_edges),
        "t": lambda: str(_transitions(aut)), "a": lambda: "1",
        "A": lambda: str(len(aut.accepting)), "x": lambda: str(len(aut.atoms)),
        "X": lambda: ",".join(aut.atoms), "d": lambda: "1", "p": lambda: "1",
        "r": lambda: f"{info['seconds']:.6f}", "R": lambda: f"{info['cpu']:.6f}",
        "%": lambda: "%",
    }
    return "".join(lit + (values[d]() if d else "") for lit, d in pieces) + "\n"


def render(plan: OutputPlan, aut: _Aut, default_stats: Callable[[_Aut], str], *, formula: str,
           source: str | None = None, line: int | None = None, seconds: float = 0.0,
           cpu: float = 0.0) -> str:
    """The text written for one automaton: its chosen format, then one line per word
    (``WORD: accepted`` or ``WORD: rejected``). With ``-F`` (``line`` given) statistics
    and word lines start ``FILE:LINE: ``. Atoms of a word the automaton does not read are
    noted on standard error."""
    where = f"{source}:{line}: " if line is not None else ""
    parts = []
    if plan.format == "stats":
        if plan.stats is None:
            parts.append(f"{where}{default_stats(aut)} seconds={seconds:.6f}\n")
        else:
            info = {"formula": formula, "file": source if line is not None else "",
                    "line": str(line) if line is not None else "", "seconds": seconds,
                    "cpu": cpu}
            parts.append(_stats_line(plan.stats, aut, info))
    elif plan.format == "dot":
        from hrspec.render.dot import automaton_dot

        parts.append(automaton_dot(aut))
    elif plan.format == "hoa":
        from hrspec.formats.automaton import to_hoa

        parts.append(to_hoa(aut))
    elif plan.format == "json":
        from hrspec.formats.automaton import to_json

        parts.append(to_json(aut) + "\n")
    if plan.words:
        parts.extend(_word_lines(plan, aut, where))
    return "".join(parts)


def _word_lines(plan: OutputPlan, aut: DFA | DBA, where: str) -> Iterator[str]:
    from hrspec.automata.words import accepts, format_lasso, format_word, word_atoms

    known = set(aut.atoms)
    for _, word in plan.words:
        if plan.lasso:
            shown = format_lasso(*cast("Lasso", word))
        else:
            shown = format_word(cast("Word", word))
        unread = sorted(word_atoms(word, plan.lasso) - known)
        if unread:
            names = ", ".join(unread)
            _warn(f"{where}note: the automaton does not read {names} (in the word {shown})")
        verdict = "accepted" if accepts(aut, word) else "rejected"
        yield f"{where}{shown}: {verdict}\n"


def parse(text: str, *, syntax: str | None = None, **kw: Any) -> Formula:
    """:func:`hrspec.grammar.formula.parse_formula` in the ``--syntax`` dialect (None: the
    default one)."""
    from hrspec.grammar.formula import parse_formula

    if syntax is not None:
        kw["syntax"] = syntax
    return parse_formula(text, **kw)


def read_formula_lines(text: str, source: str, logic: str, next_mode: str | None = None,
                       syntax: str | None = None) -> Iterator[tuple[int, str, Formula]]:
    """``(line number, text, formula)`` for every formula line of a file's text.

    Blank lines and lines whose first non-blank character is ``#`` are skipped; line
    endings may be LF or CRLF. Syntax errors name ``source``, the line and the column.
    """
    for number, stripped, column in _formula_lines(text.splitlines()):
        yield number, stripped, parse(stripped, syntax=syntax, logic=logic,
                                      next_mode=next_mode, source=source, line=number,
                                      column=column)


def read_text(path: str) -> tuple[str, str]:
    """``(source name, text)`` of a file, or of standard input for ``-``.

    Read as UTF-8 (a byte-order mark is dropped), at most :data:`hrspec.limits.MAX_INPUT_BYTES`
    bytes; :class:`hrspec.errors.InputError` otherwise.
    """
    from hrspec.limits import read_input

    source = "<stdin>" if path == "-" else path
    return source, read_input(path, source=source)


def emit(plan: OutputPlan, chunks: Iterator[str]) -> None:
    """Write every chunk: to standard output as it comes (flushed), or to the plan's file,
    which is replaced only when all chunks are written."""
    out: AtomicFile | None = None
    if plan.outfile:  # standard output needs no hrspec.output (pathlib, tempfile, json)
        from hrspec.output import AtomicFile

        out = AtomicFile(plan.outfile)
    try:
        for chunk in chunks:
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


def translate_formulas(args: argparse.Namespace, logic: str, translate: Callable[..., _Aut],
                       stats: Callable[[_Aut], str], next_mode: str | None = None, *,
                       command: str = "", lasso: bool = False) -> int:
    """Translate ``-f`` or every line of ``-F``, and write the chosen output.

    With ``-F`` each result is written as soon as it is computed (flushed); a line that
    fails (syntax, unsupported formula, a limit) is reported on standard error as
    ``FILE:LINE: message`` and the batch goes on; the exit status is 2 if any line failed.
    An output file receives every good result and replaces FILE's previous content only when
    the batch is over (an interrupted batch leaves FILE as it was).
    """
    if args.max_states < 1:
        raise HrspecError("--max-states must be at least 1")
    plan = output_plan(args, command or logic, lasso=lasso)
    syntax = getattr(args, "syntax", None)
    if args.formula is not None:
        source = "<formula>"
        batch: Iterator = iter([(None, args.formula.strip(), None)])
        formula = parse(args.formula, syntax=syntax, logic=logic, next_mode=next_mode)
    elif args.file == "-":
        source, formula = "<stdin>", None
        batch = _formula_lines(_stdin_lines())  # one at a time: results come as lines do
    else:
        source, text = read_text(args.file)
        batch, formula = _formula_lines(text.splitlines()), None
    failed = [0]

    def results() -> Iterator[str]:
        for line, text, column in batch:
            try:
                f = formula if line is None else parse(
                    text, syntax=syntax, logic=logic, next_mode=next_mode, source=source,
                    line=line, column=column)
                yield _one(plan, translate, stats, f, text, source, line, args.max_states)
            except (HrspecError, RecursionError) as exc:
                if line is None:
                    raise _plain(exc) from None
                _report(exc.format() if isinstance(exc, SpecSyntaxError)
                        else f"{source}:{line}: {_plain(exc)}")
                failed[0] += 1

    emit(plan, results())
    return 2 if failed[0] else 0


def _plain(exc: BaseException) -> HrspecError:
    if isinstance(exc, RecursionError):
        return HrspecError("formula nested too deeply for this translator")
    return exc  # type: ignore[return-value]


def _one(plan: OutputPlan, translate: Callable[..., _Aut], stats: Callable[[_Aut], str],
         formula: Formula | None, text: str, source: str, line: int | None,
         max_states: int) -> str:
    start, cpu = time.perf_counter(), time.process_time()
    aut = translate(formula, max_states=max_states, label=text)
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    return render(plan, aut, stats, formula=text, source=source, line=line, seconds=seconds,
                  cpu=cpu)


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


def _formula_lines(lines: Sequence[str] | Iterator[str]) -> Iterator[tuple[int, str, int]]:
    """``(line number, stripped text, column of its first character)`` of every formula
    line (blank lines and ``#`` comments skipped)."""
    for number, line in enumerate(lines, start=1):
        if number == 1:
            line = line.removeprefix("\ufeff")
        stripped = line.strip()
        if stripped and not stripped.startswith("#"):
            yield number, stripped, len(line) - len(line.lstrip()) + 1
