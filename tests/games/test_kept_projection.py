"""Products that share an arena and an assumption DBA (the targets of one context) with the
assumption's label projection kept (``product._kept_projection``): each equal to the product
built with every memo emptied first."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

import hrspec.games.product as P
from hrspec.games.product import build_product_game
from hrspec.world import contexts, post
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.problem import WorldProblem


def fields(game):
    a = game.arena
    return (a.owner, list(a.succ_offsets), list(a.succ_targets), list(a.names), list(a.labels),
            list(game.base), list(game.task_state), [list(s) for s in game.assumption_states],
            game.done, game.goal, game.tail, dict(game.initial))


@settings(max_examples=4, deadline=None)
@given(rooms=st.integers(2, 4), seed=st.integers(0, 3))
def test_kept_projections_give_the_fresh_products(rooms, seed):
    spec = building_spec(BuildingParams(1, rooms, 2, seed=seed))
    problem = WorldProblem(spec)
    for ctx in contexts(spec.world, 0):
        arena, vertices, g, states, exits, starts = problem._arena(0, ctx)
        dba = problem._assumption(0, ctx)
        for target in (ctx, *post(spec.world, 0, ctx)):
            task = problem.compiled.local_spec(0, ctx, target)
            kw = dict(initial=starts, exits=exits, read=vertices.read, merge=True)
            kept = fields(build_product_game(arena, task, dba, **kw))
            P._PROJECTIONS.clear()
            P._AUG_CACHE.clear()
            assert kept == fields(build_product_game(arena, task, dba, **kw)), (ctx, target)
