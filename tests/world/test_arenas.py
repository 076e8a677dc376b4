"""Local arenas: size limit on the environment's moves."""

import pytest

from hrspec.errors import LimitExceededError
from hrspec.world.arenas import local_arena
from hrspec.world import load_reference_spec, local_game

WORLD = load_reference_spec().world


def test_env_move_limit_fails_with_a_message_before_building():
    # f1: hall {d2}, kitchen {d1, d2}, lab {d1} + a stair from f2.office; no item on f1.
    # Env vertices (x, y) observe the room the robot came from (its doors open/closed, the
    # door it used open; none after the stair), times holding_bottle true/false:
    # hall 2 + 2, kitchen 4 + 1 + 1, lab 2 + 2 + 1 observations; each env vertex has one
    # move per configuration of the current room's doors: 2, 4 and 2.
    g = local_game(WORLD, 1, "f1")
    assert [sum(1 for _ in g.env_states_at(y)) for y in ("f1.hall", "f1.kitchen", "f1.lab")] \
        == [8, 12, 10]
    needed = 8 * 2 + 12 * 4 + 10 * 2
    with pytest.raises(LimitExceededError, match=f"about {needed:,} environment moves"):
        local_arena(WORLD, 1, "f1", max_env_moves=needed - 1)
    arena, ids, _ = local_arena(WORLD, 1, "f1", max_env_moves=needed)
    assert arena.num_vertices == len(ids)
    env_edges = sum(len(arena.successors(v)) for (kind, _, y), v in ids.items()
                    if kind == "env" and not g.is_exit(y))
    assert env_edges <= needed
