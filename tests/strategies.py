"""Hypothesis strategies shared by the test packages: formulas (any, or of the syntactic
co-safety, safety and recurrence classes), letters, finite traces, lasso words (random, or every
one up to a size) and random serial games.

Formulas are built with :mod:`hrspec.logic.ast`'s constructors, so they are
ordinary hash-consed nodes. Random worlds are in :mod:`tests.worlds`; the solver's tiny arenas
and tasks in :mod:`tests.solver.strategies`.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Sequence

from hypothesis import strategies as st

from hrspec.games.arena import Arena, csr_from_lists
from hrspec.logic import ast as A

__all__ = ["formulas", "traces", "lassos", "letters", "cosafety", "safety", "recurrence",
           "c_as_b", "lassos_by_size", "games"]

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


# ----------------------------------------------------------------- LTL classes

_CLASS_ATOMS = ("a", "b", "c")
_lits = st.sampled_from([A.atom(x) for x in _CLASS_ATOMS] + [A.not_(A.atom(x)) for x in _CLASS_ATOMS]
                        + [A.TRUE, A.FALSE])


def _grow(leaves, unary, binary, depth):
    level = leaves
    for _ in range(depth):
        sub = level
        level = st.one_of(
            leaves,
            st.tuples(st.sampled_from(unary), sub).map(lambda t: t[0](t[1])),
            st.tuples(st.sampled_from(binary), sub, sub).map(lambda t: t[0](t[1], t[2])),
        )
    return level


def cosafety(depth: int = 2) -> st.SearchStrategy[A.Formula]:
    """Syntactic co-safety formulas over a, b, c (literals, ``X``, ``F``, ``&``, ``|``, ``U``,
    ``M``) of depth at most ``depth``."""
    return _grow(_lits, (A.next_, A.eventually),
                 (A.and_, A.or_, A.until, A.srelease), depth)


def safety(depth: int = 2) -> st.SearchStrategy[A.Formula]:
    """Syntactic safety formulas over a, b, c (literals, ``X``, ``G``, ``&``, ``|``, ``R``,
    ``W``) of depth at most ``depth``."""
    return _grow(_lits, (A.next_, A.always), (A.and_, A.or_, A.release, A.wuntil), depth)


def recurrence(depth: int = 2) -> st.SearchStrategy[A.Formula]:
    """Only shapes of the syntactic recurrence class (some written with ! and ->)."""
    leaves = st.one_of(cosafety(2), safety(2))
    level = leaves
    for _ in range(depth):
        sub = level
        level = st.one_of(
            leaves,
            st.tuples(st.sampled_from((A.next_, A.always, A.wnext)), sub).map(lambda t: t[0](t[1])),
            st.tuples(st.sampled_from((A.and_, A.or_, A.release, A.wuntil)), sub, sub)
            .map(lambda t: t[0](t[1], t[2])),
            st.tuples(sub, cosafety(1)).map(lambda t: A.until(t[0], t[1])),
            st.tuples(cosafety(1), sub).map(lambda t: A.srelease(t[0], t[1])),
            # !safety is co-safety; safety -> rec is !safety | rec
            st.tuples(safety(1), sub).map(lambda t: A.implies(t[0], t[1])),
            st.tuples(cosafety(1), sub).map(lambda t: A.or_(A.not_(A.always(A.not_(t[0]))), t[1])),
            sub.map(lambda f: A.not_(A.not_(f))),
            cosafety(1).map(lambda f: A.always(A.eventually(f))),
        )
    return level


def c_as_b(f: A.Formula) -> A.Formula:
    """``f`` with the atom c read as b (the class strategies draw from a, b, c)."""
    return A.fold(f, lambda node, kids: A.atom("b") if node.op is A.Op.ATOM and node.name == "c"
                  else (node if not kids else A.make(node.op, kids, node.name)))


def lassos_by_size(max_size: int, atoms: Sequence[str] = ("a", "b")
                   ) -> Iterator[tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]]:
    """Every lasso (u, v) over ``atoms`` with |u| + |v| = n, for n = 1 .. max_size, in order
    of n (not a hypothesis strategy: an exhaustive enumeration)."""
    alphabet = [frozenset(c) for r in range(len(atoms) + 1)
                for c in itertools.combinations(atoms, r)]
    for n in range(1, max_size + 1):
        for k in range(n):
            for u in itertools.product(alphabet, repeat=k):
                for v in itertools.product(alphabet, repeat=n - k):
                    yield u, v


# ----------------------------------------------------------------- games


@st.composite
def games(draw, max_vertices: int = 30, max_degree: int = 3, max_priority: int = 6,
          min_vertices: int = 1):
    """(arena, priorities): a random serial game."""
    n = draw(st.integers(min_vertices, max_vertices))
    owners = draw(st.lists(st.integers(0, 1), min_size=n, max_size=n))
    succs = []
    for _ in range(n):
        s = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=max_degree, unique=True))
        succs.append(sorted(s))
    prios = draw(st.lists(st.integers(0, max_priority), min_size=n, max_size=n))
    off, tgt = csr_from_lists(succs)
    return Arena.from_csr(owners, off, tgt), prios
