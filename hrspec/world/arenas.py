"""Local game graphs of a world as explicit arenas (the form every local solve uses).

Exits are absorbing sinks; above layer 0 the system may stay (the paper's abstract games
have no self-loops, so a room with every door closed would otherwise be a dead end); every
letter carries the context atom of :mod:`hrspec.hierarchy.specs`.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass

from hrspec.automata.bdd import manager
from hrspec.errors import LimitExceededError
from hrspec.memo import MISSING, IdentityMemo
from hrspec.games.arena import Arena, arena_from_coded_graph, csr_from_lists
from hrspec.hierarchy.specs import context_atom
from hrspec.logic.ast import Formula, Op, atoms_of
from hrspec.world.build import LoadedSpec
from hrspec.world.envclasses import DoorClasses
from hrspec.world.layering import (TOP_LAYER, context_of, layering_of, neighbour_rooms,
                                   observed_assumption, other_room)
from hrspec.world.local_games import WorldLocalGame, local_game, pose_moves
from hrspec.world.model import World, closed_atom, holding_atom, open_atom

__all__ = ["STAY_ATOM", "ACCEPT_ATOM", "Stay", "held_atoms", "local_arena",
           "local_assumptions", "reduced_arena", "accept_dba", "ExplicitVertices",
           "ReducedVertices", "explicit_moves", "GAMES", "AUTO_EXPLICIT_MOVES", "marked_arena",
           "assumed_doors", "MarkedVertices"]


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


def local_arena(world: World, layer: int, ctx: str, max_vertices: int = 1_000_000,
                max_env_moves: int = MAX_ENV_MOVES, held: frozenset[str] | None = None,
                stays: bool = False) -> tuple[Arena, dict, WorldLocalGame]:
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
    key = (layer, ctx, max_vertices, max_env_moves, held, stays)
    arenas = layering_of(world).arenas  # built once per world and arguments
    out = arenas.get(key)
    if out is None:
        out = arenas[key] = _local_arena(world, layer, ctx, max_vertices, max_env_moves, held,
                                         stays)
    return out


def _local_arena(world: World, layer: int, ctx: str, max_vertices: int, max_env_moves: int,
                 held: frozenset[str] | None, stays: bool) -> tuple[Arena, dict, WorldLocalGame]:
    """:func:`local_arena`, built."""
    g = local_game(world, layer, ctx)
    _check_env_moves(g, max_env_moves)
    codes = _Codes(g)
    env_moves, sys_moves = _explicit_moves(g, codes, stays)
    label, name = _explicit_letters(g, codes)
    starts = [y for y in g.inside
              if held is None or layer > 0 or g.held_atoms(frozenset(), y) == held]
    if layer == 0:  # a room's env states are the same at every pose: every door state
        xcodes = [codes.x_of(x) for x in g.env_states()] if starts else []
        initial = [(xc, yc) for yc in map(codes.y_of, starts) for xc in xcodes]
    else:
        initial = [(codes.x_of(x), codes.y_of(y)) for y in starts for x in g.env_states_at(y)
                   if held is None or g.held_atoms(x, y) == held]
    arena, coded = arena_from_coded_graph(initial, env_moves, sys_moves, label, name,
                                          dead_ends="loop", max_vertices=max_vertices)
    xs, ys = codes.xs, codes.ys
    ids = {(kind, xs[xi], ys[yi]): v for v, (kind, xi, yi) in enumerate(coded)}
    return arena, ids, g


def _check_env_moves(g: WorldLocalGame, max_env_moves: int) -> None:
    """LimitExceededError when the environment's moves of ``g`` exceed ``max_env_moves``."""
    counts = g.env_move_counts()
    bound = sum(a * b for a, b in counts)
    if bound > max_env_moves:
        raise LimitExceededError(
            f"local game of {g.context} (layer {g.layer}) needs about {bound:,} environment "
            f"moves (up to {max(a for a, _ in counts):,} env states with up to "
            f"{max(b for _, b in counts):,} moves each, at {len(g.inside)} inside states; "
            f"limit {max_env_moves:,}): split the context into smaller ones or give it fewer "
            f"doors")


class _Codes:
    """Env and system states numbered as they appear: an arena built over the numbers has
    vertex keys that hash and compare as ints (a pose's hash and == are Python calls)."""

    __slots__ = ("g", "xs", "xcode", "ys", "ycode", "base_of", "exit_at")

    def __init__(self, g: WorldLocalGame) -> None:
        self.g = g
        self.xs: list = []
        self.xcode: dict = {}
        self.ys: list = []
        self.ycode: dict = {}
        self.base_of: list = []  # the state itself, or the state a Stay copies
        self.exit_at: list[bool] = []

    def x_of(self, x: Hashable) -> int:
        """The number of env state ``x``."""
        c = self.xcode.get(x)
        if c is None:
            c = self.xcode[x] = len(self.xs)
            self.xs.append(x)
        return c

    def y_of(self, y: Hashable) -> int:
        """The number of system state ``y`` (a state or its :class:`Stay` copy)."""
        c = self.ycode.get(y)
        if c is None:
            c = self.ycode[y] = len(self.ys)
            self.ys.append(y)
            self.base_of.append(y.state if isinstance(y, Stay) else y)
            self.exit_at.append(self.g.is_exit(self.base_of[c]))
        return c


def _explicit_moves(g: WorldLocalGame, codes: _Codes, stays: bool) -> tuple[Callable, Callable]:
    """The coded move functions ``(env_moves, sys_moves)`` of :func:`local_arena`."""
    xs, base_of, exit_at = codes.xs, codes.base_of, codes.exit_at
    x_of, y_of = codes.x_of, codes.y_of
    held_env = frozenset(a for a in g.env_atoms if a.startswith("holding_"))
    reads = _move_reads(g)
    reads_at: dict[int, frozenset[str]] = {}  # per coded state
    waits = g.layer > 0
    env_memo: dict = {}
    sys_memo: dict = {}

    def env_moves(xi: int, yi: int) -> tuple[int, ...]:
        if exit_at[yi]:
            return (xi,)
        x = xs[xi]
        key = (x & held_env, yi)  # env moves read the held items only
        out = env_memo.get(key)
        if out is None:
            out = env_memo[key] = tuple(x_of(x2) for x2 in g.env_moves(x, base_of[yi]))
        return out

    def sys_moves(xi: int, yi: int) -> tuple[int, ...]:
        if exit_at[yi]:
            return ()
        r = reads_at.get(yi)
        if r is None:
            r = reads_at[yi] = reads(base_of[yi])
        key = (xs[xi] & r, yi)  # the doors the system may pass from y
        out = sys_memo.get(key)
        if out is None:
            y = base_of[yi]
            out = tuple(y_of(y2) for y2 in g.sys_moves(key[0], y))
            stay = y_of(Stay(y)) if stays else y_of(y)
            if waits and stay not in out:
                out += (stay,)
            sys_memo[key] = out
        return out

    return env_moves, sys_moves


def _explicit_letters(g: WorldLocalGame, codes: _Codes) -> tuple[Callable, Callable]:
    """The coded ``(label, name)`` functions of :func:`local_arena`."""
    xs, ys, base_of = codes.xs, codes.ys, codes.base_of
    base_memo: dict = {}
    x_names: dict = {}
    y_names: dict = {}

    def label(xi: int, yi: int) -> frozenset[str]:
        base = base_memo.get(yi)
        if base is None:
            base = base_memo[yi] = _base_label(g, base_of[yi], ys[yi])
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

    return label, name


def _base_label(g: WorldLocalGame, y: Hashable, coded: Hashable) -> frozenset[str]:
    """The atoms of a letter at ``y`` besides its env state: y's place, the context atom of
    y's context, and :data:`STAY_ATOM` when ``coded`` is a stay copy of ``y``."""
    ctx_y = g.context if g.layer >= TOP_LAYER else context_of(g.world, g.layer, y)  # type: ignore[arg-type]
    base = g.label(frozenset(), y) | {context_atom(ctx_y)}  # type: ignore[arg-type]
    return base | {STAY_ATOM} if y is not coded else base


def _move_reads(g: WorldLocalGame) -> Callable[[Hashable], frozenset[str]]:
    """``reads(y)``: the env atoms the system's moves from ``y`` depend on (the open doors
    it may pass), memoised per state."""
    memo: dict = {}

    def reads(y: Hashable) -> frozenset[str]:
        out = memo.get(y)
        if out is None:
            out = memo[y] = g.door_reads(y)  # type: ignore[arg-type]
        return out

    return reads


@functools.lru_cache(maxsize=65536)
def _atoms(formula: Formula) -> frozenset[str]:
    return atoms_of(formula)


def held_atoms(layer: int, x: frozenset[str], y: Hashable) -> frozenset[str]:
    """The ``holding_*`` atoms of the letter (x, y) of a layer-``layer`` local game: the
    pose's items at layer 0, the observed ``holding_*`` env atoms above."""
    if layer == 0:
        return frozenset(holding_atom(i) for i in y.held)  # type: ignore[attr-defined]
    return frozenset(a for a in x if a.startswith("holding_"))


def local_assumptions(spec: LoadedSpec, layer: int, ctx: str) -> tuple[Formula, ...]:
    """The assumption conjuncts over the context's own variables (split by locality); on a
    floor (layer 1) read on observed doors (:func:`hrspec.world.observed_assumption`).
    The last 256 are kept (:meth:`hrspec.world.compiled.CompiledSpec.local_assumptions`
    keeps them per context too)."""
    key = (id(spec), layer, ctx)
    hit = _LOCAL_ASSUMPTIONS.get(key, (spec,))
    if hit is not MISSING:
        return hit
    local_vars = set(local_game(spec.world, layer, ctx).env_atoms)
    own = (c for c in spec.assumption_conjuncts if _atoms(c) <= local_vars)
    out = tuple(_observed(c) if layer == 1 else c for c in own)
    _LOCAL_ASSUMPTIONS.put(key, (spec,), out)
    return out


#: The last results of :func:`local_assumptions` (a problem and the congruences both ask).
_LOCAL_ASSUMPTIONS = IdentityMemo(256)


@functools.lru_cache(maxsize=65536)
def _observed(formula: Formula) -> Formula:
    return observed_assumption(formula)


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


class MarkedVertices(ReducedVertices):
    """The vertex map of a marked arena (:func:`marked_arena`), with ``marks`` (per
    vertex, the conjuncts it meets), ``k`` (the number of conjuncts) and ``alone`` (whether
    the environment meets them alone from every vertex, :meth:`_Marked.alone`)."""

    __slots__ = ("marks", "k", "alone")

    def __init__(self, base: ReducedVertices, marks: tuple[frozenset[int], ...], k: int,
                 alone: bool) -> None:
        ReducedVertices.__init__(self, base.ids, base._start, base._roots, base._tests,
                                 base._hold, base._keep, base.read, base.starts)  # type: ignore[arg-type]
        self.marks, self.k, self.alone = marks, k, alone


#: :data:`GAMES` ``"auto"`` solves a local game explicitly up to this many environment moves
#: (:func:`explicit_moves`), where the explicit arena is the smaller one.
AUTO_EXPLICIT_MOVES = 20_000

#: How local games of layers 0 and 1 are built: ``"explicit"`` (:func:`local_arena`),
#: ``"reduced"`` (:func:`reduced_arena`), ``"marked"`` (:func:`marked_arena` where the
#: assumption is ``G F`` of doors, else reduced) or ``"auto"`` (explicit when small, else
#: marked where it applies, else reduced).
GAMES = ("auto", "explicit", "reduced", "marked")


def explicit_moves(world: World, layer: int, ctx: str) -> int:
    """About how many environment moves the explicit arena of G^layer_ctx has (inside
    states × env states × env moves, counted without building them)."""
    return local_game(world, layer, ctx).explicit_env_moves()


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
    if layer not in _REDUCED:
        raise ValueError(f"reduced arenas are built for layers 0 and 1, not {layer}")
    b = _REDUCED[layer](world, ctx, dba, task_atoms, held)
    arena = b.build(stays, max_vertices)
    return arena, b.vertices(), b.g


def _ranked(targets: tuple) -> tuple[tuple, tuple[int, ...]]:
    """``((rank, guard), ...)`` and ``(target, ...)``: ``targets`` = ``((target, guard),
    ...)`` with each target named by its position (a diagram over the ranks serves every
    DBA state whose guards agree up to the targets they name)."""
    return (tuple((i, f) for i, (_, f) in enumerate(targets)),
            tuple(t for t, _ in targets))


class _Reduced(_Codes):
    """The move, label and start functions of :func:`reduced_arena` (over coded states);
    :class:`_ReducedRoom` and :class:`_ReducedFloor` are its layers."""

    layer = 0
    observed = False  # door variables are closed_d (a floor observes its doors)

    def __init__(self, world: World, ctx: str, dba, task_atoms: frozenset[str],
                 held: frozenset[str] | None) -> None:
        self.world, self.ctx, self.dba, self.held = world, ctx, dba, held
        g = local_game(world, self.layer, ctx)
        _Codes.__init__(self, g)
        env = frozenset(g.env_atoms)
        self.hold = frozenset(a for a in env if a.startswith("holding_"))
        self.tatoms = (frozenset(task_atoms) & env) - self.hold
        self.tdoors = frozenset(d for d in world.doors
                                if open_atom(d) in self.tatoms or closed_atom(d) in self.tatoms)
        self.init = dba.initial if dba is not None else 0
        self.accepting = dba.accepting if dba is not None else frozenset()
        self.memo: dict = {}
        self.abstract: dict = {}
        self.group_memo: dict = {}
        self.door_memo: dict = {}
        self.leaf_memo: dict = {}
        self.door_atoms: dict = {}
        self.supports: dict = {}
        self.cofactors: dict = {}
        self.anodes: list = []
        self.door_classes = DoorClasses(dba, self.observed)
        self.open_of = {d: open_atom(d) for d in world.doors}
        self.closed_of = {d: closed_atom(d) for d in world.doors}
        self.reads = _move_reads(g)
        self.starts: list = []

    # -- doors ---------------------------------------------------------------------
    def doors(self, y) -> tuple[str, ...]:
        """The doors an environment move at ``y`` sets."""
        room = self._room(y)
        out = self.door_memo.get(room)
        if out is None:
            out = self.door_memo[room] = tuple(sorted(self.world.room_doors(room)))
        return out

    def _room(self, y) -> str:
        """The room whose doors an environment move at ``y`` sets."""
        raise NotImplementedError

    def groups(self, y) -> tuple[tuple[str, ...], ...]:
        """The door groups whose 'one of them is open' the system's moves and the task
        read at ``y``: the doors at the cell, or per neighbouring room the doors into it."""
        out = self.group_memo.get(y)
        if out is None:
            out = self.group_memo[y] = self._groups(y)
        return out

    def _groups(self, y) -> tuple[tuple[str, ...], ...]:
        raise NotImplementedError

    def config(self, doors: Sequence[str], opened: frozenset[str]) -> frozenset[str]:
        """The env atoms of the doors with ``opened`` open."""
        raise NotImplementedError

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
        """The held sets after an environment move at ``y``."""
        raise NotImplementedError

    def sys_moves(self, stays: bool):
        g, layer = self.g, self.layer
        memo: dict = {}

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

    def label(self, xi: int, yi: int) -> frozenset[str]:
        key = ("label", yi)
        base = self.memo.get(key)
        if base is None:
            base = self.memo[key] = _base_label(self.g, self.base_of[yi], self.ys[yi])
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
        for y, doors, rest, require in self.start_letters(stays):
            groups = tuple((d,) for d in sorted(self.tdoors & set(doors)))
            for (t, _), reps in self.classes(self.init, doors, groups, rest, require).items():
                x = (t, (reps[0] & self.tatoms) | rest, 0)
                out[(self.x_of(x), self.y_of(y))] = None
        self.starts = list(out)
        return self.starts

    def start_letters(self, stays: bool) -> list[tuple]:
        """``(y, doors, rest, require)`` of the letters the starts are the classes of."""
        raise NotImplementedError

    def classify_start(self, x: frozenset[str]):
        """The environment state of a start vertex whose letter's env part is ``x``."""
        t = self.dba.step(self.init, x) if self.dba is not None else 0
        return (t, x & (self.tatoms | self.hold), 0)

    # -- the door diagrams ---------------------------------------------------------
    def root(self, p: int, by: int, rest: frozenset[str]):
        """The vertex key of the diagram of the environment's moves from DBA state ``p`` at
        the state coded ``by`` that lead to held set ``rest``."""
        y = self.base_of[by]
        doors, groups = self.doors(y), self.groups(y)
        key = ("root", p, doors, groups, rest)
        found = self.memo.get(key)
        if found is None:
            dc = self.door_classes
            targets = dc.targets(p, doors, rest)
            # the diagram is built over the targets' ranks, shared by DBA states whose
            # guards on these doors agree up to the target they name
            ranked, tmap = _ranked(targets)
            rkey = ("ranked", ranked, doors, groups, rest)
            ref = self.memo.get(rkey)
            if ref is None:
                ref = self.memo[rkey] = self.node_of((ranked, dc.cells(groups)), 0, False,
                                                     doors, rest)
            found = self.memo[key] = (ref, tmap)
        return self.instance(found[0], by, found[1])

    def node_of(self, res: tuple, i: int, skipped: bool, doors: tuple[str, ...],
                rest: frozenset[str]) -> tuple:
        """The diagram node of ``res`` from door ``i`` on, as ``("node", id)`` (a choice of
        the first door ``res`` depends on) or ``("leaf", class, n, rest)``: the class's
        system vertex (``n`` = 1) or a choice of its two system vertices (``n`` = 2: the
        path stands for several door states, as a door was left free). ``res`` is two
        partitions of the door states left: by DBA target and by signature (a class is one
        part of each), the targets named by their ranks (:func:`_ranked`); a node's children
        are ``(child, ranks)``: the child's diagram and its ranks' ranks here."""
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
            aid = self.abstract[key] = len(self.anodes)
            self.anodes.append(None)
            children = []
            for value in (False, True):
                ranked, ranks = _ranked(self._cofactor(res[0], a, value))
                cells = self._cofactor(res[1], a, value)
                children.append((self.node_of((ranked, cells), j + 1, skipped, doors, rest),
                                 ranks))
            self.anodes[aid] = (a, children[0], children[1])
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

    def instance(self, ref: tuple | None, by: int, tmap: tuple[int, ...]):
        """The vertex key of diagram node ``ref`` at the state coded ``by``, its leaves'
        target ranks read as the DBA states ``tmap``."""
        if ref is None:
            return None
        if ref[0] == "node":
            return ("node", ref[1], by, tmap)
        _, (rank, sig), n, rest = ref
        c = (tmap[rank], sig)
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
                atom, if_false, if_true = self.choice(key)
                fv = add(if_false)
                tv = fv if if_true is None else add(if_true)  # None: one successor
                self.tests[head] = (atom, fv, tv)
                out = [fv] if if_true is None else [fv, tv]
            succs.append(out)
            head += 1
        self.keys, self.index = keys, index
        return self._arena(keys, succs)

    def choice(self, key: tuple) -> tuple:
        """``(atom, if_false, if_true)`` of a diagram vertex: the BDD variable it chooses
        (None: a choice of two system vertices, or of none when ``if_true`` is None) and its
        successors' keys."""
        if key[0] == "node":  # a choice of the door of BDD variable atom
            atom, (if_false, lo), (if_true, hi) = self.anodes[key[1]]
            tmap = key[3]
            return (atom, self.instance(if_false, key[2], tuple(tmap[r] for r in lo)),
                    self.instance(if_true, key[2], tuple(tmap[r] for r in hi)))
        return (None, *self.leaves(key[1], key[2], key[3], 2))  # a class's two system vertices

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
        self.door_classes = DoorClasses(None, self.observed)  # no BDD kept
        return out


class _ReducedRoom(_Reduced):
    """:class:`_Reduced` of a room game: an environment move sets the room's doors."""

    layer = 0
    observed = False

    def _room(self, y) -> str:
        return self.ctx

    def _groups(self, y) -> tuple[tuple[str, ...], ...]:
        own = set(self.world.doors_at(y.cell)) & set(self.doors(y))
        return tuple((d,) for d in sorted(own | (self.tdoors & set(self.doors(y)))))

    def config(self, doors: Sequence[str], opened: frozenset[str]) -> frozenset[str]:
        """The ``open_*`` atoms of the doors in ``opened``."""
        op = self.open_of
        return frozenset(op[d] for d in opened)

    def rests(self, y, held_now: frozenset[str]) -> list[frozenset[str]]:
        """The held sets after an environment move: none (a pose holds its items)."""
        return [frozenset()]

    def start_letters(self, stays: bool) -> list[tuple]:
        """Every door state at every pose reachable from the starts."""
        g, held = self.g, self.held
        todo = [y for y in g.inside if held is None or g.held_atoms(frozenset(), y) == held]
        seen = dict.fromkeys(todo)
        every = frozenset(g.env_atoms)
        while todo:
            y = todo.pop()
            for y2 in pose_moves(self.world, every, y):  # type: ignore[arg-type]
                if y2 not in seen and g.is_inside(y2):
                    seen[y2] = None
                    todo.append(y2)
        doors = self.doors(None)
        return [(y, doors, frozenset(), None) for y in seen]


class _ReducedFloor(_Reduced):
    """:class:`_Reduced` of a floor game: an environment move sets the doors of the robot's
    room, observed (each ``open_d`` or ``closed_d``), and may pick up the room's items."""

    layer = 1
    observed = True

    def _room(self, y) -> str:
        return str(y)

    def _groups(self, y) -> tuple[tuple[str, ...], ...]:
        w, doors = self.world, self.doors(y)
        by_room: dict[str, list[str]] = {}
        for d in doors:
            by_room.setdefault(other_room(w.doors[d].rooms, str(y)), []).append(d)
        out = [tuple(v) for _, v in sorted(by_room.items())]
        out += [(d,) for d in sorted(self.tdoors & set(doors))]
        return tuple(out)

    def config(self, doors: Sequence[str], opened: frozenset[str]) -> frozenset[str]:
        """``open_d`` for the doors in ``opened``, ``closed_d`` for the others."""
        op, cl = self.open_of, self.closed_of
        return frozenset(op[d] if d in opened else cl[d] for d in doors)

    def rests(self, y, held_now: frozenset[str]) -> list[frozenset[str]]:
        """The held sets after an environment move at ``y``: items of the room may be
        picked up."""
        new = sorted(holding_atom(i) for i in self.world.room_items(str(y))
                     if holding_atom(i) not in held_now)
        return [held_now | frozenset(c) for k in range(len(new) + 1)
                for c in itertools.combinations(new, k)]

    def _sources(self, room: str) -> list[tuple[tuple[str, ...], tuple[str, ...] | None]]:
        """``(doors, require)`` of the observations a letter at ``room`` may carry
        (:meth:`hrspec.world.local_games.FloorGame.env_states_at`)."""
        w = self.world
        out: list[tuple[tuple[str, ...], tuple[str, ...] | None]] = [(self.doors(room), None)]
        for r in neighbour_rooms(w, room):
            if w.floor_of_room(r) != w.floor_of_room(room):
                out.append(((), None))
            else:
                out.append((self.doors(r), _joins(w, r, room)))
        return out

    def start_letters(self, stays: bool) -> list[tuple]:
        """The initial letters, and every letter a move into an inside room reads from a
        reachable (room, held set)."""
        g, hold = self.g, sorted(self.hold)
        firsts = ([frozenset(c) for k in range(len(hold) + 1)
                   for c in itertools.combinations(hold, k)]
                  if self.held is None else [self.held])
        letters = [(y, d, r, req) for y in g.inside for r in firsts
                   for d, req in self._sources(str(y))]
        todo = [(str(y), r) for y in g.inside for r in firsts]
        seen = set(todo)
        while todo:
            y, r = todo.pop()
            doors = self.doors(y)
            every = frozenset(open_atom(d) for d in doors)
            for r2 in self.rests(y, r):
                nxt: list[tuple[str, tuple[str, ...] | None]] = [
                    (str(y2), _joins(self.world, y, str(y2))) for y2 in g.sys_moves(every, y)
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


_REDUCED: dict[int, type[_Reduced]] = {0: _ReducedRoom, 1: _ReducedFloor}


# --------------------------------------------------------------------------- marked arenas


class _Marked(_Reduced):
    """:class:`_Reduced` without the assumption automaton: every door of an environment move
    is chosen (the path is one door state), and the branch that opens an assumed door passes
    a vertex marked with its conjunct (:func:`marked_arena`)."""

    def __init__(self, world: World, ctx: str, assumed: tuple[str, ...],
                 task_atoms: frozenset[str], held: frozenset[str] | None) -> None:
        _Reduced.__init__(self, world, ctx, None, task_atoms, held)
        self.assumed = {d: i for i, d in enumerate(assumed)}

    def root(self, p: int, by: int, rest: frozenset[str]):
        y = self.base_of[by]
        doors, groups = self.doors(y), self.groups(y)
        key = ("marked", doors, groups, rest)
        ref = self.memo.get(key)
        if ref is None:
            ref = self.memo[key] = self.mnode_of(self.door_classes.cells(groups), 0, doors, rest)
        return self.minstance(ref, by)

    def mnode_of(self, cells: tuple, i: int, doors: tuple[str, ...], rest: frozenset[str]
                 ) -> tuple:
        """The diagram node choosing door ``i`` on, as ``("mnode", id)``, or ``("mleaf",
        signature, rest)`` after the last door; ``cells`` are the signatures' door states
        left (:meth:`~hrspec.world.envclasses.DoorClasses.cells`)."""
        if i == len(doors):
            if len(cells) != 1:  # pragma: no cover - the cells partition the door states
                raise RuntimeError("door diagram: signatures overlap")
            return ("mleaf", cells[0][0], rest)
        key = ("marked", cells, i, doors, rest)
        aid = self.abstract.get(key)
        if aid is None:
            atom = self.atoms_of(doors)[i]
            kids = [self.mnode_of(self._cofactor(cells, atom, v), i + 1, doors, rest)
                    for v in (False, True)]
            aid = self.abstract[key] = len(self.anodes)
            self.anodes.append((atom, kids[0], kids[1], doors[i]))
        return ("mnode", aid)

    def minstance(self, ref: tuple, by: int) -> tuple:
        """The vertex key of diagram node ``ref`` at the state coded ``by``."""
        if ref[0] == "mnode":
            return ("mnode", ref[1], by)
        return self.leaves((0, ref[1]), by, ref[2], 1)[0]

    def choice(self, key: tuple) -> tuple:
        if key[0] == "mark":
            return (None, key[3], None)
        atom, if_false, if_true, door = self.anodes[key[1]]
        kids = [self.minstance(if_false, key[2]), self.minstance(if_true, key[2])]
        if door in self.assumed:  # the branch that opens the door passes its mark
            opens = 0 if self.observed else 1
            kids[opens] = ("mark", door, key[2], kids[opens])
        return (atom, kids[0], kids[1])

    def alone(self, arena: Arena, marks: tuple[frozenset[int], ...]) -> bool:
        """Whether the environment meets every conjunct alone from every vertex of the built
        ``arena``: every system vertex off an exit moves to environment vertices only, and
        each environment move's path that opens every door passes (with the system vertex
        it ends at) the marks of every conjunct."""
        every = frozenset(self.assumed.values())
        keys, tests, opens = self.keys, self.tests, 0 if self.observed else 1
        owner = arena.owner
        covers: dict[int, bool] = {}
        for v, key in enumerate(keys):
            if self.exit_at[key[2]] or key[0] not in ("env", "sys"):
                continue
            if key[0] == "sys":
                if any(keys[w][0] != "env" for w in arena.successors(v)):
                    return False
                continue
            for w in arena.successors(v):
                found = covers.get(w)
                if found is None:
                    met, u = set(marks[w]), w
                    while owner[u] != 0:
                        u = tests[u][1 + opens] if tests[u][0] is not None else tests[u][1]
                        met |= marks[u]
                    found = covers[w] = met >= every
                if not found:
                    return False
        return True

    def marks(self) -> tuple[frozenset[int], ...]:
        """Per vertex of the built arena, the conjuncts (indices into the assumed doors) it
        meets: a mark vertex its door's; at a floor a system vertex those of the doors of
        other rooms (unobserved, so not closed)."""
        every = frozenset(self.assumed.values())
        outside: dict = {}
        out = []
        for k in self.keys:
            if k[0] == "mark":
                out.append(frozenset((self.assumed[k[1]],)))
            elif k[0] == "sys" and self.observed:
                found = outside.get(k[2])
                if found is None:
                    here = {self.assumed[d] for d in self.doors(self.base_of[k[2]])
                            if d in self.assumed}
                    found = outside[k[2]] = every - here
                out.append(found)
            else:
                out.append(frozenset())
        return tuple(out)


class _MarkedRoom(_Marked, _ReducedRoom):
    """:class:`_Marked` of a room game."""


class _MarkedFloor(_Marked, _ReducedFloor):
    """:class:`_Marked` of a floor game."""


_MARKED: dict[int, type[_Marked]] = {0: _MarkedRoom, 1: _MarkedFloor}


def assumed_doors(world: World, layer: int, conjuncts: Sequence[Formula]
                  ) -> tuple[str, ...] | None:
    """The doors ``d`` of conjuncts that are all ``G F open(d)`` (at layer 1 as
    :func:`~hrspec.world.observed_assumption` reads them, ``G F !closed_d``), sorted; None
    when some conjunct has another shape (or there is none)."""
    out = set()
    for c in conjuncts:
        inner = c.args[0].args[0] if (c.op is Op.ALWAYS and c.args[0].op is Op.EVENTUALLY) \
            else None
        if inner is None:
            return None
        if layer == 0 and inner.op is Op.ATOM and str(inner.name).startswith("open_"):
            door = str(inner.name)[len("open_"):]
        elif (layer == 1 and inner.op is Op.NOT and inner.args[0].op is Op.ATOM
              and str(inner.args[0].name).startswith("closed_")):
            door = str(inner.args[0].name)[len("closed_"):]
        else:
            return None
        if door not in world.doors:
            return None
        out.add(door)
    return tuple(sorted(out)) or None


def marked_arena(world: World, layer: int, ctx: str, assumed: Sequence[str],
                 task_atoms: frozenset[str], *, max_vertices: int = 1_000_000,
                 held: frozenset[str] | None = None, stays: bool = False):
    """``(arena, vertices, g)``: the local game of :func:`local_arena` (layers 0 and
    1) under the assumption ``∧_{d ∈ assumed} G F open(d)`` (on a floor ``G F !closed_d``)
    with the environment's moves taken one door at a time and no automaton state.

    An environment move is a path of unread environment vertices that choose every door of
    the move in turn (its vertices shared by the moves at the same robot state); it ends at
    the system's vertex of the door state's signature (what the system's moves and the task
    read, :mod:`hrspec.world.envclasses`), and the branch that opens door ``assumed[i]``
    passes a vertex whose entry in ``vertices.marks`` is ``{i}``; at a floor the system vertices also
    carry the conjuncts of the doors of other rooms. Each path is one door state, so plays
    of this arena and of the explicit one correspond one to one, with the same task letters
    and with ``G F`` of conjunct ``i`` holding iff the play visits marks ``i`` infinitely
    often: solved with :func:`hrspec.solver.aa_genbuchi.solve_aa_genbuchi`, it gives the
    explicit arena's values, AA-winning region and AA-winning strategies.
    """
    if layer not in _MARKED:
        raise ValueError(f"marked arenas are built for layers 0 and 1, not {layer}")
    b = _MARKED[layer](world, ctx, tuple(assumed), task_atoms, held)
    arena = b.build(stays, max_vertices)
    marks = b.marks()
    alone = b.alone(arena, marks)
    return arena, MarkedVertices(b.vertices(), marks, len(b.assumed), alone), b.g


def _joins(world: World, a: str, b: str) -> tuple[str, ...] | None:
    """The doors between rooms ``a`` and ``b``; None when a stair joins them (a letter
    then needs none of them open)."""
    if any(b in world.stairs[s].rooms for s in world.room_stairs(a)):
        return None
    return tuple(sorted(d for d in world.room_doors(a) if b in world.doors[d].rooms))
