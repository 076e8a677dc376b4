"""Words as text (hrspec.automata.words): reading, printing, errors at the column, limits,
and membership against the reference trace semantics."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata import words as W
from hrspec.errors import SpecSyntaxError
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltl_holds_lasso, ltlf_holds
from tests.strategies import formulas, lassos, traces

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
ODD = ("a", "at(f1.hall)", "ctx:f1.kitchen", "my atom", "f(x,y)", "_b2")


@SETTINGS
@given(traces(ODD, max_len=6))
def test_finite_words_read_back(word):
    text = W.format_word(word)
    assert W.parse_word("" if text == "ε" else text) == word


@SETTINGS
@given(lassos(ODD))
def test_lassos_read_back(lasso):
    prefix, loop = lasso
    text = W.format_lasso(prefix, loop)
    assert W.parse_lasso(text) == (prefix, loop)
    assert W.parse_lasso(text + "^w") == W.parse_lasso(text + "^ω") == (prefix, loop)


def test_examples():
    a, b = frozenset({"a"}), frozenset({"b"})
    assert W.parse_word("{a,b} {b} {}") == (a | b, b, frozenset())
    assert W.parse_word("") == W.parse_word("   ") == ()
    assert W.parse_word(' { a , "b" }{b}') == (a | b, b)
    assert W.parse_lasso("{a} ({b} {})") == ((a,), (b, frozenset()))
    assert W.parse_lasso("({b})^w") == ((), (b,))


@pytest.mark.parametrize("text, column, words", [
    ("{a", 3, "expected ',' or '}'"),
    ("{a,}", 4, "expected an atom"),
    ("a", 1, "expected a letter"),
    ("{a} {b}}", 8, "unexpected '}'"),
    ("{a} ({b})", 5, "a finite word has no loop"),
    ('{"x}', 2, "unterminated quoted atom"),
    ('{""}', 2, "empty quoted atom"),
    ("{f(x}", 3, "unclosed '('"),
    ("{a}\n{b}", 4, "one line"),
    ("{a} ^w", 5, "'^w' may only follow the loop"),
])
def test_word_errors_name_the_column(text, column, words):
    with pytest.raises(SpecSyntaxError) as exc:
        W.parse_word(text)
    assert str(exc.value).startswith(f"<word>:1:{column}: ")
    assert words in exc.value.message


@pytest.mark.parametrize("text, column, words", [
    ("{a}", 4, "a lasso needs a loop"),
    ("{a} ()", 5, "at least one letter"),
    ("{a} ({b}", 9, "missing ')' closing the loop opened at column 5"),
    ("({a}) {b}", 7, "nothing may follow the loop"),
    ("({a} ({b}))", 6, "one loop"),
    ("({a})^x", 6, "nothing may follow"),
])
def test_lasso_errors_name_the_column(text, column, words):
    with pytest.raises(SpecSyntaxError) as exc:
        W.parse_lasso(text)
    assert str(exc.value).startswith(f"<word>:1:{column}: ")
    assert words in exc.value.message


def test_limits():
    with pytest.raises(SpecSyntaxError, match="MAX_WORD_LETTERS"):
        W.parse_word("{} " * (W.MAX_WORD_LETTERS + 1))
    assert len(W.parse_word("{}" * W.MAX_WORD_LETTERS)) == W.MAX_WORD_LETTERS
    with pytest.raises(SpecSyntaxError, match="MAX_WORD_CHARS"):
        W.parse_word(" " * (W.MAX_WORD_CHARS + 1))
    with pytest.raises(SpecSyntaxError, match="MAX_WORD_LETTERS"):
        W.parse_lasso("{} " * W.MAX_WORD_LETTERS + "({})")


@SETTINGS
@given(formulas(("a", "b"), max_depth=3), st.lists(traces(("a", "b", "c"), max_len=5),
                                                     max_size=8))
def test_dfa_membership_matches_the_trace_semantics(f, ws):
    dfa = ltlf_to_dfa(f)
    for w in ws:
        text = W.format_word(w)
        assert W.accepts(dfa, W.parse_word("" if text == "ε" else text)) == ltlf_holds(f, w)


@pytest.mark.parametrize("text", ["G F a", "G (r -> F g)", "F a & G b", "X X a"])
@SETTINGS
@given(st.lists(lassos(("a", "b", "r", "g"), 3, 3), max_size=8))
def test_dba_membership_matches_the_lasso_semantics(text, ls):
    from hrspec.grammar.formula import parse_formula

    f = parse_formula(text, logic="ltl")
    dba = ltl_to_dba(f)
    for prefix, loop in ls:
        assert W.accepts(dba, W.parse_lasso(W.format_lasso(prefix, loop))) == \
            ltl_holds_lasso(f, prefix, loop)
