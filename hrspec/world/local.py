"""The layering of a world and its local game graphs (paper Sec. 3–4, Defs. ``def:Gl``, ``def:Gly``).

Layers (L = 2):

* layer 0 — system state :class:`~hrspec.world.model.Pose` (cell, held items); env state the
  set of ``open_<door>`` atoms that are true (the environment sets any door configuration
  at every step).  Context: a room (qualified name ``f1.hall``).
* layer 1 — system state a qualified room name; env state what the robot observed of the doors
  of the room it was in at the previous step (``open_d`` or ``closed_d`` for each of them,
  nothing for the floor's other doors) ∪ observed ``holding_*`` atoms.  Context: a floor
  (``f1``).  The environment sets any configuration of the current room's doors at every step.
* layer 2 — system state a floor name; env state the observed ``holding_*`` atoms (stairs are
  static).  Context: the building (the world's name, ``building`` in the reference spec);
  this local game is the whole of G², it has no exits.

Env states are always ``frozenset[str]`` of the env atoms that are true.  Observing only the
current room's doors at layer 1 is what keeps a floor game small: its env states number
``Σ_rooms 2^doors(room)`` instead of ``2^doors(floor)``; a floor's assumptions are read with
unobserved doors counting in the environment's favour (:func:`observed_assumption`).  The abstract
transitions are those Def. ``def:Gl`` gives for this world: above layer 0 every system move
changes the room / floor (a projected play only records changes), a room → room move exists
exactly when a door between them is open in the new env state or a stair joins them, and
between two such moves the observed holding set may grow by the items of the current room
(layer 1) or of one door-connected part of the current floor (layer 2).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op
from hrspec.logic.nnf import nnf
from hrspec.world.model import Cell, Pose, World, at_atom, closed_atom, holding_atom, open_atom

__all__ = [
    "State", "PoseSpace", "LocalGameGraph", "FlatGame", "local_game", "contexts", "context_of",
    "post", "initial_state", "visible_atoms", "flat_game", "alpha_s", "alpha_e", "restrict",
    "pose_moves", "observed_assumption", "neighbour_rooms", "other_room", "LAYERS", "TOP_LAYER",
]

State = Pose | str
TOP_LAYER = 2
LAYERS = (0, 1, 2)


def _subsets(atoms: Sequence[str]) -> Iterator[frozenset[str]]:
    for k in range(len(atoms) + 1):
        for combo in itertools.combinations(atoms, k):
            yield frozenset(combo)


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
        if list(self.cells) != sorted(set(self.cells)):
            raise ValueError("PoseSpace.cells must be sorted and distinct")
        if list(self.items) != sorted(set(self.items)):
            raise ValueError("PoseSpace.items must be sorted and distinct")
        object.__setattr__(self, "_cellset", frozenset(self.cells))
        object.__setattr__(self, "_itemset", frozenset(self.items))

    def __len__(self) -> int:
        return len(self.cells) << len(self.items)

    def __getitem__(self, i):  # type: ignore[override]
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


# --------------------------------------------------------------------------- layering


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
        doors = _room_doors(world, world.room_of(y_prev.cell))
        return _observe(doors, x) | frozenset(holding_atom(i) for i in y_prev.held)
    if layer == 2:
        return frozenset(a for a in x if a.startswith("holding_"))
    raise ValueError(f"alpha_e is defined for layers 1 and 2, not {layer}")


def _observe(doors: Sequence[str], x: frozenset[str]) -> frozenset[str]:
    """``open_d`` or ``closed_d`` for each door of ``doors``, as ``x`` has it."""
    return frozenset(open_atom(d) if open_atom(d) in x else closed_atom(d) for d in doors)


@functools.lru_cache(maxsize=4096)
def _observations(doors: tuple[str, ...]) -> tuple[frozenset[str], ...]:
    """Every observation of ``doors``: each open or closed (``2^len(doors)`` sets)."""
    return tuple(_observe(doors, frozenset(open_atom(d) for d in opened))
                 for opened in _subsets(doors))


@functools.lru_cache(maxsize=65536)
def observed_assumption(formula: Formula) -> Formula:
    """A floor-layer reading of an assumption over ``open_*`` atoms: in negation normal form,
    each ``open_d`` becomes ``!closed_d``, so a door the robot does not see counts as open
    where the formula asks it open and as closed where it asks it closed.

    On a letter that observes every door the result means the same as ``formula``; on a
    partial observation it is weaker (a strategy that wins under it wins under ``formula``).
    """
    def rename(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if node.op is Op.ATOM and node.name.startswith("open_"):  # type: ignore[union-attr]
            return A.not_(A.atom("closed_" + node.name[len("open_"):]))  # type: ignore[union-attr]
        if node.op is Op.NOT or not node.args:
            return node
        return A.make(node.op, kids, node.name)

    return A.fold(nnf(formula, "ltl"), rename)


def restrict(world: World, layer: int, context: str, x: frozenset[str]) -> frozenset[str]:
    """r^layer_context(x): keep the context's own doors and the observed holding atoms."""
    return frozenset(x) & _env_atom_set(world, layer, context)


@functools.lru_cache(maxsize=65536)
def _env_atom_set(world: World, layer: int, context: str) -> frozenset[str]:
    return frozenset(_env_atoms(world, layer, context))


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
        return alpha_s(world, 1, y)  # type: ignore[return-value]
    if layer == 1:
        return alpha_s(world, 2, y)  # type: ignore[return-value]
    if layer == 2:
        return world.name
    raise ValueError(f"layer must be 0, 1 or 2, not {layer}")


def _check_context(world: World, layer: int, context: str) -> None:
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


def _floor_neighbours(world: World, floor: str) -> tuple[str, ...]:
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
    _check_context(world, layer, context)
    if layer == 0:
        return neighbour_rooms(world, context)
    if layer == 1:
        return _floor_neighbours(world, context)
    return ()


def initial_state(world: World) -> Pose:
    """The layer-0 initial system state: the start cell, holding nothing."""
    return Pose(world.start, frozenset())


@functools.lru_cache(maxsize=65536)
def _env_atoms(world: World, layer: int, context: str) -> tuple[str, ...]:
    holding = [holding_atom(i) for i in world.items]
    if layer == 0:
        return tuple(sorted(open_atom(d) for d in world.room_doors(context)))
    if layer == 1:
        doors = world.floor(context).doors
        return tuple(sorted([open_atom(d) for d in doors] + [closed_atom(d) for d in doors]
                            + holding))
    return tuple(sorted(holding))


def pose_moves(world: World, x_new: frozenset[str], y: Pose) -> tuple[Pose, ...]:
    """δs^0(x', y): stay, a 4-neighbour of the same room, through a door open in ``x_new``,
    along a stair, or pick up an item of the cell; sorted."""
    c = y.cell
    room = world.room_of(c)
    out = {y}
    for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
        r, k = c.row + dr, c.col + dc
        if r < 0 or k < 0:
            continue
        n = Cell(c.floor, r, k)
        if world.cell_room.get(n) == room:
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


@functools.lru_cache(maxsize=65536)
def _room_doors(world: World, room: str) -> tuple[str, ...]:
    return world.room_doors(room)


@functools.lru_cache(maxsize=65536)
def _observations_at(w: World, room: str) -> tuple[frozenset[str], ...]:
    """Observations of the room the robot was in one step before standing in ``room``:
    ``room`` itself, a neighbour whose door into ``room`` was open, a neighbour joined by
    a stair on this floor, or (by a stair from another floor) no door at all."""
    floor = w.floor_of_room(room)
    out = set(_observations(_room_doors(w, room)))
    for r in neighbour_rooms(w, room):
        if w.floor_of_room(r) != floor:
            out.add(frozenset())
            continue
        joins = [open_atom(d) for d in w.room_doors(room) if r in w.doors[d].rooms]
        stair = any(r in w.stairs[st].rooms for st in w.room_stairs(room))
        out.update(o for o in _observations(_room_doors(w, r))
                   if stair or any(a in o for a in joins))
    return tuple(sorted(out, key=_set_key))


# --------------------------------------------------------------------------- local games


@dataclass(frozen=True, slots=True, eq=False)
class LocalGameGraph:
    """The local game graph G^layer_context (Def. ``def:Gly``), built lazily.

    Attributes
    ----------
    layer : int
        0, 1 or 2.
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

    layer: int
    context: str
    env_atoms: tuple[str, ...]
    inside: Sequence[State]
    exits: Sequence[State]
    world: World = field(repr=False)
    _env_set: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.layer not in LAYERS:
            raise ValueError(f"layer must be 0, 1 or 2, not {self.layer}")
        if list(self.env_atoms) != sorted(set(self.env_atoms)):
            raise ValueError("env_atoms must be sorted and distinct")
        object.__setattr__(self, "_env_set", frozenset(self.env_atoms))

    # -- membership ------------------------------------------------------------------
    def is_inside(self, y: State) -> bool:
        """y ∈ Y↓(context)."""
        return y in self.inside

    def is_exit(self, y: State) -> bool:
        """y ∈ Y↑(context)."""
        return y in self.exits

    def env_states(self) -> Iterator[frozenset[str]]:
        """X^layer_context = r(X^layer) (lazily): every subset of ``env_atoms``; at layer 1
        every observation of one room's doors, restricted to the floor's doors, with every
        held set."""
        if self.layer != 1:
            return _subsets(self.env_atoms)
        w = self.world
        doors = set(w.floor(self.context).doors)
        seen = {o for y in self.inside for o in _observations(_room_doors(w, str(y)))}
        if any(not doors & set(_room_doors(w, r)) for r in w.rooms):
            seen.add(frozenset())  # r(x) of a room's observation that sees none of the doors
        return self._with_held(sorted(seen, key=_set_key))

    def env_states_at(self, y: State) -> Iterator[frozenset[str]]:
        """The env states x of the env vertices (x, y) (lazily): every env state, except at
        layer 1, where x observes the doors of the room the robot came from — y's room or
        a neighbour — or no door, when y is reached by a stair from another floor."""
        if self.layer != 1:
            return _subsets(self.env_atoms)
        return self._with_held(_observations_at(self.world, str(y)))

    def _with_held(self, seen: Sequence[frozenset[str]]) -> Iterator[frozenset[str]]:
        held = [a for a in self.env_atoms if a.startswith("holding_")]
        return (o | h for o in seen for h in _subsets(held))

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
        w = self.world
        if self.layer == 0:
            return tuple(_subsets(self.env_atoms))
        held = frozenset(a for a in x if a.startswith("holding_"))
        if self.layer == 1:
            new = [holding_atom(i) for i in w.room_items(str(y)) if holding_atom(i) not in held]
            gains: list[frozenset[str]] = list(_subsets(sorted(new)))
            return tuple(sorted((d | held | g for d in _observations(_room_doors(w, str(y)))
                                 for g in gains), key=_set_key))
        gains_set: set[frozenset[str]] = set()
        for part in _floor_parts(w, str(y)):
            new = sorted(holding_atom(i) for r in part for i in w.room_items(r)
                         if holding_atom(i) not in held)
            gains_set.update(_subsets(new))
        return tuple(sorted((held | g for g in gains_set), key=_set_key))

    def sys_moves(self, x_new: frozenset[str], y: State) -> tuple[State, ...]:
        """δs^layer_context(x', y) for y inside (``()`` for exits, which are sinks)."""
        x_new = self._check_x(x_new)
        if not self._moves_from(y):
            return ()
        w = self.world
        if self.layer == 0:
            assert isinstance(y, Pose)
            return pose_moves(w, x_new, y)
        if self.layer == 1:
            room = str(y)
            out = {other_room(w.doors[d].rooms, room) for d in w.room_doors(room)
                   if open_atom(d) in x_new}
            out.update(other_room(w.stairs[s].rooms, room) for s in w.room_stairs(room))
            out.discard(room)
            return tuple(sorted(out))
        return _floor_neighbours(w, str(y))

    def label(self, x: frozenset[str], y: State) -> frozenset[str]:
        """Atoms true in the letter (x, y): the true env atoms, ``at_<room>`` and ``at_<floor>``
        of y's place (layer 2: ``at_<floor>``), and at layer 0 ``holding_*`` of the pose."""
        x = self._check_x(x)
        w = self.world
        if self.layer == 0:
            assert isinstance(y, Pose)
            room = w.room_of(y.cell)
            return x | {at_atom(room), at_atom(y.cell.floor)} | {holding_atom(i) for i in y.held}
        if self.layer == 1:
            return x | {at_atom(str(y)), at_atom(w.floor_of_room(str(y)))}
        return x | {at_atom(str(y))}

    def name(self, y: State) -> str:
        """Readable state name: ``f1.hall@4,4+bottle`` (layer 0), else the room / floor name."""
        if isinstance(y, Pose):
            held = "+" + "+".join(sorted(y.held)) if y.held else ""
            return f"{self.world.room_of(y.cell)}@{y.cell.row},{y.cell.col}{held}"
        return str(y)


def _set_key(s: frozenset[str]) -> tuple:
    return (len(s), sorted(s))


@functools.lru_cache(maxsize=4096)
def local_game(world: World, layer: int, context: str) -> LocalGameGraph:
    """G^layer_context for ``world`` (cached per world, layer and context).

    Raises
    ------
    ValueError
        If ``context`` is not a context of ``layer``.
    """
    _check_context(world, layer, context)
    env = _env_atoms(world, layer, context)
    items = world.item_names
    if layer == 0:
        room = world.rooms[context]
        inside: Sequence[State] = PoseSpace(tuple(sorted(room.cells)), items)
        exit_cells = set()
        for d in world.room_doors(context):
            door = world.doors[d]
            for side, r in zip(door.sides, door.rooms):
                if r != context:
                    exit_cells.add(side)
        for name in world.room_stairs(context):
            s = world.stairs[name]
            for c, r in zip(s.cells, s.rooms):
                if r == context:
                    exit_cells.add(s.other(c))
        exits: Sequence[State] = PoseSpace(tuple(sorted(exit_cells)), items)
    elif layer == 1:
        rooms = world.floor(context).rooms
        inside = tuple(sorted(rooms))
        ex = set()
        for name in world.floor_stairs(context):
            s = world.stairs[name]
            for c, r in zip(s.cells, s.rooms):
                if c.floor == context:
                    ex.add(other_room(s.rooms, r))
        exits = tuple(sorted(ex))
    else:
        inside = tuple(sorted(world.floor_names))
        exits = ()
    return LocalGameGraph(layer, context, env, inside, exits, world)


def visible_atoms(world: World, layer: int, context: str) -> tuple[str, ...]:
    """Atoms a task of ``context`` may mention: its env atoms and every atom of a label of
    an inside or exit state (sorted)."""
    g = local_game(world, layer, context)
    out = set(g.env_atoms) | {holding_atom(i) for i in world.items}
    if layer == 0:
        cells = set(g.inside.cells) | set(g.exits.cells)  # type: ignore[attr-defined]
        for c in cells:
            out |= {at_atom(world.room_of(c)), at_atom(c.floor)}
    elif layer == 1:
        for r in list(g.inside) + list(g.exits):
            out |= {at_atom(str(r)), at_atom(world.floor_of_room(str(r)))}
    else:
        out |= {at_atom(f) for f in world.floor_names}
    return tuple(sorted(out))


# --------------------------------------------------------------------------- flat game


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
    space = PoseSpace(tuple(sorted(world.cell_room)), world.item_names)
    return FlatGame(world, env, tuple(_subsets(env)), tuple(space), initial_state(world))
