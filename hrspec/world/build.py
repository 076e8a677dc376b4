"""From a parsed :class:`~hrspec.grammar.hrs.Spec` to a resolved world, tasks and assumptions.

Every semantic error of docs/dsl.md is collected (several per run) and raised as one
:class:`~hrspec.errors.SpecError`; warnings are returned, not raised.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
import re
from collections import deque
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

from hrspec.diagnostics import SPEC_WARNINGS
from hrspec.errors import HrspecError, InputError, SpecError, SpecSyntaxError
from hrspec.errors import make_error
from hrspec.grammar.hrs import (RESERVED_WORDS, SEMANTICS_WORDS, AssumeDecl, DoneStmt, EnvStmt,
                                ExpectStmt, FloorDecl, LegendEntry, MapBlock, Name, Spec,
                                TaskDecl, VisitsStmt, WorldDecl, parse_spec_collect)
from hrspec.limits import read_input
from hrspec.logic import ast as A
from hrspec.world.model import (Cell, Door, Floor, Item, Pose, Room, Stair, World, at_atom,
                                holding_atom, open_atom)

if TYPE_CHECKING:
    from hrspec.world.layering import State
    from hrspec.world.local_games import WorldLocalGame

__all__ = [
    "ResolvedTask", "ResolvedAssumption", "ResolvedEnvAction", "ResolvedExpectation",
    "ResolvedVisits", "ResolvedScenario", "SpecWarning", "LoadedSpec", "load_spec", "load_spec_file",
    "resolve_spec", "prefix_warnings", "entry_states", "LAYER_OF_KIND", "SEMANTICS_WORDS",
    "WARNING_CATEGORIES",
]

#: Layer whose context is a room / a floor / the building.
LAYER_OF_KIND = {"room": 0, "floor": 1, "building": 2}

_WALLS = frozenset("# ")

#: The name of every category of spec warning, with what it warns about (``hrspec check
#: -W no-NAME`` silences one, ``-W error=NAME`` makes it an error).
WARNING_CATEGORIES = SPEC_WARNINGS


@dataclass(frozen=True, slots=True)
class SpecWarning:
    """A positioned warning of a category of :data:`WARNING_CATEGORIES` (``format()`` like
    errors, with ``warning:``)."""

    message: str
    source: str
    line: int
    column: int
    category: str = "missing-task"

    def __post_init__(self) -> None:
        if self.category not in WARNING_CATEGORIES:
            raise ValueError(f"unknown warning category {self.category!r}")

    def format(self, level: str = "warning") -> str:
        """``SOURCE:line:col: warning: message [-W category]`` (``level`` ``"error"``: a
        warning made an error, ``[-W error=category]``)."""
        flag = self.category if level == "warning" else f"{level}={self.category}"
        return f"{self.source}:{self.line}:{self.column}: {level}: {self.message} [-W {flag}]"


@dataclass(frozen=True, slots=True)
class ResolvedTask:
    """A task resolved to its context: ``formula`` is over mangled atoms, LTLf (``logic``
    ``"ltlf"``) or, for the top task of ``task WORLD (ltl): ...``, LTL (``"ltl"``)."""

    context: str
    layer: int
    formula: A.Formula
    text: str
    line: int
    column: int
    logic: str = "ltlf"

    def __post_init__(self) -> None:
        if self.layer not in (0, 1, 2):
            raise ValueError(f"layer must be 0, 1 or 2, not {self.layer}")
        if self.logic not in ("ltlf", "ltl"):
            raise ValueError(f"logic must be ltlf or ltl, not {self.logic!r}")
        if self.logic == "ltl" and self.layer != 2:
            raise ValueError("only the top task (layer 2) may be an LTL task")


@dataclass(frozen=True, slots=True)
class ResolvedAssumption:
    """One ``assume`` line: the instantiated formula and its top-level conjuncts (LTL)."""

    formula: A.Formula
    conjuncts: tuple[A.Formula, ...]
    text: str
    line: int
    column: int


@dataclass(frozen=True, slots=True)
class ResolvedEnvAction:
    """``env open|close DOOR during start..end`` (both None: the whole run)."""

    action: str
    door: str
    start: int | None
    end: int | None


@dataclass(frozen=True, slots=True)
class ResolvedExpectation:
    """``expect eventually|always|never FORMULA`` over mangled atoms."""

    kind: str
    formula: A.Formula


@dataclass(frozen=True, slots=True)
class ResolvedVisits:
    """``expect visits FORMULA at least COUNT within WITHIN``: ``formula`` over mangled atoms,
    ``text`` as written."""

    formula: A.Formula
    count: int
    within: int
    text: str

    def __post_init__(self) -> None:
        if self.count < 0 or self.within < 0:
            raise ValueError("count and within must be >= 0")


@dataclass(frozen=True, slots=True)
class ResolvedScenario:
    """A scenario: scripted env actions, expectations, an optional step budget and
    ``expect visits`` lines."""

    name: str
    env: tuple[ResolvedEnvAction, ...]
    expectations: tuple[ResolvedExpectation, ...]
    done_within: int | None
    visits: tuple[ResolvedVisits, ...] = ()


@dataclass(frozen=True, slots=True)
class LoadedSpec:
    """A checked spec: world, tasks by context, assumptions, scenarios and warnings.

    ``semantics`` is how tasks judge local plays, one of :data:`SEMANTICS_WORDS`: the spec's
    ``semantics`` line, ``"whole"`` without one (:meth:`with_semantics` overrides it).
    ``warnings`` are those of the spec itself; the warnings of the ``prefix`` reading are
    :func:`prefix_warnings`.
    """

    spec: Spec
    world: World
    tasks: tuple[ResolvedTask, ...]
    assumptions: tuple[ResolvedAssumption, ...]
    scenarios: tuple[ResolvedScenario, ...]
    warnings: tuple[SpecWarning, ...]
    semantics: str = "whole"

    def __post_init__(self) -> None:
        if self.semantics not in SEMANTICS_WORDS:
            raise ValueError(f"semantics must be one of {', '.join(SEMANTICS_WORDS)}, not "
                             f"{self.semantics!r}")

    def with_semantics(self, semantics: str | None) -> LoadedSpec:
        """This spec read under ``semantics`` (None: unchanged).

        Raises
        ------
        ValueError
            If ``semantics`` is not one of :data:`SEMANTICS_WORDS`.
        """
        if semantics is None or semantics == self.semantics:
            return self
        return dataclasses.replace(self, semantics=semantics)

    @property
    def name(self) -> str:
        """The spec's name."""
        return self.spec.name.text

    def task(self, context: str) -> A.Formula:
        """The task of ``context`` (``true`` when it has none)."""
        for t in self.tasks:
            if t.context == context:
                return t.formula
        return A.TRUE

    def task_logic(self, context: str) -> str:
        """``"ltl"`` for the top task of ``task WORLD (ltl): ...`` (an infinite-word task),
        else ``"ltlf"``."""
        for t in self.tasks:
            if t.context == context:
                return t.logic
        return "ltlf"

    @property
    def infinite(self) -> bool:
        """Whether the top task is an LTL task over the infinite top play (never DONE)."""
        return self.task_logic(self.world.name) == "ltl"

    @property
    def assumption_conjuncts(self) -> tuple[A.Formula, ...]:
        """Every conjunct of every assumption, in order, without repeats."""
        return tuple(dict.fromkeys(c for a in self.assumptions for c in a.conjuncts))

    def summary(self) -> str:
        """One line: ``NAME: 2 floors, 5 rooms, ...`` (ending ``, semantics prefix`` under
        the prefix reading)."""
        w = self.world

        def n(k: int, word: str) -> str:
            return f"{k} {word}" + ("" if k == 1 else "s")

        stairs = n(len(w.stairs), "stair")
        return (f"{self.name}: {n(len(w.floors), 'floor')}, {n(len(w.rooms), 'room')}, "
                f"{n(len(w.doors), 'door')}, {stairs}, {n(len(w.items), 'item')}, "
                f"{n(len(self.tasks), 'task')}, {n(len(self.assumptions), 'assumption')}, "
                f"{n(len(self.scenarios), 'scenario')}"
                + ("" if self.semantics == "whole" else f", semantics {self.semantics}"))


def load_spec(text: str, source: str = "<spec>", *, next_mode: str | None = None) -> LoadedSpec:
    """Parse, build and check a spec.

    ``next_mode`` (``"strong"`` or ``"weak"``) reads a bare ``X`` of the spec's LTLf formulas
    as ``X[!]`` or ``WX``, over the spec's own ``next`` line (None: as that line says).

    Raises
    ------
    SpecError
        All syntax and semantic errors found, each ``FILE:line:col: message``.
    """
    spec, errors = parse_spec_collect(text, source, next_mode=next_mode)
    if spec is None:
        raise SpecError(errors)
    return resolve_spec(spec, errors)


def load_spec_file(path: str | Path, *, next_mode: str | None = None) -> LoadedSpec:
    """:func:`load_spec` on a file (the file name is the error source).

    The file is read as UTF-8 (a leading byte-order mark is dropped), at most
    :data:`hrspec.limits.MAX_INPUT_BYTES` bytes; a larger, unreadable or non-UTF-8 file is a
    :class:`SpecError`.
    """
    try:
        text = read_input(path, source=str(path))
    except InputError as exc:
        raise SpecError([SpecSyntaxError(exc.reason, source=str(path), line=exc.line or 1)]) from None
    return load_spec(text, str(path), next_mode=next_mode)


def resolve_spec(spec: Spec, errors: list[SpecSyntaxError] | None = None) -> LoadedSpec:
    """Resolve a parsed spec; ``errors`` are earlier (syntax) errors to report together."""
    r = _Resolver(spec, list(errors or []))
    return r.run()


# --------------------------------------------------------------------------- prefix reading

_KIND_OF_LAYER = {0: "room", 1: "floor", 2: "building"}


def entry_states(world: World, layer: int, context: str) -> tuple[State, ...]:
    """The system states where a local play of ``context`` (a context of ``layer``) can start.

    The initial state when it lies in ``context``, and every state of ``context`` one move
    away from a neighbouring context (at layer 0 as poses holding nothing; the held items of a
    first letter are the caller's choice).  Layer 2 has one local play, from the start floor.

    Raises
    ------
    ValueError
        If ``context`` is not a context of ``layer``.
    """
    from hrspec.world.layering import context_of, post
    from hrspec.world.local_games import local_game

    local_game(world, layer, context)  # checks the context
    pose = Pose(world.start, frozenset())
    start: State = (pose, world.room_of(pose.cell), pose.cell.floor)[layer]
    out: list[State] = [start] if context_of(world, layer, start) == context else []
    if layer == 0:
        cells = {c for n in post(world, 0, context)
                 for c in local_game(world, 0, n).exits.cells  # type: ignore[attr-defined]
                 if world.room_of(c) == context}
        out += [Pose(c, frozenset()) for c in sorted(cells) if c != world.start]
    elif layer == 1:
        rooms = {r for n in post(world, 1, context) for r in local_game(world, 1, n).exits
                 if world.floor_of_room(str(r)) == context}
        out += sorted(rooms - set(out))
    return tuple(out)


def prefix_warnings(spec: LoadedSpec) -> tuple[SpecWarning, ...]:
    """Warnings for reading ``spec``'s tasks by the ``prefix`` semantics.

    Under ``prefix`` a local play meets its task as soon as some non-empty prefix of it does.
    A task that the first letter of a local play of its context already satisfies, while a
    longer play over the context's letters could violate it, therefore constrains nothing on
    that play (``G !at(ward)`` on a floor entered in another room: one letter outside the ward
    suffices).  The candidate first letters are the :func:`entry_states` of the context with
    every door open or every door closed, holding nothing or everything; the second letters
    are the context's own states with the same choices.  Tasks without atoms are skipped.
    Decided by the direct finite-trace evaluator :func:`hrspec.logic.evaluate.holds`.

    Returns
    -------
    tuple of SpecWarning
        One per such task, at the task's position, in file order.
    """
    from hrspec.logic.evaluate import holds
    from hrspec.world.local_games import local_game

    world = spec.world
    out = []
    for task in spec.tasks:
        if task.logic == "ltl" or not A.atoms_of(task.formula):  # an infinite top play
            continue
        g = local_game(world, task.layer, task.context)
        first = _letters(g, entry_states(world, task.layer, task.context))
        inside = g.inside if task.layer else g.inside[:1]  # a room's cells share their label
        later = _letters(g, inside)
        for where, letter in first:
            if not holds(task.formula, (letter,)):
                continue
            if all(holds(task.formula, (letter, nxt)) for _, nxt in later):
                continue
            what = _KIND_OF_LAYER[task.layer]
            place = ("" if task.layer == 0 else
                     f" starting in {where}" if task.layer == 1 else f" starting on floor {where}")
            out.append(SpecWarning(
                f"under `semantics prefix`, task {task.context} (`{task.text}`) is met by the "
                f"first letter of a local play of {what} {task.context}{place}, so it constrains "
                f"nothing after that letter; write `semantics whole` to have it constrain the "
                f"whole local play", spec.spec.source, task.line, task.column, "prefix-vacuous"))
            break
    return tuple(out)


def _letters(g: WorldLocalGame, states: Iterable[State]) -> list[tuple[str, frozenset[str]]]:
    """(state name, label) of each state with every door open or closed, holding nothing or
    everything (distinct labels, in order)."""
    env = g.env_atoms
    held_atoms = frozenset(a for a in env if a.startswith("holding_"))
    doors = (frozenset(a for a in env if a.startswith("open_")),
             frozenset(a for a in env if a.startswith("closed_")))
    items = frozenset(g.world.item_names)
    seen: dict[frozenset[str], str] = {}
    for state in states:
        for full in (False, True):
            y, helds = state, held_atoms if full else frozenset()
            if isinstance(state, Pose):  # at layer 0 the robot's items are its own
                y, helds = Pose(state.cell, items if full else frozenset()), frozenset()
            for x in doors:
                seen.setdefault(g.label(x | helds, y), g.name(y))
    return [(name, label) for label, name in seen.items()]


# --------------------------------------------------------------------------- helpers


def _did_you_mean(word: str, candidates: Iterable[str]) -> str:
    close = difflib.get_close_matches(word, sorted(set(candidates)), n=3, cutoff=0.6)
    if not close:
        return ""
    return "; did you mean " + " or ".join(repr(c) for c in close) + "?"


_PRED = re.compile(r"([a-z_][a-z0-9_]*)\((.*)\)\Z")
_QUOTED_ATOM = re.compile(r'"([a-z_][a-z0-9_]*\([^"()]*\))"')
_TOP_WORDS = ("building", "world", "top")


@dataclass
class _FloorInfo:
    decl: FloorDecl
    rooms: dict[str, LegendEntry]         # short room name → entry
    glyphs: dict[str, LegendEntry]


_Special = tuple[str, LegendEntry, Cell | None]  # (floor, entry, cell or None if misplaced)


@dataclass
class _WorldParts:
    """What :meth:`_Resolver.build_world` collects floor by floor."""

    rooms: dict[str, Room] = field(default_factory=dict)
    doors: dict[str, Door] = field(default_factory=dict)
    items: dict[str, Item] = field(default_factory=dict)
    stairs_seen: dict[str, list[_Special]] = field(default_factory=dict)  # by stair name
    starts: list[_Special] = field(default_factory=list)
    floors: list[Floor] = field(default_factory=list)
    cell_room: dict[Cell, str] = field(default_factory=dict)


@dataclass
class _FloorMap:
    """The map of one floor while it is read (rows and columns count from 0)."""

    name: str
    info: _FloorInfo
    block: MapBlock
    special_room: dict[str, str]  # glyph of a stair, item or start → its short room
    occurrences: dict[str, list[tuple[int, int]]] = field(default_factory=dict)  # legend glyphs
    unknown: dict[str, list[tuple[int, int]]] = field(default_factory=dict)  # other glyphs
    grid_room: dict[tuple[int, int], str] = field(default_factory=dict)  # cell → short room
    special_cells: dict[str, tuple[int, int]] = field(default_factory=dict)  # by glyph
    bad_special: set[tuple[int, int]] = field(default_factory=set)  # special cells in a wall


class _Resolver:
    def __init__(self, spec: Spec, errors: list[SpecSyntaxError]) -> None:
        self.spec = spec
        self.text = spec.text
        self.source = spec.source
        self.errors = errors
        self.warnings: list[SpecWarning] = []
        self.world_name = spec.world.name.text if spec.world else "building"
        self.floors: dict[str, _FloorInfo] = {}
        self.short_rooms: dict[str, list[str]] = {}
        self.doors_decl: dict[str, tuple[str, LegendEntry]] = {}
        self.items_decl: dict[str, tuple[str, LegendEntry]] = {}
        self.atoms: dict[str, tuple[str, Name]] = {}  # atom → (what, name) that became it first
        self.geometry_ok = True

    def err(self, message: str, line: int, column: int, hint: str = "") -> None:
        self.errors.append(make_error(message, self.text, self.source, line, column, hint))

    def warn(self, message: str, line: int, column: int, category: str) -> None:
        self.warnings.append(SpecWarning(message, self.source, line, column, category))

    # ------------------------------------------------------------------ names
    def declare(self, name: Name, what: str) -> bool:
        ok = True
        if name.text in RESERVED_WORDS:
            self.err(f"reserved word {name.text!r} used as a {what} name", name.line, name.column,
                     "formula operators and constants (" + " ".join(sorted(RESERVED_WORDS)) +
                     ") cannot be names; pick another name")
            ok = False
        if "." in name.text:
            self.err(f"a {what} name cannot contain '.': {name.text!r}", name.line, name.column,
                     "qualified names like f1.hall are only used to refer to rooms")
            ok = False
        return ok

    def run(self) -> LoadedSpec:
        spec = self.spec
        self.declare(spec.name, "spec")
        world = None
        if spec.world is not None:
            self.declare(spec.world.name, "world")
            world = self.build_world()
        tasks = self.resolve_tasks(world)
        assumptions = self.resolve_assumptions()
        scenarios = self.resolve_scenarios()
        if world is not None:
            self.check_reachability(world, tasks)
        if self.errors or world is None:
            if not self.errors:  # pragma: no cover - world None always comes with an error
                self.err("no world", 1, 1)
            self.errors.sort(key=lambda e: (e.line, e.column))
            raise SpecError(self.errors)
        semantics = "whole" if spec.semantics is None else spec.semantics.semantics
        return LoadedSpec(spec, world, tuple(tasks), tuple(assumptions), tuple(scenarios),
                          tuple(self.warnings), semantics)

    # ------------------------------------------------------------------ world
    def build_world(self) -> World | None:
        wdecl = self.spec.world
        assert wdecl is not None
        parts = _WorldParts()
        for fdecl in wdecl.floors:
            info = self.declare_floor(fdecl)
            if info is None:
                continue
            special_room = self.special_rooms(info)
            if fdecl.map is None:
                self.geometry_ok = False
                continue
            fm = _FloorMap(fdecl.name.text, info, fdecl.map, special_room)
            self.read_map(fm)
            self.room_cells(fm)
            self.place_rooms(fm, parts)
            floor_doors = self.place_doors(fm, parts)
            self.place_specials(fm, parts)
            fname = fm.name
            parts.floors.append(Floor(fname, fm.block.rows,
                                      tuple(f"{fname}.{s}" for s in info.rooms
                                            if f"{fname}.{s}" in parts.rooms),
                                      tuple(sorted(floor_doors))))
        if any(f.map is None for f in wdecl.floors):
            return None  # stairs and the start may sit on a floor whose map did not read
        stairs = self.link_stairs(parts)
        start = self.start_cell(wdecl, parts.starts)
        if not self.geometry_ok or self.errors or start is None:
            return None
        return World(self.world_name, tuple(parts.floors), parts.rooms, parts.doors, stairs,
                     parts.items, start, parts.cell_room)

    def claim_atom(self, atom: str, what: str, name: Name) -> None:
        """Report ``name`` (a ``what``) when another name already became ``atom``."""
        if atom in self.atoms:
            other, oname = self.atoms[atom]
            self.err(f"{what} and {other} both become the atom {atom} (first at "
                     f"{oname.line}:{oname.column})", name.line, name.column,
                     "names are mangled to lower case with '.' → '_'; rename one")
        else:
            self.atoms[atom] = (what, name)

    def declare_floor(self, fdecl: FloorDecl) -> _FloorInfo | None:
        """Declare a floor and its legend (None: a duplicate floor, skipped)."""
        fname = fdecl.name.text
        self.declare(fdecl.name, "floor")
        if fname in self.floors:
            first = self.floors[fname].decl.name
            self.err(f"duplicate floor name {fname!r} (first at {first.line}:{first.column})",
                     fdecl.name.line, fdecl.name.column)
            return None
        if fname == self.world_name:
            self.err(f"floor {fname!r} has the world's name", fdecl.name.line,
                     fdecl.name.column, "the world's name is the top-layer context; rename one")
        info = _FloorInfo(fdecl, {}, {})
        self.floors[fname] = info
        self.claim_atom(at_atom(fname), f"floor {fname}", fdecl.name)
        for e in fdecl.legend:
            if e.glyph in _WALLS:
                self.err(f"glyph {e.glyph!r} is the wall and cannot be redefined", e.line, e.column)
                continue
            if e.glyph in info.glyphs:
                first_entry = info.glyphs[e.glyph]
                self.err(f"glyph {e.glyph!r} is defined twice in the legend of floor {fname} "
                         f"(first at {first_entry.line}:{first_entry.column})", e.line, e.column)
                continue
            info.glyphs[e.glyph] = e
            if e.name is not None:
                self.declare(e.name, e.kind)
                self.declare_entry(info, e, e.name)
        return info

    def declare_entry(self, info: _FloorInfo, e: LegendEntry, name: Name) -> None:
        """Declare the room, door or item ``name`` of legend entry ``e`` of a floor."""
        fname = info.decl.name.text
        first: Name | None
        if e.kind == "room":
            short = name.text
            if short in info.rooms:
                first = info.rooms[short].name
                assert first is not None
                self.err(f"duplicate room name {short!r} on floor {fname} (first at "
                         f"{first.line}:{first.column})", name.line, name.column,
                         "each room is one letter region with its own name")
                return
            info.rooms[short] = e
            q = f"{fname}.{short}"
            self.short_rooms.setdefault(short, []).append(q)
            self.claim_atom(at_atom(q), f"room {q}", name)
        elif e.kind in ("door", "item"):
            declared = self.doors_decl if e.kind == "door" else self.items_decl
            n = name.text
            if n in declared:
                first = declared[n][1].name
                assert first is not None
                self.err(f"duplicate {e.kind} name {n!r} (first at {first.line}:{first.column})",
                         name.line, name.column)
                return
            declared[n] = (fname, e)
            atom = open_atom(n) if e.kind == "door" else holding_atom(n)
            self.claim_atom(atom, f"{e.kind} {n}", name)

    def special_rooms(self, info: _FloorInfo) -> dict[str, str]:
        """Resolve ``in ROOM`` of the floor's stairs, items and start: glyph → short room."""
        fname = info.decl.name.text
        special_room: dict[str, str] = {}
        for e in info.glyphs.values():
            if e.kind in ("stair", "item", "start"):
                assert e.room is not None
                r = e.room.text
                if r in info.rooms:
                    special_room[e.glyph] = r
                else:
                    where = [q for q in self.short_rooms.get(r, []) if not q.startswith(fname + ".")]
                    hint = (f"room {r} is on another floor ({', '.join(where)}); "
                            f"a {e.kind} lies in a room of its own floor") if where else ""
                    self.err(f"undefined room {r!r} on floor {fname}"
                             + _did_you_mean(r, info.rooms), e.room.line, e.room.column, hint)
        return special_room

    def read_map(self, fm: _FloorMap) -> None:
        """Find the cells of each glyph; report unknown, unused and repeated glyphs."""
        info, mb, fname = fm.info, fm.block, fm.name
        for r, row in enumerate(mb.rows):
            for c, ch in enumerate(row):
                if ch in _WALLS:
                    continue
                (fm.occurrences if ch in info.glyphs else fm.unknown).setdefault(ch, []).append(
                    (r, c))
        keys = ", ".join(repr(g) for g in info.glyphs)
        for ch, cells in fm.unknown.items():
            ln, col = mb.position(*cells[0])
            more = f" ({len(cells)} cells)" if len(cells) > 1 else ""
            self.err(f"unknown glyph {ch!r} in the map of floor {fname}{more}", ln, col,
                     f"the legend defines {keys or 'no glyphs'}; '#' and ' ' are walls")
            self.geometry_ok = False
        for g, e in info.glyphs.items():
            if g not in fm.occurrences:
                self.err(f"legend glyph {g!r} is not used in the map of floor {fname}",
                         e.line, e.column, "remove the entry or place the glyph in the map")
                self.geometry_ok = False
            elif e.kind != "room" and len(fm.occurrences[g]) > 1:
                ln, col = mb.position(*fm.occurrences[g][1])
                l0, c0 = mb.position(*fm.occurrences[g][0])
                what = f"{e.kind} {e.name.text}" if e.name else "start"
                self.err(f"glyph {g!r} ({what}) appears {len(fm.occurrences[g])} times in the "
                         f"map; it marks one cell (first at {l0}:{c0})", ln, col)
                self.geometry_ok = False

    def room_cells(self, fm: _FloorMap) -> None:
        """The cells of each room: its letter cells plus the special cells placed in it
        (a special cell with no neighbour in its room is reported and left out)."""
        info, occurrences = fm.info, fm.occurrences
        grid_room, special_room, special_cells = fm.grid_room, fm.special_room, fm.special_cells
        for short, e in info.rooms.items():
            for rc in occurrences.get(e.glyph, ()):
                grid_room[rc] = short
        for g in special_room:
            if g in occurrences:
                special_cells[g] = occurrences[g][0]
        for g, (r, c) in special_cells.items():
            short = special_room[g]
            e = info.glyphs[g]
            nbrs = [(r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)]
            other_special = {special_cells[h] for h, s in special_room.items()
                             if s == short and h != g and h in special_cells}
            room_has_letters = bool(occurrences.get(info.rooms[short].glyph))
            if room_has_letters and not any(grid_room.get(n) == short or n in other_special
                                            for n in nbrs):
                ln, col = fm.block.position(r, c)
                what = "start cell" if e.name is None else f"{e.kind} {e.name.text}"
                self.err(f"{what} is in a wall: no neighbouring cell belongs to room {short}",
                         ln, col, f"place {g!r} inside the {short} region (next to a "
                         f"{info.rooms[short].glyph!r} cell)")
                fm.bad_special.add((r, c))
                self.geometry_ok = False
        for g, rc in special_cells.items():
            if rc not in fm.bad_special:
                grid_room[rc] = special_room[g]

    def place_rooms(self, fm: _FloorMap, parts: _WorldParts) -> None:
        """Report rooms split in parts; add the floor's rooms to ``parts``."""
        fname, mb = fm.name, fm.block
        by_room: dict[str, list[tuple[int, int]]] = {}
        for rc, short in fm.grid_room.items():
            by_room.setdefault(short, []).append(rc)
        for short, cells in by_room.items():
            pieces = _components(cells)
            if len(pieces) > 1:
                firsts = [min(p) for p in pieces]
                firsts.sort()
                pos = [mb.position(*rc) for rc in firsts]
                listing = " and ".join(f"{l}:{c}" for l, c in pos[:2])
                count = "two" if len(pieces) == 2 else f"{len(pieces)} parts"
                self.err(f"room {short} on floor {fname} is split in {count}: the cells at "
                         f"{listing} are not connected", pos[1][0], pos[1][1],
                         "a room is one 4-connected letter region; join the parts or give "
                         "them different letters")
                self.geometry_ok = False
        cells_of = {s: frozenset(Cell(fname, r, c) for r, c in cells)
                    for s, cells in by_room.items()}
        for short, e in fm.info.rooms.items():
            if short in cells_of:
                q = f"{fname}.{short}"
                parts.rooms[q] = Room(q, fname, e.glyph, cells_of[short])
                for cell in cells_of[short]:
                    parts.cell_room[cell] = q

    def place_doors(self, fm: _FloorMap, parts: _WorldParts) -> list[str]:
        """Add the floor's doors to ``parts`` (those between exactly two rooms); their names.

        Doors next to glyphs already reported as bad are not judged."""
        info = fm.info
        broken = set(fm.unknown) | {g for g, e in info.glyphs.items() if e.kind == "room"
                                    and e.name is not None
                                    and info.rooms.get(e.name.text) is not e}
        floor_doors: list[str] = []
        for g, e in info.glyphs.items():
            if e.kind != "door" or g not in fm.occurrences:
                continue
            assert e.name is not None
            d = e.name.text
            if self.doors_decl.get(d, (None, None))[1] is not e:
                continue
            door = self.door(fm, d, fm.occurrences[g][0], broken)
            if door is not None:
                parts.doors[d] = door
                floor_doors.append(d)
        return floor_doors

    def door(self, fm: _FloorMap, d: str, rc: tuple[int, int], broken: set[str]) -> Door | None:
        """Door ``d`` at map cell ``rc`` (None: not between two rooms, reported unless next
        to a ``broken`` glyph)."""
        fname, mb, r, c = fm.name, fm.block, rc[0], rc[1]
        ln, col = mb.position(r, c)

        def room_at(rr: int, cc: int) -> str | None:
            return fm.grid_room.get((rr, cc))

        axes = []
        for (a, b) in (((r, c - 1), (r, c + 1)), ((r - 1, c), (r + 1, c))):
            ra, rb = room_at(*a), room_at(*b)
            if ra is not None and rb is not None and ra != rb:
                axes.append((a, b, ra, rb))
        if len(axes) != 1 and any(
                mb.rows[n[0]][n[1]] in broken for n in
                ((r, c - 1), (r, c + 1), (r - 1, c), (r + 1, c))
                if 0 <= n[0] < mb.height and 0 <= n[1] < mb.width):
            return None  # next to an unknown glyph (already reported)
        if len(axes) != 1:
            around = ", ".join(f"{side} {room_at(*n) or 'wall'}" for side, n in (
                ("left", (r, c - 1)), ("right", (r, c + 1)), ("above", (r - 1, c)),
                ("below", (r + 1, c))))
            self.err(f"door {d} is not between exactly two rooms ({around})", ln, col,
                     "a door sits on a wall cell with a cell of one room on one side and "
                     "a cell of another room on the opposite side")
            self.geometry_ok = False
            return None
        a, b, ra, rb = axes[0]
        return Door(d, fname, Cell(fname, r, c), (Cell(fname, *a), Cell(fname, *b)),
                    (f"{fname}.{ra}", f"{fname}.{rb}"))

    def place_specials(self, fm: _FloorMap, parts: _WorldParts) -> None:
        """Collect the floor's stair ends and start cells; add its items to ``parts``."""
        fname = fm.name
        for g, e in fm.info.glyphs.items():
            if e.kind not in ("stair", "item", "start"):
                continue
            rc = fm.special_cells.get(g)
            cell = Cell(fname, *rc) if rc is not None and rc not in fm.bad_special else None
            if e.kind == "stair":
                assert e.name is not None
                parts.stairs_seen.setdefault(e.name.text, []).append((fname, e, cell))
            elif e.kind == "start":
                parts.starts.append((fname, e, cell))
            else:
                assert e.name is not None
                if cell is not None and self.items_decl.get(e.name.text, (None, None))[1] is e:
                    parts.items[e.name.text] = Item(e.name.text, cell,
                                                    f"{fname}.{fm.special_room[g]}")

    def link_stairs(self, parts: _WorldParts) -> dict[str, Stair]:
        """The stairs used on exactly two floors; the others are reported."""
        stairs: dict[str, Stair] = {}
        for sname, uses in parts.stairs_seen.items():
            on = [u[0] for u in uses]
            first = uses[0][1]
            if len(uses) == 1:
                self.err(f"stair {sname} is used once (floor {on[0]}); a stair links two floors",
                         first.line, first.column,
                         f"add `GLYPH = stair {sname} in ROOM` to the legend of another floor")
                self.geometry_ok = False
            elif len(set(on)) < len(on):
                dup = next(u for i, u in enumerate(uses) if u[0] in on[:i])
                self.err(f"stair {sname} is used twice on floor {dup[0]}; a stair links two "
                         "different floors", dup[1].line, dup[1].column)
                self.geometry_ok = False
            elif len(uses) > 2:
                self.err(f"stair {sname} is used on {len(uses)} floors; a stair links exactly two",
                         uses[2][1].line, uses[2][1].column,
                         "give each pair of floors its own stair name")
                self.geometry_ok = False
            else:
                end0, end1 = uses[0][2], uses[1][2]
                if end0 is not None and end1 is not None:
                    stairs[sname] = Stair(sname, (end0, end1),
                                          (parts.cell_room[end0], parts.cell_room[end1]))
        return stairs

    def start_cell(self, wdecl: WorldDecl, starts: list[_Special]) -> Cell | None:
        """The robot's initial cell (None after an error)."""
        if not starts:
            self.err("the world has no start cell", wdecl.name.line, wdecl.name.column,
                     "add `@ = start in ROOM` to a floor's legend and put '@' in its map")
            self.geometry_ok = False
            return None
        for _fname, e, _cell in starts[1:]:
            f0 = starts[0][1]
            self.err(f"a second start cell (the first is at {f0.line}:{f0.column})", e.line,
                     e.column, "the robot has one initial cell")
            self.geometry_ok = False
        start = starts[0][2]
        if start is None:
            self.geometry_ok = False
        return start

    # ------------------------------------------------------------------ places and atoms
    def resolve_place(self, name: Name, purpose: str) -> tuple[str, str] | None:
        """('room', 'f1.hall') | ('floor', 'f1') | ('building', world) or None after an error."""
        t = name.text
        if t == self.world_name:
            return ("building", t)
        if "." in t:
            f, _, r = t.partition(".")
            if f in self.floors and r in self.floors[f].rooms:
                return ("room", t)
            quals = [f"{fl}.{rr}" for fl, info in self.floors.items() for rr in info.rooms]
            self.err(f"undefined {purpose} {t!r}" + _did_you_mean(t, quals), name.line, name.column)
            return None
        cands: list[tuple[str, str]] = []
        if t in self.floors:
            cands.append(("floor", t))
        cands += [("room", q) for q in self.short_rooms.get(t, [])]
        if not cands:
            everything = list(self.floors) + list(self.short_rooms) + [self.world_name]
            self.err(f"undefined {purpose} {t!r}" + _did_you_mean(t, everything), name.line,
                     name.column, self._places_hint())
            return None
        if len(cands) > 1:
            listed = ", ".join(f"{k} {q}" for k, q in cands)
            example = next((q for k, q in cands if k == "room"), cands[0][1])
            self.err(f"ambiguous name {t!r}: it could be {listed}", name.line, name.column,
                     f"write the qualified name, e.g. {example}")
            return None
        return cands[0]

    def _places_hint(self) -> str:
        rooms = sorted(q for qs in self.short_rooms.values() for q in qs)
        return ("contexts and places are the building " + repr(self.world_name) + ", floors " +
                ", ".join(self.floors) + " and rooms " + ", ".join(rooms))

    def mangle_formula(self, f: A.Formula, positions: Iterable[tuple[str, int, int]],
                       default_pos: tuple[int, int],
                       subst: dict[str, str] | None = None) -> A.Formula | None:
        posmap = {a: (ln, c) for a, ln, c in positions}
        mapping: dict[str, str] = {}
        ok = True
        for atom in sorted(A.atoms_of(f)):
            ln, col = posmap.get(atom, default_pos)
            m = _PRED.match(atom)
            if not m:
                known = self._known_atoms()  # only plain atoms are looked up in it
                if atom in known:
                    mapping[atom] = atom
                    continue
                self.err(f"unknown atom {atom!r}" + _did_you_mean(atom, known), ln, col,
                         "atoms are at(PLACE), open(DOOR) and holding(ITEM)")
                ok = False
                continue
            pred, arg = m.group(1), m.group(2)
            if subst and arg in subst:
                arg = subst[arg]
            if "," in arg:
                self.err(f"{pred}(...) takes one argument, got {arg!r}", ln, col)
                ok = False
                continue
            argname = Name(arg or "?", ln, col + len(pred) + 1)
            if pred == "at":
                place = self.resolve_place(argname, "place")
                if place is None:
                    ok = False
                elif place[0] == "building":
                    self.err(f"at({arg}) always holds", ln, col, "write true instead")
                    ok = False
                else:
                    mapping[atom] = at_atom(place[1])
            elif pred == "open":
                if arg in self.doors_decl:
                    mapping[atom] = open_atom(arg)
                else:
                    self.err(f"undefined door {arg!r}" + _did_you_mean(arg, self.doors_decl),
                             argname.line, argname.column,
                             "doors: " + (", ".join(sorted(self.doors_decl)) or "none"))
                    ok = False
            elif pred == "holding":
                if arg in self.items_decl:
                    mapping[atom] = holding_atom(arg)
                else:
                    self.err(f"undefined item {arg!r}" + _did_you_mean(arg, self.items_decl),
                             argname.line, argname.column,
                             "items: " + (", ".join(sorted(self.items_decl)) or "none"))
                    ok = False
            else:
                self.err(f"unknown predicate {pred!r}" + _did_you_mean(pred, ["at", "open", "holding"]),
                         ln, col, "atoms are at(PLACE), open(DOOR) and holding(ITEM)")
                ok = False
        if not ok:
            return None
        return _rename(f, mapping)

    def _known_atoms(self) -> set[str]:
        out = {at_atom(f) for f in self.floors}
        out |= {at_atom(q) for qs in self.short_rooms.values() for q in qs}
        out |= {open_atom(d) for d in self.doors_decl}
        out |= {holding_atom(i) for i in self.items_decl}
        return out

    # ------------------------------------------------------------------ tasks
    def resolve_tasks(self, world: World | None) -> list[ResolvedTask]:
        from hrspec.world.local_games import visible_atoms

        out: list[ResolvedTask] = []
        seen: dict[str, Name] = {}
        for t in self.spec.tasks:
            if self._misnamed_top(t.context):
                continue
            place = self.resolve_place(t.context, "context")
            if t.formula is None:
                continue
            f = self.mangle_formula(t.formula, t.atom_positions, (t.text_line, t.text_column))
            if place is None or f is None:
                continue
            kind, ctx = place
            if ctx in seen:
                first = seen[ctx]
                self.err(f"a second task for context {ctx} (the first is at {first.line}:"
                         f"{first.column})", t.context.line, t.context.column,
                         "combine them with & into one task")
                continue
            seen[ctx] = t.context
            layer = LAYER_OF_KIND[kind]
            if t.logic == "ltl" and not self.infinite_task_ok(t, kind, ctx):
                continue
            if world is not None:
                allowed = visible_atoms(world, layer, ctx)
                posmap = {a: (ln, c) for a, ln, c in t.atom_positions}
                bad = sorted(A.atoms_of(f) - set(allowed))
                for b in bad:
                    # position of the source atom that became b
                    src = next((a for a in sorted(A.atoms_of(t.formula))
                                if _rename(A.atom(a), self._last_mapping(a)) == A.atom(b)), None)
                    ln, col = posmap.get(src, (t.text_line, t.text_column)) if src else (
                        t.text_line, t.text_column)
                    what = {0: "room", 1: "floor", 2: "building"}[layer]
                    self.err(f"task {ctx} mentions {b}, which is not visible in the local game of "
                             f"{what} {ctx} (layer {layer})", ln, col,
                             "allowed atoms: " + ", ".join(allowed))
                if bad:
                    continue
            out.append(ResolvedTask(ctx, layer, f, t.text, t.line, t.column, t.logic))
        return out

    def infinite_task_ok(self, t: TaskDecl, kind: str, ctx: str) -> bool:
        """Whether ``task CTX (ltl): F`` is allowed: CTX is the top context and F is an
        X-free formula with a deterministic Büchi automaton (reported at the task's line
        when not)."""
        from hrspec.errors import UnsupportedFormulaError
        from hrspec.translators.ltl2dba import ltl_to_dba

        assert t.formula is not None
        if kind != "building":
            what = "a room (layer 0)" if kind == "room" else "a floor (layer 1)"
            self.err(f"`(ltl)` marks the top task only: {ctx} is {what}, whose local plays are "
                     f"finite", t.line, t.column,
                     f"write `task {ctx}: ...` (LTLf), or put the infinite mission into "
                     f"`task {self.world_name} (ltl): ...`")
            return False
        if any(n.op in (A.Op.NEXT, A.Op.WNEXT) for n in A.postorder(t.formula)):
            self.err(f"task `{t.text}` is not supported: an `(ltl)` top task may not use X",
                     t.line, t.column,
                     "the top play is read up to repetitions of a letter (changing floors "
                     "takes a varying number of steps), so a next-step operator has no "
                     "meaning there; write the task with F, G, U, R, W and M")
            return False
        try:
            ltl_to_dba(t.formula)
        except UnsupportedFormulaError as exc:
            why = _QUOTED_ATOM.sub(r"\1", str(exc))
            self.err(f"task `{t.text}` is not supported: {why}", t.line, t.column,
                     "an `(ltl)` top task needs a deterministic Büchi automaton: use "
                     "recurrence formulas such as G F at(f1) & G F at(f2), G (p -> F q), "
                     "G safe and conjunctions of them")
            return False
        except HrspecError:
            pass  # a size limit: reported with its message when the task is compiled
        return True

    def _misnamed_top(self, name: Name) -> bool:
        """Report ``task building:`` (or ``world``, ``top``) in a world of another name."""
        t = name.text
        if t not in _TOP_WORDS or t == self.world_name or t in self.floors or t in self.short_rooms:
            return False
        self.err(f"there is no context {t!r}: the top-layer task is named after the world, "
                 f"here {self.world_name!r}", name.line, name.column,
                 f"write `task {self.world_name}: ...`")
        return True

    def _last_mapping(self, atom: str) -> dict[str, str]:
        """Mangling of one source atom (no errors reported; identity if unresolvable)."""
        m = _PRED.match(atom)
        if not m:
            return {}
        pred, arg = m.groups()
        if pred == "open":
            return {atom: open_atom(arg)}
        if pred == "holding":
            return {atom: holding_atom(arg)}
        if pred == "at":
            if arg in self.floors:
                return {atom: at_atom(arg)}
            qs = self.short_rooms.get(arg, [])
            if "." in arg:
                return {atom: at_atom(arg)}
            if len(qs) == 1:
                return {atom: at_atom(qs[0])}
        return {}

    # ------------------------------------------------------------------ assumptions
    def resolve_assumptions(self) -> list[ResolvedAssumption]:
        out: list[ResolvedAssumption] = []
        for a in self.spec.assumptions:
            if a.formula is None:
                continue
            res = self.resolve_assumption(a)
            if res is not None:
                out.append(res)
        return out

    def supported_assumption(self, a: AssumeDecl) -> bool:
        """Whether the assumption is a Boolean combination of safety, recurrence and
        persistence properties (what :func:`hrspec.solver.aa_general.assumption_from_ltl`
        takes); reported at the ``assume`` line, in the user's formula, when not. Decided
        conjunct by conjunct (the class is closed under conjunction), each up to the names of
        its atoms."""
        from hrspec.errors import UnsupportedFormulaError

        assert a.formula is not None
        for c in _conjuncts(a.formula):
            if not _unsupported(_canonical(c)):
                continue
            try:
                _general_assumption(c)
            except UnsupportedFormulaError as exc:  # the same verdict, naming the user's atoms
                why = _QUOTED_ATOM.sub(r"\1", str(exc)).removeprefix("assumption ")
                text = f"forall {a.variable.text} in doors: {a.text}" if a.variable else a.text
                self.err(f"assumption `{text}` is not supported: {why}", a.line, a.column,
                         "use recurrence (G F open(d), G (p -> F q)), safety (G safe), "
                         "persistence (F G open(d)) and conjunctions and disjunctions of them")
                return False
        return True

    def resolve_assumption(self, a: AssumeDecl) -> ResolvedAssumption | None:
        assert a.formula is not None
        if not self.supported_assumption(a):
            return None
        default = (a.line, a.column)
        if a.variable is None:
            f = self.mangle_formula(a.formula, a.atom_positions, default)
            if f is None:
                return None
            return ResolvedAssumption(f, _conjuncts(f), a.text, a.line, a.column)
        if a.domain is None or a.domain.text != "doors":
            return None
        var = a.variable.text
        if var in self.doors_decl:
            self.err(f"the forall variable {var!r} is also a door name", a.variable.line,
                     a.variable.column, "pick another variable name")
            return None
        instances = []
        for door in self.doors_decl:  # file order
            f = self.mangle_formula(a.formula, a.atom_positions, default, {var: door})
            if f is None:
                return None
            instances.append(f)
        if not instances:
            return ResolvedAssumption(A.TRUE, (), a.text, a.line, a.column)
        f = A.and_(*instances)
        return ResolvedAssumption(f, _conjuncts(f), a.text, a.line, a.column)

    # ------------------------------------------------------------------ scenarios
    def resolve_scenarios(self) -> list[ResolvedScenario]:
        out = []
        names: dict[str, Name] = {}
        for s in self.spec.scenarios:
            if s.name.text in names:
                first = names[s.name.text]
                self.err(f"duplicate scenario name {s.name.text!r} (first at {first.line}:"
                         f"{first.column})", s.name.line, s.name.column)
            names[s.name.text] = s.name
            env, expects, done = [], [], None
            visits: list[ResolvedVisits] = []
            ok = True
            for st in s.statements:
                if isinstance(st, EnvStmt):
                    d = st.door.text
                    if d not in self.doors_decl:
                        self.err(f"scenario {s.name.text} names an unknown door {d!r}"
                                 + _did_you_mean(d, self.doors_decl), st.door.line, st.door.column,
                                 "doors: " + (", ".join(sorted(self.doors_decl)) or "none"))
                        ok = False
                        continue
                    env.append(ResolvedEnvAction(st.action, d, st.start, st.end))
                elif isinstance(st, ExpectStmt):
                    if st.formula is None:
                        ok = False
                        continue
                    f = self.mangle_formula(st.formula, st.atom_positions, (st.line, st.column))
                    if f is None:
                        ok = False
                        continue
                    expects.append(ResolvedExpectation(st.kind, f))
                elif isinstance(st, VisitsStmt):
                    f = None if st.formula is None else self.mangle_formula(
                        st.formula, st.atom_positions, (st.line, st.column))
                    if f is None or not self.state_formula(f, st):
                        ok = False
                        continue
                    visits.append(ResolvedVisits(f, st.count, st.within, st.text))
                elif isinstance(st, DoneStmt):
                    if self.infinite_top():
                        self.err("`expect done within` cannot hold: the top task is an (ltl) "
                                 "task, so the play never ends DONE", st.line, st.column,
                                 "count laps instead: `expect visits FORMULA at least N within M`")
                        ok = False
                    if done is not None:
                        self.err("a second `expect done within`", st.line, st.column)
                        ok = False
                    done = st.within
            if ok:
                out.append(ResolvedScenario(s.name.text, tuple(env), tuple(expects), done,
                                            tuple(visits)))
        return out

    def infinite_top(self) -> bool:
        """Whether the spec's top task is written ``task WORLD (ltl): ...``."""
        return any(t.logic == "ltl" and t.context.text == self.world_name
                   for t in self.spec.tasks)

    def state_formula(self, f: A.Formula, st: VisitsStmt) -> bool:
        """Whether the formula of ``expect visits`` is a condition on one step (reported at
        the line when not)."""
        if not any(n.op in A.TEMPORAL_OPS for n in A.postorder(f)):
            return True
        self.err(f"`expect visits` counts the steps where a condition holds: `{st.text}` has "
                 f"temporal operators", st.line, st.column,
                 "write a formula without X, F, G, U, R, W, M and last, e.g. "
                 "`expect visits at(f2) at least 3 within 2000`")
        return False

    # ------------------------------------------------------------------ warnings
    def check_reachability(self, world: World, tasks: list[ResolvedTask]) -> None:
        have = {t.context for t in tasks}
        wdecl = self.spec.world
        assert wdecl is not None
        for f in world.floors:
            info = self.floors[f.name]
            for q in f.rooms:
                if q not in have:
                    e = info.rooms[q.split(".", 1)[1]]
                    self.warn(f"context {q} (room, layer 0) has no task; it gets `true`",
                              e.line, e.column, "missing-task")
            if f.name not in have:
                self.warn(f"context {f.name} (floor, layer 1) has no task; it gets `true`",
                          info.decl.name.line, info.decl.name.column, "missing-task")
        if world.name not in have:
            self.warn(f"context {world.name} (building, layer 2) has no task; it gets `true` "
                      f"(the top-layer task is named after the world: `task {world.name}: ...`)",
                      wdecl.name.line, wdecl.name.column, "missing-task")
        adj: dict[str, set[str]] = {q: set() for q in world.rooms}
        for d in world.doors.values():
            adj[d.rooms[0]].add(d.rooms[1])
            adj[d.rooms[1]].add(d.rooms[0])
        for s in world.stairs.values():
            adj[s.rooms[0]].add(s.rooms[1])
            adj[s.rooms[1]].add(s.rooms[0])
        start = world.room_of(world.start)
        seen = {start}
        queue = deque([start])
        while queue:
            for n in adj[queue.popleft()]:
                if n not in seen:
                    seen.add(n)
                    queue.append(n)
        for q in world.rooms:
            if q not in seen:
                fname, short = q.split(".", 1)
                e = self.floors[fname].rooms[short]
                self.warn(f"room {q} is unreachable from the start even with all doors open",
                          e.line, e.column, "unreachable-room")
        self.warnings.sort(key=lambda w: (w.line, w.column))


def _components(cells: list[tuple[int, int]]) -> list[list[tuple[int, int]]]:
    todo = set(cells)
    parts = []
    for seed in sorted(cells):
        if seed not in todo:
            continue
        todo.discard(seed)
        part = [seed]
        queue = deque([seed])
        while queue:
            r, c = queue.popleft()
            for n in ((r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)):
                if n in todo:
                    todo.discard(n)
                    part.append(n)
                    queue.append(n)
        parts.append(part)
    return parts


def _rename(f: A.Formula, mapping: dict[str, str]) -> A.Formula:
    def fn(node: A.Formula, args: tuple[A.Formula, ...]) -> A.Formula:
        if node.op is A.Op.ATOM:
            assert node.name is not None
            return A.atom(mapping.get(node.name, node.name))
        return A.make(node.op, args, node.name)

    return A.fold(f, fn)


def _canonical(f: A.Formula) -> A.Formula:
    """``f`` with its atoms renamed ``a0``, ``a1``, ... in name order."""
    return _rename(f, {x: f"a{i}" for i, x in enumerate(sorted(A.atoms_of(f)))})


@functools.lru_cache(maxsize=1024)
def _unsupported(f: A.Formula) -> bool:
    """Whether :func:`hrspec.solver.aa_general.assumption_from_ltl` refuses ``f`` (a size
    limit counts as accepted: a run meets it in the contexts' own conjuncts, with its
    message)."""
    from hrspec.errors import UnsupportedFormulaError

    try:
        _general_assumption(f)
    except UnsupportedFormulaError:
        return True
    except HrspecError:
        return False
    return False


def _general_assumption(f: A.Formula) -> object:
    """:func:`hrspec.solver.aa_general.assumption_from_ltl` of ``f``."""
    from hrspec.solver.aa_general import assumption_from_ltl

    return assumption_from_ltl(f)


def _conjuncts(f: A.Formula) -> tuple[A.Formula, ...]:
    if f.op is A.Op.AND:
        out: list[A.Formula] = []
        for a in f.args:
            for c in _conjuncts(a):
                if c not in out:
                    out.append(c)
        return tuple(out)
    if f.op is A.Op.TRUE:
        return ()
    return (f,)
