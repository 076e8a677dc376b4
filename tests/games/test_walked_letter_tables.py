"""The compiled product's letter tables of a decision-diagram DFA read off its diagram
(``product_jit._walked_table``) against the automaton's own steps, for the DFA and for it
frozen in its accepting states (``FrozenTask``), on random formulas and letters."""

from __future__ import annotations

import pytest
from hypothesis import given, settings, strategies as st

from hrspec.automata.diagram import DiagramEdges
from hrspec.games.product import FrozenTask
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.logic import ast as A
from tests.strategies import formulas, letters

product_jit = pytest.importorskip("hrspec.games.product_jit")


@settings(max_examples=80, deadline=None)
@given(f=formulas(("a", "b", "c"), max_depth=3),
       letter_list=st.lists(letters(("a", "b", "c")), min_size=0, max_size=6, unique=True),
       frozen=st.booleans())
def test_walked_tables_equal_the_steps(f, letter_list, frozen):
    dfa = ltlf_to_dfa(f)
    if not isinstance(dfa.edges, DiagramEdges):
        return
    aut = FrozenTask(dfa) if frozen else dfa
    keep = frozenset(dfa.atoms)
    restricted = tuple(dict.fromkeys(x & keep for x in letter_list))
    got = product_jit._walked_table(aut, restricted, aut.num_states)
    assert got is not None and got.shape == (aut.num_states, len(restricted))
    for s in range(aut.num_states):
        for i, x in enumerate(restricted):
            assert got[s, i] == aut.step(s, x), (s, x)


def test_other_automata_are_not_walked():
    dba = ltl_to_dba(A.always(A.eventually(A.atom("a"))))
    assert product_jit._walked_table(dba, (frozenset(),), dba.num_states) is None


@settings(max_examples=60, deadline=None)
@given(goals=st.lists(st.lists(st.tuples(st.sampled_from(("a", "b", "c")), st.booleans()),
                               min_size=1, max_size=2), min_size=1, max_size=3),
       letter_list=st.lists(letters(("a", "b", "c", "z")), min_size=0, max_size=8, unique=True))
def test_cube_tables_equal_the_steps(goals, letter_list):
    """G F of conjunctions of literals: DBAs whose rows are cubes."""
    lit = {True: A.atom, False: lambda a: A.not_(A.atom(a))}
    f = A.and_(*(A.always(A.eventually(A.and_(*(lit[p](a) for a, p in g)) if len(g) > 1
                                       else lit[g[0][1]](g[0][0]))) for g in goals))
    dba = ltl_to_dba(f)
    keep = frozenset(dba.atoms)
    restricted = tuple(dict.fromkeys(x & keep for x in letter_list))
    got = product_jit._cube_table(dba, restricted, dba.num_states)
    if got is None:  # some row is not a conjunction of literals
        assert any(g is not None for s in range(dba.num_states) for *_, g in dba._row(s))
        return
    for s in range(dba.num_states):
        for i, x in enumerate(restricted):
            assert got[s, i] == dba.step(s, x), (s, x)
