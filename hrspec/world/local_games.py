"""The local game graphs G^l_ν of a world (paper Sec. 4, Defs. ``def:Gl``, ``def:Gly``), one
class per layer, and the explicit flat game of a small world.

* :class:`RoomGame` (layer 0): the robot's poses in one room; the environment sets any
  configuration of the room's doors at every step.
* :class:`FloorGame` (layer 1): the rooms of one floor; an env state is what the robot
  observed of the doors of the room it was in at the previous step, with the observed
  ``holding_*`` atoms.  The environment sets any configuration of the current room's doors
  at every step.
* :class:`BuildingGame` (layer 2): the floors; env states the observed ``holding_*`` atoms
  (stairs are static).  It is the whole of G², with no exits.

Observing only the current room's doors at layer 1 is what keeps a floor game small: its env
states number ``Σ_rooms 2^doors(room)`` instead of ``2^doors(floor)``; a floor's assumptions are
read with unobserved doors counting in the environment's favour
(:func:`~hrspec.world.layering.observed_assumption`).  The abstract transitions are those Def.
``def:Gl`` gives for this world: above layer 0 every system move changes the room / floor (a
projected play only records changes), a room → room move exists exactly when a door between
them is open in the new env state or a stair joins them, and between two such moves the
observed holding set may grow by the items of the current room (layer 1) or of one
door-connected part of the current floor (layer 2).
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from operator import attrgetter
from typing import ClassVar

from hrspec.errors import LimitExceededError
from hrspec.world.layering import (State, check_context, context_of, env_atoms,
                                   floor_neighbours, initial_state, layering_of,
                                   neighbour_rooms, observations, observations_at, other_room,
                                   set_key, subsets)
from hrspec.world.model import Cell, Pose, World, at_atom, holding_atom, open_atom

__all__ = [
    "PoseSpace", "WorldLocalGame", "RoomGame", "FloorGame", "BuildingGame", "FlatGame",
    "local_game", "flat_game", "visible_atoms", "pose_moves",
]


#: Cells' order (``Cell`` orders by floor, row, column) as a key of plain tuples.
_CELL_ORDER = attrgetter("floor", "row", "col")


@dataclass(frozen=True, slots=True)
class PoseSpace(Sequence):
    """The lazy, immutable set ``{Pose(c, h) | c ∈ cells, h ⊆ items}`` as a sequence.

    Indexing enumerates cells in sorted order and, per cell, the held sets by bit mask,
    so ``len`` is ``len(cells) * 2**len(items)`` without building the poses.
    """

    cells: tuple[Cell, ...]
    items: tuple[str, ...]
    _cellset: frozenset[Cell] = field(init=False, repr=False, compare=False)
    _itemset: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if list(self.cells) != sorted(set(self.cells), key=_CELL_ORDER):
            raise ValueError("PoseSpace.cells must be sorted and distinct")
        if list(self.items) != sorted(set(self.items)):
            raise ValueError("PoseSpace.items must be sorted and distinct")
        object.__setattr__(self, "_cellset", frozenset(self.cells))
        object.__setattr__(self, "_itemset", frozenset(self.items))

    def __len__(self) -> int:
        return len(self.cells) << len(self.items)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        n = len(self)
        if i < 0:
            i += n
        if not 0 <= i < n:
            raise IndexError(i)
        k = len(self.items)
        cell, mask = self.cells[i >> k], i & ((1 << k) - 1)
        return Pose(cell, frozenset(self.items[j] for j in range(k) if mask >> j & 1))

    def __iter__(self) -> Iterator[Pose]:
        for i in range(len(self)):
            yield self[i]

    def __contains__(self, y: object) -> bool:
        return (isinstance(y, Pose) and y.cell in self._cellset
                and y.held <= self._itemset)


def pose_moves(world: World, x_new: frozenset[str], y: Pose) -> tuple[Pose, ...]:
    """δs^0(x', y): stay, a 4-neighbour of the same room, through a door open in ``x_new``,
    along a stair, or pick up an item of the cell; sorted."""
    c = y.cell
    out = {y}
    for n in _room_neighbours(world, c):
        out.add(Pose(n, y.held))
    for d in world.doors_at(c):
        if open_atom(d) in x_new:
            out.add(Pose(world.doors[d].other(c), y.held))
    s = world.stair_at(c)
    if s is not None:
        out.add(Pose(world.stairs[s].other(c), y.held))
    for item in world.items_at(c):
        if item not in y.held:
            out.add(Pose(c, y.held | {item}))
    return tuple(sorted(out, key=Pose.order_key))


def _room_neighbours(world: World, c: Cell) -> tuple[Cell, ...]:
    """The 4-neighbours of ``c`` in its room, memoised per world (the memo holds the last
    few worlds, so no other world takes their ids while an entry lives)."""
    hit = _NEIGHBOURS.get(id(world))
    if hit is None or hit[0] is not world:
        hit = _NEIGHBOURS[id(world)] = (world, {})
        if len(_NEIGHBOURS) > 8:
            del _NEIGHBOURS[next(iter(_NEIGHBOURS))]
    out = hit[1].get(c)
    if out is None:  # every cell of c's room at once, read off the room's own cells
        cells = world.rooms[world.room_of(c)].cells
        at = {(x.row, x.col): x for x in cells}
        for x in cells:
            hit[1][x] = tuple(n for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1))
                              if (n := at.get((x.row + dr, x.col + dc))) is not None)
        out = hit[1][c]
    return out


_NEIGHBOURS: dict[int, tuple[World, dict[Cell, tuple[Cell, ...]]]] = {}


def _held_part(x: frozenset[str]) -> frozenset[str]:
    return frozenset(a for a in x if a.startswith("holding_"))


@dataclass(frozen=True, slots=True, eq=False)
class WorldLocalGame:
    """The local game graph G^layer_context of a world (Def. ``def:Gly``), built lazily;
    :class:`RoomGame`, :class:`FloorGame` and :class:`BuildingGame` are its layers.

    Attributes
    ----------
    layer : int
        0, 1 or 2 (a class attribute).
    context : str
        Room ``f1.hall`` (layer 0), floor ``f1`` (layer 1) or the world's name (layer 2).
    env_atoms : tuple of str
        The local env variables, sorted; an env state is the frozenset of those that are true.
    inside : Sequence of State
        Y↓(context).  At layer 0 a lazy :class:`PoseSpace` (every cell of the room × every held
        set); at layers 1 and 2 a tuple of names.
    exits : Sequence of State
        Y↑(context): states outside the context one system move away (sinks).  Layer 0: a
        :class:`PoseSpace` of the cells beyond the room's doors and stairs; layer 1: rooms on
        other floors reached by a stair; layer 2: empty.
    """

    layer: ClassVar[int]
    context: str
    env_atoms: tuple[str, ...]
    inside: Sequence[State]
    exits: Sequence[State]
    world: World = field(repr=False)
    _env_set: frozenset[str] = field(init=False, repr=False, compare=False)
    _env_memo: dict = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if list(self.env_atoms) != sorted(set(self.env_atoms)):
            raise ValueError("env_atoms must be sorted and distinct")
        object.__setattr__(self, "_env_set", frozenset(self.env_atoms))
        object.__setattr__(self, "_env_memo", {})

    # -- membership ------------------------------------------------------------------
    def is_inside(self, y: State) -> bool:
        """y ∈ Y↓(context)."""
        return y in self.inside

    def is_exit(self, y: State) -> bool:
        """y ∈ Y↑(context)."""
        return y in self.exits

    def env_states(self) -> Iterator[frozenset[str]]:
        """X^layer_context = r(X^layer) (lazily): every subset of ``env_atoms``."""
        return subsets(self.env_atoms)

    def env_states_at(self, y: State) -> Iterator[frozenset[str]]:
        """The env states x of the env vertices (x, y) (lazily): every env state."""
        return subsets(self.env_atoms)

    def _check_x(self, x: frozenset[str]) -> frozenset[str]:
        x = x if type(x) is frozenset else frozenset(x)
        if not x <= self._env_set:
            extra = x - self._env_set
            raise ValueError(f"not local env atoms of {self.context}: {sorted(extra)}")
        return x

    # -- the graph -------------------------------------------------------------------
    def exit_context(self, y: State) -> str:
        """The neighbouring context ν' ∈ Post(context) the exit ``y`` belongs to."""
        if y not in self.exits:
            raise ValueError(f"{y} is not an exit of {self.context}")
        return context_of(self.world, self.layer, y)

    def _moves_from(self, y: State) -> bool:
        """True for an inside state, False for an exit (a sink); ValueError otherwise."""
        if y in self.exits:
            return False
        if y not in self.inside:
            raise ValueError(f"{y} is not a state of the local game of {self.context}")
        return True

    def env_moves(self, x: frozenset[str], y: State) -> tuple[frozenset[str], ...]:
        """δe^layer_context(x, y) for y inside (``()`` for exits)."""
        x = self._check_x(x)
        if not self._moves_from(y):
            return ()
        return self._env_moves(x, y)

    def sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        """δs^layer_context(x', y) for y inside (``()`` for exits, which are sinks)."""
        x_new = self._check_x(x_new)
        if not self._moves_from(y):
            return ()
        return self._sys_moves(x_new, y)

    def label(self, x: frozenset[str], y: State) -> frozenset[str]:
        """Atoms true in the letter (x, y): the true env atoms and the atoms of y's place."""
        return self._check_x(x) | self._place_atoms(y)

    def name(self, y: State) -> str:
        """Readable state name: the room / floor name."""
        return str(y)

    def door_reads(self, y: State) -> frozenset[str]:
        """The env atoms the system's moves from ``y`` read (the doors it may pass)."""
        return frozenset()

    def held_atoms(self, x: frozenset[str], y: State) -> frozenset[str]:
        """The ``holding_*`` atoms of the letter (x, y): the observed env atoms."""
        return _held_part(x)

    def env_move_counts(self) -> list[tuple[int, int]]:
        """Per inside state, how many env states its env vertices have and how many env
        moves each has at most (an explicit arena's environment edges, counted)."""
        nothing: frozenset[str] = frozenset()  # the moves read the held items only
        return [(self._env_state_count(y), len(self.env_moves(nothing, y)))
                for y in self.inside]

    def _env_state_count(self, y: State) -> int:
        """How many env states :meth:`env_states_at` gives at ``y``."""
        return 1 << len(self.env_atoms)

    def explicit_env_moves(self) -> int:
        """About how many environment moves the explicit arena of the game has (inside
        states × env states × env moves, counted without building them): every env state
        with every env move."""
        return len(self.inside) << (2 * len(self.env_atoms))

    def visible_atoms(self) -> tuple[str, ...]:
        """Atoms a task of the context may mention: its env atoms and every atom of a label
        of an inside or exit state (sorted)."""
        out = set(self.env_atoms) | {holding_atom(i) for i in self.world.items}
        return tuple(sorted(out | self._state_atoms()))

    # -- per layer -------------------------------------------------------------------
    def _env_moves(self, x: frozenset[str], y: State) -> tuple[frozenset[str], ...]:
        raise NotImplementedError

    def _sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        raise NotImplementedError

    def _place_atoms(self, y: State) -> frozenset[str]:
        raise NotImplementedError

    def _state_atoms(self) -> set[str]:
        raise NotImplementedError


@dataclass(frozen=True, slots=True, eq=False)
class RoomGame(WorldLocalGame):
    """G^0_room: the robot's poses in one room (cells × held items)."""

    layer: ClassVar[int] = 0

    @classmethod
    def of(cls, world: World, room: str) -> RoomGame:
        """The room game of ``room``."""
        items = world.item_names
        cells = world.rooms[room].cells
        exit_cells: set[Cell] = set()
        for d in world.room_doors(room):
            door = world.doors[d]
            exit_cells.update(side for side, r in zip(door.sides, door.rooms) if r != room)
        for name in world.room_stairs(room):
            s = world.stairs[name]
            exit_cells.update(s.other(c) for c, r in zip(s.cells, s.rooms) if r == room)
        return cls(room, env_atoms(world, 0, room),
                   PoseSpace(tuple(sorted(cells, key=_CELL_ORDER)), items),
                   PoseSpace(tuple(sorted(exit_cells, key=_CELL_ORDER)), items), world)

    @property
    def cells(self) -> tuple[Cell, ...]:
        """The room's cells, sorted."""
        return self.inside.cells  # type: ignore[attr-defined]

    @property
    def exit_cells(self) -> tuple[Cell, ...]:
        """The cells one move beyond the room's doors and stairs, sorted."""
        return self.exits.cells  # type: ignore[attr-defined]

    def _env_moves(self, x: frozenset[str], y: State) -> tuple[frozenset[str], ...]:
        out = self._env_memo.get(None)  # every door state, wherever the robot is
        if out is None:
            out = self._env_memo[None] = tuple(subsets(self.env_atoms))
        return out

    def explicit_env_moves(self) -> int:
        """Inside states × door states × door states."""
        return len(self.inside) << (2 * len(self.world.room_doors(self.context)))

    def env_move_counts(self) -> list[tuple[int, int]]:
        """Every env state at every pose, each with every env move."""
        n = 2 ** len(self.env_atoms)
        return [(n, n)] * len(self.inside)

    def _sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        if not isinstance(y, Pose):
            raise TypeError("a room game's states are poses")
        return pose_moves(self.world, x_new, y)

    def _place_atoms(self, y: State) -> frozenset[str]:
        if not isinstance(y, Pose):
            raise TypeError("a room game's states are poses")
        room = self.world.room_of(y.cell)
        return frozenset({at_atom(room), at_atom(y.cell.floor)}
                         | {holding_atom(i) for i in y.held})

    def _state_atoms(self) -> set[str]:
        w = self.world
        return {a for c in set(self.cells) | set(self.exit_cells)
                for a in (at_atom(w.room_of(c)), at_atom(c.floor))}

    def name(self, y: State) -> str:
        """Readable state name: ``f1.hall@4,4+bottle``."""
        if isinstance(y, Pose):
            held = "+" + "+".join(sorted(y.held)) if y.held else ""
            return f"{self.world.room_of(y.cell)}@{y.cell.row},{y.cell.col}{held}"
        return str(y)

    def door_reads(self, y: State) -> frozenset[str]:
        """The ``open_*`` atoms of the doors at the pose's cell."""
        if not isinstance(y, Pose):
            raise TypeError("a room game's states are poses")
        return frozenset(open_atom(d) for d in self.world.doors_at(y.cell))

    def held_atoms(self, x: frozenset[str], y: State) -> frozenset[str]:
        """The ``holding_*`` atoms of the pose's items."""
        if not isinstance(y, Pose):
            raise TypeError("a room game's states are poses")
        return frozenset(holding_atom(i) for i in y.held)


@dataclass(frozen=True, slots=True, eq=False)
class FloorGame(WorldLocalGame):
    """G^1_floor: the rooms of one floor, observing the doors of the robot's room."""

    layer: ClassVar[int] = 1

    @classmethod
    def of(cls, world: World, floor: str) -> FloorGame:
        """The floor game of ``floor``."""
        exits: set[str] = set()
        for name in world.floor_stairs(floor):
            s = world.stairs[name]
            exits.update(other_room(s.rooms, r) for c, r in zip(s.cells, s.rooms)
                         if c.floor == floor)
        return cls(floor, env_atoms(world, 1, floor), tuple(sorted(world.floor(floor).rooms)),
                   tuple(sorted(exits)), world)

    def env_states(self) -> Iterator[frozenset[str]]:
        """X^1_floor = r(X^1) (lazily): every observation of one room's doors, restricted to
        the floor's doors, with every held set."""
        w = self.world
        doors = set(w.floor(self.context).doors)
        seen = {o for y in self.inside for o in observations(w.room_doors(str(y)))}
        if any(not doors & set(w.room_doors(r)) for r in w.rooms):
            seen.add(frozenset())  # r(x) of a room's observation that sees none of the doors
        return self._with_held(sorted(seen, key=set_key))

    def env_states_at(self, y: State) -> Iterator[frozenset[str]]:
        """The env states x of the env vertices (x, y) (lazily): x observes the doors of the
        room the robot came from — y's room or a neighbour — or no door, when y is reached by
        a stair from another floor."""
        return self._with_held(observations_at(self.world, str(y)))

    def _env_state_count(self, y: State) -> int:
        held = sum(1 for a in self.env_atoms if a.startswith("holding_"))
        return len(observations_at(self.world, str(y))) << held

    def explicit_env_moves(self) -> int:
        """Per room, the observations its letters may carry × the room's door states × the
        held sets (twice: before and after a move)."""
        w = self.world
        held = sum(1 for a in self.env_atoms if a.startswith("holding_"))
        total = 0
        for room in map(str, self.inside):
            seen = 1 << len(w.room_doors(room))
            seen += sum(1 << len(w.room_doors(r)) for r in neighbour_rooms(w, room))
            total += (seen << len(w.room_doors(room))) << (2 * held)
        return total

    def _with_held(self, seen: Iterable[frozenset[str]]) -> Iterator[frozenset[str]]:
        held = [a for a in self.env_atoms if a.startswith("holding_")]
        return (o | h for o in seen for h in subsets(held))

    def _env_moves(self, x: frozenset[str], y: State) -> tuple[frozenset[str], ...]:
        held = _held_part(x)
        out = self._env_memo.get((held, y))  # the moves read the held items only
        if out is None:
            w = self.world
            new = [holding_atom(i) for i in w.room_items(str(y)) if holding_atom(i) not in held]
            gains = list(subsets(sorted(new)))
            out = self._env_memo[(held, y)] = tuple(sorted(
                (d | held | g for d in observations(w.room_doors(str(y))) for g in gains),
                key=set_key))
        return out

    def _sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        w, room = self.world, str(y)
        out = {other_room(w.doors[d].rooms, room) for d in w.room_doors(room)
               if open_atom(d) in x_new}
        out.update(other_room(w.stairs[s].rooms, room) for s in w.room_stairs(room))
        out.discard(room)
        return tuple(sorted(out))

    def _place_atoms(self, y: State) -> frozenset[str]:
        return frozenset({at_atom(str(y)), at_atom(self.world.floor_of_room(str(y)))})

    def _state_atoms(self) -> set[str]:
        w = self.world
        return {a for r in list(self.inside) + list(self.exits)
                for a in (at_atom(str(r)), at_atom(w.floor_of_room(str(r))))}

    def door_reads(self, y: State) -> frozenset[str]:
        """The ``open_*`` atoms of the doors of room ``y`` (none at an exit)."""
        if self.is_exit(y):
            return frozenset()
        return frozenset(open_atom(d) for d in self.world.room_doors(str(y)))


@dataclass(frozen=True, slots=True, eq=False)
class BuildingGame(WorldLocalGame):
    """G^2: the floors of the building (the whole top layer; no exits)."""

    layer: ClassVar[int] = 2

    @classmethod
    def of(cls, world: World, building: str) -> BuildingGame:
        """The building game (``building`` is the world's name)."""
        return cls(building, env_atoms(world, 2, building), tuple(sorted(world.floor_names)),
                   (), world)

    def _env_moves(self, x: frozenset[str], y: State) -> tuple[frozenset[str], ...]:
        w, held = self.world, _held_part(x)
        gains: set[frozenset[str]] = set()
        for part in _floor_parts(w, str(y)):
            new = sorted(holding_atom(i) for r in part for i in w.room_items(r)
                         if holding_atom(i) not in held)
            gains.update(subsets(new))
        return tuple(sorted((held | g for g in gains), key=set_key))

    def _sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        return floor_neighbours(self.world, str(y))

    def _place_atoms(self, y: State) -> frozenset[str]:
        return frozenset({at_atom(str(y))})

    def _state_atoms(self) -> set[str]:
        return {at_atom(f) for f in self.world.floor_names}


def _floor_parts(world: World, floor: str) -> tuple[frozenset[str], ...]:
    """Rooms of ``floor`` grouped by door connectivity (doors all open)."""
    rooms = list(world.floor(floor).rooms)
    parent = {r: r for r in rooms}

    def find(r: str) -> str:
        while parent[r] != r:
            parent[r] = parent[parent[r]]
            r = parent[r]
        return r

    for d in world.floor(floor).doors:
        a, b = world.doors[d].rooms
        parent[find(a)] = find(b)
    groups: dict[str, set[str]] = {}
    for r in rooms:
        groups.setdefault(find(r), set()).add(r)
    return tuple(frozenset(g) for g in groups.values())


_GAMES: tuple[type[RoomGame] | type[FloorGame] | type[BuildingGame], ...] = (
    RoomGame, FloorGame, BuildingGame)


def local_game(world: World, layer: int, context: str) -> WorldLocalGame:
    """G^layer_context for ``world``: a :class:`RoomGame`, :class:`FloorGame` or
    :class:`BuildingGame`, built once and kept by the world's
    :func:`~hrspec.world.layering.layering_of`.

    Raises
    ------
    ValueError
        If ``context`` is not a context of ``layer``.
    """
    games = layering_of(world).games
    g = games.get((layer, context))
    if g is None:
        check_context(world, layer, context)
        g = games[(layer, context)] = _GAMES[layer].of(world, context)
    return g


def visible_atoms(world: World, layer: int, context: str) -> tuple[str, ...]:
    """Atoms a task of ``context`` may mention: its env atoms and every atom of a label of
    an inside or exit state (sorted)."""
    return local_game(world, layer, context).visible_atoms()


@dataclass(frozen=True, slots=True, eq=False)
class FlatGame:
    """The whole layer-0 game graph G of a (small) world, explicitly.

    ``env_states`` are all subsets of the ``open_*`` atoms, ``sys_states`` every pose.
    """

    world: World = field(repr=False)
    env_atoms: tuple[str, ...]
    env_states: tuple[frozenset[str], ...]
    sys_states: tuple[Pose, ...]
    initial: Pose

    def env_moves(self, x: frozenset[str], y: Pose) -> tuple[frozenset[str], ...]:
        """δe(x, y): every door configuration."""
        return self.env_states

    def sys_moves(self, x_new: frozenset[str], y: Pose) -> tuple[Pose, ...]:
        """δs(x', y), see :func:`pose_moves`."""
        return pose_moves(self.world, x_new, y)

    def label(self, x: frozenset[str], y: Pose) -> frozenset[str]:
        """Atoms true in (x, y): open doors, ``at_<room>``, ``at_<floor>``, ``holding_*``."""
        return (frozenset(x) | {at_atom(self.world.room_of(y.cell)), at_atom(y.cell.floor)}
                | {holding_atom(i) for i in y.held})


def flat_game(world: World, max_states: int = 200_000) -> FlatGame:
    """The explicit layer-0 game of ``world``.

    Raises
    ------
    LimitExceededError
        If |X| · |Y| exceeds ``max_states``.
    """
    env = tuple(sorted(open_atom(d) for d in world.doors))
    n_sys = len(world.cell_room) << len(world.items)
    n = (1 << len(env)) * n_sys
    if n > max_states:
        raise LimitExceededError(f"the flat game has {n} env×sys states, more than "
                                 f"max_states={max_states}")
    space = PoseSpace(tuple(sorted(world.cell_room, key=_CELL_ORDER)), world.item_names)
    return FlatGame(world, env, tuple(subsets(env)), tuple(space), initial_state(world))
