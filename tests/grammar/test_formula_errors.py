"""Golden table of bad formulas: exact message, line and column; no internal names leak."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.errors import HrspecError, SpecSyntaxError
from hrspec.grammar.formula import parse_formula

OPERAND = "a formula (an atom, a constant, a unary operator or '(')"

# (text, logic, message, line, column) -- positions counted by hand, 1-based.
GOLDEN = [
    ("", "ltlf", "empty formula", 1, 1),
    ("  \n\t ", "ltlf", "empty formula", 1, 1),
    ("a P b", "ltlf", "unknown operator 'P'", 1, 3),
    ("a $ b", "ltlf", "unexpected character '$'", 1, 3),
    ("a &", "ltlf", f"unexpected end of input; expected {OPERAND}", 1, 4),
    ("a &\n", "ltlf", f"unexpected end of input; expected {OPERAND}", 1, 4),
    ("F", "ltlf", f"unexpected end of input; expected {OPERAND}", 1, 2),
    ("(a & b", "ltlf", "missing ')' to close the '(' at 1:1", 1, 7),
    ("G (a\n  & F (b)", "ltlf", "missing ')' to close the '(' at 1:3", 2, 10),
    ("a)", "ltlf", "unmatched ')'", 1, 2),
    ("a\n\n)", "ltlf", "unmatched ')'", 3, 1),
    ("X a", "ltlf", "bare 'X' is ambiguous on finite traces", 1, 1),
    ("G (a -> X b)", "ltlf", "bare 'X' is ambiguous on finite traces", 1, 9),
    ("a & & b", "ltlf", f"unexpected '&'; expected {OPERAND}", 1, 5),
    ("a -> -> b", "ltlf", f"unexpected '->'; expected {OPERAND}", 1, 6),
    ("()", "ltlf", f"unexpected ')'; expected {OPERAND}", 1, 2),
    ("a b", "ltlf", "unexpected atom b; expected a binary operator or the end of the formula", 1, 3),
    ("(a b)", "ltlf", "unexpected atom b; expected a binary operator or ')'", 1, 4),
    ("true false", "ltlf",
     "unexpected 'false'; expected a binary operator or the end of the formula", 1, 6),
    ("a &\n  & b", "ltlf", f"unexpected '&'; expected {OPERAND}", 2, 3),
    ("a &\r\n& b", "ltlf", f"unexpected '&'; expected {OPERAND}", 2, 1),
    ("a\r\n& $", "ltlf", "unexpected character '$'", 2, 3),
    ("F last", "ltl", "'last' is only meaningful on finite traces (LTLf)", 1, 3),
    ("F (a U b) & X[! c", "ltlf", "unexpected '['", 1, 14),
    ('"abc & d', "ltlf", "unterminated quoted atom: missing the closing '\"'", 1, 1),
    ('""', "ltlf", "empty quoted atom", 1, 1),
    ("1a & b", "ltlf", "an atom cannot start with a digit: '1a'", 1, 1),
    ("a <> b", "ltlf",
     "unexpected '<>'; expected a binary operator or the end of the formula", 1, 3),
    ("a - b", "ltlf", "unknown operator '-'", 1, 3),
    ("a AND b", "ltlf", "unknown operator 'AND'", 1, 3),
    ("a XOR b", "ltlf", "unknown operator 'XOR'", 1, 3),
    ("a Hall", "ltlf", "unknown operator 'Hall'", 1, 3),
    ("U", "ltlf", f"unexpected 'U'; expected {OPERAND}", 1, 1),
    ("F W b", "ltlf", f"unexpected 'W'; expected {OPERAND}", 1, 3),
    ("a ^", "ltlf", f"unexpected end of input; expected {OPERAND}", 1, 4),
    ("10", "ltlf", "an atom cannot start with a digit: '10'", 1, 1),
    ("X[2] a", "ltl", "unexpected '['", 1, 2),
    ("Falsey", "ltlf",
     "unexpected atom y; expected a binary operator or the end of the formula", 1, 6),
    ("'a b'", "ltlf", "unexpected character \"'\"", 1, 1),
    ("at()", "ltlf", "unexpected ')'; expected a predicate argument (a name or \"quoted\" text)",
     1, 4),
    ("at(x y)", "ltlf",
     "unexpected atom y in the arguments of a predicate; expected ',' or ')'", 1, 6),
    ("at(f1.hall", "ltlf", "missing ')' to close the '(' at 1:3", 1, 11),
    ("true(x)", "ltlf",
     "unexpected '('; expected a binary operator or the end of the formula", 1, 5),
    ("a U\n  b\n  U", "ltlf", f"unexpected end of input; expected {OPERAND}", 3, 4),
    ("X a", "ltl", None, 0, 0),  # not an error in LTL
]


@pytest.mark.parametrize("text, logic, message, line, column", GOLDEN,
                         ids=[repr(g[0]) for g in GOLDEN])
def test_golden_errors(text, logic, message, line, column):
    if message is None:
        parse_formula(text, logic=logic)
        return
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula(text, logic=logic, source="in.ltlf")
    e = err.value
    assert isinstance(e, HrspecError)
    assert (e.message, e.line, e.column) == (message, line, column)
    assert e.source == "in.ltlf"
    assert str(e).startswith(f"in.ltlf:{line}:{column}: {message}")
    _no_internal_names(text, e)


def test_golden_table_is_big_enough():
    assert sum(1 for g in GOLDEN if g[2] is not None) >= 15


HINTS = [
    ("X a", ["X[!]", "WX", "--next strong", "--next weak"]),
    ("a AND b", ["&"]),
    ("a XOR b", ["xor", "^"]),
    ("'a'", ["--syntax lydia"]),
    ("X[2] a", ["X[!]"]),
    ("a <> b", ["<->"]),
    ("a P b", ['"P"']),
    ("F last", ['"last"']),
    ("a b", ["operator"]),
    ("X[! a", ["X[!]"]),
]


@pytest.mark.parametrize("text, words", HINTS, ids=[h[0] for h in HINTS])
def test_hints(text, words):
    logic = "ltl" if "last" in text else "ltlf"
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula(text, logic=logic)
    for w in words:
        assert w in err.value.hint


def test_excerpt_has_caret_under_column():
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula("G (a\n  & & b)")
    assert err.value.excerpt == "    & & b)\n      ^"


def test_positions_shift_with_embedding():
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula("a & & b", source="spec.hrs", line=7, column=10)
    e = err.value
    assert (e.source, e.line, e.column) == ("spec.hrs", 7, 14)
    shown, caret = e.excerpt.splitlines()
    assert shown.strip() == "a & & b"
    assert caret.index("^") == shown.index("& b")       # the caret stays under the culprit
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula("a &\n& b", line=7, column=10)
    assert (err.value.line, err.value.column) == (8, 1)   # later lines are not shifted


_INTERNAL = re.compile(r"\$END|\bRPAR\b|\bLPAR\b|\bQNAME\b|\bNAME\b|\bSNEXT\b|\bXNEXT\b|"
                       r"\bWNEXT\b|\bCOMMA\b|\bSRELEASE\b|\bWUNTIL\b|\bEVENTUALLY\b|__ANON|"
                       r"\bIMPLIES\b|\bUNTIL\b|\bRELEASE\b|\bSQNAME\b|\bXOR\b|\bALWAYS\b|"
                       r"Token\(|\bTree\(")


def _no_internal_names(text: str, e: SpecSyntaxError) -> None:
    words = f"{e.message}\n{e.hint}"
    m = _INTERNAL.search(words)
    assert m is None or m.group(0) in text, f"internal name {m.group(0)!r} in {words!r}"


PIECES = ["a", "b", "at(x)", '"q q"', "true", "last", "lastx", "(", ")", "!", "&", "|", "->",
          "<->", "U", "R", "W", "M", "X", "X[!]", "WX", "N", "F", "G", " ", "\n", "\r\n", ",",
          "$", "P", "1", '"', "[", "-", "=>", "~", "&&", "xor", "^", "[]", "<>", "Hall", "0",
          "TRUE", "'", "'q'", "tt", "end", "Ua", "V"]


@pytest.mark.slow
@given(st.lists(st.sampled_from(PIECES), max_size=12).map("".join),
       st.sampled_from(["ltlf", "ltl"]), st.sampled_from([None, "strong", "weak"]),
       st.sampled_from(["spot", "lydia"]))
@settings(max_examples=600, deadline=None)
def test_fuzz_never_crashes(text, logic, next_mode, syntax):
    try:
        parse_formula(text, logic=logic, next_mode=next_mode, syntax=syntax)
    except SpecSyntaxError as e:
        n_lines = max(1, len(text.splitlines()))
        assert 1 <= e.line <= n_lines
        assert e.column >= 1
        assert e.message and "\n" not in e.message
        _no_internal_names(text, e)
