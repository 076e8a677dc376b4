"""Formula parser and printer: precedence, aliases, next operators, atoms, round trip, big inputs."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from hrspec.errors import SpecSyntaxError
from hrspec.grammar.formula import parse_formula
from hrspec.logic import ast as A
from hrspec.logic.printer import to_str
from tests.strategies import formulas

a, b, c, d = (A.atom(n) for n in "abcd")
NOT, AND, OR, IMP, IFF = A.not_, A.and_, A.or_, A.implies, A.iff
X, WX, F, G = A.next_, A.wnext, A.eventually, A.always
U, R, W, M = A.until, A.release, A.wuntil, A.srelease

# ------------------------------------------------------------------ precedence / associativity

PRECEDENCE = [
    ("a & b U c", AND(a, U(b, c))),
    ("a U b & c", AND(U(a, b), c)),
    ("a U b U c", U(a, U(b, c))),
    ("(a U b) U c", U(U(a, b), c)),
    ("a R b W c", R(a, W(b, c))),
    ("a W b R c", W(a, R(b, c))),
    ("a M b M c", M(a, M(b, c))),
    ("a M b U c", M(a, U(b, c))),  # Spot: U R W M share one level, nest right
    ("(a M b) U c", U(M(a, b), c)),
    ("a U b R c", U(a, R(b, c))),
    ("a R b U c W d", R(a, U(b, W(c, d)))),
    ("a -> b -> c", IMP(a, IMP(b, c))),
    ("(a -> b) -> c", IMP(IMP(a, b), c)),
    ("a <-> b <-> c", IFF(a, IFF(b, c))),  # Spot: -> and <-> share one level, nest right
    ("(a <-> b) <-> c", IFF(IFF(a, b), c)),
    ("a <-> b -> c", IFF(a, IMP(b, c))),
    ("a -> b <-> c", IMP(a, IFF(b, c))),
    ("(a -> b) <-> c", IFF(IMP(a, b), c)),
    ("a | b & c", OR(a, AND(b, c))),
    ("a & b | c", OR(AND(a, b), c)),
    ("a -> b | c", IMP(a, OR(b, c))),
    ("a | b -> c", IMP(OR(a, b), c)),
    ("a & b & c", AND(a, b, c)),
    ("(a & b) & c", AND(a, b, c)),
    ("a & (b & c)", AND(a, b, c)),
    ("a | (b | c) | d", OR(a, b, c, d)),
    ("!a U b", U(NOT(a), b)),
    ("! a & b", AND(NOT(a), b)),
    ("!(a & b)", NOT(AND(a, b))),
    ("F a U b", U(F(a), b)),
    ("G F a", G(F(a))),
    ("F G !a", F(G(NOT(a)))),
    ("X[!] a & b", AND(X(a), b)),
    ("WX a U b", U(WX(a), b)),
    ("G (a -> F b)", G(IMP(a, F(b)))),
    ("!!a", NOT(NOT(a))),
    ("((a))", a),
    ("a U (b R c) & d", AND(U(a, R(b, c)), d)),
]


@pytest.mark.parametrize("text, expected", PRECEDENCE, ids=[t for t, _ in PRECEDENCE])
def test_precedence(text, expected):
    assert parse_formula(text) is expected
    assert parse_formula(text, logic="ltl") is expected


ALIASES = [
    ("a <=> b", IFF(a, b)),
    ("a => b", IMP(a, b)),
    ("a || b", OR(a, b)),
    ("a && b", AND(a, b)),
    ("~a", NOT(a)),
    ("a V b", R(a, b)),
    ("N a", WX(a)),
    ("tt", A.TRUE),
    ("ff", A.FALSE),
    ("true & tt", A.TRUE & A.TRUE),
    ("a && b || c => d <=> a", IMP(OR(AND(a, b), c), IFF(d, a))),
    ("a || b | c", OR(a, b, c)),
    ("~~a", NOT(NOT(a))),
]


@pytest.mark.parametrize("text, expected", ALIASES, ids=[t for t, _ in ALIASES])
def test_aliases(text, expected):
    assert parse_formula(text) is expected


# ------------------------------------------------------------------ next operators

def test_strong_and_weak_next():
    assert parse_formula("X[!] a") is X(a)
    assert parse_formula("X[!]a") is X(a)
    assert parse_formula("WX a") is WX(a)
    assert parse_formula("N a") is WX(a)
    assert parse_formula("X[!] WX a") is X(WX(a))


def test_bare_x_is_an_error_in_ltlf():
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula("G (a -> X b)")
    e = err.value
    assert (e.line, e.column) == (1, 9)
    assert "X[!]" in e.hint and "WX" in e.hint and "--next strong" in e.hint


def test_next_mode():
    assert parse_formula("X a", next_mode="strong") is X(a)
    assert parse_formula("X a", next_mode="weak") is WX(a)
    assert parse_formula("X X a & X[!] b", next_mode="weak") is AND(WX(WX(a)), X(b))
    assert parse_formula("X a & WX b", next_mode="strong") is AND(X(a), WX(b))
    assert parse_formula("X a", logic="ltl") is X(a)
    assert parse_formula("X[!] a", logic="ltl") is X(a)
    with pytest.raises(ValueError):
        parse_formula("X a", next_mode="both")  # type: ignore[arg-type]
    with pytest.raises(ValueError):
        parse_formula("a", logic="ctl")  # type: ignore[arg-type]


def test_last_only_in_ltlf():
    assert parse_formula("F last") is F(A.LAST)
    with pytest.raises(SpecSyntaxError):
        parse_formula("F last", logic="ltl")
    assert parse_formula('F "last"', logic="ltl") is F(A.atom("last"))


# ------------------------------------------------------------------ atoms

ATOMS = [
    ("lastx", "lastx"),
    ("trueish", "trueish"),
    ("falsehood", "falsehood"),
    ("tt1", "tt1"),
    ("ff_", "ff_"),
    ("last.x", "last.x"),
    ("_", "_"),
    ("a1.b_2", "a1.b_2"),
    ("x.y.z", "x.y.z"),
    ('"Room 1"', "Room 1"),
    ('"true"', "true"),
    ('"X"', "X"),
    ('"a"', "a"),
    ('"a & b"', "a & b"),
    ("at(f1.hall)", "at(f1.hall)"),
    ("at( f1.hall )", "at(f1.hall)"),
    ("at(robot, f1.hall)", "at(robot,f1.hall)"),
    ('at("Room 1")', "at(Room 1)"),
    ('"at(f1.hall)"', "at(f1.hall)"),
]


@pytest.mark.parametrize("text, name", ATOMS, ids=[t for t, _ in ATOMS])
def test_atoms(text, name):
    f = parse_formula(text)
    assert f.op is A.Op.ATOM and f.name == name
    assert parse_formula(to_str(f)) is f


def test_keywords_are_not_atoms():
    assert parse_formula("true") is A.TRUE
    assert parse_formula("false") is A.FALSE
    assert parse_formula("last") is A.LAST
    assert to_str(A.atom("true")) == '"true"'
    assert to_str(A.atom("last")) == '"last"'
    assert to_str(A.atom("tt")) == '"tt"'


def test_predicates_in_formulas():
    f = parse_formula("G (holding(bottle) -> F at(f1.hall))")
    assert f is G(IMP(A.atom("holding(bottle)"), F(A.atom("at(f1.hall)"))))


def test_atom_positions():
    pos: dict[str, tuple[int, int]] = {}
    parse_formula("a & F b\n  & a & at(x)", positions=pos)
    assert pos == {"a": (1, 1), "b": (1, 7), "at(x)": (2, 9)}
    pos2: dict[str, tuple[int, int]] = {}
    parse_formula("a & b", positions=pos2, line=3, column=5)
    assert pos2 == {"a": (3, 5), "b": (3, 9)}


def test_crlf_input():
    assert parse_formula("a &\r\nb") is AND(a, b)
    assert parse_formula("G (a\r\n  -> F b)\r\n") is G(IMP(a, F(b)))
    with pytest.raises(SpecSyntaxError) as err:
        parse_formula("a &\r\n& b")
    assert (err.value.line, err.value.column) == (2, 1)
    assert "\r" not in err.value.excerpt


def test_whitespace_everywhere():
    assert parse_formula("\t a\n&\n\n  b  \n") is AND(a, b)


# ------------------------------------------------------------------ printer

PRINTED = [
    (AND(a, U(b, c)), "a & b U c"),
    (U(AND(a, b), c), "(a & b) U c"),
    (U(U(a, b), c), "(a U b) U c"),
    (U(a, U(b, c)), "a U b U c"),
    (R(a, W(b, c)), "a R b W c"),
    (W(R(a, b), c), "(a R b) W c"),
    (IMP(IMP(a, b), c), "(a -> b) -> c"),
    (IFF(a, IFF(b, c)), "a <-> b <-> c"),
    (IFF(IFF(a, b), c), "(a <-> b) <-> c"),
    (IMP(a, IFF(b, c)), "a -> b <-> c"),
    (IFF(IMP(a, b), c), "(a -> b) <-> c"),
    (U(R(a, b), c), "(a R b) U c"),
    (R(a, U(b, c)), "a R b U c"),
    (NOT(AND(a, b)), "!(a & b)"),
    (X(WX(a)), "X[!] WX a"),
    (OR(a, AND(b, c)), "a | b & c"),
    (AND(a, OR(b, c)), "a & (b | c)"),
    (F(A.LAST), "F last"),
    (A.atom("at(f1.hall)"), '"at(f1.hall)"'),
]


@pytest.mark.parametrize("f, text", PRINTED, ids=[t for _, t in PRINTED])
def test_printer(f, text):
    assert to_str(f) == text


def test_printer_ltl_next():
    assert to_str(X(a), "ltl") == "X a"
    assert to_str(X(a)) == "X[!] a"
    assert to_str(WX(a), "ltl") == "WX a"


NAMES = ("a", "b", "x.y", "_p", "lastx", "trueish", "true", "last", "Room 1", "at(f1.hall)", "F")


@pytest.mark.slow
@given(formulas(atoms=NAMES, max_depth=5, logic="ltlf"))
@settings(max_examples=300, deadline=None)
def test_round_trip_ltlf(f):
    assert parse_formula(to_str(f)) is f


@pytest.mark.slow
@given(formulas(atoms=NAMES, max_depth=5, logic="ltl"))
@settings(max_examples=300, deadline=None)
def test_round_trip_ltl(f):
    assert parse_formula(to_str(f, "ltl"), logic="ltl") is f


# ------------------------------------------------------------------ big inputs (no recursion)

# Inputs at the documented limits (hrspec.limits): depth 256, 512 atoms; parentheses alone
# add no depth, so 10^4 of them still parse.
N = 10_000
DEPTH = 256
ATOMS = 512


def _round_trip(text: str, expected: A.Formula) -> None:
    f = parse_formula(text)
    assert f is expected
    assert parse_formula(to_str(f)) is f


def test_deep_parentheses():
    _round_trip("(" * N + "a" + ")" * N, a)
    expected = a
    for _ in range(DEPTH - 1):
        expected = NOT(expected)
    _round_trip("!(" * (DEPTH - 1) + "a" + ")" * (DEPTH - 1), expected)


def test_deep_negation():
    expected = a
    for _ in range(DEPTH - 1):
        expected = NOT(expected)
    _round_trip("!" * (DEPTH - 1) + "a", expected)


def test_deep_until_right_and_left():
    right = a
    for _ in range(DEPTH - 1):
        right = U(a, right)
    _round_trip(" U ".join(["a"] * DEPTH), right)
    left = a
    for _ in range(DEPTH - 1):
        left = U(left, b)
    _round_trip("(" * (DEPTH - 1) + "a" + " U b)" * (DEPTH - 1), left)


def test_deep_unary_and_implication():
    f = a
    for _ in range(DEPTH // 2 - 1):
        f = F(X(f))
    _round_trip("F X[!] " * (DEPTH // 2 - 1) + "a", f)
    imp = a
    for _ in range(DEPTH - 1):
        imp = IMP(b, imp)
    _round_trip(" -> ".join(["b"] * (DEPTH - 1) + ["a"]), imp)


@pytest.mark.slow
def test_flat_conjunction_and_disjunction():
    atoms = [A.atom(f"p{i}") for i in range(ATOMS)]
    _round_trip(" & ".join(a_.name for a_ in atoms), AND(*atoms))
    _round_trip(" || ".join(a_.name for a_ in atoms), OR(*atoms))
    same = [a] * N  # one atom repeated: long, but within every limit
    _round_trip(" & ".join(["a"] * N), AND(*same))


# ------------------------------------------------------------------ docs/syntax.md stays true

def test_syntax_doc_examples():
    from pathlib import Path

    import re

    doc = (Path(__file__).resolve().parents[2] / "docs" / "syntax.md").read_text(encoding="utf-8")
    first_block = doc.split("```", 2)[1]
    for line in first_block.strip().splitlines():
        parse_formula(line.split("#")[0])
    row = re.compile(r"^\| `([^`]+)`(?:, `([^`]+)`)? \| `([^`]+)`(?:, `([^`]+)`)? \|$", re.M)
    rows = row.findall(doc)
    assert len(rows) >= 6
    for t1, t2, r1, r2 in rows:
        assert parse_formula(t1) is parse_formula(r1), t1
        if t2:
            assert parse_formula(t2) is parse_formula(r2), t2
