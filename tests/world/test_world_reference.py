"""The reference spec resolves to the world one reads off its maps by hand.

Map coordinates are 0-based (row, col) in the dedented map; f1's map row 0 is file line 8
and its column 0 is file column 7.
"""

from __future__ import annotations

import pytest

from hrspec.grammar.hrs import parse_spec
from hrspec.logic import ast as A
from hrspec.world import (Cell, Pose, alpha_e, alpha_s, context_of, flat_game, initial_state,
                          load_reference_spec, local_game, post, reference_spec_text, restrict,
                          visible_atoms)
from hrspec.errors import LimitExceededError


@pytest.fixture(scope="module")
def loaded():
    return load_reference_spec()


@pytest.fixture(scope="module")
def world(loaded):
    return loaded.world


def f1(r, c):
    return Cell("f1", r, c)


def f2(r, c):
    return Cell("f2", r, c)


def test_reference_text_is_the_bundled_file():
    from pathlib import Path

    import hrspec

    bundled = Path(hrspec.__file__).parent / "data" / "robot_building.hrs"
    assert bundled.read_text(encoding="utf-8") == reference_spec_text()


def test_rooms_and_cells(world):
    assert sorted(world.rooms) == ["f1.hall", "f1.kitchen", "f1.lab", "f2.office", "f2.storage"]
    assert world.rooms["f1.kitchen"].cells == {f1(r, c) for r in (1, 2) for c in range(1, 5)}
    lab = {f1(1, c) for c in range(6, 11)} | {f1(2, c) for c in range(6, 11)}
    assert world.rooms["f1.lab"].cells == lab          # the stair cell (1,10) is a lab cell
    hall = {f1(4, c) for c in range(1, 11)}            # the start cell (4,4) is a hall cell
    assert world.rooms["f1.hall"].cells == hall
    office = {f2(1, c) for c in range(1, 5)} | {f2(2, c) for c in range(1, 5)}
    assert world.rooms["f2.office"].cells == office
    storage = {f2(1, c) for c in range(6, 10)} | {f2(2, c) for c in range(6, 10)}
    assert world.rooms["f2.storage"].cells == storage


def test_doors_stairs_items_start(world):
    d1, d2, d3 = (world.doors[n] for n in ("d1", "d2", "d3"))
    assert d1.cell == f1(1, 5) and set(zip(d1.sides, d1.rooms)) == {
        (f1(1, 4), "f1.kitchen"), (f1(1, 6), "f1.lab")}
    assert d2.cell == f1(3, 2) and set(zip(d2.sides, d2.rooms)) == {
        (f1(2, 2), "f1.kitchen"), (f1(4, 2), "f1.hall")}
    assert d3.cell == f2(1, 5) and set(zip(d3.sides, d3.rooms)) == {
        (f2(1, 4), "f2.office"), (f2(1, 6), "f2.storage")}
    (st,) = world.stairs.values()
    assert set(st.cells) == {f1(1, 10), f2(1, 1)} and set(st.rooms) == {"f1.lab", "f2.office"}
    assert world.items["bottle"].cell == f2(2, 8) and world.items["bottle"].room == "f2.storage"
    assert world.start == f1(4, 4)
    assert initial_state(world) == Pose(f1(4, 4), frozenset())


def test_map_positions_are_file_positions():
    spec = parse_spec(reference_spec_text(), "rb.hrs")
    m = spec.world.floors[0].map
    assert m.position(4, 4) == (12, 11)   # the '@'
    assert m.position(1, 5) == (9, 12)    # door d1


def test_tasks_assumptions_scenarios(loaded):
    tasks = {t.context: (t.layer, t.formula) for t in loaded.tasks}
    atom = A.atom
    assert tasks == {
        "building": (2, A.eventually(A.and_(atom("at_f2"), A.eventually(atom("at_f1"))))),
        "f2": (1, A.eventually(atom("at_f2_storage"))),
        "f2.storage": (0, A.eventually(atom("holding_bottle"))),
        "f1": (1, A.implies(atom("holding_bottle"), A.eventually(atom("at_f1_kitchen")))),
    }
    assert loaded.task("f1.hall") == A.TRUE
    (a,) = loaded.assumptions
    assert set(a.conjuncts) == {A.always(A.eventually(atom(f"open_d{i}"))) for i in (1, 2, 3)}
    (s,) = loaded.scenarios
    assert s.env[0].action == "close" and s.env[0].door == "d3" and (s.env[0].start, s.env[0].end) == (0, 6)
    assert s.expectations[0].formula == atom("at_f2_storage") and s.done_within == 200


def test_summary_and_warnings(loaded):
    assert loaded.summary() == ("robot_building: 2 floors, 5 rooms, 3 doors, 1 stair, 1 item, "
                                "4 tasks, 1 assumption, 1 scenario")
    untasked = sorted(w.message.split()[1] for w in loaded.warnings)
    assert untasked == ["f1.hall", "f1.kitchen", "f1.lab", "f2.office"]


def test_exits_and_post(world):
    k = local_game(world, 0, "f1.kitchen")
    assert k.env_atoms == ("open_d1", "open_d2")
    assert {p.cell for p in k.exits} == {f1(1, 6), f1(4, 2)}
    assert len(k.exits) == 4 and len(k.inside) == 16
    assert {k.exit_context(p) for p in k.exits} == {"f1.lab", "f1.hall"}
    lab = local_game(world, 0, "f1.lab")
    assert {p.cell for p in lab.exits} == {f1(1, 4), f2(1, 1)}
    assert post(world, 0, "f1.lab") == ("f1.kitchen", "f2.office")
    assert post(world, 0, "f1.hall") == ("f1.kitchen",)
    g1 = local_game(world, 1, "f1")
    assert g1.env_atoms == ("closed_d1", "closed_d2", "holding_bottle", "open_d1", "open_d2")
    assert set(g1.inside) == {"f1.hall", "f1.kitchen", "f1.lab"} and tuple(g1.exits) == ("f2.office",)
    assert g1.exit_context("f2.office") == "f2"
    assert tuple(local_game(world, 1, "f2").exits) == ("f1.lab",)
    assert post(world, 1, "f1") == ("f2",)
    g2 = local_game(world, 2, "building")
    assert set(g2.inside) == {"f1", "f2"} and tuple(g2.exits) == ()


def test_layer0_moves(world):
    k = local_game(world, 0, "f1.kitchen")
    p = Pose(f1(1, 4))
    closed = set(k.sys_moves(frozenset(), p))
    assert closed == {Pose(f1(1, 4)), Pose(f1(1, 3)), Pose(f1(2, 4))}
    assert set(k.sys_moves(frozenset({"open_d1"}), p)) == closed | {Pose(f1(1, 6))}
    assert k.sys_moves(frozenset(), Pose(f1(1, 6))) == ()           # exits are sinks
    assert len(k.env_moves(frozenset(), p)) == 4                     # any config of d1, d2
    st = local_game(world, 0, "f2.storage")
    bottle = Pose(f2(2, 8))
    assert Pose(f2(2, 8), frozenset({"bottle"})) in st.sys_moves(frozenset(), bottle)
    lab = local_game(world, 0, "f1.lab")
    assert Pose(f2(1, 1)) in lab.sys_moves(frozenset(), Pose(f1(1, 10)))
    assert lab.label(frozenset({"open_d1"}), Pose(f1(1, 10), frozenset({"bottle"}))) == {
        "open_d1", "at_f1_lab", "at_f1", "holding_bottle"}


def test_layer1_and_layer2_moves(world):
    g = local_game(world, 1, "f1")
    shut = frozenset({"closed_d1", "closed_d2"})
    assert g.sys_moves(shut, "f1.kitchen") == ()
    assert g.sys_moves(frozenset({"open_d1", "closed_d2"}), "f1.kitchen") == ("f1.lab",)
    assert set(g.sys_moves(frozenset({"open_d1", "open_d2"}), "f1.kitchen")) == {"f1.lab", "f1.hall"}
    assert g.sys_moves(frozenset({"closed_d1"}), "f1.lab") == ("f2.office",)
    # the env sets the doors of the robot's room, whatever it observed before; no item on
    # f1: holding cannot grow there
    for x in (shut, frozenset({"open_d2"}), frozenset()):
        assert set(g.env_moves(x, "f1.kitchen")) == {
            shut, frozenset({"open_d1", "closed_d2"}), frozenset({"closed_d1", "open_d2"}),
            frozenset({"open_d1", "open_d2"})}
    assert set(g.env_moves(shut, "f1.hall")) == {frozenset({"open_d2"}), frozenset({"closed_d2"})}
    # at the hall the robot came from the hall (d2 either way) or from the kitchen through
    # d2 (open); never from the lab
    assert set(g.env_states_at("f1.hall")) == {
        frozenset(o) | h for h in (frozenset(), frozenset({"holding_bottle"}))
        for o in (("open_d2",), ("closed_d2",), ("open_d1", "open_d2"), ("closed_d1", "open_d2"))}
    # after the stair from f2 the robot has seen no door of f1
    assert frozenset() in set(g.env_states_at("f1.lab"))
    g2f = local_game(world, 1, "f2")
    assert set(g2f.env_moves(frozenset(), "f2.storage")) == {
        frozenset(s) for s in (("closed_d3",), ("open_d3",), ("closed_d3", "holding_bottle"),
                               ("open_d3", "holding_bottle"))}
    assert set(g2f.env_moves(frozenset(), "f2.office")) == {frozenset({"closed_d3"}),
                                                           frozenset({"open_d3"})}
    # held items stay held
    assert all("holding_bottle" in x for x in g2f.env_moves(frozenset({"holding_bottle"}), "f2.office"))
    top = local_game(world, 2, "building")
    assert set(top.env_moves(frozenset(), "f2")) == {frozenset(), frozenset({"holding_bottle"})}
    assert top.env_moves(frozenset(), "f1") == (frozenset(),)
    assert top.sys_moves(frozenset(), "f1") == ("f2",)
    assert top.label(frozenset(), "f2") == {"at_f2"}


def test_abstraction_and_restriction(world):
    p = Pose(f2(2, 8), frozenset({"bottle"}))
    assert alpha_s(world, 1, p) == "f2.storage" and alpha_s(world, 2, "f2.storage") == "f2"
    assert alpha_e(world, 1, frozenset({"open_d1"}), p) == {"closed_d3", "holding_bottle"}
    assert alpha_e(world, 1, frozenset({"open_d1"}), Pose(f1(1, 4))) == {"open_d1", "closed_d2"}
    assert alpha_e(world, 2, frozenset({"open_d1", "holding_bottle"}), "f1.lab") == {"holding_bottle"}
    assert restrict(world, 0, "f1.hall", frozenset({"open_d1", "open_d2", "open_d3"})) == {"open_d2"}
    assert restrict(world, 1, "f2", frozenset({"open_d1", "open_d3", "holding_bottle"})) == {
        "open_d3", "holding_bottle"}
    assert context_of(world, 0, p) == "f2.storage" and context_of(world, 1, "f1.lab") == "f1"
    assert context_of(world, 2, "f1") == "building"


def test_visible_atoms(world):
    assert visible_atoms(world, 0, "f2.storage") == (
        "at_f2", "at_f2_office", "at_f2_storage", "holding_bottle", "open_d3")
    assert visible_atoms(world, 2, "building") == ("at_f1", "at_f2", "holding_bottle")


def test_flat_game(world):
    g = flat_game(world)
    assert len(g.sys_states) == (8 + 10 + 10 + 8 + 8) * 2 and len(g.env_states) == 8
    with pytest.raises(LimitExceededError):
        flat_game(world, max_states=100)
