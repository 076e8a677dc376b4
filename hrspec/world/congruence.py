"""Congruent local games: contexts whose local games and specifications are the same up to
renaming, so that one solve serves them all.

A generated building repeats the same room on every floor, and a real one repeats offices
along a corridor. :func:`congruence` describes the local game ``G^l_ν`` of a room
(layer 0) or a floor (layer 1), with the spec for a target ``ν'``, in *canonical* terms:
states by their geometry relative to the context (cells by their offset from the room's
corner; rooms in an order found by colour refinement of the floor's door graph, so that a
mirrored floor is described like the original), doors by their rank in the context (at layer
1 by the ranks of the rooms they join), neighbouring contexts by first appearance, the
assumptions as a set, and the task and assumption formulas with every local atom
renamed accordingly (``holding_*`` and atoms no letter of the game carries keep their
names). The description lists every inside state with all that its moves and labels depend
on, so two contexts with equal :attr:`Congruence.signature` have isomorphic local games —
the state and atom maps of :func:`state_map` are an isomorphism of the game graphs that
carries one spec and assumption onto the other — and an assume-admissible solution of
one, read through the maps, is one of the other.
"""

from __future__ import annotations

import functools
from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass

from hrspec.memo import MISSING, IdentityMemo
from hrspec.world.arenas import local_assumptions
from hrspec.hierarchy.specs import context_atom
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula
from hrspec.world.build import LoadedSpec
from hrspec.world.layering import neighbour_rooms, other_room
from hrspec.world.local_games import local_game
from hrspec.world.model import at_atom, closed_atom, open_atom

__all__ = ["Congruence", "congruence", "room_congruences", "state_map"]


@dataclass(frozen=True, slots=True)
class Congruence:
    """The canonical description of one local game with its spec.

    Attributes
    ----------
    signature : tuple
        Equal signatures mean isomorphic local games, specs and assumptions.
    keys : Mapping
        Local state (a cell at layer 0, a room at layer 1) -> its canonical key.
    atoms : Mapping[str, str]
        Atom of the context -> its canonical name.
    """

    signature: tuple
    keys: Mapping[Hashable, Hashable]
    atoms: Mapping[str, str]


def congruence(spec: LoadedSpec, layer: int, ctx: str, target: str | None) -> Congruence | None:
    """The canonical description of ``G^layer_ctx`` with the spec for ``target`` (None for
    the context's own task); None at the top layer, where there is one context."""
    if layer == 0:
        return _room(spec, ctx, (target,))[target]
    if layer == 1:
        return _floor(spec, ctx, target)
    return None


def room_congruences(spec: LoadedSpec, room: str, targets: Sequence[str | None]
                     ) -> dict[str | None, Congruence]:
    """``{target: congruence(spec, 0, room, target)}`` for each of ``targets``, the
    description of the room computed once."""
    return _room(spec, room, targets)


def state_map(a: Congruence, b: Congruence) -> tuple[dict, dict]:
    """``(states, atoms)``: the maps from the local states and atoms of ``a``'s context to
    ``b``'s, for two congruences with equal signatures."""
    if a.signature != b.signature:
        raise ValueError("the local games are not congruent")
    by_key = {k: s for s, k in b.keys.items()}
    by_atom = {c: x for x, c in b.atoms.items()}
    return ({s: by_key[k] for s, k in a.keys.items()},
            {x: by_atom[c] for x, c in a.atoms.items()})


def _shape(formula: Formula, names: Mapping[str, str]) -> tuple:
    """The formula DAG with atoms renamed, as a flat tuple: ``(op, name, child positions)``
    per distinct node, children first (kept per formula and renaming of its atoms: rooms
    alike rename their assumptions alike)."""
    key = (formula, tuple(names.get(a, a) for a in _sorted_atoms(formula)))
    out = _SHAPES.get(key)
    if out is None:
        if len(_SHAPES) >= _SHAPES_SIZE:
            _SHAPES.clear()
        out = _SHAPES[key] = A.shape(formula, lambda a: names.get(a, a))
    return out


_SHAPES: dict[tuple, tuple] = {}
_SHAPES_SIZE = 4096


@functools.lru_cache(maxsize=4096)
def _sorted_atoms(formula: Formula) -> tuple[str, ...]:
    return tuple(sorted(A.atoms_of(formula)))


def _specs(spec: LoadedSpec, layer: int, ctx: str, atoms: Mapping[str, str]) -> tuple:
    # the assumptions are a conjunction: their order does not change what they say
    return (_shape(spec.task(ctx), atoms),
            tuple(sorted(_shape(f, atoms) for f in local_assumptions(spec, layer, ctx))))


def _first_seen(names: list[str], prefix: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for n in names:
        if n not in out:
            out[n] = f"{prefix}{len(out)}"
    return out


def _room(spec: LoadedSpec, room: str, targets: Sequence[str | None]
          ) -> dict[str | None, Congruence]:
    w = spec.world
    g = local_game(w, 0, room)
    cells, exits = g.inside.cells, g.exits.cells  # type: ignore[attr-defined]
    r0 = min(c.row for c in cells)
    c0 = min(c.col for c in cells)
    floor = w.rooms[room].floor

    def rel(c) -> tuple[int, int]:
        return (c.row - r0, c.col - c0)

    order = sorted(exits, key=lambda c: (c.floor != floor, rel(c), c.floor))
    floors = _first_seen([floor] + [c.floor for c in order], "F")
    rooms = _first_seen([room] + [w.room_of(c) for c in order], "R")
    keys: dict = {c: ("in", rel(c)) for c in cells}
    keys.update({c: ("out", floors[c.floor], rel(c)) for c in order})
    doors = g.env_atoms  # open_<door> of the room's doors, sorted
    atoms = {a: f"@open{i}" for i, a in enumerate(doors)}
    atoms.update({at_atom(f): f"@at_{k}" for f, k in floors.items()})
    atoms.update({at_atom(r): f"@at_{k}" for r, k in rooms.items()})
    atoms.update({context_atom(r): f"@ctx_{k}" for r, k in rooms.items()})
    inside = []
    spots = frozenset(rel(c) for c in cells)  # the room's cells (all on its floor), as offsets
    near_of = _near(spots)
    for c in cells:
        near = near_of[rel(c)]
        ds, s, items = w.doors_at(c), w.stair_at(c), w.items_at(c)
        through = (tuple(sorted((atoms[open_atom(d)], keys[w.doors[d].other(c)]) for d in ds))
                   if ds else ())
        inside.append((keys[c], near, through,
                       keys[w.stairs[s].other(c)] if s is not None else None,
                       tuple(sorted(items)) if items else ()))
    outside = tuple((keys[c], rooms[w.room_of(c)]) for c in order)
    room_part = _interned(spec, _Part((tuple(inside), outside, len(doors),
                                       _specs(spec, 0, room, atoms))))
    out = {}
    for target in targets:
        aim = None if target is None else rooms.get(target, ("?", target))
        out[target] = Congruence((0, room_part, aim), keys, atoms)
    return out


@functools.lru_cache(maxsize=256)
def _near(spots: frozenset[tuple[int, int]]) -> dict[tuple[int, int], tuple]:
    """Per offset of a room's cells, its 4-neighbours among them as ``("in", offset)``,
    sorted (rooms of one shape share the answer)."""
    return {(r, k): tuple(sorted(("in", n) for n in ((r - 1, k), (r + 1, k), (r, k - 1),
                                                     (r, k + 1)) if n in spots))
            for r, k in spots}


def _interned(spec: LoadedSpec, part: _Part) -> _Part:
    """The first part equal to ``part`` of ``spec``'s rooms: congruent rooms share one object,
    so comparing their signatures stops at ``is``."""
    parts = _PARTS.get((id(spec),), (spec,))
    if parts is MISSING:
        parts = {}
        _PARTS.put((id(spec),), (spec,), parts)
    return parts.setdefault(part, part)


#: Per spec, its rooms' distinct parts.
_PARTS = IdentityMemo(16)


class _Part:
    """The part of a room's signatures its targets share, hashed once: equal when the
    tuples it holds are equal."""

    __slots__ = ("items", "_hash")

    def __init__(self, items: tuple) -> None:
        self.items = items
        self._hash = hash(items)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, _Part) and (self is other or (
            self._hash == other._hash and self.items == other.items))

    def __hash__(self) -> int:
        return self._hash

    def __repr__(self) -> str:
        return f"_Part({self.items!r})"


def _floor(spec: LoadedSpec, floor: str, target: str | None) -> Congruence:
    w = spec.world
    g = local_game(w, 1, floor)
    inside = _room_order(spec, floor, target, [str(r) for r in g.inside])
    key = (id(spec), floor, tuple(inside))
    part = _FLOORS.get(key, (spec,))
    if part is MISSING:
        part = _floor_part(spec, floor, inside)
        _FLOORS.put(key, (spec,), part)
    keys, atoms, floors, desc, outside, n_doors, specs = part
    aim = None if target is None else floors.get(target, ("?", target))
    signature = (1, desc, outside, n_doors, aim, specs)
    return Congruence(signature, keys, atoms)


#: The part of a floor's description its targets share when they order its rooms alike.
_FLOORS = IdentityMemo(64)


def _floor_part(spec: LoadedSpec, floor: str, inside: list[str]) -> tuple:
    """``(keys, atoms, floors, rooms' description, exits, doors, specs)`` of a floor whose
    rooms are ordered ``inside``."""
    w = spec.world
    rank = {r: i for i, r in enumerate(inside)}
    stairs = sorted(((rank[r], s) for s in w.floor_stairs(floor) for r in w.stairs[s].rooms
                     if r in rank), key=lambda e: e[0])
    exit_order = [o for i, name in stairs for o in w.stairs[name].rooms if o not in rank]
    exits = _first_seen(exit_order, "X")
    floors = _first_seen([floor] + [w.floor_of_room(x) for x in exit_order], "F")
    keys: dict = {r: f"R{i}" for r, i in rank.items()}
    keys.update(exits)
    doors = sorted(w.floor(floor).doors,
                   key=lambda d: (sorted(rank.get(r, -1) for r in w.doors[d].rooms), d))
    atoms = {open_atom(d): f"@open{i}" for i, d in enumerate(doors)}
    atoms.update({closed_atom(d): f"@closed{i}" for i, d in enumerate(doors)})
    atoms.update({at_atom(f): f"@at_{k}" for f, k in floors.items()})
    atoms.update({context_atom(f): f"@ctx_{k}" for f, k in floors.items()})
    atoms.update({at_atom(r): f"@at_{k}" for r, k in keys.items()})
    desc = []
    for r in inside:
        through = sorted((atoms[open_atom(d)], keys[other_room(w.doors[d].rooms, r)])
                         for d in w.room_doors(r))
        up = sorted(keys[o] for s in w.room_stairs(r) for o in w.stairs[s].rooms if o != r)
        desc.append((keys[r], tuple(through), tuple(up), tuple(sorted(w.room_items(r))),
                     _sources(w, r, atoms)))
    outside = tuple((k, floors[w.floor_of_room(x)]) for x, k in exits.items())
    return keys, atoms, floors, tuple(desc), outside, len(doors), _specs(spec, 1, floor, atoms)


def _sources(w, room: str, atoms: Mapping[str, str]) -> tuple:
    """What the observations a letter at ``room`` may carry are made of, renamed: the doors
    of the room the robot came from and those of them one of which must be open (None when
    any state of them will do) — ``room`` itself, a neighbour, or none (another floor)."""
    def names(doors) -> tuple:
        return tuple(sorted(atoms[open_atom(d)] for d in doors))

    out: set[tuple[tuple, tuple | None]] = {(names(w.room_doors(room)), None)}
    for r in neighbour_rooms(w, room):
        if w.floor_of_room(r) != w.floor_of_room(room):
            out.add(((), None))
        elif any(r in w.stairs[s].rooms for s in w.room_stairs(room)):
            out.add((names(w.room_doors(r)), None))
        else:
            out.add((names(w.room_doors(r)), names(d for d in w.room_doors(room)
                                                   if r in w.doors[d].rooms)))
    return tuple(sorted(out, key=repr))


def _room_order(spec: LoadedSpec, floor: str, target: str | None, rooms: list[str]) -> list[str]:
    """The floor's rooms ordered by what the floor game can tell apart (colour refinement
    from their stairs, items, door counts and the task's mention of them, over the door
    graph), ties by name: floors that are the same game up to a renaming of rooms (a
    mirrored floor) get the same order. Any order gives a complete description; this one
    makes congruent floors' descriptions equal more often."""
    w = spec.world
    mentioned = A.atoms_of(spec.task(floor))
    here = set(rooms)

    def stair_kind(r: str) -> tuple:
        ends = []
        for s in w.room_stairs(r):
            o = other_room(w.stairs[s].rooms, r)
            f = w.floor_of_room(o)
            ends.append((f == floor, f == target, o in here))
        return tuple(sorted(ends))

    colour = {r: (len(w.room_doors(r)), stair_kind(r), w.room_items(r), at_atom(r) in mentioned)
              for r in rooms}
    near = {r: [other_room(w.doors[d].rooms, r) for d in w.room_doors(r)] for r in rooms}
    ranks = _ranks(colour)
    for _ in range(len(rooms)):
        refined = _ranks({r: (ranks[r], tuple(sorted(ranks.get(o, -1) for o in near[r])))
                          for r in rooms})
        if len(set(refined.values())) == len(set(ranks.values())):
            break
        ranks = refined
    return sorted(rooms, key=lambda r: (ranks[r], r))


def _ranks(colour: dict) -> dict:
    order = {c: i for i, c in enumerate(sorted(set(colour.values())))}
    return {r: order[c] for r, c in colour.items()}
