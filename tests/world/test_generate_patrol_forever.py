"""``hrspec generate building --mission patrol-forever``: the text of its tasks, that it loads
and checks as an ``(ltl)`` top task, and that runs patrol again and again.

Expected texts are written by hand from the mission's definition (docs of
:mod:`hrspec.world.generate`); laps are counted on the play by an oracle of their own
(:func:`room_laps`, :func:`floor_visits`), not read from the run's lap counter.
"""

from __future__ import annotations

import re

import pytest

from hrspec.cli import main
from hrspec.controller.run import run_mission
from hrspec.errors import HrspecError
from hrspec.world import load_spec_file
from hrspec.world.generate import BuildingParams, building_spec, generate_building


def tasks_of(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.startswith("task ")]


def test_the_tasks_of_three_floors_by_hand():
    text = generate_building(BuildingParams(3, 4, 2, mission="patrol-forever"))
    assert tasks_of(text) == [
        "task building (ltl): G F at(f1) & G F at(f2) & G F at(f3)",
        "task f1: F (at(f1.r3) & F at(f1.r1))",
        "task f2: F at(f2.r3)",
        "task f3: F at(f3.r3)",
    ]
    assert "spec building_3_4_2_patrol_forever\n" in text


def test_the_world_is_the_patrol_world():
    """Only the mission lines differ from the finite patrol (same map, doors and stairs)."""
    forever = generate_building(BuildingParams(4, 5, 3, 2, seed=2, mission="patrol-forever"))
    finite = generate_building(BuildingParams(4, 5, 3, 2, seed=2, mission="patrol"))
    cut = "assume forall d in doors: G F open(d)"
    world = forever[forever.index("world building"):forever.index(cut)]
    assert world == finite[finite.index("world building"):finite.index(cut)]


def test_a_bare_patrol_stays_finite():
    text = generate_building(BuildingParams(2, 2, 2, mission="patrol"))
    assert "(ltl)" not in text
    assert "task building: F (at(f2) & F at(f1))" in tasks_of(text)


@pytest.mark.parametrize("floors,rooms,cells,k", [(2, 2, 2, 1), (3, 4, 3, 2), (6, 8, 2, 1)])
def test_generated_specs_load_with_an_ltl_top_task(floors, rooms, cells, k):
    spec = building_spec(BuildingParams(floors, rooms, cells, k, mission="patrol-forever"))
    assert spec.infinite
    assert spec.task_logic("building") == "ltl"
    assert all(spec.task_logic(f"f{f}") == "ltlf" for f in range(1, floors + 1))
    assert len(spec.tasks) == floors + 1


def test_one_floor_is_refused():
    with pytest.raises(HrspecError, match="--floors 2 or more"):
        BuildingParams(1, 2, 2, mission="patrol-forever")


def test_cli_writes_a_file_that_checks_and_refuses_one_floor(tmp_path, capsys):
    out = tmp_path / "p.hrs"
    assert main(["generate", "building", "--floors", "2", "--rooms", "3", "--cells", "2",
                 "--mission", "patrol-forever", "-O", str(out)]) == 0
    assert load_spec_file(out).name == "building_2_3_2_patrol_forever"
    assert main(["check", "-q", str(out)]) == 0
    capsys.readouterr()
    assert main(["generate", "building", "--floors", "1", "--rooms", "2", "--cells", "2",
                 "--mission", "patrol-forever"]) == 2
    err = capsys.readouterr().err
    assert "--floors 2 or more" in err and "Traceback" not in err


# --------------------------------------------------------------------------- runs


def rooms_of(spec, play) -> list[str]:
    return [spec.world.room_of(y.cell) for _, y in play]


def room_laps(rooms: list[str], goals: list[str]) -> list[int]:
    """Positions (from 1 on) where a round of ``goals``, visited in order, completes."""
    out, nxt = [], 0
    for k, room in enumerate(rooms):
        if k and room == goals[nxt]:
            nxt = (nxt + 1) % len(goals)
            if nxt == 0:
                out.append(k)
    return out


def floor_visits(rooms: list[str]) -> list[list[str]]:
    """The rooms of each maximal stay on one floor, in order."""
    visits: list[list[str]] = []
    for room in rooms:
        if visits and visits[-1][0].split(".")[0] == room.split(".")[0]:
            visits[-1].append(room)
        else:
            visits.append([room])
    return visits


def accepting_count(line: str) -> int:
    found = re.search(r"top task accepting (\d+) times", line)
    assert found, line
    return int(found.group(1))


@pytest.mark.parametrize("size", [(2, 2, 2), pytest.param((3, 4, 2), marks=pytest.mark.slow)])
@pytest.mark.parametrize("env,seed", [("random", 0), ("random", 3), ("admissible", 1)])
def test_runs_patrol_again_and_again(size, env, seed):
    p = BuildingParams(*size, mission="patrol-forever")
    spec = building_spec(p)
    short = run_mission(spec, env=env, seed=seed, steps=300)
    long = run_mission(spec, env=env, seed=seed, steps=900)
    for r in (short, long):
        assert r.verdict.name == "RUNNING", r.verdict_line
        assert r.monitors.ok, r.monitors.line()
    assert 0 < accepting_count(short.verdict_line) < accepting_count(long.verdict_line)
    rooms = rooms_of(spec, long.controller.play)
    patrol = f"r{p.rooms // 2 + 1}"
    goals = [f"f{f}.{patrol}" for f in range(1, p.floors + 1)] + ["f1.r1"]
    laps_short = room_laps(rooms_of(spec, short.controller.play), goals)
    assert len(laps_short) >= 1
    assert len(room_laps(rooms, goals)) > len(laps_short)
    # every finished stay on a floor met that floor's task (the last stay may be unfinished)
    for stay in floor_visits(rooms)[:-1]:
        floor = stay[0].split(".")[0]
        assert f"{floor}.{patrol}" in stay, stay
        if floor == "f1":
            assert "f1.r1" in stay[stay.index(f"f1.{patrol}"):], stay
