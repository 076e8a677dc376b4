"""Pictures of a controller run: the floor maps, the robot's path and the layers' plays.

:func:`render_svg` draws one run trace (the JSON-ready dict written by ``hrspec run``) over
its world; :func:`render_html` wraps that SVG in a self-contained page together with a
summary table and the trace itself as pretty JSON.  Neither needs JavaScript or any external
resource, and both are deterministic: the same input gives byte-identical output (no
timestamps, sorted JSON keys, every coordinate printed with at most two decimals).

The trace schema (``steps[k]`` is the state at time ``k``)::

    {"spec": "robot_building", "env": "random", "seed": 0, "verdict": "DONE",
     "doors": ["d1", "d2", "d3"],
     "steps": [{"k": 0, "open": ["d1", "d3"], "cell": {"floor": "f1", "row": 4, "col": 4},
                "held": [],
                "layers": [{"layer": 2, "context": None, "state": "f1", "target": None,
                            "resolved": True, "history": 1}, ...]},
               ...]}

The last step may have no ``"layers"`` (or an empty list).

Steps are counted as everywhere in hrspec: a run of ``n`` steps has played ``n`` rounds
(environment move, then system move), so its trace lists ``n + 1`` positions, ``k = 0..n``.
The summary's ``steps`` is that ``n``, the number ``hrspec run`` prints.

What the SVG shows, top to bottom:

* the title (spec, env, seed) and the verdict;
* every floor map side by side (one ``<g class="floor">`` per floor, one ``<rect>`` per map
  cell): walls dark grey, room cells tinted per room, door cells green (open) or red (closed)
  as at the *last* step, stairs and items marked with a glyph;
* the robot's path: one dot per step at the cell centre and one segment per move, coloured by
  time from blue to red; a stair hop between floors is a dashed connector; start and end
  markers;
* a legend (rooms, cell kinds, the time gradient);
* per door, an open/closed strip over time;
* the per-layer projected plays: one row per layer (highest first), x axis = time ``k``,
  a band per run of constant ``state`` (labelled where wide enough; hover titles carry the
  context and targets) and a tick wherever the layer re-solved (``resolved``).
"""

from __future__ import annotations

import html
import json
import re
import xml.etree.ElementTree as ET
import zlib
from collections.abc import Mapping, Sequence
from typing import Any

from hrspec.world.model import Cell, World

__all__ = ["render_svg", "render_html"]

# -- geometry and colours ------------------------------------------------------------------
CELL = 22            # map cell size
PAD = 16             # outer margin
FLOOR_GAP = 40       # horizontal gap between floor maps
TITLE_H = 50         # title block height
FLOOR_LABEL_H = 18   # floor name above each map
LABEL_W = 80         # left column of the time rows
MIN_TIME_W = 480     # minimal width of the time axis
DOOR_ROW_H = 10
DOOR_ROW_GAP = 3
LAYER_ROW_H = 24
LAYER_ROW_GAP = 8
CHAR_W = 6.2         # estimated width of one 10px sans-serif character

WALL = "#4a4a4a"
OUTSIDE = "#8a8a8a"
OTHER = "#d9d9d9"
OPEN = "#2ca02c"
CLOSED = "#d62728"
UNKNOWN = "#b0b0b0"
ITEM = "#e6b800"
BLUE = (31, 78, 216)
RED = (220, 38, 38)
ROOM_TINTS = ("#f6c9a0", "#bfe3b4", "#b9d3f0", "#f3b8c9", "#d9c8f0", "#f5e3a1", "#a9e0dc",
              "#e0c4a8", "#c8d6a0", "#f0c0f0", "#c0e8f8", "#e8d0b8")
FLOOR_TINTS = ("#c9d3e6", "#e3d5bd", "#cfe3cf", "#e6cfe0", "#d8d8c0", "#c8e0e0")
EXTRA_TINTS = ("#dcdcdc", "#c8d8e8", "#e8d8c8", "#d8e8c8", "#e0cce0", "#cce0dc")

_CELL_STATE = re.compile(r"^([^:]+):(\d+),(\d+)")
_STUCK = re.compile(r"^STUCK \(layer (\d+)")


def _n(v: float) -> str:
    """A coordinate with at most two decimals and no trailing zeros (``12``, ``3.5``)."""
    s = f"{v:.2f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _el(parent: ET.Element, tag: str, text: str | None = None, *, title: str | None = None,
        **kw: Any) -> ET.Element:
    """Append ``<tag>`` to ``parent``: attributes from ``kw`` in order (``class_`` is
    ``class``, ``_`` becomes ``-``, None is left out, floats get :func:`_n`), a hover
    ``<title>`` first when given, then ``text``."""
    attrs = {}
    for k, v in kw.items():
        if v is None:
            continue
        attrs[k.rstrip("_").replace("_", "-")] = _n(v) if isinstance(v, float) else str(v)
    e = ET.SubElement(parent, tag, attrs)
    if title is not None:
        ET.SubElement(e, "title").text = title
    if text is not None:
        if title is None:
            e.text = text
        else:
            e[-1].tail = text
    return e


def _time_colour(k: int, n: int) -> str:
    t = k / (n - 1) if n > 1 else 0.0
    rgb = (round(b + (r - b) * t) for b, r in zip(BLUE, RED))
    return "#" + "".join(f"{c:02x}" for c in rgb)


# -- reading the trace ---------------------------------------------------------------------
def _cell(obj: Any) -> Cell | None:
    """A step's cell: a dict ``{"floor", "row", "col"}``, a :class:`Cell` or ``"f1:4,4"``."""
    if obj is None:
        return None
    if isinstance(obj, Cell):
        return obj
    if isinstance(obj, Mapping):
        return Cell(str(obj["floor"]), int(obj["row"]), int(obj["col"]))
    if isinstance(obj, str):
        m = _CELL_STATE.match(obj)
        if m:
            return Cell(m.group(1), int(m.group(2)), int(m.group(3)))
    raise ValueError(f"cannot read a cell from {obj!r}")


def _steps(trace: Mapping) -> list[Mapping]:
    """The steps; time ``k`` is the index in this list (a step's own ``"k"`` is not read)."""
    return list(trace.get("steps") or [])


def _door_names(world: World, trace: Mapping) -> list[str]:
    names = list(trace.get("doors") or [])
    for d in sorted(world.doors):
        if d not in names:
            names.append(d)
    return names


def _open_at(step: Mapping) -> frozenset[str] | None:
    if "open" not in step or step["open"] is None:
        return None
    return frozenset(str(d) for d in step["open"])


def _layer_numbers(steps: Sequence[Mapping]) -> list[int]:
    found = {int(e["layer"]) for s in steps for e in (s.get("layers") or [])}
    return sorted(found, reverse=True)


def _layer_entry(step: Mapping, layer: int) -> Mapping | None:
    for e in step.get("layers") or []:
        if int(e["layer"]) == layer:
            return e
    return None


# -- layout --------------------------------------------------------------------------------
class _Layout:
    def __init__(self, world: World, trace: Mapping) -> None:
        self.world = world
        self.trace = trace
        self.steps = _steps(trace)
        self.n = len(self.steps)
        self.floor_x: dict[str, float] = {}
        self.floor_dims: dict[str, tuple[int, int]] = {}
        x = float(PAD)
        for f in world.floors:
            ncols = max((len(r) for r in f.rows), default=0)
            self.floor_dims[f.name] = (len(f.rows), ncols)
            self.floor_x[f.name] = x
            x += ncols * CELL + FLOOR_GAP
        self.maps_w = x - FLOOR_GAP - PAD if world.floors else 0.0
        self.maps_y = float(TITLE_H + FLOOR_LABEL_H)
        self.maps_h = max((r for r, _ in self.floor_dims.values()), default=0) * CELL
        self.time_w = max(MIN_TIME_W, self.maps_w - LABEL_W)
        self.width = PAD * 2 + max(self.maps_w, LABEL_W + self.time_w)
        self.time_x = PAD + LABEL_W
        self.dx = self.time_w / max(self.n, 1)
        rooms = sorted(world.rooms)
        self.room_tint = {r: ROOM_TINTS[i % len(ROOM_TINTS)] for i, r in enumerate(rooms)}
        self.floor_tint = {f.name: FLOOR_TINTS[i % len(FLOOR_TINTS)]
                           for i, f in enumerate(world.floors)}
        self.door_at = {d.cell: d.name for d in world.doors.values()}
        self.stair_at = {c: s.name for s in world.stairs.values() for c in s.cells}
        self.items_at: dict[Cell, list[str]] = {}
        for it in world.items.values():
            self.items_at.setdefault(it.cell, []).append(it.name)

    def centre(self, c: Cell) -> tuple[float, float]:
        if c.floor not in self.floor_x:
            raise ValueError(f"trace cell {c} is on no floor of world {self.world.name!r}")
        return (self.floor_x[c.floor] + (c.col + 0.5) * CELL, self.maps_y + (c.row + 0.5) * CELL)

    def tx(self, k: float) -> float:
        return self.time_x + k * self.dx


# -- drawing -------------------------------------------------------------------------------
def _draw_title(svg: ET.Element, lay: _Layout) -> None:
    t = lay.trace
    verdict = str(t.get("verdict", "?"))
    colour = OPEN if verdict.startswith("DONE") else CLOSED if verdict.startswith("STUCK") \
        else "#c77800"
    head = f"{t.get('spec', lay.world.name)} \u2014 env {t.get('env', '?')}, seed {t.get('seed', '?')}"
    _el(svg, "text", head, x=PAD, y=22, class_="title")
    _el(svg, "text", f"verdict: {verdict}", x=PAD, y=40, class_="verdict", fill=colour)


def _stair_points(x: float, y: float, size: float) -> str:
    """A little staircase in the square of side ``size`` whose top-left corner is (x, y)."""
    s = size / 5
    pts = [(x + s, y + 4 * s), (x + s, y + 3 * s), (x + 2 * s, y + 3 * s), (x + 2 * s, y + 2 * s),
           (x + 3 * s, y + 2 * s), (x + 3 * s, y + s), (x + 4 * s, y + s), (x + 4 * s, y + 4 * s)]
    return " ".join(f"{_n(a)},{_n(b)}" for a, b in pts)


def _draw_floors(svg: ET.Element, lay: _Layout) -> None:
    last_open = _open_at(lay.steps[-1]) if lay.steps else None
    held_end = set(lay.steps[-1].get("held") or []) if lay.steps else set()
    for f in lay.world.floors:
        nrows, ncols = lay.floor_dims[f.name]
        x0 = lay.floor_x[f.name]
        _el(svg, "text", f.name, x=x0, y=lay.maps_y - 5, class_="floor-label")
        group = _el(svg, "g", class_="floor", id=f"floor-{f.name}", data_floor=f.name,
                    shape_rendering="crispEdges")
        glyphs = ET.Element("g")  # drawn above every cell of the floor
        for r in range(nrows):
            row = f.rows[r].ljust(ncols)
            for c in range(ncols):
                cell = Cell(f.name, r, c)
                x, y = x0 + c * CELL, lay.maps_y + r * CELL
                _draw_cell(group, glyphs, lay, cell, row[c], x, y, last_open)
                if cell in lay.stair_at:
                    stair = lay.stair_at[cell]
                    g = _el(glyphs, "g", title=f"stair {stair}", class_="stair", data_stair=stair)
                    _el(g, "polygon", points=_stair_points(x, y, CELL), class_="stair-glyph",
                        fill="#333333")
                for it in sorted(lay.items_at.get(cell, [])):
                    _draw_item(glyphs, x, y, it, it in held_end)
        svg.extend(list(glyphs))


def _draw_cell(group: ET.Element, glyphs: ET.Element, lay: _Layout, cell: Cell, ch: str,
               x: float, y: float, last_open: frozenset[str] | None) -> None:
    """One map cell: a door (coloured by its state at the last step), a room cell (tinted by
    its room), a wall, the outside or anything else."""
    kw: dict[str, Any] = {"x": x, "y": y, "width": CELL, "height": CELL,
                          "data_row": cell.row, "data_col": cell.col}
    tip = None
    if cell in lay.door_at:
        name = lay.door_at[cell]
        if last_open is None:
            state, fill = "unknown", UNKNOWN
        elif name in last_open:
            state, fill = "open", OPEN
        else:
            state, fill = "closed", CLOSED
        kw.update(class_=f"cell door {state}", fill=fill, data_door=name)
        tip = f"door {name}: {state} at the last step"
        _el(glyphs, "text", name, x=x + CELL / 2, y=y + CELL / 2 + 3.5, class_="door-label")
    elif cell in lay.world.cell_room:
        room = lay.world.cell_room[cell]
        kw.update(class_="cell room", fill=lay.room_tint[room], data_room=room)
        tip = f"{room} {cell}"
    elif ch == "#":
        kw.update(class_="cell wall", fill=WALL)
    elif ch == " ":
        kw.update(class_="cell wall outside", fill=OUTSIDE)
    else:
        kw.update(class_="cell other", fill=OTHER)
    _el(group, "rect", title=tip, **kw)


def _draw_item(parent: ET.Element, x: float, y: float, item: str, held: bool) -> None:
    cx, cy, h = x + CELL / 2, y + CELL / 2, CELL * 0.3
    pts = f"{_n(cx)},{_n(cy - h)} {_n(cx + h)},{_n(cy)} {_n(cx)},{_n(cy + h)} {_n(cx - h)},{_n(cy)}"
    _el(parent, "polygon", title="item " + item + (" (held at the end)" if held else ""),
        points=pts, class_="item" + (" held" if held else ""), data_item=item,
        fill="none" if held else ITEM, stroke="#7a6000", stroke_width=1.2)


def _draw_path(svg: ET.Element, lay: _Layout) -> None:
    cells = [_cell(s.get("cell")) for s in lay.steps]
    pts = [(k, c, lay.centre(c)) for k, c in enumerate(cells) if c is not None]
    group = _el(svg, "g", id="path", class_="path")
    for (k, a, pa), (_, b, pb) in zip(pts, pts[1:]):
        if a == b:
            continue
        colour = _time_colour(k, lay.n)
        if a.floor == b.floor:
            _el(group, "line", x1=pa[0], y1=pa[1], x2=pb[0], y2=pb[1], stroke=colour,
                stroke_width=3, stroke_linecap="round", class_="segment", data_k=k)
        else:
            _el(group, "line", title=f"k={k}: {a} to {b}", x1=pa[0], y1=pa[1], x2=pb[0],
                y2=pb[1], stroke=colour, stroke_width=2, stroke_dasharray="5 4",
                stroke_opacity=0.8, class_="segment hop", data_k=k)
    for k, c, (x, y) in pts:
        _el(group, "circle", title=f"k={k}: {c}", cx=x, cy=y, r=2.5,
            fill=_time_colour(k, lay.n), class_="path-point", data_k=k)
    if pts:
        (_, _, (sx, sy)), (_, _, (ex, ey)) = pts[0], pts[-1]
        _el(svg, "circle", title="start", cx=sx, cy=sy, r=7, fill="none",
            stroke=_time_colour(0, lay.n), stroke_width=2.5, class_="start")
        h = 6.5
        _el(svg, "rect", title="end", x=ex - h, y=ey - h, width=2 * h, height=2 * h,
            fill="none", stroke=_time_colour(lay.n - 1, lay.n), stroke_width=2.5, class_="end")


def _legend_entries(lay: _Layout) -> list[tuple[list[ET.Element], float, str]]:
    """``(swatch elements at (0, 0), swatch width, label)`` of every legend entry."""
    def one(tag: str, **kw: Any) -> list[ET.Element]:
        return [_el(ET.Element("g"), tag, **kw)]

    entries = [(one("rect", width=12, height=12, fill=lay.room_tint[room]), 12.0, room)
               for room in sorted(lay.world.rooms)]
    entries.append((one("rect", width=12, height=12, fill=WALL), 12.0, "wall"))
    entries.append((one("rect", width=12, height=12, fill=OPEN), 12.0, "door open (last step)"))
    entries.append((one("rect", width=12, height=12, fill=CLOSED), 12.0,
                    "door closed (last step)"))
    if lay.world.stairs:
        entries.append((one("polygon", points=_stair_points(0, 0, 12), fill="#333333"), 12.0,
                        "stair"))
    if lay.world.items:
        entries.append((one("polygon", points="6,1 11,6 6,11 1,6", fill=ITEM, stroke="#7a6000"),
                        12.0, "item (hollow: held at the end)"))
    entries.append((one("circle", cx=6, cy=6, r=5, fill="none", stroke=_time_colour(0, 2),
                        stroke_width=2), 12.0, "start"))
    entries.append((one("rect", x=1, y=1, width=10, height=10, fill="none",
                        stroke=_time_colour(1, 2), stroke_width=2), 12.0, "end"))
    grad = [e for i in range(10)
            for e in one("rect", x=i * 4, y=3, width=4, height=6, fill=_time_colour(i, 10))]
    entries.append((grad, 40.0, f"path, time 0 \u2192 {max(lay.n - 1, 0)} (dashed: stair hop)"))
    return entries


def _draw_legend(svg: ET.Element, lay: _Layout, y: float) -> float:
    """The legend as a flowing row of entries starting at ``y``; returns its bottom."""
    group = _el(svg, "g", class_="legend")
    x, line_h = float(PAD), 18.0
    right = lay.width - PAD
    for swatch, sw, label in _legend_entries(lay):
        w = sw + 6 + CHAR_W * len(label) + 16
        if x + w > right and x > PAD:
            x, y = float(PAD), y + line_h
        entry = _el(group, "g", transform=f"translate({_n(x)},{_n(y)})")
        entry.extend(swatch)
        _el(entry, "text", label, x=sw + 6, y=10, class_="small")
        x += w
    return y + line_h


def _axis_step(dx: float) -> int:
    for base in (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000):
        if base * dx >= 34:
            return base
    return 100000


def _state_tint(lay: _Layout, state: Any) -> str:
    s = "" if state is None else str(state)
    if s in lay.room_tint:
        return lay.room_tint[s]
    if s in lay.floor_tint:
        return lay.floor_tint[s]
    m = _CELL_STATE.match(s)
    if m:
        room = lay.world.cell_room.get(Cell(m.group(1), int(m.group(2)), int(m.group(3))))
        if room in lay.room_tint:
            return lay.room_tint[room]
    return EXTRA_TINTS[zlib.crc32(s.encode("utf-8")) % len(EXTRA_TINTS)]


def _runs(values: Sequence[Any]) -> list[tuple[int, int]]:
    """``(first, last)`` index of every run of equal consecutive values; None values belong to
    no run."""
    runs: list[tuple[int, int]] = []
    for k, v in enumerate(values):
        if v is None:
            continue
        if runs and runs[-1][1] == k - 1 and values[k - 1] == v:
            runs[-1] = (runs[-1][0], k)
        else:
            runs.append((k, k))
    return runs


def _draw_doors(svg: ET.Element, lay: _Layout, y: float) -> float:
    """Per door, its open/closed strip over time; returns the bottom."""
    _el(svg, "text", "doors over time", x=PAD, y=y + 10, class_="section")
    y += 16
    strips = _el(svg, "g", class_="door-strips", shape_rendering="crispEdges")
    for name in _door_names(lay.world, lay.trace):
        strip = _el(strips, "g", class_="door-strip", data_door=name)
        _el(strip, "text", name, x=PAD, y=y + DOOR_ROW_H - 1, class_="small")
        states = []
        for s in lay.steps:
            op = _open_at(s)
            states.append("unknown" if op is None else "open" if name in op else "closed")
        for a, b in _runs(states):
            st = states[a]
            fill = {"open": OPEN, "closed": CLOSED}.get(st, UNKNOWN)
            _el(strip, "rect", title=f"{name} {st}, k={a}..{b}", x=lay.tx(a), y=y,
                width=lay.tx(b + 1) - lay.tx(a), height=DOOR_ROW_H, fill=fill,
                class_=f"door-run {st}", data_from=a, data_to=b)
        y += DOOR_ROW_H + DOOR_ROW_GAP
    return y


def _draw_layer(rows: ET.Element, lay: _Layout, layer: int, y: float, stuck: int | None) -> None:
    """One row of the timeline: the bands of the layer's states, the stuck box, the re-solve
    ticks."""
    row = _el(rows, "g", class_="layer-row", data_layer=layer)
    _el(row, "text", f"layer {layer}", x=PAD, y=y + LAYER_ROW_H / 2 + 4, class_="label")
    _el(row, "rect", x=lay.time_x, y=y, width=lay.time_w, height=LAYER_ROW_H, fill="#f4f4f4",
        class_="row-bg")
    entries = [_layer_entry(s, layer) for s in lay.steps]
    states = [None if e is None else (e.get("state"),) for e in entries]
    for a, b in _runs(states):
        state = (entries[a] or {}).get("state")
        label = "\u2014" if state is None else str(state)
        span = [e for e in entries[a:b + 1] if e is not None]
        contexts = _uniq(str(e.get("context")) for e in span)
        targets = _uniq(str(e.get("target")) for e in span)
        tip = (f"layer {layer}, k={a}..{b}: state {label}; context {', '.join(contexts)}; "
               f"target {', '.join(targets)}")
        x0, x1 = lay.tx(a), lay.tx(b + 1)
        wide = x1 - x0 >= 4  # no seams on slivers
        _el(row, "rect", title=tip, x=x0, y=y, width=x1 - x0, height=LAYER_ROW_H,
            fill=_state_tint(lay, state), stroke="#ffffff" if wide else None,
            stroke_width=1 if wide else None, class_="band", data_state=label, data_from=a,
            data_to=b)
        if x1 - x0 >= CHAR_W * len(label) + 6:
            _el(row, "text", label, x=(x0 + x1) / 2, y=y + LAYER_ROW_H / 2 + 3.5,
                class_="band-label")
    if stuck == layer and lay.n:
        k = max((k for k, e in enumerate(entries) if e is not None), default=lay.n - 1)
        _el(row, "rect", title=str(lay.trace.get("verdict")), x=lay.tx(k) + 1, y=y + 1,
            width=max(lay.dx - 2, 2.0), height=LAYER_ROW_H - 2, fill="none", stroke=CLOSED,
            stroke_width=2, class_="stuck", data_k=k)
    tick_w = min(1.5, max(lay.dx * 0.5, 0.3))
    for k, e in enumerate(entries):
        if e is not None and e.get("resolved"):
            _el(row, "line", x1=lay.tx(k), y1=y - 3, x2=lay.tx(k), y2=y + 7, stroke="#111111",
                stroke_width=tick_w, class_="resolve", data_k=k)


def _draw_axis(svg: ET.Element, lay: _Layout, y: float, stuck: bool) -> None:
    axis = _el(svg, "g", class_="axis")
    _el(axis, "line", x1=lay.time_x, y1=y, x2=lay.time_x + lay.time_w, y2=y, stroke="#333333",
        stroke_width=1)
    for k in range(0, max(lay.n, 1), _axis_step(lay.dx)):
        _el(axis, "line", x1=lay.tx(k), y1=y, x2=lay.tx(k), y2=y + 4, stroke="#333333")
        _el(axis, "text", str(k), x=lay.tx(k), y=y + 15, class_="tick")
    _el(axis, "text", "k", x=lay.time_x + lay.time_w + 6, y=y + 4, class_="small")
    _el(axis, "text", "tick above a band: the layer re-solved at that step"
        + ("; red box: where the run got stuck" if stuck else ""),
        x=lay.time_x, y=y + 30, class_="small")


def _draw_laps(svg: ET.Element, lay: _Layout, y: float) -> float:
    """An ``(ltl)`` top task's laps (``trace["laps"]``): a mark at every step where its
    automaton accepted, numbered (every few when dense), the lasso's loop shaded; returns
    the bottom."""
    laps = lay.trace.get("laps")
    if not isinstance(laps, Mapping):
        return y
    steps = [int(k) for k in laps.get("accepting_steps", ())]
    row = _el(svg, "g", class_="laps")
    _el(row, "text", "laps", x=PAD, y=y + LAYER_ROW_H / 2 + 4, class_="label")
    _el(row, "rect", x=lay.time_x, y=y, width=lay.time_w, height=LAYER_ROW_H, fill="#f4f4f4")
    lasso = laps.get("lasso")
    if isinstance(lasso, Mapping) and lasso.get("confirmed"):
        start, period = int(lasso["start"]), int(lasso["period"])
        _el(row, "rect", title=f"lasso: steps {start}..{start + period - 1} repeat forever",
            x=lay.tx(start), y=y, width=period * lay.dx, height=LAYER_ROW_H,
            fill="#dfe9f5", class_="lasso")
    labelled = -1e9  # numbers at least 18 px apart
    for number, k in enumerate(steps, 1):
        _el(row, "line", title=f"lap {number}: top task accepting at step {k}", x1=lay.tx(k),
            y1=y, x2=lay.tx(k), y2=y + LAYER_ROW_H, stroke=OPEN, stroke_width=1.5,
            class_="lap", data_k=k)
        if lay.tx(k) - labelled >= 18:
            _el(row, "text", str(number), x=lay.tx(k) + 2, y=y + 10, class_="small")
            labelled = lay.tx(k)
    return y + LAYER_ROW_H + LAYER_ROW_GAP


def _draw_time(svg: ET.Element, lay: _Layout, y: float) -> float:
    """The door strips, the per-layer projected plays and the time axis; returns the bottom."""
    y = _draw_doors(svg, lay, y) + 10
    _el(svg, "text", "layers (projected plays)", x=PAD, y=y + 10, class_="section")
    y += 20
    m = _STUCK.match(str(lay.trace.get("verdict", "")))
    stuck = int(m.group(1)) if m else None
    rows = _el(svg, "g", class_="timeline")
    for layer in _layer_numbers(lay.steps):
        _draw_layer(rows, lay, layer, y, stuck)
        y += LAYER_ROW_H + LAYER_ROW_GAP
    y = _draw_laps(svg, lay, y)
    _draw_axis(svg, lay, y, stuck is not None)
    return y + 40


def _uniq(xs: Any) -> list[str]:
    seen: list[str] = []
    for x in xs:
        if x not in seen:
            seen.append(x)
    return seen


_SVG_STYLE = (
    "text{font-family:sans-serif;font-size:10px;fill:#222222}"
    ".title{font-size:15px;font-weight:bold}"
    ".verdict{font-size:12px;font-weight:bold}"
    ".floor-label,.section{font-size:11px;font-weight:bold}"
    ".label{font-size:11px}"
    ".door-label{font-size:8px;fill:#ffffff;text-anchor:middle;font-weight:bold}"
    ".band-label{text-anchor:middle}"
    ".tick{text-anchor:middle;font-size:9px}"
    ".small{font-size:10px}"
)


def render_svg(world: World, trace: Mapping[str, Any]) -> str:
    """The picture of one run ``trace`` over ``world`` as a standalone SVG document (no XML
    declaration, so it can also be inlined in HTML).

    Raises :class:`ValueError` when a step's cell lies on no floor of ``world``.
    """
    lay = _Layout(world, trace)
    svg = ET.Element("svg", {"xmlns": "http://www.w3.org/2000/svg"})
    ET.SubElement(svg, "title").text = str(trace.get("spec", world.name)) + " run"
    ET.SubElement(svg, "style").text = _SVG_STYLE
    background = _el(svg, "rect", x=0, y=0, fill="#ffffff")
    _draw_title(svg, lay)
    _draw_floors(svg, lay)
    _draw_path(svg, lay)
    y = _draw_legend(svg, lay, lay.maps_y + lay.maps_h + 14)
    y = _draw_time(svg, lay, y + 8)
    w, h = _n(lay.width), _n(y + PAD)
    svg.attrib.update({"width": w, "height": h, "viewBox": f"0 0 {w} {h}"})
    background.attrib.update({"width": w, "height": h})
    ET.indent(svg, space="")
    return ET.tostring(svg, encoding="unicode") + "\n"


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def _summary_rows(world: World, trace: Mapping[str, Any]) -> list[tuple[str, str]]:
    steps = _steps(trace)
    cells = [c for c in (_cell(s.get("cell")) for s in steps) if c is not None]
    moves = sum(1 for a, b in zip(cells, cells[1:]) if a != b)
    hops = sum(1 for a, b in zip(cells, cells[1:]) if a.floor != b.floor)
    rows = [("spec", str(trace.get("spec", world.name))), ("env", str(trace.get("env", "?"))),
            ("seed", str(trace.get("seed", "?"))), ("verdict", str(trace.get("verdict", "?"))),
            ("steps", str(max(len(steps) - 1, 0)))]
    for key in ("monitors", "solves", "shared"):  # optional keys written by ``hrspec run``
        if trace.get(key):
            rows.append((key, str(trace[key])))
    if cells:
        rows.append(("start cell", f"{cells[0]} ({world.cell_room.get(cells[0], '?')})"))
        rows.append(("end cell", f"{cells[-1]} ({world.cell_room.get(cells[-1], '?')})"))
    rows.append(("cell changes / stair hops", f"{moves} / {hops}"))
    if steps:
        op = _open_at(steps[-1])
        rows.append(("doors open at the end",
                     "?" if op is None else ", ".join(sorted(op)) or "none"))
        rows.append(("held at the end", ", ".join(sorted(steps[-1].get("held") or [])) or "nothing"))
    for layer in _layer_numbers(steps):
        entries = [e for e in (_layer_entry(s, layer) for s in steps) if e is not None]
        resolves = sum(1 for e in entries if e.get("resolved"))
        changes = sum(1 for a, b in zip(entries, entries[1:]) if a.get("state") != b.get("state"))
        rows.append((f"layer {layer}", f"{_plural(resolves, 're-solve')}, "
                                       f"{_plural(changes, 'state change')}"))
    return rows


_PAGE_STYLE = (
    "body{font-family:sans-serif;margin:1.5em;color:#222}"
    "table.summary{border-collapse:collapse;margin:1em 0}"
    "table.summary th,table.summary td{border:1px solid #ccc;padding:3px 8px;text-align:left}"
    "table.summary th{background:#f0f0f0}"
    ".picture{overflow-x:auto}"
    "pre{background:#f7f7f7;border:1px solid #ddd;padding:8px;overflow-x:auto;font-size:12px}"
)


def render_html(world: World, trace: Mapping[str, Any]) -> str:
    """A self-contained HTML page: a summary table, the SVG of :func:`render_svg` inline and
    the trace as pretty JSON (sorted keys, indent 2) in a ``<pre>``."""
    svg = render_svg(world, trace)
    data = json.dumps(trace, indent=2, sort_keys=True)
    spec = str(trace.get("spec", world.name))
    title = f"hrspec run: {spec}, env {trace.get('env', '?')}, seed {trace.get('seed', '?')}"
    rows = "\n".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(v)}</td></tr>"
                     for k, v in _summary_rows(world, trace))
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        f"<title>{html.escape(title)}</title>\n<style>{_PAGE_STYLE}</style>\n</head>\n<body>\n"
        f"<h1>{html.escape(title)}</h1>\n<table class=\"summary\">\n{rows}\n</table>\n"
        f"<div class=\"picture\">\n{svg}</div>\n<h2>Trace</h2>\n"
        f"<pre class=\"trace\">{html.escape(data, quote=False)}</pre>\n</body>\n</html>\n"
    )
