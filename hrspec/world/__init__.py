"""Worlds: buildings described by ASCII floor maps, their layering and local game graphs.

>>> from hrspec.world import load_reference_spec, local_game
>>> spec = load_reference_spec()
>>> local_game(spec.world, 1, "f1").env_atoms
('closed_d1', 'closed_d2', 'holding_bottle', 'open_d1', 'open_d2')
"""

from __future__ import annotations

from importlib import resources

from hrspec.world.build import (LAYER_OF_KIND, LoadedSpec, ResolvedAssumption, ResolvedEnvAction,
                                ResolvedExpectation, ResolvedScenario, ResolvedTask, SpecWarning,
                                entry_states, load_spec, load_spec_file, prefix_warnings,
                                resolve_spec)
from hrspec.world.layering import (LAYERS, TOP_LAYER, State, WorldLayering, alpha_e, alpha_s,
                                   context_of, contexts, initial_state, neighbour_rooms,
                                   observed_assumption, other_room, post, restrict)
from hrspec.world.local_games import (BuildingGame, FlatGame, FloorGame, PoseSpace, RoomGame,
                                      WorldLocalGame, flat_game, local_game, pose_moves,
                                      visible_atoms)
from hrspec.world.model import (Cell, Door, Floor, Item, Pose, Room, Stair, World, at_atom,
                                closed_atom, holding_atom, mangle, open_atom)

__all__ = [
    "Cell", "Door", "Floor", "Item", "Pose", "Room", "Stair", "World", "at_atom", "closed_atom",
    "holding_atom", "mangle", "open_atom",
    "LAYER_OF_KIND", "LoadedSpec", "ResolvedAssumption", "ResolvedEnvAction",
    "ResolvedExpectation", "ResolvedScenario", "ResolvedTask", "SpecWarning", "load_spec",
    "load_spec_file", "resolve_spec", "prefix_warnings", "entry_states",
    "LAYERS", "TOP_LAYER", "State", "WorldLayering", "alpha_e", "alpha_s", "context_of",
    "contexts", "initial_state", "neighbour_rooms", "observed_assumption", "other_room", "post",
    "restrict",
    "BuildingGame", "FlatGame", "FloorGame", "PoseSpace", "RoomGame", "WorldLocalGame",
    "flat_game", "local_game", "pose_moves", "visible_atoms",
    "reference_spec_text", "load_reference_spec",
]


def reference_spec_text() -> str:
    """The text of the reference spec ``robot_building.hrs`` shipped with hrspec."""
    return resources.files("hrspec").joinpath("data/robot_building.hrs").read_text(encoding="utf-8")


def load_reference_spec() -> LoadedSpec:
    """The reference spec, loaded and checked."""
    return load_spec(reference_spec_text(), "robot_building.hrs")
