"""Local game graphs of a world as explicit arenas (the form every local solve uses).

Exits are absorbing sinks; above layer 0 the system may stay (the paper's abstract games
have no self-loops, so a room with every door closed would otherwise be a dead end); every
letter carries the context atom of :mod:`hrspec.hierarchy.specs`.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass

from hrspec.automata.bdd import manager
from hrspec.errors import LimitExceededError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.world.envclasses import DoorClasses
from hrspec.hierarchy.specs import context_atom
from hrspec.logic.ast import Formula, atoms_of
from hrspec.world import (
    TOP_LAYER,
    LoadedSpec,
    World,
    closed_atom,
    context_of,
    holding_atom,
    local_game,
    neighbour_rooms,
    observed_assumption,
    open_atom,
    other_room,
    pose_moves,
)

__all__ = ["STAY_ATOM", "ACCEPT_ATOM", "Stay", "held_atoms", "local_arena",
           "local_assumptions", "reduced_arena", "accept_dba", "ExplicitVertices",
           "ReducedVertices", "explicit_moves", "GAMES", "AUTO_EXPLICIT_MOVES"]


#: The atom of the letters a stay move enters (above layer 0, with ``stays=True``): a stay is
#: no event of the layer's projected play, so its task ignores these letters, while the
#: assumption reads them (a door that opens while the robot waits).
STAY_ATOM = "#stay"


@dataclass(frozen=True, slots=True)
class Stay:
    """The system state ``state`` entered by a stay move (a copy of it in the arena). Stays
    sort after every other state, and among themselves by their states' text."""

    state: object

    def _key(self) -> str:
        return str(self.state)

    def __lt__(self, other: object) -> bool:
        return isinstance(other, Stay) and self._key() < other._key()

    def __gt__(self, other: object) -> bool:
        return not isinstance(other, Stay) or self._key() > other._key()


MAX_ENV_MOVES = 5_000_000


@functools.lru_cache(maxsize=1024)
def local_arena(world: World, layer: int, ctx: str, max_vertices: int = 1_000_000,
                max_env_moves: int = MAX_ENV_MOVES, held: frozenset[str] | None = None,
                stays: bool = False):
    """``(arena, ids, g)``: the arena of G^layer_ctx, its vertex map ``{(kind, x, y): id}``
    and the local game graph. Built from every (env state, inside state) letter, or with
    ``held`` (a set of ``holding_*`` atoms) from the letters whose held set is ``held``: the
    part of the game that plays starting with those items in hand reach (items are never
    dropped, so it is the game's restriction to held sets containing ``held``). With
    ``stays``, a stay move above layer 0 enters a copy ``Stay(y)`` of the state, whose letters
    carry :data:`STAY_ATOM`.

    Raises
    ------
    LimitExceededError
        When the environment's moves alone would exceed ``max_env_moves`` edges.
    """
    from hrspec.games.arena import arena_from_game_graph

    g = local_game(world, layer, ctx)
    if layer == 0:  # every env state at every pose, each with every env move
        counts = [(2 ** len(g.env_atoms), 2 ** len(g.env_atoms))] * len(g.inside)
    else:
        some_x = next(iter(g.env_states()))  # holds nothing: the most env moves
        counts = [(sum(1 for _ in g.env_states_at(y)), len(g.env_moves(some_x, y)))
                  for y in g.inside]
    bound = sum(a * b for a, b in counts)
    if bound > max_env_moves:
        raise LimitExceededError(
            f"local game of {ctx} (layer {layer}) needs about {bound:,} environment moves "
            f"(up to {max(a for a, _ in counts):,} env states with up to "
            f"{max(b for _, b in counts):,} moves each, at {len(g.inside)} inside states; "
            f"limit {max_env_moves:,}): split the context into smaller ones or give it fewer "
            f"doors")

    reads = _move_reads(world, layer, g)
    held_env = frozenset(a for a in g.env_atoms if a.startswith("holding_"))
    # States are numbered as they appear, and the arena is built over the numbers: the
    # vertex keys then hash and compare as ints (a pose's hash and == are Python calls).
    xs: list = []
    ys: list = []
    xcode: dict = {}
    ycode: dict = {}

    def code(table: dict, objs: list, obj) -> int:
        c = table.get(obj)
        if c is None:
            c = table[obj] = len(objs)
            objs.append(obj)
        return c

    exit_at: list[bool] = []
    env_memo: dict = {}
    sys_memo: dict = {}

    base_of: list = []  # the state itself, or the state a Stay copies

    def y_of(y) -> int:
        c = ycode.get(y)
        if c is None:
            c = ycode[y] = len(ys)
            ys.append(y)
            base_of.append(y.state if isinstance(y, Stay) else y)
            exit_at.append(g.is_exit(base_of[c]))
        return c

    def env_moves(xi: int, yi: int):
        if exit_at[yi]:
            return (xi,)
        x, y = xs[xi], base_of[yi]
        key = (x & held_env, yi)  # env moves read the held items only
        out = env_memo.get(key)
        if out is None:
            out = env_memo[key] = tuple(code(xcode, xs, x2) for x2 in g.env_moves(x, y))
        return out

    def sys_moves(xi: int, yi: int):
        y = base_of[yi]
        key = (xs[xi] & reads(y), yi)  # the doors the system may pass from y
        out = sys_memo.get(key)
        if out is None:
            if exit_at[yi]:
                out = ()
            else:
                out = tuple(y_of(y2) for y2 in g.sys_moves(key[0], y))
                stay = y_of(Stay(y)) if stays else y_of(y)
                if layer > 0 and stay not in out:
                    out += (stay,)
            sys_memo[key] = out
        return out

    base_memo: dict = {}
    x_names: dict = {}
    y_names: dict = {}

    def label(xi: int, yi: int):
        base = base_memo.get(yi)
        if base is None:
            y = base_of[yi]
            ctx_y = ctx if layer >= TOP_LAYER else context_of(world, layer, y)
            base = g.label(frozenset(), y) | {context_atom(ctx_y)}
            base = base_memo[yi] = base | {STAY_ATOM} if y is not ys[yi] else base
        return xs[xi] | base

    def name(kind: str, xi: int, yi: int) -> str:
        xn = x_names.get(xi)
        if xn is None:
            xn = x_names[xi] = ",".join(sorted(xs[xi]))
        yn = y_names.get(yi)
        if yn is None:
            yn = y_names[yi] = g.name(base_of[yi]) + (", stayed" if base_of[yi] is not ys[yi]
                                                      else "")
        return f"{kind}({xn}|{yn})"

    starts = [y for y in g.inside
              if held is None or layer > 0 or held_atoms(0, frozenset(), y) == held]
    initial = [(code(xcode, xs, x), y_of(y)) for y in starts for x in g.env_states_at(y)
               if held is None or layer == 0 or held_atoms(layer, x, y) == held]
    arena, coded = arena_from_game_graph(
        initial, env_moves, sys_moves, label, dead_ends="loop", max_vertices=max_vertices,
        name=name, distinct=True)
    ids = {(kind, xs[xi], ys[yi]): v for (kind, xi, yi), v in coded.items()}
    return arena, ids, g


def _move_reads(world: World, layer: int, g):
    """``reads(y)``: the env atoms the system's moves from ``y`` depend on (the open doors
    it may pass), memoised per state."""
    memo: dict = {}

    def reads(y) -> frozenset[str]:
        out = memo.get(y)
        if out is None:
            if layer == 0:
                doors = world.doors_at(y.cell)
            elif layer == 1 and not g.is_exit(y):
                doors = world.room_doors(str(y))
            else:
                doors = ()
            out = memo[y] = frozenset(open_atom(d) for d in doors)
        return out

    return reads


@functools.lru_cache(maxsize=65536)
def _atoms(formula: Formula) -> frozenset[str]:
    return atoms_of(formula)


def held_atoms(layer: int, x: frozenset[str], y) -> frozenset[str]:
    """The ``holding_*`` atoms of the letter (x, y) of a layer-``layer`` local game: the
    pose's items at layer 0, the observed ``holding_*`` env atoms above."""
    if layer == 0:
        return frozenset(holding_atom(i) for i in y.held)
    return frozenset(a for a in x if a.startswith("holding_"))


@functools.lru_cache(maxsize=4096)
def local_assumptions(spec: LoadedSpec, layer: int, ctx: str) -> tuple[Formula, ...]:
    """The assumption conjuncts over the context's own variables (split by locality); on a
    floor (layer 1) read on observed doors (:func:`hrspec.world.observed_assumption`)."""
    local_vars = set(local_game(spec.world, layer, ctx).env_atoms)
    own = (c for c in spec.assumption_conjuncts if _atoms(c) <= local_vars)
    return tuple(observed_assumption(c) if layer == 1 else c for c in own)


# --------------------------------------------------------------------------- reduced arenas

#: The atom of the letters that take the assumption automaton of a reduced arena
#: (:func:`reduced_arena`) into an accepting state.
ACCEPT_ATOM = "#assumed"


class ExplicitVertices:
    """The vertex map of an explicit arena (:func:`local_arena`): a letter's vertex is
    ``ids[(kind, x, y)]`` whatever came before."""

    __slots__ = ("ids", "states", "read", "starts")

    def __init__(self, ids: dict) -> None:
        self.ids = ids
        self.states = {v: k for k, v in ids.items()}
        self.read: object = "env"
        self.starts: frozenset[int] = frozenset()

    def start(self, x: frozenset[str], y) -> int | None:
        """The environment vertex of a local history's first letter (None outside)."""
        return self.ids.get(("env", x, y))

    def after_env(self, v: int, x: frozenset[str]) -> tuple[int, ...] | None:
        """The vertices the play passes when the environment sets ``x`` at environment
        vertex ``v``, ending at the system's vertex (None outside the arena)."""
        w = self.ids.get(("sys", x, self.states[v][2]))
        return None if w is None else (w,)

    def after_sys(self, v: int, x: frozenset[str], y) -> int | None:
        """The environment vertex after system vertex ``v`` (whose env state is ``x``) when
        the system moves to ``y``."""
        return self.ids.get(("env", x, y))


class ReducedVertices(ExplicitVertices):
    """The vertex map of a reduced arena (:func:`reduced_arena`): a vertex stands for a
    class of letters, which depends on the assumption automaton's state before it, and an
    environment move is a path of door choices."""

    __slots__ = ("_start", "_roots", "_tests", "_hold", "_keep")

    def __init__(self, ids: dict, start, roots: dict, tests: dict, hold: frozenset[str],
                 keep: frozenset[str], read: frozenset[int], starts: frozenset[int]) -> None:
        ExplicitVertices.__init__(self, ids)
        self._start, self._roots, self._tests, self._hold = start, roots, tests, hold
        self._keep = keep
        self.read, self.starts = read, starts

    def start(self, x: frozenset[str], y) -> int | None:
        return self.ids.get(("env", self._start(x), y))

    def after_env(self, v: int, x: frozenset[str]) -> tuple[int, ...] | None:
        cur = self._roots.get((v, x & self._hold))
        path = []
        while cur is not None:
            path.append(cur)
            test = self._tests.get(cur)
            if test is None:
                return tuple(path)
            atom, if_false, if_true = test
            cur = if_true if atom is not None and atom in x else if_false
        return None

    def after_sys(self, v: int, x: frozenset[str], y) -> int | None:
        t, rep, j = self.states[v][1]
        return self.ids.get(("env", (t, rep & self._keep, j), y))


#: :data:`GAMES` ``"auto"`` solves a local game explicitly up to this many environment moves
#: (:func:`explicit_moves`), where the explicit arena is the smaller one.
AUTO_EXPLICIT_MOVES = 20_000

#: How local games of layers 0 and 1 are built: ``"explicit"`` (:func:`local_arena`),
#: ``"reduced"`` (:func:`reduced_arena`) or ``"auto"`` (explicit when small).
GAMES = ("auto", "explicit", "reduced")


def explicit_moves(world: World, layer: int, ctx: str) -> int:
    """About how many environment moves the explicit arena of G^layer_ctx has (inside
    states × env states × env moves, counted without building them)."""
    g = local_game(world, layer, ctx)
    if layer == 0:
        return len(g.inside) << (2 * len(world.room_doors(ctx)))
    if layer > 1:
        return len(g.inside) << (2 * len(g.env_atoms))
    held = sum(1 for a in g.env_atoms if a.startswith("holding_"))
    total = 0
    for room in g.inside:
        seen = 1 << len(world.room_doors(room))
        seen += sum(1 << len(world.room_doors(r)) for r in neighbour_rooms(world, room))
        total += (seen << len(world.room_doors(room))) << (2 * held)
    return total


@functools.cache
def accept_dba():
    """The DBA of ``G F #assumed`` (the assumption of a reduced arena)."""
    from hrspec.automata.bdd import var
    from hrspec.automata.dfa import DBA

    a = var(ACCEPT_ATOM)
    row = ((0, ~a), (1, a))
    return DBA((ACCEPT_ATOM,), 0, frozenset({1}), (row, row), f"G F {ACCEPT_ATOM}")


def reduced_arena(world: World, layer: int, ctx: str, dba, task_atoms: frozenset[str], *,
                  max_vertices: int = 1_000_000, held: frozenset[str] | None = None,
                  stays: bool = False):
    """``(arena, vertices, g)``: the local game of :func:`local_arena` (layers 0 and 1) with
    the environment's moves quotiented and taken one door at a time.

    A letter's vertex keeps ``(q, x)``: the state of the assumption DBA ``dba`` (None: no
    assumption) after the letter, and a member ``x`` of its class; letters whose DBA state
    is accepting carry :data:`ACCEPT_ATOM`. An environment move is a path through unread
    environment vertices that set the context's doors one at a time, in a decision diagram
    of the move's class (:mod:`hrspec.world.envclasses`) shared by every vertex of the
    same robot state; it ends at the system's vertex of the class (one of two when the path
    stands for more than one door state). Solved under :func:`accept_dba` instead of
    ``dba`` and reading ``vertices.read``, the arena gives the explicit arena's values,
    AA solution and strategies (``task_atoms``: the atoms a task may read, kept in the
    letters). ``vertices.starts`` are the classes of the explicit arena's starts (every
    environment vertex of an inside state that is no stay copy); ``vertices`` maps letters
    to vertices (:class:`ReducedVertices`).
    """
    b = _Reduced(world, layer, ctx, dba, task_atoms, held)
    arena = b.build(stays, max_vertices)
    return arena, b.vertices(), b.g


class _Reduced:
    """The move, label and start functions of :func:`reduced_arena` (over coded states)."""

    def __init__(self, world: World, layer: int, ctx: str, dba, task_atoms: frozenset[str],
                 held: frozenset[str] | None) -> None:
        self.world, self.layer, self.ctx, self.dba, self.held = world, layer, ctx, dba, held
        self.g = g = local_game(world, layer, ctx)
        env = frozenset(g.env_atoms)
        self.hold = frozenset(a for a in env if a.startswith("holding_"))
        self.tatoms = (frozenset(task_atoms) & env) - self.hold
        self.tdoors = frozenset(d for d in world.doors
                                if open_atom(d) in self.tatoms or closed_atom(d) in self.tatoms)
        self.init = dba.initial if dba is not None else 0
        self.accepting = dba.accepting if dba is not None else frozenset()
        self.xs: list = []
        self.xcode: dict = {}
        self.ys: list = []
        self.ycode: dict = {}
        self.base_of: list = []
        self.exit_at: list[bool] = []
        self.memo: dict = {}
        self.abstract: dict = {}
        self.group_memo: dict = {}
        self.door_memo: dict = {}
        self.leaf_memo: dict = {}
        self.door_atoms: dict = {}
        self.supports: dict = {}
        self.cofactors: dict = {}
        self.anodes: list = []
        self.door_classes = DoorClasses(dba, layer == 1)
        self.open_of = {d: open_atom(d) for d in world.doors}
        self.closed_of = {d: closed_atom(d) for d in world.doors}
        self.reads = _move_reads(world, layer, g)
        self.starts: list = []

    # -- coding --------------------------------------------------------------------
    def x_of(self, x) -> int:
        c = self.xcode.get(x)
        if c is None:
            c = self.xcode[x] = len(self.xs)
            self.xs.append(x)
        return c

    def y_of(self, y) -> int:
        c = self.ycode.get(y)
        if c is None:
            c = self.ycode[y] = len(self.ys)
            self.ys.append(y)
            self.base_of.append(y.state if isinstance(y, Stay) else y)
            self.exit_at.append(self.g.is_exit(self.base_of[c]))
        return c

    # -- doors ---------------------------------------------------------------------
    def doors(self, y) -> tuple[str, ...]:
        """The doors an environment move at ``y`` sets."""
        room = self.ctx if self.layer == 0 else str(y)
        out = self.door_memo.get(room)
        if out is None:
            out = self.door_memo[room] = tuple(sorted(self.world.room_doors(room)))
        return out

    def groups(self, y) -> tuple[tuple[str, ...], ...]:
        """The door groups whose 'one of them is open' the system's moves and the task
        read at ``y``: the doors at the cell, or per neighbouring room the doors into it."""
        out = self.group_memo.get(y)
        if out is None:
            out = self.group_memo[y] = self._groups(y)
        return out

    def _groups(self, y) -> tuple[tuple[str, ...], ...]:
        w, doors = self.world, self.doors(y)
        if self.layer == 0:
            own = set(w.doors_at(y.cell)) & set(doors)
            out = [(d,) for d in sorted(own | (self.tdoors & set(doors)))]
        else:
            by_room: dict[str, list[str]] = {}
            for d in doors:
                by_room.setdefault(other_room(w.doors[d].rooms, str(y)), []).append(d)
            out = [tuple(v) for _, v in sorted(by_room.items())]
            out += [(d,) for d in sorted(self.tdoors & set(doors))]
        return tuple(out)

    def config(self, doors: Sequence[str], opened: frozenset[str]) -> frozenset[str]:
        """The env atoms of the doors with ``opened`` open (observed doors above layer 0)."""
        op = self.open_of
        if self.layer == 0:
            return frozenset(op[d] for d in opened)
        cl = self.closed_of
        return frozenset(op[d] if d in opened else cl[d] for d in doors)

    def classes(self, p: int, doors: tuple[str, ...], groups, rest: frozenset[str],
                require=None) -> dict:
        """``{(target, signature): (env states...)}``: :func:`env_classes` with each member
        as its env state (with ``rest``), memoised."""
        key = ("classes", p, doors, groups, rest, require)
        out = self.memo.get(key)
        if out is None:
            found = self.door_classes.classes(p, doors, rest, groups, require)
            out = self.memo[key] = {(t, sig): tuple(self.config(doors, r) | rest for r in reps)
                                    for t, sig, reps in found}
        return out

    # -- moves ---------------------------------------------------------------------
    def rests(self, y, held_now: frozenset[str]) -> list[frozenset[str]]:
        """The held sets after an environment move at ``y`` (layer 1: items of the room
        may be picked up)."""
        if self.layer == 0:
            return [frozenset()]
        new = sorted(holding_atom(i) for i in self.world.room_items(str(y))
                     if holding_atom(i) not in held_now)
        return [held_now | frozenset(c) for k in range(len(new) + 1)
                for c in itertools.combinations(new, k)]

    def sys_moves(self, stays: bool):
        g, layer, memo = self.g, self.layer, {}

        def moves(xi: int, yi: int):
            y = self.base_of[yi]
            key = (self.xs[xi][1] & self.reads(y), yi)
            out = memo.get(key)
            if out is None:
                if self.exit_at[yi]:
                    out = ()
                else:
                    out = tuple(self.y_of(y2) for y2 in g.sys_moves(key[0], y))
                    stay = self.y_of(Stay(y)) if stays else self.y_of(y)
                    if layer > 0 and stay not in out:
                        out += (stay,)
                memo[key] = out
            return out

        return moves

    def label(self, xi: int, yi: int):
        key = ("label", yi)
        base = self.memo.get(key)
        if base is None:
            y = self.base_of[yi]
            ctx_y = self.ctx if self.layer >= TOP_LAYER else context_of(self.world, self.layer, y)
            base = self.g.label(frozenset(), y) | {context_atom(ctx_y)}
            base = self.memo[key] = base | {STAY_ATOM} if y is not self.ys[yi] else base
        p, bits, _ = self.xs[xi]
        return bits | base | ({ACCEPT_ATOM} if p in self.accepting else frozenset())

    def name(self, kind: str, xi: int, yi: int) -> str:
        p, bits, _ = self.xs[xi]
        y = self.base_of[yi]
        stayed = ", stayed" if y is not self.ys[yi] else ""
        return f"{kind}({','.join(sorted(bits))}|{self.g.name(y)}{stayed}; assumption {p})"

    # -- starts --------------------------------------------------------------------
    def initial(self, stays: bool) -> list[tuple[int, int]]:
        """The coded starts: the classes of the explicit arena's starts."""
        out: dict[tuple[int, int], None] = {}
        letters = self._start_letters0() if self.layer == 0 else self._start_letters1(stays)
        for y, doors, rest, require in letters:
            groups = tuple((d,) for d in sorted(self.tdoors & set(doors)))
            for (t, _), reps in self.classes(self.init, doors, groups, rest, require).items():
                x = (t, (reps[0] & self.tatoms) | rest, 0)
                out[(self.x_of(x), self.y_of(y))] = None
        self.starts = list(out)
        return self.starts

    def _start_letters0(self) -> list[tuple]:
        """Layer 0: every door state at every pose reachable from the starts."""
        g, held = self.g, self.held
        todo = [y for y in g.inside if held is None or held_atoms(0, frozenset(), y) == held]
        seen = dict.fromkeys(todo)
        every = frozenset(g.env_atoms)
        while todo:
            y = todo.pop()
            for y2 in pose_moves(self.world, every, y):
                if y2 not in seen and g.is_inside(y2):
                    seen[y2] = None
                    todo.append(y2)
        doors = self.doors(None)
        return [(y, doors, frozenset(), None) for y in seen]

    def _sources(self, room: str) -> list[tuple]:
        """``(doors, require)`` of the observations a letter at ``room`` may carry
        (:meth:`hrspec.world.local_games.FloorGame.env_states_at`)."""
        w = self.world
        out = [(self.doors(room), None)]
        for r in neighbour_rooms(w, room):
            if w.floor_of_room(r) != w.floor_of_room(room):
                out.append(((), None))
            else:
                out.append((self.doors(r), _joins(w, r, room)))
        return out

    def _start_letters1(self, stays: bool) -> list[tuple]:
        """Layer 1: the initial letters, and every letter a move into an inside room
        reads from a reachable (room, held set)."""
        g, hold = self.g, sorted(self.hold)
        firsts = ([frozenset(c) for k in range(len(hold) + 1)
                   for c in itertools.combinations(hold, k)]
                  if self.held is None else [self.held])
        letters = [(y, d, r, req) for y in g.inside for r in firsts for d, req in self._sources(y)]
        todo = [(y, r) for y in g.inside for r in firsts]
        seen = set(todo)
        while todo:
            y, r = todo.pop()
            doors = self.doors(y)
            every = frozenset(open_atom(d) for d in doors)
            for r2 in self.rests(y, r):
                nxt = [(y2, _joins(self.world, y, y2)) for y2 in g.sys_moves(every, y)
                       if not g.is_exit(y2)]
                if not stays:
                    nxt.append((y, None))
                for y2, req in nxt:
                    letters.append((y2, doors, r2, req))
                for state in [(y2, r2) for y2, _ in nxt] + [(y, r2)]:
                    if state not in seen:
                        seen.add(state)
                        todo.append(state)
        return list(dict.fromkeys(letters))

    def classify_start(self, x: frozenset[str]):
        """The environment state of a start vertex whose letter's env part is ``x``."""
        t = self.dba.step(self.init, x) if self.dba is not None else 0
        return (t, x & (self.tatoms | self.hold), 0)

    # -- the door diagrams ---------------------------------------------------------
    def _cofactors(self, res: tuple, atom: str) -> tuple[tuple, tuple]:
        """``res`` with ``atom`` false and true (classes with no door state left dropped)."""
        bdd = manager()
        out = []
        for value in (False, True):
            part = []
            for c, f in res:
                f2 = bdd.let({atom: value}, f)
                if f2 != bdd.false:
                    part.append((c, f2))
            out.append(tuple(part))
        return out[0], out[1]

    def root(self, p: int, by: int, rest: frozenset[str]):
        """The vertex key of the diagram of the environment's moves from DBA state ``p`` at
        the state coded ``by`` that lead to held set ``rest``."""
        y = self.base_of[by]
        doors, groups = self.doors(y), self.groups(y)
        key = ("root", p, doors, groups, rest)
        ref = self.memo.get(key)
        if ref is None:
            dc = self.door_classes
            res = (dc.targets(p, doors, rest), dc.cells(groups))
            ref = self.memo[key] = self.node_of(res, 0, False, doors, rest)
        return self.instance(ref, by)

    def node_of(self, res: tuple, i: int, skipped: bool, doors: tuple[str, ...],
                rest: frozenset[str]) -> tuple:
        """The diagram node of ``res`` from door ``i`` on, as ``("node", id)`` (a choice of
        the first door ``res`` depends on) or ``("leaf", class, n, rest)``: the class's
        system vertex (``n`` = 1) or a choice of its two system vertices (``n`` = 2: the
        path stands for several door states, as a door was left free). ``res`` is two
        partitions of the door states left: by DBA target and by signature (a class is one
        part of each)."""
        bdd = manager()
        supports = self.supports
        support: set = set()
        for part in res:
            for _, f in part:
                sf = supports.get(f)
                if sf is None:
                    sf = supports[f] = bdd.support(f)
                support |= sf
        atoms = self.atoms_of(doors)
        j = i
        while j < len(atoms) and atoms[j] not in support:
            j += 1
        skipped = skipped or j > i
        if j == len(atoms):
            targets, sigs = res
            if len(targets) != 1 or len(sigs) != 1:  # pragma: no cover - partitions
                raise RuntimeError("door diagram: classes overlap")
            return ("leaf", (targets[0][0], sigs[0][0]), 2 if skipped else 1, rest)
        key = (res, j, skipped, doors, rest)
        aid = self.abstract.get(key)
        if aid is None:
            a = atoms[j]
            lo = tuple(self._cofactor(part, a, False) for part in res)
            hi = tuple(self._cofactor(part, a, True) for part in res)
            aid = self.abstract[key] = len(self.anodes)
            self.anodes.append(None)
            self.anodes[aid] = (a, self.node_of(lo, j + 1, skipped, doors, rest),
                                self.node_of(hi, j + 1, skipped, doors, rest))
        return ("node", aid)

    def _cofactor(self, res: tuple, atom: str, value: bool) -> tuple:
        """``res`` with ``atom`` set to ``value`` (classes left empty dropped), memoised."""
        bdd, memo, out = manager(), self.cofactors, []
        false = bdd.false
        for c, f in res:
            key = (f, atom, value)
            f2 = memo.get(key)
            if f2 is None:
                f2 = memo[key] = bdd.let({atom: value}, f)
            if f2 != false:
                out.append((c, f2))
        return tuple(out)

    def atoms_of(self, doors: tuple[str, ...]) -> tuple[str, ...]:
        """The BDD variables of ``doors`` (:meth:`~hrspec.world.envclasses.DoorClasses.atom`)."""
        out = self.door_atoms.get(doors)
        if out is None:
            out = self.door_atoms[doors] = tuple(self.door_classes.atom(d) for d in doors)
        return out

    def instance(self, ref: tuple | None, by: int):
        """The vertex key of diagram node ``ref`` at the state coded ``by``."""
        if ref is None:
            return None
        if ref[0] == "node":
            return ("node", ref[1], by)
        _, c, n, rest = ref
        leaves = self.leaves(c, by, rest, n)
        return leaves[0] if len(leaves) == 1 else ("split", c, by, rest)

    def leaves(self, c: tuple, by: int, rest: frozenset[str], n: int) -> list:
        """The keys of up to ``n`` system vertices of class ``c`` = (DBA state, signature):
        each with one of the least door states of the signature."""
        key = (c, by, rest, n)
        out = self.leaf_memo.get(key)
        if out is None:
            out = self.leaf_memo[key] = self._leaves(c, by, rest, n)
        return out

    def _leaves(self, c: tuple, by: int, rest: frozenset[str], n: int) -> list:
        y = self.base_of[by]
        doors, groups = self.doors(y), self.groups(y)
        key = ("cell", c[1], doors, groups)
        reps = self.memo.get(key)
        if reps is None:
            reps = self.memo[key] = self.door_classes.members(doors, groups, c[1])
        return [("sys", self.x_of((c[0], self.config(doors, r) | rest, j)), by)
                for j, r in enumerate(reps[:n])]

    # -- building ------------------------------------------------------------------
    def build(self, stays: bool, max_vertices: int) -> Arena:
        """The arena, from the starts (see :func:`reduced_arena`)."""
        keys: list = []
        index: dict = {}

        def add(key) -> int:
            v = index.get(key)
            if v is None:
                if len(keys) >= max_vertices:
                    raise LimitExceededError(f"local game of {self.ctx}: more than "
                                             f"{max_vertices} vertices reachable")
                v = index[key] = len(keys)
                keys.append(key)
            return v

        for xi, yi in self.initial(stays):
            add(("env", xi, yi))
        sys_moves = self.sys_moves(stays)
        keep = self.tatoms | self.hold
        succs: list[list[int]] = []
        self.roots, self.tests = {}, {}
        head = 0
        while head < len(keys):
            key = keys[head]
            kind = key[0]
            if kind == "env":
                xi, yi = key[1], key[2]
                if self.exit_at[yi]:
                    out = [add(("sys", xi, yi))]
                else:
                    p, bits, _ = self.xs[xi]
                    by = self.y_of(self.base_of[yi])
                    out = []
                    for rest in self.rests(self.base_of[yi], bits & self.hold):
                        w = add(self.root(p, by, rest))
                        self.roots[(head, rest)] = w
                        out.append(w)
            elif kind == "sys":
                t, rep, j = self.xs[key[1]]
                xi = self.x_of((t, rep & keep, j))
                out = [add(("env", xi, y2)) for y2 in sys_moves(key[1], key[2])] or [head]
            else:
                if kind == "node":  # a choice of the door of BDD variable atom
                    atom, if_false, if_true = self.anodes[key[1]]
                    if_false = self.instance(if_false, key[2])
                    if_true = self.instance(if_true, key[2])
                else:  # a class's two system vertices
                    atom, (if_false, if_true) = None, self.leaves(key[1], key[2], key[3], 2)
                fv, tv = add(if_false), add(if_true)
                self.tests[head] = (atom, fv, tv)
                out = [fv, tv]
            succs.append(out)
            head += 1
        self.keys, self.index = keys, index
        return self._arena(keys, succs)

    def _arena(self, keys: list, succs: list) -> Arena:
        owners = bytes(0 if k[0] == "sys" else 1 for k in keys)
        names, labels = [], []
        empty: frozenset[str] = frozenset()
        for v, k in enumerate(keys):
            if k[0] in ("env", "sys"):
                names.append(self.name(k[0], k[1], k[2]))
                labels.append(self.label(k[1], k[2]))
            else:
                names.append(f"doors#{v}({self.g.name(self.base_of[k[2]])})")
                labels.append(empty)
        off, tgt = csr_from_lists(succs)
        return Arena.trusted(owners, off, tgt, names, labels)

    def vertices(self) -> ReducedVertices:
        """The vertex map of the built arena (plain data only: no BDD is kept)."""
        ids = {(k[0], self.xs[k[1]], self.ys[k[2]]): v for v, k in enumerate(self.keys)
               if k[0] in ("env", "sys")}
        read = frozenset(v for v, k in enumerate(self.keys) if k[0] == "env")
        starts = frozenset(self.index[("env", xi, yi)] for xi, yi in self.starts)
        out = ReducedVertices(ids, self.classify_start, self.roots, self.tests, self.hold,
                              self.tatoms | self.hold, read, starts)
        self.abstract.clear()
        self.memo.clear()
        self.supports.clear()
        self.cofactors.clear()
        self.door_classes = None
        return out


def _joins(world: World, a: str, b: str) -> tuple[str, ...] | None:
    """The doors between rooms ``a`` and ``b``; None when a stair joins them (a letter
    then needs none of them open)."""
    if any(b in world.stairs[s].rooms for s in world.room_stairs(a)):
        return None
    return tuple(sorted(d for d in world.room_doors(a) if b in world.doors[d].rooms))
