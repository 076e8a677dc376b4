"""Offline synthesis of a whole spec: every local game a run of the controller could ask for.

A ``hrspec run`` solves only the local games its play visits. :func:`synthesize` solves all of
them up front, through the same :class:`~hrspec.world.problem.WorldProblem` (so
congruent contexts share one solve): for every layer, every context of that layer, every
target the layer above can request (the context's own task, staying inside, or moving to a
neighbouring context) and every set of items the robot can hold when a local play of the
context starts. Items are never dropped and the robot starts empty-handed, so the top layer
needs only the empty set; below it every subset of the world's items can be in hand.
"""

from __future__ import annotations

import gc
import itertools
import time
from dataclasses import dataclass

from hrspec.collector import collector_paused
from hrspec.errors import LimitExceededError
from hrspec.imports import module_hidden
from hrspec.world import (TOP_LAYER, LoadedSpec, Pose, contexts, holding_atom, local_game,
                          post)

__all__ = ["MAX_GAMES", "COMPILED_MIN_GAMES", "GameResult", "SynthesisReport", "load_compiled",
           "needed_games", "synthesize"]


#: Most local games :func:`synthesize` enumerates before it gives up with a message.
MAX_GAMES = 100_000

#: From this many local games on, :func:`synthesize` loads the compiled kernels by default.
COMPILED_MIN_GAMES = 200


@dataclass(frozen=True, slots=True)
class GameResult:
    """One solved local game.

    Attributes
    ----------
    layer : int
        0 (a room), 1 (a floor) or 2 (the building).
    context : str
        The context's name (the world's name at the top layer).
    target : str or None
        None for the context's own task, the context itself for "stay inside", else the
        neighbouring context to move to.
    held : tuple of str
        The items in hand when the local play starts, sorted.
    realizable : bool
        Whether the solution wins from every start of the game holding ``held``.
    shared : bool
        Whether the solution was read from a congruent context's solve.
    reason : str
        Why the game is unrealizable ("" when it is realizable).
    """

    layer: int
    context: str
    target: str | None
    held: tuple[str, ...]
    realizable: bool
    shared: bool
    reason: str = ""

    def __post_init__(self) -> None:
        if self.layer not in (0, 1, 2):
            raise ValueError(f"layer must be 0, 1 or 2, not {self.layer}")
        if tuple(sorted(set(self.held))) != self.held:
            raise ValueError("held must be sorted and distinct")

    @property
    def key(self) -> tuple:
        """The game's key in :attr:`WorldProblem.cache`: ``(layer, context, target, held
        atoms)``."""
        return (self.layer, self.context, self.target,
                frozenset(holding_atom(i) for i in self.held))

    def describe(self) -> str:
        """The game in the user's terms, e.g. ``room f1.lab, target f1.kitchen, holding
        bottle``."""
        kind = ("room", "floor", "building")[self.layer]
        aim = ("its task" if self.target is None else
               "stay inside" if self.target == self.context else f"target {self.target}")
        hand = f", holding {', '.join(self.held)}" if self.held else ""
        return f"{kind} {self.context}, {aim}{hand}"


@dataclass(frozen=True, slots=True)
class SynthesisReport:
    """Every local game of a spec, solved.

    Attributes
    ----------
    spec : str
        The spec's name.
    concept, semantics : str
        The solution concept and task reading the games were solved with.
    share : bool
        Whether congruent contexts shared solves.
    games : tuple of GameResult
        In enumeration order (:func:`needed_games`).
    solves : int
        Local games solved (the others were shared).
    seconds : float
        CPU seconds spent building and solving the games.
    """

    spec: str
    concept: str
    semantics: str
    share: bool
    games: tuple[GameResult, ...]
    solves: int
    seconds: float

    def __post_init__(self) -> None:
        if self.solves < 0 or self.seconds < 0:
            raise ValueError("solves and seconds must be non-negative")

    @property
    def shared(self) -> int:
        """Games whose solution was read from a congruent context's solve."""
        return sum(g.shared for g in self.games)

    @property
    def unrealizable(self) -> tuple[GameResult, ...]:
        return tuple(g for g in self.games if not g.realizable)

    @property
    def ok(self) -> bool:
        """Whether every game is realizable."""
        return not self.unrealizable

    @property
    def keys(self) -> frozenset[tuple]:
        """The :attr:`GameResult.key` of every game."""
        return frozenset(g.key for g in self.games)

    def contexts(self, layer: int | None = None) -> tuple[str, ...]:
        """The contexts with a game (of ``layer``, when given), in enumeration order."""
        seen = (g.context for g in self.games if layer is None or g.layer == layer)
        return tuple(dict.fromkeys(seen))

    def to_dict(self, timings: bool = False) -> dict:
        """A JSON-ready dict; with ``timings`` it has ``seconds`` too (without, the same spec
        gives the same dict)."""
        out = {"spec": self.spec, "concept": self.concept, "semantics": self.semantics,
               "share": self.share, "games": len(self.games), "solves": self.solves,
               "shared": self.shared, "realizable": len(self.games) - len(self.unrealizable),
               "unrealizable": len(self.unrealizable),
               "layers": [self._layer_dict(l) for l in range(TOP_LAYER, -1, -1)],
               "results": [_game_dict(g) for g in self.games]}
        if timings:
            out["seconds"] = round(self.seconds, 6)
        return out

    def _layer_dict(self, layer: int) -> dict:
        games = [g for g in self.games if g.layer == layer]
        return {"layer": layer, "contexts": len(self.contexts(layer)), "games": len(games),
                "targets": len({(g.context, g.target) for g in games}),
                "unrealizable": sum(not g.realizable for g in games),
                "shared": sum(g.shared for g in games)}


def _game_dict(g: GameResult) -> dict:
    return {"layer": g.layer, "context": g.context, "target": g.target, "held": list(g.held),
            "realizable": g.realizable, "shared": g.shared, "reason": g.reason}


def _item_sets(items: tuple[str, ...]) -> list[tuple[str, ...]]:
    """Every subset of ``items``, smallest first."""
    names = sorted(items)
    return [c for n in range(len(names) + 1) for c in itertools.combinations(names, n)]


def needed_games(spec: LoadedSpec, max_games: int = MAX_GAMES
                 ) -> tuple[tuple[int, str, str | None, tuple[str, ...]], ...]:
    """``(layer, context, target, held items)`` of every local game a run can ask for: top
    layer first; per context the own task (target None), staying inside (the context), then
    each neighbouring context; per target every held item set, smallest first.

    Raises
    ------
    LimitExceededError
        When there would be more than ``max_games`` games.
    """
    w = spec.world
    held_sets = _item_sets(tuple(w.item_names))
    per_context = len(held_sets)
    total = 1 + sum((len(post(w, l, c)) + 2) * per_context
                    for l in (1, 0) for c in contexts(w, l))
    if total > max_games:
        raise LimitExceededError(
            f"{spec.name}: offline synthesis needs {total:,} local games ({len(held_sets):,} "
            f"held item sets per target); limit {max_games:,}: use `hrspec run`, which solves "
            f"only the games its play visits")
    out: list = [(TOP_LAYER, w.name, None, ())]
    for layer in (1, 0):
        for ctx in contexts(w, layer):
            for target in (None, ctx, *post(w, layer, ctx)):
                out.extend((layer, ctx, target, held) for held in held_sets)
    return tuple(out)


def _start(spec: LoadedSpec, layer: int, ctx: str, held: tuple[str, ...],
           firsts: dict[tuple, tuple] | None = None) -> tuple:
    """A first letter of a local play of ``ctx`` holding ``held`` (what the problem reads of
    it is the held set); ``firsts`` memoises them (every target of a context asks)."""
    if firsts is None:
        firsts = {}
    letter = firsts.get((layer, ctx, held))
    if letter is None:
        inside = local_game(spec.world, layer, ctx).inside
        if layer == 0:
            cell = inside.cells[0]  # type: ignore[attr-defined]  # (sorted: the least)
            letter = (frozenset(), Pose(cell, frozenset(held)))
        else:
            letter = (frozenset(holding_atom(i) for i in held), inside[0])
        firsts[(layer, ctx, held)] = letter
    return letter


def _age_survivors() -> None:
    """Move every object the collector tracks into its oldest generation, without a pass.

    The solves run with the collector paused, so all they keep (the strategies, products,
    tables: some 300,000 objects, nearly all acyclic) would otherwise be walked by the first
    young-generation pass after the pause, which finds no garbage in them. Aged, they are
    walked only by the next full collection; cyclic garbage made during the solves waits for
    that one. Nothing is done while some objects are frozen (``gc.freeze``) by the caller:
    unfreezing is theirs."""
    if gc.get_freeze_count() == 0:
        gc.freeze()
        gc.unfreeze()


def load_compiled() -> bool:
    """Load the compiled (numba) kernels the local games use once they are in the process:
    the product exploration (:mod:`hrspec.games.product_jit`), values and admissibility
    (:mod:`hrspec.solver.admissibility_jit`) and Zielonka's algorithm
    (:mod:`hrspec.solver.parity_jit`); False when numba is missing.  scipy is hidden from
    numba meanwhile, as in :func:`hrspec.automata.diagram.load_kernels`."""
    with module_hidden("scipy"):
        try:
            from hrspec.games import product_jit
            from hrspec.solver import admissibility_jit, parity_jit
        except ImportError:  # pragma: no cover - numba is a dependency
            return False
        for kernels in (product_jit, admissibility_jit, parity_jit):
            if not kernels.loaded():
                kernels.warm_up()
    return True


def synthesize(spec: LoadedSpec, *, concept: str = "aa", semantics: str | None = None,
               share: bool = True, problem=None, compiled: bool | None = None
               ) -> SynthesisReport:
    """Solve every local game of :func:`needed_games`.

    Parameters
    ----------
    spec : LoadedSpec
        The checked spec.
    concept : str
        Solution concept of the local games (as ``hrspec run --concept``).
    semantics : {"whole", "prefix"}, optional
        Task reading; default the spec's own.
    share : bool
        Let congruent contexts share one solve.
    problem : WorldProblem, optional
        Solve into this problem (its cache then holds every game); default a new one.
    compiled : bool, optional
        Load the compiled kernels (:func:`load_compiled`) first, so that the local games
        are solved in machine code (the same solutions); default when there are at least
        :data:`COMPILED_MIN_GAMES` games. Loading takes about a second the first time in a
        process (outside :attr:`SynthesisReport.seconds`).

    Raises
    ------
    LimitExceededError
        When there are too many games or a local game is too large to build.
    """
    from hrspec.world.problem import WorldProblem

    if problem is None:
        problem = WorldProblem(spec, concept=concept, share=share, semantics=semantics)
    games = needed_games(spec)
    if compiled or (compiled is None and len(games) >= COMPILED_MIN_GAMES):
        load_compiled()
    started = time.process_time()
    solves = problem.solves
    results = []
    firsts: dict[tuple, tuple] = {}
    with collector_paused():
        for layer, ctx, target, held in games:
            reused = problem.reused
            strategy = problem.strategy(layer, ctx, target,
                                        _start(spec, layer, ctx, held, firsts))
            solution = strategy.solution
            ok = bool(solution.realizable)
            results.append(GameResult(layer, ctx, target, held, ok, problem.reused > reused,
                                      "" if ok else str(solution.reason)))
        _age_survivors()
    seconds = time.process_time() - started
    return SynthesisReport(spec.name, problem.concept, problem.semantics, problem.share,
                           tuple(results), problem.solves - solves, seconds)
