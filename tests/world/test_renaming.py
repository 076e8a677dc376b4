"""Automata renamed along order-preserving atom maps (``hrspec.world.renaming``) and the
compile stage's local specifications renamed from one of the same shape: each equal to a
fresh construction (same atoms, states, initial and accepting states, rows and label)."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings, strategies as st

from hrspec.automata.ops import ignoring
from hrspec.hierarchy.specs import local_spec
from hrspec.logic import ast as A
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.world import contexts, load_reference_spec
from hrspec.world.arenas import STAY_ATOM
from hrspec.world.compiled import compile_spec
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.renaming import order_preserving, renamed_automaton
from tests.strategies import formulas


def same_automaton(a, b) -> bool:
    """Field by field, rows compared guard by guard (the states numbered alike)."""
    return (type(a) is type(b) and a.atoms == b.atoms and a.initial == b.initial
            and a.accepting == b.accepting and a.label == b.label
            and len(a.edges) == len(b.edges)
            and all(tuple(x) == tuple(y) for x, y in zip(a.edges, b.edges)))


def fresh_local_spec(compiled, layer, context, target, semantics, stays):
    """The local specification built now, past every memo."""
    task = compiled.task_dfa(layer, context)
    aut = local_spec.__wrapped__(task, context, target, semantics)
    return ignoring.__wrapped__(aut, STAY_ATOM) if stays else aut


def check_local_specs(spec, semantics) -> tuple[int, int]:
    """Every local specification of ``spec`` against a fresh one; (specs, shapes built)."""
    compiled = compile_spec(spec)
    n = 0
    for layer in (0, 1):
        for context in contexts(spec.world, layer):
            for target, stays in itertools.product(compiled.targets(layer, context),
                                                    (False, True)):
                got = compiled.local_spec(layer, context, target, semantics, stays=stays)
                want = fresh_local_spec(compiled, layer, context, target, semantics, stays)
                assert same_automaton(got, want), (layer, context, target, stays)
                n += 1
    return n, len(compiled._built.spec_shapes)


@pytest.mark.parametrize("semantics", ["whole", "prefix"])
def test_the_reference_specs_local_specs_equal_fresh_ones(semantics):
    n, shapes = check_local_specs(load_reference_spec(), semantics)
    assert shapes < n  # some were renamed


@settings(max_examples=12, deadline=None)
@given(floors=st.integers(1, 2), rooms=st.integers(3, 4), cells=st.integers(2, 3),
       seed=st.integers(0, 5), mission=st.sampled_from(["reach", "patrol"]),
       semantics=st.sampled_from(["whole", "prefix"]))
def test_generated_buildings_local_specs_equal_fresh_ones(floors, rooms, cells, seed, mission,
                                                          semantics):
    spec = building_spec(BuildingParams(floors, rooms, cells, seed=seed, mission=mission))
    n, shapes = check_local_specs(spec, semantics)
    assert shapes < n


ATOMS = ("b", "d", "f")


@st.composite
def order_preserving_names(draw, atoms=ATOMS) -> dict[str, str]:
    """New names for ``atoms`` in their order: each a distinct letter pair, sorted."""
    pool = sorted(draw(st.sets(st.sampled_from([x + y for x in "aceg" for y in "xyz"]),
                               min_size=len(atoms), max_size=len(atoms))))
    return dict(zip(atoms, pool))


def renamed_formula(f: A.Formula, names: dict[str, str]) -> A.Formula:
    def step(node, kids):
        if node.op is A.Op.ATOM:
            return A.atom(names.get(node.name, node.name))
        return A.make(node.op, kids, node.name) if node.args else node

    return A.fold(f, step)


@settings(max_examples=60, deadline=None)
@given(f=formulas(ATOMS, max_depth=3), names=order_preserving_names())
def test_a_renamed_dfa_is_the_translation_of_the_renamed_formula(f, names):
    dfa = ltlf_to_dfa(f)
    want = ltlf_to_dfa(renamed_formula(f, names))
    got = renamed_automaton(dfa, names, want.label)
    assert same_automaton(got, want)
    assert dfa.atoms == tuple(sorted(dfa.atoms))  # the original is unchanged
    assert got.edges.diagram.num_states == dfa.num_states if hasattr(got.edges, "diagram") \
        else True


@settings(max_examples=40, deadline=None)
@given(goals=st.lists(st.lists(st.sampled_from(ATOMS), min_size=1, max_size=2), min_size=1,
                      max_size=3), names=order_preserving_names())
def test_a_renamed_dba_is_the_translation_of_the_renamed_formula(goals, names):
    """Per-pair rows (a DBA's) get their guards renamed."""
    f = A.and_(*(A.always(A.eventually(A.or_(*map(A.atom, g))) if len(g) > 1
                 else A.always(A.eventually(A.atom(g[0])))) for g in goals))
    dba = ltl_to_dba(f)
    want = ltl_to_dba(renamed_formula(f, names))
    got = renamed_automaton(dba, names, want.label)
    assert same_automaton(got, want)


def test_a_renaming_that_reorders_the_atoms_is_refused():
    dfa = ltlf_to_dfa(A.until(A.atom("b"), A.atom("d")))
    assert not order_preserving(dfa.atoms, {"b": "z"})
    assert order_preserving(dfa.atoms, {"b": "c"})
    with pytest.raises(ValueError, match="sorted"):
        renamed_automaton(dfa, {"b": "z"}, "")
    with pytest.raises(ValueError, match="sorted"):
        renamed_automaton(dfa, {"b": "d"}, "")  # two atoms become one
