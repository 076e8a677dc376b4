"""Shared transition diagrams: the transitions of all states of an automaton as one
multi-terminal decision diagram (MONA's representation).

A diagram tests the atoms in a fixed order (its own, not necessarily sorted); its leaves
are states.  State ``q``'s
transition function is the sub-diagram at ``roots[q]``; sub-diagrams are hash-consed
across states, so an automaton whose states have many targets each (``F p1 & … & F pn``:
``3^n`` (state, target) pairs) still has a small diagram.  Per-pair guards (the ``edges``
of :class:`hrspec.automata.dfa.SymbolicAutomaton`) are built from it only on demand.

References: a ref ``>= 0`` is the index of a node, a ref ``< 0`` is the leaf of state
``~ref``.  Nodes are ``(level, low, high)`` tuples, children before parents.
"""

from __future__ import annotations

import functools
import heapq
import itertools
import operator
import os
import sys
import time
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hrspec.automata.bdd import Guard, manager, var
from hrspec.errors import LimitExceededError
from hrspec.imports import module_hidden

__all__ = ["Diagram", "DiagramEdges", "NodeTable", "from_rows", "product", "product_pruned",
           "minimize_diagram", "compiled_kernels", "load_kernels", "new_python_work"]

Node = tuple[int, int, int]


@dataclass(frozen=True, slots=True)
class Diagram:
    """A reduced, ordered, hash-consed multi-terminal decision diagram with one root per
    state.

    Parameters
    ----------
    atoms : tuple of str
        Distinct, in the order of the levels: level ``i`` tests ``atoms[i]`` (low child:
        false).
    nodes : tuple of (int, int, int)
        ``(level, low, high)``; children are earlier nodes of a greater level, or leaves;
        ``low != high`` and no two nodes are equal.
    roots : tuple of int
        ``roots[q]``: the transition function of state ``q``; states are ``0 .. len(roots)-1``.
    """

    atoms: tuple[str, ...]
    nodes: tuple[Node, ...]
    roots: tuple[int, ...]

    def __post_init__(self) -> None:
        n, m = len(self.roots), len(self.atoms)
        if len(set(self.atoms)) != m:
            raise ValueError("atoms must be distinct")
        if n == 0:
            raise ValueError("a diagram needs at least one state")
        seen: set[Node] = set()
        for i, (lev, lo, hi) in enumerate(self.nodes):
            if not 0 <= lev < m:
                raise ValueError(f"node {i}: level {lev} out of range 0..{m - 1}")
            if lo == hi:
                raise ValueError(f"node {i}: equal children (not reduced)")
            for c in (lo, hi):
                if c >= 0 and not (c < i and self.nodes[c][0] > lev):
                    raise ValueError(f"node {i}: child {c} is not an earlier node of a greater level")
                if c < 0 and ~c >= n:
                    raise ValueError(f"node {i}: leaf state {~c} out of range 0..{n - 1}")
            if (lev, lo, hi) in seen:
                raise ValueError(f"node {i}: duplicate node (not hash-consed)")
            seen.add((lev, lo, hi))
        for q, r in enumerate(self.roots):
            if (r >= 0 and r >= len(self.nodes)) or (r < 0 and ~r >= n):
                raise ValueError(f"state {q}: root {r} out of range")

    @classmethod
    def unchecked(cls, atoms: tuple[str, ...], nodes: Sequence[Node],
                  roots: Sequence[int]) -> Diagram:
        """A diagram built without validation (for constructions correct by design)."""
        obj = object.__new__(cls)
        object.__setattr__(obj, "atoms", atoms)
        object.__setattr__(obj, "nodes", tuple(nodes))
        object.__setattr__(obj, "roots", tuple(roots))
        return obj

    @property
    def num_states(self) -> int:
        return len(self.roots)

    @property
    def num_nodes(self) -> int:
        return len(self.nodes)

    def step(self, state: int, letter: Iterable[str]) -> int:
        """The successor of ``state`` on ``letter`` (the set of true atoms)."""
        true = set(letter)
        atoms, nodes = self.atoms, self.nodes
        r = self.roots[state]
        while r >= 0:
            lev, lo, hi = nodes[r]
            r = hi if atoms[lev] in true else lo
        return ~r

    def targets(self, state: int) -> list[int]:
        """The successors of ``state`` (in least-letter order over ``atoms`` in level
        order, false before true)."""
        out: list[int] = []
        seen: set[int] = set()
        stack = [self.roots[state]]
        nodes = self.nodes
        while stack:
            r = stack.pop()
            if r in seen:
                continue
            seen.add(r)
            if r < 0:
                out.append(~r)
            else:
                _, lo, hi = nodes[r]
                stack.append(hi)
                stack.append(lo)
        return out

    def row(self, state: int) -> tuple[tuple[int, Guard], ...]:
        """``(target, guard)`` pairs of ``state`` sorted by target, guards in the shared
        manager."""
        nodes = self.nodes
        root = self.roots[state]
        bdd = manager()
        if root < 0:
            return ((~root, bdd.true),)
        reach: set[int] = set()
        stack = [root]
        while stack:
            r = stack.pop()
            if r >= 0 and r not in reach:
                reach.add(r)
                _, lo, hi = nodes[r]
                stack.append(lo)
                stack.append(hi)
        lits = {lev: var(self.atoms[lev]) for lev in {nodes[r][0] for r in reach}}
        pc: dict[int, Guard] = {root: bdd.true}
        gl: dict[int, Guard] = {}
        for r in sorted(reach, reverse=True):  # parents before children
            c = pc.pop(r)
            lev, lo, hi = nodes[r]
            x = lits[lev]
            for child, g in ((lo, c & ~x), (hi, c & x)):
                acc = gl if child < 0 else pc
                prev = acc.get(child)
                acc[child] = g if prev is None else prev | g
        return tuple(sorted((~leaf, g) for leaf, g in gl.items()))


class DiagramEdges(Sequence):
    """The ``edges`` of an automaton stored as a :class:`Diagram`: a read-only sequence of
    rows (one per state, as in the per-pair representation) built on first access."""

    __slots__ = ("diagram", "_rows")

    def __init__(self, diagram: Diagram) -> None:
        if not isinstance(diagram, Diagram):
            raise TypeError(f"a Diagram is expected, got {type(diagram).__name__}")
        self.diagram = diagram
        self._rows: dict[int, tuple[tuple[int, Guard], ...]] = {}

    def __len__(self) -> int:
        return len(self.diagram.roots)

    def __getitem__(self, q: Any) -> Any:
        if isinstance(q, slice):
            return tuple(self[i] for i in range(*q.indices(len(self))))
        q = operator.index(q)
        if q < 0:
            q += len(self)
        if not 0 <= q < len(self):
            raise IndexError("state out of range")
        row = self._rows.get(q)
        if row is None:
            row = self._rows[q] = self.diagram.row(q)
        return row

    def __iter__(self) -> Iterator[tuple[tuple[int, Guard], ...]]:
        return (self[q] for q in range(len(self)))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Sequence):
            return NotImplemented
        if isinstance(other, DiagramEdges) and other.diagram == self.diagram:
            return True
        return len(other) == len(self) and all(a == b for a, b in zip(self, other))

    def __hash__(self) -> int:
        return hash(tuple(self))

    def __repr__(self) -> str:
        return f"DiagramEdges({len(self)} states, {len(self.diagram.nodes)} nodes)"


# --------------------------------------------------------------------------------------------


@dataclass(slots=True)
class NodeTable:
    """Hash-consing node table."""

    nodes: list[Node] = field(default_factory=list)
    table: dict[Node, int] = field(default_factory=dict)

    def mk(self, lev: int, lo: int, hi: int) -> int:
        if lo == hi:
            return lo
        t = (lev, lo, hi)
        k = self.table.get(t)
        if k is None:
            k = self.table[t] = len(self.nodes)
            self.nodes.append(t)
        return k


def from_rows(atoms: tuple[str, ...], rows: Sequence[Sequence[tuple[int, Guard]]]) -> Diagram:
    """The diagram of per-pair rows (guards pairwise disjoint and covering, per state) with
    the levels in ``atoms`` order."""
    bdd = manager()
    b = NodeTable()
    index = {a: i for i, a in enumerate(atoms)}
    # keyed by the ``(target, guard)`` tuples themselves, which hold their guards (a node id
    # alone could be reused by another BDD once the guard is freed)
    memo: dict[tuple[tuple[int, Guard], ...], int] = {}
    roots = []
    for row in rows:
        top = tuple((t, g) for t, g in row if g != bdd.false)
        stack = [top]
        while stack:
            items = stack[-1]
            key = items
            if key in memo:
                stack.pop()
                continue
            if len(items) == 1:
                memo[key] = ~items[0][0]
                stack.pop()
                continue
            sup: set[str] = set()
            for _, g in items:
                sup |= bdd.support(g)
            lev = min(index[a] for a in sup)
            a = atoms[lev]
            kids = [tuple((t, h) for t, g in items
                          if (h := bdd.let({a: val}, g)) != bdd.false) for val in (False, True)]
            missing = [k for k in kids if k not in memo]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            memo[key] = b.mk(lev, memo[kids[0]], memo[kids[1]])
        roots.append(memo[top])
    return Diagram.unchecked(atoms, b.nodes, roots)


def product(a: Diagram, a_init: int, b: Diagram, b_init: int, max_states: int = 10 ** 6,
            levels: Sequence[str] | None = None) -> tuple[Diagram, list[tuple[int, int]]]:
    """The synchronous product from ``(a_init, b_init)`` over the union of the atoms.

    Returns the product diagram (reachable pairs only, numbered as discovered; state 0 is
    the initial pair) and the pair of each product state.  The levels follow ``levels``
    (a preferred order of all atoms) when both operands' orders agree with it, else they
    merge the operands' orders; when those disagree on their common atoms, ``b`` is first
    rebuilt in ``a``'s order.
    """
    atoms, b = _product_levels(a, b, levels)
    states = _PairStates(max_states)
    states.number((a_init, b_init))
    walk = _PairWalk(a, b, atoms, states)
    return Diagram.unchecked(atoms, walk.out.nodes, walk.roots(a.roots, b.roots)), states.pairs


def product_pruned(a: Diagram, acc_a: frozenset[int], b: Diagram, acc_b: frozenset[int],
                   op: str, levels: Sequence[str] | None = None,
                   max_states: int = 10 ** 6) -> tuple[Diagram, list[bool]]:
    """The synchronous product of two automata (initial states 0) for ``op`` in
    ``{"and", "or", "xor"}``: reachable pairs, numbered as found (0 initial), and which
    accept.  A pair with a sink of either side that decides ``op`` (a rejecting sink for
    ``and``, an accepting one for ``or``) is one sink state: the product is not explored
    below it.  Large products are walked by the compiled kernel once it pays (see
    :func:`compiled_kernels`), with the same result."""
    atoms, b = _product_levels(a, b, levels)
    size = a.num_nodes + b.num_nodes + a.num_states * b.num_states
    # pairs of states times the nodes per state of both (1-3x the product's nodes)
    work = a.num_nodes * b.num_states + b.num_nodes * a.num_states
    jit = _kernels(size, work)
    if jit is not None:
        return _product_pruned_jit(jit, a, acc_a, b, acc_b, op, atoms, max_states)
    if size < JIT_COUNT_NODES:
        return _product_pruned_py(a, acc_a, b, acc_b, op, atoms, max_states)
    with _python_work():
        return _product_pruned_py(a, acc_a, b, acc_b, op, atoms, max_states)


_DECIDED = {"and": False, "or": True}


def _accepts(op: str, x: bool, y: bool) -> bool:
    return (x and y) if op == "and" else (x or y) if op == "or" else x != y


def _product_pruned_py(a: Diagram, acc_a: frozenset[int], b: Diagram, acc_b: frozenset[int],
                       op: str, atoms: tuple[str, ...], max_states: int
                       ) -> tuple[Diagram, list[bool]]:
    """:func:`product_pruned` in Python, ``b`` over levels that agree with ``atoms``."""
    if op not in ("and", "or", "xor"):
        raise ValueError(f"unknown operation {op!r}")
    decided = _DECIDED.get(op)
    dom_a = _absorbing(a, acc_a, decided)
    dom_b = _absorbing(b, acc_b, decided)
    states: _PairStates = _PairStates(max_states)
    states.number(None if (0 in dom_a or 0 in dom_b) else (0, 0))
    walk = _PairWalk(a, b, atoms, states, dom_a, dom_b)
    roots = walk.roots(a.roots, b.roots)
    accepting = [bool(decided) if pq is None else _accepts(op, pq[0] in acc_a, pq[1] in acc_b)
                 for pq in states.pairs]
    return Diagram.unchecked(atoms, walk.out.nodes, roots), accepting


def _product_pruned_jit(jit: Any, a: Diagram, acc_a: frozenset[int], b: Diagram,
                        acc_b: frozenset[int], op: str, atoms: tuple[str, ...],
                        max_states: int) -> tuple[Diagram, list[bool]]:
    """:func:`product_pruned` by the compiled kernel (the same result)."""
    if op not in ("and", "or", "xor"):
        raise ValueError(f"unknown operation {op!r}")
    import numpy as np

    decided = _DECIDED.get(op)
    pos = {x: i for i, x in enumerate(atoms)}
    arrays = []
    for d, acc in ((a, acc_a), (b, acc_b)):
        x = _as_arrays(d, [pos[x] for x in d.atoms])
        dom = np.zeros(d.num_states, np.uint8)
        if decided is not None:  # the sinks that decide ``op`` (as :func:`_absorbing`)
            sinks = np.flatnonzero(x[3] == ~np.arange(d.num_states, dtype=np.int32))
            dom[[q for q in sinks.tolist() if (q in acc) == decided]] = 1
        arrays.append((x, dom))
    (xa, dom_a), (xb, dom_b) = arrays
    out = jit.product_pruned(xa, xb, dom_a, dom_b, len(atoms), max_states)
    if out is None:
        raise LimitExceededError(f"automaton construction exceeded {max_states} states")
    lev, lo, hi, roots, pa, pb = out
    in_a = np.zeros(a.num_states + 1, np.bool_)
    in_a[list(acc_a)] = True
    in_b = np.zeros(b.num_states + 1, np.bool_)
    in_b[list(acc_b)] = True
    x, y = in_a[pa], in_b[pb]  # index -1 (the sink): the padding entry, never read
    acc = (x & y) if op == "and" else (x | y) if op == "or" else (x != y)
    acc[pa < 0] = bool(decided)
    return _ArrayDiagram.of(atoms, (lev, lo, hi, roots)), acc.tolist()


def _as_arrays(d: Diagram, level_map: Sequence[int] | None = None) -> tuple[Any, ...]:
    """``(lev, lo, hi, roots)`` of ``d`` as int32 arrays, levels renamed by ``level_map``."""
    import numpy as np

    if isinstance(d, _ArrayDiagram):
        lev, lo, hi, roots = d.arrays
    else:
        flat = np.fromiter(itertools.chain.from_iterable(d.nodes), np.int32,
                           3 * len(d.nodes)).reshape(-1, 3)
        lev, lo, hi = flat[:, 0].copy(), flat[:, 1].copy(), flat[:, 2].copy()
        roots = np.asarray(d.roots, np.int32)
    if level_map is not None and len(lev) and list(level_map) != list(range(len(level_map))):
        lev = np.asarray(level_map, np.int32)[lev]
    return lev, lo, hi, roots


def _from_arrays(atoms: tuple[str, ...], lev: Any, lo: Any, hi: Any, roots: Any) -> Diagram:
    return Diagram.unchecked(atoms, list(zip(lev.tolist(), lo.tolist(), hi.tolist())),
                             roots.tolist())


_NODES: Any = Diagram.__dict__["nodes"]  # the slots' descriptors
_ROOTS: Any = Diagram.__dict__["roots"]


class _ArrayDiagram(Diagram):
    """A :class:`Diagram` made by the compiled kernels, held as their arrays; its ``nodes``
    and ``roots`` tuples are built on first access (intermediate automata of a translation
    go from kernel to kernel without them).  Equal to the plain diagram of the same
    fields."""

    __slots__ = ("arrays",)
    arrays: tuple[Any, ...]

    @classmethod
    def of(cls, atoms: tuple[str, ...], arrays: tuple[Any, ...]) -> _ArrayDiagram:
        obj = object.__new__(cls)
        object.__setattr__(obj, "atoms", atoms)
        object.__setattr__(obj, "arrays", arrays)
        return obj

    @property
    def nodes(self) -> tuple[Node, ...]:
        try:
            return _NODES.__get__(self)
        except AttributeError:
            lev, lo, hi, _ = self.arrays
            value = tuple(zip(lev.tolist(), lo.tolist(), hi.tolist()))
            _NODES.__set__(self, value)
            return value

    @property
    def roots(self) -> tuple[int, ...]:
        try:
            return _ROOTS.__get__(self)
        except AttributeError:
            value = tuple(self.arrays[3].tolist())
            _ROOTS.__set__(self, value)
            return value

    @property
    def num_states(self) -> int:
        return len(self.arrays[3])

    @property
    def num_nodes(self) -> int:
        return len(self.arrays[0])

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Diagram):
            return NotImplemented
        return (self.atoms, self.nodes, self.roots) == (other.atoms, other.nodes, other.roots)

    __hash__ = Diagram.__hash__


#: Products and minimisations with fewer nodes than this stay in Python (the kernels'
#: fixed cost, about 50 µs a call, is that of such a step in Python).
JIT_MIN_NODES = 24
#: Steps with fewer nodes than this do not count towards loading the kernels.
JIT_COUNT_NODES = 1500
#: CPU seconds of large products and minimisations in Python after which a process loads
#: the compiled kernels: about their loading time (numba and numpy included), so that they
#: never cost more than the Python work they replace; ``JIT_LOAD_AFTER_NUMBA`` once numba
#: runs in the process already (e.g. the games' kernels), when loading takes 0.1 s.  The
#: work is counted from the last :func:`new_python_work` (the LTLf translator calls it for
#: each formula).
JIT_LOAD_AFTER = 0.8
JIT_LOAD_AFTER_NUMBA = 0.1
_PY_SECONDS = [0.0]


def new_python_work() -> None:
    """Count the large Python steps that decide when to load the kernels from zero again.

    A translation calls it first, so that the kernels' loading falls only in a translation
    whose own large steps have cost about as much in Python; many mid-size translations
    together would load them in whichever one crosses the line, which then pays the whole
    loading (a second or so) for the translations after it."""
    _PY_SECONDS[0] = 0.0
_JIT_STATE: list = []  # [module] once loaded, [None] when it cannot be


def compiled_kernels(load: bool = False) -> Any:
    """The compiled kernels (:mod:`hrspec.automata.diagram_jit`) when they are in this
    process; with ``load``, also when their machine code is in numba's cache (they are then
    loaded, about a second).  None otherwise."""
    if not _JIT_STATE:
        mod = sys.modules.get("hrspec.automata.diagram_jit")
        if mod is None:
            if not load:
                return None
            if not _cache_ready():
                _JIT_STATE.append(None)
                return None
            return load_kernels()
        _JIT_STATE.append(mod)
    return _JIT_STATE[0]


def load_kernels() -> Any:
    """Load the compiled kernels into this process (compiling them into numba's cache the
    first time, which takes a while) and use them for large products and minimisations
    from now on; returns their module, or None without numba.

    Kernels found in numba's cache are loaded without numba's compiler set-up, which only
    compiling needs (:mod:`hrspec.automata._numba_cache`: 0.1-0.3 s less).  numba looks
    for a BLAS through scipy when it sets its compiler up (0.4-0.6 s); no kernel of hrspec
    uses one, so scipy is hidden meanwhile unless imported already.  numba decides then,
    once per process, that ``np.convolve`` and ``np.correlate`` in numba code use its own
    inner product (``np.dot`` and ``np.linalg`` still find scipy later)."""
    mod: Any
    with module_hidden("scipy"):  # numba imports scipy only to look for a BLAS: 0.4-0.6 s
        try:
            from hrspec.automata import diagram_jit as mod
        except ImportError:  # pragma: no cover - numba is a dependency
            mod = None
        else:
            from hrspec.automata._numba_cache import cache_loads_only

            with cache_loads_only((mod._product, mod._minimize)):
                mod.warm_up()
    _JIT_STATE[:] = [mod]
    return mod


def _cache_ready() -> bool:
    """Whether loading the kernels takes under a second, not a compilation: the machine
    code of both entry kernels is in numba's cache next to the module, for its current
    source (or numba's cache is elsewhere, ``NUMBA_CACHE_DIR``), and numba compiles
    (``NUMBA_DISABLE_JIT`` unset)."""
    if os.environ.get("NUMBA_DISABLE_JIT", "0") not in ("", "0"):
        return False
    if os.environ.get("NUMBA_CACHE_DIR"):
        return True
    src = Path(__file__).with_name("diagram_jit.py")
    try:
        return all(_cached_for(src, name) for name in ("_product", "_minimize"))
    except OSError:
        return False


def _cached_for(src: Path, name: str) -> bool:
    """Whether numba's cache index of kernel ``name`` of ``src`` is for its current source:
    it holds the source's SHA-256 (numba 0.68 on: a checkout or a copy that changes only the
    file's time keeps the cache) or is newer than the source (older numba stamps the time)."""
    import hashlib

    tag = f"py{sys.version_info.major}{sys.version_info.minor}"
    stamp = hashlib.sha256(src.read_bytes()).digest()
    born = src.stat().st_mtime
    return any(p.stat().st_mtime >= born or stamp in p.read_bytes() for p in
               (src.parent / "__pycache__").glob(f"diagram_jit.{name}-*.{tag}.nbi"))


#: CPU seconds per node that a product (per pair of its operands' states times their nodes
#: per state) or a minimisation (per node) takes at least in Python, with the minimisation
#: that follows a product: what a step is sure to cost without the kernels.
_PY_SECONDS_PER_NODE = 1.4e-6


def _kernels(size: int, work: float | None = None) -> Any:
    """The kernels for a step on ``size`` nodes (``work``: the node count its Python cost
    grows with, default ``size``), or None for the Python path.  They are loaded once the
    large steps in Python since :func:`new_python_work` have cost, or would cost with this
    one, about the loading time."""
    if size < JIT_MIN_NODES:
        return None
    if size < JIT_COUNT_NODES:
        return compiled_kernels()
    price = JIT_LOAD_AFTER_NUMBA if "numba" in sys.modules else JIT_LOAD_AFTER
    ahead = _PY_SECONDS_PER_NODE * (size if work is None else work)
    return compiled_kernels(load=_PY_SECONDS[0] + ahead >= min(price, JIT_LOAD_AFTER))


class _python_work:
    """Adds the CPU time of the block to the Python work that decides when to load the
    kernels."""

    __slots__ = ("t0",)

    def __enter__(self) -> None:
        self.t0 = time.process_time()

    def __exit__(self, *exc: object) -> None:
        _PY_SECONDS[0] += time.process_time() - self.t0


class _PairStates:
    """The states of a product, numbered as found; iterating visits states added meanwhile."""

    def __init__(self, max_states: int) -> None:
        self.pairs: list = []
        self.ids: dict = {}
        self.max_states = max_states

    def number(self, pair) -> int:
        j = self.ids.get(pair)
        if j is None:
            if len(self.pairs) >= self.max_states:
                raise LimitExceededError(
                    f"automaton construction exceeded {self.max_states} states")
            j = self.ids[pair] = len(self.pairs)
            self.pairs.append(pair)
        return j

    def __iter__(self):
        i = 0
        while i < len(self.pairs):
            yield self.pairs[i]
            i += 1


_RECURSIVE_MAX_LEVELS = 400  # levels of a product walked by recursion (stack depth)


class _PairWalk:
    """The nodes of pairs of nodes of two diagrams over one level order ``atoms`` (an apply
    walk, memoised across roots), the product's states numbered in ``states``: a pair of
    leaves is the leaf of its pair of states, a pair with a leaf of ``dom_a``/``dom_b`` (a
    sink that decides the product) the leaf of the sink state (the pair None)."""

    def __init__(self, a: Diagram, b: Diagram, atoms: tuple[str, ...], states: _PairStates,
                 dom_a: set[int] | frozenset[int] = frozenset(),
                 dom_b: set[int] | frozenset[int] = frozenset()) -> None:
        pos = {x: i for i, x in enumerate(atoms)}
        self.big = big = len(atoms)  # a leaf's level; -1 for a leaf of ``dom_a``/``dom_b``
        na, nb = len(a.roots), len(b.roots)
        # levels of nodes, then of leaves (read at ``~q``)
        self.alev = [pos[a.atoms[lev]] for lev, _, _ in a.nodes]
        self.alev += [-1 if q in dom_a else big for q in range(na - 1, -1, -1)]
        self.blev = [pos[b.atoms[lev]] for lev, _, _ in b.nodes]
        self.blev += [-1 if q in dom_b else big for q in range(nb - 1, -1, -1)]
        self.alo = [lo for _, lo, _ in a.nodes]
        self.ahi = [hi for _, _, hi in a.nodes]
        self.blo = [lo for _, lo, _ in b.nodes]
        self.bhi = [hi for _, _, hi in b.nodes]
        self.states = states
        self.out = NodeTable()
        self.memo: dict[tuple[int, int], int] = {}
        # pair (u, v) -> u * width + v + off, distinct for leaves (< 0) and nodes of both
        self.width = len(b.nodes) + nb + 1
        self.off = nb + (na + 1) * self.width
        self.imemo: dict[int, int] = {}

    def roots(self, a_roots: Sequence[int], b_roots: Sequence[int]) -> list[int]:
        """The node of each state's pair of roots, in the order of ``states`` (those found
        meanwhile included; the sink state's is its leaf)."""
        if self.big <= _RECURSIVE_MAX_LEVELS:
            return self._roots_recursive(a_roots, b_roots)
        return [~self.states.ids[None] if pq is None else
                self._root_iterative((a_roots[pq[0]], b_roots[pq[1]])) for pq in self.states]

    def _roots_recursive(self, a_roots: Sequence[int], b_roots: Sequence[int]) -> list[int]:
        """:meth:`roots` by recursion (its depth is at most the number of levels), with
        pairs keyed by one integer (looked up before the call)."""
        alev, alo, ahi, blev, blo, bhi = (self.alev, self.alo, self.ahi, self.blev, self.blo,
                                          self.bhi)
        big, memo, number = self.big, self.imemo, self.states.number
        get = memo.get
        nodes, table = self.out.nodes, self.out.table
        width, off = self.width, self.off

        def go(u: int, v: int, key: int) -> int:
            lu = alev[u]
            lv = blev[v]
            if lu < lv:
                if lu < 0:
                    leaf = memo[key] = ~number(None)
                    return leaf
                x0, x1, y0, y1, lev = alo[u], ahi[u], v, v, lu
            elif lv < lu:
                if lv < 0:
                    leaf = memo[key] = ~number(None)
                    return leaf
                x0, x1, y0, y1, lev = u, u, blo[v], bhi[v], lv
            elif 0 <= lu < big:
                x0, x1, y0, y1, lev = alo[u], ahi[u], blo[v], bhi[v], lu
            else:  # two leaves
                leaf = memo[key] = ~number(None if lu < 0 else (~u, ~v))
                return leaf
            k = x0 * width + y0 + off
            r0 = get(k)
            if r0 is None:
                r0 = go(x0, y0, k)
            k = x1 * width + y1 + off
            r1 = get(k)
            if r1 is None:
                r1 = go(x1, y1, k)
            if r0 == r1:
                memo[key] = r0
                return r0
            t = (lev, r0, r1)
            r = table.get(t)
            if r is None:
                r = table[t] = len(nodes)
                nodes.append(t)
            memo[key] = r
            return r

        out = []
        for pq in self.states:  # grows while it is walked
            if pq is None:
                out.append(~self.states.ids[None])
                continue
            u, v = a_roots[pq[0]], b_roots[pq[1]]
            key = u * width + v + off
            r = get(key)
            out.append(go(u, v, key) if r is None else r)
        go = None  # type: ignore[assignment]  # its closure refers to it: break the cycle
        return out

    def _root_iterative(self, top: tuple[int, int]) -> int:
        alev, alo, ahi, blev, blo, bhi = (self.alev, self.alo, self.ahi, self.blev, self.blo,
                                          self.bhi)
        big, memo, mk, number = self.big, self.memo, self.out.mk, self.states.number
        stack = [top]
        while stack:
            key = stack.pop()
            if key in memo:
                continue
            u, v = key
            lu = alev[u]
            lv = blev[v]
            if lu < 0 or lv < 0:
                memo[key] = ~number(None)
                continue
            if lu == lv == big:
                memo[key] = ~number((~u, ~v))
                continue
            if lu < lv:
                k0, k1, lev = (alo[u], v), (ahi[u], v), lu
            elif lv < lu:
                k0, k1, lev = (u, blo[v]), (u, bhi[v]), lv
            else:
                k0, k1, lev = (alo[u], blo[v]), (ahi[u], bhi[v]), lu
            r0 = memo.get(k0)
            r1 = memo.get(k1)
            if r0 is None or r1 is None:
                stack.append(key)
                if r1 is None:
                    stack.append(k1)
                if r0 is None:
                    stack.append(k0)
                continue
            memo[key] = mk(lev, r0, r1)
        return memo[top]


def _product_levels(a: Diagram, b: Diagram, levels: Sequence[str] | None
                    ) -> tuple[tuple[str, ...], Diagram]:
    """The levels of the product of ``a`` and ``b`` (as in
    :func:`hrspec.automata.diagram.product`) and ``b``, rebuilt in ``a``'s order of their
    common atoms when the two disagree."""
    if levels is not None:
        union = set(a.atoms) | set(b.atoms)
        pref = tuple(x for x in levels if x in union)
        if len(pref) == len(union) and all(
                [x for x in pref if x in d.atoms] == list(d.atoms) for d in (a, b)):
            return pref, b
    atoms = _merge_orders(a.atoms, b.atoms)
    if atoms is None:
        common = set(a.atoms) & set(b.atoms)
        ranks = iter([x for x in a.atoms if x in common])
        b = from_rows(tuple(next(ranks) if x in common else x for x in b.atoms),
                      [b.row(q) for q in range(b.num_states)])
        atoms = _merge_orders(a.atoms, b.atoms)
        if atoms is None:  # pragma: no cover - b now follows a's order
            raise AssertionError("orders still disagree")
    return atoms, b


def _absorbing(d: Diagram, accepting: frozenset[int], value: bool | None) -> set[int]:
    """The sinks of ``d`` (a state that every letter leads back to) whose acceptance is
    ``value`` (none when ``value`` is None)."""
    if value is None:
        return set()
    return {q for q, r in enumerate(d.roots) if r == ~q and (q in accepting) == value}


def _merge_orders(x: tuple[str, ...], y: tuple[str, ...]) -> tuple[str, ...] | None:
    """An order of the atoms of both that extends both, or None when they disagree on their
    common atoms: sorted when both are, else ``x``'s atoms before ``y``'s where free (an
    order that keeps each one's atoms together)."""
    common = set(x) & set(y)
    if [a for a in x if a in common] != [a for a in y if a in common]:
        return None
    both_sorted = list(x) == sorted(x) and list(y) == sorted(y)
    out: list[str] = []
    i = j = 0
    while i < len(x) and j < len(y):
        a, b = x[i], y[j]
        if a == b:
            out.append(a)
            i += 1
            j += 1
        elif b in common or (a not in common and (a < b or not both_sorted)):
            out.append(a)
            i += 1
        else:
            out.append(b)
            j += 1
    out.extend(x[i:])
    out.extend(y[j:])
    return tuple(out)


def minimize_diagram(d: Diagram, initial: int, accepting: Callable[[int], bool],
                     merge: bool = True, canonical: bool = True, numbered: bool = False
                     ) -> tuple[Diagram, frozenset[int]]:
    """The minimal automaton of ``(d, initial, accepting)``, canonically numbered (with
    ``merge=False``: its reachable part, canonically numbered, no states merged; with
    ``canonical=False``: initial state 0, the others numbered in an order that depends on
    the diagram's level order -- for intermediate automata, whose numbering nobody sees).
    ``numbered``: ``d`` is numbered and its nodes ordered as this numbering in the
    diagram's level order would do, from state 0 (as :func:`product_pruned` returns it),
    so that it is its own result when no states merge.

    Partition refinement on the shared diagram (a state's signature is its root after the
    leaves are relabelled by blocks, hash-consed across states), then breadth-first
    numbering from ``initial`` where the new targets of a state are numbered in
    least-letter order.

    Returns
    -------
    (Diagram, frozenset of int)
        The reachable, minimal, canonically numbered diagram and its accepting states.
    """
    jit = _kernels(d.num_nodes)
    if jit is not None and (not canonical or list(d.atoms) == sorted(d.atoms)
                            or len(d.atoms) <= jit.MAX_GUARD_ATOMS):
        return _minimize_jit(jit, d, initial, accepting, merge, canonical)
    numbered = numbered and initial == 0
    if d.num_nodes < JIT_COUNT_NODES:
        return _minimize_py(d, initial, accepting, merge, canonical, numbered)
    with _python_work():
        return _minimize_py(d, initial, accepting, merge, canonical, numbered)


def _minimize_jit(jit: Any, d: Diagram, initial: int, accepting: Callable[[int], bool],
                  merge: bool, canonical: bool) -> tuple[Diagram, frozenset[int]]:
    """:func:`minimize_diagram` by the compiled kernel (the same result)."""
    import numpy as np

    lev, lo, hi, roots = _as_arrays(d)
    n = d.num_states
    acc = np.fromiter((bool(accepting(q)) for q in range(n)), np.uint8, n)
    weight = None
    if canonical and list(d.atoms) != sorted(d.atoms):
        weight = np.array(_weights(d.atoms), np.int64)
    olev, olo, ohi, oroots, final = jit.minimize(lev, lo, hi, roots, acc, initial, merge,
                                                 weight)
    if canonical:  # a result, a plain diagram
        out = _from_arrays(d.atoms, olev, olo, ohi, oroots)
    else:  # an intermediate automaton (of a translation) for the next kernel
        out = _ArrayDiagram.of(d.atoms, (olev, olo, ohi, oroots))
    return out, frozenset(final.tolist())


def _minimize_py(d: Diagram, initial: int, accepting: Callable[[int], bool], merge: bool,
                 canonical: bool, numbered: bool = False) -> tuple[Diagram, frozenset[int]]:
    """:func:`minimize_diagram` in Python (the reference of the kernel)."""
    n = len(d.roots)
    nodes, roots = d.nodes, d.roots
    acc = [bool(accepting(q)) for q in range(n)]
    block: list[int] | None = None  # None: every state alone
    if merge:
        block = [int(x) for x in acc]
        # keys[i]: node i's key; keys[~q] (the list's tail): leaf q read as block ~block[q]
        keys = [0] * len(nodes) + [~block[q] for q in range(n - 1, -1, -1)]
        table: dict[Node, int] = {}
        _relabel(nodes, keys, table)
        if _refine(nodes, roots, block, keys, table):
            block = None
    in_letter_order = not canonical or list(d.atoms) == sorted(d.atoms)
    if numbered and block is None and in_letter_order:  # ``d`` is its own quotient
        same = d if not canonical or type(d) is Diagram else Diagram.unchecked(
            d.atoms, d.nodes, d.roots)
        return same, frozenset(q for q in range(n) if acc[q])
    if len(d.atoms) > _RECURSIVE_MAX_LEVELS:
        out, order = _quotient_by_table(d, initial, block, in_letter_order)
    else:
        out, order = _quotient_numbered(d, initial, block, in_letter_order)
    if block is None:
        return out, frozenset(i for i, q in enumerate(order) if acc[q])
    rep: dict[int, int] = {}
    for q in range(n):
        rep.setdefault(block[q], q)
    return out, frozenset(i for i, b in enumerate(order) if acc[rep[b]])


def _representatives(block: list[int]) -> list[int]:
    """The least state of each block (indexed by block number; 0 for unused numbers)."""
    rep = [-1] * (max(block) + 1)
    for q in range(len(block) - 1, -1, -1):
        rep[block[q]] = q
    return rep


def _quotient_numbered(d: Diagram, initial: int, block: list[int] | None,
                       in_letter_order: bool) -> tuple[Diagram, list[int]]:
    """The quotient of ``d`` by the partition ``block`` (None: every state alone),
    canonically numbered, and the blocks in the order of their numbers.

    Breadth-first numbering from ``initial``'s block, the new targets of a state in
    least-letter order (over the levels when ``in_letter_order``, else over the sorted
    atoms); the nodes in post-order (low child first) from the roots in that order.  One
    walk by recursion of ``d``'s nodes under the representatives' roots, the leaves read
    as blocks and the nodes met hash-consed as they come: it meets the quotient's nodes
    and leaves in the order a walk of the quotient itself would."""
    walk = _QuotientWalk(d, block)
    walk.number(block[initial] if block is not None else initial)
    if in_letter_order:
        walk.in_letter_order()
    else:
        walk.in_guard_order(_weights(d.atoms))
    return Diagram.unchecked(d.atoms, walk.out, walk.top), walk.order


class _QuotientWalk:
    """The state of :func:`_quotient_numbered`.  ``ref`` holds, for each node of ``d`` met
    so far, the quotient's node (``>= 0``) or leaf it became; its tail (read at ``~q``)
    the leaf of state ``q``: ``~number`` once its block is numbered, before that the
    placeholder ``~(nblocks + block)`` (below ``low``)."""

    __slots__ = ("nodes", "roots", "block", "rep", "members", "table", "ref", "low", "out",
                 "order", "top")

    def __init__(self, d: Diagram, block: list[int] | None) -> None:
        self.nodes, self.roots = d.nodes, d.roots
        n = len(d.roots)
        # ``table`` None: ``d`` is reduced and hash-consed, so its nodes stay distinct
        self.table: dict[Node, int] | None = None if block is None else {}
        if block is None:
            block = list(range(n))
        self.block = block
        nb = max(block) + 1
        self.members: list[list[int]] = [[] for _ in range(nb)]
        for q in range(n):
            self.members[block[q]].append(q)
        self.rep = [m[0] if m else -1 for m in self.members]
        self.low = -nb
        self.ref: list[int | None] = [None] * len(d.nodes)
        self.ref += [~(nb + block[q]) for q in range(n - 1, -1, -1)]
        self.out: list[Node] = []
        self.order: list[int] = []
        self.top: list[int] = []

    def number(self, b: int) -> int:
        """Number block ``b`` (the next number); returns its leaf."""
        leaf = ~len(self.order)
        self.order.append(b)
        ref = self.ref
        for q in self.members[b]:
            ref[~q] = leaf
        return leaf

    def in_letter_order(self) -> None:
        """The walk over levels in letter order: a leaf is numbered when first met (a walk
        low child first meets them in least-letter order)."""
        nodes, ref, out, table, low, number = (self.nodes, self.ref, self.out, self.table,
                                               self.low, self.number)
        nb = -low

        def visit(r: int) -> int:
            lev, lo, hi = nodes[r]
            ql = ref[lo]
            if ql is None:
                ql = visit(lo)
            elif ql < low:
                ql = number(~ql - nb)
            qh = ref[hi]
            if qh is None:
                qh = visit(hi)
            elif qh < low:
                qh = number(~qh - nb)
            if ql == qh:
                k = ql
            elif table is None:
                k = len(out)
                out.append((lev, ql, qh))
            else:
                t = (lev, ql, qh)
                k = table.get(t)  # type: ignore[assignment]
                if k is None:
                    k = table[t] = len(out)
                    out.append(t)
            ref[r] = k
            return k

        roots, rep, top = self.roots, self.rep, self.top
        for b in self.order:  # grows while it is walked
            r = roots[rep[b]]
            k = ref[r]
            if k is None:
                k = visit(r)
            elif k < low:
                k = number(~k - nb)
            top.append(k)
        visit = None  # type: ignore[assignment]  # its closure refers to it: break the cycle

    def in_guard_order(self, weight: tuple[int, ...]) -> None:
        """The walk over levels not in letter order: the leaves a state meets first are
        numbered after its walk, lightest path first (as :func:`_fresh_by_guards`); the
        nodes made meanwhile with such a leaf, and those that became one, get the number
        then."""
        nodes, ref, out, table, low = self.nodes, self.ref, self.out, self.table, self.low
        pending: list[int] = []  # nodes made with a placeholder leaf
        reduced: list[int] = []  # nodes of ``d`` that became a placeholder leaf

        def visit(r: int) -> int:
            lev, lo, hi = nodes[r]
            ql = ref[lo]
            if ql is None:
                ql = visit(lo)
            qh = ref[hi]
            if qh is None:
                qh = visit(hi)
            if ql == qh:
                ref[r] = ql
                if ql < low:
                    reduced.append(r)
                return ql
            t = (lev, ql, qh)
            if table is not None:
                k = table.get(t)
                if k is not None:
                    ref[r] = k
                    return k
                table[t] = len(out)
            k = ref[r] = len(out)
            out.append(t)
            if ql < low or qh < low:
                pending.append(k)
            return k

        roots, rep, top, order = self.roots, self.rep, self.top, self.order
        i = 0
        while i < len(order):
            r = roots[rep[order[i]]]
            first = len(out)
            k = ref[r]
            if k is None:
                k = visit(r)
            if k < low or pending:
                k = self._number_fresh(k, first, pending, reduced, weight)
            top.append(k)
            i += 1
        visit = None  # type: ignore[assignment]  # its closure refers to it: break the cycle

    def _number_fresh(self, k: int, first: int, pending: list[int], reduced: list[int],
                      weight: tuple[int, ...]) -> int:
        """Number the placeholder leaves of one state's walk (its root ``k``, its nodes
        from ``first``), lightest path first; returns the root, renamed."""
        out, ref, table, low = self.out, self.ref, self.table, self.low
        nb = -low
        fresh = dict.fromkeys([k] if k < low else [])
        for j in pending:
            _, lo, hi = out[j]
            if lo < low:
                fresh[lo] = None
            if hi < low:
                fresh[hi] = None
        leaf = {x: self.number(~x - nb) for x in _lightest_first(fresh, k, first, out, weight)}
        for j in pending:
            lev, lo, hi = out[j]
            t = out[j] = (lev, leaf.get(lo, lo), leaf.get(hi, hi))
            if table is not None:
                table[t] = j
        for r in reduced:
            ref[r] = leaf[ref[r]]  # type: ignore[index]
        pending.clear()
        reduced.clear()
        return leaf.get(k, k)


def _lightest_first(fresh: dict[int, None], top: int, first: int, out: list[Node],
                    weight: tuple[int, ...]) -> list[int]:
    """The leaves ``fresh`` in the order of their lightest paths from ``top`` (the sum of
    the weights of the atoms on its high edges); ``out[first:]``: the nodes under ``top``
    made by its walk, children first (the only nodes above a fresh leaf)."""
    if len(fresh) == 1:
        return list(fresh)
    dist = {top: 0}
    get = dist.get
    for k in range(len(out) - 1, first - 1, -1):  # parents first
        lev, lo, hi = out[k]
        w = dist[k]
        if lo < 0 or lo >= first:
            c = get(lo)
            if c is None or w < c:
                dist[lo] = w
        if hi < 0 or hi >= first:
            w += weight[lev]
            c = get(hi)
            if c is None or w < c:
                dist[hi] = w
    return sorted(fresh, key=dist.__getitem__)


def _quotient_by_table(d: Diagram, initial: int, block: list[int] | None,
                       in_letter_order: bool) -> tuple[Diagram, list[int]]:
    """:func:`_quotient_numbered` without recursion (for diagrams of many levels): the
    quotient's nodes built first, then numbered."""
    nodes, roots, n = d.nodes, d.roots, len(d.roots)
    if block is None:
        block = list(range(n))
        qnodes, rootkey = list(nodes), list(roots)
    else:
        keys = [0] * len(nodes) + [~block[q] for q in range(n - 1, -1, -1)]
        table: dict[Node, int] = {}
        _relabel(nodes, keys, table)
        qnodes = list(table)  # children first: a key is created after its children's
        rootkey = [keys[r] for r in roots]
    rep = _representatives(block)
    # breadth-first numbering; a node is expanded once: afterwards its leaves are numbered
    new_id = {block[initial]: 0}
    order = [block[initial]]
    done: set[int] = set()
    fresh_of = _fresh_dfs if in_letter_order else _fresh_by_guards
    i = 0
    while i < len(order):
        for b in fresh_of(d.atoms, qnodes, rootkey[rep[order[i]]], new_id, done):
            new_id[b] = len(order)
            order.append(b)
        i += 1
    out = _canonical_nodes(d.atoms, qnodes, [rootkey[rep[b]] for b in order], new_id)
    return out, order


def _fresh_dfs(atoms: tuple[str, ...], qnodes: list[Node], root: int, known: dict[int, int],
               done: set[int]) -> list[int]:
    """Leaves under ``root`` not in ``known``, in least-letter order (levels sorted)."""
    out: dict[int, None] = {}
    stack = [root]
    pop, push = stack.pop, stack.append
    while stack:
        r = pop()
        if r < 0:
            if ~r not in known:
                out[~r] = None
        elif r not in done:
            done.add(r)
            _, lo, hi = qnodes[r]
            push(hi)
            push(lo)
    return list(out)


@functools.lru_cache(maxsize=64)
def _weights(atoms: tuple[str, ...]) -> tuple[int, ...]:
    """The weight of each level's atom in a letter read as a binary number (the first
    sorted atom most significant)."""
    rank = {a: i for i, a in enumerate(sorted(atoms))}
    return tuple(1 << (len(atoms) - 1 - rank[a]) for a in atoms)


def _fresh_by_guards(atoms: tuple[str, ...], qnodes: list[Node], root: int,
                     known: dict[int, int], done: set[int]) -> list[int]:
    """Leaves under ``root`` not in ``known``, in least-letter order over the sorted atoms
    (the levels are not sorted).

    The letter of a path sets the atoms it tests true and every other atom false; as a
    binary number (the first sorted atom most significant) it is the sum of the weights
    ``2^(m-1-rank)`` of the atoms on its high edges, so a leaf's least letter is its
    lightest path: one pass over the nodes, parents first.  Nodes expanded for an earlier
    state (``done``) have no new leaf below and are skipped."""
    reach: list[int] = []
    leaves: list[int] = []
    stack = [root]
    seen: set[int] = set()
    while stack:
        r = stack.pop()
        if r in seen:
            continue
        seen.add(r)
        if r < 0:
            if ~r not in known:
                leaves.append(~r)
        elif r not in done:
            done.add(r)
            reach.append(r)
            _, lo, hi = qnodes[r]
            stack.append(hi)
            stack.append(lo)
    if len(leaves) <= 1:
        return leaves
    weight = _weights(atoms)
    dist: dict[int, int] = {root: 0}
    reach.sort(reverse=True)  # parents first
    for r in reach:
        w = dist[r]
        lev, lo, hi = qnodes[r]
        for child, c in ((lo, w), (hi, w + weight[lev])):
            prev = dist.get(child)
            if prev is None or c < prev:
                dist[child] = c
    return sorted(leaves, key=lambda b: dist[~b])


def split_blocks(members: dict[int, list[int]], block: list[int], sig: Sequence,
                 touched: Iterable[int], fresh: int) -> tuple[list[int], int]:
    """Split each touched block of ``members`` by the states' signatures ``sig``: the
    largest part keeps the block's number, the others get ``fresh``, ``fresh + 1``, ...
    (``block`` updated).  Returns the states that moved and the next fresh number."""
    moved: list[int] = []
    for b in sorted(touched):
        groups: dict = {}
        for q in members[b]:
            groups.setdefault(sig[q], []).append(q)
        if len(groups) == 1:
            continue
        parts = sorted(groups.values(), key=len, reverse=True)
        members[b] = parts[0]
        for part in parts[1:]:
            members[fresh] = part
            for q in part:
                block[q] = fresh
            moved.extend(part)
            fresh += 1
    return moved, fresh


def _refine(nodes: Sequence[Node], roots: Sequence[int], block: list[int], keys: list[int],
            table: dict[Node, int]) -> bool:
    """Refine ``block`` in place to the coarsest partition in which states of a block have
    equal signatures (their roots' keys; ``keys``/``table``: the nodes with leaves read as
    blocks, up to date on entry).  A splitting block keeps its number for its largest part.
    Only states that share their block are looked at again, and only the nodes under them
    when they are few; when few states moved, only the nodes above them and the states
    above changed nodes (long chains of splits cost linear, not quadratic, time).

    Returns True when every state ends alone in its block (the automaton is minimal as it
    is); ``keys``/``table`` are left stale."""
    n = len(roots)
    members: dict[int, list[int]] = {}
    for q in range(n):
        members.setdefault(block[q], []).append(q)
    sig = [keys[r] for r in roots]
    fresh = max(block) + 1
    touched = set(members)
    synced = True  # ``keys`` holds every node's key (not only those under shared blocks)
    up: _Parents | None = None
    while touched:
        moved, fresh = split_blocks(members, block, sig, touched, fresh)
        if len(members) == n:  # every state alone: nothing left to split
            return True
        if not moved:
            return False
        for q in moved:
            keys[~q] = ~block[q]
        shared = [q for m in members.values() if len(m) > 1 for q in m]
        few = n >= 256 and 8 * len(moved) <= n
        states: Iterable[int]
        if few and synced:  # few moved: what changed above them
            if up is None:
                up = _Parents(nodes, roots)
            states = up.relabel_above(moved, nodes, keys, table)
        elif not few and 4 * len(shared) <= n:  # few left to split: the nodes under them
            _relabel_under([roots[q] for q in shared], nodes, keys, table)
            synced = False
            states = shared
        else:
            _relabel(nodes, keys, table)
            synced = True
            states = shared
        touched = set()
        for q in states:
            s = keys[roots[q]]
            if s != sig[q]:
                sig[q] = s
                touched.add(block[q])
    return False


class _Parents:
    """The reverse edges of a diagram, for :func:`_refine`'s incremental rounds."""

    __slots__ = ("parents", "leaf_parents", "rooted")

    def __init__(self, nodes: Sequence[Node], roots: Sequence[int]) -> None:
        self.parents: list[list[int]] = [[] for _ in nodes]
        self.leaf_parents: list[list[int]] = [[] for _ in roots]
        for i, (_, lo, hi) in enumerate(nodes):
            for c in (lo, hi):
                (self.parents[c] if c >= 0 else self.leaf_parents[~c]).append(i)
        self.rooted: dict[int, list[int]] = {}
        for q, r in enumerate(roots):
            self.rooted.setdefault(r, []).append(q)

    def relabel_above(self, moved: list[int], nodes: Sequence[Node], keys: list[int],
                      table: dict[Node, int]) -> set[int]:
        """Update ``keys`` of the nodes above the leaves of ``moved`` (relabelled); returns
        the states whose root may have a new key."""
        parents, rooted = self.parents, self.rooted
        affected: set[int] = set()
        heap: list[int] = []
        queued: set[int] = set()
        for t in moved:
            affected.update(rooted.get(~t, ()))
            for i in self.leaf_parents[t]:
                if i not in queued:
                    queued.add(i)
                    heapq.heappush(heap, i)
        while heap:  # children before parents
            i = heapq.heappop(heap)
            lev, lo, hi = nodes[i]
            kl = keys[lo]
            kh = keys[hi]
            k: int | None
            if kl == kh:
                k = kl
            else:
                t3 = (lev, kl, kh)
                k = table.get(t3)
                if k is None:
                    k = table[t3] = len(table)
            if k != keys[i]:
                keys[i] = k
                affected.update(rooted.get(i, ()))
                for p in parents[i]:
                    if p not in queued:
                        queued.add(p)
                        heapq.heappush(heap, p)
        return affected


def _relabel_under(tops: list[int], nodes: Sequence[Node], keys: list[int],
                   table: dict[Node, int]) -> None:
    """:func:`_relabel` for the nodes under ``tops`` only."""
    seen: set[int] = set()
    stack = [r for r in tops if r >= 0]
    while stack:
        r = stack.pop()
        if r not in seen:
            seen.add(r)
            _, lo, hi = nodes[r]
            if lo >= 0:
                stack.append(lo)
            if hi >= 0:
                stack.append(hi)
    get = table.get
    for i in sorted(seen):
        lev, lo, hi = nodes[i]
        kl = keys[lo]
        kh = keys[hi]
        if kl == kh:
            keys[i] = kl
        else:
            t = (lev, kl, kh)
            k = get(t)
            if k is None:
                k = table[t] = len(table)
            keys[i] = k


def _relabel(nodes: Sequence[Node], keys: list[int], table: dict[Node, int]) -> None:
    """Set ``keys`` of all nodes from those of their children (hash-consed in ``table``,
    reduced); a leaf ``~q``'s key is ``keys[~q]``, at the end of the list."""
    get = table.get
    i = 0
    for lev, lo, hi in nodes:
        kl = keys[lo]
        kh = keys[hi]
        if kl == kh:
            keys[i] = kl
        else:
            t = (lev, kl, kh)
            k = get(t)
            if k is None:
                k = table[t] = len(table)
            keys[i] = k
        i += 1


def _canonical_nodes(atoms: tuple[str, ...], qnodes: list[Node], roots: list[int],
                     leaf_id: dict[int, int]) -> Diagram:
    """The sub-diagram of ``roots`` with leaf ``~b`` renamed ``~leaf_id[b]``, its nodes
    numbered in post-order (low child first) from the roots in order."""
    index: dict[int, int] = {}
    out: list[Node] = []
    new_roots = []
    for root in roots:
        stack = [root]
        while stack:
            r = stack[-1]
            if r < 0 or r in index:
                stack.pop()
                continue
            lev, lo, hi = qnodes[r]
            ilo = ~leaf_id[~lo] if lo < 0 else index.get(lo)
            ihi = ~leaf_id[~hi] if hi < 0 else index.get(hi)
            if ilo is None or ihi is None:
                if ihi is None:
                    stack.append(hi)
                if ilo is None:
                    stack.append(lo)
                continue
            stack.pop()
            index[r] = len(out)
            out.append((lev, ilo, ihi))
        new_roots.append(index[root] if root >= 0 else ~leaf_id[~root])
    return Diagram.unchecked(atoms, out, new_roots)


def acceptance_combinations(a: Diagram, acc_a: frozenset[int], b: Diagram,
                            acc_b: frozenset[int], states_a: Sequence[int],
                            states_b: Sequence[int]) -> dict[tuple[int, int], int]:
    """For every pair ``(p, q)`` of ``states_a × states_b``: which combinations of "``a``
    accepts the word from ``p``" and "``b`` accepts it from ``q``" some word realises, as
    a mask (bit ``2 * x + y`` for acceptance ``x`` from ``p``, ``y`` from ``q``).

    One walk of the product of all pairs (memoised across them), then the masks
    propagated backwards to a fixpoint."""
    atoms, b = _product_levels(a, b, None)
    states: _PairStates = _PairStates(10 ** 9)
    for p in states_a:
        for q in states_b:
            states.number((p, q))
    walk = _PairWalk(a, b, atoms, states)
    d = Diagram.unchecked(atoms, walk.out.nodes, walk.roots(a.roots, b.roots))
    pairs = states.pairs
    mask = [1 << (2 * (p in acc_a) + (q in acc_b)) for p, q in pairs]
    preds: list[list[int]] = [[] for _ in pairs]
    for i in range(len(pairs)):
        for j in d.targets(i):
            if j != i:
                preds[j].append(i)
    work = list(range(len(pairs)))
    while work:
        j = work.pop()
        m = mask[j]
        for i in preds[j]:
            if mask[i] | m != mask[i]:
                mask[i] |= m
                work.append(i)
    n = len(states_a) * len(states_b)
    return {pairs[i]: mask[i] for i in range(n)}
