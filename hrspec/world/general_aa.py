"""Local games under assumptions beyond DBA (persistence and Boolean combinations).

A local game whose assumption conjuncts all have deterministic Büchi automata is solved by
:func:`hrspec.solver.assume_admissible.solve_assume_admissible` with one DBA of their
conjunction, as always. When some conjunct is a persistence property (``F G open(d)``) or a
Boolean combination of safety, recurrence and persistence properties, the game is solved by
:func:`hrspec.solver.aa_general.solve_aa_general` instead, and :class:`GeneralSolution`
presents that result as an :class:`~hrspec.solver.assume_admissible.AASolution` does to
:class:`hrspec.world.problem.WorldStrategy`: a strategy with ``start``/``advance``/``choose``
on the local arena's vertices, the system's values for blocking (``def:SolAA``), the "done"
convention of finite-word tasks, and the environment's winning region for ``realizable``.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, UnsupportedFormulaError
from hrspec.games.arena import SYSTEM, Arena
from hrspec.logic import ast as A
from hrspec.logic.printer import to_str
from hrspec.solver.aa_general import (AAGeneralSolution, Assumption, assumption_from_ltl,
                                      solve_aa_general)
from hrspec.solver.emerson_lei import Inf, and_
from hrspec.translators.ltl2dba import ltl_to_dba

__all__ = ["ELMemory", "GeneralSolution", "local_assumption", "is_recurrence", "shift_condition",
           "solve_general"]


@functools.lru_cache(maxsize=4096)
def is_recurrence(formula: A.Formula) -> bool:
    """Whether ``formula`` has a deterministic Büchi automaton (:func:`ltl_to_dba` takes it)."""
    try:
        ltl_to_dba(formula)
    except UnsupportedFormulaError:
        return False
    return True


@functools.lru_cache(maxsize=1024)
def local_assumption(conjuncts: tuple[A.Formula, ...]) -> DBA | Assumption | None:
    """The assumption a local game is solved under: None without conjuncts, one DBA of their
    conjunction when each has one (the path of ``solve_assume_admissible``), else an
    :class:`~hrspec.solver.aa_general.Assumption` whose first automaton is the DBA of the
    recurrence conjuncts' conjunction and whose other automata come from
    :func:`~hrspec.solver.aa_general.assumption_from_ltl` of the rest.

    Raises
    ------
    UnsupportedFormulaError
        For a conjunct outside the Boolean closure of recurrence and persistence.
    """
    if not conjuncts:
        return None
    dbas = [c for c in conjuncts if is_recurrence(c)]
    if len(dbas) == len(conjuncts):
        return ltl_to_dba(A.and_(*conjuncts))
    rest = assumption_from_ltl(A.and_(*(c for c in conjuncts if c not in dbas)))
    if not dbas:
        return rest
    shifted = shift_condition(rest.condition, 1)
    label = to_str(A.and_(*conjuncts), logic="ltl")
    return Assumption((ltl_to_dba(A.and_(*dbas)), *rest.automata), and_(Inf(0), shifted), label)


def shift_condition(cond: Any, by: int) -> Any:
    """``cond`` with every automaton index moved up by ``by``."""
    from hrspec.solver.emerson_lei import And, Fin, Or, or_

    if isinstance(cond, Inf):
        return Inf(cond.index + by)
    if isinstance(cond, Fin):
        return Fin(cond.index + by)
    if isinstance(cond, And):
        return and_(*(shift_condition(p, by) for p in cond.parts))
    if isinstance(cond, Or):
        return or_(*(shift_condition(p, by) for p in cond.parts))
    return cond


@dataclass(frozen=True, slots=True)
class ELMemory:
    """A memory of :class:`GeneralStrategy`: the vertex of the assumption product, the copy
    bit (1 once the environment took a move dominated for its assumption) and the state of the
    Emerson–Lei strategy's memory product."""

    vertex: int
    copy: int
    state: int


class _Moves:
    """``moves[b][w]``: the assumption-product successor of ``b`` entering arena vertex ``w``."""

    __slots__ = ("_sol", "_memo")

    def __init__(self, sol: AAGeneralSolution) -> None:
        self._sol = sol
        self._memo: dict[int, dict[int, int]] = {}

    def __getitem__(self, b: int) -> dict[int, int]:
        out = self._memo.get(b)
        if out is None:
            ap, product = self._sol.assumption_product, self._sol.product
            by_base = {ap.base[t]: t for t in ap.arena.successors(b)}
            p = ap.base[b]
            out = self._memo[b] = {w: by_base[q] for w, q in product.moves[p].items()
                                   if q in by_base}
        return out

    def __len__(self) -> int:
        return self._sol.assumption_product.arena.num_vertices


class _Game:
    """What :class:`hrspec.world.problem.WorldStrategy` reads of a product game: ``base``
    (assumption-product vertex -> arena vertex) and ``moves``."""

    __slots__ = ("base", "moves")

    def __init__(self, sol: AAGeneralSolution) -> None:
        ap, product = sol.assumption_product, sol.product
        self.base = [product.base[p] for p in ap.base]
        self.moves = _Moves(sol)


class _EnvRegion:
    """The environment's winning region of the AA game, as a set of memories: ``m in region``
    for any memory with ``vertex`` (assumption-product vertex) and ``copy``."""

    __slots__ = ("_winner", "_n", "_copies")

    def __init__(self, sol: AAGeneralSolution) -> None:
        self._winner = sol.result.game_winner
        self._n = sol.assumption_product.arena.num_vertices
        self._copies = len(self._winner) // self._n if self._n else 1

    def __contains__(self, m: object) -> bool:
        v, c = getattr(m, "vertex", None), getattr(m, "copy", None)
        if not isinstance(v, int) or not isinstance(c, int):
            return False
        c = min(c, self._copies - 1)
        return self._winner[c * self._n + v] != SYSTEM


class GeneralStrategy:
    """The AA-winning strategy of a :class:`GeneralSolution` with the conventions of
    :class:`hrspec.solver.assume_admissible.AAStrategy`: no move where the task is done
    (finite-word task) or the play ended, and blocking where the move would enter a vertex of
    system value −1."""

    __slots__ = ("solution", "game", "sys_value")

    def __init__(self, solution: AAGeneralSolution) -> None:
        self.solution = solution
        self.game = _Game(solution)
        self.sys_value = solution.result.sys_adm.value

    def _memory(self, state: int) -> ELMemory:
        assert self.solution.strategy is not None
        b, copy = self.solution.strategy.position(state)
        return ELMemory(b, copy, state)

    def start(self, history: Sequence[int]) -> ELMemory:
        """The memory after a non-empty history of arena vertices from an initial vertex."""
        sol = self.solution
        b = sol.entry.get(history[0]) if history else None
        if b is None:
            raise GameError("AA strategy: the history does not start at an initial vertex")
        mem = self._memory(sol.result.strategy.start(b))
        for w in history[1:]:
            mem = self.advance(mem, w)
        return mem

    def advance(self, memory: Any, vertex: int) -> ELMemory:
        """The memory after the play enters arena vertex ``vertex``. A move the AA game
        deleted (dominated for the system, which the controller's gate may play) restarts
        the Emerson–Lei memory at the vertex entered: the objective is prefix-independent.

        Raises
        ------
        GameError
            For a move that is not one of the game.
        """
        sol = self.solution
        ap = sol.assumption_product
        b = memory.vertex
        b2 = self.game.moves[b].get(vertex)
        if b2 is None:
            raise GameError(f"AA strategy: no move into {vertex!r} from here")
        res = sol.result
        copy = memory.copy
        if not copy and ap.arena.owner[b] != SYSTEM and (b, b2) in res.env_adm.dominated:
            copy = 1
        aa = copy * ap.arena.num_vertices + b2
        strat = res.strategy
        state = strat.succ[memory.state].get(aa)
        return ELMemory(b2, copy, strat.entry[aa] if state is None else state)

    def choose(self, memory: Any) -> int | None:
        """The arena vertex to enter, or None (done, ended, blocked, or not winning)."""
        sol = self.solution
        ap, product = sol.assumption_product, sol.product
        p = ap.base[memory.vertex]
        if product.done[p] or product.tail[p]:
            return None
        c = sol.result.strategy.choose(memory.state)
        if c is None:
            return None
        b2 = c % ap.arena.num_vertices
        if self.sys_value[b2] < 0 or product.tail[ap.base[b2]]:
            return None
        return product.entered(p, ap.base[b2])


@dataclass(frozen=True, slots=True)
class GeneralSolution:
    """A local game's AA solution under an Emerson–Lei assumption, read like an
    :class:`~hrspec.solver.assume_admissible.AASolution`.

    Parameters
    ----------
    realizable : bool
    reason : str
        Why not ('' when realizable).
    strategy : GeneralStrategy
    env_region : _EnvRegion
        Membership of memories (vertex, copy) in the environment's winning region.
    general : AAGeneralSolution
        The solver's own result.
    stats : dict
    """

    realizable: bool
    reason: str
    strategy: GeneralStrategy
    env_region: Any
    general: AAGeneralSolution
    stats: dict

    def __post_init__(self) -> None:
        if self.realizable == bool(self.reason):
            raise GameError("a realizable solution has no reason; an unrealizable one has one")


def _reason(sol: AAGeneralSolution, arena: Arena, task: Any, assumption: Assumption) -> str:
    """One sentence on the first initial vertex from which the system has no AA-winning
    strategy."""
    bad = min(v for v in sol.entry if v not in sol.winning)
    where = arena.names[bad]
    label = getattr(task, "label", "") or "the task"
    if sol.result.sys_adm.value[sol.entry[bad]] < 0:
        return f"no play from {where} satisfies the task {label}, whatever both players do"
    return (f"from {where} the environment can keep the task {label} from being met while "
            f"playing admissibly for the assumption {assumption.label or 'of the game'}")


def solve_general(arena: Arena, task: Any, assumption: Assumption, *, initial: Iterable[int],
                  exits: Iterable[int], read: Any, max_vertices: int = 2_000_000
                  ) -> GeneralSolution:
    """AA synthesis of a local game under an Emerson–Lei assumption
    (:func:`~hrspec.solver.aa_general.solve_aa_general` from every vertex of ``initial``).

    Raises
    ------
    LimitExceededError
        When a product or the Emerson–Lei condition is over its limit.
    """
    import time

    t0 = time.perf_counter()
    sol = solve_aa_general(arena, task, assumption, initial=sorted(initial), exits=list(exits),
                           read=read, max_vertices=max_vertices)
    reason = "" if sol.realizable else _reason(sol, arena, task, assumption)
    stats = {"product_vertices": sol.assumption_product.arena.num_vertices,
             **sol.result.stats, "seconds": time.perf_counter() - t0}
    return GeneralSolution(sol.realizable, reason, GeneralStrategy(sol), _EnvRegion(sol), sol,
                           stats)

