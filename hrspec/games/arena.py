"""Finite turn-based game arenas with integer-indexed (CSR) storage.

Vertices are ``0 .. n-1``.  Owner 0 is the system (the even player of parity
games), owner 1 the environment (the odd player).  Every vertex has at least
one successor (the arena is *serial*); constructors report dead ends as
:class:`~hrspec.errors.GameError`.
"""

from __future__ import annotations

from array import array
from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field
import sys
from itertools import accumulate, chain

from hrspec.errors import GameError, LimitExceededError

__all__ = ["Arena", "LazyNames", "arena_from_game_graph", "arena_from_coded_graph",
           "csr_from_lists", "reverse_csr", "SYSTEM", "ENVIRONMENT"]

SYSTEM = 0
ENVIRONMENT = 1


def reverse_csr(n: int, offsets: array, targets: array) -> tuple[array, array]:
    """Predecessor CSR of a successor CSR.

    Parameters
    ----------
    n : int
        Number of vertices.
    offsets, targets : array('i')
        Successor CSR: successors of ``v`` are ``targets[offsets[v]:offsets[v+1]]``.

    Returns
    -------
    tuple of array('i')
        ``(pred_offsets, pred_sources)``, predecessors of each vertex in increasing order.
    """
    jit = sys.modules.get("hrspec.games.product_jit")
    if jit is not None and n and jit.loaded():  # the kernels are in the process: the same arrays
        return jit.reverse(n, offsets, targets)
    return _reverse_lists(n, offsets, targets)


def _reverse_lists(n: int, offsets, targets) -> tuple[array, array]:
    """:func:`reverse_csr` in Python."""
    tl = targets.tolist() if isinstance(targets, array) else list(targets)
    ol = offsets.tolist() if isinstance(offsets, array) else list(offsets)
    counts = [0] * (n + 1)
    for t in tl:
        counts[t + 1] += 1
    starts = list(accumulate(counts))
    pos = starts[:]
    out = [0] * len(tl)
    for v in range(n):
        for t in tl[ol[v]:ol[v + 1]]:
            out[pos[t]] = v
            pos[t] += 1
    return array("i", starts), array("i", out)


def csr_from_lists(succs: Sequence[Sequence[int]]) -> tuple[array, array]:
    """Successor CSR ``(offsets, targets)`` of per-vertex successor lists."""
    offsets = array("i", accumulate(map(len, succs), initial=0))
    targets = array("i", chain.from_iterable(succs))
    return offsets, targets


class LazyNames(Sequence):
    """Vertex names made on demand: ``make(i)`` is the name of vertex ``i`` (``n`` of them).

    Solver-built arenas (products, parity games) name every vertex after the vertices it
    is made of; most names are never read. Equal to the tuple of its names; indexing by a
    slice, iterating, comparing or hashing makes them all once."""

    __slots__ = ("_n", "_make", "_all")

    def __init__(self, n: int, make: Callable[[int], str]) -> None:
        self._n, self._make = n, make
        self._all: tuple[str, ...] | None = None

    def _names(self) -> tuple[str, ...]:
        if self._all is None:
            self._all = tuple(map(self._make, range(self._n)))
        return self._all

    def __len__(self) -> int:
        return self._n

    def __getitem__(self, i):
        if self._all is not None or not isinstance(i, int):
            return self._names()[i]
        if i < 0:
            i += self._n
        if not 0 <= i < self._n:
            raise IndexError("vertex name index out of range")
        return self._make(i)

    def __iter__(self):
        return iter(self._names())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, (tuple, LazyNames)):
            return self._names() == (other if isinstance(other, tuple) else other._names())
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self._names())

    def __repr__(self) -> str:
        return repr(self._names())

    def __reduce__(self) -> tuple:
        return (tuple, (self._names(),))


@dataclass(frozen=True, slots=True)
class Arena:
    """A finite, serial, turn-based game graph.

    Parameters
    ----------
    owner : bytes
        ``owner[v]`` is 0 (system, even player) or 1 (environment, odd player).
    succ_offsets, succ_targets : array('i')
        Successor CSR: the successors of ``v`` are
        ``succ_targets[succ_offsets[v]:succ_offsets[v+1]]`` (no duplicates).
    pred_offsets, pred_sources : array('i')
        Predecessor CSR, the reverse of the successor CSR.
    names : tuple of str
        A unique display name per vertex.
    labels : tuple of frozenset of str
        The atoms true at each vertex.

    Raises
    ------
    GameError
        On inconsistent sizes, out-of-range targets, or a vertex without successors.
    """

    owner: bytes
    succ_offsets: array
    succ_targets: array
    pred_offsets: array
    pred_sources: array
    names: tuple[str, ...]
    labels: tuple[frozenset[str], ...]
    _ids: dict | None = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        n = len(self.owner)
        if len(self.succ_offsets) != n + 1 or len(self.pred_offsets) != n + 1:
            raise GameError(f"arena: CSR offsets must have {n + 1} entries")
        if self.succ_offsets[0] != 0 or self.succ_offsets[n] != len(self.succ_targets):
            raise GameError("arena: successor offsets do not span the target array")
        if len(self.pred_sources) != len(self.succ_targets):
            raise GameError("arena: predecessor CSR has a different number of edges")
        if len(self.names) != n or len(self.labels) != n:
            raise GameError("arena: need one name and one label set per vertex")
        if any(o not in (0, 1) for o in set(self.owner)):
            raise GameError("arena: owners must be 0 (system) or 1 (environment)")
        off = self.succ_offsets
        for v in range(n):
            if off[v + 1] <= off[v]:
                raise GameError(f"arena: vertex {self.names[v]!r} has no successor (the arena must be serial)")
        if n and (min(self.succ_targets) < 0 or max(self.succ_targets) >= n):
            raise GameError("arena: a successor is out of range")
        index: dict[str, int] = {}
        for v, name in enumerate(self.names):
            if name in index:
                raise GameError(f"arena: duplicate vertex name {name!r}")
            index[name] = v
        object.__setattr__(self, "_ids", index)

    @property
    def _index(self) -> dict[str, int]:
        """Vertex name -> id (of an arena built by :meth:`trusted`, made on first use)."""
        ids = self._ids
        if ids is None:
            ids = dict(zip(self.names, range(len(self.owner))))
            object.__setattr__(self, "_ids", ids)
        return ids

    # ------------------------------------------------------------------ constructors
    @classmethod
    def from_csr(cls, owner: Iterable[int], offsets: Iterable[int], targets: Iterable[int],
                 names: Sequence[str] | None = None,
                 labels: Sequence[Iterable[str]] | None = None) -> Arena:
        """Arena from a successor CSR; computes the predecessor CSR.

        Parameters
        ----------
        owner : iterable of int
            0 or 1 per vertex.
        offsets, targets : iterable of int
            Successor CSR (``len(offsets) == n + 1``).
        names : sequence of str, optional
            Display names (default ``"0"``, ``"1"``, ...).
        labels : sequence of iterables of str, optional
            Atoms true per vertex (default: none).
        """
        own = bytes(owner)
        off = offsets if isinstance(offsets, array) and offsets.typecode == "i" else array("i", offsets)
        tgt = targets if isinstance(targets, array) and targets.typecode == "i" else array("i", targets)
        n = len(own)
        if len(off) != n + 1:
            raise GameError(f"arena: CSR offsets must have {n + 1} entries")
        if n and len(tgt) and (min(tgt) < 0 or max(tgt) >= n):
            raise GameError("arena: a successor is out of range")
        for v in range(n):
            if off[v + 1] < off[v]:
                raise GameError("arena: CSR offsets must be non-decreasing")
        poff, psrc = reverse_csr(n, off, tgt)
        nm = tuple(str(v) for v in range(n)) if names is None else tuple(names)
        empty: frozenset[str] = frozenset()
        lb = tuple(empty for _ in range(n)) if labels is None else tuple(frozenset(x) for x in labels)
        return cls(own, off, tgt, poff, psrc, nm, lb)

    @classmethod
    def trusted(cls, owner: bytes, succ_offsets: array, succ_targets: array,
                names: Sequence[str], labels: Sequence[frozenset[str]],
                pred: tuple[array, array] | None = None) -> Arena:
        """Arena from data known to be valid, without the checks of the constructor.

        For arenas built by the solvers themselves (products, reductions): the caller
        guarantees what :meth:`from_csr` and the constructor would check (owners 0/1, a
        serial successor CSR with targets in range, distinct names, one label set per
        vertex).  The result equals ``from_csr(owner, succ_offsets, succ_targets, names,
        labels)``; nothing is copied or converted.

        Parameters
        ----------
        owner : bytes
        succ_offsets, succ_targets : array('i')
        names : sequence of str
            Stored as a tuple, or as it is when a :class:`LazyNames`.
        labels : sequence of frozenset of str
            Stored as a tuple.
        pred : (array('i'), array('i')), optional
            The predecessor CSR when the caller has it (else computed).
        """
        n = len(owner)
        poff, psrc = reverse_csr(n, succ_offsets, succ_targets) if pred is None else pred
        self = object.__new__(cls)
        nm = names if type(names) in (tuple, LazyNames) else tuple(names)
        setattr_ = object.__setattr__
        setattr_(self, "owner", owner)
        setattr_(self, "succ_offsets", succ_offsets)
        setattr_(self, "succ_targets", succ_targets)
        setattr_(self, "pred_offsets", poff)
        setattr_(self, "pred_sources", psrc)
        setattr_(self, "names", nm)
        setattr_(self, "labels", labels if type(labels) is tuple else tuple(labels))
        setattr_(self, "_ids", None)  # the name index is made on first use
        return self

    def with_owner_trusted(self, owner: bytes) -> Arena:
        """:meth:`with_owner` without re-validating the graph (``owner`` must be bytes of
        0/1, one per vertex); the copy shares the vertex-name index."""
        other = object.__new__(type(self))
        setattr_ = object.__setattr__
        for name in ("succ_offsets", "succ_targets", "pred_offsets", "pred_sources", "names",
                     "labels", "_ids"):
            setattr_(other, name, getattr(self, name))
        setattr_(other, "owner", owner)
        return other

    @classmethod
    def from_edges(cls, vertices: Iterable[tuple], edges: Iterable[tuple[Hashable, Hashable]]) -> Arena:
        """Arena from explicit vertex and edge lists.

        Parameters
        ----------
        vertices : iterable of tuples
            ``(name, owner)`` or ``(name, owner, labels)``; vertex ids follow this order.
        edges : iterable of pairs
            ``(source_name, target_name)``.

        Raises
        ------
        GameError
            On duplicate vertices or edges, unknown names, bad owners, or dead ends.
        """
        index: dict = {}
        owners: list[int] = []
        names: list[str] = []
        labels: list[frozenset[str]] = []
        for item in vertices:
            if not isinstance(item, tuple) or len(item) not in (2, 3):
                raise GameError(f"vertex {item!r}: expected (name, owner) or (name, owner, labels)")
            name, own = item[0], item[1]
            if name in index:
                raise GameError(f"duplicate vertex {name!r}")
            if own not in (0, 1):
                raise GameError(f"vertex {name!r}: owner must be 0 (system) or 1 (environment), not {own!r}")
            index[name] = len(owners)
            owners.append(own)
            names.append(str(name))
            labels.append(frozenset(item[2]) if len(item) == 3 else frozenset())
        succs: list[list[int]] = [[] for _ in owners]
        seen: set[tuple[int, int]] = set()
        for e in edges:
            if len(e) != 2:
                raise GameError(f"edge {e!r}: expected (source, target)")
            a, b = e
            if a not in index:
                raise GameError(f"edge ({a!r}, {b!r}): unknown source vertex {a!r}")
            if b not in index:
                raise GameError(f"edge ({a!r}, {b!r}): unknown target vertex {b!r}")
            key = (index[a], index[b])
            if key in seen:
                raise GameError(f"duplicate edge ({a!r}, {b!r})")
            seen.add(key)
            succs[key[0]].append(key[1])
        for v, lst in enumerate(succs):
            if not lst:
                raise GameError(f"vertex {names[v]!r} has no successor (the arena must be serial)")
        if len(set(names)) != len(names):
            raise GameError("vertex names must be distinct as strings")
        off, tgt = csr_from_lists(succs)
        return cls.from_csr(owners, off, tgt, names, labels)

    # ------------------------------------------------------------------ queries
    @property
    def num_vertices(self) -> int:
        """Number of vertices."""
        return len(self.owner)

    @property
    def num_edges(self) -> int:
        """Number of edges."""
        return len(self.succ_targets)

    def successors(self, v: int) -> array:
        """Successors of ``v``."""
        return self.succ_targets[self.succ_offsets[v]:self.succ_offsets[v + 1]]

    def predecessors(self, v: int) -> array:
        """Predecessors of ``v``."""
        return self.pred_sources[self.pred_offsets[v]:self.pred_offsets[v + 1]]

    def has_edge(self, u: int, v: int) -> bool:
        """Whether ``u -> v`` is an edge."""
        return v in self.successors(u)

    def index(self, name: str) -> int:
        """The vertex id of a name; GameError if unknown."""
        try:
            return self._index[name]
        except KeyError:
            raise GameError(f"unknown vertex {name!r}") from None

    def vertices_of(self, player: int) -> list[int]:
        """Vertices owned by ``player``."""
        return [v for v in range(len(self.owner)) if self.owner[v] == player]

    def with_owner(self, owner: Iterable[int]) -> Arena:
        """The same graph with other owners."""
        return Arena(bytes(owner), self.succ_offsets, self.succ_targets, self.pred_offsets,
                     self.pred_sources, self.names, self.labels)

    # ------------------------------------------------------------------ notebook display
    def _repr_text(self, limit: int = 40) -> str:
        """A readable listing: sizes, then each vertex (owner, label, successors), at most
        ``limit`` vertices."""
        n = self.num_vertices
        sys_n = sum(1 for o in self.owner if o == 0)
        lines = [f"Arena: {n} vertices ({sys_n} system, {n - sys_n} environment), "
                 f"{self.num_edges} edges"]
        for v in range(min(n, limit)):
            who = "sys" if self.owner[v] == 0 else "env"
            label = "{" + ", ".join(sorted(self.labels[v])) + "}"
            succ = ", ".join(self.names[w] for w in self.successors(v))
            lines.append(f"  {self.names[v]} [{who}] {label} -> {succ}")
        if n > limit:
            lines.append(f"  ... {n - limit} more vertices")
        return "\n".join(lines)

    def _repr_pretty_(self, p, cycle: bool) -> None:
        """IPython's text display (the picture is :func:`hrspec.render.to_svg`)."""
        p.text(self._repr_text())


def arena_from_game_graph(initial: Iterable[tuple[Hashable, Hashable]],
                          env_moves: Callable[[Hashable, Hashable], Iterable[Hashable]],
                          sys_moves: Callable[[Hashable, Hashable], Iterable[Hashable]],
                          label: Callable[[Hashable, Hashable], Iterable[str]] | None = None,
                          *, max_vertices: int = 1_000_000,
                          dead_ends: str = "error",
                          name: Callable[[str, Hashable, Hashable], str] | None = None,
                          distinct: bool = False,
                          ) -> tuple[Arena, dict[tuple[str, Hashable, Hashable], int]]:
    """Turn-based arena of a game graph ``G = (X, Y, δe, δs)``, reachable part only.

    The environment moves first, ``x' ∈ δe(x, y)``, then the system answers seeing
    ``x'``: ``y' ∈ δs(x', y)``.  Environment vertices are ``("env", x, y)`` (the play's
    letters) and system vertices are ``("sys", x', y)``; ``("env", x, y)`` has an edge to
    ``("sys", x', y)`` for each ``x' ∈ δe(x, y)``, and ``("sys", x', y)`` to
    ``("env", x', y')`` for each ``y' ∈ δs(x', y)``.

    Parameters
    ----------
    initial : iterable of (x, y)
        Initial letters; exploration starts at these environment vertices.
    env_moves : callable
        ``δe(x, y)``: iterable of new environment states.
    sys_moves : callable
        ``δs(x', y)``: iterable of new system states.
    label : callable, optional
        Atoms true in state ``(x, y)``; applied to env vertices ``(x, y)`` and to sys
        vertices ``(x', y)`` alike (products read env-vertex labels by default).
    max_vertices : int
        Size limit; exceeding it raises :class:`LimitExceededError`.
    dead_ends : {"error", "loop"}
        A state without moves raises GameError (``"error"``) or gets a self-loop
        (``"loop"``: the play stays there forever; use it for exit sinks).
    name : callable, optional
        ``name(kind, x, y) -> str`` display names (default ``"env(x,y)"``/``"sys(x,y)"``
        with ``repr`` of the states).
    distinct : bool
        The move functions never repeat a state in one call (skips removing repeats).

    Returns
    -------
    (Arena, dict)
        The arena and the map from ``(kind, x, y)`` keys to vertex ids.  Vertices are
        numbered in breadth-first order, so the result is deterministic when the move
        functions enumerate in a deterministic order.
    """
    if dead_ends not in ("error", "loop"):
        raise GameError(f"dead_ends must be 'error' or 'loop', not {dead_ends!r}")
    if name is None:
        def name(kind: str, x: Hashable, y: Hashable) -> str:
            return f"{kind}({x!r},{y!r})"
    keys, index, succs = _explore(initial, env_moves, sys_moves, max_vertices=max_vertices,
                                  dead_ends=dead_ends, distinct=distinct)
    owners = bytes([1 if k[0] == "env" else 0 for k in keys])
    names = [name(k[0], k[1], k[2]) for k in keys]
    empty: frozenset[str] = frozenset()
    labels = [frozenset(label(k[1], k[2])) if label is not None else empty for k in keys]
    off, tgt = csr_from_lists(succs)
    # serial and in range by construction; only the names come from the caller
    arena = Arena.trusted(owners, off, tgt, names, labels)
    if len(arena._index) != len(keys):  # two equal names: the checked constructor says which
        Arena.from_csr(owners, off, tgt, names, labels)
    return arena, index


#: Bits of a coded state in :func:`arena_from_coded_graph`'s vertex keys.
_CODE_BITS = 32
_CODE_MASK = (1 << _CODE_BITS) - 1


def arena_from_coded_graph(initial: Iterable[tuple[int, int]],
                           env_moves: Callable[[int, int], Sequence[int]],
                           sys_moves: Callable[[int, int], Sequence[int]],
                           label: Callable[[int, int], frozenset[str]],
                           name: Callable[[str, int, int], str], *,
                           max_vertices: int = 1_000_000, dead_ends: str = "error",
                           ) -> tuple[Arena, list[tuple[str, int, int]]]:
    """:func:`arena_from_game_graph` for states numbered ``0 .. 2**32 - 1`` whose move
    functions never repeat a state in one call (``distinct=True``): the same arena.

    An environment vertex's successors depend only on the sequence its move function
    returns and the system state, so a sequence object returned again at the same system
    state (a memoised answer) reuses the successors found before.

    Returns
    -------
    (Arena, list)
        The arena and the ``(kind, x, y)`` key of each vertex, in vertex order.
    """
    if dead_ends not in ("error", "loop"):
        raise GameError(f"dead_ends must be 'error' or 'loop', not {dead_ends!r}")
    codes, succs = _explore_coded(initial, env_moves, sys_moves, max_vertices, dead_ends)
    keys = [("sys" if c & 1 else "env", c >> (_CODE_BITS + 1), (c >> 1) & _CODE_MASK)
            for c in codes]
    owners = bytes([1 ^ (c & 1) for c in codes])
    names = [name(*k) for k in keys]
    memo: dict[int, frozenset[str]] = {}
    labels = []
    for c, (_, x, y) in zip(codes, keys):
        lb = memo.get(c >> 1)
        if lb is None:
            lb = memo[c >> 1] = frozenset(label(x, y))
        labels.append(lb)
    off, tgt = csr_from_lists(succs)
    arena = Arena.trusted(owners, off, tgt, names, labels)
    if len(arena._index) != len(keys):  # two equal names: the checked constructor says which
        Arena.from_csr(owners, off, tgt, names, labels)
    return arena, keys


def _explore_coded(initial: Iterable[tuple[int, int]],
                   env_moves: Callable[[int, int], Sequence[int]],
                   sys_moves: Callable[[int, int], Sequence[int]],
                   max_vertices: int, dead_ends: str) -> tuple[list[int], list[list[int]]]:
    """:func:`_explore` on coded states: per vertex in breadth-first order its code
    ``(x << 32 | y) << 1 | is_sys``, and its successors."""
    index: dict[int, int] = {}
    codes: list[int] = []
    get = index.get
    bits = _CODE_BITS

    def new(code: int) -> int:
        if len(codes) >= max_vertices:
            raise LimitExceededError(f"game graph: more than {max_vertices} vertices reachable")
        v = index[code] = len(codes)
        codes.append(code)
        return v

    for x, y in initial:
        if not (0 <= x <= _CODE_MASK and 0 <= y <= _CODE_MASK):
            raise GameError(f"game graph: coded states must be in 0..{_CODE_MASK}")
        if (x << bits | y) << 1 not in index:
            new((x << bits | y) << 1)
    if not codes:
        raise GameError("game graph: no initial state")
    succs: list[list[int]] = []
    seen_env: dict[tuple[int, int], tuple] = {}
    head = 0
    while head < len(codes):
        code = codes[head]
        a, b = code >> (bits + 1), (code >> 1) & _CODE_MASK
        if code & 1:
            high = a << (bits + 1)
            nxt = [v if (v := get(high | y2 << 1)) is not None else new(high | y2 << 1)
                   for y2 in sys_moves(a, b)]
        else:
            moves = env_moves(a, b)
            hit = seen_env.get((id(moves), b))
            if hit is not None and hit[0] is moves:  # the entry holds ``moves``: ids stay unique
                nxt = hit[1]
            else:
                nxt = [v if (v := get(c2)) is not None else new(c2)
                       for c2 in [(x2 << bits | b) << 1 | 1 for x2 in moves]]
                seen_env[(id(moves), b)] = (moves, nxt)
        if not nxt:
            if dead_ends == "error":
                who = "system" if code & 1 else "environment"
                raise GameError(f"game graph: the {who} has no move in state ({a!r}, {b!r})")
            nxt = [head]
        succs.append(nxt)
        head += 1
    return codes, succs


_Key = tuple[str, Hashable, Hashable]


def _explore(initial: Iterable[tuple[Hashable, Hashable]],
             env_moves: Callable[[Hashable, Hashable], Iterable[Hashable]],
             sys_moves: Callable[[Hashable, Hashable], Iterable[Hashable]], *,
             max_vertices: int, dead_ends: str, distinct: bool,
             ) -> tuple[list[_Key], dict[_Key, int], list[list[int]]]:
    """Breadth-first exploration of a game graph: vertex keys in order, their ids, successors."""
    index: dict[_Key, int] = {}
    keys: list[_Key] = []
    get = index.get
    unique = (lambda moves: moves) if distinct else _unique

    def add(key: _Key) -> int:
        v = get(key)
        if v is None:
            if len(keys) >= max_vertices:
                raise LimitExceededError(f"game graph: more than {max_vertices} vertices reachable")
            v = len(keys)
            index[key] = v
            keys.append(key)
        return v

    for x, y in initial:
        add(("env", x, y))
    if not keys:
        raise GameError("game graph: no initial state")
    succs: list[list[int]] = []
    head = 0
    while head < len(keys):
        kind, a, b = keys[head]
        if kind == "env":
            nxt = [add(("sys", x2, b)) for x2 in unique(env_moves(a, b))]
        else:
            nxt = [add(("env", a, y2)) for y2 in unique(sys_moves(a, b))]
        if not nxt:
            if dead_ends == "error":
                who = "environment" if kind == "env" else "system"
                raise GameError(f"game graph: the {who} has no move in state ({a!r}, {b!r})")
            nxt = [head]
        succs.append(nxt)
        head += 1
    return keys, index, succs


def _unique(items: Iterable[Hashable]) -> list[Hashable]:
    seen: set = set()
    out = []
    for it in items:
        if it not in seen:
            seen.add(it)
            out.append(it)
    return out
