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


# --------------------------------------------------- against a reference construction

from hypothesis import HealthCheck, given, settings  # noqa: E402

from hrspec.games.arena import arena_from_game_graph  # noqa: E402
from hrspec.hierarchy.specs import context_atom  # noqa: E402
from hrspec.world import contexts, holding_atom, load_spec  # noqa: E402
from hrspec.world.arenas import STAY_ATOM, Stay  # noqa: E402
from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402
from hrspec.world.layering import TOP_LAYER, context_of  # noqa: E402
from tests.worlds import worlds  # noqa: E402


def _reference_arena(world, layer, ctx, held, stays):
    """The local arena straight from the local game graph: states as they are (no
    numbering), unrestricted env states in the system's moves, every label and name
    computed per vertex."""
    g = local_game(world, layer, ctx)

    def base(y):
        return y.state if isinstance(y, Stay) else y

    def env_moves(x, y):
        return (x,) if g.is_exit(base(y)) else g.env_moves(x, base(y))

    def sys_moves(x, y):
        if g.is_exit(base(y)):
            return ()
        out = list(g.sys_moves(x, base(y)))
        stay = Stay(base(y)) if stays else base(y)
        if layer > 0 and stay not in out:
            out.append(stay)
        return out

    def label(x, y):
        b = base(y)
        here = ctx if layer >= TOP_LAYER else context_of(world, layer, b)
        out = x | g.label(frozenset(), b) | {context_atom(here)}
        return out | {STAY_ATOM} if isinstance(y, Stay) else out

    def name(kind, x, y):
        return (f"{kind}({','.join(sorted(x))}|{g.name(base(y))}"
                f"{', stayed' if isinstance(y, Stay) else ''})")

    starts = [y for y in g.inside
              if held is None or layer > 0 or g.held_atoms(frozenset(), y) == held]
    initial = [(x, y) for y in starts for x in g.env_states_at(y)
               if held is None or layer == 0 or g.held_atoms(x, y) == held]
    return arena_from_game_graph(initial, env_moves, sys_moves, label, dead_ends="loop",
                                 name=name, distinct=True)


def _check_local_arenas(spec, contexts_per_layer=None):
    world = spec.world
    items = [frozenset()] + [frozenset({holding_atom(i)}) for i in sorted(world.item_names)]
    for layer in (TOP_LAYER, 1, 0):
        for ctx in list(contexts(world, layer))[:contexts_per_layer]:
            for held in [None, *items]:
                for stays in (False, True):
                    arena, ids, _ = local_arena(world, layer, ctx, held=held, stays=stays)
                    ref, ref_ids = _reference_arena(world, layer, ctx, held, stays)
                    assert ids == ref_ids and list(ids) == list(ref_ids)
                    assert (arena.owner, arena.succ_offsets, arena.succ_targets,
                            arena.pred_offsets, arena.pred_sources, arena.names,
                            arena.labels) == (ref.owner, ref.succ_offsets, ref.succ_targets,
                                              ref.pred_offsets, ref.pred_sources, ref.names,
                                              ref.labels)


def test_local_arenas_of_the_reference_spec_equal_the_reference_construction():
    _check_local_arenas(load_reference_spec())


def test_local_arenas_of_a_generated_building_equal_the_reference_construction():
    _check_local_arenas(building_spec(BuildingParams(2, 4, 2, 2, 1, "reach", "adjacent")), 3)


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_local_arenas_of_random_worlds_equal_the_reference_construction(plan):
    _check_local_arenas(load_spec(plan.text, "random.hrs"), 2)
