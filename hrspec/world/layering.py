"""The layering of a world: cells < rooms < floors < building (paper Sec. 3, ``equ:layers``).

Layers (L = 2):

* layer 0 — system state :class:`~hrspec.world.model.Pose` (cell, held items); env state the
  set of ``open_<door>`` atoms that are true.  Context: a room (qualified name ``f1.hall``).
* layer 1 — system state a qualified room name; env state what the robot observed of the doors
  of the room it was in at the previous step (``open_d`` or ``closed_d`` for each of them,
  nothing for the floor's other doors) ∪ observed ``holding_*`` atoms.  Context: a floor
  (``f1``).
* layer 2 — system state a floor name; env state the observed ``holding_*`` atoms (stairs are
  static).  Context: the building (the world's name, ``building`` in the reference spec).

Env states are always ``frozenset[str]`` of the env atoms that are true.  This module holds
the abstraction maps α_s, α_e, the restriction r^l_ν, the contexts of each layer and their
neighbours ``Post``, and what a floor observes of the doors; the local game graphs built on
them are in :mod:`hrspec.world.local_games`.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Hashable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op
from hrspec.logic.nnf import nnf
from hrspec.world.model import Pose, World, closed_atom, holding_atom, open_atom

__all__ = [
    "State", "TOP_LAYER", "LAYERS", "WorldLayering", "layering_of", "alpha_s", "alpha_e", "restrict",
    "contexts", "context_of", "check_context", "post", "initial_state", "neighbour_rooms",
    "other_room", "floor_neighbours", "env_atoms", "observe", "observations",
    "observations_at", "observed_assumption", "subsets", "set_key",
]

State = Pose | str

#: The highest layer L of a world's layering (the building).
TOP_LAYER = 2

#: Entries a :class:`WorldLayering` remembers of its abstractions before it starts afresh.
MEMO_LIMIT = 1 << 16

#: The layers of a world, bottom (cells) to top (the building).
LAYERS = (0, 1, 2)


def subsets(atoms: Sequence[str]) -> Iterator[frozenset[str]]:
    """Every subset of ``atoms``, by size, then in the order of ``atoms`` (lazily)."""
    for k in range(len(atoms) + 1):
        for combo in itertools.combinations(atoms, k):
            yield frozenset(combo)


def set_key(s: frozenset[str]) -> tuple[int, list[str]]:
    """The sort key of an env state: by size, then by its sorted atoms."""
    return (len(s), sorted(s))


def alpha_s(world: World, layer: int, y: State) -> State:
    """α_s^layer: a layer-(layer-1) system state to its layer-``layer`` state (layer 1 or 2)."""
    if layer == 1:
        if not isinstance(y, Pose):
            raise TypeError("alpha_s(1) maps a Pose")
        return world.room_of(y.cell)
    if layer == 2:
        return world.floor_of_room(str(y))
    raise ValueError(f"alpha_s is defined for layers 1 and 2, not {layer}")


def alpha_e(world: World, layer: int, x: frozenset[str], y_prev: State) -> frozenset[str]:
    """α_e^layer(x, y): env state of layer ``layer`` from the env state below and the
    *previous* system state below (docs/semantics.md).

    Layer 1 keeps the doors of ``y_prev``'s room, each as ``open_d`` or ``closed_d``, and adds
    the observed ``holding_*`` atoms of the pose ``y_prev``; layer 2 keeps only the
    ``holding_*`` atoms.
    """
    if layer == 1:
        if not isinstance(y_prev, Pose):
            raise TypeError("alpha_e(1) reads a Pose")
        doors = world.room_doors(world.room_of(y_prev.cell))
        return observe(doors, x) | frozenset(holding_atom(i) for i in y_prev.held)
    if layer == 2:
        return frozenset(a for a in x if a.startswith("holding_"))
    raise ValueError(f"alpha_e is defined for layers 1 and 2, not {layer}")


def observe(doors: Sequence[str], x: frozenset[str]) -> frozenset[str]:
    """``open_d`` or ``closed_d`` for each door of ``doors``, as ``x`` has it."""
    return frozenset(open_atom(d) if open_atom(d) in x else closed_atom(d) for d in doors)


@functools.lru_cache(maxsize=4096)
def observations(doors: tuple[str, ...]) -> tuple[frozenset[str], ...]:
    """Every observation of ``doors``: each open or closed (``2^len(doors)`` sets)."""
    return tuple(observe(doors, frozenset(open_atom(d) for d in opened))
                 for opened in subsets(doors))


@functools.lru_cache(maxsize=65536)
def observed_assumption(formula: Formula) -> Formula:
    """A floor-layer reading of an assumption over ``open_*`` atoms: in negation normal form,
    each ``open_d`` becomes ``!closed_d``, so a door the robot does not see counts as open
    where the formula asks it open and as closed where it asks it closed.

    On a letter that observes every door the result means the same as ``formula``; on a
    partial observation it is weaker (a strategy that wins under it wins under ``formula``).
    """
    def rename(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        name = node.name
        if node.op is Op.ATOM and name is not None and name.startswith("open_"):
            return A.not_(A.atom("closed_" + name[len("open_"):]))
        if node.op is Op.NOT or not node.args:
            return node
        return A.make(node.op, kids, name)

    door = _recurring_door(formula)
    if door is not None:  # G F open_d, every door's assumption: the same fold, written out
        return A.make(Op.ALWAYS, (A.make(Op.EVENTUALLY, (rename(door, ()),), None),), None)
    return A.fold(nnf(formula, "ltl"), rename)


def _recurring_door(formula: Formula) -> Formula | None:
    """The atom ``open_d`` of a formula ``G F open_d``, else None."""
    if formula.op is not Op.ALWAYS or formula.name is not None:
        return None
    inner = formula.args[0]
    if inner.op is not Op.EVENTUALLY or inner.name is not None:
        return None
    atom = inner.args[0]
    name = atom.name
    return atom if atom.op is Op.ATOM and name is not None and name.startswith("open_") else None


def restrict(world: World, layer: int, context: str, x: frozenset[str]) -> frozenset[str]:
    """r^layer_context(x): keep the context's own doors and the observed holding atoms."""
    return frozenset(x) & layering_of(world).env_atom_set(layer, context)


def env_atoms(world: World, layer: int, context: str) -> tuple[str, ...]:
    """The local env variables of ``context`` at ``layer``, sorted: the room's ``open_*``
    atoms (0), ``open_*``/``closed_*`` of the floor's doors and every ``holding_*`` (1),
    every ``holding_*`` (2)."""
    holding = [holding_atom(i) for i in world.items]
    if layer == 0:
        return tuple(sorted(open_atom(d) for d in world.room_doors(context)))
    if layer == 1:
        doors = world.floor(context).doors
        return tuple(sorted([open_atom(d) for d in doors] + [closed_atom(d) for d in doors]
                            + holding))
    return tuple(sorted(holding))


def contexts(world: World, layer: int) -> tuple[str, ...]:
    """Contexts of ``layer``: rooms (0), floors (1) or ``(world.name,)`` (2)."""
    if layer == 0:
        return tuple(q for f in world.floors for q in f.rooms)
    if layer == 1:
        return world.floor_names
    if layer == 2:
        return (world.name,)
    raise ValueError(f"layer must be 0, 1 or 2, not {layer}")


def context_of(world: World, layer: int, y: State) -> str:
    """α_s^{layer+1}(y): the context a layer-``layer`` system state belongs to."""
    if layer == 0:
        return str(alpha_s(world, 1, y))
    if layer == 1:
        return str(alpha_s(world, 2, y))
    if layer == 2:
        return world.name
    raise ValueError(f"layer must be 0, 1 or 2, not {layer}")


def check_context(world: World, layer: int, context: str) -> None:
    """Raise ValueError unless ``context`` is a context of ``layer``."""
    if context not in contexts(world, layer):
        raise ValueError(f"{context!r} is not a context of layer {layer}; contexts: "
                         + ", ".join(contexts(world, layer)))


def neighbour_rooms(world: World, room: str) -> tuple[str, ...]:
    """The rooms one door or stair away from ``room``, sorted."""
    out = {other_room(world.doors[d].rooms, room) for d in world.room_doors(room)}
    out.update(other_room(world.stairs[s].rooms, room) for s in world.room_stairs(room))
    out.discard(room)
    return tuple(sorted(out))


def other_room(pair: tuple[str, str], room: str) -> str:
    """The room of a door's or stair's ``pair`` that is not ``room``."""
    return pair[1] if pair[0] == room else pair[0]


def floor_neighbours(world: World, floor: str) -> tuple[str, ...]:
    """The floors one stair away from ``floor``, sorted."""
    out = set()
    for name in world.floor_stairs(floor):
        s = world.stairs[name]
        fl = (s.cells[0].floor, s.cells[1].floor)
        if floor in fl:
            out.add(other_room(fl, floor))
    out.discard(floor)
    return tuple(sorted(out))


def post(world: World, layer: int, context: str) -> tuple[str, ...]:
    """Post^{layer+1}(context): neighbouring contexts (rooms for layer 0, floors for layer 1)."""
    check_context(world, layer, context)
    if layer == 0:
        return neighbour_rooms(world, context)
    if layer == 1:
        return floor_neighbours(world, context)
    return ()


def initial_state(world: World) -> Pose:
    """The layer-0 initial system state: the start cell, holding nothing."""
    return Pose(world.start, frozenset())


def observations_at(world: World, room: str) -> tuple[frozenset[str], ...]:
    """Observations of the room the robot was in one step before standing in ``room``:
    ``room`` itself, a neighbour whose door into ``room`` was open, a neighbour joined by
    a stair on this floor, or (by a stair from another floor) no door at all."""
    return layering_of(world).observations_at(room)


def _observations_at(world: World, room: str) -> tuple[frozenset[str], ...]:
    floor = world.floor_of_room(room)
    out = set(observations(world.room_doors(room)))
    for r in neighbour_rooms(world, room):
        if world.floor_of_room(r) != floor:
            out.add(frozenset())
            continue
        joins = [open_atom(d) for d in world.room_doors(room) if r in world.doors[d].rooms]
        stair = any(r in world.stairs[st].rooms for st in world.room_stairs(room))
        out.update(o for o in observations(world.room_doors(r))
                   if stair or any(a in o for a in joins))
    return tuple(sorted(out, key=set_key))


@dataclass(frozen=True, slots=True)
class WorldLayering:
    """The cell < room < floor layering of a world (the
    :class:`~hrspec.hierarchy.plays.Layering` protocol), with what it computes once per world:
    the env atoms of each context, the observations at each room, in ``games`` the local
    game graphs (:func:`hrspec.world.local_games.local_game`) and in ``arenas`` their explicit
    arenas (:func:`hrspec.world.arenas.local_arena`, by its arguments after the world).
    :func:`layering_of` gives the one shared by every caller; the caches do not take part in
    ``==``."""

    world: World
    games: dict[tuple[int, str], Any] = field(default_factory=dict, init=False, repr=False,
                                              compare=False)
    arenas: dict[tuple, Any] = field(default_factory=dict, init=False, repr=False,
                                     compare=False)
    _env_sets: dict[tuple[int, str], frozenset[str]] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _observed: dict[str, tuple[frozenset[str], ...]] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _up: dict[tuple[int, Hashable], Hashable] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _seen: dict[tuple[str, frozenset[str]], frozenset[str]] = field(
        default_factory=dict, init=False, repr=False, compare=False)
    _room_doors: dict[str, tuple[frozenset[str], tuple[tuple[str, str], ...]]] = field(
        default_factory=dict, init=False, repr=False, compare=False)

    def env_atom_set(self, layer: int, context: str) -> frozenset[str]:
        """The set of :func:`env_atoms` of ``context``."""
        out = self._env_sets.get((layer, context))
        if out is None:
            out = self._env_sets[(layer, context)] = frozenset(
                env_atoms(self.world, layer, context))
        return out

    def observations_at(self, room: str) -> tuple[frozenset[str], ...]:
        """:func:`observations_at` of ``room``."""
        out = self._observed.get(room)
        if out is None:
            out = self._observed[room] = _observations_at(self.world, room)
        return out

    @property
    def top(self) -> int:
        """L = :data:`TOP_LAYER`."""
        return TOP_LAYER

    def alpha_s(self, layer: int, y: Hashable) -> Hashable:
        """α_s^layer (:func:`alpha_s`), remembered per state."""
        key = (layer, y)
        out = self._up.get(key)
        if out is None:
            out = alpha_s(self.world, layer, y)  # type: ignore[arg-type]
            if len(self._up) >= MEMO_LIMIT:
                self._up.clear()
            self._up[key] = out
        return out

    def alpha_e(self, layer: int, x: Hashable, y: Hashable) -> Hashable:
        """α_e^layer (:func:`alpha_e`); a room's door observations are remembered per set
        of open doors."""
        if layer != 1 or not isinstance(y, Pose):
            return alpha_e(self.world, layer, x, y)  # type: ignore[arg-type]
        room = self.alpha_s(1, y)
        opened, pairs = self._doors_of(str(room))
        key = (str(room), opened & x)  # type: ignore[operator]
        seen = self._seen.get(key)
        if seen is None:
            seen = frozenset(o if o in key[1] else c for o, c in pairs)
            if len(self._seen) >= MEMO_LIMIT:
                self._seen.clear()
            self._seen[key] = seen
        return seen | frozenset(holding_atom(i) for i in y.held) if y.held else seen

    def _doors_of(self, room: str) -> tuple[frozenset[str], tuple[tuple[str, str], ...]]:
        """The ``open_*`` atoms of ``room``'s doors, and each door's (open, closed) atoms."""
        out = self._room_doors.get(room)
        if out is None:
            doors = self.world.room_doors(room)
            pairs = tuple((open_atom(d), closed_atom(d)) for d in doors)
            out = self._room_doors[room] = (frozenset(o for o, _ in pairs), pairs)
        return out

    def restrict(self, layer: int, context: Hashable, x: Hashable) -> Hashable:
        """r^layer_context (:func:`restrict`); the identity at the top layer."""
        if layer >= TOP_LAYER:
            return x
        return frozenset(x) & self.env_atom_set(layer, str(context))  # type: ignore[call-overload]


@functools.lru_cache(maxsize=256)
def layering_of(world: World) -> WorldLayering:
    """The :class:`WorldLayering` of ``world`` that holds its caches (one per world)."""
    return WorldLayering(world)
