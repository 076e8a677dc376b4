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


def test_other_automata_are_read_step_by_step():
    dba = ltl_to_dba(A.always(A.eventually(A.atom("a"))))
    assert product_jit._walked_table(dba, (frozenset(),), dba.num_states) is None
