"""The system's moves in a room (:func:`hrspec.world.local_games.pose_moves`, whose
same-room neighbours are memoised per world) against a direct reading of the world's
geometry, on random worlds, every cell, held set and door state."""

from __future__ import annotations

from hypothesis import given, settings

from hrspec.world import load_spec
from hrspec.world.local_games import pose_moves
from hrspec.world.model import Cell, Pose, open_atom
from tests.worlds import worlds


def _reference(world, x, y: Pose) -> set[Pose]:
    c = y.cell
    out = {y}
    for other, room in world.cell_room.items():
        if (room == world.room_of(c) and other.floor == c.floor
                and abs(other.row - c.row) + abs(other.col - c.col) == 1):
            out.add(Pose(other, y.held))
    for d in world.doors_at(c):
        if open_atom(d) in x:
            out.add(Pose(world.doors[d].other(c), y.held))
    s = world.stair_at(c)
    if s is not None:
        out.add(Pose(world.stairs[s].other(c), y.held))
    out.update(Pose(c, y.held | {i}) for i in world.items_at(c) if i not in y.held)
    return out


@settings(max_examples=15, deadline=None)
@given(worlds())
def test_pose_moves_equal_the_geometry(plan):
    world = load_spec(plan.text, "random.hrs").world
    opened = frozenset(open_atom(d) for d in world.doors)
    items = frozenset(world.items)
    for cell in sorted(world.cell_room, key=lambda c: (c.floor, c.row, c.col)):
        assert isinstance(cell, Cell)
        for x in (frozenset(), opened):
            for held in (frozenset(), items):
                y = Pose(cell, held)
                got = pose_moves(world, x, y)
                assert set(got) == _reference(world, x, y)
                assert list(got) == sorted(got, key=Pose.order_key)
