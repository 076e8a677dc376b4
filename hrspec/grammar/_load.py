"""lark's parsers of the package's ``.lark`` grammars, for ``scripts/gen_parse_tables.py`` and
the tests: the package itself parses from the generated tables (:mod:`hrspec.grammar._lalr`)
and never imports lark."""

from __future__ import annotations

import functools
from importlib import resources

import lark.lexer as _lexer
from lark import Lark

from hrspec.errors import excerpt, make_error

__all__ = ["grammar_text", "lalr", "excerpt", "make_error"]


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
