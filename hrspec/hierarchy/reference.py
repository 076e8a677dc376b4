"""Reference construction of abstract and local game graphs from a small explicit flat game.

This is the generic, exhaustive construction of the paper's Defs. ``def:Gl`` and ``def:Gly``
for a finite layer-0 game graph G = (X, Y, δe, δs) and a :class:`~hrspec.hierarchy.plays.Layering`.
It is meant for tests and small examples: worlds build their local games lazily
(:mod:`hrspec.world.local_games`) and are checked against this module.

* :func:`abstract_game_graph` — G^l (``equ:Gl:TrE``, ``equ:Gl:TrS``); :func:`abstract_game_graphs`
  gives G^0 … G^L;
* :func:`graph_post` — Post^{l+1}(ν) read off G^{l+1};
* :func:`inside_states`, :func:`exit_states` — Y↓(ν) (``equ:Gly:Yli``) and Y↑(ν) (``equ:Yla``,
  read with Post^{l+1});
* :func:`local_game_graph` — G^l_ν with its restriction map r^l_ν (Def. ``def:Gly``);
* :func:`is_play` — membership in the plays of a game graph (``equ:playp_def:b``);
* :func:`truly_local` — Assumption ``ass:Xbinlnu``.

Two readings of the paper are made explicit by keyword arguments:

``trigger_starts`` (default ``True``)
    Def. ``def:Gl`` quantifies over plays π and reads π^l from time 0, where the abstract
    environment is α_e^{l↑}(x(0), y(0)). A projected play, however, sits at a triggering
    instant κ^l(m) > 0 where it reads α_e^{l↑}(x(κ), y(κ−1)). Proposition ``prop:Play-l``
    (via the suffix argument in the proof of Lemma ``lem:playGl``) needs the transitions
    out of those letters too, so by default plays are also explored from every triggering
    instant (a layer-0 step that changes y^l), with the abstract environment of that
    instant. ``False`` gives the literal reading (time-0 starts only).
``literal_exits`` (default ``False``)
    (``equ:Yla``) asks for ``y' ∈ δs^l(x, y)`` with ``x ∈ X^l_ν``, i.e. a *restricted*
    environment state fed to the unrestricted δs^l. Proposition ``prop:playGly_simple``
    then needs Assumption ``ass:Xbinlnu``. By default x ranges over X^l (whose
    restrictions are X^l_ν), which agrees with the literal reading under that assumption
    and makes the proposition hold without it; ``True`` gives the literal reading
    (x ∈ X^l_ν ∩ X^l).

Plays of G^l are explored up to the next change of y^l (and forever if there is none: an
environment move seen while y^l never changes again is still a transition of δe^l).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from hrspec.errors import LimitExceededError
from hrspec.hierarchy.plays import Layering, alpha_e_up, alpha_s_up

__all__ = [
    "GameGraph",
    "ExplicitGameGraph",
    "LocalGameGraph",
    "explicit_game",
    "game_from_functions",
    "abstract_game_graph",
    "abstract_game_graphs",
    "graph_post",
    "inside_states",
    "exit_states",
    "local_game_graph",
    "local_game_graphs",
    "is_play",
    "truly_local",
    "DEFAULT_MAX_STATES",
]

DEFAULT_MAX_STATES = 200_000

Moves = Mapping[tuple[Hashable, Hashable], frozenset]


class GameGraph(Protocol):
    """A finite game graph G = (X, Y, δe, δs) given by its states and move functions."""

    @property
    def env_states(self) -> Sequence[Hashable]:
        """X."""

    @property
    def sys_states(self) -> Sequence[Hashable]:
        """Y."""

    def env_moves(self, x: Hashable, y: Hashable) -> Iterable[Hashable]:
        """δe(x, y) ⊆ X."""

    def sys_moves(self, x_new: Hashable, y: Hashable) -> Iterable[Hashable]:
        """δs(x', y) ⊆ Y."""


def _freeze_moves(moves: Mapping, name: str) -> dict[tuple[Hashable, Hashable], frozenset]:
    out = {}
    for key, targets in moves.items():
        if not (isinstance(key, tuple) and len(key) == 2):
            raise ValueError(f"{name}: keys must be (x, y) pairs, got {key!r}")
        frozen = frozenset(targets)
        if frozen:
            out[key] = frozen
    return out


@dataclass(frozen=True, slots=True)
class ExplicitGameGraph:
    """A finite game graph with its transition maps as dictionaries.

    Parameters
    ----------
    env_states : tuple
        X, distinct hashable states.
    sys_states : tuple
        Y, distinct hashable states.
    delta_e : mapping (x, y) -> frozenset
        δe; pairs not in the mapping have no move. Targets must lie in X.
    delta_s : mapping (x', y) -> frozenset
        δs (x' is the environment state just chosen); targets must lie in Y.

    Notes
    -----
    The paper assumes flat game graphs to be serial; abstract and local game graphs need
    not be (exits of local games have no moves), so seriality is not required here; see
    :attr:`is_serial`.
    """

    env_states: tuple
    sys_states: tuple
    delta_e: Mapping[tuple[Hashable, Hashable], frozenset]
    delta_s: Mapping[tuple[Hashable, Hashable], frozenset]
    _x: frozenset = field(init=False, repr=False, compare=False)
    _y: frozenset = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        xs, ys = frozenset(self.env_states), frozenset(self.sys_states)
        if len(xs) != len(self.env_states) or len(ys) != len(self.sys_states):
            raise ValueError("env_states and sys_states must be distinct")
        d_e = _freeze_moves(self.delta_e, "delta_e")
        d_s = _freeze_moves(self.delta_s, "delta_s")
        for name, moves, targets in (("delta_e", d_e, xs), ("delta_s", d_s, ys)):
            for (x, y), out in moves.items():
                if x not in xs or y not in ys:
                    raise ValueError(f"{name}: ({x!r}, {y!r}) is not in X × Y")
                bad = out - targets
                if bad:
                    raise ValueError(f"{name}({x!r}, {y!r}) leaves the state set: {sorted(map(repr, bad))}")
        object.__setattr__(self, "delta_e", d_e)
        object.__setattr__(self, "delta_s", d_s)
        object.__setattr__(self, "_x", xs)
        object.__setattr__(self, "_y", ys)

    def env_moves(self, x: Hashable, y: Hashable) -> frozenset:
        """δe(x, y) (empty outside the domain)."""
        return self.delta_e.get((x, y), frozenset())

    def sys_moves(self, x_new: Hashable, y: Hashable) -> frozenset:
        """δs(x', y) (empty outside the domain)."""
        return self.delta_s.get((x_new, y), frozenset())

    def has_env_state(self, x: Hashable) -> bool:
        """x ∈ X."""
        return x in self._x

    def has_sys_state(self, y: Hashable) -> bool:
        """y ∈ Y."""
        return y in self._y

    @property
    def is_serial(self) -> bool:
        """Whether δe and δs map every pair of X × Y to a non-empty set."""
        n = len(self.env_states) * len(self.sys_states)
        return len(self.delta_e) == n and len(self.delta_s) == n


@dataclass(frozen=True, slots=True)
class LocalGameGraph:
    """A local game graph G^l_ν (Def. ``def:Gly``) with its restriction map.

    Parameters
    ----------
    layer : int
        l.
    context : hashable or None
        ν ∈ Y^{l+1}; ``None`` at the top layer, where the local game is G^L itself.
    graph : ExplicitGameGraph
        (X^l_ν, Y↓(ν) ∪ Y↑(ν), δe^l_ν, δs^l_ν); exits have no moves.
    inside : frozenset
        Y↓(ν).
    exits : frozenset
        Y↑(ν).
    restriction : mapping
        r^l_ν : X^l → X^l_ν.
    """

    layer: int
    context: Hashable
    graph: ExplicitGameGraph
    inside: frozenset
    exits: frozenset
    restriction: Mapping[Hashable, Hashable]

    def __post_init__(self) -> None:
        if self.layer < 0:
            raise ValueError("layer must be >= 0")
        if self.inside & self.exits:
            raise ValueError("inside and exit states must be disjoint")
        if set(self.graph.sys_states) != self.inside | self.exits:
            raise ValueError("the local graph's system states must be inside ∪ exits")
        if set(self.restriction.values()) != set(self.graph.env_states):
            raise ValueError("the restriction map must be onto the local env states")
        for (_, y) in list(self.graph.delta_e) + list(self.graph.delta_s):
            if y in self.exits:
                raise ValueError(f"exit {y!r} has a move; exits of a local game are sinks")

    def restrict(self, x: Hashable) -> Hashable:
        """r^l_ν(x) for x ∈ X^l."""
        return self.restriction[x]

    def env_moves(self, x: Hashable, y: Hashable) -> frozenset:
        """δe^l_ν(x, y)."""
        return self.graph.env_moves(x, y)

    def sys_moves(self, x_new: Hashable, y: Hashable) -> frozenset:
        """δs^l_ν(x', y)."""
        return self.graph.sys_moves(x_new, y)


def _check_size(n: int, max_states: int, what: str) -> None:
    if n > max_states:
        raise LimitExceededError(f"{what}: {n} states, more than max_states={max_states}")


def explicit_game(game: GameGraph, *, max_states: int = DEFAULT_MAX_STATES) -> ExplicitGameGraph:
    """The explicit form of a finite game graph given by move functions.

    Raises
    ------
    LimitExceededError
        If |X| · |Y| exceeds ``max_states``.
    """
    if isinstance(game, ExplicitGameGraph):
        return game
    return game_from_functions(game.env_states, game.sys_states, game.env_moves, game.sys_moves,
                               max_states=max_states)


def game_from_functions(env_states: Iterable[Hashable], sys_states: Iterable[Hashable],
                        env_moves: Callable[[Hashable, Hashable], Iterable[Hashable]],
                        sys_moves: Callable[[Hashable, Hashable], Iterable[Hashable]], *,
                        max_states: int = DEFAULT_MAX_STATES) -> ExplicitGameGraph:
    """The explicit game graph with the given states and move functions δe(x, y), δs(x', y).

    Raises
    ------
    LimitExceededError
        If |X| · |Y| exceeds ``max_states``.
    """
    xs, ys = _ordered(env_states), _ordered(sys_states)
    _check_size(len(xs) * len(ys), max_states, "flat game X × Y")
    d_e = {(x, y): frozenset(env_moves(x, y)) for x in xs for y in ys}
    d_s = {(x, y): frozenset(sys_moves(x, y)) for x in xs for y in ys}
    return ExplicitGameGraph(xs, ys, d_e, d_s)


def _ordered(items: Iterable[Hashable]) -> tuple:
    """Distinct items in first-seen order (deterministic for deterministic inputs)."""
    return tuple(dict.fromkeys(items))


def abstract_game_graph(game: GameGraph, layering: Layering, layer: int, *,
                        trigger_starts: bool = True,
                        max_states: int = DEFAULT_MAX_STATES) -> ExplicitGameGraph:
    """The abstract game graph G^l of Def. ``def:Gl``.

    X^l and Y^l are the images of α_e^{l↑} on X × Y and of α_s^{l↑} on Y. x' ∈ δe^l(x, y)
    iff some play of G, read from a starting instant where its abstract letter is (x, y),
    shows the abstract environment x' at some time in (κ^l(0), κ^l(1)] (``equ:Gl:TrE``);
    y' ∈ δs^l(x, y) iff some play's first change of y^l goes from y to y' with abstract
    environment x at that instant (``equ:Gl:TrS``). ``layer == 0`` gives G itself.

    Parameters
    ----------
    game : GameGraph
        The finite flat game graph G.
    layering : Layering
        Abstraction maps; ``0 <= layer <= layering.top``.
    layer : int
        l.
    trigger_starts : bool
        Also read plays from their triggering instants (see the module docstring).
    max_states : int
        Bound on |X| · |Y| and on the number of search states
        (layer-0 state × abstract environment at the starting instant).

    Raises
    ------
    LimitExceededError
        If a bound is exceeded.
    ValueError
        If ``layer`` is out of range.
    """
    if not 0 <= layer <= layering.top:
        raise ValueError(f"layer must be in [0, {layering.top}], not {layer}")
    flat = explicit_game(game, max_states=max_states)
    if layer == 0:
        return flat
    xs, ys = flat.env_states, flat.sys_states
    a_s = {y: alpha_s_up(layering, layer, y) for y in ys}
    a_e = {(x, y): alpha_e_up(layering, layer, x, y) for x in xs for y in ys}
    d_e, d_s = _abstract_moves(flat, a_s, a_e, layer, trigger_starts, max_states)
    return ExplicitGameGraph(_ordered(a_e.values()), _ordered(a_s.values()),
                             {k: frozenset(v) for k, v in d_e.items()},
                             {k: frozenset(v) for k, v in d_s.items()})


def _abstract_moves(flat: ExplicitGameGraph, a_s: Mapping, a_e: Mapping, layer: int,
                    trigger_starts: bool, max_states: int) -> tuple[dict, dict]:
    """δe^l and δs^l of :func:`abstract_game_graph` as ``{(x, y): set}``: a search over
    (layer-0 x, layer-0 y, abstract env at the starting instant) up to the next change of
    y^l."""
    d_e: dict[tuple, set] = {}
    d_s: dict[tuple, set] = {}
    successors = _successors(flat, a_s, a_e)
    seen: set[tuple] = set()
    stack: list[tuple] = []
    for seed in _seeds(flat, a_s, a_e, trigger_starts):
        if seed not in seen:
            seen.add(seed)
            stack.append(seed)
    _check_size(len(seen), max_states, f"search for G^{layer}")
    while stack:
        x, y, x_start = stack.pop()
        y_l = a_s[y]
        env_out = d_e.setdefault((x_start, y_l), set())
        for x1, xa, stay, change in successors(x, y):
            env_out.add(xa)
            if change:
                d_s.setdefault((xa, y_l), set()).update(change)
            for y1 in stay:
                s = (x1, y1, x_start)
                if s not in seen:
                    seen.add(s)
                    _check_size(len(seen), max_states, f"search for G^{layer}")
                    stack.append(s)
    return d_e, d_s


def _seeds(flat: ExplicitGameGraph, a_s: Mapping, a_e: Mapping,
           trigger_starts: bool) -> list[tuple]:
    """The starting instants of the search: every letter with its own abstract env, and
    with ``trigger_starts`` every triggering instant with the abstract env it reads."""
    seeds: list[tuple] = [(x, y, a_e[(x, y)]) for x in flat.env_states for y in flat.sys_states]
    if trigger_starts:
        for (_x0, y0), env in flat.delta_e.items():
            for x1 in env:
                for y1 in flat.sys_moves(x1, y0):
                    if a_s[y1] != a_s[y0]:
                        seeds.append((x1, y1, a_e[(x1, y0)]))
    return seeds


def _successors(flat: ExplicitGameGraph, a_s: Mapping, a_e: Mapping) -> Callable:
    """``successors(x, y)``, memoised: per env move x', ``(x', abstract env of x' after y,
    the moves that keep y^l, the states of layer l the others change to)``."""
    succ: dict[tuple, tuple] = {}

    def successors(x: Hashable, y: Hashable) -> tuple:
        hit = succ.get((x, y))
        if hit is None:
            ys_l = a_s[y]
            out = []
            for x1 in flat.env_moves(x, y):
                xa = a_e[(x1, y)]
                stay, change = [], set()
                for y1 in flat.sys_moves(x1, y):
                    if a_s[y1] == ys_l:
                        stay.append(y1)
                    else:
                        change.add(a_s[y1])
                out.append((x1, xa, tuple(stay), frozenset(change)))
            hit = succ[(x, y)] = tuple(out)
        return hit

    return successors


def abstract_game_graphs(game: GameGraph, layering: Layering, *, trigger_starts: bool = True,
                         max_states: int = DEFAULT_MAX_STATES) -> tuple[ExplicitGameGraph, ...]:
    """G^0 = G, G^1, …, G^L (Def. ``def:Gl``), see :func:`abstract_game_graph`."""
    flat = explicit_game(game, max_states=max_states)
    return tuple(abstract_game_graph(flat, layering, l, trigger_starts=trigger_starts,
                                     max_states=max_states) for l in range(layering.top + 1))


def graph_post(upper: ExplicitGameGraph, context: Hashable) -> frozenset:
    """Post^{l+1}(ν): the states ν' ≠ ν of G^{l+1} with ν' ∈ δs^{l+1}(x, ν) for some x."""
    out: set = set()
    for x in upper.env_states:
        out |= upper.sys_moves(x, context)
    out.discard(context)
    return frozenset(out)


def inside_states(graph: ExplicitGameGraph, layering: Layering, layer: int,
                  context: Hashable) -> frozenset:
    """Y↓(ν) = {y ∈ Y^l | α_s^{l+1}(y) = ν} (``equ:Gly:Yli``), for l < L."""
    return frozenset(y for y in graph.sys_states if layering.alpha_s(layer + 1, y) == context)


def exit_states(graph: ExplicitGameGraph, upper: ExplicitGameGraph, layering: Layering,
                layer: int, context: Hashable, *, literal_exits: bool = False) -> frozenset:
    """Y↑(ν) (``equ:Yla`` with Post^{l+1}): states of a neighbouring context ν' ∈ Post^{l+1}(ν)
    that one move of δs^l leads to from inside ν.

    With ``literal_exits`` the environment state of that move ranges over X^l_ν = r^l_ν(X^l)
    (only those restricted states that are states of X^l count); otherwise over X^l.
    """
    neighbours = graph_post(upper, context)
    inside = inside_states(graph, layering, layer, context)
    if literal_exits:
        envs = [x for x in _ordered(layering.restrict(layer, context, x) for x in graph.env_states)
                if graph.has_env_state(x)]
    else:
        envs = list(graph.env_states)
    out: set = set()
    for y in inside:
        for x in envs:
            for y1 in graph.sys_moves(x, y):
                if layering.alpha_s(layer + 1, y1) in neighbours:
                    out.add(y1)
    return frozenset(out)


def local_game_graph(graphs: Sequence[ExplicitGameGraph], layering: Layering, layer: int,
                     context: Hashable, *, literal_exits: bool = False) -> LocalGameGraph:
    """The local game graph G^l_ν of Def. ``def:Gly`` and its restriction map r^l_ν.

    X^l_ν = r^l_ν(X^l); Y^l_ν = Y↓(ν) ∪ Y↑(ν); δe^l_ν and δs^l_ν are the least maps
    satisfying (``equ:Gly:TrE``) and (``equ:Gly:TrS``), defined on inside states only.
    At the top layer (``layer == layering.top``) the local game is G^L itself with context
    ``None`` and r the identity.

    Parameters
    ----------
    graphs : sequence of ExplicitGameGraph
        G^0 … G^L as returned by :func:`abstract_game_graphs`.
    layering : Layering
        The layering the graphs were built with.
    layer : int
        l.
    context : hashable
        ν ∈ Y^{l+1} (ignored at the top layer).
    literal_exits : bool
        See :func:`exit_states`.
    """
    top = layering.top
    if len(graphs) != top + 1:
        raise ValueError(f"need the {top + 1} graphs G^0 … G^{top}, got {len(graphs)}")
    if not 0 <= layer <= top:
        raise ValueError(f"layer must be in [0, {top}], not {layer}")
    g = graphs[layer]
    if layer == top:
        ident = {x: x for x in g.env_states}
        return LocalGameGraph(layer, None, g, frozenset(g.sys_states), frozenset(), ident)
    if not graphs[layer + 1].has_sys_state(context):
        raise ValueError(f"{context!r} is not a system state of layer {layer + 1}")
    r = {x: layering.restrict(layer, context, x) for x in g.env_states}
    inside = inside_states(g, layering, layer, context)
    exits = exit_states(g, graphs[layer + 1], layering, layer, context, literal_exits=literal_exits)
    states = inside | exits
    d_e: dict[tuple, set] = {}
    d_s: dict[tuple, set] = {}
    for (x, y), targets in g.delta_e.items():
        if y in inside:
            d_e.setdefault((r[x], y), set()).update(r[x1] for x1 in targets)
    for (x, y), targets in g.delta_s.items():
        if y in inside:
            kept = targets & states
            if kept:
                d_s.setdefault((r[x], y), set()).update(kept)
    order = {y: i for i, y in enumerate(g.sys_states)}
    local = ExplicitGameGraph(_ordered(r.values()), tuple(sorted(states, key=order.__getitem__)),
                              {k: frozenset(v) for k, v in d_e.items()},
                              {k: frozenset(v) for k, v in d_s.items()})
    return LocalGameGraph(layer, context, local, inside, exits, r)


def local_game_graphs(graphs: Sequence[ExplicitGameGraph], layering: Layering, layer: int, *,
                      literal_exits: bool = False) -> dict[Hashable, LocalGameGraph]:
    """G^l_ν for every ν ∈ Y^{l+1} (``{None: G^L}`` at the top layer)."""
    if layer == layering.top:
        return {None: local_game_graph(graphs, layering, layer, None)}
    return {nu: local_game_graph(graphs, layering, layer, nu, literal_exits=literal_exits)
            for nu in graphs[layer + 1].sys_states}


def is_play(graph: ExplicitGameGraph | LocalGameGraph, letters: Sequence[tuple[Hashable, Hashable]]) -> bool:
    """Whether a finite sequence of letters (x, y) is a play of the game graph
    (``equ:playp_def:b``): letters in X × Y, x(k) ∈ δe(x(k−1), y(k−1)) and
    y(k) ∈ δs(x(k), y(k−1)) for k > 0."""
    g = graph.graph if isinstance(graph, LocalGameGraph) else graph
    if any(not (g.has_env_state(x) and g.has_sys_state(y)) for x, y in letters):
        return False
    for (x0, y0), (x1, y1) in zip(letters, letters[1:]):
        if x1 not in g.env_moves(x0, y0) or y1 not in g.sys_moves(x1, y0):
            return False
    return True


def truly_local(graph: ExplicitGameGraph, layering: Layering, layer: int,
                context: Hashable) -> bool:
    """Assumption ``ass:Xbinlnu`` for layer l and context ν: for all x ∈ X^l and
    y ∈ Y↓(ν), δs^l(x, y) ⊆ δs^l(r^l_ν(x), y)."""
    for y in inside_states(graph, layering, layer, context):
        for x in graph.env_states:
            moves = graph.sys_moves(x, y)
            if moves and not moves <= graph.sys_moves(layering.restrict(layer, context, x), y):
                return False
    return True

