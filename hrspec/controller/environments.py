"""Environment simulators: they choose the next set of open doors at every step.

All are deterministic given their seed and use the doors in sorted order. An environment gives
x(0), the doors open at time 0, by ``initial()`` and is asked ``next(k)`` for x(k+1), the doors
open after step k, for k = 0, 1, 2, ... in turn.

* :class:`RandomEnv` — doors toggle at random among the moves the spec's assumption allows;
* :class:`AdmissibleEnv` — adversarial inside the assumption: as few doors open as possible,
  every recurrence the assumption demands delayed as long as ``bound`` allows;
* :class:`SpitefulEnv` — violates the assumption: the chosen doors (default all) stay closed
  forever;
* :class:`ScriptEnv` — explicit ``open``/``close`` events per step (from a file or a scenario),
  other doors open.

**Assumption-driven environments.** ``random`` and ``admissible`` follow the spec's
assumptions (the ``assumptions`` argument, a tuple of
:class:`~hrspec.world.ResolvedAssumption`). Only conjuncts whose atoms are all door atoms
``open_*`` can be driven by the environment alone; conjuncts that share doors form a
*component* (:class:`DrivenComponent`), and the environment plays, per component, a run of the
product of its conjuncts' deterministic Büchi automata:

* it never enters a product state from which some conjunct can no longer be satisfied (its
  moves stay in the *winning region* of the one-player generalised Büchi game "every
  conjunct's accepting states infinitely often"; any other move is dominated, it loses the
  assumption for sure);
* each conjunct has a deadline: once it has gone ``bound + 1`` steps without visiting an
  accepting state (``admissible``: its first deadline is phase shifted by the seed), the
  environment follows a shortest path to its next acceptance, so every conjunct is accepted
  infinitely often and the environment's play satisfies the assumption.

Conjuncts that mention other atoms (the robot's position ``at_*``, ``holding_*``) cannot be
guaranteed by the doors alone; they are not driven. A door that occurs only in such conjuncts
is kept recurrently open, as if ``G F open(d)`` were assumed (which satisfies every
``G (p -> F open(d))``); a door no conjunct mentions is unconstrained (``random`` toggles it,
``admissible`` keeps it closed). Without assumptions every door is driven by ``G F open(d)``:
the environments of earlier versions, step for step.

``spiteful`` and ``script`` ignore the assumption (they are how a user breaks it on purpose);
their future is known, and :meth:`Environment.continuation` returns it, so that
:func:`hrspec.controller.assumptions.check_assumptions` can decide whether they broke it.
"""

from __future__ import annotations

import copy
import random
import re
from collections import deque
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from hrspec.errors import HrspecError, LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula
from hrspec.logic.printer import to_str
from hrspec.world.model import open_atom

__all__ = ["Environment", "RandomEnv", "AdmissibleEnv", "SpitefulEnv", "ScriptEnv", "ScriptEvent",
           "DrivenComponent", "driven_components", "undriven_conjuncts", "parse_script",
           "make_environment", "MAX_COMPONENT_DOORS", "MAX_COMPONENT_TRANSITIONS",
           "MAX_CONTINUATION", "FOREVER", "script_event", "product_states"]

#: At most this many doors in one component (its letters are enumerated: 2^doors of them).
MAX_COMPONENT_DOORS = 12
#: At most this many product transitions (states × letters) in one component.
MAX_COMPONENT_TRANSITIONS = 400_000
#: A known future longer than this many letters before it repeats is not given.
MAX_CONTINUATION = 100_000
#: A script event lasting to this step or beyond lasts forever (a scenario's "whole run").
FOREVER = 10 ** 9

Lasso = tuple[tuple[frozenset[str], ...], tuple[frozenset[str], ...]]


class Environment:
    """Base class: ``initial()`` is x(0), ``next(k)`` returns the doors open at time k+1."""

    doors: tuple[str, ...] = ()

    def initial(self) -> frozenset[str]:
        """The doors open at time 0."""
        return frozenset(self.doors)

    def next(self, k: int) -> frozenset[str]:  # pragma: no cover - interface
        raise NotImplementedError

    def continuation(self, n: int) -> Lasso | None:
        """The environment's behaviour after time ``n`` as a lasso, if it is known.

        Parameters
        ----------
        n : int
            The last time step played (x(0..n) are the play's letters; -1 for none).

        Returns
        -------
        tuple or None
            ``(prefix, loop)``: the door sets x(n+1), x(n+2), ... are ``prefix`` followed by
            ``loop`` repeated forever (``loop`` non-empty); None when the future is not
            committed (random choices) or too long before it repeats.
        """
        return None


# ====================================================================== components


@dataclass(frozen=True, slots=True)
class DrivenComponent:
    """Conjuncts of the assumption over a set of doors no other driven conjunct reads.

    Product states are numbered ``0 .. len(trans) - 1`` (``initial`` is 0); letter ``i`` is
    the set of ``doors[j]`` with bit j of i set.

    Parameters
    ----------
    doors : tuple of str
        The component's doors, sorted.
    conjuncts : tuple of Formula
        Its conjuncts (over ``open_*`` atoms of ``doors``).
    trans : tuple of tuple of int
        ``trans[s][i]``: the product state after letter i from state s.
    accepting : tuple of frozenset of int
        Per conjunct, the product states in which that conjunct's automaton is accepting
        (beyond DBA: the sets of :func:`hrspec.controller.general_env.general_product`).
    winning : frozenset of int
        The product states from which every conjunct can still be accepted infinitely often.
    dist : tuple of tuple of int
        ``dist[c][s]``: the fewest letters, staying in ``winning``, after which accepting set
        c is visited (0 if it is in s; -1 outside ``winning``).
    """

    doors: tuple[str, ...]
    conjuncts: tuple[Formula, ...]
    trans: tuple[tuple[int, ...], ...]
    accepting: tuple[frozenset[int], ...]
    winning: frozenset[int]
    dist: tuple[tuple[int, ...], ...]

    def __post_init__(self) -> None:
        if list(self.doors) != sorted(set(self.doors)):
            raise ValueError("a component's doors must be sorted and distinct")
        if not self.conjuncts:
            raise ValueError("a component needs at least one conjunct")
        n = 1 << len(self.doors)
        if not self.trans or any(len(row) != n for row in self.trans):
            raise ValueError(f"every product state needs one successor per letter ({n})")
        if len(self.dist) != len(self.accepting):
            raise ValueError("one distance row per accepting set")

    @property
    def name(self) -> str:
        """``{d1, d2} (G F (open_d1 & open_d2), ...)`` (for messages)."""
        return _component_name(self.doors, self.conjuncts)

    def letter(self, i: int) -> frozenset[str]:
        """The doors open in letter ``i``."""
        return frozenset(d for j, d in enumerate(self.doors) if i >> j & 1)

    def index(self, open_doors: Iterable[str]) -> int:
        """The letter of the component's doors in ``open_doors``."""
        s = open_doors if isinstance(open_doors, (set, frozenset)) else set(open_doors)
        return sum(1 << j for j, d in enumerate(self.doors) if d in s)


def _component_name(doors: Sequence[str], conjuncts: Sequence[Formula]) -> str:
    conj = ", ".join(to_str(c, "ltl") for c in conjuncts[:4])
    if len(conjuncts) > 4:
        conj += ", ..."
    return f"{{{', '.join(doors)}}} ({conj})"


def _door_atoms(doors: Iterable[str]) -> dict[str, str]:
    return {open_atom(d): d for d in doors}


def _all_conjuncts(assumptions: Sequence) -> list[Formula]:
    return list(dict.fromkeys(c for a in assumptions for c in a.conjuncts))


def undriven_conjuncts(doors: Iterable[str], assumptions: Sequence) -> tuple[Formula, ...]:
    """The assumption conjuncts that read atoms other than the doors' ``open_*`` atoms.

    Parameters
    ----------
    doors : iterable of str
        The world's doors.
    assumptions : sequence of ResolvedAssumption
        The spec's assumptions.

    Returns
    -------
    tuple of Formula
        In order of appearance, without repeats.
    """
    atoms = _door_atoms(doors)
    return tuple(c for c in _all_conjuncts(assumptions) if not A.atoms_of(c) <= atoms.keys())


def driven_components(doors: Iterable[str], assumptions: Sequence, *,
                      max_doors: int = MAX_COMPONENT_DOORS,
                      max_transitions: int = MAX_COMPONENT_TRANSITIONS, commit: int = 6
                      ) -> tuple[DrivenComponent, ...]:
    """The components of the assumption conjuncts over door atoms only, with their products.

    Conjuncts sharing a door are in one component. A door that occurs only in conjuncts over
    other atoms gets the conjunct ``G F open(d)``; with no assumptions at all every door does.

    Parameters
    ----------
    doors : iterable of str
        The world's doors.
    assumptions : sequence of ResolvedAssumption
        The spec's assumptions (their ``conjuncts`` are read).
    max_doors, max_transitions : int
        Limits per component on its doors and on its product transitions.
    commit : int
        Steps after which a component with conjuncts beyond DBA (persistence) commits to
        the behaviour that satisfies them (:mod:`hrspec.controller.general_env`).

    Returns
    -------
    tuple of DrivenComponent
        Ordered by their first door; conjuncts without atoms form a component without doors.

    Raises
    ------
    LimitExceededError
        If a component exceeds a limit (the message names it).
    HrspecError
        If no infinite door behaviour satisfies a component's conjuncts, or a conjunct has no
        deterministic Büchi automaton (:class:`~hrspec.errors.UnsupportedFormulaError`).
    """
    doors = tuple(sorted(set(doors)))
    atoms = _door_atoms(doors)
    conjuncts = _all_conjuncts(assumptions)
    driven = [c for c in conjuncts if A.atoms_of(c) <= atoms.keys() and c != A.TRUE]
    if not assumptions:
        driven = [A.always(A.eventually(A.atom(open_atom(d)))) for d in doors]
    else:
        seen = {atoms[a] for c in driven for a in A.atoms_of(c)}
        mentioned = {atoms[a] for c in conjuncts for a in A.atoms_of(c) if a in atoms}
        driven += [A.always(A.eventually(A.atom(open_atom(d))))
                   for d in doors if d in mentioned and d not in seen]
    # union-find over doors
    parent = {d: d for d in doors}

    def find(d: str) -> str:
        while parent[d] != d:
            parent[d] = parent[parent[d]]
            d = parent[d]
        return d

    for c in driven:
        ds = sorted(atoms[a] for a in A.atoms_of(c))
        for d in ds[1:]:
            parent[find(d)] = find(ds[0])
    groups: dict[str | None, list[Formula]] = {}
    for c in driven:
        ds = [atoms[a] for a in A.atoms_of(c)]
        groups.setdefault(find(ds[0]) if ds else None, []).append(c)
    members: dict[str, list[str]] = {}
    for d in doors:
        members.setdefault(find(d), []).append(d)
    out = []
    for root, cs in groups.items():
        comp_doors = tuple(members[root]) if root is not None else ()
        out.append(_build_component(comp_doors, tuple(cs), max_doors, max_transitions, commit))
    out.sort(key=lambda c: (c.doors[:1], c.doors))
    return tuple(out)


def _build_component(doors: tuple[str, ...], conjuncts: tuple[Formula, ...], max_doors: int,
                     max_transitions: int, commit: int = 6) -> DrivenComponent:
    from hrspec.controller.general_env import general_product
    from hrspec.translators.ltl2dba import ltl_to_dba
    from hrspec.world.general_aa import is_recurrence

    name = _component_name(doors, conjuncts)
    if len(doors) > max_doors:
        raise LimitExceededError(f"the environment's assumption component {name} has "
                                 f"{len(doors)} doors (limit {max_doors}): its 2^{len(doors)} "
                                 f"letters are too many to enumerate")
    if not all(is_recurrence(c) for c in conjuncts):  # persistence: commit after some steps
        rows, acc, region = general_product(doors, conjuncts, commit, max_transitions, name,
                                            _generalised_buchi_region)
        return DrivenComponent(doors, conjuncts, rows, acc, region,
                               tuple(_distances(rows, region, a) for a in acc))
    dbas = []
    for c in conjuncts:
        try:
            dbas.append(ltl_to_dba(c))
        except HrspecError as exc:
            raise type(exc)(f"the environment cannot follow the assumption conjunct "
                            f"{to_str(c, 'ltl')}: {exc}") from exc
    letters = [frozenset(open_atom(d) for j, d in enumerate(doors) if i >> j & 1)
               for i in range(1 << len(doors))]
    states, trans = product_states(dbas, letters, max_transitions, name)
    accepting = tuple(frozenset(s for s, q in enumerate(states) if q[i] in a.accepting)
                      for i, a in enumerate(dbas))
    winning = _generalised_buchi_region(trans, accepting)
    if 0 not in winning:
        raise HrspecError(f"the environment cannot satisfy the assumption component {name}: "
                          f"no infinite door behaviour satisfies it")
    dist = tuple(_distances(trans, winning, acc) for acc in accepting)
    return DrivenComponent(doors, conjuncts, tuple(map(tuple, trans)), accepting, winning, dist)


def product_states(automata: list, letters: list, max_transitions: int, name: str
                   ) -> tuple[list[tuple], list[list[int]]]:
    """The reachable product states of ``automata`` (tuples of their states, the initial one
    first, in breadth-first order) and each one's successor per letter of ``letters``.

    Raises
    ------
    LimitExceededError
        Beyond ``max_transitions`` transitions (``name`` names the component)."""
    start = tuple(a.initial for a in automata)
    number = {start: 0}
    states = [start]
    trans: list[list[int]] = []
    todo = deque([0])
    while todo:
        q = states[todo.popleft()]
        row = []
        for letter in letters:
            t = tuple(a.step(qi, letter) for a, qi in zip(automata, q))
            n = number.get(t)
            if n is None:
                n = number[t] = len(states)
                states.append(t)
                todo.append(n)
            row.append(n)
        trans.append(row)
        if len(trans) * len(letters) > max_transitions:
            raise LimitExceededError(f"the environment's assumption component {name} needs "
                                     f"more than {max_transitions} product transitions")
    return states, trans


def _generalised_buchi_region(trans: Sequence[Sequence[int]],
                              accepting: Sequence[frozenset[int]]) -> frozenset[int]:
    """States with a path to a cycle (a nontrivial SCC) meeting every accepting set."""
    n = len(trans)
    succ = [sorted(set(row)) for row in trans]
    # iterative Tarjan
    index = [-1] * n
    low = [0] * n
    on = [False] * n
    stack: list[int] = []
    comp = [-1] * n
    sccs: list[list[int]] = []
    counter = 0
    for root in range(n):
        if index[root] != -1:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on[v] = True
            if i < len(succ[v]):
                work.append((v, i + 1))
                w = succ[v][i]
                if index[w] == -1:
                    work.append((w, 0))
                elif on[w]:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                members = []
                while True:
                    w = stack.pop()
                    on[w] = False
                    comp[w] = len(sccs)
                    members.append(w)
                    if w == v:
                        break
                sccs.append(members)
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
    good: set[int] = set()
    for members in sccs:
        ms = set(members)
        nontrivial = len(members) > 1 or members[0] in succ[members[0]]
        if nontrivial and all(ms & acc for acc in accepting):
            good |= ms
    pred: list[list[int]] = [[] for _ in range(n)]
    for v in range(n):
        for w in succ[v]:
            pred[w].append(v)
    region = set(good)
    todo = deque(good)
    while todo:
        w = todo.popleft()
        for v in pred[w]:
            if v not in region:
                region.add(v)
                todo.append(v)
    return frozenset(region)


def _distances(trans: Sequence[Sequence[int]], winning: frozenset[int],
               acc: frozenset[int]) -> tuple[int, ...]:
    """Fewest letters inside ``winning`` to a state of ``acc`` (0 inside it, -1 outside
    ``winning``)."""
    n = len(trans)
    pred: list[list[int]] = [[] for _ in range(n)]
    for v in winning:
        for w in set(trans[v]):
            if w in winning:
                pred[w].append(v)
    dist = [-1] * n
    todo: deque[int] = deque()
    for s in sorted(acc & winning):
        dist[s] = 0
        todo.append(s)
    while todo:
        w = todo.popleft()
        for v in pred[w]:
            if dist[v] == -1:
                dist[v] = dist[w] + 1
                todo.append(v)
    return tuple(dist)


# ====================================================================== driven environments


class _DrivenEnv(Environment):
    """Common machinery of :class:`RandomEnv` and :class:`AdmissibleEnv`."""

    def __init__(self, doors: Iterable[str], seed: int, bound: int, assumptions: Sequence
                 ) -> None:
        if bound < 0:
            raise HrspecError(f"bound must be at least 0, not {bound}")
        self.doors = tuple(sorted(set(doors)))
        self.bound = bound
        self.rng = random.Random(seed)
        self.components = driven_components(self.doors, assumptions, commit=bound)
        covered = {d for c in self.components for d in c.doors}
        #: doors no conjunct constrains
        self.free = tuple(d for d in self.doors if d not in covered)
        #: per component: the moves inside the winning region of each state, the letters as
        #: door sets, the conjuncts accepting in each state
        self._tables = [
            (tuple(tuple(i for i, t in enumerate(row) if t in c.winning) for row in c.trans),
             tuple(c.letter(i) for i in range(1 << len(c.doors))),
             tuple(tuple(k for k, acc in enumerate(c.accepting) if s in acc)
                   for s in range(len(c.trans))))
            for c in self.components]
        self.state = [0] * len(self.components)
        self.deadline = [self._first_deadlines(c) for c in self.components]
        self.committed: list[int | None] = [None] * len(self.components)
        self.time = 0
        self.current: frozenset[str] = self._choose(self._proposal_initial(), 0)
        self._x0 = self.current
        #: x(0), x(1), ... as given so far
        self._played = [self.current]

    # subclasses
    def _first_deadlines(self, comp: DrivenComponent) -> list[int]:
        raise NotImplementedError  # pragma: no cover

    def _proposal_initial(self) -> frozenset[str] | None:
        raise NotImplementedError  # pragma: no cover

    def _proposal(self) -> frozenset[str] | None:
        raise NotImplementedError  # pragma: no cover

    def _pick(self, ci: int, cands: Sequence[int], proposal: frozenset[str] | None,
              state: int) -> int:
        """The letter component ``ci`` plays in ``state`` among ``cands`` (two or more)."""
        raise NotImplementedError  # pragma: no cover

    def _free_letter(self, proposal: frozenset[str] | None) -> set[str]:
        raise NotImplementedError  # pragma: no cover

    # interface
    def initial(self) -> frozenset[str]:
        """x(0), chosen when the environment was made."""
        return self._x0

    def next(self, k: int) -> frozenset[str]:
        """x(k+1); the environment must be asked for k = 0, 1, 2, ... in turn."""
        if k != self.time:
            raise HrspecError(f"the {type(self).__name__} environment is at step {self.time} "
                              f"and cannot give x({k + 1}): ask for every step in turn")
        self.current = self._choose(self._proposal(), k + 1)
        self.time = k + 1
        self._played.append(self.current)
        return self.current

    def _choose(self, proposal: frozenset[str] | None, t: int) -> frozenset[str]:
        """Every component's letter of time t (advancing its product state)."""
        out = self._free_letter(proposal)
        for ci, comp in enumerate(self.components):
            moves, letters, accepted = self._tables[ci]
            s = self.state[ci]
            row = comp.trans[s]
            deadline = self.deadline[ci]
            cands: Sequence[int] = moves[s]
            if self.committed[ci] is None:
                slack = [d - t for d in deadline]
                ok = [i for i in cands
                      if all(dist[row[i]] <= sl for dist, sl in zip(comp.dist, slack))]
                if not ok:
                    need = [sl - dist[s] for dist, sl in zip(comp.dist, slack)]
                    self.committed[ci] = need.index(min(need))
                else:
                    cands = ok
            c0 = self.committed[ci]
            if c0 is not None:
                dist = comp.dist[c0]
                best = min(dist[row[i]] for i in cands)
                cands = [i for i in cands if dist[row[i]] == best]
            i = cands[0] if len(cands) == 1 else self._pick(ci, cands, proposal, s)
            s = self.state[ci] = row[i]
            for c in accepted[s]:
                deadline[c] = t + self.bound + 1
                if self.committed[ci] == c:
                    self.committed[ci] = None
            out |= letters[i]
        return frozenset(out)


def _hamming(a: int, b: int) -> int:
    return (a ^ b).bit_count()


class RandomEnv(_DrivenEnv):
    """Doors toggle with probability ``p`` per step, among the moves the assumption allows.

    Each step every door proposes to toggle with probability ``p``; a component takes the
    proposal if it keeps the assumption satisfiable and every conjunct within its deadline
    (``bound + 1`` steps after its last acceptance), else the allowed letter nearest to it
    (fewest doors different, ties at random); a conjunct past its deadline is driven along a
    shortest path to acceptance. Unconstrained doors toggle freely. Without assumptions every
    door is ``G F open(d)``: none stays closed longer than ``bound`` steps.
    """

    def __init__(self, doors: Iterable[str], seed: int = 0, p: float = 0.25, bound: int = 6,
                 assumptions: Sequence = ()) -> None:
        if not 0.0 <= p <= 1.0:
            raise HrspecError(f"toggle probability must be in [0, 1], not {p}")
        self.p = p
        super().__init__(doors, seed, bound, assumptions)

    def _first_deadlines(self, comp: DrivenComponent) -> list[int]:
        return [self.bound + 1] * len(comp.accepting)

    def _proposal_initial(self) -> frozenset[str]:
        return frozenset(self.doors)

    def _proposal(self) -> frozenset[str]:
        now = set(self.current)
        for d in self.doors:  # one draw per door, in door order
            if self.rng.random() < self.p:
                now.symmetric_difference_update({d})
        return frozenset(now)

    def _free_letter(self, proposal: frozenset[str] | None) -> set[str]:
        assert proposal is not None
        return {d for d in self.free if d in proposal}

    def _pick(self, ci: int, cands: Sequence[int], proposal: frozenset[str] | None,
              state: int) -> int:
        assert proposal is not None
        want = self.components[ci].index(proposal)
        if want in cands:
            return want
        best = min(_hamming(i, want) for i in cands)
        near = [i for i in cands if _hamming(i, want) == best]
        return near[0] if len(near) == 1 else self.rng.choice(near)


class AdmissibleEnv(_DrivenEnv):
    """Adversarial inside the assumption.

    Never plays a move after which the assumption can no longer hold; among the others it
    opens as few doors as possible and delays every conjunct's acceptance until its deadline,
    then takes a shortest path to it. The first deadline of each conjunct is phase shifted by
    the seed (somewhere in the first ``bound + 1`` steps), later ones come ``bound + 1`` steps
    after each acceptance. For ``G F open(d)``: every door is closed except one step in every
    ``bound + 1``. Unconstrained doors stay closed. No random choice is made after the phases,
    so the environment's future is known (:meth:`continuation`).
    """

    def __init__(self, doors: Iterable[str], seed: int = 0, bound: int = 6,
                 assumptions: Sequence = ()) -> None:
        super().__init__(doors, seed, bound, assumptions)

    def _first_deadlines(self, comp: DrivenComponent) -> list[int]:
        period = self.bound + 1
        return [(-self.rng.randrange(period)) % period + 1 for _ in comp.accepting]

    def _proposal_initial(self) -> None:
        return None

    def _proposal(self) -> None:
        return None

    def _free_letter(self, proposal: frozenset[str] | None) -> set[str]:
        return set()

    def _pick(self, ci: int, cands: Sequence[int], proposal: frozenset[str] | None,
              state: int) -> int:
        row = self.components[ci].trans[state]
        accepted = self._tables[ci][2]
        return min(cands, key=lambda i: (i.bit_count(), len(accepted[row[i]]), i))

    def _clone(self) -> AdmissibleEnv:
        """A copy with its own play state (the components are shared)."""
        sim = copy.copy(self)
        sim.rng = random.Random()
        sim.rng.setstate(self.rng.getstate())
        sim.state = list(self.state)
        sim.deadline = [list(d) for d in self.deadline]
        sim.committed = list(self.committed)
        sim._played = []
        return sim

    def snapshot(self) -> tuple:
        """The play state its next letters depend on (besides its random generator):
        component states, deadlines relative to now, and commitments."""
        t = self.time
        return (tuple(self.state), tuple(tuple(d - t for d in ds) for ds in self.deadline),
                tuple(self.committed))

    def continuation(self, n: int) -> Lasso | None:
        """x(n+1), ... as a lasso: the letters already given after ``n`` (a controller that
        stops at a step does not record that step's letter), then those of a copy played on
        until its state repeats."""
        if n < -1 or n - self.time > MAX_CONTINUATION:
            return None
        sim = self._clone()
        while sim.time < n:
            sim.next(sim.time)
        given = tuple(self._played[n + 1:])
        seen = {sim.snapshot(): 0}
        letters: list[frozenset[str]] = []
        while len(letters) < MAX_CONTINUATION:
            letters.append(sim.next(sim.time))
            key = sim.snapshot()
            if key in seen:
                start = seen[key]
                return given + tuple(letters[:start]), tuple(letters[start:])
            seen[key] = len(letters)
        return None


# ====================================================================== rule-breaking


class SpitefulEnv(Environment):
    """The doors in ``closed`` (default: all) never open; the others stay open."""

    def __init__(self, doors: Iterable[str], closed: Iterable[str] | None = None) -> None:
        self.doors = tuple(sorted(doors))
        self.closed = frozenset(self.doors if closed is None else closed)

    def initial(self) -> frozenset[str]:
        return frozenset(self.doors) - self.closed

    def next(self, k: int) -> frozenset[str]:
        return frozenset(self.doors) - self.closed

    def continuation(self, n: int) -> Lasso:
        """The same doors open forever."""
        return (), (frozenset(self.doors) - self.closed,)


@dataclass(frozen=True, slots=True)
class ScriptEvent:
    """Door ``door`` is open (``open=True``) or closed for every step in ``first..last``."""

    door: str
    open: bool
    first: int
    last: int

    def __post_init__(self) -> None:
        if self.first < 0 or self.last < self.first:
            raise HrspecError(f"bad step range {self.first}..{self.last} for door {self.door}")


class ScriptEnv(Environment):
    """Scripted door states: later events override earlier ones; unscripted doors are open."""

    def __init__(self, doors: Iterable[str], events: Sequence[ScriptEvent]) -> None:
        self.doors = tuple(sorted(doors))
        unknown = sorted({e.door for e in events} - set(self.doors))
        if unknown:
            raise HrspecError(f"script names unknown door(s) {', '.join(unknown)}; "
                              f"doors: {', '.join(self.doors) or '(none)'}")
        self.events = tuple(events)

    def _state(self, k: int) -> frozenset[str]:
        state = set(self.doors)
        for e in self.events:
            if e.first <= k <= e.last:
                (state.add if e.open else state.discard)(e.door)
        return frozenset(state)

    def initial(self) -> frozenset[str]:
        return self._state(0)

    def next(self, k: int) -> frozenset[str]:
        return self._state(k + 1)

    def continuation(self, n: int) -> Lasso | None:
        """The scripted steps after ``n``, then the doors as after the last event forever
        (unscripted doors open; an event lasting to :data:`FOREVER` or beyond never ends).
        None if the script changes doors for more than :data:`MAX_CONTINUATION` steps."""
        last = max((e.first if e.last >= FOREVER else e.last for e in self.events), default=-1)
        if last - n > MAX_CONTINUATION:
            return None
        return tuple(self._state(k) for k in range(n + 1, last + 1)), (self._state(last + 1),)


def script_event(action: str, door: str, start: int | None = None,
                 end: int | None = None) -> ScriptEvent:
    """The event of one ``env`` line: ``open|close DOOR`` for the whole run (no range),
    ``during A..B`` for steps A to B (both included), ``at K`` for step K alone.

    Shared by scenarios (``env`` lines of a ``.hrs`` spec) and ``--env script:FILE``.
    """
    if action not in ("open", "close"):
        raise HrspecError(f"an env line opens or closes a door, not {action!r}")
    if (start is None) != (end is None):
        raise HrspecError("a step range needs both ends")
    if start is None:
        return ScriptEvent(door, action == "open", 0, FOREVER)
    return ScriptEvent(door, action == "open", start, end)  # type: ignore[arg-type]


_SCRIPT_WORD = re.compile(r"[^\s;]+|;")
_SCRIPT_STEP = re.compile(r"^([0-9]{1,18})$")
_SCRIPT_RANGE = re.compile(r"^([0-9]{1,18})\.\.([0-9]{1,18})$")
_SCRIPT_DOOR = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*$")
_SCRIPT_FORM = "expected '[env] open|close DOOR [during A..B | at K]'"


def _script_line(raw: str, n: int, source: str) -> ScriptEvent | None:
    """The event of one script line, None for a blank or comment line."""
    from hrspec.errors import SpecSyntaxError

    code = re.split(r"#|//", raw, maxsplit=1)[0]
    words = [(m.group(), m.start() + 1) for m in _SCRIPT_WORD.finditer(code)]
    if not words:
        return None
    first = words[0][1]
    if words[-1][0] == ";":
        words.pop()
    if words and words[0][0] == "env":
        words.pop(0)
    text = [w for w, _ in words]
    if not (len(text) in (2, 4) and text[0] in ("open", "close") and _SCRIPT_DOOR.match(text[1])
            and (len(text) == 2 or text[2] in ("during", "at"))):
        raise SpecSyntaxError(_SCRIPT_FORM, source=source, line=n, column=first)
    if len(text) == 2:
        return script_event(text[0], text[1])
    value, column = words[3]
    m = (_SCRIPT_STEP if text[2] == "at" else _SCRIPT_RANGE).match(value)
    if not m:
        message = ("a step must be a whole number K" if text[2] == "at"
                   else "step range must be two whole numbers A..B")
        message += " (of at most 18 digits)"
        raise SpecSyntaxError(message, source=source, line=n, column=column)
    a, b = int(m.group(1)), int(m.group(m.lastindex or 1))
    if b < a:
        raise SpecSyntaxError(f"empty step range {a}..{b}", source=source, line=n, column=column,
                              hint="write A..B with A <= B")
    return script_event(text[0], text[1], a, b)


def parse_script(text: str, source: str = "<script>") -> list[ScriptEvent]:
    """The events of a door script, one per line, as a scenario's ``env`` lines read:
    ``[env] open|close DOOR [during A..B | at K] [;]`` (no range: the whole run); ``#`` and
    ``//`` start comments, blank lines are skipped, later lines override earlier ones.

    Raises
    ------
    SpecSyntaxError
        ``source:line:column: message`` for a line of another form.
    """
    events = []
    for n, raw in enumerate(text.splitlines(), 1):
        event = _script_line(raw, n, source)
        if event is not None:
            events.append(event)
    return events


def make_environment(kind: str, doors: Iterable[str], seed: int = 0,
                     script: Sequence[ScriptEvent] = (), assumptions: Sequence = (), *,
                     bound: int = 6) -> Environment:
    """An environment by CLI name: ``random``, ``admissible``, ``spiteful`` or ``script``.

    Parameters
    ----------
    kind : str
        The environment's name.
    doors : iterable of str
        The world's doors.
    seed : int
        Seed of the random choices (``random``) or of the phases (``admissible``).
    script : sequence of ScriptEvent
        The events of ``script``.
    assumptions : sequence of ResolvedAssumption
        The spec's assumptions, followed by ``random`` and ``admissible`` (empty: every door
        ``G F open(d)``); ``spiteful`` and ``script`` ignore them.
    bound : int
        Steps a driven conjunct may go without acceptance before it is driven to it.

    Raises
    ------
    HrspecError
        For an unknown ``kind``, or when the assumption cannot be followed (see
        :func:`driven_components`).
    """
    doors = tuple(doors)
    if kind == "random":
        return RandomEnv(doors, seed, bound=bound, assumptions=assumptions)
    if kind == "admissible":
        return AdmissibleEnv(doors, seed, bound=bound, assumptions=assumptions)
    if kind == "spiteful":
        return SpitefulEnv(doors)
    if kind == "script":
        return ScriptEnv(doors, script)
    raise HrspecError(f"unknown environment {kind!r}; choose random, admissible, spiteful or script:FILE")
