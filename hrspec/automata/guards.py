"""Readable guards: irredundant sums of products of BDD guards, and their text.

Guards print as irredundant sums of products (Minato–Morreale ISOP computed over the atoms
in sorted-name order, so the text depends only on the guard, not on the BDD variable order),
using ``! & | true false`` and atoms in formula syntax; the text re-parses with
:func:`hrspec.grammar.formula.parse_formula` to the same guard.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from hrspec.automata.bdd import Guard, manager, var
from hrspec.errors import LimitExceededError
from hrspec.logic.printer import atom_to_str

__all__ = ["guard_cubes", "guard_to_str", "GuardText", "MAX_GUARD_CUBES"]


#: At most this many cubes in the cover of one guard (a sum of products can be exponential in
#: the atoms: ``G (p1 -> q1) & … & G (pn -> qn)`` needs 2^n); more raises LimitExceededError.
MAX_GUARD_CUBES = 20_000


def guard_cubes(guard: Guard, atoms: Iterable[str]) -> list[list[tuple[str, bool]]]:
    """An irredundant sum-of-products cover of ``guard``: a list of cubes, each a list of
    ``(atom, positive)`` literals, atoms in sorted order.  ``[]`` is false, ``[[]]`` true.

    Raises
    ------
    LimitExceededError
        If the cover needs more than :data:`MAX_GUARD_CUBES` cubes."""
    bdd = manager()
    order = sorted(set(atoms) | bdd.support(guard))
    # keyed by the guards themselves: the table holds every node it is keyed by (a node id
    # of a freed BDD may be reused by another one), and it is freed on return (no cycle)
    memo: dict[tuple[Guard, Guard, int], tuple[Guard, list]] = {}
    return _isop(bdd, order, memo, guard, guard, 0)[1]


def _isop(bdd: Any, order: list[str], memo: dict, lo: Guard, hi: Guard, start: int
          ) -> tuple[Guard, list]:
    """Minato–Morreale: a cover ``c`` with ``lo <= c <= hi`` and its cubes over
    ``order[start:]``."""
    if lo == bdd.false:
        return bdd.false, []
    if hi == bdd.true:
        return bdd.true, [[]]
    key = (lo, hi, start)
    hit = memo.get(key)
    if hit is not None:
        return hit
    supp = bdd.support(lo) | bdd.support(hi)
    i = start
    while order[i] not in supp:
        i += 1
    x = order[i]
    vx = var(x)
    l0, l1 = bdd.let({x: False}, lo), bdd.let({x: True}, lo)
    u0, u1 = bdd.let({x: False}, hi), bdd.let({x: True}, hi)
    c0, k0 = _isop(bdd, order, memo, l0 & ~u1, u0, i + 1)
    c1, k1 = _isop(bdd, order, memo, l1 & ~u0, u1, i + 1)
    rest_lo = (l0 & ~c0) | (l1 & ~c1)
    cs, ks = _isop(bdd, order, memo, rest_lo, u0 & u1, i + 1)
    cover = (~vx & c0) | (vx & c1) | cs
    if len(k0) + len(k1) + len(ks) > MAX_GUARD_CUBES:
        raise LimitExceededError(
            f"a guard needs more than {MAX_GUARD_CUBES:,} cubes as a sum of products (the "
            f"limit hrspec.automata.guards.MAX_GUARD_CUBES); `-o stats` needs no guards")
    cubes = [[(x, False)] + c for c in k0] + [[(x, True)] + c for c in k1] + ks
    memo[key] = (cover, cubes)
    return cover, cubes


def guard_to_str(guard: Guard, atoms: Iterable[str] = ()) -> str:
    """The guard as text, e.g. ``a & !b | c``, ``true``, ``false``."""
    cubes = guard_cubes(guard, atoms)
    if not cubes:
        return "false"
    if cubes == [[]]:
        return "true"
    return " | ".join(" & ".join(("" if pos else "!") + atom_to_str(a) for a, pos in cube)
                      for cube in cubes)


class GuardText:
    """Memoised guard printing for one automaton: ``GuardText(atoms)(guard)`` is
    :func:`guard_to_str` of the guard over ``atoms``."""

    def __init__(self, atoms: tuple[str, ...]) -> None:
        self.atoms = atoms
        self.memo: dict[Guard, str] = {}

    def __call__(self, g: Guard) -> str:
        s = self.memo.get(g)
        if s is None:
            s = self.memo[g] = guard_to_str(g, self.atoms)
        return s
