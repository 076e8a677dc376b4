"""Hypothesis strategies for formulas, finite traces and lasso words.

Formulas are built with :mod:`hrspec.logic.ast`'s constructors, so they are
ordinary hash-consed nodes.
"""

from __future__ import annotations

from collections.abc import Sequence

from hypothesis import strategies as st

from hrspec.logic import ast as A

__all__ = ["formulas", "traces", "lassos", "letters"]

_UNARY = (A.not_, A.next_, A.wnext, A.eventually, A.always)
_BINARY = (A.implies, A.iff, A.until, A.release, A.wuntil, A.srelease)


def formulas(atoms: Sequence[str] = ("a", "b", "c"), max_depth: int = 4,
             logic: str = "ltlf") -> st.SearchStrategy[A.Formula]:
    """Formulas over ``atoms`` of nesting depth at most ``max_depth``.

    Every operator can occur: constants, atoms, ``!``, n-ary ``&`` and ``|``,
    ``->``, ``<->``, ``X[!]``, ``WX``, ``F``, ``G``, ``U``, ``R``, ``W``, ``M``;
    ``last`` only when ``logic == "ltlf"``.

    Parameters
    ----------
    atoms : sequence of str
        Atom names to draw from (non-empty).
    max_depth : int
        Maximum number of operator levels above a leaf (0 gives leaves only).
    logic : {"ltlf", "ltl"}

    Returns
    -------
    SearchStrategy of Formula
    """
    if logic not in ("ltl", "ltlf"):
        raise ValueError(f"logic must be 'ltl' or 'ltlf', not {logic!r}")
    if not atoms:
        raise ValueError("need at least one atom")
    constants = [A.TRUE, A.FALSE] + ([A.LAST] if logic == "ltlf" else [])
    leaves = st.one_of(st.sampled_from([A.atom(a) for a in atoms]),
                       st.sampled_from(constants))
    level: st.SearchStrategy[A.Formula] = leaves
    for _ in range(max_depth):
        sub = level
        level = st.one_of(
            leaves,
            st.tuples(st.sampled_from(_UNARY), sub).map(lambda t: t[0](t[1])),
            st.tuples(st.sampled_from(_BINARY), sub, sub).map(lambda t: t[0](t[1], t[2])),
            st.tuples(st.sampled_from((A.and_, A.or_)), st.lists(sub, min_size=2, max_size=3))
            .map(lambda t: t[0](*t[1])),
        )
    return level


def letters(atoms: Sequence[str] = ("a", "b", "c")) -> st.SearchStrategy[frozenset[str]]:
    """A letter: the set of atoms (a subset of ``atoms``) that are true."""
    return st.frozensets(st.sampled_from(tuple(atoms))) if atoms else st.just(frozenset())


def traces(atoms: Sequence[str] = ("a", "b", "c"), min_len: int = 0,
           max_len: int = 6) -> st.SearchStrategy[tuple[frozenset[str], ...]]:
    """Finite traces (tuples of letters) of length ``min_len..max_len``; ε included by default."""
    return st.lists(letters(atoms), min_size=min_len, max_size=max_len).map(tuple)


def lassos(atoms: Sequence[str] = ("a", "b", "c"), max_prefix: int = 4, max_loop: int = 4
           ) -> st.SearchStrategy[tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]]:
    """Lasso words ``(prefix, loop)`` standing for ``prefix · loop^ω`` (loop non-empty)."""
    return st.tuples(traces(atoms, 0, max_prefix), traces(atoms, 1, max(1, max_loop)))
