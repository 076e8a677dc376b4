"""Local games that differ only in held items they neither pick up nor read share one solve,
and so do a context's own task and staying inside it (the same game).

:meth:`WorldProblem.unread_items` names the items a local game can neither pick up (none
lies in the context) nor read (its task and assumptions have no ``holding`` atom of them);
the games holding such an item and not holding it then share one solve, the item swapped in
every letter. The oracle is a direct solve (``share=False``) of every game read that way:
the same realizability and, along random walks through the direct game's explicit arena,
the same won verdicts, kept moves (options, alternatives) and a move among them.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.controller.synth import _start, needed_games, synthesize
from hrspec.world import holding_atom, load_reference_spec, load_spec, local_game
from hrspec.world.arenas import Stay
from hrspec.world.generate import BuildingParams, building_spec
from hrspec.world.problem import CongruentStrategy, WorldProblem
from tests.worlds import worlds


def _swapped(problem: WorldProblem) -> list[tuple]:
    """The cache keys whose strategy was read from another game with held items swapped."""
    return [k for k, s in problem.cache.items()
            if isinstance(s, CongruentStrategy) and (s.held[0] or s.held[1])]


def _crossed(problem: WorldProblem) -> list[tuple]:
    """The cache keys of staying inside read from the same context's own-task solve."""
    out = []
    for (layer, ctx, target, held), s in problem.cache.items():
        own = problem.cache.get((layer, ctx, None, held))
        if (target == ctx and isinstance(s, CongruentStrategy) and own is not None
                and not isinstance(own, CongruentStrategy) and s.solution is own.solution):
            out.append((layer, ctx, target, held))
    return out


def _walks(shared, direct, rng: random.Random, walks: int = 6, steps: int = 12) -> int:
    """Compare the two strategies along random walks of ``direct``'s arena; returns the
    letters compared."""
    ids = direct.vertices.ids
    g = direct.graph
    starts = sorted((k for k in ids if k[0] == "env" and not isinstance(k[2], Stay)
                     and not g.is_exit(k[2])), key=repr)
    env_at: dict = {}
    for kind, x, y in ids:
        if kind == "sys":
            env_at.setdefault(y, []).append(x)
    compared = 0
    for _ in range(walks if starts else 0):
        _, x, y = rng.choice(starts)
        history = [(x, y)]
        for step in range(steps):
            assert shared.won(history) == direct.won(history), history
            xs = sorted(env_at.get(history[-1][1], ()), key=sorted)
            if not xs:
                break
            x_new = rng.choice(xs)
            options = direct.options(history, x_new, step)
            # the same moves kept; their order among equally ranked ones may differ
            assert sorted(shared.options(history, x_new, step), key=repr) == sorted(
                options, key=repr), (history, x_new)
            assert shared.alternatives(history, x_new, step) == direct.alternatives(
                history, x_new, step), (history, x_new)
            move, own = shared.move(history, x_new, step), direct.move(history, x_new, step)
            assert move == own or (move in options and own in options), (history, x_new)
            compared += 1
            if not options:
                break
            y = rng.choice(options)
            if isinstance(y, Stay) or g.is_exit(y):
                break
            history = history + [(x_new, y)]
    return compared


def check_swapped_answers(spec, seed: int = 0) -> tuple[int, int]:
    """Every game synthesis reads from another's solve (held items swapped, staying inside
    read from the own task, or a congruent context) answers as its direct solve; returns
    (games with held items swapped or staying read from the own task, letters) compared."""
    problem = WorldProblem(spec)
    synthesize(spec, problem=problem)
    direct = WorldProblem(spec, share=False)
    rng = random.Random(seed)
    letters = 0
    keys = [k for k, s in problem.cache.items() if isinstance(s, CongruentStrategy)]
    for layer, ctx, target, held in keys:
        items = tuple(sorted(i for i in spec.world.items if holding_atom(i) in held))
        mine = direct.strategy(layer, ctx, target, _start(spec, layer, ctx, items))
        shared = problem.cache[(layer, ctx, target, held)]
        assert bool(shared.realizable) == bool(mine.realizable), (layer, ctx, target, held)
        letters += _walks(shared, mine, rng)
    return len(set(_swapped(problem)) | set(_crossed(problem))), letters


def test_unread_items_are_outside_the_context_and_its_task():
    spec = load_reference_spec()
    problem = WorldProblem(spec)
    w = spec.world
    texts = {t.context: t.text for t in spec.tasks}
    assert "holding" not in "".join(line for line in spec.spec.text.splitlines()
                                    if line.lstrip().startswith("assume"))
    for layer, ctx, _, _ in needed_games(spec):
        unread = problem.unread_items(layer, ctx)
        if layer == 2:
            assert unread == frozenset()
            continue
        rooms = [ctx] if layer == 0 else [str(r) for r in local_game(w, 1, ctx).inside]
        task = texts.get(ctx, "")
        for item in w.items:
            lies_here = any(item in w.room_items(r) for r in rooms)
            read = f"holding({item})" in task.replace(" ", "")
            assert (item in unread) == (not lies_here and not read), (layer, ctx, item)


def test_reference_spec_swapped_games_answer_as_direct_solves():
    games, letters = check_swapped_answers(load_reference_spec())
    assert games > 0 and letters > 0, "nothing swapped: the comparison would be vacuous"


@pytest.mark.parametrize("params", [BuildingParams(2, 4, 2), BuildingParams(3, 2, 3, 1, 1)],
                         ids=lambda p: p.name)
def test_generated_buildings_swapped_games_answer_as_direct_solves(params):
    games, letters = check_swapped_answers(building_spec(params))
    assert games > 0 and letters > 0


def test_swapping_saves_solves():
    spec = building_spec(BuildingParams(2, 4, 2))
    problem = WorldProblem(spec)
    report = synthesize(spec, problem=problem)
    assert _swapped(problem) and _crossed(problem)
    # without the swap every held set is solved apart: one solve per class and held set
    classes = {(problem._congruence(l, c, t).signature if l < 2 else c,  # noqa: E741
                h) for l, c, t, h in problem.cache}
    assert report.solves < len(classes)


@pytest.mark.slow
@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(worlds())
def test_random_worlds_swapped_games_answer_as_direct_solves(plan):
    check_swapped_answers(load_spec(plan.text, "random.hrs"))
