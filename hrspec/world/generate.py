"""Generated buildings: ``.hrs`` worlds of any size for scalability benchmarks.

A building has ``floors`` floors ``f1 … fF``; each floor holds ``rooms`` rooms ``r1 … rR`` of
``cells × cells`` cells laid out as a serpentine (boustrophedon) grid of ``rows`` room-rows
(``rows = floor(sqrt(R))``): row 0 runs left to right, row 1 right to left, and so on, so
``r1`` and ``rR`` are at the two ends of the snake. Walls are one cell thick.

* **Doors.** ``doors_per_wall`` doors on every wall shared by two grid-adjacent rooms
  (``doors="adjacent"``, the default) or only on the walls between rooms consecutive in the
  serpentine order (``doors="serpentine"``: the floor is a corridor of rooms). The door cells of
  a wall are chosen by ``seed``. Door names are ``d<floor>_<n>``.
* **Stairs.** Stair ``s<i>`` joins floor ``f<i>`` and ``f<i+1>`` at the same cell. It lies in
  ``rR`` (the far end of the snake) for odd ``i`` and in ``r1`` for even ``i``, so consecutive
  stairs alternate ends and the robot crosses every floor on its way up.
* **Start.** The corner cell of ``f1.r1``.

Missions (tasks use only the layer tasks of docs/dsl.md; every other context gets ``true``):

* ``reach`` — reach a target cell on the top floor. The cell holds an item ``target`` (cell-layer
  tasks see rooms, not cells, so the target cell is the item's cell) in the room at the other end
  of the top floor's snake from its arrival stair (``r1`` ... ``rR``). Tasks:
  ``building: F at(fF)``, ``fF: F at(fF.rT)``, ``fF.rT: F holding(target)``.
* ``patrol`` — visit one room per floor, then return to the start. The patrol room of a floor
  is its middle room ``r(R//2+1)``. The building task visits every floor in order and comes back:
  ``building: F (at(f2) & F (at(f3) & … F (at(fF) & F at(f1))…))`` (``true`` for one floor);
  floors ``f2 … fF`` get ``F at(fi.rP)``; floor ``f1`` gets ``F (at(f1.rP) & F at(f1.r1))``, which
  makes the robot visit the patrol room and come back to the start room each time it is on
  floor 1 (on its way out and on its return; the mission is done back in ``f1.r1``).
* ``patrol-forever`` — the same rooms, again and again: the building task is the LTL
  recurrence ``building (ltl): G F at(f1) & … & G F at(fF)`` (the building layer sees floors
  only), and the floor tasks are those of ``patrol``, so that every visit of a floor visits its
  patrol room and every visit of ``f1`` also the start room ``f1.r1``. The play never ends; a
  lap visits every patrol room and ``f1.r1``. It needs at least two floors (on one floor the
  building task would be met without leaving the floor, and the floor's task only once).

The output always carries ``assume forall d in doors: G F open(d)``. :func:`generate_building`
returns the text; :func:`building_spec` loads it.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import TYPE_CHECKING

from hrspec.errors import HrspecError

if TYPE_CHECKING:
    from hrspec.world.build import LoadedSpec

__all__ = ["BuildingParams", "generate_building", "building_spec", "room_grid", "MISSIONS"]

MISSIONS = ("reach", "patrol", "patrol-forever")

_ROOM_LETTERS = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
_UP, _DOWN, _START, _ITEM = "^", "~", "@", "*"
# Door glyphs: digits, then punctuation the legend and map lexers accept, then letters not used
# by rooms on that floor (see _door_glyphs).
_DOOR_PUNCT = "0123456789!$%&+-:;<>?|.,'()[]`_"


@dataclass(frozen=True, slots=True)
class BuildingParams:
    """Parameters of :func:`generate_building` (see the module docstring)."""

    floors: int
    rooms: int
    cells: int
    doors_per_wall: int = 1
    seed: int = 0
    mission: str = "reach"
    doors: str = "adjacent"

    def __post_init__(self) -> None:
        if self.floors < 1:
            raise HrspecError(f"--floors must be at least 1, not {self.floors}")
        if not 2 <= self.rooms <= len(_ROOM_LETTERS):
            raise HrspecError(f"--rooms must be between 2 and {len(_ROOM_LETTERS)}, not {self.rooms}")
        if self.cells < 2:
            raise HrspecError(f"--cells must be at least 2 (a room's letter must survive its "
                              f"stair, start and target cells), not {self.cells}")
        if not 1 <= self.doors_per_wall <= self.cells:
            raise HrspecError(f"--doors-per-wall must be between 1 and --cells ({self.cells}), "
                              f"not {self.doors_per_wall}")
        if self.mission not in MISSIONS:
            raise HrspecError(f"unknown mission {self.mission!r}; choose "
                              f"{', '.join(MISSIONS[:-1])} or {MISSIONS[-1]}")
        if self.mission == "patrol-forever" and self.floors < 2:
            raise HrspecError("--mission patrol-forever needs --floors 2 or more: the building "
                              "task sees floors only, so one floor would be patrolled once")
        if self.doors not in ("adjacent", "serpentine"):
            raise HrspecError(f"unknown door layout {self.doors!r}; choose adjacent or serpentine")

    @property
    def name(self) -> str:
        """Spec name ``building_F_R_C_<mission>`` (plus ``_kK`` / ``_s`` when not default)."""
        extra = (f"_k{self.doors_per_wall}" if self.doors_per_wall != 1 else "") + (
            "_s" if self.doors == "serpentine" else "")
        mission = self.mission.replace("-", "_")
        return f"building_{self.floors}_{self.rooms}_{self.cells}_{mission}{extra}"


def room_grid(rooms: int) -> tuple[int, int, list[tuple[int, int]]]:
    """(room rows, room columns, grid position of room i in serpentine order)."""
    rows = max(1, math.isqrt(rooms))
    cols = math.ceil(rooms / rows)
    pos = []
    for i in range(rooms):
        rr, k = divmod(i, cols)
        cc = k if rr % 2 == 0 else cols - 1 - k
        pos.append((rr, cc))
    return rows, cols, pos


def _door_glyphs(room_letters: str) -> list[str]:
    pool = list(_DOOR_PUNCT) + [ch for ch in _ROOM_LETTERS if ch not in room_letters]
    return pool


def _stair_room(i: int, rooms: int) -> int:
    """Index (serpentine order) of the room holding stair s<i> (joining f<i> and f<i+1>)."""
    return rooms - 1 if i % 2 == 1 else 0


def _arrival_room(floor: int, rooms: int) -> int:
    """Room where the robot arrives on floor ``floor`` (1-based): the start room on f1."""
    return 0 if floor == 1 else _stair_room(floor - 1, rooms)


@dataclass(frozen=True, slots=True)
class _Layout:
    """The grid of one floor (the same on every floor) and its door cells."""

    p: BuildingParams
    pos: list[tuple[int, int]]  # grid position of each room, in serpentine order
    height: int
    width: int
    walls: list[tuple[int, int, str]]  # (room a, room b right of / below a, "v" or "h")
    offsets: list[list[int]]  # door offsets along each wall
    door_glyphs: list[str]

    def origin(self, i: int) -> tuple[int, int]:
        """The map cell of the top left corner of room ``i``."""
        rr, cc = self.pos[i]
        step = self.p.cells + 1
        return rr * step + 1, cc * step + 1


def _layout(p: BuildingParams) -> _Layout:
    R, C = p.rooms, p.cells
    rows, cols, pos = room_grid(R)
    index_at = {rc: i for i, rc in enumerate(pos)}
    rng = random.Random(p.seed)
    # walls between rooms: (room a, room b, orientation)
    walls: list[tuple[int, int, str]] = []
    for i in range(R):
        rr, cc = pos[i]
        for (dr, dc, orient) in ((0, 1, "v"), (1, 0, "h")):
            j = index_at.get((rr + dr, cc + dc))
            if j is None:
                continue
            if p.doors == "serpentine" and abs(i - j) != 1:
                continue
            walls.append((i, j, orient))   # j is right of / below i
    walls.sort(key=lambda w: (min(w[0], w[1]), max(w[0], w[1])))
    door_glyph_pool = _door_glyphs(_ROOM_LETTERS[:R])
    n_doors = len(walls) * p.doors_per_wall
    if n_doors > len(door_glyph_pool):
        raise HrspecError(f"{n_doors} doors per floor need more door glyphs than the "
                          f"{len(door_glyph_pool)} available; lower --doors-per-wall or --rooms")
    # door positions along each wall: the same on every floor (seeded), so stairs and the
    # serpentine stay aligned; offsets are 0..C-1 along the shared wall
    offsets = [sorted(rng.sample(range(C), p.doors_per_wall)) for _ in walls]
    return _Layout(p, pos, rows * (C + 1) + 1, cols * (C + 1) + 1, walls, offsets,
                   door_glyph_pool)


def _target_room(p: BuildingParams) -> int:
    """The room of the target item: the other end of the top floor's snake."""
    return (p.rooms - 1) - _arrival_room(p.floors, p.rooms)


def generate_building(p: BuildingParams) -> str:
    """The ``.hrs`` text of the building ``p``."""
    layout = _layout(p)
    out: list[str] = [
        f"// Generated by: hrspec generate building --floors {p.floors} --rooms {p.rooms} "
        f"--cells {p.cells} --doors-per-wall {p.doors_per_wall} --seed {p.seed} "
        f"--mission {p.mission}" + (" --doors serpentine" if p.doors == "serpentine" else ""),
        f"spec {p.name}",
        "",
        "world building {",
    ]
    for f in range(1, p.floors + 1):
        out += _floor_lines(layout, f)
    out.append("}")
    out.append("")
    out.append("assume forall d in doors: G F open(d)")
    out.append("")
    out += _mission_lines(p)
    return "\n".join(out) + "\n"


def _floor_lines(layout: _Layout, f: int) -> list[str]:
    """The ``floor`` block of floor ``f`` (1-based)."""
    p = layout.p
    R, C = p.rooms, p.cells
    letters = _ROOM_LETTERS[:R]
    grid = [["#"] * layout.width for _ in range(layout.height)]
    for i in range(R):
        r0, c0 = layout.origin(i)
        for dr in range(C):
            for dc in range(C):
                grid[r0 + dr][c0 + dc] = letters[i]
    legend: list[str] = [f"{letters[i]} = room r{i + 1}" for i in range(R)]
    n = 0
    for (a, _b, orient), offs in zip(layout.walls, layout.offsets):
        r0, c0 = layout.origin(a)
        for off in offs:
            g = layout.door_glyphs[n]
            n += 1
            if orient == "v":   # b is to the right of a: wall column c0 + C
                rr, cc = r0 + off, c0 + C
            else:               # b is below a: wall row r0 + C
                rr, cc = r0 + C, c0 + off
            grid[rr][cc] = g
            legend.append(f"{g} = door d{f}_{n}")
    taken: set[tuple[int, int]] = set()
    for i, (dr, dc), g, entry in _specials(p, f):
        r0, c0 = layout.origin(i)
        cell = (r0 + dr, c0 + dc)
        assert cell not in taken, "two special cells coincide"
        taken.add(cell)
        grid[cell[0]][cell[1]] = g
        legend.append(entry)
    return [f"  floor f{f} {{", '    map """', *("      " + "".join(row) for row in grid),
            '    """', "    legend {", *("      " + e for e in legend), "    }", "  }"]


def _specials(p: BuildingParams, f: int) -> list[tuple[int, tuple[int, int], str, str]]:
    """(room, cell offset in the room, glyph, legend entry) of the start, stairs and target
    of floor ``f``."""
    R, C = p.rooms, p.cells
    specials: list[tuple[int, tuple[int, int], str, str]] = []
    if f == 1:
        specials.append((0, (0, 0), _START, f"{_START} = start in r1"))
    if f < p.floors:   # stair up s<f>
        i = _stair_room(f, R)
        specials.append((i, (C - 1, C - 1), _UP, f"{_UP} = stair s{f} in r{i + 1}"))
    if f > 1:          # stair down s<f-1> (same cell as its upper end on the floor below)
        i = _stair_room(f - 1, R)
        specials.append((i, (C - 1, C - 1), _DOWN, f"{_DOWN} = stair s{f - 1} in r{i + 1}"))
    if f == p.floors and p.mission == "reach":
        target_room = _target_room(p)
        off = (C // 2, C // 2)
        if any(s[0] == target_room and s[1] == off for s in specials):
            off = (0, C - 1) if C > 1 else off
        specials.append((target_room, off, _ITEM, f"{_ITEM} = item target in r{target_room + 1}"))
    return specials


def _mission_lines(p: BuildingParams) -> list[str]:
    """The tasks of the mission (with a comment line)."""
    top = p.floors
    out: list[str] = []
    if p.mission == "reach":
        target_room = _target_room(p)
        out.append(f"// reach: the target item's cell in room r{target_room + 1} of the top floor")
        out.append(f"task building: F at(f{top})")
        out.append(f"task f{top}: F at(f{top}.r{target_room + 1})")
        out.append(f"task f{top}.r{target_room + 1}: F holding(target)")
        return out
    patrol_room = p.rooms // 2
    if p.mission == "patrol-forever":
        out.append(f"// patrol-forever: visit room r{patrol_room + 1} of every floor and f1.r1, "
                   "again and again")
        out.append("task building (ltl): "
                   + " & ".join(f"G F at(f{f})" for f in range(1, p.floors + 1)))
    else:
        out.append(f"// patrol: visit room r{patrol_room + 1} of every floor, then return to "
                   "f1.r1")
    if p.floors > 1 and p.mission == "patrol":
        inner = "at(f1)"
        for f in range(p.floors, 1, -1):
            inner = f"at(f{f}) & F " + (f"({inner})" if "&" in inner else inner)
        out.append(f"task building: F ({inner})")
    for f in range(1, p.floors + 1):
        if f == 1:
            out.append(f"task f1: F (at(f1.r{patrol_room + 1}) & F at(f1.r1))")
        else:
            out.append(f"task f{f}: F at(f{f}.r{patrol_room + 1})")
    return out


def building_spec(p: BuildingParams) -> LoadedSpec:
    """:func:`generate_building`, loaded and checked (a :class:`~hrspec.world.LoadedSpec`)."""
    from hrspec.world.build import load_spec

    return load_spec(generate_building(p), f"<{p.name}>")
