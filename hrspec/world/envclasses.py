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

from collections.abc import Sequence

from hrspec.automata.bdd import manager, var
from hrspec.errors import LimitExceededError
from hrspec.world.model import closed_atom, open_atom

__all__ = ["EnvClass", "DoorClasses", "env_classes", "signature", "MAX_GROUPS"]

#: Most door groups a signature reads (it has up to 2^MAX_GROUPS values).
MAX_GROUPS = 16

#: A class: the automaton state after the move, the signature (per group of doors, whether
#: one of them is open) and one or two canonical door configurations (sets of open doors).
EnvClass = tuple[int, tuple[bool, ...], tuple[frozenset[str], ...]]


def signature(groups: Sequence[Sequence[str]], opened: frozenset[str]) -> tuple[bool, ...]:
    """Per group of doors, whether one of its doors is in ``opened``."""
    return tuple(any(d in opened for d in grp) for grp in groups)


def _restriction(atoms: Sequence[str], doors: Sequence[str], rest: frozenset[str],
                 observed: bool) -> tuple[dict, dict]:
    """The substitutions that read an automaton's guard over ``atoms`` as a function of the
    doors' variables (:meth:`DoorClasses.atom`): an atom that is no atom of ``doors`` is
    true iff it is in ``rest``; with ``observed`` a door's variable is ``closed_d`` and
    ``open_d`` is ``¬closed_d`` (an unobserved door has neither atom)."""
    if observed:
        own = {closed_atom(d) for d in doors}
        other = {open_atom(d): closed_atom(d) for d in doors}
    else:
        own = {open_atom(d) for d in doors}
        other = {}
    consts = {a: (a in rest) for a in atoms if a not in own and a not in other}
    renames = {a: ~var(b) for a, b in other.items() if a in atoms}
    return consts, renames


def _restrict(guard, subs: tuple[dict, dict]):
    bdd = manager()
    consts, renames = subs
    g = bdd.let(consts, guard) if consts else guard
    return bdd.let(renames, g) if renames else g


def env_classes(dba, state: int, doors: Sequence[str], rest: frozenset[str],
                groups: Sequence[Sequence[str]], *, observed: bool = False,
                require: Sequence[str] | None = None) -> tuple[EnvClass, ...]:
    """The classes of the env states ``{open_d | d ∈ S} ∪ rest`` (``open_d``/``closed_d``
    for every door with ``observed``), over the subsets ``S`` of ``doors`` (those opening one
    of ``require`` when given), by the state ``dba`` reaches from ``state`` and by
    :func:`signature` of ``S`` over ``groups``; ``dba`` None counts as one state.

    Returns the classes sorted by (target state, signature); each lists its least
    configuration (doors in sorted order, each door's variable false before true:
    :meth:`DoorClasses.atom`) and, when there is another, the least of the others.
    """
    return DoorClasses(dba, observed).classes(state, doors, rest, groups, require)


class DoorClasses:
    """:func:`env_classes` for one automaton, with the guards' restrictions to a set of doors
    and the signatures' cells memoised (BDDs of the shared manager, held here only)."""

    __slots__ = ("dba", "observed", "_targets", "_cells", "_vars", "_subs")

    def __init__(self, dba, observed: bool = False) -> None:
        self.dba, self.observed = dba, observed
        self._targets: dict = {}
        self._cells: dict = {}
        self._vars: dict = {}
        self._subs: dict = {}

    def _var(self, atom: str):
        v = self._vars.get(atom)
        if v is None:
            v = self._vars[atom] = var(atom)
        return v

    def atom(self, door: str) -> str:
        """The BDD variable of ``door``: ``open_d``, or ``closed_d`` with ``observed``."""
        return closed_atom(door) if self.observed else open_atom(door)

    def _open(self, door: str):
        v = self._var(self.atom(door))
        return ~v if self.observed else v

    def _opened(self, doors: Sequence[str], bits: Sequence[bool]) -> frozenset[str]:
        """The open doors of an assignment of the doors' variables."""
        return frozenset(d for d, v in zip(doors, bits) if v != self.observed)

    def _any_open(self, doors: Sequence[str]):
        f = manager().false
        for d in doors:
            f |= self._open(d)
        return f

    def targets(self, state: int, doors: tuple[str, ...], rest: frozenset[str]) -> tuple:
        """``((target, guard on the doors), ...)`` from ``state``, sorted by target, the
        satisfiable guards only."""
        key = (state, doors, rest)
        out = self._targets.get(key)
        if out is None:
            dba = self.dba
            if dba is None:
                out = ((0, manager().true),)
            else:
                sub_key = (doors, rest)
                subs = self._subs.get(sub_key)
                if subs is None:
                    subs = self._subs[sub_key] = _restriction(dba.atoms, doors, rest,
                                                              self.observed)
                false = manager().false
                out = tuple(sorted((tg for t in dba.successors(state)
                                    if (tg := (t, _restrict(dba.guard(state, t), subs)))[1]
                                    != false), key=lambda tg: tg[0]))
            self._targets[key] = out
        return out

    def cells(self, groups: tuple) -> tuple:
        """``((signature, its door configurations), ...)``, the satisfiable ones.

        Raises
        ------
        LimitExceededError
            With more than :data:`MAX_GROUPS` groups.
        """
        out = self._cells.get(groups)
        if out is None:
            if len(groups) > MAX_GROUPS:
                raise LimitExceededError(
                    f"a local game's moves and task read {len(groups)} groups of doors, more "
                    f"than {MAX_GROUPS}: let the task mention fewer doors")
            bdd = manager()
            found: list[tuple[tuple[bool, ...], object]] = [((), bdd.true)]
            for grp in groups:
                anyopen = self._any_open(grp)
                found = [(sig + (on,), c2) for sig, cell in found for on in (False, True)
                         if (c2 := cell & (anyopen if on else ~anyopen)) != bdd.false]
            out = self._cells[groups] = tuple(found)
        return out

    def members(self, doors: Sequence[str], groups: Sequence[Sequence[str]],
                sig: tuple[bool, ...]) -> tuple[frozenset[str], ...]:
        """The least and the second least sets of open doors of ``doors`` with signature
        ``sig`` over ``groups``, in the order of :func:`env_classes` (fewer when there are
        fewer)."""
        bdd = manager()
        doors = tuple(sorted(doors))
        atoms = tuple(self.atom(d) for d in doors)
        f = dict(self.cells(tuple(tuple(grp) for grp in groups))).get(tuple(sig), bdd.false)
        out = []
        for _ in range(2):
            found = self._least(f, atoms)
            if found is None:
                break
            out.append(self._opened(doors, found))
            cube = bdd.true
            for a, v in zip(atoms, found):
                cube &= self._var(a) if v else ~self._var(a)
            f = f & ~cube
        return tuple(out)

    def _least(self, f, atoms: tuple[str, ...]) -> tuple[bool, ...] | None:
        """:func:`hrspec.automata.bdd.pick_letter`, skipping atoms ``f`` does not read."""
        bdd = manager()
        if f == bdd.false:
            return None
        support = bdd.support(f)
        values = []
        for a in atoms:
            if a not in support:
                values.append(False)
                continue
            v = self._var(a)
            low = f & ~v
            if low != bdd.false:
                values.append(False)
                f = low
            else:
                values.append(True)
                f = f & v
        return tuple(values)

    def classes(self, state: int, doors: Sequence[str], rest: frozenset[str],
                groups: Sequence[Sequence[str]], require: Sequence[str] | None = None
                ) -> tuple[EnvClass, ...]:
        """See :func:`env_classes`."""
        bdd = manager()
        doors = tuple(sorted(doors))
        atoms = tuple(self.atom(d) for d in doors)
        domain = bdd.true if require is None else self._any_open(require)
        out: list[EnvClass] = []
        for t, g in self.targets(state, doors, frozenset(rest)):
            g = g & domain
            if g == bdd.false:
                continue
            for sig, cell in self.cells(tuple(tuple(grp) for grp in groups)):
                f = g & cell
                first = self._least(f, atoms)
                if first is None:
                    continue
                reps = [first]
                cube = bdd.true
                for a, v in zip(atoms, first):
                    cube &= self._var(a) if v else ~self._var(a)
                second = self._least(f & ~cube, atoms)
                if second is not None:
                    reps.append(second)
                out.append((t, sig, tuple(self._opened(doors, r) for r in reps)))
        return tuple(out)
