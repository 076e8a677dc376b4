"""The compile stage of an ``(ltl)`` top task: its entry is a DBA, and it has no φ·ψ."""

from __future__ import annotations

import itertools

import pytest

from hrspec.automata.dfa import DBA, DFA
from hrspec.world import load_spec
from hrspec.world.compiled import compile_spec
from tests.oracles.semantics import ltl_holds_lasso
from tests.worlds import TOWER


def test_the_top_entry_is_the_dba_of_the_formula_and_the_rest_stays_dfas():
    spec = load_spec(TOWER + "task w (ltl): G F at(f1) & G F at(f2)\ntask f1: F at(alpha)\n",
                     "t.hrs")
    compiled = compile_spec(spec, eager=True)
    top = compiled.task_automaton(2, "w")
    assert isinstance(top, DBA) and compiled.infinite(2, "w")
    assert isinstance(compiled.task_automaton(1, "f1"), DFA) and not compiled.infinite(1, "f1")
    with pytest.raises(ValueError, match="task_automaton"):
        compiled.task_dfa(2, "w")
    with pytest.raises(ValueError, match="no φ·ψ"):
        compiled.local_spec(2, "w", "w")
    # the automaton against the reference LTL semantics on every short lasso over the top atoms
    letters = [frozenset(), frozenset({"at_f1"}), frozenset({"at_f2"})]
    formula = spec.task("w")
    for n, m in ((0, 1), (1, 1), (1, 2), (2, 2)):
        for prefix in itertools.product(letters, repeat=n):
            for loop in itertools.product(letters, repeat=m):
                assert top.accepts_lasso(prefix, loop) == ltl_holds_lasso(formula, prefix, loop)
