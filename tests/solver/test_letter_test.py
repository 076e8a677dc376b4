"""The environment's accepting-letter test of ``environment_always_wins``
(``assume_admissible._letter_test``): a conjunction of literals read off its atoms, any other
guard evaluated; both against ``bdd.evaluate`` on random guards, alphabets and letters."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

from hrspec.automata.bdd import evaluate, manager, var
from hrspec.solver.assume_admissible import _letter_test

ATOMS = ("a", "b", "c", "d")


@st.composite
def guards(draw):
    """A cube (possibly empty: true; possibly contradictory: false) or a random
    combination of literals."""
    bdd = manager()
    lits = draw(st.lists(st.tuples(st.sampled_from(ATOMS), st.booleans()), max_size=4))
    g = bdd.true
    for a, positive in lits:
        g &= var(a) if positive else ~var(a)
    if draw(st.booleans()):
        other = draw(st.lists(st.tuples(st.sampled_from(ATOMS), st.booleans()), min_size=1,
                              max_size=3))
        h = bdd.true
        for a, positive in other:
            h &= var(a) if positive else ~var(a)
        g = g | h if draw(st.booleans()) else (g & ~h) | (~g & h)
    return g


@settings(max_examples=200, deadline=None)
@given(g=guards(), atoms=st.lists(st.sampled_from(ATOMS), unique=True).map(tuple),
       letter=st.frozensets(st.sampled_from(ATOMS + ("z",))))
def test_the_letter_test_is_evaluate(g, atoms, letter):
    assert _letter_test(g, atoms)(letter) == evaluate(g, letter, atoms)
