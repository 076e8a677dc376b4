"""``hrspec.logic.ast.shape``: equal shapes exactly for formulas that are renamings of each
other."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.logic import ast as A
from tests.strategies import formulas


def renamed(f: A.Formula, names: dict[str, str]) -> A.Formula:
    """``f`` with each atom ``a`` replaced by ``names.get(a, a)``, rebuilt node by node."""
    def rebuild(node: A.Formula, kids: tuple[A.Formula, ...]) -> A.Formula:
        if node.op is A.Op.ATOM:
            return A.atom(names.get(str(node.name), str(node.name)))
        return A.Formula(node.op, kids, None) if kids else node

    return A.fold(f, rebuild)


@settings(max_examples=80, deadline=None)
@given(f=formulas(("a", "b", "c"), max_depth=3),
       names=st.dictionaries(st.sampled_from("abc"), st.sampled_from("xyz")))
def test_the_shape_under_a_renaming_is_the_renamed_formulas(f, names):
    g = renamed(f, names)
    if len(set(names.values())) == len(names) and not set(names.values()) & set("abc"):
        assert A.shape(g, str) == A.shape(f, lambda a: names.get(a, a))


@settings(max_examples=80, deadline=None)
@given(f=formulas(("a", "b"), max_depth=3), g=formulas(("a", "b"), max_depth=3))
def test_different_formulas_have_different_shapes(f, g):
    assert (A.shape(f, str) == A.shape(g, str)) == (f is g)
