"""Local game graphs of a world as explicit arenas (the form every local solve uses).

Exits are absorbing sinks; above layer 0 the system may stay (the paper's abstract games
have no self-loops, so a room with every door closed would otherwise be a dead end); every
letter carries the context atom of :mod:`hrspec.hierarchy.specs`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from hrspec.errors import LimitExceededError
from hrspec.hierarchy.specs import context_atom
from hrspec.logic.ast import Formula, atoms_of
from hrspec.world import (
    LoadedSpec,
    World,
    context_of,
    holding_atom,
    local_game,
    open_atom,
    observed_assumption,
)

__all__ = ["TOP", "STAY_ATOM", "Stay", "held_atoms", "local_arena", "local_assumptions"]

TOP = 2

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
            ctx_y = ctx if layer >= TOP else context_of(world, layer, y)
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
