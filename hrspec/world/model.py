"""The resolved world: floors, rooms, doors, stairs, items and the start cell.

Names: floors are ``f1``; rooms, doors' and items' rooms are qualified ``f1.hall``;
doors, stairs and items have building-wide names.  Atoms (docs/dsl.md) are mangled with
:func:`mangle`: ``at(f1.hall)`` → ``at_f1_hall``, ``at(f1)`` → ``at_f1``,
``open(d1)`` → ``open_d1``, ``holding(bottle)`` → ``holding_bottle``.  Above the cell layer a
door the robot saw shut is ``closed_d1`` (:func:`closed_atom`; no DSL spelling).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

__all__ = [
    "Cell", "Room", "Door", "Stair", "Item", "Floor", "World", "Pose",
    "mangle", "at_atom", "open_atom", "closed_atom", "holding_atom",
]


def mangle(name: str) -> str:
    """Lower-case atom spelling of a (qualified) name: ``f1.Hall`` → ``f1_hall``."""
    return name.lower().replace(".", "_")


def at_atom(place: str) -> str:
    """Atom of ``at(place)`` for a floor or qualified room name."""
    return "at_" + mangle(place)


def open_atom(door: str) -> str:
    """Atom of ``open(door)``."""
    return "open_" + mangle(door)


def closed_atom(door: str) -> str:
    """Atom of "``door`` was observed closed" (floor-layer env states only)."""
    return "closed_" + mangle(door)


def holding_atom(item: str) -> str:
    """Atom of ``holding(item)``."""
    return "holding_" + mangle(item)


@dataclass(frozen=True, slots=True, order=True)
class Cell:
    """A map cell: floor name and 0-based (row, col) in the dedented map."""

    floor: str
    row: int
    col: int
    _hash: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not self.floor or self.row < 0 or self.col < 0:
            raise ValueError(f"bad cell {self.floor!r} {self.row},{self.col}")
        object.__setattr__(self, "_hash", hash((self.floor, self.row, self.col)))

    def __hash__(self) -> int:  # cells key every local game's vertex map: hash once
        return self._hash

    def __reduce__(self) -> tuple[type[Cell], tuple[str, int, int]]:
        return (Cell, (self.floor, self.row, self.col))

    def __str__(self) -> str:
        return f"{self.floor}:{self.row},{self.col}"


@dataclass(frozen=True, slots=True)
class Pose:
    """Layer-0 system state: the robot's cell and the set of items it holds."""

    cell: Cell
    held: frozenset[str] = frozenset()
    _hash: int = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.cell, Cell):
            raise TypeError("Pose.cell must be a Cell")
        if not isinstance(self.held, frozenset):
            raise TypeError("Pose.held must be a frozenset")
        object.__setattr__(self, "_hash", hash((self.cell, self.held)))

    def __hash__(self) -> int:
        return self._hash

    def __reduce__(self) -> tuple[type[Pose], tuple[Cell, frozenset[str]]]:
        return (Pose, (self.cell, self.held))

    def __lt__(self, other: Pose) -> bool:
        return self.order_key() < other.order_key()

    def order_key(self) -> tuple:
        """The poses' order as a key: by cell, then by the sorted held items (frozensets do
        not order)."""
        c = self.cell
        return (c.floor, c.row, c.col, sorted(self.held))

    def __str__(self) -> str:
        held = "+" + "+".join(sorted(self.held)) if self.held else ""
        return f"{self.cell}{held}"


@dataclass(frozen=True, slots=True)
class Room:
    """A room: qualified ``name`` (``f1.hall``), its floor, map glyph and cells."""

    name: str
    floor: str
    glyph: str
    cells: frozenset[Cell]

    def __post_init__(self) -> None:
        if self.name.split(".")[0] != self.floor or "." not in self.name:
            raise ValueError(f"room name {self.name!r} must be qualified by its floor {self.floor!r}")
        if not self.cells:
            raise ValueError(f"room {self.name} has no cells")
        if any(c.floor != self.floor for c in self.cells):
            raise ValueError(f"room {self.name} has cells on another floor")

    @property
    def short(self) -> str:
        """The unqualified room name (``hall``)."""
        return self.name.split(".", 1)[1]


@dataclass(frozen=True, slots=True)
class Door:
    """A door on a wall cell; ``sides[i]`` is the room cell of ``rooms[i]`` next to it."""

    name: str
    floor: str
    cell: Cell
    sides: tuple[Cell, Cell]
    rooms: tuple[str, str]

    def __post_init__(self) -> None:
        if self.rooms[0] == self.rooms[1]:
            raise ValueError(f"door {self.name} joins room {self.rooms[0]} to itself")
        if len(self.sides) != 2 or any(c.floor != self.floor for c in self.sides):
            raise ValueError(f"door {self.name} must have two side cells on floor {self.floor}")

    def other(self, cell: Cell) -> Cell:
        """The side cell opposite ``cell``."""
        return self.sides[1] if cell == self.sides[0] else self.sides[0]


@dataclass(frozen=True, slots=True)
class Stair:
    """A stair linking ``cells[0]`` in ``rooms[0]`` with ``cells[1]`` in ``rooms[1]`` (two floors)."""

    name: str
    cells: tuple[Cell, Cell]
    rooms: tuple[str, str]

    def __post_init__(self) -> None:
        if self.cells[0].floor == self.cells[1].floor:
            raise ValueError(f"stair {self.name} must link two different floors")

    def other(self, cell: Cell) -> Cell:
        """The stair cell at the other end."""
        return self.cells[1] if cell == self.cells[0] else self.cells[0]


@dataclass(frozen=True, slots=True)
class Item:
    """An item the robot may pick up in ``cell`` (of room ``room``)."""

    name: str
    cell: Cell
    room: str

    def __post_init__(self) -> None:
        if self.room.split(".")[0] != self.cell.floor:
            raise ValueError(f"item {self.name}: room {self.room} is not on floor {self.cell.floor}")


@dataclass(frozen=True, slots=True)
class Floor:
    """A floor: its map rows (dedented) and the qualified names of its rooms and doors."""

    name: str
    rows: tuple[str, ...]
    rooms: tuple[str, ...]
    doors: tuple[str, ...]

    def __post_init__(self) -> None:
        if "." in self.name or not self.name:
            raise ValueError(f"bad floor name {self.name!r}")


_NONE: tuple[tuple[str, ...], ...] = ((), (), ())


def _freeze(mapping: Mapping) -> Mapping:
    return MappingProxyType(dict(mapping))


@dataclass(frozen=True, slots=True, eq=False)
class World:
    """A resolved building (hashable by identity, so it can key caches).

    Attributes
    ----------
    name : str
        The world's name; it is also the top-layer context's name.
    floors : tuple of Floor
        In file order.
    rooms, doors, stairs, items : Mapping
        By (qualified, for rooms) name; values :class:`Room`, :class:`Door`, :class:`Stair`,
        :class:`Item`.
    start : Cell
        The robot's initial cell.
    cell_room : Mapping[Cell, str]
        Qualified room of every room cell.
    """

    name: str
    floors: tuple[Floor, ...]
    rooms: Mapping[str, Room]
    doors: Mapping[str, Door]
    stairs: Mapping[str, Stair]
    items: Mapping[str, Item]
    start: Cell
    cell_room: Mapping[Cell, str] = field(repr=False)
    # indexes, set by __post_init__
    _door_at: Mapping[Cell, tuple[str, ...]] = field(repr=False, init=False)
    _stair_at: Mapping[Cell, str] = field(repr=False, init=False)
    _item_at: Mapping[Cell, tuple[str, ...]] = field(repr=False, init=False)
    _by_room: Mapping[str, tuple[tuple[str, ...], tuple[str, ...], tuple[str, ...]]] = field(
        repr=False, init=False)
    _by_floor: Mapping[str, tuple[Floor, tuple[str, ...]]] = field(repr=False, init=False)

    def __post_init__(self) -> None:
        floors = {f.name for f in self.floors}
        if len(floors) != len(self.floors):
            raise ValueError("duplicate floor names")
        if self.name in floors or self.name in self.rooms:
            raise ValueError(f"world name {self.name!r} clashes with a floor or room")
        for room in self.rooms.values():
            if room.floor not in floors:
                raise ValueError(f"room {room.name} on unknown floor")
        if self.start not in self.cell_room:
            raise ValueError(f"start cell {self.start} is not a room cell")
        for name in ("rooms", "doors", "stairs", "items", "cell_room"):
            object.__setattr__(self, name, _freeze(getattr(self, name)))
        door_at: dict[Cell, list[str]] = {}
        for d in self.doors.values():
            for c in d.sides:
                door_at.setdefault(c, []).append(d.name)
        stair_at = {c: s.name for s in self.stairs.values() for c in s.cells}
        item_at: dict[Cell, list[str]] = {}
        for it in self.items.values():
            item_at.setdefault(it.cell, []).append(it.name)
        object.__setattr__(self, "_door_at", _freeze({c: tuple(sorted(v)) for c, v in door_at.items()}))
        object.__setattr__(self, "_stair_at", _freeze(stair_at))
        object.__setattr__(self, "_item_at", _freeze({c: tuple(sorted(v)) for c, v in item_at.items()}))
        # per room: its doors, items and stairs; per floor: the floor and its stairs (sorted)
        by_room: dict[str, tuple[list[str], list[str], list[str]]] = {r: ([], [], []) for r in self.rooms}
        for d in self.doors.values():
            for r in set(d.rooms):
                by_room.setdefault(r, ([], [], []))[0].append(d.name)
        for it in self.items.values():
            by_room.setdefault(it.room, ([], [], []))[1].append(it.name)
        by_floor: dict[str, list[str]] = {f.name: [] for f in self.floors}
        for s in self.stairs.values():
            for r in set(s.rooms):
                by_room.setdefault(r, ([], [], []))[2].append(s.name)
            for f in {c.floor for c in s.cells}:
                by_floor.setdefault(f, []).append(s.name)
        object.__setattr__(self, "_by_room", _freeze(
            {r: tuple(tuple(sorted(x)) for x in v) for r, v in by_room.items()}))
        object.__setattr__(self, "_by_floor", _freeze(
            {f.name: (f, tuple(sorted(by_floor[f.name]))) for f in self.floors}))

    # -- lookups ------------------------------------------------------------------------
    def floor(self, name: str) -> Floor:
        """The floor called ``name``."""
        return self._by_floor[name][0]

    def room_of(self, cell: Cell) -> str:
        """Qualified room of a room cell."""
        return self.cell_room[cell]

    def floor_of_room(self, room: str) -> str:
        """Floor of a qualified room name."""
        return self.rooms[room].floor

    def doors_at(self, cell: Cell) -> tuple[str, ...]:
        """Doors having ``cell`` as a side cell."""
        return self._door_at.get(cell, ())

    def stair_at(self, cell: Cell) -> str | None:
        """The stair whose end is ``cell``, if any."""
        return self._stair_at.get(cell)

    def items_at(self, cell: Cell) -> tuple[str, ...]:
        """Items lying in ``cell``."""
        return self._item_at.get(cell, ())

    def room_doors(self, room: str) -> tuple[str, ...]:
        """Doors with a side in ``room``, sorted."""
        return self._by_room.get(room, _NONE)[0]

    def room_items(self, room: str) -> tuple[str, ...]:
        """Items lying in ``room``, sorted."""
        return self._by_room.get(room, _NONE)[1]

    def room_stairs(self, room: str) -> tuple[str, ...]:
        """Stairs with an end in ``room``, sorted."""
        return self._by_room.get(room, _NONE)[2]

    def floor_stairs(self, floor: str) -> tuple[str, ...]:
        """Stairs with an end on ``floor``, sorted."""
        return self._by_floor[floor][1]

    @property
    def item_names(self) -> tuple[str, ...]:
        """All item names, sorted."""
        return tuple(sorted(self.items))

    @property
    def floor_names(self) -> tuple[str, ...]:
        """Floor names in file order."""
        return tuple(f.name for f in self.floors)
