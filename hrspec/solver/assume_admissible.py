"""Assume-admissible synthesis on product games: ``Sol(G, I, φ, ζ)`` (the paper's ``def:SolAA``).

On a product game (:mod:`hrspec.games.product`) each player's objective is
prefix-independent, so each vertex has a value per player and moves are dominated or not
(:mod:`hrspec.solver.admissibility`).  :func:`aa_parity_game` builds the zero-sum game whose
winning strategies are the AA-winning ones (Brenguier, Raskin, Sankur 2015): the system wins
``Ω = Φ_1^adm ∧ (Φ_2^adm ⇒ φ1)``, a 4-priority max-parity condition on the product with a
copy bit (copy 1 = "the environment has taken a dominated move").  The reduction needs
``φ1 = GF B1`` only, not an absorbing ``B1``: it holds unchanged for infinite-word tasks.

:func:`solve_assume_admissible` solves one game once; the returned :class:`AASolution` holds
an :class:`AAStrategy` whose :meth:`AAStrategy.move` is a dictionary lookup plus an automaton
step, so a controller can call it at every step.


Tasks
-----
* **Finite-word** (a DFA, e.g. an LTLf formula translated by
  :func:`hrspec.translators.ltlf2dfa.ltlf_to_dfa`): the play satisfies the task when some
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

import sys
import time
from array import array
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from itertools import compress

from hrspec.automata.bdd import Guard, cube_literals, evaluate, manager
from hrspec.automata.dfa import DBA
from hrspec.errors import GameError
from hrspec.memo import MISSING, IdentityMemo
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena, LazyNames, csr_from_lists
from hrspec.games.product import (ProductGame, assumption_automata, build_product_game,
                                  read_mask)
from hrspec.solver.admissibility import Admissibility, admissibility
from hrspec.solver.attractor import AttractorWorkspace, reach_within, solve_reachability
from hrspec.solver.buchi import solve_buchi
from hrspec.solver.objectives import Buchi, Reach, solve_cooperative
from hrspec.solver.parity import solve_parity
from hrspec.solver.zero_sum import ZeroSumSolution

__all__ = ["CONCEPTS", "AA_PRIORITIES", "Memory", "AAStrategy", "AASolution", "Table",
           "solve_assume_admissible", "system_objective", "system_admissibility",
           "environment_admissibility", "environment_always_wins", "aa_parity_game",
           "naive_parity_game"]

CONCEPTS = ("aa", "winning", "cooperative", "naive")

#: Priorities of the AA parity game (max-parity, even = system).
AA_PRIORITIES = {"task": 4, "assumption": 3, "no_harm": 2, "other": 1}


# --------------------------------------------------------------------------- objectives


def system_objective(game: ProductGame) -> Reach | Buchi:
    """The system's objective ``φ1`` on the product: reach ``done`` for a finite-word task,
    Büchi on ``accept`` for an infinite-word task."""
    if game.infinite:
        return Buchi(frozenset(_members(game.accept)), SYSTEM)
    return Reach(frozenset(_members(game.done)), SYSTEM)


def system_admissibility(game: ProductGame) -> Admissibility:
    """Admissibility data of the system for the task (:func:`system_objective`)."""
    return admissibility(game.arena, system_objective(game))


def environment_admissibility(game: ProductGame) -> Admissibility:
    """Admissibility data of the environment for the assumption (Büchi on ``goal``)."""
    return admissibility(game.arena, Buchi(frozenset(_members(game.goal)), ENVIRONMENT))


def _members(mask: bytes) -> list[int]:
    return list(compress(range(len(mask)), mask))

def environment_always_wins(arena: Arena, assumption, *, initial: Iterable[int],
                            exits: Iterable[int] = (), read: str | Iterable[int] = "env") -> bool:
    """A sufficient condition for the environment to meet its assumption alone from every
    vertex of every product with ``arena`` played from ``initial``: it can force, from every
    vertex that such plays reach, a read vertex whose label takes every assumption DBA into
    an accepting state from any state (or an exit, where the play ends and the assumption
    counts as met).  Door liveness ``G F open(d)`` with the doors the environment's to set
    is the typical case.

    The last answers are memoised per arena, automata, starts, exits and read set (the
    targets of one context ask about the same arena and assumption); the memo holds the
    arena and automata, so no other object takes their ids while an entry lives."""
    dbas = assumption_automata(assumption)
    if not dbas:
        return True
    initial, exits = tuple(initial), tuple(exits)
    read = read if isinstance(read, str) else tuple(read)
    key = (id(arena), tuple(map(id, dbas)), frozenset(initial), frozenset(exits), read)
    owners = (arena, *dbas)
    answer = _ALONE.get(key, owners)
    if answer is MISSING:
        answer = _environment_always_wins(arena, dbas, initial, exits, read)
        _ALONE.put(key, owners, answer)
    return answer


_ALONE = IdentityMemo(64)


def _environment_always_wins(arena: Arena, dbas: tuple, initial: tuple, exits: tuple,
                             read: str | Iterable[int]) -> bool:
    """:func:`environment_always_wins`, computed."""
    holds = [_letter_test(_accepting_letters(d), d.atoms) for d in dbas]
    rmask = read_mask(arena, read)
    seeds = set(exits)
    seen = frozenset(a for d in dbas for a in d.atoms)
    verdict: dict[frozenset[str], bool] = {}
    labels = arena.labels
    for v in range(arena.num_vertices):
        if not rmask[v] or v in seeds:
            continue
        lab = labels[v] & seen
        ok = verdict.get(lab)
        if ok is None:
            ok = verdict[lab] = all(h(lab) for h in holds)
        if ok:
            seeds.add(v)
    if not seeds:
        return False
    jit = sys.modules.get("hrspec.solver.admissibility_jit")
    if jit is not None and jit.loaded():
        return jit.environment_reaches(arena, seeds, initial, exits)
    won = _mask(arena.num_vertices, AttractorWorkspace(arena).attract(ENVIRONMENT, sorted(seeds),
                                                                     None, None))
    return reach_within(arena, won, initial, set(exits))



def _letter_test(guard: Guard, atoms: tuple[str, ...]) -> Callable[[frozenset[str]], bool]:
    """``evaluate(guard, letter, atoms)`` as a function of the letter; a conjunction of
    literals is read off its atoms."""
    cube = cube_literals(guard)
    if cube is None:
        return lambda letter: evaluate(guard, letter, atoms)
    own = frozenset(atoms)  # atoms outside ``atoms`` count as false
    pos, neg = cube
    if not pos <= own:
        return lambda letter: False
    neg = neg & own
    return lambda letter: pos <= letter and neg.isdisjoint(letter)


def _accepting_letters(dba: DBA) -> Guard:
    """The letters on which every state of ``dba`` moves into an accepting state (a BDD)."""
    bdd = manager()
    good = bdd.true
    for q in range(dba.num_states):
        into = bdd.false
        for t, g in dba.edges[q]:
            if t in dba.accepting:
                into |= g
        good &= into
    return good


def _mask(n: int, members: Iterable[int]) -> bytearray:
    m = bytearray(n)
    for v in members:
        m[v] = 1
    return m


# --------------------------------------------------------------------------- reductions


def aa_parity_game(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
                   *, full: bool = True) -> tuple[Arena, Sequence[int]]:
    """The zero-sum max-parity game whose system-winning strategies are AA-winning.

    Vertex ``p`` (copy 0) and ``N + p`` (copy 1) for each product vertex ``p``
    (``N`` product vertices).  The system's dominated moves are deleted; the
    environment's dominated moves lead from copy 0 into copy 1, which it never leaves.
    With ``full=False`` copy 1 is left out when the environment has no dominated move
    (no play reaches it; e.g. a door-liveness assumption the environment meets alone).
    Priorities, with ``B1 = accept`` (``done`` for a finite-word task),
    ``A = goal ∪ L_2 ∪ H_2`` and ``M = L_1 ∪ H_1``:
    copy 0: 4 on ``B1``, 3 on ``A \\ B1``, 2 on ``M \\ (A ∪ B1)``, 1 elsewhere;
    copy 1 (only ``Φ_1^adm`` is left): 2 on ``B1 ∪ M``, 1 elsewhere.

    ``B1`` need not be absorbing.  Along a play without dominated moves each ``Val_i`` is
    eventually constant (it can only change at a vertex of the other player of value 0,
    and never returns to 0), so ``FG L_i ∨ GF H_i = GF M`` and
    ``¬(GF B2 ∨ FG L_2 ∨ GF H_2) = FG ¬A``; hence
    ``Ω = GF B1 ∨ (GF M ∧ FG ¬A)`` in copy 0 and ``Ω = GF (B1 ∪ M)`` in copy 1 for any
    Büchi set ``B1`` — which is what the priorities say.

    Returns
    -------
    (Arena, list of int)
        The parity arena (names ``"<product name>/0"`` and ``"/1"``) and its priorities.
    """
    if _compiled() is not None:
        return _aa_parity_arrays(game, sys_adm, env_adm, full)
    pa = game.arena
    n = pa.num_vertices
    owner = pa.owner
    ol, tl = pa.succ_offsets.tolist(), pa.succ_targets.tolist()
    v1, v2 = sys_adm.value.tolist(), env_adm.value.tolist()
    copies = 2 if full or env_adm.dominated else 1
    succs: list = [None] * (copies * n)
    for s in range(n):
        out = tl[ol[s]:ol[s + 1]]
        if owner[s] == SYSTEM:
            vs = v1[s]
            keep = [t for t in out if v1[t] >= vs]
            if not keep:  # pragma: no cover - values always keep a successor
                raise RuntimeError(f"AA reduction: system vertex {pa.names[s]!r} has only dominated moves")
            succs[s] = keep
            if copies == 2:
                succs[n + s] = [n + t for t in keep]
        else:
            vs = v2[s]
            succs[s] = [n + t if v2[t] < vs else t for t in out]
            if copies == 2:
                succs[n + s] = [n + t for t in out]
    h1, h2 = sys_adm.help, env_adm.help
    done, goal = game.accept, game.goal
    # L_i = {Val_i < 0}
    prio = [4 if done[s] else 3 if (goal[s] or v2[s] < 0 or s in h2)
            else 2 if (v1[s] < 0 or s in h1) else 1 for s in range(n)]
    if copies == 2:
        prio += [2 if (done[s] or v1[s] < 0 or s in h1) else 1 for s in range(n)]
    soff, stgt = csr_from_lists(succs)
    names = [f"{nm}/{c}" for c in range(copies) for nm in pa.names]
    parena = Arena.trusted(bytes(owner) * copies, soff, stgt, names, pa.labels * copies)
    return parena, prio


def _compiled():
    """The compiled product kernels' module once loaded in this process, else None: then
    the reductions run on numpy arrays too (the same games)."""
    jit = sys.modules.get("hrspec.games.product_jit")
    return jit if jit is not None and jit.loaded() else None


def _aa_parity_arrays(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
                      full: bool) -> tuple[Arena, Sequence[int]]:
    """:func:`aa_parity_game` on numpy arrays: the same arena and priorities (an
    ``array('i')``)."""
    import numpy as np

    jit = _compiled()
    pa = game.arena
    n = pa.num_vertices
    owner = np.frombuffer(pa.owner, np.uint8)
    off = np.frombuffer(pa.succ_offsets, np.int32) if n else np.zeros(1, np.int32)
    tgt = np.frombuffer(pa.succ_targets, np.int32) if len(pa.succ_targets) else np.zeros(0, np.int32)
    v1 = np.frombuffer(sys_adm.value, np.int8)
    v2 = np.frombuffer(env_adm.value, np.int8)
    copies = 2 if full or env_adm.dominated else 1
    soff, stgt, kept = jit.aa_edges(owner, off, tgt, v1, v2, SYSTEM, copies)
    if n and kept.min() == 0:  # pragma: no cover - values always keep a successor
        raise RuntimeError(f"AA reduction: system vertex {pa.names[int(kept.argmin())]!r} has "
                           "only dominated moves")
    h1 = _set_mask(np, n, sys_adm.help)
    h2 = _set_mask(np, n, env_adm.help)
    done = np.frombuffer(game.accept, np.uint8).astype(bool)
    goal = np.frombuffer(game.goal, np.uint8).astype(bool)
    m = (v1 < 0) | h1
    prio = np.where(done, 4, np.where(goal | (v2 < 0) | h2, 3, np.where(m, 2, 1)))
    if copies == 2:
        prio = np.concatenate((prio, np.where(done | m, 2, 1)))
    base_names = pa.names

    def name(k: int) -> str:
        return f"{base_names[k % n]}/{k // n}"

    names = LazyNames(copies * n, name)
    soff_a, stgt_a = jit.to_array(soff), jit.to_array(stgt)
    parena = Arena.trusted(bytes(pa.owner) * copies, soff_a, stgt_a, names, pa.labels * copies,
                           pred=jit.reverse(copies * n, soff, stgt))
    return parena, jit.to_array(prio)


def _set_mask(np, n: int, members: frozenset[int]):
    """A boolean numpy mask of a vertex set."""
    mask = np.zeros(n, bool)
    if members:
        mask[np.fromiter(members, np.int64, len(members))] = True
    return mask


def naive_parity_game(game: ProductGame) -> tuple[Arena, list[int]]:
    """The zero-sum game ``ζ ⇒ φ1`` as max-parity: 2 on ``accept`` (``B1``), 1 on ``goal``,
    0 elsewhere.

    Unsafe as a synthesis rule: the system may win by falsifying the assumption.
    """
    acc, goal = game.accept, game.goal
    return game.arena, [2 if acc[s] else 1 if goal[s] else 0 for s in range(game.num_vertices)]


# --------------------------------------------------------------------------- strategies


@dataclass(frozen=True, slots=True)
class Memory:
    """A strategy's memory after a history: the product vertex and the copy bit.

    Parameters
    ----------
    vertex : int
        Product vertex (see :class:`hrspec.games.product.ProductGame`).
    copy : int
        1 once the environment has taken a move dominated for its assumption, else 0
        (always 0 for concepts other than ``"aa"``).
    """

    vertex: int
    copy: int = 0

    def __post_init__(self) -> None:
        if self.copy not in (0, 1):
            raise GameError(f"memory: copy bit must be 0 or 1, not {self.copy!r}")


#: Memories of the first product vertices, shared by every strategy (a memory is a value:
#: equal ones are interchangeable), so that each solve does not make its own.
_SHARED_MEMORIES: dict[int, Memory] = {}
_SHARED_KEYS = 1 << 15


def _memory(vertex: int, copy: int) -> Memory:
    """``Memory(vertex, copy)``, the shared object for the first product vertices."""
    if type(vertex) is not int or type(copy) is not int or not 0 <= copy <= 1:
        return Memory(vertex, copy)
    key = 2 * vertex + copy
    mem = _SHARED_MEMORIES.get(key)
    if mem is None:
        mem = Memory(vertex, copy)
        if 0 <= key < _SHARED_KEYS:
            _SHARED_MEMORIES[key] = mem
    return mem


@dataclass(frozen=True, slots=True)
class AAStrategy:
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
    table: Mapping
    switch: frozenset
    sys_value: Sequence[int]
    blocking: bool = True
    _memories: dict[int, Memory] = field(default_factory=dict, init=False, compare=False,
                                         repr=False)
    _last: list = field(default_factory=list, init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.game, ProductGame):
            raise GameError("strategy: game must be a ProductGame")

    # -------------------------------------------------------------- memory
    def _vertex(self, v) -> int:
        n = self.game.source.num_vertices
        if type(v) is int and 0 <= v < n:
            return v
        if isinstance(v, str):
            return self.game.source.index(v)
        if not isinstance(v, int) or not 0 <= v < n:
            raise GameError(f"{v!r} is not a vertex of the game")
        return v

    def _at(self, vertex: int, copy: int) -> Memory:
        """The memory ``(vertex, copy)``, one object each (a play revisits them)."""
        key = 2 * vertex + copy
        if 0 <= key < _SHARED_KEYS:
            return _memory(vertex, copy)
        memories = self._memories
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
        # the last history asked about and its memory: a play asks about each extension
        last = self._last
        if last and len(hist) >= len(last[0]) and hist[:len(last[0])] == last[0]:
            mem = last[1]
            for v in hist[len(last[0]):]:
                mem = self.advance(mem, v)
        else:
            mem = self.start(hist)
        self._last[:] = [hist, mem]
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
class AASolution:
    """The result of :func:`solve_assume_admissible`.

    Parameters
    ----------
    concept : str
        One of :data:`CONCEPTS`.
    realizable : bool
        Whether the strategy wins (for the concept) from every initial history.
    reason : str
        One sentence saying why not ('' when realizable).
    strategy : AAStrategy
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
    strategy: AAStrategy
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
        """Shortcut for :meth:`AAStrategy.move`."""
        return self.strategy.move(history_or_state, env_move)

    def won(self, history_or_state) -> bool:
        """Shortcut for :meth:`AAStrategy.won`."""
        return self.strategy.won(history_or_state)

    @property
    def env_vertices(self) -> frozenset[int]:
        """Source-arena vertices of ``env_region``."""
        return frozenset(self.game.base[m.vertex] for m in self.env_region)


# --------------------------------------------------------------------------- solve


#: The one-vertex histories of the last frozensets of vertex ids :func:`_histories` read.
_STARTS = IdentityMemo(16)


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
    if type(initial) is frozenset and initial:  # the targets of one arena share their starts
        hit = _STARTS.get((id(arena), id(initial)), (arena, initial))
        if hit is not MISSING:
            return list(hit)
    if (isinstance(initial, (set, frozenset)) and initial
            and all(type(h) is int and 0 <= h < arena.num_vertices for h in initial)):
        out: list[tuple[int, ...]] = [(h,) for h in sorted(initial, key=repr)]  # vertex ids
        if type(initial) is frozenset:  # the entry holds both: their ids stay theirs
            _STARTS.put((id(arena), id(initial)), (arena, initial), tuple(out))
        return out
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


def solve_assume_admissible(arena: Arena, task, assumption=None, *, concept: str | None = None,
                            initial=None, exits: Iterable[Hashable] = (),
                            read: str | Iterable[int] = "env", parity_algorithm: str = "zielonka",
                            blocking: bool = True, max_vertices: int = 5_000_000,
                            prune_done: bool = False, merge: bool = False) -> AASolution:
    """``Sol(G, I, φ, ζ)``: solve one game for a solution concept.

    Parameters
    ----------
    arena : Arena
        The game (every non-exit vertex has a successor).
    task : DFA or DBA
        The task ``φ``: a DFA is a finite-word task, a DBA an infinite-word task (see
        "Tasks" in the module docstring; translate formulas first, :mod:`hrspec.translators`).
    assumption : None, DBA or sequence of DBA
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
        where that keeps the solution (every concept but ``aa``; ``aa`` when
        :func:`environment_always_wins`, and then the environment's values are not computed):
        the same strategies and realizability on a smaller product, numbered differently.
    merge : bool
        Merge product vertices that differ only in an already-read letter: the same solution
        on a smaller product; explanations then name one vertex of each merged set.

    Returns
    -------
    AASolution
        Never raises for an unrealizable game: ``realizable`` is False and ``reason`` says why.

    Raises
    ------
    GameError
        For bad input, among it a formula instead of an automaton.
    """
    t0 = time.perf_counter()
    concept = _concept(concept, assumption)
    dbas = assumption_automata(assumption)
    hists, exit_ids = _histories_and_exits(arena, initial, exits)
    starts = [h[0] for h in hists]
    # the environment meets its assumption alone from every vertex: Val_2 = 1 everywhere
    alone = prune_done and concept == "aa" and environment_always_wins(
        arena, dbas, initial=starts, exits=exit_ids, read=read)
    stop = prune_done and not isinstance(task, DBA) and (concept != "aa" or alone)
    game = build_product_game(arena, task, dbas, initial=starts, exits=exit_ids, read=read,
                              max_vertices=max_vertices, stop_when_done=stop, merge=merge)
    t1 = time.perf_counter()
    sys_adm = system_admissibility(game)
    env_adm = (_winning_everywhere(game, ENVIRONMENT) if alone
               else environment_admissibility(game) if dbas or concept == "aa" else None)
    t2 = time.perf_counter()
    stats: dict = {"product_vertices": game.num_vertices, "product_edges": game.arena.num_edges}
    found = (_solve_aa(game, sys_adm, env_adm or environment_admissibility(game),
                       parity_algorithm, stats) if concept == "aa"
             else _solve_cooperative(game) if concept == "cooperative"
             else _solve_zero_sum(game, concept, parity_algorithm))
    strategy = AAStrategy(game, found.table, found.switch, sys_adm.value, blocking)
    inits = _initial_memories(strategy, hists)
    realizable = found.env_region.isdisjoint(inits)
    reason = "" if realizable else _explain(game, concept, sys_adm, env_adm, inits,
                                            found.env_region, found.witness, task, dbas)
    stats.update(seconds_product=t1 - t0, seconds_values=t2 - t1,
                 seconds=time.perf_counter() - t0)
    return AASolution(concept, realizable, reason, strategy, inits, frozenset(found.env_region),
                      found.env_strategy, game, sys_adm, env_adm, stats)


def _initial_memories(strategy: AAStrategy, hists: list[tuple[int, ...]]) -> tuple[Memory, ...]:
    """``strategy.start(h)`` of every history (one-vertex histories read directly)."""
    get, at = strategy.game.initial.get, strategy._at
    shared = _SHARED_MEMORIES.get
    out = []
    for h in hists:
        p = get(h[0]) if len(h) == 1 else None
        if p is None:
            out.append(strategy.start(h))
        else:  # the shared memory when there is one (what ``at`` returns)
            mem = shared(2 * p) if type(p) is int and 0 <= 2 * p < _SHARED_KEYS else None
            out.append(at(p, 0) if mem is None else mem)
    return tuple(out)


class Table(Mapping):
    """An :class:`AAStrategy`'s ``table`` read from one list: ``(product vertex, copy)`` ->
    the chosen source vertex, ``moves[copy * n + vertex]`` (-1 where there is none); keys
    in that order. Equal to the dict of its items."""

    __slots__ = ("_moves", "_n")

    def __init__(self, moves: list[int], n: int) -> None:
        self._moves = moves
        self._n = n

    def get(self, key, default=None):
        p, c = key
        if 0 <= p < self._n and c >= 0:
            k = c * self._n + p
            if k < len(self._moves) and self._moves[k] >= 0:
                return self._moves[k]
        return default

    def __getitem__(self, key):
        w = self.get(key)
        if w is None:
            raise KeyError(key)
        return w

    def __iter__(self):
        n = self._n
        return ((k % n, k // n) for k, w in enumerate(self._moves) if w >= 0)

    def __len__(self) -> int:
        return sum(1 for w in self._moves if w >= 0)

    def __repr__(self) -> str:
        return repr(dict(self.items()))


class _Found:
    """What one concept's game gives: the system's moves ``table``, the environment's region
    and strategy, the copy-bit ``switch`` and a ``witness`` for explanations."""

    __slots__ = ("table", "env_region", "env_strategy", "switch", "witness")

    def __init__(self) -> None:
        self.table: dict[tuple[int, int], int] | Table = {}
        self.env_region: set[Memory] = set()
        self.env_strategy: dict[Memory, int] = {}
        self.switch: frozenset = frozenset()
        self.witness: tuple[Callable[[int], int], int] | None = None

    def read(self, game: ProductGame, sol: ZeroSumSolution, n: int, env: bool = True) -> None:
        """Fill ``table`` (and ``env_region``, ``env_strategy`` with ``env``) from a solution
        of a game whose vertex ``k`` is product vertex ``k % n`` in copy ``k // n``."""
        if getattr(game.moves, "entered", None) is not None and _compiled() is not None:
            return self._read_arrays(game, sol, n, env)
        owner = game.arena.owner
        table: dict[tuple[int, int], int] = {}
        self.table = table
        for k in range(len(sol.winner)):
            p, c = k % n, k // n
            if sol.winner[k] == 0:
                if owner[p] == SYSTEM and sol.choice[k] >= 0:
                    table[(p, c)] = game.entered(p, sol.choice[k] % n)
            else:
                self.env_region.add(Memory(p, c))
                if env and owner[p] == ENVIRONMENT and sol.choice[k] >= 0:
                    self.env_strategy[Memory(p, c)] = game.entered(p, sol.choice[k] % n)


    def _read_arrays(self, game: ProductGame, sol: ZeroSumSolution, n: int, env: bool) -> None:
        """:meth:`read` on numpy arrays, for a product the compiled exploration built."""
        import numpy as np

        jit = _compiled()
        size = len(sol.winner)
        winner = np.frombuffer(bytes(sol.winner), np.uint8)
        choice = np.asarray(sol.choice, np.int64)
        k = np.arange(size, dtype=np.int64)
        p, c = k % n, k // n
        owner = np.frombuffer(game.arena.owner, np.uint8)[p]
        sys_k = (winner == 0) & (owner == SYSTEM) & (choice >= 0)
        moves = np.full(size, -1, np.int64)
        moves[sys_k] = jit.entered_many(game, p[sys_k], choice[sys_k] % n)
        self.table = Table(moves.tolist(), n)
        lost = winner != 0
        self.env_region.update(map(_memory, p[lost].tolist(), c[lost].tolist()))
        if env:
            env_k = lost & (owner == ENVIRONMENT) & (choice >= 0)
            ws = jit.entered_many(game, p[env_k], choice[env_k] % n)
            self.env_strategy.update(zip(map(_memory, p[env_k].tolist(), c[env_k].tolist()),
                                         ws.tolist()))


def _solve_aa(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
              parity_algorithm: str, stats: dict) -> _Found:
    """The AA concept: the system's winning strategy of :func:`aa_parity_game`."""
    n = game.num_vertices
    parena, prio = aa_parity_game(game, sys_adm, env_adm, full=False)
    sol = solve_parity(parena, prio, parity_algorithm)
    stats.update(parity_vertices=parena.num_vertices, parity_edges=parena.num_edges,
                 parity_stats=dict(sol.stats))
    found = _Found()
    found.switch = frozenset(env_adm.dominated)
    found.read(game, sol, n)
    found.witness = _witness_aa(game, sys_adm, env_adm, sol, n)
    return found


def _solve_zero_sum(game: ProductGame, concept: str, parity_algorithm: str) -> _Found:
    """``winning`` (the task alone) or ``naive`` (``ζ ⇒ φ``) as a zero-sum game."""
    n = game.num_vertices
    if concept == "winning":
        target = [p for p in range(n) if game.accept[p]]
        sol = (solve_buchi(game.arena, target, SYSTEM) if game.infinite
               else solve_reachability(game.arena, target, SYSTEM))
    else:
        parena, prio = naive_parity_game(game)
        sol = solve_parity(parena, prio, parity_algorithm)
    found = _Found()
    found.read(game, sol, n)
    found.witness = _witness_plain(game, sol)
    return found


def _solve_cooperative(game: ProductGame) -> _Found:
    """``cooperative``: some play satisfies the task (no environment strategy, no witness)."""
    sol = solve_cooperative(game.arena, system_objective(game))
    found = _Found()
    found.read(game, sol, game.num_vertices, env=False)
    return found


def _concept(concept: str | None, assumption) -> str:
    """The solution concept: by default ``aa`` with an assumption, else ``winning``."""
    if concept is None:
        return "aa" if assumption is not None else "winning"
    if concept not in CONCEPTS:
        raise GameError(f"unknown solution concept {concept!r} (choose from {', '.join(CONCEPTS)})")
    return concept


def _histories_and_exits(arena: Arena, initial, exits: Iterable[Hashable]
                         ) -> tuple[list[tuple[int, ...]], frozenset[int]]:
    """The initial histories and the exits as vertex ids; no history continues after an exit."""
    hists = _histories(arena, initial)
    exit_ids = frozenset(_exit_id(arena, x) for x in exits)
    for h in hists:
        for v in h[:-1]:
            if v in exit_ids:
                raise GameError(f"initial history continues after exit {arena.names[v]!r}")
    return hists, exit_ids


def _exit_id(arena: Arena, x: Hashable) -> int:
    """The vertex id of an exit given by id or name."""
    if isinstance(x, str):
        return arena.index(x)
    if isinstance(x, bool) or not isinstance(x, int):
        raise GameError(f"exit {x!r} is not a vertex of the arena")
    return x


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
