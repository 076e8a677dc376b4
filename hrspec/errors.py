"""Exceptions raised by hrspec.

Every error caused by user input is a subclass of :class:`HrspecError`.  A
missing winning strategy is never an exception: solvers return it as a result.
"""

from __future__ import annotations

__all__ = [
    "excerpt", "make_error",
    "HrspecError",
    "SpecSyntaxError",
    "SpecError",
    "UnsupportedFormulaError",
    "LimitExceededError",
    "GameError",
    "InputError",
]


class HrspecError(Exception):
    """Base class of every error hrspec raises for bad input or exceeded limits."""


class SpecSyntaxError(HrspecError):
    """Text that does not parse, with its position.

    Parameters
    ----------
    message : str
        What is wrong, in words.
    source : str
        Name of the input (a file name, ``<formula>``, ``<stdin>``).
    line, column : int
        1-based position of the offending character.
    excerpt : str
        The offending source line with a caret under the column ('' if unknown).
    hint : str
        How to fix it ('' if there is nothing to add).
    """

    def __init__(self, message: str, *, source: str = "<input>", line: int = 1,
                 column: int = 1, excerpt: str = "", hint: str = "") -> None:
        self.message = message
        self.source = source
        self.line = line
        self.column = column
        self.excerpt = excerpt
        self.hint = hint
        super().__init__(self.format())

    def format(self) -> str:
        """``SOURCE:line:col: message`` followed by the excerpt and hint lines."""
        text = f"{self.source}:{self.line}:{self.column}: {self.message}"
        if self.excerpt:
            text += "\n" + self.excerpt
        if self.hint:
            text += "\n" + self.hint
        return text


class SpecError(HrspecError):
    """One or more semantic errors in a spec, each a :class:`SpecSyntaxError`-like positioned error."""

    def __init__(self, errors: list[SpecSyntaxError]) -> None:
        if not errors:
            raise ValueError("SpecError needs at least one error")
        self.errors = list(errors)
        super().__init__("\n".join(e.format() for e in self.errors))


class UnsupportedFormulaError(HrspecError):
    """A formula outside the class a translator supports (the message names the subformula)."""


class LimitExceededError(HrspecError):
    """A search exceeded its size limit (states, vertices, steps)."""


class GameError(HrspecError):
    """A malformed game: unknown vertices, dead ends, bad priorities, bad files."""


class InputError(HrspecError):
    """An input that cannot be read: missing, too large (:mod:`hrspec.limits`), or not UTF-8.

    Parameters
    ----------
    source : str
        Name of the input (a file name or ``<stdin>``).
    reason : str
        What is wrong, in words.
    line : int, optional
        1-based line of the problem, when known.
    """

    def __init__(self, source: str, reason: str, *, line: int | None = None) -> None:
        self.source = source
        self.reason = reason
        self.line = line
        where = source if line is None else f"{source}:{line}"
        super().__init__(f"{where}: {reason}")


def excerpt(text: str, line: int, column: int) -> str:
    """The 1-based ``line`` of ``text`` and a caret under ``column``."""
    lines = text.splitlines()
    if not 1 <= line <= len(lines):
        return ""
    src = lines[line - 1].rstrip("\r")
    if len(src) > 160:  # keep a window around the column
        start = max(0, column - 80)
        src = src[start:start + 160]
        column -= start
    return f"  {src}\n  {' ' * (max(column, 1) - 1)}^"


def make_error(message: str, text: str, source: str, line: int, column: int,
               hint: str = "") -> SpecSyntaxError:
    """A :class:`SpecSyntaxError` with an excerpt of ``text`` at (line, column)."""
    return SpecSyntaxError(message, source=source, line=line, column=column,
                           excerpt=excerpt(text, line, column), hint=hint)
