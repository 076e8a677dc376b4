"""The congruences' memos (a floor's target-independent part per order of its rooms, formula
shapes per renaming of their atoms): each congruence equal to one computed fresh, in another
order, with the memos emptied."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

import hrspec.world.congruence as C
from hrspec.logic import ast as A
from hrspec.world import contexts, load_reference_spec, post
from hrspec.world.generate import BuildingParams, building_spec
from tests.strategies import formulas


def every_congruence(spec, order):
    out = {}
    for layer in (0, 1):
        for ctx in order(contexts(spec.world, layer)):
            for target in order((None, ctx, *post(spec.world, layer, ctx))):
                c = C.congruence(spec, layer, ctx, target)
                out[(layer, ctx, target)] = (c.signature, dict(c.keys), dict(c.atoms))
    return out


def check(spec):
    warm = every_congruence(spec, list)
    C._FLOORS.clear()
    C._SHAPES.clear()
    C._PARTS.clear()
    fresh = every_congruence(spec, lambda xs: list(reversed(list(xs))))
    assert warm == fresh


def test_the_reference_specs_congruences_equal_fresh_ones():
    check(load_reference_spec())


def test_congruent_rooms_share_one_part():
    spec = building_spec(BuildingParams(3, 4, 2, seed=1))
    parts = {}
    for room in contexts(spec.world, 0):
        part = C.congruence(spec, 0, room, None).signature[1]
        for other in parts.values():
            assert (part is other) == (part == other)
        parts[room] = part
    assert len({id(p) for p in parts.values()}) < len(parts)  # some rooms are congruent


@settings(max_examples=6, deadline=None)
@given(floors=st.integers(1, 3), rooms=st.integers(2, 4), seed=st.integers(0, 3),
       mission=st.sampled_from(["reach", "patrol"]))
def test_generated_buildings_congruences_equal_fresh_ones(floors, rooms, seed, mission):
    check(building_spec(BuildingParams(floors, rooms, 2, seed=seed, mission=mission)))


@settings(max_examples=80, deadline=None)
@given(f=formulas(("a", "b", "c"), max_depth=3),
       names=st.dictionaries(st.sampled_from("abc"), st.sampled_from(["@x", "@y", "a", "c"])))
def test_a_kept_shape_is_the_shape_of_the_renamed_formula(f, names):
    first = C._shape(f, names)
    assert first == A.shape(f, lambda a: names.get(a, a))
    assert C._shape(f, dict(names)) == first  # a hit, from an equal renaming
    renamed = {k: v + "'" for k, v in names.items()}
    if renamed != names and set(names) & set(map(str, C._sorted_atoms(f))):
        assert C._shape(f, renamed) == A.shape(f, lambda a: renamed.get(a, a)) != first


@settings(max_examples=60, deadline=None)
@given(spots=st.frozensets(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=1))
def test_kept_neighbours_are_the_4_neighbours_among_the_cells(spots):
    near = C._near(spots)
    assert set(near) == spots
    for (r, k), got in near.items():
        want = [("in", n) for n in spots if abs(n[0] - r) + abs(n[1] - k) == 1]
        assert got == tuple(sorted(want))
