"""The hierarchical reactive game of a ``.hrs`` world, as the controller sees it.

Each local game G^l_ν of the world becomes an explicit turn-based arena (exits are absorbing
sinks) whose letters carry the world's atoms plus the context atom of
:mod:`hrspec.hierarchy.specs`; it is solved with :func:`hrspec.solver.assume_admissible.solve_assume_admissible` for the
context's task (``h^l``) or for φ·ψ_ν(ν') (``f^l_{νν'}``), under the assumption conjuncts
over the context's own variables. Solutions are cached by (layer, context, target, items
held at the local history's start).

Modelling choices (documented in ``docs/semantics.md``):

* above layer 0 the arena lets the system *stay* (no context change this step); a layer
  below that has no target yet in its context is then asked to stay inside;
* an upper strategy answers the context the layer below is heading for when that keeps it
  winning (``WorldStrategy.move(prefer=)``: committed requests);
* each local game is solved for :func:`hrspec.hierarchy.specs.local_spec` under the problem's
  task reading (``whole`` or ``prefix``);
* a local history's first letter is shared with the previous context and its environment
  part was restricted to that context (``exp:plPdm``); in the new arena its door atoms are
  read as the intersection with the new context's variables.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

from hrspec.automata.dfa import DBA, DFA
from hrspec.automata.ops import co_reachable
from hrspec.errors import HrspecError, LimitExceededError
from hrspec.hierarchy.plays import Layering
from hrspec.hierarchy.specs import check_semantics, context_atom
from hrspec.logic.ast import atoms_of
from hrspec.solver.aa_general import Assumption
from hrspec.solver.aa_genbuchi import solve_aa_genbuchi
from hrspec.solver.assume_admissible import AASolution, Memory, solve_assume_admissible
from hrspec.world.arenas import (AUTO_EXPLICIT_MOVES, GAMES, ExplicitVertices,
                                 MarkedVertices, Stay, accept_dba, assumed_doors,
                                 explicit_moves, held_atoms, local_arena, marked_arena,
                                 reduced_arena)
from hrspec.world.build import LoadedSpec, ResolvedTask
from hrspec.world.congruence import Congruence, congruence, room_congruences, state_map
from hrspec.world.compiled import CompiledSpec, compile_spec
from hrspec.world.general_aa import GeneralSolution, solve_general
from hrspec.world.layering import TOP_LAYER, WorldLayering, context_of, initial_state, post
from hrspec.world.local_games import WorldLocalGame, local_game
from hrspec.world.model import Pose, closed_atom, holding_atom, open_atom

_T = TypeVar("_T")

__all__ = ["CongruentStrategy", "WorldLayering", "WorldProblem", "WorldStrategy",
           "task_realizability"]


@dataclass(slots=True)
class WorldStrategy:
    """A solved local game, answering in the world's states (``LocalStrategy`` protocol).

    ``_seen`` and ``_read`` memo the strategy memory and task state of the history list of
    the last call, recognised by identity (``is``) and length; they hold the list, so its id
    is not reused. That is sound because a controller's layer history only grows by
    ``append`` and is otherwise replaced by a new list (which misses the memo).
    """

    layer: int
    context: str
    target: str | None
    solution: AASolution | GeneralSolution
    ids: dict
    states: dict
    graph: WorldLocalGame
    task: DFA | DBA  # a DBA for an (ltl) top task
    realizable: bool
    reason: str
    vertices: ExplicitVertices  # letters -> arena vertices
    semantics: str = "whole"
    cause: str = ""
    _env_atoms: frozenset = field(default_factory=frozenset)
    _memory: Memory | None = None
    _seen: tuple = ()
    _read: tuple = ()  # (history, letters read, task state): won() reads new letters only

    def _x(self, x: frozenset[str]) -> frozenset[str]:
        return frozenset(x) & self._env_atoms

    def _vertices(self, history: Sequence[tuple]) -> list[int] | None:
        vm = self.vertices
        out: list[int] = []
        v: int | None = None
        for x, y in history:
            x = self._x(x)
            if v is not None:
                path = vm.after_env(v, x)
                if path is None:
                    return None
                out.extend(path)
                v = vm.after_sys(path[-1], x, y)
            else:
                v = vm.start(x, y)
            if v is None:
                return None
            out.append(v)
        return out

    def _arena_vertex(self, mem) -> int:
        """The arena vertex of the product vertex of ``mem``."""
        return self.solution.strategy.game.base[mem.vertex]

    def _task_state(self, history: Sequence[tuple]) -> tuple[int, bool]:
        """The task DFA's state after the local history, and whether some non-empty prefix
        of it was accepted (new letters read only)."""
        g, task, read = self.graph, self.task, self._read
        if read and read[0] is history and read[1] <= len(history):
            start, q, met = read[1], read[2], read[3]
        else:
            start, q, met = 0, task.initial, False
        for x, y in history[start:]:
            q = task.step(q, g.label(self._x(x), y) | {context_atom(self._context_of(y))})
            met = met or q in task.accepting
        self._read = (history, len(history), q, met)
        return q, met

    def run_key(self, history: Sequence[tuple]) -> Hashable:
        """What the answers to future calls depend on besides the letters given then: the
        memory kept from the last move (when it was on ``history`` itself, growing) or else
        the whole history, and the task state after ``history``."""
        seen = self._seen
        same = bool(seen) and seen[0] is history
        memory = (self._memory, seen[3], len(history) - seen[1]) if same else tuple(history)
        return (id(self), memory, self._task_state(history))

    def won(self, history: Sequence[tuple]) -> bool:
        """Whether the local history meets the task (``Win``, ``equ:F:Win``): it is in the
        task (whole reading), or a non-empty prefix of it is (prefix reading)."""
        if isinstance(self.task, DBA):
            return False  # an infinite-word task is never won by a finite history
        q, met = self._task_state(history)
        return met if self.semantics == "prefix" else q in self.task.accepting

    def _context_of(self, y: Pose | str) -> str:
        if self.layer >= TOP_LAYER:
            return self.context
        return context_of(self.graph.world, self.layer, y)

    def _at(self, mem) -> Hashable:
        """The system state of the arena vertex of ``mem`` (a :class:`Stay` after a stay)."""
        return self.states[self.solution.strategy.game.base[mem.vertex]][2]

    def _memory_after(self, history: Sequence[tuple], step: int):
        """The strategy's memory after ``history``; above layer 0, steps without an event
        (the system stayed) since the previous call are replayed as stay moves."""
        st = self.solution.strategy
        last = self._seen
        if last and last[0] is history and step == last[2] + 1 and self._memory is not None:
            mem: Any = self._memory  # a Memory, or an ELMemory of a GeneralSolution
            x_prev = self._x(last[3])
            y = history[last[1] - 1][1]
            vm, here = self.vertices, self._arena_vertex(mem)
            if len(history) == last[1]:  # no event: the system stayed at y
                x, y2 = x_prev, Stay(y)
            elif len(history) == last[1] + 1:
                x, y2 = self._x(history[-1][0]), history[-1][1]
            else:
                x = None
            if x is not None:
                path = _known(vm.after_env(here, x))
                for w in path:
                    mem = st.advance(mem, w)
                return st.advance(mem, _known(vm.after_sys(path[-1], x, y2)))
        vertices = self._vertices(history)
        if vertices is None:
            return None
        return st.start(vertices)

    def alternatives(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1
                     ) -> tuple[Hashable, ...]:
        """The system's non-dominated moves (value not lowered) after ``history`` when the
        environment moved to ``x_new``, in name order (for ``--replan``)."""
        st = self.solution.strategy
        try:
            mem = self._memory_after(history, step)
            path = None if mem is None else self.vertices.after_env(
                self._arena_vertex(mem), self._x(x_new))
            if path is None:
                return ()
            for w in path:
                mem = st.advance(mem, w)
            p = mem.vertex
        except (KeyError, HrspecError):
            return ()
        game = self.solution.strategy.game
        out = [_state(self.states[w][2]) for w, q in game.moves[p].items()
               if q is not None and st.sys_value[q] >= st.sys_value[p]]
        return tuple(sorted(out, key=str))

    def _after_env(self, history: Sequence[tuple], x_new: frozenset[str], step: int):
        """``(memory after history, memory after the environment's move)``, or None for a
        history or move outside the solved game; sets ``realizable`` and ``cause``."""
        try:
            mem = self._memory_after(history, step)
            path = None if mem is None else self.vertices.after_env(
                self._arena_vertex(mem), self._x(x_new))
            if path is None:
                self.cause = "unrealizable"
                return None
            self._memory, self._seen = mem, (history, len(history), step, x_new)
            after = mem
            for w in path:
                after = self.solution.strategy.advance(after, w)
        except (KeyError, HrspecError):  # a history outside the solved game
            self._memory, self._seen = None, ()
            self.cause = "unrealizable"
            return None
        region = self.solution.env_region
        self.realizable = mem not in region
        self.cause = ("unrealizable" if not self.realizable else
                      "environment" if after in region else "")
        return mem, after

    def _successors(self, after: Memory):
        """``(state, product vertex)`` of every system move from ``after``."""
        game = self.solution.strategy.game
        return [(_state(self.states[w][2]), q) for w, q in game.moves[after.vertex].items()
                if q is not None]

    def _keeps(self, after: Memory, q: int) -> bool:
        """The system move from ``after`` into product vertex ``q`` keeps the strategy's
        value and its winning region (an AA-winning strategy may take it)."""
        st = self.solution.strategy
        return (st.sys_value[q] >= st.sys_value[after.vertex]
                and Memory(q, after.copy) not in self.solution.env_region)

    def move(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1,
             prefer: Hashable | None = None) -> Hashable | None:
        """The strategy's answer; also sets ``realizable`` to whether the strategy wins from
        this history (``Sol`` with the initial set {history}) and ``cause`` to why it has no
        move (``"unrealizable"``, ``"environment"``, ``"system"``; ``""`` when it has one or
        is done).

        ``prefer`` (above layer 0) is the context the layer below is heading for: the answer
        is ``prefer`` when that move keeps the strategy AA-winning, else "stay" when staying
        does, else the strategy's own move (a committed request: the layer below is not sent
        back and forth between equally good targets)."""
        y = history[-1][1]
        found = self._after_env(history, x_new, step)
        if found is None:
            return None
        _, after = found
        v = self.solution.strategy.choose(after)
        if v is None:
            if self.cause == "" and self.target == self.context and self.won(history) \
                    and not self.graph.is_exit(y):
                return self._wait(history, x_new, after)  # φ done; ψ_ν(ν) asks to stay inside
            if self.cause == "" and not self.won(history):
                self.cause = "system"
            return None
        if prefer is not None and self.layer > 0:
            moves = dict(self._successors(after))
            for choice in (prefer, y):
                if choice in moves and self._keeps(after, moves[choice]):
                    return choice
        return _state(self.states[v][2])

    def _wait(self, history: Sequence[tuple], x_new: frozenset[str], after: Memory):
        """The move while the task is met and the layer above asks to stay: at layer 0 under
        the whole reading a move whose letter keeps the task met (staying first); above
        layer 0 staying adds no letter to the local play."""
        y = history[-1][1]
        if self.layer > 0 or self.semantics == "prefix":
            return y
        g, task, q = self.graph, self.task, self._task_state(history)[0]
        options = [y] + [s for s, _ in self._successors(after) if s != y]
        for y2 in options:
            if g.is_exit(y2):
                continue
            label = g.label(self._x(x_new), y2) | {context_atom(self.context)}
            if task.step(q, label) in task.accepting:
                return y2
        self.cause = "system"
        return None

    def options(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1
                ) -> list[Hashable]:
        """Every system move after ``history`` and the environment's ``x_new`` that keeps
        the local play possibly winning (system value ≥ 0), best first: moves that keep the
        strategy's winning region and value, then by value; staying first among equals."""
        found = self._after_env(history, x_new, step)
        if found is None:
            return []
        _, after = found
        st = self.solution.strategy
        y = history[-1][1]
        ranked = sorted(((not self._keeps(after, q), -st.sys_value[q], s != y, i), s)
                        for i, (s, q) in enumerate(self._successors(after))
                        if st.sys_value[q] >= 0)
        return [s for _, s in ranked]


class CongruentStrategy:
    """The solved local game of a congruent context, read through the isomorphism
    (``LocalStrategy`` protocol): letters are mapped to the solved context, answers back.

    Parameters
    ----------
    base : WorldStrategy
        The solved context's strategy (its solution is shared, its memory is not).
    layer, context, target
        This context and target.
    states, atoms : dict
        This context's local states (cells at layer 0, rooms at layer 1) and atoms -> the
        solved context's (:func:`hrspec.world.congruence.state_map`).
    env_atoms : frozenset of str
        This context's env variables: an env state is read restricted to them (a local
        history's first letter still carries the previous context's doors).
    held : (frozenset of str, frozenset of str)
        Items held throughout this game and, in their place, throughout the solved one:
        items neither game can pick up or read (:meth:`WorldProblem.unread_items`), swapped
        in every letter (poses' items, observed ``holding_*`` atoms) both ways.
    back : dict, optional
        The inverse of ``states`` (computed when not given).
    """

    __slots__ = ("base", "layer", "context", "target", "states", "atoms", "env_atoms", "held",
                 "_held_atoms", "_back", "_src", "_mapped", "_xs", "_ys", "_yb")

    def __init__(self, base: WorldStrategy, layer: int, context: str, target: str | None,
                 states: dict, atoms: dict, env_atoms: frozenset[str],
                 held: tuple[frozenset[str], frozenset[str]] = (frozenset(), frozenset()),
                 back: dict | None = None) -> None:
        # staying inside and the own task share a class: the base answers as this target
        aim = base.context if target == context else None if target is None else base.target
        self.base = _retargeted(base, aim)
        self.layer, self.context, self.target = layer, context, target
        self.states, self.atoms, self.env_atoms = states, atoms, env_atoms
        self.held = held
        self._held_atoms = tuple(frozenset(map(holding_atom, h)) for h in held)
        self._back = {v: k for k, v in states.items()} if back is None else back
        self._src: Sequence | None = None
        self._mapped: list = []
        self._xs: dict = {}  # memoised maps of env states and local states, both ways
        self._ys: dict = {}
        self._yb: dict = {}

    @property
    def realizable(self) -> bool:
        return self.base.realizable

    @property
    def reason(self) -> str:
        return self.base.reason

    @property
    def cause(self) -> str:
        return self.base.cause

    @property
    def solution(self):
        return self.base.solution

    def _y(self, y, table: dict, memo: dict):
        out = memo.get(y)
        if out is None:
            if isinstance(y, Pose):
                src, dst = self.held if table is self.states else self.held[::-1]
                held = (y.held - src) | dst if (src or dst) and src <= y.held else y.held
                out = Pose(table[y.cell], held)
            else:
                out = table[y]
            memo[y] = out
        return out

    def _x(self, x: frozenset[str]) -> frozenset[str]:
        mx = self._xs.get(x)
        if mx is None:
            src, dst = self._held_atoms
            seen = x & self.env_atoms
            if (src or dst) and src <= seen:
                seen = (seen - src) | dst
            mx = self._xs[x] = frozenset(self.atoms.get(a, a) for a in seen)
        return mx

    def _letter(self, letter: tuple) -> tuple:
        x, y = letter
        return self._x(x), self._y(y, self.states, self._ys)

    def _history(self, history: Sequence[tuple]) -> list:
        """The mapped history; the same list while ``history`` grows (strategy memory).

        ``history`` is recognised by identity: sound for a list that only grows by
        ``append`` (a shorter or another list starts the mapping afresh)."""
        if history is not self._src or len(history) < len(self._mapped):
            self._src, self._mapped = history, []
        self._mapped.extend(map(self._letter, history[len(self._mapped):]))
        return self._mapped

    def run_key(self, history: Sequence[tuple]) -> Hashable:
        """The solved context's :meth:`WorldStrategy.run_key` of the mapped history."""
        return self.base.run_key(self._history(history))

    def won(self, history: Sequence[tuple]) -> bool:
        try:
            return self.base.won(self._history(history))
        except KeyError:  # a state outside this local game
            return False

    def move(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1,
             prefer: Hashable | None = None):
        try:
            mapped = None if prefer is None else self._y(prefer, self.states, self._ys)
        except KeyError:
            mapped = None
        try:
            v = self.base.move(self._history(history), self._x(x_new), step, mapped)
        except KeyError:
            return None
        return None if v is None else self._y(v, self._back, self._yb)

    def options(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1) -> list:
        try:
            out = self.base.options(self._history(history), self._x(x_new), step)
        except KeyError:
            return []
        return [self._y(v, self._back, self._yb) for v in out]

    def alternatives(self, history: Sequence[tuple], x_new: frozenset[str], step: int = -1
                     ) -> tuple[Hashable, ...]:
        try:
            out = self.base.alternatives(self._history(history), self._x(x_new), step)
        except KeyError:
            return ()
        return tuple(sorted((self._y(v, self._back, self._yb) for v in out), key=str))


def _retargeted(base: WorldStrategy, target: str | None) -> WorldStrategy:
    """``dataclasses.replace(base, target=target)`` with empty memos (``_memory``,
    ``_seen``, ``_read``), made without the generic replace."""
    return WorldStrategy(base.layer, base.context, target, base.solution, base.ids,
                         base.states, base.graph, base.task, base.realizable, base.reason,
                         base.vertices, base.semantics, base.cause, base._env_atoms)


#: :func:`~hrspec.logic.ast.atoms_of`, kept per formula (contexts share their formulas).
_atoms = functools.lru_cache(maxsize=65536)(atoms_of)


def _starts_and_exits(ids: dict, g) -> tuple[frozenset[int], list[int]]:
    """The environment vertices of an explicit arena's vertex map where a local play may
    start (inside states, not stay copies) and its exits, each in the map's order."""
    is_exit = _per_object(g.is_exit)
    starts, exits = [], []
    for (kind, _, y), v in ids.items():
        if kind == "env":
            if is_exit(y):
                exits.append(v)
            elif not isinstance(y, Stay):
                starts.append(v)
    return frozenset(starts), exits


def _per_object(fn: Callable[[Any], bool]) -> Callable[[Any], bool]:
    """``fn`` memoised per argument object (by id: for one pass over the keys of a vertex
    map, which keeps every argument alive; a state appears with many env states)."""
    memo: dict[int, bool] = {}

    def at(y: Any) -> bool:
        out = memo.get(id(y))
        if out is None:
            out = memo[id(y)] = fn(y)
        return out

    return at


class WorldProblem:
    """Local games, specifications and cached solutions of a loaded spec.

    Parameters
    ----------
    spec : LoadedSpec
        The checked spec.
    concept : str
        Solution concept for every local game (``"aa"`` by default).
    open_doors : iterable of str, optional
        Doors open at time 0 (default: all).
    share : bool
        Let congruent contexts share one solve (default True; ``solves`` counts the solves
        made, ``reused`` the strategies read from a congruent context's solve).
    semantics : {"whole", "prefix"}, optional
        How a task reads a local play (:mod:`hrspec.hierarchy.specs`); default the spec's own
        (``LoadedSpec.semantics``), else ``"whole"``.
    games : {"auto", "explicit", "reduced", "marked"}
        How the local games of rooms and floors are built: explicitly (every door state a
        vertex, ``2^doors`` environment moves at each; :func:`hrspec.world.arenas.local_arena`),
        reduced (door states quotiented by what the assumption, the moves and the task tell
        apart, one door chosen at a time; :func:`hrspec.world.arenas.reduced_arena`), marked
        (for concept ``aa`` under ``G F`` door conjuncts only, else reduced: every door chosen
        in turn, the conjuncts as marks, no automaton state;
        :func:`hrspec.world.arenas.marked_arena`), or (``"auto"``, default) explicitly while
        that game is small (:data:`hrspec.world.arenas.AUTO_EXPLICIT_MOVES`), else marked
        where it applies, else reduced. All give the same values and regions (AA-winning
        moves may differ where several are); the explicit games are the reference the tests
        compare with.
    compiled : CompiledSpec, optional
        The spec's automata (:func:`hrspec.world.compiled.compile_spec`; compiled here when
        None): every task automaton, assumption and local specification is read from it.
    """

    def __init__(self, spec: LoadedSpec, *, concept: str = "aa", open_doors=None,
                 share: bool = True, semantics: str | None = None,
                 games: str = "auto", compiled: CompiledSpec | None = None) -> None:
        if games not in GAMES:
            raise HrspecError(f"games must be one of {', '.join(GAMES)}, not {games!r}")
        if compiled is not None and not compiled.matches(spec):
            raise ValueError(f"the compiled automata are of spec {compiled.spec.name!r}, not "
                             f"of {spec.name!r}")
        self.games = games
        self.spec = spec
        self.compiled = compile_spec(spec) if compiled is None else compiled
        self.semantics = check_semantics(semantics or spec.semantics)
        self.world = spec.world
        self.concept = concept
        self.layering: Layering = WorldLayering(self.world)
        doors = self.world.doors if open_doors is None else open_doors
        x0 = frozenset(open_atom(d) for d in doors)
        self.initial = (x0, initial_state(self.world))
        self.cache: dict[tuple, WorldStrategy | CongruentStrategy] = {}
        self._arenas: dict[tuple, tuple] = {}
        self._unmarked: set[tuple[int, str]] = set()  # marked games that were unrealizable
        self._classes: dict[tuple, tuple[WorldStrategy, Congruence, frozenset[str]]] = {}
        self._congruences: dict[tuple, Congruence | None] = {}
        self._numbers: dict[tuple, int] = {}
        self._signatures: dict[tuple, int] = {}
        self._room_maps: dict[tuple[str, str], tuple[dict, dict, dict]] = {}
        self._unread: dict[tuple, frozenset[str]] = {}
        self._door_atoms = {a: d for d in self.world.doors for a in (open_atom(d), closed_atom(d))}
        self.share = share
        self.solves = 0
        self.reused = 0

    def _context_name(self, layer: int, context: Hashable) -> str:
        return self.world.name if layer >= TOP_LAYER else str(context)

    def strategy(self, layer: int, context: Hashable, target: Hashable | None,
                 start: tuple | None = None) -> WorldStrategy | CongruentStrategy:
        """``h^l`` / ``f^l_{νν'}``, solved from every start of the context, or with ``start``
        (the local history's first letter) from the starts holding the same items only:
        items are never dropped, so histories that start holding other items are in a part
        of the local game those plays never reach (solved when such a history comes).

        A context congruent to one already solved with a realizable result
        (:mod:`hrspec.world.congruence`) reuses that solution through the isomorphism."""
        ctx = self._context_name(layer, context)
        held = None if start is None else held_atoms(layer, *start)
        key = (layer, ctx, target, held)
        cached = self.cache.get(key)
        if cached is None:
            tgt = None if target is None else str(target)
            cached = self.cache[key] = self._strategy(layer, ctx, tgt, held)
        return cached

    def _strategy(self, layer: int, ctx: str, target: str | None,
                  held: frozenset[str] | None) -> WorldStrategy | CongruentStrategy:
        """A new solve, or the solve of a congruent context read through the isomorphism
        (held items the games neither pick up nor read swapped for the solved game's).
        Staying inside (target ``ctx``) is the game of the context's own task (target None):
        the same arena and local specification, so one class."""
        aim = None if target == ctx else target
        cong = self._congruence(layer, ctx, aim) if self.share else None
        if cong is None:
            return self._solve(layer, ctx, target, held)
        unread = self.unread_items(layer, ctx) if held is not None else frozenset()
        items = frozenset(i for i in unread if holding_atom(i) in held) if held else frozenset()
        seen = None if held is None else held - {holding_atom(i) for i in items}
        klass = (self._class_number(layer, ctx, aim, cong), seen)
        base = self._classes.get(klass)
        if base is not None:
            self.reused += 1
            states, atoms, back = self._maps(layer, ctx, cong, base[0].context, base[1])
            return CongruentStrategy(base[0], layer, ctx, target, states, atoms,
                                     self._env_atoms(layer, ctx), (items, base[2]), back)
        solved = self._solve(layer, ctx, target, held)
        if solved.solution.realizable:
            self._classes[klass] = (solved, cong, items)
        return solved

    def _class_number(self, layer: int, ctx: str, aim: str | None, cong: Congruence) -> int:
        """One number per distinct :attr:`Congruence.signature` (a signature is a large
        tuple, so it is hashed once per context and target)."""
        key = (layer, ctx, aim)
        out = self._numbers.get(key)
        if out is None:
            out = self._numbers[key] = self._signatures.setdefault(cong.signature,
                                                                    len(self._signatures))
        return out

    def _maps(self, layer: int, ctx: str, cong: Congruence, base_ctx: str,
              base: Congruence) -> tuple[dict, dict, dict]:
        """:func:`~hrspec.world.congruence.state_map` from ``ctx`` to ``base_ctx`` and the
        inverse state map. A room's maps do not depend on the target (its description is
        the room's, :func:`~hrspec.world.congruence.room_congruences`), so they are kept per
        pair of rooms."""
        key = (ctx, base_ctx)
        out = self._room_maps.get(key) if layer == 0 else None
        if out is None:
            states, atoms = state_map(cong, base)
            out = (states, atoms, {v: k for k, v in states.items()})
            if layer == 0:
                self._room_maps[key] = out
        return out

    def _env_atoms(self, layer: int, ctx: str) -> frozenset[str]:
        return self.layering.env_atom_set(layer, ctx)  # type: ignore[attr-defined]

    def _congruence(self, layer: int, ctx: str, target: str | None) -> Congruence | None:
        key = (layer, ctx, target)
        if key not in self._congruences:
            if layer == 0:  # every target of the room at once: one description of it
                targets = (None, ctx, *post(self.world, 0, ctx), target)
                for t, c in room_congruences(self.spec, ctx, targets).items():
                    self._congruences[(0, ctx, t)] = c
            else:
                self._congruences[key] = congruence(self.spec, layer, ctx, target)
        return self._congruences[key]

    def unread_items(self, layer: int, ctx: str) -> frozenset[str]:
        """The world's items that the local game of ``ctx`` neither picks up (none lies in
        the context) nor reads (no ``holding`` atom of them in the context's task or
        assumptions): holding one or not, the game is the same up to that ``holding`` atom.
        Empty at the top layer."""
        key = (layer, ctx)
        out = self._unread.get(key)
        if out is None:
            out = frozenset()
            if layer < TOP_LAYER:
                read = set(_atoms(self.compiled.task_formula(layer, ctx)))
                for f in self.compiled.local_assumptions(layer, ctx):
                    read |= _atoms(f)
                rooms = [ctx] if layer == 0 else [str(r) for r in local_game(self.world, 1, ctx).inside]
                here = {i for r in rooms for i in self.world.room_items(r)}
                out = frozenset(i for i in self.world.items
                                if i not in here and holding_atom(i) not in read)
            self._unread[key] = out
        return out

    def admits(self, layer: int, context: Hashable, letter: tuple, *, any_env: bool = False
               ) -> bool:
        """Whether a local play of ``context`` at ``layer`` that starts with ``letter`` can
        still meet the context's task (the letter leads its DFA into a state from which an
        accepting one is reachable); the letter's env part is read with the context's own
        variables. With ``any_env``, whether some other state of the doors that letter sees
        would do: at layer 0 the context's doors the task reads, above it the doors the
        letter observes (up to 2^10 door states; beyond that, True). Items in hand and doors
        the letter does not observe stay as they are."""
        ctx = self._context_name(layer, context)
        task = self.compiled.task_dfa(layer, ctx)
        g = local_game(self.world, layer, ctx)
        x, y = letter
        x = frozenset(x) & frozenset(g.env_atoms)
        base = g.label(frozenset(), y) | {context_atom(ctx)}
        live = co_reachable(task)
        if not any_env:
            return task.step(task.initial, base | x) in live
        door_of = self._door_atoms
        seen = {door_of[a] for a in (g.env_atoms if layer == 0 else x) if a in door_of}
        doors = sorted(seen & {door_of[a] for a in task.atoms if a in door_of})
        if len(doors) > 10:
            return True
        fixed = frozenset(a for a in x if door_of.get(a) not in doors)
        for n in range(len(doors) + 1):
            for opened in itertools.combinations(doors, n):
                state = (frozenset(open_atom(d) for d in opened) if layer == 0 else
                         frozenset(open_atom(d) if d in opened else closed_atom(d) for d in doors))
                if task.step(task.initial, base | fixed | state) in live:
                    return True
        return False

    def _reduces(self, layer: int, ctx: str) -> bool:
        """Whether the local game of ``ctx`` is solved reduced (see ``games``)."""
        if self.games == "explicit" or layer >= TOP_LAYER:
            return False
        if isinstance(self._assumption(layer, ctx), Assumption):
            return False  # reduced arenas fold Büchi assumptions only: explicit games
        return (self.games in ("reduced", "marked")
                or explicit_moves(self.world, layer, ctx) > AUTO_EXPLICIT_MOVES)

    def _marked(self, layer: int, ctx: str) -> tuple[str, ...] | None:
        """The assumed doors when the local game of ``ctx`` is solved on a marked arena
        (AA under ``G F`` door conjuncts only; see ``games``), else None."""
        if (self.games not in ("auto", "marked") or layer >= TOP_LAYER or self.concept != "aa"
                or (layer, ctx) in self._unmarked):
            return None
        if self.games == "auto" and explicit_moves(self.world, layer, ctx) <= AUTO_EXPLICIT_MOVES:
            return None
        return assumed_doors(self.world, layer, self.compiled.local_assumptions(layer, ctx))

    def _arena(self, layer: int, ctx: str, held: frozenset[str] | None = None) -> tuple:
        """``(arena, vertices, g, states, exits, starts)`` of G^layer_ctx (the part reached
        from the starts holding ``held``, when given), built once; marked (:meth:`_marked`),
        reduced (:meth:`_reduces`) or explicit."""
        data = self._arenas.get((layer, ctx, held))
        if data is None:
            doors = self._marked(layer, ctx)
            task_atoms = _atoms(self.spec.task(ctx))
            if doors is not None:
                arena, vertices, g = marked_arena(self.world, layer, ctx, doors, task_atoms,
                                                  held=held, stays=True)
                starts, exits = vertices.starts, _starts_and_exits(vertices.ids, g)[1]
            elif self._reduces(layer, ctx):
                arena, vertices, g = reduced_arena(self.world, layer, ctx,
                                                   self._assumption(layer, ctx), task_atoms,
                                                   held=held, stays=True)
                starts, exits = vertices.starts, _starts_and_exits(vertices.ids, g)[1]
            else:
                arena, ids, g = local_arena(self.world, layer, ctx, held=held, stays=True)
                vertices = ExplicitVertices(ids)
                starts, exits = _starts_and_exits(ids, g)
            data = (arena, vertices, g, vertices.states, exits, starts)
            self._arenas[(layer, ctx, held)] = data
        return data

    def _assumption(self, layer: int, ctx: str):
        """One DBA for the conjunction of the context's assumptions (None without any), or an
        :class:`~hrspec.solver.aa_general.Assumption` when some conjunct has no DBA
        (:func:`hrspec.world.general_aa.local_assumption`)."""
        return self.compiled.local_assumption(layer, ctx)

    def _solve(self, layer: int, ctx: str, target: str | None,
               held: frozenset[str] | None = None) -> WorldStrategy:
        self.solves += 1
        arena, vertices, g, states, exits, starts = self._arena(layer, ctx, held)
        task: DFA | DBA
        if layer >= TOP_LAYER and self.spec.infinite:
            # an (ltl) top task: a stay reads the current letter again (the top play up to
            # repetitions of a letter, which an X-free formula does not tell apart)
            task = spec_dfa = self.compiled.task_automaton(layer, ctx)
        else:
            task = self.compiled.task_dfa(layer, ctx)
            # above layer 0 a stay adds no letter to the projected play
            spec_dfa = self.compiled.local_spec(layer, ctx, target, self.semantics,
                                                stays=layer > 0)
        if isinstance(vertices, MarkedVertices):  # G F door conjuncts as marks
            solution = solve_aa_genbuchi(arena, spec_dfa, vertices.marks, vertices.k,
                                         initial=starts, exits=exits,
                                         read=vertices.read,  # type: ignore[arg-type]
                                         prune_done=True, alone=vertices.alone or None)
            if not solution.realizable:  # solved again reduced, for the reason's words
                self._unmarked.add((layer, ctx))
                del self._arenas[(layer, ctx, held)]
                self.solves -= 1
                return self._solve(layer, ctx, target, held)
            return WorldStrategy(layer, ctx, target, solution, vertices.ids, states, g, task,
                                 True, "", vertices, self.semantics, "",
                                 frozenset(g.env_atoms))
        dba = self._assumption(layer, ctx)
        if isinstance(dba, Assumption):
            return self._solve_general(layer, ctx, target, held, task, spec_dfa, dba)
        concept = self.concept if dba else "winning"
        if dba is not None and self._reduces(layer, ctx):  # the arena's letters say where it accepts
            dba = accept_dba()
        read = vertices.read
        solution = solve_assume_admissible(arena, spec_dfa, dba, concept=concept, initial=starts,
                                           exits=exits, prune_done=True, merge=True, read=read)
        if not solution.realizable:  # the reason names the vertices as they are
            solution = solve_assume_admissible(arena, spec_dfa, dba, concept=concept,
                                               initial=starts, exits=exits, prune_done=True,
                                               read=read)
        return WorldStrategy(layer, ctx, target, solution, vertices.ids, states, g, task,
                             solution.realizable, solution.reason, vertices, self.semantics,
                             "", frozenset(g.env_atoms))

    def _solve_general(self, layer: int, ctx: str, target: str | None,
                       held: frozenset[str] | None, task, spec, assumption: Assumption
                       ) -> WorldStrategy:
        """The local game under an assumption beyond DBA, on the explicit arena
        (:func:`hrspec.world.general_aa.solve_general`); the concepts that ignore the
        assumption take the usual path."""
        arena, vertices, g, states, exits, starts = self._arena(layer, ctx, held)
        if self.concept == "naive":
            raise HrspecError(f"the concept 'naive' needs assumptions with deterministic Büchi "
                              f"automata; the local game of {ctx} assumes {assumption.label}")
        solution: AASolution | GeneralSolution
        if self.concept == "aa":
            try:
                solution = solve_general(arena, spec, assumption, initial=starts, exits=exits,
                                         read=vertices.read)
            except LimitExceededError as exc:
                raise LimitExceededError(f"the local game of {ctx} (layer {layer}) under the "
                                         f"assumption {assumption.label}: {exc}") from exc
        else:  # winning, cooperative: the assumption plays no part
            solution = solve_assume_admissible(arena, spec, None, concept=self.concept,
                                               initial=starts, exits=exits, prune_done=True,
                                               merge=True, read=vertices.read)
        return WorldStrategy(layer, ctx, target, solution, vertices.ids, states, g, task,
                             solution.realizable, solution.reason, vertices, self.semantics,
                             "", frozenset(g.env_atoms))


def _known(v: _T | None) -> _T:
    """``v``, or KeyError for a letter outside the arena."""
    if v is None:
        raise KeyError("a letter outside the local game")
    return v


def _state(y: Hashable) -> Hashable:
    """The system state of an arena vertex's state (a stay's copy is the state itself)."""
    return y.state if isinstance(y, Stay) else y



def task_realizability(spec: LoadedSpec, *, concept: str = "aa", semantics: str | None = None
                       ) -> list[tuple[ResolvedTask, str]]:
    """Tasks above layer 0 that no strategy of their context's local game can enforce from
    every state of the context, as ``(ResolvedTask, sentence)`` pairs.

    Above the cell layer ``holding(...)`` is observed (the environment's), so a task that
    demands it is unrealizable there; the sentence then says so and where to put it.
    """

    problem = WorldProblem(spec, concept=concept, semantics=semantics)
    out = []
    for task in spec.tasks:
        if task.layer == 0:
            continue
        strategy = problem.strategy(task.layer, task.context, None)
        if strategy.solution.realizable:
            continue
        held = sorted(a for a in atoms_of(task.formula) if a.startswith("holding_"))
        if held:
            why = (f"it depends on {', '.join(held)}, which is observed (controlled by the "
                   f"environment) at layer {task.layer}: demand it in the cell-layer task of the "
                   f"room where the item lies")
        else:
            why = strategy.solution.reason
        out.append((task, f"task of {task.context} (layer {task.layer}) is not realizable from "
                          f"every state of its context: {why}"))
    return out
