"""Random small worlds, adversarial scripted environments and an independent play checker,
shared by the controller, world and CLI tests; also a small hand-drawn world (:data:`TOWER`).

Three parts, none of which reads the controller's bookkeeping, :mod:`hrspec.hierarchy.plays` or
the monitors:

* :func:`random_world` — a plain generator (a ``random.Random`` in, a :class:`WorldPlan` out):
  1-2 floors, 2-4 rectangular rooms per floor drawn as an ASCII map, one door per wall between
  adjacent rooms (a spanning tree plus maybe one more), a stair between the floors, maybe one
  item; a task at every layer (reach, avoid ``G !at(r)``, ordered visits ``F (at(a) & F
  at(b))``, ``!at(b) W at(a)``, ``F (at(a) & X[!] at(b))``, ``G (at(r) -> open(d))``, item- and
  door-conditioned tasks) and assumptions per door (``G F open(d)``, ``G (!open(d) -> X
  open(d))`` or, rarely, none) plus maybe a joint ``G F (open(d1) & open(d2))``, sometimes the
  only assumption on those two doors (a room game then has none for them, unless it has both
  doors: what ``--replan`` is for). The plan
  knows the room of every cell, so the checker needs nothing from :mod:`hrspec.world` but the
  parsed task formulas. :func:`worlds` wraps it as a hypothesis strategy.
* :func:`run_adversary` — an environment that satisfies the plan's assumptions and closes a
  door exactly when the robot stands next to it: the run is repeated with one more scripted
  closing each time (the controller is deterministic, so the play up to the closing is the
  same), through the public ``run_mission(env="script", script=...)``; :func:`stingy_script`
  opens every door as rarely as its assumption allows, whatever the robot does.
* :func:`check_tasks` — recomputes every context's local plays from the raw layer-0 play and
  judges each task by the direct finite-trace semantics of ``tests/oracles/semantics.py``:
  finished local plays by their inside part (the exit letter left out), and at DONE every
  current local play as a whole; ``whole`` or ``prefix`` reading.

Letters (as ``docs/semantics.md`` and the local game labels have them): at layer 0 the open doors
of the room (:data:`FIRST_LETTER`: for a play's first letter too, or only those it shares with
the room being left), ``at`` of the
robot's room and floor, ``holding`` of what it holds; at layer 1 (one letter per room change and
at time 0) what the robot saw of the doors of the room it was in one step before (``open_d`` or
``closed_d``), what it held then, ``at`` of the new room and its floor; at layer 2 (one letter
per floor change and at time 0) what it held one step before and ``at`` of the floor.
"""

from __future__ import annotations

import random
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from hypothesis import strategies as st

from tests.oracles.semantics import ltlf_holds

__all__ = ["WorldPlan", "random_world", "worlds", "Geometry", "geometry_of_plan",
           "geometry_of_world", "local_plays", "check_tasks", "TaskViolation",
           "assumption_broken", "run_adversary", "stingy_script", "run_env", "plan_of_spec",
           "ENV_KINDS", "FIRST_LETTER", "replan_world", "replan_worlds", "TOWER"]

ENV_KINDS = ("random", "admissible", "adversary", "stingy")

Cell = tuple[str, int, int]  # (floor, row, col) in map coordinates


# --------------------------------------------------------------------------- world plans


@dataclass(frozen=True)
class WorldPlan:
    """A generated world: its ``.hrs`` text and the geometry the checker needs.

    ``rooms[cell]`` is the qualified room (``f1.ra``) of every room cell; ``doors[name]`` the
    pair of qualified rooms and the two side cells; ``recover`` the doors assumed
    ``G (!open(d) -> X open(d))``, ``free`` the doors without an assumption of their own (the
    others are assumed ``G F open(d)``); ``joint`` a pair of doors
    assumed ``G F (open(d1) & open(d2))`` or None.
    """

    text: str
    floors: tuple[str, ...]
    rooms: dict[Cell, str] = field(hash=False)
    doors: dict[str, tuple[tuple[str, str], tuple[Cell, Cell]]] = field(hash=False)
    start_room: str
    recover: frozenset[str]
    free: frozenset[str]
    joint: tuple[str, str] | None
    tasks: dict[str, str] = field(hash=False)

    @property
    def room_names(self) -> tuple[str, ...]:
        return tuple(sorted(set(self.rooms.values())))


def _layout(rng: random.Random, n: int) -> tuple[int, int]:
    """Rows × columns of room blocks for ``n`` rooms."""
    if n == 4 and rng.random() < 0.5:
        return 2, 2
    if n == 3 and rng.random() < 0.3:
        return 3, 1
    return 1, n


def _floor(rng: random.Random, fi: int, door_names: Iterable[str], square: bool = False):
    """One floor: map rows, legend entries, rooms by cell, doors, room names (``square``: 2×2
    rooms with all four doors)."""
    n = 4 if square else rng.randint(2, 4)
    nr, nc = (2, 2) if square else _layout(rng, n)
    w, h = rng.randint(2, 3), rng.randint(1, 2)
    floor = f"f{fi}"
    width, height = nc * (w + 1) + 1, nr * (h + 1) + 1
    grid = [["#"] * width for _ in range(height)]
    glyph = {}
    names = {}
    cells: dict[Cell, str] = {}
    for i in range(nr):
        for j in range(nc):
            b = i * nc + j
            g = "abcd"[b]
            glyph[(i, j)] = g
            names[(i, j)] = f"r{fi}{g}"
            for r in range(h):
                for c in range(w):
                    row, col = 1 + i * (h + 1) + r, 1 + j * (w + 1) + c
                    grid[row][col] = g
                    cells[(floor, row, col)] = f"{floor}.r{fi}{g}"
    # edges between adjacent blocks; a random spanning tree plus maybe one more
    edges = [((i, j), (i, j + 1)) for i in range(nr) for j in range(nc - 1)]
    edges += [((i, j), (i + 1, j)) for i in range(nr - 1) for j in range(nc)]
    rng.shuffle(edges)
    parent = {b: b for b in glyph}

    def find(b):
        while parent[b] != b:
            b = parent[b]
        return b

    chosen, spare = [], []
    for a, b in edges:
        if find(a) != find(b):
            parent[find(a)] = find(b)
            chosen.append((a, b))
        else:
            spare.append((a, b))
    if spare and (square or rng.random() < 0.5):
        chosen.append(spare[0])
    legend = [f"      {glyph[b]} = room {names[b]}" for b in sorted(glyph)]
    doors = {}
    names_iter = iter(door_names)
    for a, b in chosen:
        d = next(names_iter)
        digit = d[1:]
        (i, j), (i2, _) = a, b
        if i == i2:  # side by side: the wall column between them
            col = (j + 1) * (w + 1)
            row = 1 + i * (h + 1) + rng.randrange(h)
            sides = ((floor, row, col - 1), (floor, row, col + 1))
        else:  # one above the other: the wall row between them
            row = (i + 1) * (h + 1)
            col = 1 + j * (w + 1) + rng.randrange(w)
            sides = ((floor, row - 1, col), (floor, row + 1, col))
        grid[row][col] = digit
        legend.append(f"      {digit} = door {d}")
        doors[d] = ((f"{floor}.{names[a]}", f"{floor}.{names[b]}"), sides)
    return grid, legend, cells, doors, [f"{floor}.{names[b]}" for b in sorted(glyph)]


def _free_cell(rng: random.Random, grid, cells: dict[Cell, str], room: str,
               floor: str) -> tuple[int, int] | None:
    """A plain cell of ``room`` such that, once it is marked (stair, start or item), every
    marked cell of the room still has a plain 4-neighbour in the room; None if there is none."""
    own = [(r, c) for (f, r, c), q in cells.items() if q == room and f == floor]

    def plain(rc, extra):
        return rc != extra and grid[rc[0]][rc[1]].islower()

    candidates = [rc for rc in own if plain(rc, None)]
    rng.shuffle(candidates)
    for pick in candidates:
        marked = [rc for rc in own if not plain(rc, pick)]
        if all(any(abs(r - r2) + abs(c - c2) == 1 and plain((r2, c2), pick) for r2, c2 in own)
               for r, c in marked):
            return pick
    return None


def _tasks(rng: random.Random, floors: list[str], rooms_of: dict[str, list[str]],
           doors: dict, item_room: str | None, start_room: str,
           stair_rooms: dict[str, str]) -> dict[str, str]:
    """A task for every context (``task NAME: FORMULA``), some of them ``true``."""
    tasks: dict[str, str] = {}
    room_doors: dict[str, list[str]] = {}
    for d, ((a, b), _) in doors.items():
        room_doors.setdefault(a, []).append(d)
        room_doors.setdefault(b, []).append(d)

    def short(q: str) -> str:
        return q.split(".", 1)[1]

    # building (layer 2)
    options = ["true"]
    if len(floors) == 2:
        options += ["F at(f2)", "F at(f2)", "F (at(f2) & F at(f1))", "G !at(f2)"]
        if item_room is not None:
            options += ["F at(f2) & (holding(box) -> F at(f1))"]
            if item_room.startswith("f1."):
                options += ["(!at(f2) U holding(box)) & F at(f2)"]
    else:
        options += ["F at(f1)"]
    tasks["w"] = rng.choice(options)
    # floors (layer 1)
    for f in floors:
        rooms = rooms_of[f]
        others = [q for q in rooms if q != start_room]
        a, b = rng.sample(rooms, 2)
        options = ["true", f"F at({short(b)})", f"F (at({short(a)}) & F at({short(b)}))",
                   f"F (at({short(a)}) & X[!] at({short(b)}))"]
        if b != start_room:
            options.append(f"!at({short(b)}) W at({short(a)})")
        if others:
            avoid = rng.choice(others)
            reach = [q for q in rooms if q != avoid]
            options += [f"G !at({short(avoid)})",
                        f"F at({short(rng.choice(reach))}) & G !at({short(avoid)})"]
        # enter r only while another door d of the room before r is seen open
        cond = []
        for d, ((p, q), _) in doors.items():
            if not p.startswith(f + "."):
                continue
            for src, dst in ((p, q), (q, p)):
                extra = [e for e in room_doors.get(src, []) if e != d]
                if extra:
                    cond.append((dst, rng.choice(extra)))
        cond = [(dst, e) for dst, e in cond if dst != start_room]  # false at time 0 otherwise
        if cond:
            dst, e = rng.choice(cond)
            options += [f"F at({short(dst)}) & G (at({short(dst)}) -> open({e}))",
                        f"G (at({short(dst)}) -> open({e}))"]
        if item_room is not None:
            target = rng.choice(rooms)
            options.append(f"holding(box) -> F at({short(target)})")
            if others:
                options.append(f"G (at({short(rng.choice(others))}) -> holding(box))")
        tasks[f] = rng.choice(options)
    # rooms (layer 0)
    for f in floors:
        for q in rooms_of[f]:
            options = ["true", "true"]
            own = room_doors.get(q, [])
            if own:
                d = rng.choice(own)
                options.append(f"F open({d})")
                if item_room == q:
                    options.append(f"G (open({d}) -> F holding(box))")
            if item_room == q:
                options += ["F holding(box)", "F holding(box)"]
            nbrs = sorted({p if p != q else r for d in own for p, r in [doors[d][0]]})
            if nbrs:
                options.append(f"G !at({short(rng.choice(nbrs))})")
            tasks[q] = rng.choice(options)
    return tasks


def random_world(rng: random.Random, floors: int | None = None) -> WorldPlan:
    """A random small world with tasks at every layer and assumptions (see the module)."""
    nf = floors if floors is not None else rng.randint(1, 2)
    door_numbers = iter(range(1, 10))
    door_names = (f"d{k}" for k in door_numbers)
    plans = []
    all_cells: dict[Cell, str] = {}
    all_doors: dict = {}
    rooms_of: dict[str, list[str]] = {}
    for fi in range(1, nf + 1):
        grid, legend, cells, doors, names = _floor(rng, fi, door_names)
        plans.append([grid, legend, cells])
        all_cells.update(cells)
        all_doors.update(doors)
        rooms_of[f"f{fi}"] = names
    floors_t = [f"f{fi}" for fi in range(1, nf + 1)]
    stair_rooms: dict[str, str] = {}
    if nf == 2:
        for fi, (grid, legend, cells) in enumerate(plans, 1):
            f = f"f{fi}"
            for room in rng.sample(rooms_of[f], len(rooms_of[f])):
                rc = _free_cell(rng, grid, cells, room, f)
                if rc is not None:
                    grid[rc[0]][rc[1]] = "^"
                    legend.append(f"      ^ = stair st in {room.split('.')[1]}")
                    stair_rooms[f] = room
                    break
            else:  # pragma: no cover - every room has >= 2 cells
                raise AssertionError("no cell for the stair")
    grid, legend, cells = plans[0]
    for room in rng.sample(rooms_of["f1"], len(rooms_of["f1"])):
        rc = _free_cell(rng, grid, cells, room, "f1")
        if rc is not None:
            grid[rc[0]][rc[1]] = "@"
            legend.append(f"      @ = start in {room.split('.')[1]}")
            start_room = room
            break
    else:  # pragma: no cover
        raise AssertionError("no cell for the start")
    item_room = None
    if rng.random() < 0.5:
        fi = rng.randrange(nf)
        grid, legend, cells = plans[fi]
        f = f"f{fi + 1}"
        for room in rng.sample(rooms_of[f], len(rooms_of[f])):
            rc = _free_cell(rng, grid, cells, room, f)
            if rc is not None:
                grid[rc[0]][rc[1]] = "B"
                legend.append(f"      B = item box in {room.split('.')[1]}")
                item_room = room
                break
    lines = ["spec random_world", "world w {"]
    for fi, (grid, legend, _) in enumerate(plans, 1):
        lines += [f"  floor f{fi} {{", '    map """']
        lines += ["      " + "".join(row) for row in grid]
        lines += ['    """', "    legend {"] + legend + ["    }", "  }"]
    lines.append("}")
    doors = sorted(all_doors, key=lambda d: int(d[1:]))
    recover = frozenset(d for d in doors if rng.random() < 0.3)
    free = {d for d in doors if d not in recover and rng.random() < 0.05}
    joint = None
    if len(doors) >= 2 and rng.random() < 0.4:
        joint = tuple(sorted(rng.sample(doors, 2), key=lambda d: int(d[1:])))
        if rng.random() < 0.5:  # only the joint assumption speaks of them (not local to a room
            free |= set(joint) - recover  # unless both are its doors: --replan's case)
    free = frozenset(free)
    for d in doors:
        if d in recover:
            lines.append(f"assume G (!open({d}) -> X open({d}))")
        elif d not in free:
            lines.append(f"assume G F open({d})")
    if joint:
        lines.append(f"assume G F (open({joint[0]}) & open({joint[1]}))")
    tasks = _tasks(rng, floors_t, rooms_of, all_doors, item_room, start_room, stair_rooms)
    for ctx, formula in tasks.items():
        name = ctx.split(".", 1)[1] if "." in ctx else ctx
        lines.append(f"task {name}: {formula}")
    return WorldPlan("\n".join(lines) + "\n", tuple(floors_t), all_cells, all_doors, start_room,
                     recover, free, joint, tasks)


def replan_world(rng: random.Random) -> WorldPlan:
    """A world made for ``--replan``: one floor of 2×2 rooms, four doors (two ways from the start
    room to the opposite one). One door out of the start room is assumed to open only jointly
    with a door elsewhere (``G F (open(d) & open(e))``: not local to the start room, so the room
    game for that exit is unrealizable while the floor may prefer it), the other doors ``G F
    open(d)`` or ``G (!open(d) -> X open(d))``; the floor task is to reach the opposite room,
    sometimes entering the other way's middle room only while the joint door is seen open
    (``!at(b) W (at(b) & open(d))``) or avoiding nothing."""
    door_names = (f"d{k}" for k in range(1, 10))
    grid, legend, cells, doors, names = _floor(rng, 1, door_names, square=True)
    grid_names = sorted(names)  # f1.r1a (top left), r1b (top right), r1c, r1d (bottom right)
    start = rng.choice(grid_names)
    opposite = {"f1.r1a": "f1.r1d", "f1.r1d": "f1.r1a", "f1.r1b": "f1.r1c",
                "f1.r1c": "f1.r1b"}[start]
    rc = _free_cell(rng, grid, cells, start, "f1")
    grid[rc[0]][rc[1]] = "@"
    legend.append(f"      @ = start in {start.split('.')[1]}")
    out = sorted((d for d, ((a, b), _) in doors.items() if start in (a, b)))
    far = sorted(d for d in doors if d not in out)
    joint_door = rng.choice(out)
    other_door = next(d for d in out if d != joint_door)
    partner = rng.choice(far)
    recover = frozenset(d for d in far + [other_door] if rng.random() < 0.3)
    lines = ["spec replan_world", "world w {", "  floor f1 {", '    map """']
    lines += ["      " + "".join(row) for row in grid]
    lines += ['    """', "    legend {"] + legend + ["    }", "  }", "}"]
    for d in sorted(doors):
        if d == joint_door:
            continue
        lines.append(f"assume G (!open({d}) -> X open({d}))" if d in recover
                     else f"assume G F open({d})")
    joint = tuple(sorted((joint_door, partner)))
    lines.append(f"assume G F (open({joint[0]}) & open({joint[1]}))")
    via_other = next(q for q in doors[other_door][0] if q != start)

    def short(q: str) -> str:
        return q.split(".", 1)[1]

    floor = rng.choice([f"F at({short(opposite)})",
                        f"F at({short(opposite)}) & (!at({short(via_other)}) W "
                        f"(at({short(via_other)}) & open({joint_door})))"])
    tasks = {"w": "true", "f1": floor}
    lines += ["task w: true", f"task f1: {floor}"]
    return WorldPlan("\n".join(lines) + "\n", ("f1",), cells, doors, start, recover,
                     frozenset({joint_door}), joint, tasks)


def plan_of_spec(spec) -> WorldPlan:
    """A :class:`WorldPlan` for a loaded spec not drawn here (a generated building), read from
    its world, with every door assumed ``G F open(d)`` (``hrspec generate building`` assumes
    exactly that); for the scripted environments and :func:`assumption_broken`."""
    world = spec.world
    cells = {(c.floor, c.row, c.col): q for c, q in world.cell_room.items()}
    doors = {d: (tuple(door.rooms), tuple((c.floor, c.row, c.col) for c in door.sides))
             for d, door in world.doors.items()}
    start = world.room_of(world.start)
    return WorldPlan(spec.spec.text, tuple(world.floor_names), cells, doors, start,
                     frozenset(), frozenset(), None, {t.context: t.text for t in spec.tasks})


@st.composite
def worlds(draw, floors: int | None = None) -> WorldPlan:
    """Hypothesis strategy of :func:`random_world` (drawn from a seed: examples are printed as
    the seed and replay exactly)."""
    return random_world(random.Random(draw(st.integers(0, 2 ** 32 - 1))), floors)


@st.composite
def replan_worlds(draw) -> WorldPlan:
    """Hypothesis strategy of :func:`replan_world`."""
    return replan_world(random.Random(draw(st.integers(0, 2 ** 32 - 1))))


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True)
class Geometry:
    """What the checker needs to read a play: the room of a cell, the floor of a room, the
    doors of a room, the qualified room names."""

    room_of_cell: dict[Cell, str] = field(hash=False)
    doors_of_room: dict[str, frozenset[str]] = field(hash=False)

    def room(self, pose) -> str:
        c = pose.cell
        return self.room_of_cell[(c.floor, c.row, c.col)]

    @staticmethod
    def floor(room: str) -> str:
        return room.split(".", 1)[0]


def geometry_of_plan(plan: WorldPlan) -> Geometry:
    """The geometry as the generator drew it."""
    doors: dict[str, set[str]] = {q: set() for q in plan.rooms.values()}
    for d, ((a, b), _) in plan.doors.items():
        doors[a].add(d)
        doors[b].add(d)
    return Geometry(dict(plan.rooms), {q: frozenset(s) for q, s in doors.items()})


def geometry_of_world(world) -> Geometry:
    """The geometry of a loaded world (for specs not drawn by :func:`random_world`)."""
    cells = {(c.floor, c.row, c.col): q for c, q in world.cell_room.items()}
    doors = {q: frozenset(world.room_doors(q)) for q in set(world.cell_room.values())}
    return Geometry(cells, doors)


def _mangle(name: str) -> str:
    return name.lower().replace(".", "_")


# --------------------------------------------------------------------------- local plays


def _letters(geo: Geometry, play: Sequence[tuple]) -> tuple[list[str], list[frozenset[str]]]:
    rooms = [geo.room(y) for _, y in play]
    return rooms, [frozenset(x) for x, _ in play]


#: How the first letter of a room's local play sees the doors: ``"own"`` — the room's own doors,
#: as every later letter (hrspec's reading: a context reads its own variables), or ``"left"`` —
#: only the doors it shares with the room being left (the paper's ``equ:pld`` restriction).
FIRST_LETTER = "own"


def local_plays(geo: Geometry, play: Sequence[tuple], first_letter: str | None = None
                ) -> list[tuple[int, str, list[frozenset[str]], bool]]:
    """Every local play of the layer-0 play: ``(layer, context, letters, finished)``.

    A finished play's last letter is its exit letter (the first letter of the next play of
    the same layer); the current play of each context layer is the last of its layer.
    ``first_letter`` is ``"own"`` or ``"left"`` (default :data:`FIRST_LETTER`).
    """
    first_letter = FIRST_LETTER if first_letter is None else first_letter
    if first_letter not in ("own", "left"):
        raise ValueError(f"first_letter must be own or left, not {first_letter!r}")
    rooms, xs = _letters(geo, play)
    held = [frozenset(y.held) for _, y in play]
    n = len(play)
    out: list[tuple[int, str, list[frozenset[str]], bool]] = []

    def prev(k: int) -> int:
        return k - 1 if k > 0 else 0

    # layer 0: maximal segments of one room
    starts = [0] + [k for k in range(1, n) if rooms[k] != rooms[k - 1]]
    for i, s in enumerate(starts):
        end = starts[i + 1] if i + 1 < len(starts) else n - 1
        room = rooms[s]
        letters = []
        for k in range(s, end + 1):
            seen = geo.doors_of_room[room]
            if first_letter == "left":
                seen = seen & geo.doors_of_room[rooms[prev(k)]]
            env = {f"open_{_mangle(d)}" for d in seen if f"open_{_mangle(d)}" in xs[k]}
            letters.append(frozenset(env | {f"at_{_mangle(rooms[k])}",
                                            f"at_{_mangle(geo.floor(rooms[k]))}"}
                                     | {f"holding_{_mangle(i)}" for i in held[k]}))
        out.append((0, room, letters, i + 1 < len(starts)))
    # layer 1: one letter at time 0 and at every room change
    kappa1 = starts
    fl = [geo.floor(rooms[k]) for k in kappa1]
    fstarts = [0] + [m for m in range(1, len(kappa1)) if fl[m] != fl[m - 1]]
    for i, s in enumerate(fstarts):
        end = fstarts[i + 1] if i + 1 < len(fstarts) else len(kappa1) - 1
        floor = fl[s]
        letters = []
        for m in range(s, end + 1):
            k = kappa1[m]
            before = rooms[prev(k)]
            env = set()
            if geo.floor(before) == floor:
                for d in geo.doors_of_room[before]:
                    a = _mangle(d)
                    env.add(f"open_{a}" if f"open_{a}" in xs[k] else f"closed_{a}")
            env |= {f"holding_{_mangle(i)}" for i in held[prev(k)]}
            letters.append(frozenset(env | {f"at_{_mangle(rooms[k])}",
                                            f"at_{_mangle(geo.floor(rooms[k]))}"}))
        out.append((1, floor, letters, i + 1 < len(fstarts)))
    # layer 2: one letter at time 0 and at every floor change
    letters = [frozenset({f"holding_{_mangle(i)}" for i in held[prev(kappa1[m])]}
                         | {f"at_{_mangle(fl[m])}"}) for m in fstarts]
    out.append((2, "", letters, False))
    return out


# --------------------------------------------------------------------------- the checker


@dataclass(frozen=True)
class TaskViolation:
    """A task that does not hold on a local play as the user reads it."""

    layer: int
    context: str
    task: str
    letters: tuple[frozenset[str], ...]
    finished: bool

    def __str__(self) -> str:
        kind = "finished" if self.finished else "current"
        word = " ".join("{" + ",".join(sorted(a)) + "}" for a in self.letters)
        return (f"layer {self.layer}, context {self.context or 'top'} ({kind} play): task "
                f"{self.task} fails on {word}")


def _holds(formula, word: Sequence[frozenset[str]], semantics: str) -> bool:
    if semantics == "whole":
        return ltlf_holds(formula, word)
    return any(ltlf_holds(formula, word[:n]) for n in range(1, len(word) + 1))


def check_tasks(spec, play: Sequence[tuple], verdict: str, *, semantics: str = "whole",
                geometry: Geometry | None = None,
                first_letter: str | None = None) -> list[TaskViolation]:
    """Tasks that fail on the play: every finished local play's inside part (any verdict) and,
    when ``verdict`` is DONE, every current local play as a whole.

    ``spec`` is a :class:`hrspec.world.LoadedSpec` (only ``task(name)`` and ``world.name`` are
    read); ``verdict`` is ``"DONE"``, ``"STUCK"`` or ``"RUNNING"`` (or a ``verdict: ...`` line).
    """
    if semantics not in ("whole", "prefix"):
        raise ValueError(f"semantics must be whole or prefix, not {semantics!r}")
    done = verdict.removeprefix("verdict: ").startswith("DONE")
    geo = geometry if geometry is not None else geometry_of_world(spec.world)
    out = []
    for layer, context, letters, finished in local_plays(geo, play, first_letter):
        name = spec.world.name if layer == 2 else context
        formula = spec.task(name)
        if finished:
            word = letters[:-1]
        elif done:
            word = letters
        else:
            continue
        if not _holds(formula, word, semantics):
            out.append(TaskViolation(layer, context, str(formula), tuple(word), finished))
    return out


def assumption_broken(plan: WorldPlan, play: Sequence[tuple], window: int | None = 40) -> str | None:
    """The first violation of the plan's assumptions on the play, or None.

    A recovery assumption ``G (!open(d) -> X open(d))`` fails at the second of two steps with d
    closed. A liveness assumption ``G F open(d)`` or ``G F (open(d1) & open(d2))`` cannot fail
    on a finite play; with ``window`` it is read as a bounded response: a stretch of more than
    ``window`` letters without it counts as broken (the environments here promise much less:
    ``random`` and ``admissible`` meet each conjunct within ``bound + 1`` = 7 steps plus a short
    path, the adversary closes a door for at most 5 steps). ``window=None`` skips liveness.
    """
    xs = [frozenset(x) for x, _ in play]
    for k in range(len(xs) - 1):
        for d in sorted(plan.recover):
            a = f"open_{_mangle(d)}"
            if a not in xs[k] and a not in xs[k + 1]:
                return f"G (!open({d}) -> X open({d})) broken at step {k + 1}"
    if window is None:
        return None
    live = [(d,) for d in sorted(plan.doors) if d not in plan.recover and d not in plan.free]
    if plan.joint:
        live.append(plan.joint)
    for group in live:
        atoms = {f"open_{_mangle(d)}" for d in group}
        gap = 0
        for k, x in enumerate(xs):
            gap = 0 if atoms <= x else gap + 1
            if gap > window:
                text = " & ".join(f"open({d})" for d in group)
                return f"G F ({text}): not met in the {window} letters up to step {k}"
    return None


# --------------------------------------------------------------------------- adversary


def run_adversary(spec, plan: WorldPlan, *, seed: int = 0, steps: int = 200,
                  closings: int = 4, **kwargs):
    """Run with a scripted environment that closes a door for a while whenever the robot
    stands on a cell next to it, within what the plan's assumptions allow: a door assumed
    ``G (!open(d) -> X open(d))`` closes for one step and not on two consecutive steps; any other
    closes for 2-5 steps (every door is open outside the closings, so ``G F`` assumptions
    hold). Returns the last run's result and the script.
    """
    from hrspec.controller.environments import ScriptEvent
    from hrspec.controller.run import run_mission

    rng = random.Random(seed)
    side = {}
    for d, (_, cells) in plan.doors.items():
        for c in cells:
            side.setdefault(c, []).append(d)
    events: list = []
    last_closed: dict[str, int] = {}
    after = -1
    result = run_mission(spec, env="script", script=events, steps=steps, **kwargs)
    for _ in range(closings):
        play = result.controller.play
        found = None
        for k in range(after + 1, len(play) - 1):
            c = play[k][1].cell
            for d in side.get((c.floor, c.row, c.col), ()):
                if k + 1 > last_closed.get(d, -10) + 1:
                    found = (k, d)
                    break
            if found:
                break
        if found is None:
            break
        k, d = found
        length = 1 if d in plan.recover else rng.randint(2, 5)
        events.append(ScriptEvent(d, False, k + 1, k + length))
        last_closed[d] = k + length
        after = k
        result = run_mission(spec, env="script", script=list(events), steps=steps, **kwargs)
    return result, tuple(events)


def stingy_script(plan: WorldPlan, seed: int, steps: int) -> tuple:
    """A script that opens doors as rarely as the plan's assumptions allow, whatever the robot
    does: a door assumed ``G F open(d)`` is open one step in every P (P = 3..8, phase by the
    seed), a recovery door every other step, a door without an assumption never; the doors of
    the joint assumption open together on the first door's steps. After ``steps`` every door is
    open (so every liveness assumption holds on the infinite continuation)."""
    from hrspec.controller.environments import ScriptEvent

    rng = random.Random(seed)
    opened: dict[str, set[int]] = {}
    for d in sorted(plan.doors):
        if d in plan.recover:
            phase = rng.randrange(2)
            opened[d] = {t for t in range(steps + 1) if t % 2 == phase}
        elif d in plan.free:
            opened[d] = set()
        else:
            period = rng.randint(3, 8)
            phase = rng.randrange(period)
            opened[d] = {t for t in range(steps + 1) if t % period == phase}
    if plan.joint:
        a, b = plan.joint
        if not opened[a]:
            opened[a] = set(range(0, steps + 1, 5))
        opened[a] = opened[b] = opened[a] | opened[b]
    events = []
    for d, times in opened.items():
        events.append(ScriptEvent(d, False, 0, steps))
        events += [ScriptEvent(d, True, t, t) for t in sorted(times)]
    return tuple(events)


def run_env(spec, plan: WorldPlan, env: str, *, seed: int = 0, steps: int = 300, **kwargs):
    """One run against ``env``: a kind of :data:`ENV_KINDS` (or any ``run_mission`` kind)."""
    from hrspec.controller.run import run_mission

    if env == "adversary":
        return run_adversary(spec, plan, seed=seed, steps=steps, **kwargs)[0]
    if env == "stingy":
        return run_mission(spec, env="script", script=stingy_script(plan, seed, steps),
                           steps=steps, **kwargs)
    return run_mission(spec, env=env, seed=seed, steps=steps, **kwargs)


# --------------------------------------------------------------------------- a hand world

#: Two floors without tasks: f1 is alpha (start) | d1 | beta with the stair, f2 the cellar;
#: ``G F open(d1)`` assumed. Tests append the tasks.
TOWER = '''spec tower
world w {
  floor f1 {
    map """
      ########
      #a@1bb^#
      ########
    """
    legend {
      a = room alpha
      b = room beta
      1 = door d1
      ^ = stair st in beta
      @ = start in alpha
    }
  }
  floor f2 {
    map """
      #####
      #^cc#
      #####
    """
    legend {
      c = room cellar
      ^ = stair st in cellar
    }
  }
}
assume G F open(d1)
'''
