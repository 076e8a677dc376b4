"""Classes of door configurations that a local game cannot tell apart.

An environment move of a world's local game sets every door of a context at once, so an
explicit arena has ``2^doors`` moves at every vertex. Two moves lead to *bisimilar* vertices
when they take the assumption automaton to the same state, let the system make the same moves
and show the task the same atoms; :func:`env_classes` enumerates these classes symbolically
(BDD cofactors of the automaton's guards) and gives each class one or two canonical members:
two when the class has more than one configuration, which keeps the number of distinct
successors a help state counts (a vertex with two successors of value ≥ 0).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from hrspec.automata.bdd import manager, pick_letter, var
from hrspec.world.model import closed_atom, open_atom

__all__ = ["EnvClass", "env_classes", "signature"]

#: A class: the automaton state after the move, the signature (per group of doors, whether
#: one of them is open) and one or two canonical door configurations (sets of open doors).
EnvClass = tuple[int, tuple[bool, ...], tuple[frozenset[str], ...]]


def signature(groups: Sequence[Sequence[str]], opened: frozenset[str]) -> tuple[bool, ...]:
    """Per group of doors, whether one of its doors is in ``opened``."""
    return tuple(any(d in opened for d in grp) for grp in groups)


def _guard_on_doors(guard, atoms: Sequence[str], doors: Sequence[str], rest: frozenset[str],
                    observed: bool):
    """The guard as a function of the doors' ``open_*`` variables: an atom that is no atom
    of ``doors`` is true iff it is in ``rest``; with ``observed``, ``closed_d`` is ``¬open_d``
    for a door of ``doors`` (an unobserved door has neither atom)."""
    bdd = manager()
    own = {open_atom(d) for d in doors}
    closed = {closed_atom(d): open_atom(d) for d in doors} if observed else {}
    support = bdd.support(guard)
    consts = {a: (a in rest) for a in support if a not in own and a not in closed}
    g = bdd.let(consts, guard) if consts else guard
    renames = {a: ~var(closed[a]) for a in bdd.support(g) if a in closed}
    return bdd.let(renames, g) if renames else g


def env_classes(dba, state: int, doors: Sequence[str], rest: frozenset[str],
                groups: Sequence[Sequence[str]], *, observed: bool = False,
                require: Sequence[str] | None = None) -> tuple[EnvClass, ...]:
    """The classes of the env states ``{open_d | d ∈ S} ∪ rest`` (``open_d``/``closed_d``
    for every door with ``observed``), over the subsets ``S`` of ``doors`` (those opening one
    of ``require`` when given), by the state ``dba`` reaches from ``state`` and by
    :func:`signature` of ``S`` over ``groups``; ``dba`` None counts as one state.

    Returns the classes sorted by (target state, signature); each lists its least
    configuration (doors in sorted order, closed before open) and, when there is another,
    the least of the others.
    """
    bdd = manager()
    doors = tuple(sorted(doors))
    atoms = tuple(open_atom(d) for d in doors)
    for a in atoms:
        var(a)
    domain = bdd.true
    if require is not None:
        domain = bdd.false
        for d in require:
            domain |= var(open_atom(d))
    if dba is None:
        targets = [(0, domain)]
    else:
        targets = [(t, _guard_on_doors(dba.guard(state, t), dba.atoms, doors, rest, observed)
                    & domain) for t in dba.successors(state)]
    cells = []
    for sig in itertools.product((False, True), repeat=len(groups)):
        cell = bdd.true
        for on, grp in zip(sig, groups):
            anyopen = bdd.false
            for d in grp:
                anyopen |= var(open_atom(d))
            cell &= anyopen if on else ~anyopen
        if cell != bdd.false:
            cells.append((sig, cell))
    out: list[EnvClass] = []
    for t, g in sorted(targets, key=lambda tg: tg[0]):
        if g == bdd.false:
            continue
        for sig, cell in cells:
            f = g & cell
            first = pick_letter(f, atoms)
            if first is None:
                continue
            reps = [first]
            cube = bdd.true
            for a, v in zip(atoms, first):
                cube &= var(a) if v else ~var(a)
            second = pick_letter(f & ~cube, atoms)
            if second is not None:
                reps.append(second)
            out.append((t, sig, tuple(frozenset(d for d, v in zip(doors, r) if v)
                                      for r in reps)))
    return tuple(out)
