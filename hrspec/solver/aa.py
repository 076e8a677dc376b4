"""Values, admissibility and the assume-admissible (AA) reduction on product games.

A *product game* is an arena times the task automaton (a DFA for a finite-word task, a
deterministic Büchi automaton for an infinite-word one) times the assumption's
deterministic Büchi automata (docs/semantics.md):

* a task DFA is frozen once it accepts, so the system objective ``φ1`` is Büchi (and
  reachability) on the absorbing set ``done`` of product vertices whose DFA state accepts;
* a task DBA (e.g. ``G F a & G F b`` from :func:`hrspec.translators.ltl2dba.ltl_to_dba`,
  whose round-robin counter degeneralises the conjunction) is read like an assumption DBA:
  ``φ1`` is Büchi on the set ``accept`` of vertices that read a letter into an accepting
  DBA state, which is not absorbing;
* the assumption ``ζ = ∧_k GF B_k`` (one DBA per conjunct, or one DBA) becomes Büchi on
  the vertices ``goal`` of a counter product (:func:`hrspec.solver.buchi.degeneralize`)
  when there is more than one DBA; without an assumption ``goal`` is every vertex;
* every *exit* vertex leads to an absorbing *tail* vertex that reads no letter: the play
  ends at the exit, the task holds iff its automaton (DFA or DBA) is in an accepting state
  there, and the assumption counts as satisfied (tails are in every assumption Büchi set)
  — "Local games end at their exits".

On a product game, per player ``i`` with prefix-independent objective ``φi``
(Brenguier, Raskin, Sassolas 2014): ``Val_i = 1`` where ``i`` wins alone, ``0`` where
some play satisfies ``φi`` (both cooperate), ``-1`` elsewhere; a move of ``i`` from ``s``
to ``t`` is *dominated* when ``Val_i(t) < Val_i(s)``; a *help state* of ``i`` is a vertex
of the other player with ``Val_i = 0`` and two successors of value ``≥ 0``; and the
outcomes of ``i``'s admissible strategies are ``Φ_i^adm = G ¬D_i ∧ (φi ∨ FG L_i ∨ GF H_i)``.

:func:`aa_parity_game` builds the zero-sum game whose winning strategies are the AA-winning
ones (Brenguier, Raskin, Sankur 2015): the system wins
``Ω = Φ_1^adm ∧ (Φ_2^adm ⇒ φ1)``, a 4-priority max-parity condition on the product
with a copy bit (copy 1 = "the environment has taken a dominated move").  The reduction
needs ``φ1 = GF B1`` only, not an absorbing ``B1``: it holds unchanged for infinite-word
tasks (see :func:`aa_parity_game`).
"""

from __future__ import annotations

from array import array
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from hrspec.automata.bdd import evaluate, manager
from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena, csr_from_lists
from hrspec.games.product import read_mask
from hrspec.solver.attractor import AttractorWorkspace, vertex_mask
from hrspec.solver.buchi import _buchi
from hrspec.solver.objectives import Buchi, Objective, Reach, solve_cooperative, solve_zero_sum

__all__ = [
    "ProductGame",
    "build_product_game",
    "Admissibility",
    "admissibility",
    "values",
    "dominated_edges",
    "help_states",
    "system_objective",
    "system_admissibility",
    "environment_admissibility",
    "aa_parity_game",
    "environment_always_wins",
    "naive_parity_game",
    "AA_PRIORITIES",
]

#: Priorities of the AA parity game (max-parity, even = system).
AA_PRIORITIES = {"task": 4, "assumption": 3, "no_harm": 2, "other": 1}


class _FrozenTask:
    """A DFA that stays in its accepting states (the absorbing "done" flag).

    Plays are non-empty, so the empty word never counts as done: the frozen automaton starts
    in an extra state ``dfa.num_states`` ("nothing read yet") even when the DFA accepts ε.
    """

    __slots__ = ("dfa", "initial", "accepting")

    def __init__(self, dfa) -> None:
        self.dfa = dfa
        self.initial = dfa.num_states
        self.accepting = frozenset(dfa.accepting)

    @property
    def num_states(self) -> int:
        return self.dfa.num_states + 1

    @property
    def atoms(self) -> tuple[str, ...]:
        return self.dfa.atoms

    def step(self, state: int, letter: frozenset[str]) -> int:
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
    moves : tuple of dict
        ``moves[p][w]`` is the product successor of ``p`` entering source vertex ``w``.
    task, assumptions
        The automata.
    read : bytes
        Mask over ``source`` of the vertices whose labels the automata read.
    accept : bytes or None
        Mask of the system's Büchi set ``B1`` (the task holds iff the play visits it
        infinitely often); None stands for ``done`` and is only allowed for a finite task.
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
    moves: tuple[dict, ...] = field(repr=False)
    task: object = field(repr=False, default=None)
    assumptions: tuple = field(repr=False, default=())
    read: bytes = b""
    accept: bytes | None = None
    infinite: bool = False
    stopped: bytes = b""
    merged: bool = False

    def __post_init__(self) -> None:
        n = self.arena.num_vertices
        if not isinstance(self.infinite, bool):
            raise GameError(f"product game: infinite must be a bool, not {self.infinite!r}")
        if self.accept is None:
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


def _as_dbas(assumption) -> tuple:
    if assumption is None:
        return ()
    if isinstance(assumption, (list, tuple)):
        return tuple(assumption)
    return (assumption,)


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
        Whose labels the automata read (see :mod:`hrspec.games.product`).  Task and
        assumption read the same letters: the labels of the selected vertices in play
        order, starting with the initial vertex's; a vertex that is not read leaves every
        automaton where it is and is in no Büchi set.
    max_vertices : int
        Size limit of the product.
    stop_when_done : bool
        For a finite-word task: a vertex where the task is done (outside the exits) loops on
        itself instead of reaching its successors (through its counter copies when there are
        several assumption DBAs) and counts as meeting the assumption, like a tail
        (``ProductGame.stopped``; a strategy's memory stays there, whatever the play
        does).  The AA solution is the same wherever the task is not done yet when the
        environment meets its assumption alone from every vertex
        (:func:`environment_always_wins`); the strategy has no move once the task is done.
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

    Notes
    -----
    The augmented arena (exits -> tails), the product and the degeneralisation counter
    are built in one pass, with the vertex numbering of the step-by-step construction
    (:func:`hrspec.games.product.product`, then :func:`hrspec.solver.buchi.degeneralize`
    when there are several DBAs).  The augmented arena of ``(arena, exits, read)`` is
    cached, so solving the same arena for several tasks builds it once.
    """
    dbas = _as_dbas(assumption)
    for a in (task, *dbas):
        if not all(hasattr(a, x) for x in ("initial", "accepting", "step", "num_states")):
            raise GameError(f"not a deterministic automaton: {a!r}")
    n0 = arena.num_vertices
    ex = sorted(set(exits))
    for x in ex:
        if not isinstance(x, int) or not 0 <= x < n0:
            raise GameError(f"exit {x!r} is not a vertex of the arena")
    rmask = read_mask(arena, read)
    aug = _augmented(arena, ex, rmask)
    inits = sorted(set(initial))
    infinite = isinstance(task, DBA)
    auts = (task if infinite else _FrozenTask(task), *dbas)
    na = len(auts)
    naug = aug.num_vertices
    asucc, classes = aug.succs, aug.classes
    # Each automaton reads its own atoms only: its steps are memoised per (state, label
    # class restricted to those atoms), and label classes that every automaton reads alike
    # are merged (``rep`` holds one label class of each merged class).
    projections = [_projection(classes, a) for a in auts]
    reads = [read for _, read in projections]
    merged: dict[tuple[int, ...], int] = {}
    rep: list[int] = []
    to_merged = []
    for c, key in enumerate(zip(*(pid for pid, _ in projections))):
        j = merged.get(key)
        if j is None:
            j = merged[key] = len(rep)
            rep.append(c)
        to_merged.append(j)
    acls = [to_merged[c] if c >= 0 else -1 for c in aug.cls]
    ncls = len(rep)
    # with merge, vertices are keyed by (owner, read flag, successors) instead of identity
    if merge:  # (an exit and its tail have the same successors: keep them apart)
        exits_at = set(ex)
        same: dict[tuple, int] = {}
        vkey: Sequence[int] = [
            same.setdefault((aug.owner[v], aug.read[v], 2 if v >= n0 else v in exits_at,
                             tuple(asucc[v])), len(same)) for v in range(naug)]
        nkeys = len(same)
    else:
        vkey, nkeys = range(naug), naug
    # Combined automaton states are interned as ids; trans[q * ncls + c] is the id after
    # reading (merged) label class c in state q.
    qtuples: list[tuple[int, ...]] = []
    qids: dict[tuple[int, ...], int] = {}
    trans: dict[int, int] = {}

    def step(q: int, c: int) -> int:
        qs = qtuples[q]
        lab = rep[c]
        nxt = tuple(r(qs[i], lab) for i, r in enumerate(reads))
        r = qids.get(nxt)
        if r is None:
            r = qids[nxt] = len(qtuples)
            qtuples.append(nxt)
        trans[q * ncls + c] = r
        return r

    q0 = tuple(a.initial for a in auts)
    qids[q0] = 0
    qtuples.append(q0)
    index: dict[int, int] = {}
    kv: list[int] = []  # product vertex -> augmented vertex
    kq: list[int] = []  # product vertex -> combined state id
    init_p = []
    for v in inits:
        if not isinstance(v, int) or not 0 <= v < naug:
            raise GameError(f"product: initial vertex {v!r} is not a vertex")
        c = acls[v]
        q = 0 if c < 0 else trans.get(c, -1)
        if q < 0:
            q = step(0, c)
        key = q * nkeys + vkey[v]
        p = index.get(key)
        if p is None:
            if len(kv) >= max_vertices:
                raise LimitExceededError(f"product: more than {max_vertices} reachable vertices")
            p = index[key] = len(kv)
            kv.append(v)
            kq.append(q)
        init_p.append(p)
    if not init_p:
        raise GameError("product: no initial vertex")
    psucc: list[list[int]] = []
    pfull: list[list[int]] = []  # aligned with the arena successors (repeats with merge)
    head = 0
    tget = trans.get
    iget = index.get
    stop = stop_when_done and not infinite
    stopped = bytearray()
    inside = bytearray(naug)  # vertices whose successors a done vertex may skip
    inside[:n0] = bytes([1]) * n0
    for x in ex:
        inside[x] = 0
    tacc0 = auts[0].accepting
    while head < len(kv):
        v = kv[head]
        q = kq[head]
        if stop and inside[v] and qtuples[q][0] in tacc0:
            psucc.append([head])
            pfull.append([head])
            stopped.append(1)
            head += 1
            continue
        stopped.append(0)
        out = []
        qb = q * ncls
        for w in asucc[v]:
            c = acls[w]
            if c < 0:
                q2 = q
            else:
                q2 = tget(qb + c)
                if q2 is None:
                    q2 = step(q, c)
            key = q2 * nkeys + vkey[w]
            p = iget(key)
            if p is None:
                if len(kv) >= max_vertices:
                    raise LimitExceededError(f"product: more than {max_vertices} reachable vertices")
                p = index[key] = len(kv)
                kv.append(w)
                kq.append(q2)
            out.append(p)
        pfull.append(out)
        if merge:
            uniq = list(dict.fromkeys(out))
            if len(uniq) < len(out):
                # two successors of one vertex became one: help states count successors,
                # so the quotient could change them; build the product unmerged instead
                return build_product_game(arena, task, assumption, initial=initial,
                                          exits=exits, read=read, max_vertices=max_vertices,
                                          stop_when_done=stop_when_done)
            out = uniq
        psucc.append(out)
        head += 1
    n = len(kv)
    qstr = [",".join(map(str, t)) for t in qtuples]
    anames, alabels, aowner = aug.names, aug.labels, aug.owner
    pnames = [f"{anames[v]}|{qstr[q]}" for v, q in zip(kv, kq)]
    powner = bytes(map(aowner.__getitem__, kv))
    plabels = list(map(alabels.__getitem__, kv))
    comps = [[t[i] for t in qtuples] for i in range(na)]
    pstates = [array("i", map(comp.__getitem__, kq)) for comp in comps]
    tacc = task.accepting
    done_q = [1 if x in tacc else 0 for x in comps[0]]
    pbase_of = aug.base  # augmented vertex -> source vertex (a tail -> its exit)
    pbase = array("i", map(pbase_of.__getitem__, kv))
    is_tail = bytes([v >= n0 for v in kv])
    aread = aug.read
    if infinite:
        # B1: reads a letter into an accepting state, or a tail whose DBA state accepts;
        # done: the play ends (an exit or its tail) with the DBA accepting.
        ends = bytearray(naug)
        ends[n0:] = bytes([1]) * (naug - n0)
        for x in ex:
            ends[x] = 1
        accept = bytes([1 if done_q[q] and (aread[v] or v >= n0) else 0 for v, q in zip(kv, kq)])
        done = bytes([1 if done_q[q] and ends[v] else 0 for v, q in zip(kv, kq)])
    else:
        done = accept = bytes(map(done_q.__getitem__, kq))
    insets = []
    for i, dba in enumerate(dbas):
        acc = dba.accepting
        acc_q = [1 if x in acc else 0 for x in comps[i + 1]]
        # Büchi set of DBA i: reads a letter into an accepting state, or is a tail.
        insets.append(bytes([1 if (acc_q[q] and aread[v]) or v >= n0 or st else 0
                             for v, q, st in zip(kv, kq, stopped)]))
    k = len(dbas)
    init_map = dict(zip(inits, init_p))
    if k <= 1:
        off, tgt = csr_from_lists(psucc)
        garena = Arena.trusted(powner, off, tgt, pnames, plabels)
        goal = bytes([1]) * n if k == 0 else insets[0]
        gbase, gstates = pbase, pstates
        counter = array("i", [0]) * n
        gtail = is_tail
        gsucc = psucc
        gfull = pfull
        gstopped = stopped
    else:
        m = n * k
        gsucc = []
        gfull = []
        for p in range(n):
            sk = [w * k for w in psucc[p]]
            fk = [w * k for w in pfull[p]] if merge else sk
            for j in range(k):
                j2 = (j + 1) % k if insets[j][p] else j
                gsucc.append([x + j2 for x in sk])
                gfull.append([x + j2 for x in fk] if merge else gsucc[-1])
        off, tgt = csr_from_lists(gsucc)
        gnames = [f"{nm}|{j}" for nm in pnames for j in range(k)]
        # interleave k copies (vertex p*k+j is (p, j)) with extended-slice assignment
        gowner = bytearray(m)
        glabels: list = [None] * m
        gbase = array("i", [0]) * m
        gstates = [array("i", [0]) * m for _ in pstates]
        gdone = bytearray(m)
        gaccept = bytearray(m) if infinite else gdone
        gtail_ = bytearray(m)
        for j in range(k):
            gowner[j::k] = powner
            glabels[j::k] = plabels
            gbase[j::k] = pbase
            for gs, ps in zip(gstates, pstates):
                gs[j::k] = ps
            gdone[j::k] = done
            if infinite:
                gaccept[j::k] = accept
            gtail_[j::k] = is_tail
        gowner = bytes(gowner)
        garena = Arena.trusted(gowner, off, tgt, gnames, glabels)
        goal_ = bytearray(m)
        goal_[k - 1::k] = insets[k - 1]
        goal = bytes(goal_)
        counter = array("i", range(k)) * n
        done = bytes(gdone)
        accept = bytes(gaccept) if infinite else done
        gtail = bytes(gtail_)
        init_map = {v: p * k for v, p in init_map.items()}
        gstopped = bytes(b for b in stopped for _ in range(k))
    # moves[p]: source vertex entered -> product successor, from the arena successors of
    # p's vertex (with merge, the vertex base[p] stands for every merged vertex)
    abase, kk = aug.base, max(k, 1)
    moves = tuple([{} if t or st else dict(zip(map(abase.__getitem__, asucc[kv[p // kk]]), ss))
                   for p, (ss, t, st) in enumerate(zip(gfull, gtail, gstopped))])
    return ProductGame(garena, arena, gbase, gstates[0], tuple(gstates[1:]), counter, done, goal,
                       gtail, frozenset(ex), init_map, moves, task, dbas, bytes(rmask), accept,
                       infinite, bytes(gstopped) if stop else b"", merge)


def environment_always_wins(arena: Arena, assumption, *, initial: Iterable[int],
                            exits: Iterable[int] = (), read: str | Iterable[int] = "env") -> bool:
    """A sufficient condition for the environment to meet its assumption alone from every
    vertex of every product with ``arena`` played from ``initial``: it can force, from every
    vertex that such plays reach, a read vertex whose label takes every assumption DBA into
    an accepting state from any state (or an exit, where the play ends and the assumption
    counts as met).  Door liveness ``G F open(d)`` with the doors the environment's to set
    is the typical case."""
    dbas = _as_dbas(assumption)
    if not dbas:
        return True
    good = [_accepting_letters(d) for d in dbas]
    rmask = read_mask(arena, read)
    seeds = set(exits)
    seen = frozenset(a for d in dbas for a in d.atoms)
    verdict: dict[frozenset[str], bool] = {}
    for v in range(arena.num_vertices):
        if not rmask[v] or v in seeds:
            continue
        lab = arena.labels[v] & seen
        ok = verdict.get(lab)
        if ok is None:
            ok = verdict[lab] = all(evaluate(g, lab, d.atoms) for g, d in zip(good, dbas))
        if ok:
            seeds.add(v)
    if not seeds:
        return False
    won = _mask(arena.num_vertices, AttractorWorkspace(arena).attract(ENVIRONMENT, sorted(seeds),
                                                                     None, None))
    ends = set(exits)
    seen = set(initial)
    todo = list(seen)
    for v in todo:  # the vertices plays reach (exits end them)
        if not won[v]:
            return False
        if v not in ends:
            for w in arena.successors(v):
                if w not in seen:
                    seen.add(w)
                    todo.append(w)
    return True


def _accepting_letters(dba) -> object:
    """The letters on which every state of ``dba`` moves into an accepting state (a BDD)."""
    good = dba._cache.get("accepting letters")
    if good is None:
        bdd = manager()
        good = bdd.true
        for q in range(dba.num_states):
            into = bdd.false
            for t, g in dba.edges[q]:
                if t in dba.accepting:
                    into |= g
            good &= into
        dba._cache["accepting letters"] = good
    return good


def _projection(classes: list[frozenset[str]], aut) -> tuple[list[int], object]:
    """``(pid, read)``: ``pid[c]`` numbers label class ``c`` restricted to the automaton's
    atoms; ``read(q, c)`` is the automaton's successor of ``q`` on class ``c``, memoised per
    state and restricted class."""
    keep = frozenset(aut.atoms)
    ids: dict[frozenset[str], int] = {}
    letters: list[frozenset[str]] = []
    pid = []
    for lab in classes:
        key = lab & keep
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


class _Augmented:
    """The arena with exits made absorbing (exit -> tail -> tail), as plain lists.

    ``succs[v]`` successors; ``base[v]`` source vertex (a tail -> its exit); ``cls[v]`` the
    index in ``classes`` of the label read at ``v`` or -1 (not read; tails read nothing);
    ``read[v]`` 1 if read.
    """

    __slots__ = ("num_vertices", "succs", "names", "labels", "owner", "base", "cls", "classes",
                 "read")


_AUG_CACHE: OrderedDict = OrderedDict()
_AUG_CACHE_SIZE = 64


def _augmented(arena: Arena, ex: list[int], rmask: bytes) -> _Augmented:
    key = (id(arena), tuple(ex), rmask)
    hit = _AUG_CACHE.get(key)
    if hit is not None and hit[0] is arena:
        _AUG_CACHE.move_to_end(key)
        return hit[1]
    n0 = arena.num_vertices
    tail_of = {x: n0 + i for i, x in enumerate(ex)}
    off, tgt = arena.succ_offsets.tolist(), arena.succ_targets.tolist()
    succs = [tgt[off[v]:off[v + 1]] for v in range(n0)]
    for x, t in tail_of.items():
        succs[x] = [t]
    succs += [[n0 + i] for i in range(len(ex))]
    used = set(arena.names)
    names = list(arena.names)
    for x in ex:
        nm = f"{arena.names[x]}#end"
        while nm in used:
            nm += "'"
        used.add(nm)
        names.append(nm)
    labels = list(arena.labels) + [frozenset() for _ in ex]
    classes: list[frozenset[str]] = []
    cid: dict[frozenset[str], int] = {}
    cls = []
    for v in range(n0):
        if rmask[v]:
            lab = labels[v]
            c = cid.get(lab)
            if c is None:
                c = cid[lab] = len(classes)
                classes.append(lab)
            cls.append(c)
        else:
            cls.append(-1)
    cls += [-1] * len(ex)
    aug = _Augmented()
    aug.num_vertices = n0 + len(ex)
    aug.succs = succs
    aug.names = names
    aug.labels = labels
    aug.owner = bytes(arena.owner) + bytes(arena.owner[x] for x in ex)
    aug.base = list(range(n0)) + ex
    aug.cls = cls
    aug.classes = classes
    aug.read = bytes(rmask) + bytes(len(ex))
    _AUG_CACHE[key] = (arena, aug)
    if len(_AUG_CACHE) > _AUG_CACHE_SIZE:
        _AUG_CACHE.popitem(last=False)
    return aug


def _mask(n: int, members: Iterable[int]) -> bytearray:
    m = bytearray(n)
    for v in members:
        m[v] = 1
    return m


# --------------------------------------------------------------------------- values


def values(arena: Arena, objective: Objective) -> array:
    """``Val`` of ``objective.player`` per vertex: 1 (wins alone), 0 (wins with help), -1.

    Parameters
    ----------
    arena : Arena
    objective : Objective
        A prefix-independent objective (Büchi, reachability on an absorbing set, ...).

    Returns
    -------
    array('b')
    """
    p = objective.player
    if isinstance(objective, (Reach, Buchi)):
        win, coop = _regions(arena, objective, p)
        return array("b", [1 if w else (0 if c else -1) for w, c in zip(win, coop)])
    win = solve_zero_sum(arena, objective).winner
    coop = solve_cooperative(arena, objective).winner
    return array("b", (1 if win[v] == p else (0 if coop[v] == p else -1)
                       for v in range(arena.num_vertices)))


def _backreach(arena: Arena, seeds: Iterable[int], n: int) -> bytearray:
    """Vertices with a path (length >= 0) to ``seeds``."""
    poff, psrc = arena.pred_offsets, arena.pred_sources
    seen = bytearray(n)
    queue = []
    for v in seeds:
        if not seen[v]:
            seen[v] = 1
            queue.append(v)
    for v in queue:
        for u in psrc[poff[v]:poff[v + 1]]:
            if not seen[u]:
                seen[u] = 1
                queue.append(u)
    return seen


def _regions(arena: Arena, objective, p: int) -> tuple[bytes, bytearray]:
    """``(won by p alone, won by p with help)`` as 0/1 masks, for Reach or Büchi.

    The same regions as :func:`solve` and :func:`solve_cooperative` (winning regions are
    unique), without strategies: the cooperative game is graph search.
    """
    n = arena.num_vertices
    mask = vertex_mask(arena, objective.target)
    targets = [v for v in range(n) if mask[v]]
    if isinstance(objective, Reach):
        ws = AttractorWorkspace(arena)
        win = bytearray(n)
        for v in ws.attract(p, targets, None, None):
            win[v] = 1
        return win, (bytearray(win) if all(win) else _backreach(arena, targets, n))
    sol = _buchi(arena, mask, p, "buchi")
    win = bytes([w == p for w in sol.winner])
    if all(win):  # who wins alone wins with help
        return win, bytearray(win)
    # Some play visits the targets infinitely often iff it reaches a target with a path
    # back into the set: Z = nu Z. backreach(T & EX Z), iterated from Z = V.
    soff, stgt = arena.succ_offsets, arena.succ_targets
    z = bytearray([1]) * n
    while True:
        zget = z.__getitem__
        seeds = [t for t in targets if any(map(zget, stgt[soff[t]:soff[t + 1]]))]
        z2 = _backreach(arena, seeds, n)
        if z2 == z:
            return win, z
        z = z2


def dominated_edges(arena: Arena, val: Sequence[int], player: int) -> frozenset[tuple[int, int]]:
    """Moves ``(s, t)`` of ``player`` (``s`` owned by it) with ``val[t] < val[s]``."""
    owner, off, tgt = arena.owner, arena.succ_offsets, arena.succ_targets
    return frozenset((s, t) for s in range(arena.num_vertices) if owner[s] == player
                     for t in tgt[off[s]:off[s + 1]] if val[t] < val[s])


def help_states(arena: Arena, val: Sequence[int], player: int) -> frozenset[int]:
    """Vertices of the *other* player where ``val == 0`` and two successors have ``val >= 0``."""
    owner, off, tgt = arena.owner, arena.succ_offsets, arena.succ_targets
    out = []
    for s in range(arena.num_vertices):
        if owner[s] != player and val[s] == 0:
            if sum(1 for t in tgt[off[s]:off[s + 1]] if val[t] >= 0) >= 2:
                out.append(s)
    return frozenset(out)


@dataclass(frozen=True, slots=True)
class Admissibility:
    """Values and admissibility data of one player on one arena.

    Parameters
    ----------
    player : int
        0 (system) or 1 (environment).
    value : array('b')
        ``Val`` per vertex, in {-1, 0, 1}.
    dominated : frozenset of (int, int)
        The player's dominated moves ``D``.
    help : frozenset of int
        Help states ``H`` (vertices of the other player).
    """

    player: int
    value: array
    dominated: frozenset[tuple[int, int]]
    help: frozenset[int]

    def __post_init__(self) -> None:
        if self.player not in (SYSTEM, ENVIRONMENT):
            raise GameError(f"admissibility: player must be 0 or 1, not {self.player!r}")
        if any(x not in (-1, 0, 1) for x in set(self.value)):
            raise GameError("admissibility: values must be -1, 0 or 1")

    @property
    def losing(self) -> frozenset[int]:
        """``L = {Val = -1}``."""
        return frozenset(v for v, x in enumerate(self.value) if x < 0)

    def is_dominated(self, s: int, t: int) -> bool:
        """Whether the move ``s -> t`` is dominated for this player."""
        return (s, t) in self.dominated


def admissibility(arena: Arena, objective: Objective) -> Admissibility:
    """Values, dominated moves and help states of ``objective.player`` for ``objective``."""
    val = values(arena, objective)
    p = objective.player
    return Admissibility(p, val, dominated_edges(arena, val, p), help_states(arena, val, p))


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
    return [v for v, b in enumerate(mask) if b]


# --------------------------------------------------------------------------- reductions


def aa_parity_game(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
                   *, full: bool = True) -> tuple[Arena, list[int]]:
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


def naive_parity_game(game: ProductGame) -> tuple[Arena, list[int]]:
    """The zero-sum game ``ζ ⇒ φ1`` as max-parity: 2 on ``accept`` (``B1``), 1 on ``goal``,
    0 elsewhere.

    Unsafe as a synthesis rule: the system may win by falsifying the assumption.
    """
    acc, goal = game.accept, game.goal
    return game.arena, [2 if acc[s] else 1 if goal[s] else 0 for s in range(game.num_vertices)]
