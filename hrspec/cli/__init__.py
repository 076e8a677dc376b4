"""The ``hrspec`` command.

Each subcommand lives in a module of this package that defines
``register(subparsers)``; the module adds its parser and sets
``func=run`` where ``run(args) -> int`` returns the exit status.
Input errors (:class:`hrspec.errors.HrspecError`) are printed as
``SOURCE:line:col: message`` and give exit status 2, never a traceback; so do output files
that cannot be written (:class:`hrspec.output.OutputError`). SIGINT and SIGTERM print one
line on standard error and give exit status 130 and 143; output files are written whole or
not at all (:mod:`hrspec.output`).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import gc
import importlib
import os
import sys
from collections.abc import Iterator, Sequence

from hrspec.collector import collector_paused
from hrspec.errors import HrspecError
from hrspec.signals import Terminated, handle_termination

__all__ = ["main", "build_parser", "add_semantics_option", "starting"]


@contextlib.contextmanager
def starting() -> Iterator[None]:
    """Around a command's start-up (importing modules, building the parser, reading the
    input): the cyclic collector paused, and what is alive at the end moved out of its reach
    (``gc.freeze``).  Those objects (modules, classes, the input's structures) stay alive
    while the command runs; the collector's passes over them would only find them alive
    again (about half of its time in a run of a building)."""
    with collector_paused():
        try:
            yield
        finally:
            gc.freeze()


def add_semantics_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--semantics whole|prefix`` (``args.semantics``, None when not given)."""
    parser.add_argument(
        "--semantics", choices=("whole", "prefix"), default=None,
        help="how a task judges the local plays of its context: whole (the whole part of each "
             "local play inside the context must satisfy it) or prefix (the paper's reading: "
             "some non-empty prefix must). Default: the spec's `semantics` line, else whole")


class _Parser(argparse.ArgumentParser):
    """argparse's parser (also of the subcommands), whose formatters learn the terminal's width
    as ``shutil.get_terminal_size`` does, without importing shutil and the compression modules
    it brings: argparse makes a formatter for each argument it adds."""

    def _get_formatter(self) -> argparse.HelpFormatter:
        return self.formatter_class(prog=self.prog, width=_columns() - 2)  # type: ignore[call-arg]


def _columns() -> int:
    """The terminal's width in columns, found as ``shutil.get_terminal_size().columns``."""
    try:
        columns = int(os.environ["COLUMNS"])
    except (KeyError, ValueError):
        columns = 0
    if columns <= 0:
        try:
            columns = os.get_terminal_size(sys.__stdout__.fileno()).columns  # type: ignore[union-attr]
        except (AttributeError, ValueError, OSError):
            columns = 0
    return columns or 80


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """The argument parser of every subcommand (also used to generate the CLI reference), or,
    with ``only``, of that subcommand alone (a run imports no other command's module)."""
    parser = _Parser(
        prog="hrspec",
        description="Hierarchical reactive controller synthesis.",
    )
    from hrspec import __version__

    parser.add_argument("--version", action="version", version=f"hrspec {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in _command_modules():
        if only is not None and name != only:
            continue
        module = importlib.import_module(f"{__name__}.{name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``hrspec`` command; returns the exit status."""
    _freeze_at_exit()
    words = sys.argv[1:] if argv is None else list(argv)
    name = "hrspec"
    try:
        name = _command_name(words)
        with handle_termination():  # from the start: a signal while importing is clean too
            with starting():
                parser = build_parser(words[0] if name != "hrspec" else None)
                args = parser.parse_args(argv)
            if getattr(args, "func", None) is None:
                parser.print_help(sys.stderr)
                return 2
            status = int(args.func(args) or 0)
            sys.stdout.flush()  # a full disk behind stdout is reported here, not at exit
            return status
    except HrspecError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except OSError as exc:
        if isinstance(exc, BrokenPipeError):
            _quiet_stdout()
            return 0
        if exc.filename is None:
            _quiet_stdout()
        _last_words(f"{name}: {_os_error_text(exc)}")
        return 2
    except KeyboardInterrupt:
        _last_words(f"{name}: interrupted")
        return 130
    except Terminated:
        _last_words(f"{name}: terminated")
        return 143
    except RuntimeError as exc:
        signal_exc = _signal_cause(exc)
        if signal_exc is None:
            raise
        interrupted = isinstance(signal_exc, KeyboardInterrupt)
        _last_words(f"{name}: {'interrupted' if interrupted else 'terminated'}")
        return 130 if interrupted else 143


@functools.cache
def _freeze_at_exit() -> None:
    """At interpreter shutdown, take every live object out of the cyclic collector's reach
    first: its passes over all that a command imported take ~25 ms of a one-formula run.
    Nothing alive at exit needs the collector: BDDs go by reference counting
    (:mod:`hrspec.automata.bdd`), output is flushed and files are closed before ``main``
    returns."""
    import atexit
    import gc

    atexit.register(gc.freeze)


def _signal_cause(exc: BaseException) -> BaseException | None:
    """The KeyboardInterrupt or Terminated that ``exc`` wraps: Python turns one raised while a
    class body is set up during an import into a ``RuntimeError`` (``__set_name__``)."""
    seen: set[int] = set()
    cause: BaseException | None = exc
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, (KeyboardInterrupt, Terminated)):
            return cause
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return None


@functools.cache
def _command_modules() -> tuple[str, ...]:
    """The names of this package's public modules (the subcommands), sorted."""
    names = set()
    for folder in __path__:
        try:
            entries = os.listdir(folder)
        except OSError:
            continue
        for entry in entries:
            stem, _, ext = entry.rpartition(".")
            if ext != "py":
                stem = entry if os.path.isfile(os.path.join(folder, entry, "__init__.py")) else ""
            if stem.isidentifier() and not stem.startswith("_"):
                names.add(stem)
    return tuple(sorted(names))


def _command_name(argv: list[str]) -> str:
    """``hrspec COMMAND`` for messages, known before the parser is built."""
    return f"hrspec {argv[0]}" if argv and argv[0] in _command_modules() else "hrspec"


def _os_error_text(exc: OSError) -> str:
    import errno

    reason = exc.strerror or str(exc)
    if exc.filename is not None:
        return f"{exc.filename}: {reason}"
    if exc.errno in (errno.ENOSPC, errno.EIO, errno.EDQUOT, errno.EFBIG):
        return f"cannot write standard output: {reason}"
    return reason


def _last_words(text: str) -> None:
    """One line on standard error (after a live progress line, on a line of its own)."""
    try:
        if sys.stderr.isatty():
            sys.stderr.write("\r\x1b[K")
        sys.stderr.write(text + "\n")
        sys.stderr.flush()
    except (OSError, ValueError):
        pass


def _quiet_stdout() -> None:
    """After a broken pipe or a failed write, point standard output at /dev/null so the
    interpreter's final flush does not complain."""
    import os

    stdout = sys.__stdout__
    if stdout is None or sys.stdout is not stdout:
        return  # replaced by the caller (a test harness): leave its descriptors alone
    try:
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, stdout.fileno())
        os.close(fd)
    except (OSError, ValueError):
        pass


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
