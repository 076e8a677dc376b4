"""hrspec.render.picture on a hand-written trace over the reference world."""

import html
import json
import xml.etree.ElementTree as ET

import pytest

from hrspec.render.picture import render_html, render_svg
from hrspec.world import load_reference_spec

SVG = "{http://www.w3.org/2000/svg}"

# f1 hall -> d2 -> kitchen -> d1 -> lab -> stair -> f2 office -> d3 -> storage (bottle).
PATH = ([("f1", 4, 4), ("f1", 4, 3), ("f1", 4, 2), ("f1", 4, 2), ("f1", 2, 2), ("f1", 2, 3), ("f1", 1, 3),
         ("f1", 1, 4), ("f1", 1, 6), ("f1", 1, 7), ("f1", 1, 8), ("f1", 1, 9), ("f1", 1, 10)]
        + [("f2", 1, 1), ("f2", 1, 2), ("f2", 1, 3), ("f2", 1, 4), ("f2", 1, 4), ("f2", 1, 6),
           ("f2", 1, 7), ("f2", 2, 7), ("f2", 2, 8), ("f2", 2, 8)])
ROOMS = {("f1", 4): "f1.hall", ("f1", 2): "f1.kitchen", ("f2", 2): "f2.storage"}


@pytest.fixture(scope="module")
def world():
    return load_reference_spec().world


def room_of(world, f, r, c):
    from hrspec.world import Cell
    return world.cell_room[Cell(f, r, c)]


def make_trace(world, verdict="DONE"):
    steps = []
    prev = [None, None, None]
    for k, (f, r, c) in enumerate(PATH):
        room = room_of(world, f, r, c)
        states = [f, room, f"{f}:{r},{c}" + ("+bottle" if k == len(PATH) - 1 else "")]
        targets = ["f2" if f == "f1" else None, "f2" if f == "f1" else "f2.storage", None]
        layers = [{"layer": 2 - i, "context": [None, f, room][i], "state": states[i],
                   "target": targets[i], "resolved": prev[i] != [f, room, room][i],
                   "history": k + 1} for i in range(3)]
        prev = [f, room, room]
        # d2 closes for a while, d3 opens late
        open_ = ["d1"] + (["d2"] if not 5 <= k <= 9 else []) + (["d3"] if k >= 16 else [])
        step = {"k": k, "open": open_, "cell": {"floor": f, "row": r, "col": c},
                "held": ["bottle"] if k == len(PATH) - 1 else [], "layers": layers}
        steps.append(step)
    steps[-1]["layers"] = []
    return {"spec": "robot_building", "env": "random", "seed": 0, "verdict": verdict,
            "doors": ["d1", "d2", "d3"], "steps": steps}


def parse(svg):
    return ET.fromstring(svg)


def by_class(root, tag, cls):
    return [e for e in root.iter(SVG + tag) if cls in e.get("class", "").split()]


def test_well_formed_and_one_group_per_floor(world):
    root = parse(render_svg(world, make_trace(world)))
    assert root.tag == SVG + "svg"
    groups = by_class(root, "g", "floor")
    assert [g.get("data-floor") for g in groups] == ["f1", "f2"]
    for g, floor in zip(groups, world.floors):
        cells = by_class(g, "rect", "cell")
        ncols = max(len(r) for r in floor.rows)
        assert len(cells) == len(floor.rows) * ncols
        walls = [e for e in cells if "wall" in e.get("class").split()]
        assert len(walls) == sum(r.count("#") for r in floor.rows)
        assert len([e for e in cells if "door" in e.get("class").split()]) == len(floor.doors)
        rooms = {e.get("data-room") for e in cells} - {None}
        assert rooms == set(floor.rooms)


def test_door_colours_follow_last_step(world):
    trace = make_trace(world)
    root = parse(render_svg(world, trace))
    doors = {e.get("data-door"): e for e in by_class(root, "rect", "door")}
    assert set(doors) == {"d1", "d2", "d3"}
    last_open = set(trace["steps"][-1]["open"])
    for name, e in doors.items():
        state = "open" if name in last_open else "closed"
        assert state in e.get("class").split()
        assert e.get("fill") == ("#2ca02c" if state == "open" else "#d62728")
    # flip the last step: colours follow
    trace["steps"][-1]["open"] = ["d2"]
    root = parse(render_svg(world, trace))
    states = {e.get("data-door"): e.get("class").split()[-1] for e in by_class(root, "rect", "door")}
    assert states == {"d1": "closed", "d2": "open", "d3": "closed"}


def test_door_strips_cover_time(world):
    trace = make_trace(world)
    root = parse(render_svg(world, trace))
    strips = by_class(root, "g", "door-strip")
    assert [s.get("data-door") for s in strips] == ["d1", "d2", "d3"]
    d2 = strips[1]
    runs = [(int(r.get("data-from")), int(r.get("data-to")), r.get("class").split()[-1])
            for r in by_class(d2, "rect", "door-run")]
    assert runs == [(0, 4, "open"), (5, 9, "closed"), (10, len(PATH) - 1, "open")]


def test_path_points_and_hops(world):
    trace = make_trace(world)
    root = parse(render_svg(world, trace))
    pts = by_class(root, "circle", "path-point")
    assert len(pts) == len(trace["steps"])
    assert [int(p.get("data-k")) for p in pts] == list(range(len(PATH)))
    assert pts[0].get("fill") == "#1f4ed8" and pts[-1].get("fill") == "#dc2626"
    hops = by_class(root, "line", "hop")
    assert len(hops) == 1 and hops[0].get("stroke-dasharray")
    segs = by_class(root, "line", "segment")
    moves = sum(1 for a, b in zip(PATH, PATH[1:]) if a != b)
    assert len(segs) == moves
    assert len(by_class(root, "circle", "start")) == 1
    assert len(by_class(root, "rect", "end")) == 1


def test_timeline_rows_bands_and_ticks(world):
    trace = make_trace(world)
    root = parse(render_svg(world, trace))
    rows = by_class(root, "g", "layer-row")
    assert [r.get("data-layer") for r in rows] == ["2", "1", "0"]
    bands2 = [b.get("data-state") for b in by_class(rows[0], "rect", "band")]
    assert bands2 == ["f1", "f2"]
    bands1 = [b.get("data-state") for b in by_class(rows[1], "rect", "band")]
    assert bands1 == ["f1.hall", "f1.kitchen", "f1.lab", "f2.office", "f2.storage"]
    # bands of layer 0: one per distinct consecutive cell (the last step has no layers)
    cells = [p for i, p in enumerate(PATH[:-1]) if i == 0 or PATH[i - 1] != p]
    assert len(by_class(rows[2], "rect", "band")) == len(cells)
    resolved = [s["layers"][1]["resolved"] for s in trace["steps"][:-1]]
    ticks = [int(t.get("data-k")) for t in by_class(rows[1], "line", "resolve")]
    assert ticks == [k for k, r in enumerate(resolved) if r]
    labels = [t.text for t in rows[0].iter(SVG + "text")]
    assert "f1" in labels and "f2" in labels


def test_title_has_spec_env_seed_verdict(world):
    trace = make_trace(world, verdict="STUCK (layer 1, context f2: unrealizable)")
    root = parse(render_svg(world, trace))
    text = " ".join(t.text or "" for t in root.iter(SVG + "text"))
    for part in ("robot_building", "random", "seed 0", "STUCK (layer 1, context f2: unrealizable)"):
        assert part in text
    stuck = [(r.get("data-layer"), b.get("data-k")) for r in by_class(root, "g", "layer-row")
             for b in by_class(r, "rect", "stuck")]
    assert stuck == [("1", str(len(PATH) - 2))]  # the last step has no layers
    assert not by_class(parse(render_svg(world, make_trace(world))), "rect", "stuck")


def test_deterministic(world):
    a = render_svg(world, make_trace(world))
    b = render_svg(world, make_trace(world))
    assert a == b
    assert render_html(world, make_trace(world)) == render_html(world, make_trace(world))


def test_html_contains_svg_and_json(world):
    trace = make_trace(world)
    page = render_html(world, trace)
    assert page.startswith("<!DOCTYPE html>")
    assert render_svg(world, trace) in page
    assert "<script" not in page and "http://" not in page.replace(
        'xmlns="http://www.w3.org/2000/svg"', "")
    pre = page.split('<pre class="trace">', 1)[1].split("</pre>", 1)[0]
    assert json.loads(html.unescape(pre)) == trace
    assert html.unescape(pre) == json.dumps(trace, indent=2, sort_keys=True)
    assert "<table" in page and "DONE" in page
    trace["monitors"] = "ok"
    assert "<tr><th>monitors</th><td>ok</td></tr>" in render_html(world, trace)


def test_empty_and_short_traces(world):
    for steps in ([], make_trace(world)["steps"][:1]):
        trace = {"spec": "robot_building", "env": "random", "seed": 1, "verdict": "DONE",
                 "doors": ["d1", "d2", "d3"], "steps": steps}
        root = parse(render_svg(world, trace))
        assert len(by_class(root, "circle", "path-point")) == len(steps)
        render_html(world, trace)


def test_cell_off_the_world_is_an_error(world):
    trace = make_trace(world)
    trace["steps"][0]["cell"] = {"floor": "f9", "row": 0, "col": 0}
    with pytest.raises(ValueError, match="f9"):
        render_svg(world, trace)


def _summary(page):
    import re

    return dict(re.findall(r"<tr><th>([^<]*)</th><td>([^<]*)</td></tr>", page))


def test_summary_counts_steps_as_moves_played(world):
    trace = make_trace(world)
    rows = _summary(render_html(world, trace))
    assert rows["steps"] == str(len(PATH) - 1)  # positions k = 0..n: n rounds played
    changes = sum(1 for a, b in zip(PATH, PATH[1:]) if a != b)
    assert rows["cell changes / stair hops"] == f"{changes} / 1"
    one = dict(trace, steps=trace["steps"][:1])
    assert _summary(render_html(world, one))["steps"] == "0"


def test_picture_and_run_line_give_the_same_number_of_steps(tmp_path, capsys):
    from hrspec.cli import main

    page = tmp_path / "play.html"
    assert main(["run", "--env", "spiteful", "--steps", "7", "--html", str(page)]) == 5  # ASSUMPTION BROKEN
    line = capsys.readouterr().out.splitlines()[0]
    assert line.startswith("robot_building: 7 steps, ")
    rows = _summary(page.read_text(encoding="utf-8"))
    assert rows["steps"] == "7"
    trace = json.loads(html.unescape(page.read_text(encoding="utf-8").split('<pre class="trace">')[1]
                                     .split("</pre>")[0]))
    assert len(trace["steps"]) == 8
