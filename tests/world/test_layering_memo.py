"""The abstractions a :class:`WorldLayering` remembers answer as the free functions that
define them (α_s, α_e, r), on random worlds, poses, held items and door states, asked
again and again (remembered answers) and past the memo's size limit."""

from __future__ import annotations

import random

from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.world import layering as lay
from hrspec.world import load_reference_spec
from hrspec.world.build import load_spec
from hrspec.world.layering import WorldLayering, alpha_e, alpha_s, restrict
from hrspec.world.model import Pose, holding_atom, open_atom
from tests.worlds import worlds


def _asks(world, rng: random.Random, n: int):
    cells = sorted(world.cell_room)
    items = sorted(world.items)
    doors = sorted(world.doors)
    for _ in range(n):
        held = frozenset(i for i in items if rng.random() < 0.5)
        x = frozenset(open_atom(d) for d in doors if rng.random() < 0.5)
        x |= frozenset(holding_atom(i) for i in held if rng.random() < 0.5)
        yield Pose(rng.choice(cells), held), x


def _check(world, layering: WorldLayering, rng: random.Random, n: int) -> None:
    for pose, x in _asks(world, rng, n):
        room = alpha_s(world, 1, pose)
        assert layering.alpha_s(1, pose) == room
        assert layering.alpha_s(2, room) == alpha_s(world, 2, room)
        assert layering.alpha_e(1, x, pose) == alpha_e(world, 1, x, pose)
        assert layering.alpha_e(2, x, room) == alpha_e(world, 2, x, room)
        floor = alpha_s(world, 2, room)
        assert layering.restrict(0, room, x) == restrict(world, 0, room, x)
        assert layering.restrict(1, floor, x) == restrict(world, 1, floor, x)
        assert layering.restrict(2, None, x) == x


@settings(max_examples=25, deadline=None)
@given(worlds(), st.integers(0, 2 ** 16))
def test_remembered_abstractions_are_the_definitions(plan, seed):
    world = load_spec(plan.text, "random.hrs").world
    layering = WorldLayering(world)
    rng = random.Random(seed)
    _check(world, layering, rng, 60)
    _check(world, layering, random.Random(seed), 60)  # the same questions: remembered


def test_memo_limit_starts_afresh(monkeypatch):
    plan_world = load_reference_spec().world
    monkeypatch.setattr(lay, "MEMO_LIMIT", 3)
    layering = WorldLayering(plan_world)
    _check(plan_world, layering, random.Random(1), 200)
    assert len(layering._up) <= 3 and len(layering._seen) <= 3
