"""The package's grammars have no colliding terminals (lark's strict check, which
:func:`hrspec.grammar._load.lalr` skips at run time)."""

from __future__ import annotations

import pytest
from lark import Lark
from lark.exceptions import LexError

from hrspec.grammar._load import grammar_text, lalr

pytest.importorskip("interegular")

GRAMMARS = ("hrs", "formula", "formula_lydia")


@pytest.mark.parametrize("name", GRAMMARS)
def test_grammar_passes_lark_strict_mode(name):
    Lark(grammar_text(name), parser="lalr", propagate_positions=True, maybe_placeholders=False,
         strict=True)


def test_strict_mode_would_catch_a_collision():
    with pytest.raises(LexError):
        Lark('start: A | B\nA: /a+/\nB: /a/\n', parser="lalr", strict=True)


def test_the_run_time_parsers_leave_the_check_on_for_others():
    import lark.lexer

    before = lark.lexer.has_interegular
    lalr.cache_clear()
    lalr("formula")
    assert lark.lexer.has_interegular == before
