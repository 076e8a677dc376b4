"""Lazy loading of the package's ``.lark`` grammars and shared error helpers."""

from __future__ import annotations

import functools
from importlib import resources

import lark.lexer as _lexer
from lark import Lark

from hrspec.errors import SpecSyntaxError

__all__ = ["grammar_text", "excerpt", "make_error"]


@functools.cache
def grammar_text(name: str) -> str:
    """Text of the grammar file ``hrspec/grammar/NAME.lark`` (package data)."""
    return resources.files("hrspec.grammar").joinpath(f"{name}.lark").read_text(encoding="utf-8")


@functools.cache
def lalr(name: str, start: str = "start") -> Lark:
    """An LALR parser (positions kept) for grammar ``name``, built once.

    lark's check for colliding terminals (with ``interegular``, when installed) is a grammar
    author's diagnostic that costs more than building the parser; the package's grammars are
    fixed (``tests/grammar`` runs the check), so it is skipped here."""
    checked = _lexer.has_interegular
    _lexer.has_interegular = False
    try:
        return Lark(grammar_text(name), parser="lalr", start=start, propagate_positions=True,
                    maybe_placeholders=False)
    finally:
        _lexer.has_interegular = checked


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
