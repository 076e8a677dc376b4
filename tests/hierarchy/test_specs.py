"""Local specification automata against their set definitions, by brute force over split
points (equ:ConcatSpec with φ over inside letters, equ:PhiallR), under both task semantics."""

import pytest
from hypothesis import given, settings, strategies as st

from hrspec.hierarchy.specs import SEMANTICS, context_atom, local_spec
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

HERE, NEXT, OTHER = "here", "next", "other"
CTX = st.sampled_from([context_atom(HERE), context_atom(NEXT), context_atom(OTHER)])
LETTERS = st.builds(lambda ab, c: frozenset(ab) | {c},
                    st.frozensets(st.sampled_from(["a", "b"])), CTX)


def inside(letter) -> bool:
    return context_atom(HERE) in letter


def expected(task, word, target, semantics) -> bool:
    """The set definition: an exit target needs ≥ 1 inside letter, then one exit letter into
    the target, and the task on the inside part (whole) or on a non-empty prefix of it
    (prefix); stay and h^l need every letter inside and the task on the word (or a prefix)."""
    if target in (None, HERE):
        part = word
    else:
        if len(word) < 2 or inside(word[-1]) or context_atom(target) not in word[-1]:
            return False
        part = word[:-1]
    if not part or not all(map(inside, part)):
        return False
    if semantics == "whole":
        return ltlf_holds(task, part)
    return any(ltlf_holds(task, part[:i]) for i in range(1, len(part) + 1))


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(formulas(atoms=("a", "b"), max_depth=3), st.lists(LETTERS, max_size=6),
       st.sampled_from([NEXT, HERE, None]), st.sampled_from(SEMANTICS))
def test_local_spec_matches_the_set_definition(task, word, target, semantics):
    dfa = local_spec(ltlf_to_dfa(task), HERE, target, semantics)
    assert dfa.accepts(word) == expected(task, word, target, semantics)


def test_the_exit_letter_never_meets_the_task():
    """``F b`` where b holds only in the exit letter: rejected under both readings."""
    from hrspec.grammar.formula import parse_formula

    task = ltlf_to_dfa(parse_formula("F b"))
    word = [frozenset({context_atom(HERE)}), frozenset({context_atom(HERE)}),
            frozenset({"b", context_atom(NEXT)})]
    for semantics in SEMANTICS:
        assert not local_spec(task, HERE, NEXT, semantics).accepts(word)
    word[1] = word[1] | {"b"}
    for semantics in SEMANTICS:
        assert local_spec(task, HERE, NEXT, semantics).accepts(word)


def test_whole_reading_keeps_a_safety_task_for_the_whole_play():
    """``G !b``: a b inside the context rejects the play under whole; under prefix the first
    letter already meets the task."""
    from hrspec.grammar.formula import parse_formula

    task = ltlf_to_dfa(parse_formula("G !b"))
    word = [frozenset({context_atom(HERE)}), frozenset({"b", context_atom(HERE)}),
            frozenset({context_atom(NEXT)})]
    assert not local_spec(task, HERE, NEXT, "whole").accepts(word)
    assert local_spec(task, HERE, NEXT, "prefix").accepts(word)
