"""The environment's moves of a local game counted without building them
(``WorldLocalGame.env_move_counts``, the explicit arenas' size check) against the env states
and moves enumerated, on random worlds and generated buildings with items."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

from hrspec.world import contexts, load_spec
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.local_games import local_game
from tests.worlds import worlds


def check_counts(world) -> None:
    for layer in (0, 1, 2):
        for ctx in contexts(world, layer):
            g = local_game(world, layer, ctx)
            counts = g.env_move_counts()
            assert len(counts) == len(g.inside)
            for (states, moves), y in zip(counts, g.inside):
                xs = list(g.env_states_at(y))
                assert states == len(xs), (ctx, y)
                sizes = [len(g.env_moves(x, y)) for x in xs]
                assert moves == max(sizes), (ctx, y)  # the most moves of any env state


@settings(max_examples=15, deadline=None)
@given(worlds())
def test_counts_equal_the_enumerated_moves_on_random_worlds(plan):
    check_counts(load_spec(plan.text, "random.hrs").world)


@settings(max_examples=6, deadline=None)
@given(floors=st.integers(1, 2), rooms=st.integers(2, 4), cells=st.integers(2, 3),
       seed=st.integers(0, 3), mission=st.sampled_from(["reach", "patrol"]))
def test_counts_equal_the_enumerated_moves_on_buildings(floors, rooms, cells, seed, mission):
    check_counts(building_spec(BuildingParams(floors, rooms, cells, seed=seed,
                                              mission=mission)).world)
