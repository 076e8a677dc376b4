"""The two formula syntaxes: Spot's (the default) and Lydia's.

Every row of the difference tables in docs/syntax.md has a test here (the doc rows are
checked to be exactly these), the expected readings are written by hand from Spot's lexer and
grammar and from Lydia's (release v0.1.3) parser and LTLf-to-LDLf translation, and two
hypothesis tests print random formulas the way each tool's precedence table allows and parse
them back.
"""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.errors import SpecSyntaxError
from hrspec.grammar.formula import parse_formula
from hrspec.logic import ast as A
from hrspec.logic.printer import to_str
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

a, b, c, d = (A.atom(n) for n in "abcd")
NOT, AND, OR, IMP, IFF = A.not_, A.and_, A.or_, A.implies, A.iff
X, WX, F, G = A.next_, A.wnext, A.eventually, A.always
U, R, W, M = A.until, A.release, A.wuntil, A.srelease
at = A.atom
DOC = (Path(__file__).resolve().parents[2] / "docs" / "syntax.md").read_text(encoding="utf-8")
ERROR = "error"


def read(text: str, syntax: str = "spot", **kw) -> A.Formula | str:
    try:
        return parse_formula(text, syntax=syntax, **kw)
    except SpecSyntaxError:
        return ERROR


# ------------------------------------------------------------------ Spot's spellings

SPOT_SPELLINGS = [
    ("1", A.TRUE), ("0", A.FALSE), ("TRUE", A.TRUE), ("True", A.TRUE), ("tRuE", A.TRUE),
    ("FALSE", A.FALSE), ("False", A.FALSE), ("a xor b", NOT(IFF(a, b))),
    ("a ^ b", NOT(IFF(a, b))), ("a xor b xor c", NOT(IFF(NOT(IFF(a, b)), c))),
    ("a | b xor c & d", OR(a, NOT(IFF(b, AND(c, d))))), ("[] a", G(a)), ("<> a", F(a)),
    ("[]<>a", G(F(a))), ("<>[]!a", F(G(NOT(a)))), ("X[]a", A.next_(G(a))),
    ("Hall", at("Hall")), ("F Door2", F(at("Door2"))), ("GFa", G(F(a))), ("Fa", F(a)),
    ("FGXa", F(G(A.next_(a)))), ("F1", at("F1")), ("X0a", at("X0a")), ("Ua", at("Ua")),
    ("Wait U Room", U(at("Wait"), at("Room"))), ("a Ub", U(a, b)), ("a Wb", W(a, b)),
    ("(a)Mb", M(a, b)), ("a Vb", R(a, b)), ("N", at("N")), ("N & a", AND(at("N"), a)),
    ("WX | a", OR(at("WX"), a)), ("Na", at("Na")), ("N Ub", U(at("N"), b)),
    ("WXa", at("WXa")), ("N a", WX(a)),
    ("X [!] a", X(a)), ("TRUEx", at("TRUEx")), ('"a\\"b"', at('a"b')),
    ('"a\\\\b"', at("a\\b")), ('"a\\b"', at("ab")),
    ("a -> b <-> c", IMP(a, IFF(b, c))), ("a <-> b -> c", IFF(a, IMP(b, c))),
    ("a U b R c", U(a, R(b, c))), ("a R b U c", R(a, U(b, c))),
]


@pytest.mark.parametrize("text, expected", SPOT_SPELLINGS, ids=[t for t, _ in SPOT_SPELLINGS])
def test_spot_spellings(text, expected):
    assert parse_formula(text, logic="ltl") is expected
    assert parse_formula(text, logic="ltl", syntax="spot") is expected


# ------------------------------------------------------------------ docs/syntax.md difference rows

# (text, options, hrspec's reading, the other tool's reading written in hrspec's syntax); a
# reading is "error" when the tool rejects the text.  The options are parse_formula keywords.
SPOT_ROWS = [
    ("tt", {}, A.TRUE, at("tt")),
    ("ff", {}, A.FALSE, at("ff")),
    ("last", {}, A.LAST, at("last")),
    ("X a", {}, ERROR, WX(a)),
    ("F xor", {}, F(at("xor")), ERROR),
    ("N a", {}, WX(a), ERROR),
    ("at(x)", {}, at("at(x)"), ERROR),
    (".a", {}, ERROR, at(".a")),
]

LYDIA_ROWS = [  # hrspec with syntax="lydia" against Lydia v0.1.3
    ("'a' & a", {"syntax": "lydia"}, AND(a, a), AND(at("'a'"), a)),
    ('"a" & a', {"syntax": "lydia"}, AND(a, a), AND(at('"a"'), a)),
    ("f1.hall", {"syntax": "lydia"}, at("f1.hall"), ERROR),
    ("a W b", {"syntax": "lydia"}, W(a, b), ERROR),
    ("a M b", {"syntax": "lydia"}, M(a, b), ERROR),
    ("WX a", {"syntax": "lydia"}, WX(a), ERROR),
    ("at(x)", {"syntax": "lydia"}, at("at(x)"), ERROR),
]

# (text, reading with syntax="spot", reading with syntax="lydia")
BETWEEN = [
    ("a & b U c", AND(a, U(b, c)), U(AND(a, b), c)),
    ("a | b R c", OR(a, R(b, c)), R(OR(a, b), c)),
    ("a R b U c", R(a, U(b, c)), U(R(a, b), c)),
    ("a U b U c", U(a, U(b, c)), U(U(a, b), c)),
    ("a -> b U c", IMP(a, U(b, c)), IMP(a, U(b, c))),
    ("a <-> b <-> c", IFF(a, IFF(b, c)), IFF(IFF(a, b), c)),
    ("a -> b <-> c", IMP(a, IFF(b, c)), IFF(IMP(a, b), c)),
    ("X a", ERROR, WX(a)),
    ("tt", A.TRUE, F(A.TRUE)),
    ("true", A.TRUE, F(A.TRUE)),
    ("ff", A.FALSE, A.FALSE),
    ("last", A.LAST, AND(A.LAST, F(A.TRUE))),
    ("end", at("end"), G(A.FALSE)),
    ("'a b'", ERROR, at("a b")),
    ("TRUE", A.TRUE, ERROR),
    ("Hall", at("Hall"), ERROR),
    ("a xor b", NOT(IFF(a, b)), ERROR),
    ("[] a", G(a), ERROR),
    ("1", A.TRUE, ERROR),
]


@pytest.mark.parametrize("text, options, hrspec_reads, other_reads", SPOT_ROWS + LYDIA_ROWS,
                         ids=[f"{r[1].get('syntax', 'spot')}: {r[0]}" for r in
                              SPOT_ROWS + LYDIA_ROWS])
def test_difference_rows(text, options, hrspec_reads, other_reads):
    assert read(text, **options) == hrspec_reads
    assert hrspec_reads != other_reads


def test_spot_reading_of_bare_x_is_next_mode_weak():
    assert read("X a", next_mode="weak") == WX(a)


@pytest.mark.parametrize("text, spot, lydia", BETWEEN, ids=[r[0] for r in BETWEEN])
def test_spot_and_lydia_syntaxes(text, spot, lydia):
    assert read(text) == spot
    assert read(text, "lydia") == lydia


SPOT_ONLY = ["a + b", "a * b", "a /\\ b", "a \\/ b", "a --> b", "a <--> b", "() a", "a=0",
             "X[2] a", "F[1..2] a", "G[1..2] a", "{a;b}", "/* c */ a", "\u25a1 a", '"a\nb"']


@pytest.mark.parametrize("text", SPOT_ONLY)
def test_spot_syntax_hrspec_does_not_read(text):
    assert read(text, logic="ltl") == ERROR


def _doc_section(title: str) -> str:
    start = DOC.index(title)
    end = DOC.find("\n## ", start + 1)
    return DOC[start:] if end < 0 else DOC[start:end]


def _first_cells(section: str) -> list[str]:
    cells = re.findall(r"^\| `((?:[^`]|``)+)` \|", section, re.M)
    return [c.replace("\\|", "|") for c in cells]


def test_doc_tables_are_the_tested_rows():
    diff = _doc_section("## Differences from Lydia, LTLf2DFA and Spot")
    spot = diff[diff.index("**Spot**"):]
    lydia = diff[diff.index("**Lydia**"):diff.index("**LTLf2DFA**")]
    assert _first_cells(spot) == [r[0] for r in SPOT_ROWS]
    assert _first_cells(lydia) == [r[0] for r in LYDIA_ROWS]
    between = _doc_section("## Lydia's syntax")
    assert _first_cells(between) == [r[0] for r in BETWEEN]
    for text in SPOT_ONLY[:-1]:
        assert f"`{text}`" in spot.replace("\\|", "|"), text


# ------------------------------------------------------------------ Lydia's meaning, as an oracle

def lydia_holds(tree, trace, i: int = 0) -> bool:
    """Lydia v0.1.3's LTLf semantics, read off its translation to LDLf: positions 0..n, where
    ``end`` ([true]ff) holds only at n, a propositional step <p> needs i < n, and the temporal
    operators guard their target with !end (X[!], F, U) or end (X, G, R)."""
    n = len(trace)
    op, *kids = tree
    if op == "atom":
        return i < n and kids[0] in trace[i]
    if op in ("tt", "true"):
        return i < n
    if op in ("ff", "false"):
        return False
    if op == "end":
        return i >= n
    if op == "last":
        return i + 1 == n
    if op == "!":
        return not lydia_holds(kids[0], trace, i)
    sub = [lambda j, k=k: lydia_holds(k, trace, j) for k in kids]
    if op == "&":
        return sub[0](i) and sub[1](i)
    if op == "|":
        return sub[0](i) or sub[1](i)
    if op == "->":
        return not sub[0](i) or sub[1](i)
    if op == "<->":
        return sub[0](i) == sub[1](i)
    if op == "X[!]":
        return i < n and i + 1 < n and sub[0](i + 1)
    if op == "X":
        return i >= n or i + 1 == n or sub[0](i + 1)
    if op == "F":
        return any(sub[0](j) for j in range(i, n))
    if op == "G":
        return all(sub[0](j) for j in range(i, n))
    if op == "U":
        return any(sub[1](j) and all(sub[0](k) for k in range(i, j)) for j in range(i, n))
    if op == "R":
        return all(sub[1](j) or any(sub[0](k) for k in range(i, j)) for j in range(i, n))
    raise AssertionError(op)


# Lydia's precedence (parser.yy): <-> left, -> right, U left, R left, | left, & left, unary.
LYDIA_LEVEL = {"<->": (1, "left"), "->": (2, "right"), "U": (3, "left"), "R": (4, "left"),
               "|": (5, "left"), "&": (6, "left")}
LEAVES = ["tt", "ff", "true", "false", "end", "last"]
UNARY = ["!", "X[!]", "X", "F", "G"]


def lydia_trees(depth: int = 3):
    leaf = st.one_of(st.sampled_from(["a", "b"]).map(lambda n: ("atom", n)),
                     st.sampled_from(LEAVES).map(lambda k: (k,)))
    return st.recursive(leaf, lambda sub: st.one_of(
        st.tuples(st.sampled_from(UNARY), sub),
        st.tuples(st.sampled_from(sorted(LYDIA_LEVEL)), sub, sub)), max_leaves=6)


def lydia_text(tree, quote: str) -> tuple[str, int]:
    """The tree as Lydia text with only the parentheses Lydia's precedence needs."""
    op, *kids = tree
    if op == "atom":
        return (f"{quote}{kids[0]}{quote}" if quote else kids[0]), 9
    if len(kids) == 0:
        return op, 9
    if len(kids) == 1:
        inner, level = lydia_text(kids[0], quote)
        return f"{op} {inner if level >= 7 else f'({inner})'}", 7
    level, assoc = LYDIA_LEVEL[op]
    (lt, ll), (rt, rl) = (lydia_text(k, quote) for k in kids)
    need_l, need_r = (level, level + 1) if assoc == "left" else (level + 1, level)
    lt = lt if ll >= need_l else f"({lt})"
    rt = rt if rl >= need_r else f"({rt})"
    return f"{lt} {op} {rt}", level


TRACES = [tuple(t) for n in range(4)
          for t in itertools.product([frozenset(), frozenset("a"), frozenset("b")], repeat=n)]


@given(lydia_trees(), st.sampled_from(["", "'", '"']))
@settings(max_examples=150, deadline=None)
def test_lydia_syntax_means_what_lydia_means(tree, quote):
    text, _ = lydia_text(tree, quote)
    f = parse_formula(text, syntax="lydia")
    for trace in TRACES:
        assert ltlf_holds(f, trace) == lydia_holds(tree, trace), (text, trace)


# ------------------------------------------------------------------ Spot's precedence, random

# Spot's parsetl.yy: -> <-> right (one level), | left, xor left, & left, U R W M right (one
# level), unary.  Each operator is spelt several ways.
SPOT_LEVEL = {"<->": 1, "->": 1, "|": 2, "xor": 3, "&": 4, "U": 5, "R": 5, "W": 5, "M": 5}
SPOT_RIGHT = {"<->", "->", "U", "R", "W", "M"}
SPELL = {"<->": ["<->", "<=>"], "->": ["->", "=>"], "|": ["|", "||"], "xor": ["xor", "^"],
         "&": ["&", "&&"], "U": ["U"], "R": ["R", "V"], "W": ["W"], "M": ["M"],
         "!": ["!", "~"], "F": ["F", "<>"], "G": ["G", "[]"], "X": ["X"]}
BUILD = {"<->": IFF, "->": IMP, "|": OR, "xor": lambda x, y: NOT(IFF(x, y)), "&": AND, "U": U,
         "R": R, "W": W, "M": M, "!": NOT, "F": F, "G": G, "X": X}
SPOT_ATOMS = ["a", "Hall", "Ua", "Wait", "p.1", "F1", "N"]


def spot_trees():
    leaf = st.one_of(st.sampled_from(SPOT_ATOMS).map(lambda n: ("atom", n)),
                     st.sampled_from(["1", "0", "true", "FALSE", "True"]).map(lambda k: (k,)))
    return st.recursive(leaf, lambda sub: st.one_of(
        st.tuples(st.sampled_from(["!", "F", "G", "X"]), sub),
        st.tuples(st.sampled_from(sorted(SPOT_LEVEL)), sub, sub)), max_leaves=7)


def spot_ast(tree) -> A.Formula:
    op, *kids = tree
    if op == "atom":
        return at(kids[0])
    if not kids:
        return A.TRUE if op.lower() in ("1", "true") else A.FALSE
    return BUILD[op](*(spot_ast(k) for k in kids))


def spot_text(tree, pick) -> tuple[str, int]:
    op, *kids = tree
    if op == "atom" or not kids:
        return (kids[0] if kids else op), 9
    word = pick(SPELL[op])
    if len(kids) == 1:
        inner, level = spot_text(kids[0], pick)
        return f"{word} {inner if level >= 6 else f'({inner})'}", 6
    level = SPOT_LEVEL[op]
    (lt, ll), (rt, rl) = (spot_text(k, pick) for k in kids)
    need_l, need_r = (level + 1, level) if op in SPOT_RIGHT else (level, level + 1)
    lt = lt if ll >= need_l else f"({lt})"
    rt = rt if rl >= need_r else f"({rt})"
    return f"{lt} {word} {rt}", level


@given(spot_trees(), st.randoms(use_true_random=False))
@settings(max_examples=300, deadline=None)
def test_spot_precedence_and_spellings(tree, rnd):
    text, _ = spot_text(tree, rnd.choice)
    assert parse_formula(text, logic="ltl") is spot_ast(tree), text


# ------------------------------------------------------------------ printer round trip

NAMES = ("a", "Hall", "N", "WX", "xor", "tt", "end", "U", "F", "F1", "Ua", 'q"uote',
         "back\\slash", "Room 1", "at(x)", "X[!]")


@pytest.mark.slow
@given(formulas(atoms=NAMES, max_depth=4, logic="ltlf"))
@settings(max_examples=300, deadline=None)
def test_printer_round_trip_with_odd_names(f):
    assert parse_formula(to_str(f)) is f


@given(formulas(atoms=NAMES, max_depth=4, logic="ltl"))
@settings(max_examples=200, deadline=None)
def test_printer_round_trip_with_odd_names_ltl(f):
    assert parse_formula(to_str(f, "ltl"), logic="ltl") is f


def test_syntax_argument_is_checked():
    with pytest.raises(ValueError):
        parse_formula("a", syntax="ltl2ba")  # type: ignore[arg-type]


def test_lydia_end_and_last_are_ltlf_only():
    for text in ("end", "F last"):
        with pytest.raises(SpecSyntaxError):
            parse_formula(text, syntax="lydia", logic="ltl")
    assert parse_formula("tt", syntax="lydia", logic="ltl") is A.TRUE
    assert parse_formula("X a", syntax="lydia", logic="ltl") is X(a)
    assert parse_formula("X a", syntax="lydia", next_mode="strong") is X(a)
