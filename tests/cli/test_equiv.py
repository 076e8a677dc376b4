"""``hrspec equiv`` against brute force: every word up to a length (LTLf), every lasso up to
a size (LTL), judged by the reference trace semantics; the witness must be a shortest
difference, and the formula said to accept it must be the one that does."""

from __future__ import annotations

import itertools
import re

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.automata.words import parse_lasso, parse_word
from hrspec.cli import main
from hrspec.logic.printer import to_str
from tests.oracles.semantics import ltl_holds_lasso, ltlf_holds
from tests.strategies import c_as_b, formulas, lassos_by_size, recurrence

SETTINGS = settings(max_examples=50, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
ATOMS = ("a", "b")
LETTERS = [frozenset(c) for r in range(3) for c in itertools.combinations(ATOMS, r)]
ANSWER = re.compile(r"^not equivalent: (.*) is accepted by (-f|-g) \((.*)\) and rejected by "
                    r"(-f|-g) \((.*)\)$")


def run(capsys, *argv):
    code = main(["equiv", *argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return code, out.rstrip("\n")


def answer(out: str):
    """``(witness text, the flag that accepts it)`` of a 'not equivalent' line."""
    m = ANSWER.match(out)
    assert m is not None, out
    assert {m[2], m[4]} == {"-f", "-g"}
    return m[1], m[2]


def shortest_finite(f, g, max_len):
    for n in range(max_len + 1):
        for w in itertools.product(LETTERS, repeat=n):
            if ltlf_holds(f, w) != ltlf_holds(g, w):
                return w
    return None


def shortest_lasso(f, g, max_size):
    return next(((u, v) for u, v in lassos_by_size(max_size)
                 if ltl_holds_lasso(f, u, v) != ltl_holds_lasso(g, u, v)), None)


@SETTINGS
@given(formulas(ATOMS, max_depth=3), formulas(ATOMS, max_depth=3))
def test_ltlf_witness_is_a_shortest_difference(capsys, f, g):
    code, out = run(capsys, "-f", to_str(f, "ltlf"), "-g", to_str(g, "ltlf"))
    brute = shortest_finite(f, g, 4)
    if code == 0:
        assert out == "equivalent" and brute is None
        return
    assert code == 1
    text, accepted_by = answer(out)
    w = parse_word("" if text == "ε" else text)
    assert ltlf_holds(f, w) != ltlf_holds(g, w)
    assert accepted_by == ("-f" if ltlf_holds(f, w) else "-g")
    assert len(w) == len(brute) if brute is not None else len(w) > 4


@SETTINGS
@given(formulas(ATOMS, max_depth=2))
def test_a_formula_is_equivalent_to_its_double_negation(capsys, f):
    text = to_str(f, "ltlf")
    assert run(capsys, "-f", text, "-g", f"!!({text})") == (0, "equivalent")


@SETTINGS
@given(recurrence(1), recurrence(1))
def test_ltl_witness_is_a_shortest_lasso(capsys, f, g):
    f, g = c_as_b(f), c_as_b(g)
    code, out = run(capsys, "--ltl", "-f", to_str(f, "ltl"), "-g", to_str(g, "ltl"))
    assert code in (0, 1), out
    brute = shortest_lasso(f, g, 3)
    if code == 0:
        assert out == "equivalent" and brute is None
        return
    text, accepted_by = answer(out)
    u, v = parse_lasso(text)
    assert ltl_holds_lasso(f, u, v) != ltl_holds_lasso(g, u, v)
    assert accepted_by == ("-f" if ltl_holds_lasso(f, u, v) else "-g")
    size = len(u) + len(v)
    assert size == len(brute[0]) + len(brute[1]) if brute is not None else size > 3


@pytest.mark.parametrize("a, b, expected", [
    ("G F a", "G F a & G F b", "({a})"),
    ("G (r -> X g)", "G (r -> X X g)", "({} {g,r})"),
    ("G F a", "G (a | X F a)", None),
])
def test_ltl_examples(capsys, a, b, expected):
    code, out = run(capsys, "--ltl", "-f", a, "-g", b)
    if expected is None:
        assert (code, out) == (0, "equivalent")
    else:
        assert code == 1 and answer(out)[0] == expected


def test_ltlf_examples_and_errors(capsys):
    assert run(capsys, "-f", "G a", "-g", "a") == (
        1, "not equivalent: ε is accepted by -f (G a) and rejected by -g (a)")
    assert run(capsys, "-f", "a U b", "-g", "b | (a & X[!] (a U b))") == (0, "equivalent")
    for argv in (["-f", "F (a", "-g", "a"], ["-f", "a", "-g", "X a"],
                 ["--ltl", "-f", "F G a", "-g", "a"], ["--ltl", "-f", "last", "-g", "a"],
                 ["-f", "a", "-g", "a", "--max-states", "0"],
                 ["--ltl", "--next", "weak", "-f", "a", "-g", "a"]):
        assert main(["equiv", *argv]) == 2, argv
        err = capsys.readouterr().err
        assert err.strip() and "Traceback" not in err
