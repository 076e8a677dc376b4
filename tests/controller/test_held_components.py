"""``WorldProblem.strategy(..., start=(x, y))`` solves a local game only from the starts that
hold the same items as ``start``: the restricted solve must be the full solve (``start=None``)
cut down to the part of the local game those starts reach.

Checked on the bundled reference spec (item ``bottle``) and on a small generated building
(item ``target``), for every room (layer 0) and floor (layer 1), every target in ``post``
and None, every held set of the context's starts, under ``aa`` and ``winning``:

(a) the restricted arena is the full arena's part reachable from the starts with that held
    set (reachability and held sets recomputed here by BFS over the full arena);
(b) from every non-exit env vertex of the restricted arena, realizability (``move`` then
    ``realizable``) is the same in both solves, and the restricted strategy's move stays in
    the full solve's winning region;
(c) ``run_mission`` gives the same step records with the restricted solves as with a
    ``WorldProblem`` whose ``strategy`` ignores ``start``.
"""

from __future__ import annotations

import inspect
from collections import deque

import pytest

import hrspec.controller.run as run_module
from hrspec.world.arenas import Stay
from hrspec.controller.run import run_mission
from hrspec.world.problem import WorldProblem
from hrspec.world import load_reference_spec, post
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.model import holding_atom

SPECS = {
    "reference": load_reference_spec,
    "building_2_2_2": lambda: building_spec(BuildingParams(2, 2, 2, 1, 0, "reach", "adjacent")),
}
SEEDS = (0, 1, 2)


@pytest.fixture(scope="module", params=sorted(SPECS))
def spec(request):
    return SPECS[request.param]()


def _problem(spec, concept):
    """A WorldProblem that solves every context itself (no sharing of one solve between
    congruent contexts, where that option exists): the restricted arena is then its own."""
    kw = {"concept": concept}
    if "share" in inspect.signature(WorldProblem).parameters:
        kw["share"] = False
    return WorldProblem(spec, **kw)


def _held(layer, x, y) -> frozenset[str]:
    """Held items of a letter, written out: the pose's items at layer 0, the observed
    ``holding_*`` atoms above."""
    if layer == 0:
        return frozenset(holding_atom(i) for i in y.held)
    return frozenset(a for a in x if a.startswith("holding_"))


def _contexts(world):
    out = []
    for layer, names in ((0, [r for f in world.floors for r in f.rooms]), (1, world.floor_names)):
        for ctx in names:
            for target in (*post(world, layer, ctx), None):
                out.append((layer, ctx, target))
    return out


def _reachable(arena, seeds) -> set[int]:
    seen = set(seeds)
    todo = deque(seen)
    while todo:
        v = todo.popleft()
        for w in arena.successors(v):
            if w not in seen:
                seen.add(w)
                todo.append(w)
    return seen


def _starts_by_held(layer, full):
    """Held set -> the full arena's start letters (non-exit env vertices) holding it."""
    out: dict = {}
    for (kind, x, y) in full.ids:
        if kind == "env" and not full.graph.is_exit(y):
            out.setdefault(_held(layer, x, y), []).append((x, y))
    return out


@pytest.mark.parametrize("concept", ["aa", "winning"])
def test_restricted_solves_are_the_full_solve_on_the_reached_part(spec, concept):
    world = spec.world
    full_p, part_p = _problem(spec, concept), _problem(spec, concept)
    counts = {"solves": 0, "held_nonempty": 0, "smaller": 0, "env_vertices": 0, "moves": 0,
              "unrealizable": 0, "moves_differ": 0}
    for layer, ctx, target in _contexts(world):
        full = full_p.strategy(layer, ctx, target)
        g = full.graph
        arena = full.solution.game.source
        assert arena.num_vertices == len(full.ids)
        by_held = _starts_by_held(layer, full)
        # items are held or not: every held set occurs among the starts
        assert frozenset() in by_held and len(by_held) == 2 ** len(world.item_names)
        restricted = {}
        for held, starts in by_held.items():
            part = part_p.strategy(layer, ctx, target, starts[0])
            counts["solves"] += 1
            counts["held_nonempty"] += bool(held)
            # the cache key is the held set: every start holding it gets the same solve
            assert all(part_p.strategy(layer, ctx, target, s) is part for s in starts)
            assert part is not part_p.strategy(layer, ctx, target)
            restricted[held] = part

            # (a) the restricted arena = the full arena's part reached from these starts
            seeds = [full.ids[("env", x, y)] for x, y in starts]
            reach = _reachable(arena, seeds)
            reach_keys = {full.states[v] for v in reach}
            assert set(part.ids) == reach_keys
            assert ({k for k in part.ids if k[0] == "env"}
                    == {k for k in reach_keys if k[0] == "env"})
            # items are never dropped: the reached letters hold at least these items
            assert all(_held(layer, k[1], k[2]) >= held for k in reach_keys if k[0] == "env")
            part_arena = part.solution.game.source
            for key, v in part.ids.items():
                w = full.ids[key]
                assert part_arena.owner[v] == arena.owner[w]
                assert part_arena.labels[v] == arena.labels[w]
                assert (sorted(part.states[t] for t in part_arena.successors(v))
                        == sorted(full.states[t] for t in arena.successors(w))), key
            counts["smaller"] += len(part.ids) < len(full.ids)

            # (b) realizability from every non-exit env vertex, and the moves
            realizable_here = []
            for key in part.ids:
                kind, x, y = key
                if kind != "env" or isinstance(y, Stay) or g.is_exit(y):
                    continue  # (a stay's copy of a state is no letter a history starts with)
                counts["env_vertices"] += 1
                for x_new in g.env_moves(x, y):
                    a = full.move([(x, y)], x_new, 0)
                    ra = full.realizable
                    b = part.move([(x, y)], x_new, 0)
                    rb = part.realizable
                    counts["moves"] += 1
                    assert ra == rb, (layer, ctx, target, key, x_new)
                    assert (a is None) == (b is None), (layer, ctx, target, key, x_new, a, b)
                    counts["unrealizable"] += not ra
                    counts["moves_differ"] += a != b
                    realizable_here.append(ra)
                    if b is None or g.is_exit(b) or not ra:
                        continue
                    # the restricted strategy's move keeps the play winning for the full solve
                    assert b in g.sys_moves(x_new, y) or (layer > 0 and b == y)
                    for x2 in g.env_moves(x_new, b):
                        full.move([(x, y), (x_new, b)], x2, 0)
                        assert full.realizable, (layer, ctx, target, key, x_new, b, x2)
            # the restricted solve is realizable iff every start it covers is
            assert part.solution.realizable == all(realizable_here)
        # different held sets are different solves
        assert len({id(s) for s in restricted.values()}) == len(restricted)
    assert counts["solves"] >= 12 and counts["held_nonempty"] >= 6, counts
    assert counts["smaller"] >= 1, counts  # some restriction does cut the game
    if concept == "winning":  # realizability does vary there, so (b) compares something
        assert counts["unrealizable"] >= 10 and counts["moves"] - counts["unrealizable"] >= 10, counts


class _StartIgnoringProblem(WorldProblem):
    """Solves every local game from all its starts (the behaviour before the restriction)."""

    def strategy(self, layer, context, target, start=None):
        return super().strategy(layer, context, target, None)


def _records(result):
    return [(r.k, r.x, r.y, r.layers) for r in result.records]


@pytest.mark.parametrize("seed", SEEDS)
def test_controller_runs_are_the_same_with_restricted_solves(spec, seed, monkeypatch):
    restricted = run_mission(spec, env="random", seed=seed, steps=300)
    with monkeypatch.context() as m:
        m.setattr(run_module, "WorldProblem", _StartIgnoringProblem)
        unrestricted = run_mission(spec, env="random", seed=seed, steps=300)
    assert type(unrestricted.problem) is _StartIgnoringProblem
    assert type(restricted.problem) is WorldProblem
    # the two runs did solve differently: held sets in the keys vs never
    assert all(k[3] is not None for k in restricted.problem.cache)
    assert all(k[3] is None for k in unrestricted.problem.cache)
    assert restricted.verdict_line == unrestricted.verdict_line == "verdict: DONE"
    assert [y for _, y in restricted.controller.play] == [y for _, y in unrestricted.controller.play]
    assert _records(restricted) == _records(unrestricted)
    # the mission picks its item up on the way
    assert any(y.held for _, y in restricted.controller.play)


def test_reference_runs_solve_with_an_item_in_hand():
    """On the reference spec some local history starts holding the bottle, so the runs above
    compare solves restricted to a non-empty held set too."""
    spec = load_reference_spec()
    keys = set()
    for seed in SEEDS:
        keys |= set(run_mission(spec, env="random", seed=seed, steps=300).problem.cache)
    assert {k[3] for k in keys} == {frozenset(), frozenset({"holding_bottle"})}
    assert any(k[0] == 1 and k[3] for k in keys)  # a floor game too
