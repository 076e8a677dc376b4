"""The product exploration of :mod:`hrspec.games.product` compiled with numba.

:func:`explore` visits the same product vertices in the same breadth-first order as the
pure-Python exploration (``hrspec.games.product._explore``) and returns the same successor
lists, as arrays; the automata's combined transitions are tabulated before (over every
combined state the automata reach on the arena's label classes), so the kernel reads a dense
table. :func:`reverse` is :func:`hrspec.games.arena.reverse_csr` on arrays.

The kernels are compiled on first use and the machine code is cached on disk (numba's
``cache=True``); :mod:`hrspec.games.product` uses them once :func:`loaded` is true
(:func:`warm_up` loads them).
"""

from __future__ import annotations

import math
import time
from array import array
from itertools import repeat

import numba
import numpy as np

from hrspec.automata.diagram import DiagramEdges
from hrspec.automata.dfa import DFA, SymbolicAutomaton
from hrspec.games.product import FrozenTask
from hrspec.memo import MISSING, IdentityMemo

__all__ = ["explore", "reverse", "to_array", "loaded", "warm_up", "MAX_TABLE"]

_jit = numba.njit(cache=True, nogil=True)

#: Largest ``combined states × merge keys`` (the dense vertex index) the kernel takes.
MAX_TABLE = 1 << 20

#: Status codes of :func:`_explore`.
_OK, _MERGED_SUCCESSORS, _TOO_BIG = 0, 1, 2


@_jit
def _explore(asoff, astgt, acls, vkey, nkeys, trans, nq, q0, ncls, tacc, inside, inits, stop,
             merge, max_vertices):
    """``(status, nvertices, kv, kq, full_off, full_tgt, succ_off, succ_tgt, stopped,
    init_p)``; status 1 where merging would merge two successors of one vertex, 2 beyond
    ``max_vertices``."""
    cap = nq * nkeys
    index = np.full(cap, -1, np.int64)
    kv = np.empty(cap, np.int32)
    kq = np.empty(cap, np.int32)
    maxdeg = 1
    for v in range(asoff.shape[0] - 1):
        maxdeg = max(maxdeg, asoff[v + 1] - asoff[v])
    full_off = np.zeros(cap + 1, np.int32)
    succ_off = np.zeros(cap + 1, np.int32)
    full_tgt = np.empty(max(4 * astgt.shape[0], 2 * maxdeg), np.int32)
    succ_tgt = np.empty(full_tgt.shape[0], np.int32)
    stopped = np.zeros(cap, np.uint8)
    seen = np.full(cap, -1, np.int64)
    init_p = np.empty(inits.shape[0], np.int32)
    n = 0
    for i in range(inits.shape[0]):
        v = inits[i]
        c = acls[v]
        q = q0 if c < 0 else trans[q0 * ncls + c]
        key = q * nkeys + vkey[v]
        p = index[key]
        if p < 0:
            if n >= max_vertices:
                return _TOO_BIG, n, kv, kq, full_off, full_tgt, succ_off, succ_tgt, stopped, init_p
            p = index[key] = n
            kv[n] = v
            kq[n] = q
            n += 1
        init_p[i] = p
    nf = 0
    ns = 0
    head = 0
    while head < n:
        v, q = kv[head], kq[head]
        if nf + maxdeg > full_tgt.shape[0]:  # room for this vertex's successors
            full_tgt = _grown(full_tgt, nf)
            succ_tgt = _grown(succ_tgt, ns)
        if stop and inside[v] and tacc[q]:
            full_tgt[nf] = head
            succ_tgt[ns] = head
            nf += 1
            ns += 1
            stopped[head] = 1
        else:
            first = nf
            for e in range(asoff[v], asoff[v + 1]):
                w = astgt[e]
                c = acls[w]
                q2 = q if c < 0 else trans[q * ncls + c]
                key = q2 * nkeys + vkey[w]
                p = index[key]
                if p < 0:
                    if n >= max_vertices:
                        return (_TOO_BIG, n, kv, kq, full_off, full_tgt, succ_off, succ_tgt,
                                stopped, init_p)
                    p = index[key] = n
                    kv[n] = w
                    kq[n] = q2
                    n += 1
                full_tgt[nf] = p
                nf += 1
                if merge:
                    if seen[p] == head:
                        return (_MERGED_SUCCESSORS, n, kv, kq, full_off, full_tgt, succ_off,
                                succ_tgt, stopped, init_p)
                    seen[p] = head
            for e in range(first, nf):
                succ_tgt[ns] = full_tgt[e]
                ns += 1
        full_off[head + 1] = nf
        succ_off[head + 1] = ns
        head += 1
    return _OK, n, kv, kq, full_off, full_tgt, succ_off, succ_tgt, stopped, init_p


@_jit
def _grown(a, used):
    """``a`` with twice the room, its first ``used`` entries kept."""
    out = np.empty(2 * a.shape[0], a.dtype)
    out[:used] = a[:used]
    return out


@_jit
def _reverse(n, soff, stgt):
    """Predecessor CSR, predecessors of each vertex in increasing order."""
    poff = np.zeros(n + 1, np.int32)
    for e in range(stgt.shape[0]):
        poff[stgt[e] + 1] += 1
    for v in range(n):
        poff[v + 1] += poff[v]
    pos = poff[:n].copy()
    psrc = np.empty(stgt.shape[0], np.int32)
    for v in range(n):
        for e in range(soff[v], soff[v + 1]):
            t = stgt[e]
            psrc[pos[t]] = v
            pos[t] += 1
    return poff, psrc


def to_array(a: np.ndarray) -> array:
    """An int32 numpy array as ``array('i')``."""
    out = array("i")
    out.frombytes(np.ascontiguousarray(a, dtype=np.int32).tobytes())
    return out


def _np(a) -> np.ndarray:
    """``array('i')`` (or a list) as an int32 numpy array."""
    if isinstance(a, array) and a.typecode == "i":
        return np.frombuffer(a, dtype=np.int32) if len(a) else np.zeros(0, np.int32)
    return np.asarray(a, dtype=np.int32)


def reverse(n: int, offsets, targets) -> tuple[array, array]:
    """:func:`hrspec.games.arena.reverse_csr` in compiled code (the same arrays)."""
    poff, psrc = _reverse(n, _np(offsets), _np(targets))
    return to_array(poff), to_array(psrc)


def explore(asoff: np.ndarray, astgt: np.ndarray, acls: np.ndarray, vkey: np.ndarray,
            nkeys: int, trans: np.ndarray, nq: int, q0: int, ncls: int, tacc: np.ndarray,
            inside: np.ndarray, inits: np.ndarray, stop: bool, merge: bool,
            max_vertices: int) -> tuple:
    """Run the compiled exploration; ``(status, n, kv, kq, full CSR, succ CSR, stopped,
    initial product vertices)`` trimmed to the ``n`` vertices found."""
    st, n, kv, kq, fo, ft, so, stg, stopped, init_p = _explore(
        asoff, astgt, acls, vkey, nkeys, trans, nq, q0, ncls, tacc, inside, inits, stop, merge,
        max_vertices)
    return (int(st), int(n), kv[:n], kq[:n], fo[:n + 1], ft[:fo[n]], so[:n + 1], stg[:so[n]],
            stopped[:n], init_p)


def loaded() -> bool:
    """Whether the kernels' machine code is in this process (compiled or loaded)."""
    if not _LOADED and all(k.signatures for k in (_explore, _reverse, _edges_of, _entered_edges,
                                                aa_edges)):
        _LOADED.append(True)  # they stay loaded
    return bool(_LOADED)


_LOADED: list = []  # [True] once every kernel is loaded (they stay loaded)


def warm_up() -> float:
    """Compile (or load from the cache) the kernels on a one-vertex product; returns the CPU
    seconds it took."""
    t0 = time.process_time()
    one = np.zeros(1, np.int32)
    explore(np.array([0, 1], np.int32), one, np.array([-1], np.int32), one, 1,
            np.zeros(1, np.int32), 1, 0, 1, np.zeros(1, np.uint8), np.ones(1, np.uint8), one,
            True, True, 10)
    reverse(1, array("i", [0, 1]), array("i", [0]))
    _edges_of(np.array([0, 1], np.int32), one, np.zeros(1, np.int64), np.zeros(1, np.int64))
    _entered_edges(np.array([0, 1], np.int32), one, one, one, np.array([0, 1], np.int32),
                   np.zeros(1, np.bool_))
    val = np.zeros(1, np.int8)
    aa_edges(np.frombuffer(bytes(1), np.uint8), np.array([0, 1], np.int32), one, val, val, 0,
             2)  # an arena's owner bytes are read-only
    return time.process_time() - t0


# --------------------------------------------------------------------------- the passes on arrays


def _codes(table, nkeys: int) -> tuple | None:
    """The automata's combined states numbered by their state tuples (mixed radix, so every
    tuple has a code) and the dense transition table ``trans[q * ncls + c]`` on the merged
    label classes; ``(trans, states per code and automaton, number of codes, initial code)``,
    or None when the tables would pass :data:`MAX_TABLE`."""
    automata, ncls = table.automata, table.ncls
    sizes = [a.num_states for a in automata]
    ncodes = math.prod(sizes)
    if ncodes * max(nkeys, 1) > MAX_TABLE or ncodes * max(ncls, 1) > MAX_TABLE:
        return None
    strides = [math.prod(sizes[i + 1:]) for i in range(len(sizes))]
    codes = np.arange(ncodes, dtype=np.int32)
    states = np.empty((ncodes, len(sizes)), np.int32)
    trans = np.zeros((ncodes, ncls), np.int64)
    for i, (size, stride) in enumerate(zip(sizes, strides)):
        s_i = states[:, i]
        np.floor_divide(codes, stride, out=s_i)
        np.remainder(s_i, size, out=s_i)
        if ncls:
            pid = table.pids[i]
            letter = _letter_table(automata[i], pid, table.reads[i], size, table.classes)
            per_class = letter[:, [pid[c] for c in table.rep]]
            if stride != 1:
                per_class *= stride
            trans += per_class[s_i]
    q0 = sum(a.initial * st for a, st in zip(automata, strides))
    return trans.astype(np.int32).ravel(), states, ncodes, q0


_LETTERS = IdentityMemo(256)
_LETTERS_BY_CLASSES = IdentityMemo(256)


def _letter_table(aut, pid: list[int], read, size: int, classes: list) -> np.ndarray:
    """``out[s, l]``: the automaton's successor of state ``s`` on its restricted letter
    ``l`` (read through one label class of that letter). Memoised per automaton and
    letters (the targets of one context read the same assumption on the same arena), and
    per automaton and list of label classes (``pid`` follows from the two): the memos hold
    the objects whose ids they key on, so no other object takes those ids while an entry
    lives."""
    quick = (id(aut), id(classes))
    out = _LETTERS_BY_CLASSES.get(quick, (aut, classes))
    if out is MISSING:
        out = _letter_table_of(aut, pid, read, size, classes)
        _LETTERS_BY_CLASSES.put(quick, (aut, classes), out)
    return out


def _letter_table_of(aut, pid: list[int], read, size: int, classes: list) -> np.ndarray:
    """:func:`_letter_table` memoised per automaton and letters."""
    first: dict[int, int] = {}
    for c, letter in enumerate(pid):
        first.setdefault(letter, c)
    atoms = getattr(aut, "atoms", None)
    keep = None if atoms is None else frozenset(atoms)
    letters = tuple(classes[c] if keep is None else classes[c] & keep for c in first.values())
    key = (id(aut), letters)
    out = _LETTERS.get(key, (aut,))
    if out is MISSING:
        walked = _walked_table(aut, letters, size)
        if walked is None:
            walked = _cube_table(aut, letters, size)
        if walked is not None:
            out = walked
        else:
            out = np.empty((size, len(first)), np.int64)
            for s in range(size):
                for letter, c in first.items():
                    out[s, letter] = read(s, c)
        _LETTERS.put(key, (aut,), out)
    return out


def _cube_table(aut, letters: tuple, size: int) -> np.ndarray | None:
    """:func:`_letter_table_of` for an automaton (a DBA, say) whose rows are tuples of
    conjunctions of literals, read off the literals; None for other automata (or a row
    with another guard)."""
    if not isinstance(aut, SymbolicAutomaton) or isinstance(aut.edges, DiagramEdges):
        return None
    rows = [aut._row(s) for s in range(size)]
    if any(guard is not None for row in rows for *_, guard in row):
        return None
    cols = []
    for letter in letters:
        col = []
        for row in rows:
            for target, pos, neg, _ in row:
                if pos <= letter and neg.isdisjoint(letter):
                    col.append(target)
                    break
            else:  # pragma: no cover - a complete automaton reads each letter
                return None
        cols.append(col)
    out = np.empty((size, len(letters)), np.int64)
    if letters:
        out[:] = np.array(cols, np.int64).T
    return out


def _walked_table(aut, letters: tuple, size: int) -> np.ndarray | None:
    """:func:`_letter_table_of` for a DFA whose edges are a decision diagram, or such a DFA
    frozen in its accepting states (:class:`hrspec.games.product.FrozenTask`), read off the
    diagram (``out[s, l]`` the successor of ``s`` on ``letters[l]``); None for other
    automata."""
    frozen = type(aut) is FrozenTask
    dfa = aut.dfa if frozen else aut
    edges = getattr(dfa, "edges", None)
    if not isinstance(dfa, DFA) or not isinstance(edges, DiagramEdges):
        return None
    diagram = edges.diagram
    atoms, nodes, roots = diagram.atoms, diagram.nodes, diagram.roots
    start = aut.initial if frozen else -1
    done = aut.accepting if frozen else frozenset()
    cols = []
    for letter in letters:
        truth = [a in letter for a in atoms]
        col = []
        for s in range(size):
            if s in done:
                col.append(s)
                continue
            r = roots[dfa.initial if s == start else s]
            while r >= 0:
                lev, lo, hi = nodes[r]
                r = hi if truth[lev] else lo
            col.append(~r)
        cols.append(col)
    out = np.empty((size, len(letters)), np.int64)
    if letters:
        out[:] = np.array(cols, np.int64).T
    return out


def _arrays(aug, ex: list[int]) -> tuple:
    """The augmented arena's arrays for the kernel, made once per augmented arena."""
    cached = getattr(aug, "arrays", None)
    if cached is not None:
        return cached
    succs = aug.succs
    off = np.zeros(len(succs) + 1, np.int32)
    off[1:] = np.cumsum([len(x) for x in succs])
    tgt = np.fromiter((w for x in succs for w in x), np.int32, int(off[-1]))
    inside = np.zeros(aug.num_vertices, np.uint8)
    inside[:aug.num_sources] = 1
    inside[ex] = 0
    keys: dict[bool, np.ndarray] = {}
    out = (off, tgt, inside, np.frombuffer(aug.owner, np.uint8), np.array(aug.base, np.int32),
           np.frombuffer(aug.read, np.uint8), keys)
    aug.arrays = out
    return out


def product(aug, table, vkey, nkeys: int, ex: list[int], inits: list[int], max_vertices: int,
            stop: bool, merge: bool, task, dbas: tuple, layer):
    """``hrspec.games.product._product`` for at most one assumption DBA, with the compiled
    exploration: the same layer, filled into ``layer`` (a new one of that module);
    NotImplemented when the dense tables would be too large, None when merging would merge
    two successors of one vertex."""
    from hrspec.errors import GameError, LimitExceededError

    if not (all(map(isinstance, inits, repeat(int)))
            and (not inits or 0 <= min(inits) and max(inits) < aug.num_vertices)):
        for v in inits:  # the first one that is not a vertex
            if not isinstance(v, int) or not 0 <= v < aug.num_vertices:
                raise GameError(f"product: initial vertex {v!r} is not a vertex")
    if not inits:
        raise GameError("product: no initial vertex")
    coded = _codes(table, nkeys)
    if coded is None:
        return NotImplemented
    trans, states, ncodes, q0 = coded
    off, tgt, inside, owner, abase, aread, keys = _arrays(aug, ex)
    if merge not in keys:  # the merge keys of an augmented arena are its own
        keys[merge] = np.asarray(vkey, np.int32)
    tacc0 = table.automata[0].accepting
    tacc = _member(states[:, 0], tacc0, table.automata[0].num_states).astype(np.uint8)
    st, n, kv, kq, fo, ft, so, stg, stopped, init_p = explore(
        off, tgt, np.array(table.cls, np.int32), keys[merge], nkeys, trans,
        ncodes, q0, table.ncls, tacc, inside, np.array(inits, np.int32), stop, merge,
        max_vertices)
    if st == _TOO_BIG:
        raise LimitExceededError(f"product: more than {max_vertices} reachable vertices")
    if st == _MERGED_SUCCESSORS:
        return None
    kvl, kql = kv.tolist(), kq.tolist()
    layer.names = _names(aug.names, kvl, kql, states)
    layer.owner = owner[kv].tobytes()
    layer.labels = list(map(aug.labels.__getitem__, kvl))
    layer.states = [to_array(states[kq, i]) for i in range(states.shape[1])]
    layer.base = to_array(abase[kv])
    n0 = aug.num_sources
    tail = kv >= n0
    layer.tail = tail.astype(np.uint8).tobytes()
    layer.stopped = stopped.tobytes()
    layer.initial = dict(zip(inits, init_p.tolist()))
    done_q = tacc.astype(np.bool_)[kq]
    read_v = aread[kv].astype(np.bool_)
    if not _infinite(task):
        layer.done = layer.accept = done_q.astype(np.uint8).tobytes()
    else:
        ends = tail.copy()
        ends[np.isin(kv, np.array(ex, np.int32))] = True
        layer.accept = (done_q & (read_v | tail)).astype(np.uint8).tobytes()
        layer.done = (done_q & ends).astype(np.uint8).tobytes()
    if dbas:
        acc = dbas[0].accepting
        acc_q = _member(states[kq, 1], acc, dbas[0].num_states)
        layer.goal = ((acc_q & read_v) | tail | stopped.astype(np.bool_)).astype(
            np.uint8).tobytes()
    else:
        layer.goal = bytes([1]) * n
    layer.counter = array("i", [0]) * n
    moves = _moves(aug, kvl, fo.tolist(), ft, layer.tail, layer.stopped)
    moves.entered = _entered(off, tgt, abase, kv, fo, ft, tail | stopped.astype(np.bool_))
    layer.moves = moves
    layer.csr = (to_array(so), to_array(stg), reverse(n, so, stg))
    layer.succ = layer.full = []
    return layer


def _member(values: np.ndarray, accepting, size: int) -> np.ndarray:
    """Per entry of ``values`` (states of an automaton with ``size`` states), whether it is
    in ``accepting``."""
    mask = np.zeros(size, np.bool_)
    mask[np.fromiter(accepting, np.int64, len(accepting))] = True
    return mask[values]


def _names(names, kv: list[int], kq: list[int], states: np.ndarray):
    """The product's vertex names ``"<arena vertex name>|<automaton states>"``, made when
    read (:class:`hrspec.games.arena.LazyNames`)."""
    from hrspec.games.arena import LazyNames

    qstr: dict[int, str] = {}

    def make(p: int) -> str:
        q = kq[p]
        text = qstr.get(q)
        if text is None:
            text = qstr[q] = ",".join(map(str, states[q].tolist()))
        return f"{names[kv[p]]}|{text}"

    return LazyNames(len(kv), make)


def _moves(aug, kv: list[int], full_off: list[int], full_tgt: np.ndarray, tail: bytes,
           stopped: bytes):
    """``ProductGame.moves`` from the full successor CSR, each dict made on first use."""
    from hrspec.games.product import Moves

    abase, asucc = aug.base, aug.succs

    def make(p: int) -> dict:
        if tail[p] or stopped[p]:
            return {}
        return dict(zip(map(abase.__getitem__, asucc[kv[p]]),
                        full_tgt[full_off[p]:full_off[p + 1]].tolist()))

    return Moves(len(kv), make)


def _entered(asoff, astgt, abase, kv, fo, ft, loops) -> np.ndarray:
    """Per product edge (the full successor CSR, which is the product's when the
    exploration succeeded) the source vertex it enters; a tail's or stopped vertex's loop
    enters its own source vertex."""
    return _entered_edges(asoff, astgt, abase, kv, fo, loops)


@_jit
def _entered_edges(asoff, astgt, abase, kv, fo, loops):
    """:func:`_entered` in compiled code: edge ``e`` of product vertex ``p`` is the ``e -
    fo[p]``-th successor of its augmented vertex ``kv[p]``."""
    n = kv.shape[0]
    out = np.empty(fo[n], abase.dtype)
    for p in range(n):
        a = kv[p]
        if loops[p]:
            out[fo[p]:fo[p + 1]] = abase[a]
            continue
        shift = asoff[a] - fo[p]
        for e in range(fo[p], fo[p + 1]):
            out[e] = abase[astgt[shift + e]]
    return out


@_jit
def aa_edges(owner, off, tgt, v1, v2, system, copies):
    """The AA parity game's successor CSR (``hrspec.solver.assume_admissible``): the
    system's moves that keep its value, the environment's moves that lower its value into
    copy 1, and copy 1 (when ``copies`` is 2) with the kept moves, all inside copy 1;
    ``(offsets, targets, kept moves per vertex)``."""
    n = off.shape[0] - 1
    kept = np.zeros(n, np.int64)
    to = np.empty(tgt.shape[0], np.int32)
    m = 0
    for s in range(n):
        for e in range(off[s], off[s + 1]):
            t = tgt[e]
            if owner[s] == system:
                if v1[t] >= v1[s]:
                    to[m] = t
                    m += 1
                    kept[s] += 1
            else:
                to[m] = t if v2[t] >= v2[s] else t + n
                m += 1
                kept[s] += 1
    soff = np.zeros(copies * n + 1, np.int32)
    for c in range(copies):
        for s in range(n):
            soff[c * n + s + 1] = soff[c * n + s] + kept[s]
    stgt = np.empty(copies * m, np.int32)
    stgt[:m] = to[:m]
    if copies == 2:
        k = m
        for s in range(n):
            for e in range(off[s], off[s + 1]):
                t = tgt[e]
                if owner[s] != system or v1[t] >= v1[s]:
                    stgt[k] = t + n
                    k += 1
    return soff, stgt, kept


@_jit
def _edges_of(soff, stgt, ps, qs):
    """The index of the edge ``ps[i] -> qs[i]`` in the successor CSR, per ``i``."""
    out = np.empty(ps.shape[0], np.int64)
    for i in range(ps.shape[0]):
        p, q = ps[i], qs[i]
        for e in range(soff[p], soff[p + 1]):
            if stgt[e] == q:
                out[i] = e
                break
    return out


def entered_many(game, ps: np.ndarray, qs: np.ndarray) -> np.ndarray:
    """``game.entered(p, q)`` for the pairs ``(ps[i], qs[i])`` (a product the compiled
    exploration built)."""
    e = _edges_of(_np(game.arena.succ_offsets), _np(game.arena.succ_targets), ps, qs)
    return game.moves.entered[e]


def _infinite(task) -> bool:
    from hrspec.automata.dfa import DBA

    return isinstance(task, DBA)
