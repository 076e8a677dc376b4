"""Assume-admissible synthesis for Emerson–Lei objectives (assumptions beyond DBA).

The reduction of :mod:`hrspec.solver.assume_admissible` needs the environment's objective ``φ2`` to be
one Büchi condition.  This module lets ``φ2`` (and ``φ1``) be any Emerson–Lei objective on
the product, i.e. any Boolean combination of Büchi and co-Büchi conditions: safety
``G p``, recurrence ``G F p`` (a DBA), persistence ``F G p`` (a deterministic co-Büchi
automaton) and their Boolean combinations (docs/semantics.md, "Assumptions beyond DBA").

On an arena with prefix-independent objectives, per player ``i``: ``Val_i`` from the
zero-sum and the cooperative game of ``φi`` (:mod:`hrspec.solver.emerson_lei`), dominated
moves ``D_i``, help states ``H_i``, losing states ``L_i`` as in :mod:`hrspec.solver.assume_admissible`; the
system's AA-winning strategies are its winning strategies for

    ``Ω = G ¬D_1 ∧ [ copy 1: φ1 ∨ GF M_1 ;  copy 0: φ1 ∨ (GF M_1 ∧ FG ¬M_2 ∧ ¬φ2) ]``

with ``M_i = L_i ∪ H_i`` and the copy bit set when the environment takes a move of ``D_2``.
:func:`aa_el_game` writes ``Ω`` as one Emerson–Lei objective on the arena × copy bit,
:func:`solve_aa_el` solves it, and :func:`solve_aa_general` does the same on the product of
an arena with a task automaton and the assumption's automata.
"""

from __future__ import annotations

from array import array
from collections.abc import Iterable
from dataclasses import dataclass, field

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, LimitExceededError, UnsupportedFormulaError
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena, csr_from_lists
from hrspec.games.product import ProductGame, build_product_game
from hrspec.solver.admissibility import Admissibility, dominated_edges, help_states
from hrspec.solver.emerson_lei import (TRUE, And, Condition, ELStrategy, EmersonLei, Fin, Inf, Or,
                                       and_, cooperative_region, emerson_lei_regions, indices,
                                       negate, or_, solve_emerson_lei)

__all__ = [
    "el_values", "el_admissibility", "aa_el_game", "AAResult", "solve_aa_el",
    "Assumption", "assumption_from_ltl", "AssumptionProduct", "assumption_product",
    "AAGeneralStrategy", "AAGeneralSolution",
    "solve_aa_general",
]


def _shift(cond: Condition, by: int) -> Condition:
    if isinstance(cond, Inf):
        return Inf(cond.index + by)
    if isinstance(cond, Fin):
        return Fin(cond.index + by)
    if isinstance(cond, And):
        return and_(*(_shift(p, by) for p in cond.parts))
    if isinstance(cond, Or):
        return or_(*(_shift(p, by) for p in cond.parts))
    return cond


# --------------------------------------------------------------------------- values


def el_values(arena: Arena, objective: EmersonLei) -> array:
    """``Val`` of ``objective.player`` per vertex: 1 (wins alone), 0 (with help), -1 (never)."""
    p = objective.player
    win = emerson_lei_regions(arena, objective)
    coop = cooperative_region(arena, objective)
    return array("b", [1 if w == p else (0 if c else -1) for w, c in zip(win, coop)])


def el_admissibility(arena: Arena, objective: EmersonLei) -> Admissibility:
    """Values, dominated moves and help states of ``objective.player``."""
    val = el_values(arena, objective)
    p = objective.player
    return Admissibility(p, val, dominated_edges(arena, val, p), help_states(arena, val, p))


# --------------------------------------------------------------------------- the AA game


def aa_el_game(arena: Arena, phi1: EmersonLei, phi2: EmersonLei, sys_adm: Admissibility,
               env_adm: Admissibility) -> tuple[Arena, EmersonLei]:
    """The zero-sum game whose system-winning strategies are the AA-winning ones.

    Vertex ``v`` (copy 0) and ``n + v`` (copy 1, only when the environment has a dominated
    move).  The system's dominated moves are deleted; the environment's lead into copy 1,
    which no move leaves.  The objective's sets are ``φ1``'s, then ``φ2``'s (on both
    copies), ``M_1``, ``M_2`` and copy 1; its condition is
    ``φ1 ∨ (Inf M_1 ∧ (Inf copy1 ∨ (Fin M_2 ∧ ¬φ2)))``.

    Returns
    -------
    (Arena, EmersonLei)
    """
    if phi1.player != SYSTEM or phi2.player != ENVIRONMENT:
        raise GameError("AA game: phi1 must be the system's objective and phi2 the environment's")
    n = arena.num_vertices
    owner = arena.owner
    v1, v2 = sys_adm.value, env_adm.value
    copies = 2 if env_adm.dominated else 1
    succs: list = [None] * (copies * n)
    for s in range(n):
        out = list(arena.successors(s))
        if owner[s] == SYSTEM:
            out = [t for t in out if v1[t] >= v1[s]]
            if copies == 2:
                succs[n + s] = [n + t for t in out]
            succs[s] = out
        else:
            succs[s] = [n + t if v2[t] < v2[s] else t for t in out]
            if copies == 2:
                succs[n + s] = [n + t for t in out]
    m1 = {v for v in range(n) if v1[v] < 0} | sys_adm.help
    m2 = {v for v in range(n) if v2[v] < 0} | env_adm.help

    def both(s: Iterable[int]) -> frozenset[int]:
        s = list(s)
        return frozenset(s + ([n + v for v in s] if copies == 2 else []))

    a, b = len(phi1.sets), len(phi2.sets)
    sets = ([both(s) for s in phi1.sets] + [both(s) for s in phi2.sets]
            + [both(m1), both(m2), frozenset(range(n, copies * n))])
    cond = or_(phi1.condition,
               and_(Inf(a + b), or_(Inf(a + b + 2),
                                    and_(Fin(a + b + 1), negate(_shift(phi2.condition, a))))))
    soff, stgt = csr_from_lists(succs)
    names = [f"{nm}/{c}" for c in range(copies) for nm in arena.names]
    aa = Arena.trusted(bytes(owner) * copies, soff, stgt, names, list(arena.labels) * copies)
    return aa, EmersonLei(tuple(sets), cond, SYSTEM)


@dataclass(frozen=True, slots=True)
class AAResult:
    """The AA solution on an arena with Emerson–Lei objectives.

    Parameters
    ----------
    winning : bytes
        Per arena vertex, 1 when the system has an AA-winning strategy from there.
    strategy : ELStrategy
        The system's strategy on the AA game (vertices ``v`` and ``n + v`` of ``game``).
    game : Arena
        The AA game (:func:`aa_el_game`).
    objective : EmersonLei
        Its objective ``Ω``.
    sys_adm, env_adm : Admissibility
    stats : dict
    game_winner : bytes
        Per vertex of ``game`` (both copies), the player who wins from there.
    """

    winning: bytes
    strategy: ELStrategy
    game: Arena
    objective: EmersonLei
    sys_adm: Admissibility
    env_adm: Admissibility
    stats: dict = field(default_factory=dict)
    game_winner: bytes = b""


def solve_aa_el(arena: Arena, phi1: EmersonLei, phi2: EmersonLei | None = None, *,
                max_vertices: int = 2_000_000, parity_algorithm: str = "zielonka") -> AAResult:
    """Assume-admissible synthesis on ``arena`` for the system's ``phi1`` under the
    environment's ``phi2`` (None: ``true``), both prefix-independent on ``arena``.

    Parameters
    ----------
    arena : Arena
    phi1, phi2 : EmersonLei
        Objectives of player 0 (system) and player 1 (environment).
    max_vertices : int
        Limit on the memory product of the AA game (:func:`solve_emerson_lei`).
    parity_algorithm : str

    Returns
    -------
    AAResult
    """
    if phi2 is None:
        phi2 = EmersonLei((), TRUE, ENVIRONMENT)
    sys_adm = el_admissibility(arena, phi1)
    env_adm = el_admissibility(arena, phi2)
    game, omega = aa_el_game(arena, phi1, phi2, sys_adm, env_adm)
    sol = solve_emerson_lei(game, omega, max_vertices=max_vertices,
                            parity_algorithm=parity_algorithm)
    n = arena.num_vertices
    winning = bytes(1 if sol.winner[v] == SYSTEM else 0 for v in range(n))
    stats = {"aa_vertices": game.num_vertices, **sol.stats}
    return AAResult(winning, sol.strategies[SYSTEM], game, omega, sys_adm, env_adm, stats,
                    bytes(sol.winner))


# --------------------------------------------------------------------------- assumptions


@dataclass(frozen=True, slots=True)
class Assumption:
    """An environment assumption: deterministic automata and an Emerson–Lei condition.

    Parameters
    ----------
    automata : tuple
        Complete deterministic automata over letters (sets of atoms) with ``initial``,
        ``accepting``, ``step`` and ``atoms`` (e.g. :class:`~hrspec.automata.dfa.DBA`).
    condition : Condition
        ``Inf(i)``: automaton ``i`` reads a letter into an accepting state infinitely often;
        ``Fin(i)``: only finitely often.
    label : str
        Printed form, for messages.
    """

    automata: tuple
    condition: Condition
    label: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "automata", tuple(self.automata))
        for a in self.automata:
            if not all(hasattr(a, x) for x in ("initial", "accepting", "step", "atoms")):
                raise GameError(f"assumption: not a deterministic automaton: {a!r}")
        used = indices(self.condition)
        if any(i >= len(self.automata) for i in used):
            raise GameError(f"assumption: the condition {self.condition} names automaton "
                            f"{max(used)}, but only {len(self.automata)} are given")


def assumption_from_ltl(formula, *, max_states: int = 100_000) -> Assumption:
    """An LTL formula in the Boolean closure of recurrence (DBA) and persistence properties
    as an :class:`Assumption`.

    Each maximal subformula with a deterministic Büchi automaton becomes ``Inf`` of its DBA;
    each one whose negation has one (``F G p``, persistence) becomes ``Fin`` of the
    negation's DBA; ``&`` and ``|`` combine them.

    Raises
    ------
    UnsupportedFormulaError
        For a subformula that is neither (e.g. ``G F a U b``), naming it and the class.
    """
    from hrspec.logic import ast as A
    from hrspec.logic.nnf import nnf
    from hrspec.logic.printer import to_str
    from hrspec.translators.ltl2dba import ltl_to_dba

    automata: list[DBA] = []

    def build(f) -> Condition:
        try:
            automata.append(ltl_to_dba(f, max_states=max_states))
            return Inf(len(automata) - 1)
        except UnsupportedFormulaError:
            pass
        try:
            automata.append(ltl_to_dba(nnf(A.not_(f), "ltl"), max_states=max_states))
            return Fin(len(automata) - 1)
        except UnsupportedFormulaError:
            pass
        if f.op in (A.Op.AND, A.Op.OR):
            parts = [build(g) for g in f.args]
            return and_(*parts) if f.op is A.Op.AND else or_(*parts)
        raise UnsupportedFormulaError(
            f"assumption {to_str(f, logic='ltl')}: neither it nor its negation has a deterministic "
            "Büchi automaton, and it is not a conjunction or disjunction; assumptions must be "
            "Boolean combinations of safety, recurrence (G F) and persistence (F G) properties")

    cond = build(nnf(formula, "ltl"))
    return Assumption(tuple(automata), cond, to_str(formula, logic="ltl"))


# --------------------------------------------------------------------------- on a product


@dataclass(frozen=True, slots=True)
class AssumptionProduct:
    """A task product × the assumption's automata.

    Parameters
    ----------
    arena : Arena
        Vertices ``(p, q_1, ..., q_k)`` for task-product vertices ``p``.
    base : array('i')
        Vertex -> task-product vertex.
    accepting : tuple of frozenset of int
        Per automaton, the vertices that read a letter into one of its accepting states.
    initial : tuple of int
        The vertices of the task product's initial vertices, in the order given.
    """

    arena: Arena
    base: array
    accepting: tuple
    initial: tuple

    def __post_init__(self) -> None:
        if len(self.base) != self.arena.num_vertices:
            raise GameError("assumption product: base needs one entry per vertex")


def assumption_product(game: ProductGame, automata: tuple, initial: Iterable[int], *,
                       max_vertices: int = 2_000_000) -> AssumptionProduct:
    """``game.arena`` × ``automata`` from the task-product vertices ``initial``; the automata
    read the letters the task reads (none at a tail)."""
    ga = game.arena
    read = [bool(game.read[game.base[p]]) and not game.tail[p] for p in range(ga.num_vertices)]
    memo: list[dict] = [{} for _ in automata]

    def letters(p: int, qs: tuple) -> tuple:
        if not read[p]:
            return qs
        lab = ga.labels[p]
        out = []
        for i, a in enumerate(automata):
            key = (qs[i], lab)
            q = memo[i].get(key)
            if q is None:
                q = memo[i][key] = a.step(qs[i], lab)
            out.append(q)
        return tuple(out)

    index: dict[tuple, int] = {}
    keys: list[tuple] = []

    def add(p: int, qs: tuple) -> int:
        key = (p, qs)
        b = index.get(key)
        if b is None:
            if len(keys) >= max_vertices:
                raise LimitExceededError(f"assumption product: more than {max_vertices} vertices")
            b = index[key] = len(keys)
            keys.append(key)
        return b

    q0 = tuple(a.initial for a in automata)
    inits = tuple(add(p, letters(p, q0)) for p in initial)
    succs: list[list[int]] = []
    while len(succs) < len(keys):
        p, qs = keys[len(succs)]
        succs.append([add(t, letters(t, qs)) for t in ga.successors(p)])
    off, tgt = csr_from_lists(succs)
    names = [f"{ga.names[p]}|{','.join(map(str, qs))}" if qs else ga.names[p] for p, qs in keys]
    arena = Arena.trusted(bytes(ga.owner[p] for p, _ in keys), off, tgt, names,
                          [ga.labels[p] for p, _ in keys])
    acc = tuple(frozenset(b for b, (p, qs) in enumerate(keys) if read[p] and qs[i] in a.accepting)
                for i, a in enumerate(automata))
    return AssumptionProduct(arena, array("i", (p for p, _ in keys)), acc, inits)


class AAGeneralStrategy:
    """The system's AA-winning strategy on the source arena, with finite memory.

    Memory is a vertex of the memory product of the AA game; :meth:`start`,
    :meth:`advance` and :meth:`choose` follow the play on the source arena's vertices.
    """

    __slots__ = ("solution",)

    def __init__(self, solution: AAGeneralSolution) -> None:
        self.solution = solution

    def start(self, history) -> int:
        """The memory after a non-empty history of source vertices (from an initial vertex)."""
        sol = self.solution
        if not history:
            raise GameError("AA strategy: empty history")
        b = sol.entry.get(history[0])
        if b is None:
            raise GameError(f"AA strategy: {history[0]!r} is not an initial vertex of the game")
        mem = sol.result.strategy.start(b)
        for w in history[1:]:
            mem = self.advance(mem, w)
        return mem

    def advance(self, memory: int, vertex: int) -> int:
        """The memory after the play enters source vertex ``vertex``."""
        sol = self.solution
        strat, n = sol.result.strategy, sol.assumption_product.arena.num_vertices
        c = strat.base[memory]
        copy, b = divmod(c, n)
        p = sol.assumption_product.base[b]
        p2 = sol.product.moves[p].get(vertex)
        if p2 is None:
            raise GameError(f"AA strategy: no move into {vertex!r} from here")
        b2 = next(t for t in sol.assumption_product.arena.successors(b)
                  if sol.assumption_product.base[t] == p2)
        env = sol.assumption_product.arena.owner[b] == ENVIRONMENT
        if env and (b, b2) in sol.result.env_adm.dominated:
            copy = 1
        return strat.advance(memory, copy * n + b2)

    def position(self, memory: int) -> tuple[int, int]:
        """``(vertex of assumption_product, copy bit)`` of a memory; ``result.sys_adm.value``
        at that vertex is the system's value there (−1: the task cannot be met any more)."""
        n = self.solution.assumption_product.arena.num_vertices
        copy, b = divmod(self.solution.result.strategy.base[memory], n)
        return b, copy

    def choose(self, memory: int) -> int | None:
        """The source vertex to enter, or None (an exit, the environment's turn, or no
        AA-winning move from here)."""
        sol = self.solution
        c = sol.result.strategy.choose(memory)
        if c is None:
            return None
        n = sol.assumption_product.arena.num_vertices
        here = sol.assumption_product.base[sol.result.strategy.base[memory] % n]
        p = sol.assumption_product.base[c % n]
        if sol.product.tail[p]:
            return None
        return sol.product.entered(here, p)


@dataclass(frozen=True, slots=True)
class AAGeneralSolution:
    """AA synthesis on arena × task automaton × assumption automata.

    Parameters
    ----------
    realizable : bool
        Whether the system has an AA-winning strategy from every initial vertex.
    winning : frozenset of int
        Initial source vertices from which it has one.
    product : ProductGame
        The task product (exits lead to absorbing tails).
    assumption_product : AssumptionProduct
        ``product.arena`` × the assumption's automata.
    entry : dict
        Initial source vertex -> vertex of ``assumption_product``.
    result : AAResult
        The solution on ``assumption_product.arena``.
    strategy : AAGeneralStrategy
    """

    realizable: bool
    winning: frozenset
    product: ProductGame
    assumption_product: AssumptionProduct
    entry: dict
    result: AAResult
    strategy: AAGeneralStrategy | None = field(default=None, repr=False)


def _objectives(game: ProductGame, prod: AssumptionProduct, assumption: Assumption | None
                ) -> tuple[EmersonLei, EmersonLei]:
    n = prod.arena.num_vertices
    base = prod.base
    accept = game.accept if game.accept is not None else game.done
    phi1 = EmersonLei((frozenset(b for b in range(n) if accept[base[b]]),), Inf(0), SYSTEM)
    if assumption is None:
        return phi1, EmersonLei((), TRUE, ENVIRONMENT)
    stopped = game.stopped or bytes(game.num_vertices)
    ended = frozenset(b for b in range(n) if game.tail[base[b]] or stopped[base[b]])
    sets = prod.accepting + (ended,)
    cond = or_(Inf(len(sets) - 1), assumption.condition)
    return phi1, EmersonLei(sets, cond, ENVIRONMENT)


def solve_aa_general(source: Arena | ProductGame, task=None, assumption: Assumption | None = None,
                     *, initial: Iterable[int] = (0,), exits: Iterable[int] = (),
                     read: str | Iterable[int] = "env", max_vertices: int = 2_000_000,
                     parity_algorithm: str = "zielonka") -> AAGeneralSolution:
    """Assume-admissible synthesis for a task under an Emerson–Lei assumption.

    Parameters
    ----------
    source : Arena or ProductGame
        The game, or a task product already built by ``build_product_game`` without
        assumption automata (then ``task``, ``initial``, ``exits`` and ``read`` are its own).
    task : DFA or DBA
        The task (finite-word DFA or infinite-word DBA, as for ``build_product_game``).
    assumption : Assumption or None
        The environment's assumption (None: ``true``).  Its automata read the same letters as
        the task; at an exit the assumption counts as met.
    initial, exits, read
        As for ``build_product_game`` (vertex ids).
    max_vertices : int
        Limit on each product built.
    parity_algorithm : str

    Returns
    -------
    AAGeneralSolution
    """
    if isinstance(source, ProductGame):
        if source.assumptions:
            raise GameError("solve_aa_general: build the task product without assumption automata")
        game = source
    else:
        if task is None:
            raise GameError("solve_aa_general: a task automaton is needed with an arena")
        game = build_product_game(source, task, None, initial=list(initial), exits=list(exits),
                                  read=read, max_vertices=max_vertices)
    if assumption is not None and not isinstance(assumption, Assumption):
        raise GameError(f"solve_aa_general: the assumption must be an Assumption, not {assumption!r}")
    starts = sorted(game.initial)
    pstarts = [game.initial[v] for v in starts]
    auts = assumption.automata if assumption is not None else ()
    prod = assumption_product(game, auts, pstarts, max_vertices=max_vertices)
    phi1, phi2 = _objectives(game, prod, assumption)
    result = solve_aa_el(prod.arena, phi1, phi2, max_vertices=max_vertices,
                         parity_algorithm=parity_algorithm)
    entry = dict(zip(starts, prod.initial))
    winning = frozenset(v for v, b in entry.items() if result.winning[b])
    sol = AAGeneralSolution(len(winning) == len(entry), winning, game, prod, entry, result)
    object.__setattr__(sol, "strategy", AAGeneralStrategy(sol))
    return sol
