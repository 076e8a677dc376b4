"""Product games: an arena times a task automaton times the assumption's automata.

Reading convention: an automaton reads the *label* of a vertex when the play enters it, for
the vertices selected by ``read`` (default ``"env"``: the environment vertices, i.e. the
play's letters ``(x, y)`` of a game graph).  The automaton component of product vertex
``(v, q)`` is the state reached after reading the history *including* ``v``.  Only vertices
reachable from the initial vertices are built.

:func:`build_product_game` multiplies an arena with a task automaton (a DFA for a
finite-word task, a deterministic Büchi automaton for an infinite-word one) and the
assumption's deterministic Büchi automata (docs/semantics.md):

* a task DFA is frozen once it accepts (:class:`FrozenTask`), so the system objective is
  reachability of the absorbing set ``done`` of product vertices whose DFA state accepts;
* a task DBA is read like an assumption DBA: the system objective is Büchi on the set
  ``accept`` of vertices that read a letter into an accepting DBA state (not absorbing);
* the assumption ``ζ = ∧_k GF B_k`` (one DBA per conjunct, or one DBA) becomes Büchi on the
  vertices ``goal`` of a counter product (as :func:`hrspec.solver.buchi.degeneralize` builds
  it) when there is more than one DBA; without an assumption ``goal`` is every vertex;
* every *exit* vertex leads to an absorbing *tail* vertex that reads no letter: the play ends
  at the exit, the task holds iff its automaton is in an accepting state there, and the
  assumption counts as satisfied (tails are in every assumption Büchi set) — "Local games end
  at their exits".

The construction runs in named passes: the arena with its exits made absorbing
(:func:`_augmented`), the label classes each automaton reads (:class:`_StateTable`), the
exploration of the reachable vertices (:func:`_explore`), the task's sets
(:func:`_task_sets`), the assumption's Büchi sets (:func:`_assumption_sets`), the counter
copies of several assumption DBAs (:func:`_counter_copies`) and the moves of each vertex
(:func:`_moves`).  The vertex numbering is the one of the step-by-step construction: the
product of the augmented arena with the automata in breadth-first order, then the counter
copies ``p * k + j`` when there are ``k >= 2`` assumption DBAs.  The augmented arena of
``(arena, exits, read)`` is cached, so solving the same arena for several tasks builds it once.
Once the compiled kernels of :mod:`hrspec.games.product_jit` are loaded, products with at most
one assumption DBA are explored there: the same product game.
"""

from __future__ import annotations

import sys
from array import array
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.logic.ast import Formula
from hrspec.memo import MISSING, IdentityMemo

__all__ = ["DeterministicAutomaton", "FrozenTask", "Moves", "ProductGame", "build_product_game",
           "assumption_automata", "read_mask"]


@runtime_checkable
class DeterministicAutomaton(Protocol):
    """What a product needs of an automaton (``hrspec.automata.dfa.DFA`` / ``DBA`` fit).

    An automaton may also name the ``atoms`` it reads; the product then memoises its steps
    per letter restricted to them.
    """

    initial: int
    accepting: frozenset[int]

    @property
    def num_states(self) -> int: ...  # pragma: no cover - protocol

    def step(self, state: int, letter: frozenset[str]) -> int: ...  # pragma: no cover - protocol


_NOT_BIT = bytes([1, 0]) + bytes(254)


def read_mask(arena: Arena, read: str | Iterable[int]) -> bytes:
    """Which vertices' labels the automata read: ``"env"``, ``"sys"``, ``"all"`` or a vertex set."""
    n = arena.num_vertices
    if read == "env":  # owners are 0 or 1: the environment's vertices are the 1s
        return bytes(arena.owner)
    if read == "sys":
        return bytes(arena.owner).translate(_NOT_BIT)
    if read == "all":
        return bytes([1]) * n
    if isinstance(read, str):
        raise GameError(f"read must be 'env', 'sys', 'all' or a vertex set, not {read!r}")
    mask = bytearray(n)
    for v in read:
        if not isinstance(v, int) or not 0 <= v < n:
            raise GameError(f"read: {v!r} is not a vertex")
        mask[v] = 1
    return bytes(mask)


def assumption_automata(assumption) -> tuple:
    """The assumption's automata as a tuple: ``()`` for None, one DBA, or a sequence of DBAs."""
    if assumption is None:
        return ()
    if isinstance(assumption, (list, tuple)):
        return tuple(assumption)
    return (assumption,)


class FrozenTask:
    """A DFA that stays in its accepting states (the absorbing "done" flag).

    Plays are non-empty, so the empty word never counts as done: the frozen automaton starts
    in an extra state ``dfa.num_states`` ("nothing read yet") even when the DFA accepts ε.
    """

    __slots__ = ("dfa", "initial", "accepting")

    def __init__(self, dfa) -> None:
        self.dfa = dfa
        self.initial: int = dfa.num_states
        self.accepting: frozenset[int] = frozenset(dfa.accepting)

    @property
    def num_states(self) -> int:
        """The DFA's states and the extra initial state."""
        return self.dfa.num_states + 1

    @property
    def atoms(self) -> tuple[str, ...] | None:
        """The DFA's atoms (None when it does not say: it may read any atom)."""
        atoms = getattr(self.dfa, "atoms", None)
        return None if atoms is None else tuple(atoms)

    def step(self, state: int, letter: frozenset[str]) -> int:
        """The successor of ``state`` on ``letter``; an accepting state is its own successor."""
        if state == self.initial:
            return self.dfa.step(self.dfa.initial, letter)
        if state in self.accepting:
            return state
        return self.dfa.step(state, letter)


@dataclass(frozen=True, slots=True)
class ProductGame:
    """Arena × task automaton × assumption DBAs (× counter), with exits made absorbing.

    Parameters
    ----------
    arena : Arena
        The product arena (vertex ids are *product vertices*).
    source : Arena
        The game's own arena.
    base : array('i')
        Product vertex -> vertex of ``source`` (a tail maps to its exit).
    task_state : array('i')
        Product vertex -> state of the task automaton.
    assumption_states : tuple of array('i')
        Per assumption DBA, product vertex -> its state.
    counter : array('i')
        Product vertex -> degeneralisation counter (0 when there are < 2 DBAs).
    done : bytes
        Mask of the vertices where the task is satisfied for good (absorbing): a finite-word
        task's accepting vertices; for an infinite-word task only the exits and tails where
        its DBA accepts (the play ends there).
    goal : bytes
        Mask of the assumption's Büchi set (every vertex when there is no assumption).
    tail : bytes
        Mask of the absorbing vertices after an exit (the play has ended).
    exits : frozenset of int
        Exit vertices of ``source``.
    initial : dict
        Initial vertex of ``source`` -> its product vertex.
    moves : Moves
        ``moves[p][w]`` is the product successor of ``p`` entering source vertex ``w``.
    task, assumptions
        The automata.
    read : bytes
        Mask over ``source`` of the vertices whose labels the automata read.
    accept : bytes
        Mask of the system's Büchi set ``B1`` (the task holds iff the play visits it
        infinitely often); empty (the default) stands for ``done`` and is only allowed for a
        finite task.
    infinite : bool
        Whether the task is an infinite-word task (a DBA).
    stopped : bytes
        Mask of the vertices where the product stops (``stop_when_done``: the task is done;
        a self-loop, and a strategy's memory stays there); empty when nothing stops.
    merged : bool
        Whether equivalent vertices were merged (``merge``): then ``base[p]`` is one of the
        source vertices product vertex ``p`` stands for.
    """

    arena: Arena
    source: Arena
    base: array
    task_state: array
    assumption_states: tuple[array, ...]
    counter: array
    done: bytes
    goal: bytes
    tail: bytes
    exits: frozenset[int]
    initial: dict
    moves: Sequence[dict] = field(repr=False)
    task: object = field(repr=False, default=None)
    assumptions: tuple = field(repr=False, default=())
    read: bytes = b""
    accept: bytes = b""
    infinite: bool = False
    stopped: bytes = b""
    merged: bool = False

    def __post_init__(self) -> None:
        n = self.arena.num_vertices
        if not isinstance(self.infinite, bool):
            raise GameError(f"product game: infinite must be a bool, not {self.infinite!r}")
        if not self.accept:
            if self.infinite:
                raise GameError("product game: an infinite-word task needs its Büchi set accept")
            object.__setattr__(self, "accept", self.done)
        elif len(self.accept) != n:
            raise GameError("product game: accept needs one entry per product vertex")
        for name in ("base", "task_state", "counter", "done", "goal", "tail", "moves"):
            if len(getattr(self, name)) != n:
                raise GameError(f"product game: {name} needs one entry per product vertex")
        if any(len(s) != n for s in self.assumption_states):
            raise GameError("product game: assumption_states need one entry per product vertex")
        if self.stopped and len(self.stopped) != n:
            raise GameError("product game: stopped needs one entry per product vertex")

    @property
    def num_vertices(self) -> int:
        """Number of product vertices."""
        return self.arena.num_vertices

    def entered(self, p: int, q: int) -> int:
        """The source vertex the move from product vertex ``p`` to its successor ``q``
        enters (``base[q]`` unless vertices were merged)."""
        if self.merged:
            for w, t in self.moves[p].items():
                if t == q:
                    return w
        return self.base[q]  # also a tail's or a stopped vertex's loop

    def describe(self, p: int) -> str:
        """The automaton part of product vertex ``p``, readably (``task=1 assume=0``)."""
        parts = [f"task={self.task_state[p]}"]
        if len(self.assumption_states) == 1:
            parts.append(f"assume={self.assumption_states[0][p]}")
        elif self.assumption_states:
            parts.append("assume=" + ",".join(str(s[p]) for s in self.assumption_states))
            parts.append(f"count={self.counter[p]}")
        if self.tail[p]:
            parts.append("ended")
        return " ".join(parts)

    def vertex_after(self, history: Sequence[int]) -> int:
        """The product vertex a history leads to.

        Parameters
        ----------
        history : sequence of int
            A non-empty sequence of ``source`` vertices, starting at an initial vertex.

        Raises
        ------
        GameError
            If the history is empty, does not start at an initial vertex, or takes a move
            that is not one of the product (a non-edge, or a move after the play ended).
        """
        if not history:
            raise GameError("product game: empty history")
        names = self.source.names
        p = self.initial.get(history[0])
        if p is None:
            raise GameError(f"product game: history starts at {history[0]!r}, which is not an "
                            "initial vertex")
        for pos, v in enumerate(history[1:], 1):
            q = self.moves[p].get(v)
            if q is None:
                target = names[v] if isinstance(v, int) and 0 <= v < len(names) else repr(v)
                raise GameError(f"product game: position {pos}: {names[self.base[p]]!r} -> "
                                f"{target!r} is not an edge of the product")
            p = q
        return p


def build_product_game(arena: Arena, task, assumption=None, *, initial: Iterable[int],
                       exits: Iterable[int] = (), read: str | Iterable[int] = "env",
                       max_vertices: int = 5_000_000, stop_when_done: bool = False,
                       merge: bool = False) -> ProductGame:
    """Build the product game of an arena, a task automaton and assumption DBAs.

    Parameters
    ----------
    arena : Arena
    task : DFA or DBA
        A DFA is a finite-word task: it is satisfied once the letters read so far (at least
        one) are accepted.  A DBA is an infinite-word task: it is satisfied when its run
        over the play's letters visits an accepting state infinitely often, or when the
        play ends at an exit where the DBA is in an accepting state.
    assumption : None, DBA or sequence of DBA
        Büchi assumptions, all to hold (a conjunction); None means ``true``.
    initial : iterable of int
        Initial vertices of ``arena`` (each reads its own label first).
    exits : iterable of int
        Vertices where the play ends (their edges are ignored).
    read : {"env", "sys", "all"} or iterable of int
        Whose labels the automata read (see the module docstring).  Task and assumption
        read the same letters: the labels of the selected vertices in play order, starting
        with the initial vertex's; a vertex that is not read leaves every automaton where
        it is and is in no Büchi set.
    max_vertices : int
        Size limit of the product.
    stop_when_done : bool
        For a finite-word task: a vertex where the task is done (outside the exits) loops on
        itself instead of reaching its successors (through its counter copies when there are
        several assumption DBAs) and counts as meeting the assumption, like a tail
        (``ProductGame.stopped``; a strategy's memory stays there, whatever the play does).
    merge : bool
        Vertices of the arena with the same owner, the same successors and the same read
        flag whose letters leave every automaton in the same states are one product vertex
        (an environment vertex's door state, once read, changes nothing else).  Values,
        dominated moves, help states and the AA game are the same up to this quotient;
        ``base`` holds one vertex of each merged set, ``moves`` every arena vertex.  When
        two successors of one vertex would merge (help states count successors), the
        product is built unmerged.

    Returns
    -------
    ProductGame

    Raises
    ------
    GameError
        If the task or an assumption is not a deterministic automaton (translate a formula
        first), or an exit or initial vertex is not a vertex of the arena.
    LimitExceededError
        If more than ``max_vertices`` product vertices are reachable.

    """
    dbas = assumption_automata(assumption)
    for role, a in (("task", task), *(("assumption", d) for d in dbas)):
        _check_automaton(role, a)
    n0 = arena.num_vertices
    ex = sorted(set(exits))
    for x in ex:
        if not isinstance(x, int) or not 0 <= x < n0:
            raise GameError(f"exit {x!r} is not a vertex of the arena")
    rmask = read_mask(arena, read)
    aug = _augmented(arena, ex, rmask)
    infinite = isinstance(task, DBA)
    inits = sorted(set(initial))
    stop = stop_when_done and not infinite
    layer = _product(aug, task, dbas, ex, inits, max_vertices, stop, merge)
    if layer is None:  # two successors of one vertex merged: the quotient could change help states
        merge = False
        layer = _product(aug, task, dbas, ex, inits, max_vertices, stop, merge)
    if layer is None:  # pragma: no cover - an unmerged exploration always completes
        raise RuntimeError("product: the unmerged exploration did not complete")
    off, tgt, pred = layer.csr or (*csr_from_lists(layer.succ), None)
    garena = Arena.trusted(layer.owner, off, tgt, layer.names, layer.labels, pred=pred)
    return ProductGame(garena, arena, layer.base, layer.states[0], tuple(layer.states[1:]),
                       layer.counter, layer.done, layer.goal, layer.tail, frozenset(ex),
                       layer.initial, layer.moves, task, dbas, bytes(rmask),
                       layer.accept if infinite else layer.done, infinite,
                       bytes(layer.stopped) if stop else b"", merge)


def _product(aug: _Augmented, task, dbas: tuple, ex: list[int], inits: list[int],
             max_vertices: int, stop: bool, merge: bool) -> _Layer | None:
    """The passes after the augmented arena: label classes, exploration, the task's and the
    assumption's sets, counter copies and moves; None when merging would merge two
    successors of one vertex."""
    infinite = isinstance(task, DBA)
    table = _StateTable(aug, (task if infinite else FrozenTask(task), *dbas))
    vkey, nkeys = _merge_keys(aug, ex) if merge else (range(aug.num_vertices), aug.num_vertices)
    jit = sys.modules.get("hrspec.games.product_jit")
    if jit is not None and len(dbas) <= 1 and jit.loaded():
        compiled = jit.product(aug, table, vkey, nkeys, ex, inits, max_vertices, stop, merge,
                               task, dbas, _Layer())
        if compiled is not NotImplemented:
            return compiled
    found = _explore(aug, table, vkey, nkeys, inits, ex, max_vertices, stop, merge)
    if found is None:
        return None
    layer = _product_vertices(aug, table, found)
    comps = [[t[i] for t in table.qtuples] for i in range(len(table.automata))]
    layer.done, layer.accept = _task_sets(aug, ex, found, comps[0], task.accepting, infinite)
    goals = _assumption_sets(aug, found, dbas, comps[1:])
    if len(dbas) <= 1:
        layer.goal = bytes([1]) * len(found.kv) if not dbas else goals[0]
        layer.counter = array("i", [0]) * len(found.kv)
    else:
        layer = _counter_copies(layer, goals, merge)
    layer.moves = _moves(aug, found, layer, max(len(dbas), 1))
    return layer


def _check_automaton(role: str, aut) -> None:
    if isinstance(aut, (str, Formula)):
        translator = "ltlf_to_dfa" if role == "task" else "ltl_to_dba"
        raise GameError(f"{role}: expected a DFA or DBA, not the formula {str(aut)!r}; "
                        f"translate it first (hrspec.translators: {translator})")
    if not all(hasattr(aut, x) for x in ("initial", "accepting", "step", "num_states")):
        raise GameError(f"{role}: not a deterministic automaton: {aut!r}")


# --------------------------------------------------------------------------- exits and tails


class _Augmented:
    """The arena with exits made absorbing (exit -> tail -> tail), as plain lists.

    ``num_sources`` vertices of the arena, then one tail per exit.  ``succs[v]``
    successors; ``base[v]`` source vertex (a tail -> its exit); ``cls[v]`` the index in
    ``classes`` of the label read at ``v`` or -1 (not read; tails read nothing); ``read[v]``
    1 if read.
    """

    __slots__ = ("num_vertices", "num_sources", "succs", "names", "labels", "owner", "base",
                 "cls", "classes", "read", "arrays", "merge_keys")

    num_vertices: int
    num_sources: int
    succs: list[list[int]]
    names: list[str]
    labels: list[frozenset[str]]
    owner: bytes
    base: list[int]
    cls: list[int]
    classes: list[frozenset[str]]
    read: bytes
    arrays: tuple | None
    merge_keys: tuple[list[int], int] | None


_AUG_CACHE = IdentityMemo(64)


def _augmented(arena: Arena, ex: list[int], rmask: bytes) -> _Augmented:
    """The augmented arena of ``(arena, exits, read mask)``, cached per arena object.

    The memo keeps the last 64, keyed by ``id(arena)``; each entry holds its arena (checked
    with ``is``), so no other object takes that id while the entry lives."""
    key = (id(arena), tuple(ex), rmask)
    hit = _AUG_CACHE.get(key, (arena,))
    if hit is not MISSING:
        return hit
    n0 = arena.num_vertices
    off, tgt = arena.succ_offsets.tolist(), arena.succ_targets.tolist()
    succs = [tgt[off[v]:off[v + 1]] for v in range(n0)]
    for i, x in enumerate(ex):
        succs[x] = [n0 + i]
    succs += [[n0 + i] for i in range(len(ex))]
    aug = _Augmented()
    aug.arrays = None  # the compiled exploration's arrays, made on its first use
    aug.merge_keys = None
    aug.num_vertices, aug.num_sources, aug.succs = n0 + len(ex), n0, succs
    aug.names = list(arena.names) + _tail_names(arena, ex)
    aug.labels = list(arena.labels) + [frozenset() for _ in ex]
    aug.owner = bytes(arena.owner) + bytes(arena.owner[x] for x in ex)
    aug.base = list(range(n0)) + ex
    cid: dict[frozenset[str], int] = {}
    aug.classes = []
    aug.cls = []
    for v in range(n0):
        if rmask[v]:
            lab = aug.labels[v]
            c = cid.get(lab)
            if c is None:
                c = cid[lab] = len(aug.classes)
                aug.classes.append(lab)
            aug.cls.append(c)
        else:
            aug.cls.append(-1)
    aug.cls += [-1] * len(ex)
    aug.read = bytes(rmask) + bytes(len(ex))
    _AUG_CACHE.put(key, (arena,), aug)
    return aug


def _tail_names(arena: Arena, ex: list[int]) -> list[str]:
    """``"<exit>#end"`` per exit, primed until it is a new name."""
    used = set(arena.names)
    names = []
    for x in ex:
        nm = f"{arena.names[x]}#end"
        while nm in used:
            nm += "'"
        used.add(nm)
        names.append(nm)
    return names


# --------------------------------------------------------------------------- read masks


class _StateTable:
    """The automata's combined states, interned as ids, and their transitions.

    Each automaton reads its own atoms only: its steps are memoised per (state, label class
    restricted to those atoms), and label classes that every automaton reads alike are
    merged (``rep`` holds one label class of each merged class, ``cls[v]`` the merged class
    read at augmented vertex ``v`` or -1).  ``trans[q * ncls + c]`` is the id after reading
    merged class ``c`` in combined state ``q``; ``qtuples[q]`` the states it stands for.
    """

    __slots__ = ("automata", "reads", "pids", "rep", "cls", "ncls", "qtuples", "qids", "trans",
                 "classes")

    def __init__(self, aug: _Augmented, automata: tuple) -> None:
        self.automata = automata
        self.classes = aug.classes
        projections = [_projection(aug.classes, a) if type(a) is FrozenTask
                       else _kept_projection(aug.classes, a) for a in automata]
        self.reads = [read for _, read in projections]
        self.pids = [pid for pid, _ in projections]
        merged: dict[tuple[int, ...], int] = {}
        self.rep: list[int] = []
        to_merged = []
        for c, key in enumerate(zip(*(pid for pid, _ in projections))):
            j = merged.get(key)
            if j is None:
                j = merged[key] = len(self.rep)
                self.rep.append(c)
            to_merged.append(j)
        self.cls = [to_merged[c] if c >= 0 else -1 for c in aug.cls]
        self.ncls = len(self.rep)
        q0 = tuple(a.initial for a in automata)
        self.qtuples: list[tuple[int, ...]] = [q0]
        self.qids: dict[tuple[int, ...], int] = {q0: 0}
        self.trans: dict[int, int] = {}

    def step(self, q: int, c: int) -> int:
        """The combined state after reading merged class ``c`` in ``q`` (computed once)."""
        qs = self.qtuples[q]
        lab = self.rep[c]
        nxt = tuple(r(qs[i], lab) for i, r in enumerate(self.reads))
        r = self.qids.get(nxt)
        if r is None:
            r = self.qids[nxt] = len(self.qtuples)
            self.qtuples.append(nxt)
        self.trans[q * self.ncls + c] = r
        return r


def _kept_projection(classes: list[frozenset[str]], aut
                     ) -> tuple[list[int], Callable[[int, int], int]]:
    """:func:`_projection`, kept per automaton and list of label classes (the targets of one
    context read the same assumption on the same arena); the memo holds both objects."""
    key = (id(classes), id(aut))
    out = _PROJECTIONS.get(key, (classes, aut))
    if out is MISSING:
        out = _projection(classes, aut)
        _PROJECTIONS.put(key, (classes, aut), out)
    return out


_PROJECTIONS = IdentityMemo(64)


def _projection(classes: list[frozenset[str]], aut) -> tuple[list[int], Callable[[int, int], int]]:
    """``(pid, read)``: ``pid[c]`` numbers label class ``c`` restricted to the automaton's
    atoms (all of them when it does not name its atoms); ``read(q, c)`` is the automaton's
    successor of ``q`` on class ``c``, memoised per state and restricted class."""
    atoms = getattr(aut, "atoms", None)
    keep = None if atoms is None else frozenset(atoms)
    ids: dict[frozenset[str], int] = {}
    letters: list[frozenset[str]] = []
    pid = []
    for lab in classes:
        key = lab if keep is None else lab & keep
        i = ids.get(key)
        if i is None:
            i = ids[key] = len(letters)
            letters.append(key)
        pid.append(i)
    width = len(letters)
    memo: dict[int, int] = {}
    get = memo.get
    autstep = aut.step

    def read(q: int, c: int) -> int:
        p = pid[c]
        k = q * width + p
        r = get(k)
        if r is None:
            r = memo[k] = autstep(q, letters[p])
        return r

    return pid, read


def _merge_keys(aug: _Augmented, ex: list[int]) -> tuple[list[int], int]:
    """Vertices keyed by (owner, read flag, successors) instead of identity; an exit and its
    tail have the same successors, so exits and tails are kept apart."""
    if aug.merge_keys is not None:  # the exits are part of the augmented arena's key
        return aug.merge_keys
    n0 = aug.num_sources
    exits_at = set(ex)
    same: dict[tuple, int] = {}
    vkey = [same.setdefault((aug.owner[v], aug.read[v], 2 if v >= n0 else v in exits_at,
                             tuple(aug.succs[v])), len(same)) for v in range(aug.num_vertices)]
    aug.merge_keys = (vkey, len(same))
    return aug.merge_keys


# --------------------------------------------------------------------------- exploration


class _Explored:
    """The reachable product: ``kv[p]`` augmented vertex and ``kq[p]`` combined state of
    product vertex ``p``; ``succ[p]`` its successors (without repeats when merged) and
    ``full[p]`` aligned with the arena successors; ``stopped[p]`` 1 where it stops;
    ``initial`` maps each initial arena vertex to its product vertex."""

    __slots__ = ("kv", "kq", "succ", "full", "stopped", "initial")

    def __init__(self) -> None:
        self.kv: list[int] = []
        self.kq: list[int] = []
        self.succ: list[list[int]] = []
        self.full: list[list[int]] = []
        self.stopped = bytearray()
        self.initial: dict[int, int] = {}


def _explore(aug: _Augmented, table: _StateTable, vkey: Sequence[int], nkeys: int,
             inits: list[int], ex: list[int], max_vertices: int, stop: bool, merge: bool
             ) -> _Explored | None:
    """Breadth-first exploration of the reachable product vertices; None when merging would
    merge two successors of one vertex."""
    found = _Explored()
    kv, kq = found.kv, found.kq
    index: dict[int, int] = {}
    acls, ncls, asucc = table.cls, table.ncls, aug.succs
    tget, iget, step = table.trans.get, index.get, table.step
    for v in inits:
        if not isinstance(v, int) or not 0 <= v < aug.num_vertices:
            raise GameError(f"product: initial vertex {v!r} is not a vertex")
        c = acls[v]
        q = 0 if c < 0 else tget(c, -1)
        if q < 0:
            q = step(0, c)
        key = q * nkeys + vkey[v]
        p = iget(key)
        if p is None:
            _check_size(len(kv), max_vertices)
            p = index[key] = len(kv)
            kv.append(v)
            kq.append(q)
        found.initial[v] = p
    if not found.initial:
        raise GameError("product: no initial vertex")
    inside = bytearray([1]) * aug.num_sources + bytearray(aug.num_vertices - aug.num_sources)
    for x in ex:  # vertices whose successors a done vertex may skip
        inside[x] = 0
    tacc0 = table.automata[0].accepting
    qtuples = table.qtuples
    head = 0
    while head < len(kv):
        v, q = kv[head], kq[head]
        if stop and inside[v] and qtuples[q][0] in tacc0:
            found.succ.append([head])
            found.full.append([head])
            found.stopped.append(1)
            head += 1
            continue
        found.stopped.append(0)
        out = []
        qb = q * ncls
        for w in asucc[v]:
            c = acls[w]
            if c < 0:
                q2 = q
            else:
                q2 = tget(qb + c, -1)
                if q2 < 0:
                    q2 = step(q, c)
            key = q2 * nkeys + vkey[w]
            p = iget(key)
            if p is None:
                _check_size(len(kv), max_vertices)
                p = index[key] = len(kv)
                kv.append(w)
                kq.append(q2)
            out.append(p)
        found.full.append(out)
        if merge:
            uniq = list(dict.fromkeys(out))
            if len(uniq) < len(out):
                return None
            out = uniq
        found.succ.append(out)
        head += 1
    return found


def _check_size(n: int, max_vertices: int) -> None:
    if n >= max_vertices:
        raise LimitExceededError(f"product: more than {max_vertices} reachable vertices")


class _Layer:
    """Per product vertex: the arrays a :class:`ProductGame` is made of."""

    __slots__ = ("names", "owner", "labels", "base", "states", "tail", "stopped", "succ",
                 "full", "initial", "done", "accept", "goal", "counter", "moves", "csr")

    names: list[str]
    owner: bytes
    labels: list[frozenset[str]]
    base: array
    states: list[array]
    tail: bytes
    stopped: bytes
    succ: list[list[int]]
    full: list[list[int]]
    initial: dict[int, int]
    done: bytes
    accept: bytes
    goal: bytes
    counter: array
    moves: Sequence[dict]
    csr: tuple | None  # (offsets, targets, predecessor CSR) of the successors, when known

    def __init__(self) -> None:
        self.csr = None


def _product_vertices(aug: _Augmented, table: _StateTable, found: _Explored) -> _Layer:
    """Names, owners, labels, source vertices and automaton states of the product vertices."""
    kv, kq = found.kv, found.kq
    qstr = [",".join(map(str, t)) for t in table.qtuples]
    layer = _Layer()
    layer.names = [f"{aug.names[v]}|{qstr[q]}" for v, q in zip(kv, kq)]
    layer.owner = bytes(map(aug.owner.__getitem__, kv))
    layer.labels = list(map(aug.labels.__getitem__, kv))
    comps = [[t[i] for t in table.qtuples] for i in range(len(table.automata))]
    layer.states = [array("i", map(comp.__getitem__, kq)) for comp in comps]
    layer.base = array("i", map(aug.base.__getitem__, kv))
    layer.tail = bytes([v >= aug.num_sources for v in kv])
    layer.stopped = bytes(found.stopped)
    layer.succ, layer.full, layer.initial = found.succ, found.full, dict(found.initial)
    return layer


# --------------------------------------------------------------------------- task and assumption


def _task_sets(aug: _Augmented, ex: list[int], found: _Explored, task_states: list[int],
               accepting: frozenset[int], infinite: bool) -> tuple[bytes, bytes]:
    """``(done, accept)`` of the task.

    A finite-word task (frozen DFA) is done, and accepts, where its state accepts.  An
    infinite-word task accepts (B1) where a vertex reads a letter into an accepting state,
    or at a tail whose DBA state accepts; it is done where the play ends (an exit or its
    tail) with the DBA accepting.
    """
    kv, kq = found.kv, found.kq
    done_q = [1 if x in accepting else 0 for x in task_states]
    if not infinite:
        done = bytes(map(done_q.__getitem__, kq))
        return done, done
    n0 = aug.num_sources
    ends = bytearray(n0) + bytearray([1]) * (aug.num_vertices - n0)
    for x in ex:
        ends[x] = 1
    aread = aug.read
    accept = bytes([1 if done_q[q] and (aread[v] or v >= n0) else 0 for v, q in zip(kv, kq)])
    done = bytes([1 if done_q[q] and ends[v] else 0 for v, q in zip(kv, kq)])
    return done, accept


def _assumption_sets(aug: _Augmented, found: _Explored, dbas: tuple,
                     dba_states: list[list[int]]) -> list[bytes]:
    """Büchi set of each assumption DBA: the vertices that read a letter into an accepting
    state, the tails and the stopped vertices."""
    n0, aread = aug.num_sources, aug.read
    out = []
    for dba, states in zip(dbas, dba_states):
        acc_q = [1 if x in dba.accepting else 0 for x in states]
        out.append(bytes([1 if (acc_q[q] and aread[v]) or v >= n0 or st else 0
                          for v, q, st in zip(found.kv, found.kq, found.stopped)]))
    return out


def _counter_copies(layer: _Layer, goals: list[bytes], merge: bool) -> _Layer:
    """The counter product of several assumption DBAs: vertex ``p * k + j`` is product vertex
    ``p`` waiting for DBA ``j``; it moves on to ``j + 1`` where it is in DBA ``j``'s set,
    and ``goal`` is DBA ``k - 1``'s set in copy ``k - 1``."""
    k = len(goals)
    n = len(layer.names)
    m = n * k
    out = _Layer()
    out.succ, out.full = [], []
    for p in range(n):
        sk = [w * k for w in layer.succ[p]]
        fk = [w * k for w in layer.full[p]] if merge else sk
        for j in range(k):
            j2 = (j + 1) % k if goals[j][p] else j
            out.succ.append([x + j2 for x in sk])
            out.full.append([x + j2 for x in fk] if merge else out.succ[-1])
    out.names = [f"{nm}|{j}" for nm in layer.names for j in range(k)]
    out.owner = _interleave(layer.owner, k)
    labels: list = [None] * m
    base = array("i", [0]) * m
    states = [array("i", [0]) * m for _ in layer.states]
    for j in range(k):  # vertex p*k+j is (p, j): extended-slice assignment per copy
        labels[j::k] = layer.labels
        base[j::k] = layer.base
        for gs, ps in zip(states, layer.states):
            gs[j::k] = ps
    out.labels, out.base, out.states = labels, base, states
    out.done, out.accept = _interleave(layer.done, k), _interleave(layer.accept, k)
    out.tail = _interleave(layer.tail, k)
    goal = bytearray(m)
    goal[k - 1::k] = goals[k - 1]
    out.goal = bytes(goal)
    out.counter = array("i", range(k)) * n
    out.initial = {v: p * k for v, p in layer.initial.items()}
    out.stopped = bytes(b for b in layer.stopped for _ in range(k))
    return out


def _interleave(mask: bytes, k: int) -> bytes:
    """``mask`` with each entry repeated ``k`` times."""
    out = bytearray(len(mask) * k)
    for j in range(k):
        out[j::k] = mask
    return bytes(out)


def _moves(aug: _Augmented, found: _Explored, layer: _Layer, copies: int) -> Moves:
    """``moves[p]``: source vertex entered -> product successor, from the arena successors of
    ``p``'s vertex (with merge, the vertex ``base[p]`` stands for every merged vertex)."""
    abase, asucc, kv, full = aug.base, aug.succs, found.kv, layer.full
    tail, stopped = layer.tail, layer.stopped

    def make(p: int) -> dict:
        if tail[p] or stopped[p]:
            return {}
        return dict(zip(map(abase.__getitem__, asucc[kv[p // copies]]), full[p]))

    return Moves(len(full), make)


class Moves(Sequence):
    """``moves[p]`` of a :class:`ProductGame` (source vertex entered -> product successor),
    each dict made on first use: a play reads the moves of the vertices it visits only.

    Compares equal to the tuple of its dicts."""

    __slots__ = ("_dicts", "_make", "entered")

    def __init__(self, n: int, make: Callable[[int], dict]) -> None:
        self._dicts: list[dict | None] = [None] * n
        self._make = make
        #: Per edge of the product arena (its successor CSR), the source vertex the move
        #: enters (:meth:`ProductGame.entered`), when the compiled exploration built it.
        self.entered = None

    def __len__(self) -> int:
        return len(self._dicts)

    def __getitem__(self, p):
        if isinstance(p, slice):
            return tuple(self[i] for i in range(*p.indices(len(self))))
        d = self._dicts[p]
        if d is None:
            p = p + len(self) if p < 0 else p
            d = self._dicts[p] = self._make(p)
        return d

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (Moves, tuple, list)):
            return len(self) == len(other) and all(a == b for a, b in zip(self, other))
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]
