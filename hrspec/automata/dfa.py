"""Symbolic deterministic automata: DFA (finite words) and DBA (Büchi, infinite words).

A letter is the set of atoms that are true. Each state has a tuple of ``(target, guard)``
edges whose guards (BDDs over ``atoms`` in the shared manager) are pairwise disjoint and
cover every letter: the automaton is complete and deterministic.  The edges are either a
tuple of such rows or a :class:`hrspec.automata.diagram.DiagramEdges` (all transitions as
one shared decision diagram, rows built on demand), which the constructions of this
package produce.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Self

from hrspec.automata.bdd import Guard, cube_literals, declare, manager, var
from hrspec.automata.diagram import Diagram, DiagramEdges, from_rows

__all__ = ["SymbolicAutomaton", "DFA", "DBA", "Letter", "Row", "Edges"]

Letter = frozenset[str]
#: The edges of one state: ``(target, guard)`` pairs sorted by target.
Row = tuple[tuple[int, Guard], ...]
#: The edges of every state: a tuple of rows or a :class:`~hrspec.automata.diagram.DiagramEdges`.
Edges = Sequence[Row]
# an edge as SymbolicAutomaton.step reads it: (target, positive atoms, negative atoms, None)
# for a conjunction of literals, (target, no atoms, no atoms, guard) for any other guard
_RowEntry = tuple[int, frozenset[str], frozenset[str], Guard | None]
_NO_ATOMS: frozenset[str] = frozenset()


@dataclass(frozen=True, slots=True)
class SymbolicAutomaton:
    """Complete deterministic automaton with BDD guards.

    Parameters
    ----------
    atoms : tuple of str
        The atoms the guards may read, sorted, without repetition.
    initial : int
        The initial state; states are ``0 .. len(edges) - 1``.
    accepting : frozenset of int
        Accepting states (final states of a DFA, Büchi states of a DBA).
    edges : tuple or DiagramEdges
        ``edges[q]`` is a tuple of ``(target, guard)`` pairs, one per target, sorted by
        target.
    label : str
        What the automaton stands for (usually the formula), for output.
    """

    kind: ClassVar[str] = "automaton"

    atoms: tuple[str, ...]
    initial: int
    accepting: frozenset[int]
    edges: Edges
    label: str = ""
    # memos of values derived from the fields above, set by _start_memos
    _diagram: Diagram | None = field(init=False, compare=False, repr=False)
    _atom_set: frozenset[str] = field(init=False, compare=False, repr=False)
    _rows: dict[int, list[_RowEntry]] = field(init=False, compare=False, repr=False)
    _steps: dict[tuple[int, frozenset[str]], int] = field(init=False, compare=False, repr=False)
    _co_reachable: frozenset[int] | None = field(init=False, compare=False, repr=False)

    @classmethod
    def unchecked(cls, atoms: tuple[str, ...], initial: int, accepting: frozenset[int],
                  edges: Edges, label: str = "") -> Self:
        """An automaton built without validating it (for constructions that are complete and
        deterministic by design); equal to ``cls(atoms, initial, accepting, edges, label)``."""
        obj = object.__new__(cls)
        object.__setattr__(obj, "atoms", atoms)
        object.__setattr__(obj, "initial", initial)
        object.__setattr__(obj, "accepting", accepting)
        object.__setattr__(obj, "edges", edges)
        object.__setattr__(obj, "label", label)
        obj._start_memos()
        return obj

    def _start_memos(self) -> None:
        """Empty memos: nothing derived yet."""
        object.__setattr__(self, "_diagram", None)
        object.__setattr__(self, "_atom_set", frozenset(self.atoms))
        object.__setattr__(self, "_rows", {})
        object.__setattr__(self, "_steps", {})
        object.__setattr__(self, "_co_reachable", None)

    def __post_init__(self) -> None:
        self._start_memos()
        n = len(self.edges)
        if n == 0:
            raise ValueError("an automaton needs at least one state")
        if list(self.atoms) != sorted(set(self.atoms)):
            raise ValueError("atoms must be sorted and distinct")
        if not 0 <= self.initial < n:
            raise ValueError(f"initial state {self.initial} out of range 0..{n - 1}")
        bad = [q for q in self.accepting if not 0 <= q < n]
        if bad:
            raise ValueError(f"accepting state {bad[0]} out of range 0..{n - 1}")
        if isinstance(self.edges, DiagramEdges):
            # a diagram is complete, deterministic and over its atoms by construction
            if sorted(self.edges.diagram.atoms) != list(self.atoms):
                raise ValueError("the diagram's atoms differ from the automaton's")
            return
        bdd = manager()
        atoms = set(self.atoms)
        for q, out in enumerate(self.edges):
            seen = bdd.false
            for target, guard in out:
                if not 0 <= target < n:
                    raise ValueError(f"state {q}: target {target} out of range")
                if guard == bdd.false:
                    raise ValueError(f"state {q}: edge to {target} has an unsatisfiable guard")
                if (seen & guard) != bdd.false:
                    raise ValueError(f"state {q}: guards overlap (not deterministic)")
                seen |= guard
            if seen != bdd.true:
                raise ValueError(f"state {q}: guards do not cover every letter (not complete)")
            for _, guard in out:
                extra = bdd.support(guard) - atoms
                if extra:
                    raise ValueError(f"state {q}: guard reads atoms {sorted(extra)} not in atoms")

    @property
    def num_states(self) -> int:
        return len(self.edges)

    @property
    def num_edges(self) -> int:
        if isinstance(self.edges, DiagramEdges):
            d = self.edges.diagram
            return sum(len(d.targets(q)) for q in range(d.num_states))
        return sum(len(out) for out in self.edges)

    @property
    def diagram(self) -> Diagram:
        """All transitions as one shared decision diagram (built once from the rows when
        the edges are a tuple)."""
        if isinstance(self.edges, DiagramEdges):
            return self.edges.diagram
        d = self._diagram
        if d is None:
            # the shared manager's variable order (kept good by its reordering) as levels
            declare(self.atoms)
            bdd = manager()
            order = tuple(sorted(self.atoms, key=bdd.level_of_var))
            d = from_rows(order, self.edges)
            object.__setattr__(self, "_diagram", d)
        return d

    def step(self, state: int, letter: Iterable[str]) -> int:
        """The successor of ``state`` on ``letter`` (atoms outside ``self.atoms`` are ignored)."""
        if isinstance(self.edges, DiagramEdges):
            return self.edges.diagram.step(state, letter)
        seen = letter if isinstance(letter, frozenset) else frozenset(letter)
        key = (state, seen & self._atom_set)
        cache = self._steps
        cached = cache.get(key)
        if cached is not None:
            return cached
        true = key[1]
        for target, pos, neg, guard in self._row(state):  # noqa: B007 - read after break
            if guard is None:
                if pos <= true and not neg & true:
                    break
            elif self._holds(guard, true):
                break
        else:  # pragma: no cover
            raise AssertionError("complete automaton has no successor")
        cache[key] = target
        return target

    def _row(self, state: int) -> list[_RowEntry]:
        """``edges[state]`` as ``(target, pos, neg, guard)``: a guard that is a conjunction of
        literals as its positive and negative atoms (``guard`` None), else no atoms and the
        guard itself."""
        rows = self._rows
        row = rows.get(state)
        if row is None:
            row = rows[state] = []
            for target, guard in self.edges[state]:
                lits = cube_literals(guard)
                if lits is None:
                    row.append((target, _NO_ATOMS, _NO_ATOMS, guard))
                else:
                    row.append((target, *lits, None))
        return row

    def _holds(self, guard: Guard, true: frozenset[str]) -> bool:
        bdd = manager()
        return bdd.let({a: (a in true) for a in self.atoms}, guard) == bdd.true

    def run(self, word: Sequence[Iterable[str]], state: int | None = None) -> int:
        """The state reached from ``state`` (default: initial) after reading ``word``."""
        q = self.initial if state is None else state
        for letter in word:
            q = self.step(q, letter)
        return q

    def co_reachable(self) -> frozenset[int]:
        """States from which an accepting state is reachable (for a DFA: a word leads into
        one iff it is a prefix of an accepted word)."""
        out = self._co_reachable
        if out is None:
            preds: dict[int, list[int]] = {q: [] for q in range(self.num_states)}
            for q, row in enumerate(self.edges):
                for t, _ in row:
                    preds[t].append(q)
            seen = set(self.accepting)
            stack = list(seen)
            while stack:
                for p in preds[stack.pop()]:
                    if p not in seen:
                        seen.add(p)
                        stack.append(p)
            out = frozenset(seen)
            object.__setattr__(self, "_co_reachable", out)
        return out

    def successors(self, state: int) -> tuple[int, ...]:
        """The targets of ``state``'s edges, increasing."""
        if isinstance(self.edges, DiagramEdges):
            return tuple(sorted(self.edges.diagram.targets(state)))
        return tuple(t for t, _ in self.edges[state])

    def guard(self, source: int, target: int) -> Guard:
        """The guard from ``source`` to ``target`` (``false`` when there is no edge)."""
        for t, g in self.edges[source]:
            if t == target:
                return g
        return manager().false

    # ------------------------------------------------------------------ notebook display
    def _repr_text(self) -> str:
        """A readable listing: kind, label, atoms, then one line per edge."""
        from hrspec.automata.guards import guard_to_str

        acc = ", ".join(map(str, sorted(self.accepting))) or "none"
        lines = [f"{self.kind.upper()} {self.label!r}: {self.num_states} states, "
                 f"{self.num_edges} edges, initial {self.initial}, accepting {acc}",
                 f"  atoms: {', '.join(self.atoms) or '(none)'}"]
        for q, out in enumerate(self.edges):
            mark = ("->" if q == self.initial else "  ") + ("*" if q in self.accepting else " ")
            for t, g in out:
                lines.append(f"  {mark}{q} --[{guard_to_str(g, self.atoms)}]--> {t}")
                mark = "   "
        return "\n".join(lines)

    def _repr_pretty_(self, p: Any, cycle: bool) -> None:  # p: IPython's pretty printer
        """IPython's text display (the picture is :func:`hrspec.render.to_svg`)."""
        p.text(self._repr_text())


@dataclass(frozen=True, slots=True)
class DFA(SymbolicAutomaton):
    """A complete deterministic finite automaton (docs/syntax.md convention: the initial
    state is accepting iff the empty word is accepted)."""

    kind: ClassVar[str] = "dfa"

    def accepts(self, word: Sequence[Iterable[str]]) -> bool:
        """Whether the finite word (a sequence of letters) is accepted."""
        return self.run(word) in self.accepting


@dataclass(frozen=True, slots=True)
class DBA(SymbolicAutomaton):
    """A complete deterministic Büchi automaton: a run is accepting when it visits
    ``accepting`` infinitely often."""

    kind: ClassVar[str] = "dba"

    def accepts_lasso(self, prefix: Sequence[Iterable[str]], loop: Sequence[Iterable[str]]) -> bool:
        """Whether the lasso word ``prefix · loop^ω`` (``loop`` non-empty) is accepted."""
        if not loop:
            raise ValueError("the loop of a lasso word must be non-empty")
        q = self.run(prefix)
        seen: dict[int, int] = {}
        visits: list[bool] = []
        while q not in seen:
            seen[q] = len(visits)
            hit = False
            for letter in loop:
                q = self.step(q, letter)
                hit = hit or q in self.accepting
            visits.append(hit)
        return any(visits[seen[q]:])


def literal(name: str, positive: bool = True) -> Guard:
    """The guard ``name`` or ``!name``."""
    v = var(name)
    return v if positive else ~v
