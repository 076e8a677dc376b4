"""``bdd.cube_literals`` against truth tables, and automaton steps against the guards.

A guard is a cube iff exactly one assignment of its support satisfies it; its literals are
that assignment. Both the CUDD node walk and the ``let``-based fallback are checked.
"""

from __future__ import annotations

import itertools

from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.automata import bdd as B
from hrspec.automata.dfa import DFA

ATOMS = ("cq_a", "cq_b", "cq_c", "cq_d")


def _guard(table: tuple[bool, ...]):
    """The function of ATOMS whose truth table (assignments in itertools.product order) is
    ``table``."""
    m = B.manager()
    g = m.false
    for bits, on in zip(itertools.product((False, True), repeat=len(ATOMS)), table):
        if on:
            g |= B.letter_to_guard({a for a, b in zip(ATOMS, bits) if b}, ATOMS)
    return g


def _expected(table: tuple[bool, ...]):
    """The cube of a truth table, by enumeration: the atoms every satisfying assignment sets
    alike, if the satisfying set is exactly the assignments agreeing on them."""
    sat = [bits for bits, on in zip(itertools.product((False, True), repeat=len(ATOMS)), table)
           if on]
    if not sat:
        return None
    fixed = {i: sat[0][i] for i in range(len(ATOMS)) if all(s[i] == sat[0][i] for s in sat)}
    if len(sat) != 2 ** (len(ATOMS) - len(fixed)):
        return None
    return (frozenset(ATOMS[i] for i, v in fixed.items() if v),
            frozenset(ATOMS[i] for i, v in fixed.items() if not v))


tables = st.tuples(*[st.booleans()] * 16)


def _cube_tables():
    """Truth tables of random cubes (each atom positive, negative or absent)."""
    return st.tuples(*[st.sampled_from((None, True, False))] * len(ATOMS)).map(
        lambda lits: tuple(all(lit is None or lit == b for lit, b in zip(lits, bits))
                           for bits in itertools.product((False, True), repeat=len(ATOMS))))


@settings(max_examples=300, deadline=None)
@given(st.one_of(tables, _cube_tables()))
def test_cube_literals_match_the_truth_table(table):
    g = _guard(table)
    want = _expected(table)
    assert B.cube_literals(g) == want
    assert B._cube_literals_by_let(g) == want
    assert B.cube_literals(~g) == _expected(tuple(not t for t in table))


def test_constants_and_literals():
    m = B.manager()
    B.declare(ATOMS)
    assert B.cube_literals(m.true) == (frozenset(), frozenset())
    assert B.cube_literals(m.false) is None
    a, b = B.var("cq_a"), B.var("cq_b")
    assert B.cube_literals(~a & b) == (frozenset({"cq_b"}), frozenset({"cq_a"}))
    assert B.cube_literals(a | b) is None
    assert B.cube_literals(~(a & b)) is None  # a complemented cube is not a cube


@settings(max_examples=100, deadline=None)
@given(st.lists(st.one_of(tables, _cube_tables()), min_size=1, max_size=3),
       st.lists(st.frozensets(st.sampled_from(ATOMS)), min_size=1, max_size=8))
def test_dfa_steps_follow_the_guards(rows, letters):
    """A one-state-per-row DFA whose state q splits on row q's function: ``step`` (cube rows
    by set tests, other rows by ``let``) goes where the guard evaluated on the letter says."""
    m = B.manager()
    edges = []
    n = len(rows)
    for q, table in enumerate(rows):
        g = _guard(table)
        t1, t2 = (q + 1) % n, q
        if g == m.false or g == m.true:
            edges.append(((q, m.true),))
        elif t1 == t2:
            edges.append(((q, m.true),))
        else:
            edges.append(tuple(sorted(((t1, g), (t2, ~g)))))
    dfa = DFA(ATOMS, 0, frozenset(), tuple(edges))
    for q in range(n):
        for letter in letters:
            want = next(t for t, g in edges[q] if B.evaluate(g, letter, ATOMS))
            assert dfa.step(q, letter) == want
