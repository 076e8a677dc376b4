"""Hypothesis strategies for tiny games with Emerson–Lei conditions (no solver code used).

A condition is drawn in the oracle's tuple form (:mod:`tests.oracles.aa_general`) and
converted to :mod:`hrspec.solver.emerson_lei`'s classes by :func:`to_condition`.
"""

from __future__ import annotations

from hypothesis import strategies as st

from hrspec.games.arena import Arena, csr_from_lists
from hrspec.solver import emerson_lei as EL


@st.composite
def tiny_games(draw, min_vertices: int = 1, max_vertices: int = 6, max_degree: int = 3):
    """``(owner, succ)``: a serial game on ``0 .. n-1``."""
    n = draw(st.integers(min_vertices, max_vertices))
    owner = draw(st.lists(st.integers(0, 1), min_size=n, max_size=n))
    succ = [sorted(draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=max_degree, unique=True)))
            for _ in range(n)]
    return owner, succ


def arena_of(owner, succ) -> Arena:
    off, tgt = csr_from_lists(succ)
    return Arena.from_csr(owner, off, tgt, [f"v{i}" for i in range(len(owner))])


def conditions(num_sets: int, max_depth: int = 3):
    """Random positive Boolean formulas over ``Inf``/``Fin`` of sets ``0 .. num_sets-1``."""
    leaves = st.one_of(st.tuples(st.sampled_from(["inf", "fin"]), st.integers(0, num_sets - 1)),
                       st.sampled_from([("true",), ("false",)]))
    level = leaves
    for _ in range(max_depth):
        sub = level
        level = st.one_of(leaves, st.tuples(st.sampled_from(["and", "or"]),
                                            st.lists(sub, min_size=2, max_size=3)))
    return level


@st.composite
def objectives(draw, n: int, max_sets: int = 3):
    """``(sets, condition)`` over ``n`` vertices (sets as frozensets, condition as a tuple)."""
    k = draw(st.integers(1, max_sets))
    sets = [frozenset(draw(st.lists(st.integers(0, n - 1), max_size=n, unique=True))) for _ in range(k)]
    return sets, draw(conditions(k))


def to_condition(cond) -> EL.Condition:
    tag = cond[0]
    if tag == "inf":
        return EL.Inf(cond[1])
    if tag == "fin":
        return EL.Fin(cond[1])
    if tag in ("true", "false"):
        return EL.Const(tag == "true")
    parts = tuple(to_condition(c) for c in cond[1])
    return EL.And(parts) if tag == "and" else EL.Or(parts)
