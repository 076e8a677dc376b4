"""``Sol(G, I, φ, ζ)``: possibly winning assume-admissible strategies (the paper's ``def:SolAA``).

:func:`solve` solves one game once; the returned :class:`Solution` holds a
:class:`Strategy` whose :meth:`Strategy.move` is a dictionary lookup plus an automaton
step, so a controller can call it at every step.

Tasks
-----
* **Finite-word** (a DFA, or an LTLf formula): the play satisfies the task when some
  non-empty prefix of its letters is accepted.
* **Infinite-word** (a :class:`~hrspec.automata.dfa.DBA`, e.g. a recurrence-class LTL
  formula such as ``G F a & G F b``, ``G (req -> F grant)`` or ``G safe & G F goal``
  translated by :func:`hrspec.translators.ltl2dba.ltl_to_dba`): the play satisfies the task
  when the DBA's run over the play's infinite letter sequence visits an accepting state
  infinitely often.  The letters are read exactly as for the assumption: the labels of the
  vertices selected by ``read``, in play order, starting with the history's first vertex
  (when it is read; with ``"all"`` its label is the first letter).
  A play that ends at an exit satisfies the task iff the DBA is in an accepting state
  after the exit's letter (the DBA read as a DFA on the finite play).

Conventions
-----------
* **Blocking** (``def:SolAA``): the strategy returns ``None`` instead of a move that would
  leave the prefix closure of the task, i.e. enter a product state of system value ``-1``
  (no play of the game can satisfy the task any more: for a DFA no accepting state is
  reachable; for a DBA no cycle through an accepting state is reachable, nor an exit
  where the DBA accepts).  It also returns ``None`` outside the winning region of the
  chosen concept (the paper's ``Sol`` has an empty domain there: ``GotStuck``).
* **Done** (docs/semantics.md, "Done after a won task"): a strategy for a finite-word task has no move
  once the history satisfies the task (the product state is accepting): ``move`` returns
  ``None`` there, which is what makes ``Done`` true in Algorithm 1.  An infinite-word
  task is never done before the play ends: its strategy keeps moving.
* **Exits** end the play: ``move`` returns ``None`` at an exit; the task holds there iff
  its automaton accepts, and the assumption counts as satisfied.
* **Letters**: the automata read the labels of the vertices selected by ``read``
  (default ``"env"``, the letters of a game graph's arena; ``hrspec game`` uses ``"all"``).

Solution concepts
-----------------
``"aa"``
    Assume-admissible (Brenguier, Raskin, Sankur 2015): the strategy is admissible for the
    task and wins against every admissible environment (admissible for the assumption).
``"winning"``
    Zero-sum for the task alone; the assumption is ignored.
``"cooperative"``
    Some play satisfies the task; the strategy moves along such a play (it wins only if
    the environment cooperates).
``"naive"``
    Zero-sum for ``ζ ⇒ φ``.  **Unsafe**: the system may "win" by making the assumption
    false, e.g. by locking the door the assumption says will eventually open.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Hashable, Iterable, Sequence
from dataclasses import dataclass, field

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena
from hrspec.solver.aa import (Admissibility, ProductGame, aa_parity_game, build_product_game,
                              environment_admissibility, environment_always_wins,
                              naive_parity_game, system_admissibility, system_objective)
from hrspec.solver.attractor import solve_reachability
from hrspec.solver.buchi import solve_buchi
from hrspec.solver.objectives import solve_cooperative
from hrspec.solver.parity import solve_parity

__all__ = ["CONCEPTS", "Memory", "Strategy", "Solution", "solve"]

CONCEPTS = ("aa", "winning", "cooperative", "naive")


@dataclass(frozen=True, slots=True)
class Memory:
    """A strategy's memory after a history: the product vertex and the copy bit.

    Parameters
    ----------
    vertex : int
        Product vertex (see :class:`hrspec.solver.aa.ProductGame`).
    copy : int
        1 once the environment has taken a move dominated for its assumption, else 0
        (always 0 for concepts other than ``"aa"``).
    """

    vertex: int
    copy: int = 0

    def __post_init__(self) -> None:
        if self.copy not in (0, 1):
            raise GameError(f"memory: copy bit must be 0 or 1, not {self.copy!r}")


@dataclass(frozen=True, slots=True)
class Strategy:
    """A possibly winning strategy, positional on product vertex × copy bit.

    Parameters
    ----------
    game : ProductGame
    table : dict
        ``(product vertex, copy)`` -> chosen successor vertex of the source arena, at the
        system's vertices of the winning region.
    switch : frozenset of (int, int)
        Environment moves (product edges) that set the copy bit.
    sys_value : array
        The system's value per product vertex (blocking rule).
    blocking : bool
        Apply ``def:SolAA``'s blocking and the "done" convention (default).  With False,
        ``move`` returns the underlying strategy's move wherever it is defined.
    """

    game: ProductGame
    table: dict
    switch: frozenset
    sys_value: object
    blocking: bool = True
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.game, ProductGame):
            raise GameError("strategy: game must be a ProductGame")
        self._cache["n"] = self.game.source.num_vertices
        self._cache["memories"] = {}

    # -------------------------------------------------------------- memory
    def _vertex(self, v) -> int:
        if type(v) is int and 0 <= v < self._cache["n"]:
            return v
        if isinstance(v, str):
            return self.game.source.index(v)
        if not isinstance(v, int) or not 0 <= v < self._cache["n"]:
            raise GameError(f"{v!r} is not a vertex of the game")
        return v

    def _at(self, vertex: int, copy: int) -> Memory:
        """The memory ``(vertex, copy)``, one object each (a play revisits them)."""
        memories = self._cache["memories"]
        key = 2 * vertex + copy
        mem = memories.get(key)
        if mem is None:
            mem = memories[key] = Memory(vertex, copy)
        return mem

    def start(self, history: Sequence[Hashable]) -> Memory:
        """The memory after a history (a non-empty sequence of vertex ids or names).

        Raises
        ------
        GameError
            If the history does not start at an initial vertex of the solve, or takes a
            non-edge.
        """
        if isinstance(history, (str, int)):
            history = (history,)
        if not history:
            raise GameError("empty history")
        v0 = self._vertex(history[0])
        p = self.game.initial.get(v0)
        if p is None:
            names = ", ".join(repr(self.game.source.names[v]) for v in sorted(self.game.initial))
            raise GameError(f"history starts at {self.game.source.names[v0]!r}, which is not an "
                            f"initial vertex of this solution ({names})")
        mem = self._at(p, 0)
        for v in history[1:]:
            mem = self.advance(mem, v)
        return mem

    def advance(self, memory: Memory, vertex: Hashable) -> Memory:
        """The memory after the play moves from ``memory``'s vertex to ``vertex``."""
        w = self._vertex(vertex)
        p = memory.vertex
        if self.game.stopped and self.game.stopped[p]:
            return memory  # the task is done: the product stopped here
        nxt = self.game.moves[p].get(w)
        if nxt is None:
            src = self.game.source
            here = src.names[self.game.base[p]]
            raise GameError(f"{here!r} -> {src.names[w]!r} is not a move of the game"
                            + (" (the play ended at an exit)" if self.game.tail[p] or
                               self.game.base[p] in self.game.exits else ""))
        copy = memory.copy or (1 if (p, nxt) in self.switch else 0)
        return self._at(nxt, copy)

    def _memory(self, state) -> Memory:
        if isinstance(state, Memory):
            return state
        hist = tuple(state) if not isinstance(state, (str, int)) else (state,)
        c = self._cache
        last = c.get("hist")
        if last is not None and len(hist) >= len(last) and hist[:len(last)] == last:
            mem = c["mem"]
            for v in hist[len(last):]:
                mem = self.advance(mem, v)
        else:
            mem = self.start(hist)
        c["hist"] = hist
        c["mem"] = mem
        return mem

    # -------------------------------------------------------------- decisions
    def choose(self, memory: Memory) -> int | None:
        """The system's next vertex at ``memory``, or None where the strategy blocks."""
        g = self.game
        p = memory.vertex
        w = self.table.get((p, memory.copy))
        if w is None or (g.stopped and g.stopped[p]):
            return None
        if self.blocking:
            if g.done[p] or g.tail[p]:
                return None
            if self.sys_value[g.moves[p][w]] < 0:
                return None
        if g.moves[p][w] is not None and g.tail[g.moves[p][w]]:
            return None  # at an exit: the play ends
        return w

    def move(self, history_or_state, env_move: Hashable | None = None) -> int | None:
        """The system's move.

        Parameters
        ----------
        history_or_state : Memory or sequence of vertices
            The play so far (vertex ids or names, starting at an initial vertex of the
            solve) or a :class:`Memory` from :meth:`start` / :meth:`advance`.
        env_move : vertex, optional
            The environment's move from the last vertex; the system then answers from
            there.  Without it the last vertex itself must be the system's.

        Returns
        -------
        int or None
            The successor vertex (a vertex id of the source arena); None where the
            strategy blocks, the task is done, the play ended, or the vertex is not the
            system's.
        """
        mem = self._memory(history_or_state)
        if env_move is not None:
            mem = self.advance(mem, env_move)
        if self.game.arena.owner[mem.vertex] != SYSTEM:
            return None
        return self.choose(mem)

    def won(self, history_or_state) -> bool:
        """Whether the history satisfies the task for good (its product state is done:
        accepting for a finite-word task; for an infinite-word task only when the history
        ends at an exit where the DBA accepts)."""
        return bool(self.game.done[self._memory(history_or_state).vertex])

    def describe(self, memory: Memory) -> str:
        """The memory, readably: automaton states and the copy bit."""
        text = self.game.describe(memory.vertex)
        return f"{text} copy={memory.copy}" if self.switch else text

    def decisions(self, initial: Iterable[Memory]) -> list[tuple[Memory, int]]:
        """The ``(memory, move)`` pairs met by plays consistent with the strategy from
        ``initial`` (every environment behaviour), in breadth-first order; exploration
        stops where the task is satisfied."""
        seen: set[Memory] = set()
        order: list[Memory] = []
        todo = list(initial)
        for m in todo:
            seen.add(m)
        out = []
        while todo:
            m = todo.pop(0)
            order.append(m)
            p = m.vertex
            if self.game.tail[p] or self.game.done[p]:
                continue
            if self.game.arena.owner[p] == SYSTEM:
                w = self.choose(m)
                if w is None:
                    continue
                out.append((m, w))
                nxt = [w]
            else:
                nxt = list(self.game.moves[p])
            for w in nxt:
                m2 = self.advance(m, w)
                if m2 not in seen:
                    seen.add(m2)
                    todo.append(m2)
        return out


@dataclass(frozen=True, slots=True)
class Solution:
    """The result of :func:`solve` (distinct from the zero-sum
    :class:`hrspec.solver.solution.Solution` of a single arena).

    Parameters
    ----------
    concept : str
        One of :data:`CONCEPTS`.
    realizable : bool
        Whether the strategy wins (for the concept) from every initial history.
    reason : str
        One sentence saying why not ('' when realizable).
    strategy : Strategy
        The possibly winning strategy (defined on the winning region).
    initial : tuple of Memory
        The memories of the initial histories.
    env_region : frozenset of Memory
        Product states (with copy bit) from which the environment wins.
    env_strategy : dict
        A counter-strategy of the environment: ``Memory`` -> source vertex, at its
        vertices of ``env_region`` (empty for ``"cooperative"``).
    game : ProductGame
    sys_adm, env_adm : Admissibility or None
        Values, dominated moves and help states (``env_adm`` None without assumption data).
    stats : dict
        Sizes and seconds.
    """

    concept: str
    realizable: bool
    reason: str
    strategy: Strategy
    initial: tuple[Memory, ...]
    env_region: frozenset
    env_strategy: dict
    game: ProductGame
    sys_adm: Admissibility
    env_adm: Admissibility | None
    stats: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if self.concept not in CONCEPTS:
            raise GameError(f"unknown solution concept {self.concept!r}")
        if self.realizable and self.reason:
            raise GameError("a realizable solution has no reason")
        if not self.realizable and not self.reason:
            raise GameError("an unrealizable solution needs a reason")

    def move(self, history_or_state, env_move: Hashable | None = None) -> int | None:
        """Shortcut for :meth:`Strategy.move`."""
        return self.strategy.move(history_or_state, env_move)

    def won(self, history_or_state) -> bool:
        """Shortcut for :meth:`Strategy.won`."""
        return self.strategy.won(history_or_state)

    @property
    def env_vertices(self) -> frozenset[int]:
        """Source-arena vertices of ``env_region``."""
        return frozenset(self.game.base[m.vertex] for m in self.env_region)


# --------------------------------------------------------------------------- solve


def _histories(arena: Arena, initial) -> list[tuple[int, ...]]:
    def vid(v) -> int:
        if isinstance(v, str):
            return arena.index(v)
        if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v < arena.num_vertices:
            raise GameError(f"initial: {v!r} is not a vertex of the arena")
        return v

    if initial is None:
        return [(0,)]
    if isinstance(initial, (int, str)):
        return [(vid(initial),)]
    if isinstance(initial, (set, frozenset)):
        out = []
        for h in sorted(initial, key=repr):
            out.append((vid(h),) if isinstance(h, (int, str)) else tuple(vid(v) for v in h))
        if not out:
            raise GameError("initial: no initial history")
        return out
    hist = tuple(vid(v) for v in initial)
    if not hist:
        raise GameError("initial: empty history")
    return [hist]


def _task_automaton(task):
    """An LTLf formula as its DFA; a DFA or DBA as it is."""
    if isinstance(task, str) or type(task).__name__ == "Formula":
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa
        return ltlf_to_dfa(task)
    return task


def _to_dbas(assumption):
    if assumption is None:
        return None
    items = assumption if isinstance(assumption, (list, tuple)) else [assumption]
    out = []
    for a in items:
        if isinstance(a, str) or type(a).__name__ == "Formula":
            from hrspec.translators.ltl2dba import ltl_to_dba
            a = ltl_to_dba(a)
        out.append(a)
    return out


def solve(arena: Arena, task, assumption=None, *, concept: str | None = None, initial=None,
          exits: Iterable[Hashable] = (), read: str | Iterable[int] = "env",
          parity_algorithm: str = "zielonka", blocking: bool = True,
          max_vertices: int = 5_000_000, prune_done: bool = False, merge: bool = False
          ) -> Solution:
    """``Sol(G, I, φ, ζ)``: solve one game for a solution concept.

    Parameters
    ----------
    arena : Arena
        The game (every non-exit vertex has a successor).
    task : DFA, DBA, Formula or str
        The task ``φ``: a DFA or an LTLf formula (translated with
        :func:`hrspec.translators.ltlf2dfa.ltlf_to_dfa`) is a finite-word task; a DBA is an
        infinite-word task (for an LTL formula, pass
        :func:`hrspec.translators.ltl2dba.ltl_to_dba` of it).  See "Tasks" in the module
        docstring.
    assumption : None, DBA, sequence of DBA, Formula or str
        The environment's assumption ``ζ`` (all DBAs of a list must hold); None is ``true``.
    concept : {"aa", "winning", "cooperative", "naive"}, optional
        Default ``"aa"`` when an assumption is given, else ``"winning"`` (the same result).
    initial : vertex, history, or set of vertices / histories
        ``I``: a vertex id or name, a sequence of vertices (one history), or a set of those.
        Default: vertex 0.
    exits : iterable of vertices
        Where the play ends (exit sinks of a local game).
    read : {"env", "sys", "all"} or iterable of int
        Whose labels form the letters (default ``"env"``).
    parity_algorithm : {"zielonka", "spm"}
    blocking : bool
        Apply ``def:SolAA``'s blocking and the "done" convention (default True).
    max_vertices : int
        Product size limit.
    prune_done : bool
        For a finite-word task, leave the play after the task is done out of the product
        (:func:`hrspec.solver.aa.build_product_game`'s ``stop_when_done``) where that keeps
        the solution: always for ``winning``, ``cooperative`` and ``naive``, for ``aa`` when
        the environment meets its assumption alone from every vertex
        (:func:`hrspec.solver.aa.environment_always_wins`; the environment's values are then
        1 everywhere and are not computed).  Strategies and realizability are the same; the
        product is smaller (its vertex numbering differs).
    merge : bool
        Merge product vertices that differ only in an already-read letter
        (:func:`hrspec.solver.aa.build_product_game`'s ``merge``): the same solution on a
        smaller product; explanations then name one vertex of each merged set.

    Returns
    -------
    Solution
        Never raises for an unrealizable game: ``realizable`` is False and ``reason`` says why.
    """
    t0 = time.perf_counter()
    if concept is None:
        concept = "aa" if assumption is not None else "winning"
    if concept not in CONCEPTS:
        raise GameError(f"unknown solution concept {concept!r} (choose from {', '.join(CONCEPTS)})")
    task_aut = _task_automaton(task)
    dbas = _to_dbas(assumption)
    hists = _histories(arena, initial)
    exit_ids = frozenset(arena.index(x) if isinstance(x, str) else x for x in exits)
    for h in hists:
        for v in h[:-1]:
            if v in exit_ids:
                raise GameError(f"initial history continues after exit {arena.names[v]!r}")
    starts = [h[0] for h in hists]
    # the environment meets its assumption alone from every vertex: Val_2 = 1 everywhere
    alone = prune_done and concept == "aa" and environment_always_wins(
        arena, dbas, initial=starts, exits=exit_ids, read=read)
    stop = prune_done and not isinstance(task_aut, DBA) and (concept != "aa" or alone)
    game = build_product_game(arena, task_aut, dbas, initial=starts, exits=exit_ids,
                              read=read, max_vertices=max_vertices, stop_when_done=stop,
                              merge=merge)
    t1 = time.perf_counter()
    sys_adm = system_admissibility(game)
    env_adm = (_winning_everywhere(game, ENVIRONMENT) if alone
               else environment_admissibility(game) if dbas else None)
    t2 = time.perf_counter()
    n = game.num_vertices
    owner = game.arena.owner
    table: dict = {}
    env_region: set[Memory] = set()
    env_strategy: dict = {}
    switch: frozenset = frozenset()
    stats: dict = {"product_vertices": n, "product_edges": game.arena.num_edges}
    if concept == "aa":
        if env_adm is None:
            env_adm = environment_admissibility(game)
        parena, prio = aa_parity_game(game, sys_adm, env_adm, full=False)
        sol = solve_parity(parena, prio, parity_algorithm)
        stats.update(parity_vertices=parena.num_vertices, parity_edges=parena.num_edges,
                     parity_stats=dict(sol.stats))
        switch = frozenset(env_adm.dominated)
        for k in range(parena.num_vertices):
            p, c = k % n, k // n
            if sol.winner[k] == 0:
                if owner[p] == SYSTEM and sol.choice[k] >= 0:
                    table[(p, c)] = game.entered(p, sol.choice[k] % n)
            else:
                env_region.add(Memory(p, c))
                if owner[p] == ENVIRONMENT and sol.choice[k] >= 0:
                    env_strategy[Memory(p, c)] = game.entered(p, sol.choice[k] % n)
        witness = _witness_aa(game, sys_adm, env_adm, sol, n)
    elif concept in ("winning", "naive"):
        if concept == "winning":
            target = [p for p in range(n) if game.accept[p]]
            sol = (solve_buchi(game.arena, target, SYSTEM) if game.infinite
                   else solve_reachability(game.arena, target, SYSTEM))
        else:
            parena, prio = naive_parity_game(game)
            sol = solve_parity(parena, prio, parity_algorithm)
        for p in range(n):
            if sol.winner[p] == 0:
                if owner[p] == SYSTEM and sol.choice[p] >= 0:
                    table[(p, 0)] = game.entered(p, sol.choice[p])
            else:
                env_region.add(Memory(p, 0))
                if owner[p] == ENVIRONMENT and sol.choice[p] >= 0:
                    env_strategy[Memory(p, 0)] = game.entered(p, sol.choice[p])
        witness = _witness_plain(game, sol)
    else:  # cooperative
        sol = solve_cooperative(game.arena, system_objective(game))
        for p in range(n):
            if sol.winner[p] == 0:
                if owner[p] == SYSTEM and sol.choice[p] >= 0:
                    table[(p, 0)] = game.entered(p, sol.choice[p])
            else:
                env_region.add(Memory(p, 0))
        witness = None
    strategy = Strategy(game, table, switch, sys_adm.value, blocking)
    inits = tuple(strategy.start(h) for h in hists)
    realizable = all(m not in env_region for m in inits)
    reason = "" if realizable else _explain(game, concept, sys_adm, env_adm, inits, env_region,
                                            witness, task_aut, dbas)
    stats["seconds_product"] = t1 - t0
    stats["seconds_values"] = t2 - t1
    stats["seconds"] = time.perf_counter() - t0
    return Solution(concept, realizable, reason, strategy, inits, frozenset(env_region),
                    env_strategy, game, sys_adm, env_adm, stats)


def _winning_everywhere(game: ProductGame, player: int) -> Admissibility:
    """The admissibility data of a player whose value is 1 at every vertex (no dominated
    move, no help state)."""
    return Admissibility(player, array("b", [1]) * game.num_vertices, frozenset(), frozenset())


# --------------------------------------------------------------------------- explanations


def _witness_aa(game: ProductGame, sys_adm, env_adm, sol, n: int):
    """A function following the environment's winning strategy in the AA parity game."""
    owner = game.arena.owner
    v1 = sys_adm.value

    def step(k: int) -> int:
        p, c = k % n, k // n
        if owner[p] == ENVIRONMENT:
            ch = sol.choice[k]
            if ch >= 0:
                return ch
            t = next(iter(game.arena.successors(p)))
            return t + (n if c or (p, t) in env_adm.dominated else 0)
        for t in game.arena.successors(p):
            if v1[t] >= v1[p]:
                return t + c * n
        raise AssertionError  # pragma: no cover

    return step, n


def _witness_plain(game: ProductGame, sol):
    def step(p: int) -> int:
        ch = sol.choice[p]
        if game.arena.owner[p] == ENVIRONMENT and ch >= 0:
            return ch
        return next(iter(game.arena.successors(p)))

    return step, game.num_vertices


def _lasso(step, start: int) -> tuple[list[int], list[int]]:
    seen: dict[int, int] = {}
    path: list[int] = []
    k = start
    while k not in seen:
        seen[k] = len(path)
        path.append(k)
        k = step(k)
    i = seen[k]
    return path[:i], path[i:]


def _explain(game: ProductGame, concept: str, sys_adm, env_adm, inits, env_region, witness,
             task_aut, dbas) -> str:
    src = game.source
    names = src.names
    task = getattr(task_aut, "label", "") or "the task"
    ass = " & ".join(getattr(a, "label", "") or "the assumption" for a in dbas) if dbas else ""
    bad = next(m for m in inits if m in env_region)
    where = names[game.base[bad.vertex]]
    if sys_adm.value[bad.vertex] < 0:
        return (f"no play from {where} satisfies the task {task}, whatever both players do")
    if concept == "cooperative" or witness is None:  # pragma: no cover - value -1 covers it
        return f"no play from {where} satisfies the task {task}"
    step, n = witness
    start = bad.vertex + (bad.copy * n if concept == "aa" else 0)
    prefix, loop = _lasso(step, start)
    cyc_p = [k % n for k in loop]
    if any(game.tail[p] for p in cyc_p):
        x = names[game.base[cyc_p[0]]]
        if game.infinite:
            return (f"the environment can force the play to end at exit {x}, where the task "
                    f"{task} does not hold")
        return (f"the environment can force the play to end at exit {x} before the task {task} "
                "is satisfied")
    cycle = [names[game.base[p]] for p in cyc_p]
    cyc_text = " -> ".join(cycle + [cycle[0]])
    env_moves = []
    for k, k2 in zip(loop, loop[1:] + loop[:1]):
        p = k % n
        if game.arena.owner[p] == ENVIRONMENT and len(game.arena.successors(p)) > 1:
            mv = f"{names[game.base[p]]} -> {names[game.base[k2 % n]]}"
            if mv not in env_moves:
                env_moves.append(mv)
    how = f" (choosing {', '.join(env_moves)})" if env_moves else ""
    # The environment wins the cycle, so it never meets the task's Büchi set B1.
    outcome = "the task {} is violated" if game.infinite else "the task {} is never satisfied"
    head = (f"the environment may repeat the cycle {cyc_text} forever{how}, so "
            + outcome.format(task))
    if not dbas:
        return f"{head}: no assumption forbids it"
    if concept == "winning":
        return f"{head}: the concept 'winning' ignores the assumption {ass}"
    goal_hit = any(game.goal[p] for p in cyc_p)
    if concept == "naive":
        return f"{head}: this satisfies the assumption {ass}"
    if goal_hit:
        return f"{head}: this satisfies the assumption {ass}, so an admissible environment may do it"
    if all(p in env_adm.losing for p in cyc_p):
        return (f"{head}: the assumption {ass} cannot be satisfied any more there, so it does not "
                "constrain the environment")
    if any(p in env_adm.help for p in cyc_p):
        return (f"{head}: an admissible environment may wait for the system's help to satisfy "
                f"the assumption {ass}, and the system cannot give it without giving up the task")
    return (f"{head}: the system cannot play admissibly and force the task, although the cycle "
            f"violates the assumption {ass}")
