"""Tests' shorthand for translating LTLf text: the text is parsed here (as the CLI does)
and the AST handed to :func:`hrspec.translators.ltlf2dfa.ltlf_to_dfa`, which takes formulas
only."""

from __future__ import annotations

from typing import Any

from hrspec.automata.dfa import DFA
from hrspec.grammar.formula import NextMode, parse_formula
from hrspec.logic.ast import Formula
from hrspec.translators import ltlf2dfa as _translator

__all__ = ["ltlf_to_dfa", "ltlf"]


def ltlf(text: str, next_mode: NextMode = None) -> Formula:
    """``text`` parsed as LTLf (bare ``X`` read by ``next_mode``)."""
    return parse_formula(text, logic="ltlf", next_mode=next_mode)


def ltlf_to_dfa(formula: Formula | str, *, next_mode: NextMode = None, **options: Any) -> DFA:
    """The translator on ``formula``, text parsed first."""
    if isinstance(formula, str):
        formula = ltlf(formula, next_mode)
    return _translator.ltlf_to_dfa(formula, **options)
