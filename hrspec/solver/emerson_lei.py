"""Emerson–Lei objectives: positive Boolean formulas over Büchi and co-Büchi sets.

An Emerson–Lei objective on an arena is a tuple of vertex sets ``S_0, …, S_{k-1}`` and a
positive Boolean formula over atoms ``Inf(j)`` ("the play visits ``S_j`` infinitely often",
``G F S_j``) and ``Fin(j)`` ("only finitely often", ``F G ¬S_j``).  A play satisfies it when
the formula holds for the set of indices ``j`` whose sets it visits infinitely often.  Every
Boolean combination of Büchi and co-Büchi conditions (generalised Büchi, Streett, Rabin,
Muller on a product) is of this form; the objective is prefix-independent.

Two solvers, which agree (``tests/solver/test_emerson_lei.py`` checks both against an
independent oracle):

* :func:`emerson_lei_regions`: winning regions by Zielonka's recursive algorithm for Muller
  conditions, read on sets of indices (the Zielonka tree of the formula);
* :func:`solve_emerson_lei`: regions and a finite-memory winning strategy, by reduction to
  a max-parity game on the arena × a memory that reads the sets each vertex is in: the
  leaves of the condition's Zielonka tree (default) or an *index appearance record* (the
  order in which the sets were last visited); solved by
  :func:`hrspec.solver.parity.solve_parity`.
"""

from __future__ import annotations

import itertools
from array import array
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.solver.parity import solve_parity

__all__ = [
    "Inf", "Fin", "And", "Or", "Const", "TRUE", "FALSE", "Condition",
    "holds", "negate", "indices", "and_", "or_",
    "EmersonLei", "simplify", "emerson_lei_regions", "cooperative_region",
    "ELStrategy", "ELSolution", "solve_emerson_lei", "MAX_SETS", "MAX_TREE_NODES", "MEMORIES",
]

#: Most acceptance sets a solver accepts after simplification (a record has k! orders).
MAX_SETS = 8
#: Most nodes of a condition's Zielonka tree.
MAX_TREE_NODES = 20_000


@dataclass(frozen=True, slots=True)
class Inf:
    """``G F S_index``: the play visits set ``index`` infinitely often."""

    index: int

    def __post_init__(self) -> None:
        if not isinstance(self.index, int) or isinstance(self.index, bool) or self.index < 0:
            raise GameError(f"Inf: set index must be a non-negative integer, not {self.index!r}")

    def __str__(self) -> str:
        return f"Inf({self.index})"


@dataclass(frozen=True, slots=True)
class Fin:
    """``F G ¬S_index``: the play visits set ``index`` only finitely often."""

    index: int

    def __post_init__(self) -> None:
        if not isinstance(self.index, int) or isinstance(self.index, bool) or self.index < 0:
            raise GameError(f"Fin: set index must be a non-negative integer, not {self.index!r}")

    def __str__(self) -> str:
        return f"Fin({self.index})"


@dataclass(frozen=True, slots=True)
class Const:
    """``true`` or ``false``."""

    value: bool

    def __post_init__(self) -> None:
        if not isinstance(self.value, bool):
            raise GameError(f"Const: value must be a bool, not {self.value!r}")

    def __str__(self) -> str:
        return "t" if self.value else "f"


TRUE = Const(True)
FALSE = Const(False)


def _parts(kind: str, parts) -> tuple:
    parts = tuple(parts)
    for p in parts:
        if not isinstance(p, (Inf, Fin, Const, And, Or)):
            raise GameError(f"{kind}: {p!r} is not a condition")
    return parts


@dataclass(frozen=True, slots=True)
class And:
    """Conjunction (``true`` when empty)."""

    parts: tuple

    def __post_init__(self) -> None:
        object.__setattr__(self, "parts", _parts("And", self.parts))

    def __str__(self) -> str:
        return "(" + " & ".join(map(str, self.parts)) + ")" if self.parts else "t"


@dataclass(frozen=True, slots=True)
class Or:
    """Disjunction (``false`` when empty)."""

    parts: tuple

    def __post_init__(self) -> None:
        object.__setattr__(self, "parts", _parts("Or", self.parts))

    def __str__(self) -> str:
        return "(" + " | ".join(map(str, self.parts)) + ")" if self.parts else "f"


Condition = Inf | Fin | Const | And | Or


def holds(cond: Condition, inf: frozenset[int] | set[int]) -> bool:
    """Whether ``cond`` holds of a play whose infinitely visited sets are ``inf``."""
    if isinstance(cond, Inf):
        return cond.index in inf
    if isinstance(cond, Fin):
        return cond.index not in inf
    if isinstance(cond, Const):
        return cond.value
    if isinstance(cond, And):
        return all(holds(p, inf) for p in cond.parts)
    return any(holds(p, inf) for p in cond.parts)


def negate(cond: Condition) -> Condition:
    """The dual condition (``Inf`` ↔ ``Fin``, ``And`` ↔ ``Or``): it holds iff ``cond`` fails."""
    if isinstance(cond, Inf):
        return Fin(cond.index)
    if isinstance(cond, Fin):
        return Inf(cond.index)
    if isinstance(cond, Const):
        return Const(not cond.value)
    if isinstance(cond, And):
        return Or(tuple(negate(p) for p in cond.parts))
    return And(tuple(negate(p) for p in cond.parts))


def indices(cond: Condition) -> frozenset[int]:
    """The set indices the condition mentions."""
    if isinstance(cond, (Inf, Fin)):
        return frozenset([cond.index])
    if isinstance(cond, Const):
        return frozenset()
    return frozenset().union(*(indices(p) for p in cond.parts))


def and_(*parts: Condition) -> Condition:
    """Conjunction with constants folded."""
    out: list[Condition] = []
    for p in parts:
        if p == FALSE:
            return FALSE
        if p != TRUE:
            out.extend(p.parts if isinstance(p, And) else [p])
    return out[0] if len(out) == 1 else And(tuple(out)) if out else TRUE


def or_(*parts: Condition) -> Condition:
    """Disjunction with constants folded."""
    out: list[Condition] = []
    for p in parts:
        if p == TRUE:
            return TRUE
        if p != FALSE:
            out.extend(p.parts if isinstance(p, Or) else [p])
    return out[0] if len(out) == 1 else Or(tuple(out)) if out else FALSE


def _rename(cond: Condition, inf_value: Mapping[int, Condition]) -> Condition:
    """``cond`` with ``Inf(j)`` replaced by ``inf_value[j]`` (``Fin(j)`` by its negation)."""
    if isinstance(cond, Inf):
        return inf_value[cond.index]
    if isinstance(cond, Fin):
        return negate(inf_value[cond.index])
    if isinstance(cond, Const):
        return cond
    parts = [_rename(p, inf_value) for p in cond.parts]
    return and_(*parts) if isinstance(cond, And) else or_(*parts)


@dataclass(frozen=True, slots=True)
class EmersonLei:
    """``player`` wins the plays whose infinitely visited sets satisfy ``condition``.

    Parameters
    ----------
    sets : tuple of frozenset of int
        The acceptance sets ``S_j`` (vertex ids).
    condition : Condition
        Over indices ``0 .. len(sets) - 1``.
    player : int
        0 (system) or 1 (environment).
    """

    sets: tuple
    condition: Condition
    player: int = 0

    def __post_init__(self) -> None:
        object.__setattr__(self, "sets", tuple(frozenset(s) for s in self.sets))
        if self.player not in (0, 1):
            raise GameError(f"Emerson-Lei objective: player must be 0 or 1, not {self.player!r}")
        if not isinstance(self.condition, (Inf, Fin, Const, And, Or)):
            raise GameError(f"Emerson-Lei objective: {self.condition!r} is not a condition")
        bad = [j for j in indices(self.condition) if j >= len(self.sets)]
        if bad:
            raise GameError(f"Emerson-Lei objective: set {bad[0]} used, but only {len(self.sets)} sets given")

    def colours(self, n: int) -> list[frozenset[int]]:
        """Per vertex ``0 .. n-1``, the indices of the sets it belongs to."""
        col: list[set[int]] = [set() for _ in range(n)]
        for j, s in enumerate(self.sets):
            for v in s:
                if not 0 <= v < n:
                    raise GameError(f"Emerson-Lei objective: set {j} holds {v!r}, not a vertex")
                col[v].add(j)
        return [frozenset(c) for c in col]

    def holds_on(self, vertices: Iterable[int]) -> bool:
        """Whether a play visiting exactly ``vertices`` infinitely often satisfies it."""
        vs = set(vertices)
        return holds(self.condition, frozenset(j for j, s in enumerate(self.sets) if s & vs))


def simplify(obj: EmersonLei, n: int) -> EmersonLei:
    """An equivalent objective on an ``n``-vertex arena without unused, empty, full or
    repeated sets, the condition constant-folded."""
    keep: dict[frozenset[int], int] = {}
    sets: list[frozenset[int]] = []
    value: dict[int, Condition] = {}
    used = indices(obj.condition)
    for j, s in enumerate(obj.sets):
        if j not in used:
            continue
        if not s:
            value[j] = FALSE
        elif len(s) == n:
            value[j] = TRUE
        else:
            if s not in keep:
                keep[s] = len(sets)
                sets.append(s)
            value[j] = Inf(keep[s])
    cond = _rename(obj.condition, value)
    live = sorted(indices(cond))
    renum = {j: Inf(i) for i, j in enumerate(live)}
    return EmersonLei(tuple(sets[j] for j in live), _rename(cond, renum), obj.player)


# --------------------------------------------------------------------------- regions


def _attractor(succ, pred, owner, alive: set[int], player: int, target: set[int]) -> set[int]:
    attr = set(target)
    count: dict[int, int] = {}
    queue = list(attr)
    for u in queue:
        for p in pred[u]:
            if p in attr or p not in alive:
                continue
            if owner[p] == player:
                attr.add(p)
                queue.append(p)
            else:
                c = count.get(p)
                if c is None:
                    c = sum(1 for w in succ[p] if w in alive)
                c -= 1
                count[p] = c
                if c == 0:
                    attr.add(p)
                    queue.append(p)
    return attr


def _children(cond: Condition, top: frozenset[int]) -> list[frozenset[int]]:
    """Maximal proper subsets of ``top`` on which ``cond`` has the other value."""
    want = not holds(cond, top)
    items = sorted(top)
    found: list[frozenset[int]] = []
    for size in range(len(items) - 1, -1, -1):
        for sub in itertools.combinations(items, size):
            d = frozenset(sub)
            if holds(cond, d) == want and not any(d < f for f in found):
                found.append(d)
    return found


def _zielonka(succ, pred, owner, col, cond, alive: set[int]) -> tuple[set[int], set[int]]:
    if not alive:
        return set(), set()
    top = frozenset().union(*(col[v] for v in alive))
    p = 0 if holds(cond, top) else 1
    children = _children(cond, top)
    if not children:
        return (set(alive), set()) if p == 0 else (set(), set(alive))
    game, lost = set(alive), set()
    progress = True
    while progress and game:
        progress = False
        for d in children:
            x = _attractor(succ, pred, owner, game, p, {v for v in game if not col[v] <= d})
            w = _zielonka(succ, pred, owner, col, cond, game - x)[1 - p]
            if w:
                b = _attractor(succ, pred, owner, game, 1 - p, w)
                lost |= b
                game -= b
                progress = True
                break
    return (game, lost) if p == 0 else (lost, game)


def _lists(arena: Arena) -> tuple[list, list]:
    off, tgt = arena.succ_offsets.tolist(), arena.succ_targets.tolist()
    poff, psrc = arena.pred_offsets.tolist(), arena.pred_sources.tolist()
    n = arena.num_vertices
    return ([tgt[off[v]:off[v + 1]] for v in range(n)],
            [psrc[poff[v]:poff[v + 1]] for v in range(n)])


def _checked(arena: Arena, obj: EmersonLei) -> EmersonLei:
    n = arena.num_vertices
    obj.colours(n)  # validates the vertex ids
    obj = simplify(obj, n)
    if len(obj.sets) > MAX_SETS:
        raise LimitExceededError(f"Emerson-Lei objective: {len(obj.sets)} distinct acceptance sets "
                                 f"after simplification (at most {MAX_SETS})")
    return obj


def emerson_lei_regions(arena: Arena, objective: EmersonLei) -> bytes:
    """Winner (0 or 1) per vertex of the zero-sum game of ``objective``.

    Parameters
    ----------
    arena : Arena
        Every vertex has a successor.
    objective : EmersonLei

    Returns
    -------
    bytes
        ``winner[v]`` is the player who wins from ``v``.
    """
    obj = _checked(arena, objective)
    cond = obj.condition if obj.player == 0 else negate(obj.condition)
    succ, pred = _lists(arena)
    w0, _ = _zielonka(succ, pred, arena.owner, obj.colours(arena.num_vertices), cond,
                      set(range(arena.num_vertices)))
    return bytes(0 if v in w0 else 1 for v in range(arena.num_vertices))


def cooperative_region(arena: Arena, objective: EmersonLei) -> bytes:
    """``1`` per vertex from which some play satisfies ``objective`` (both players help)."""
    one = arena.with_owner(bytes([objective.player]) * arena.num_vertices)
    win = emerson_lei_regions(one, objective)
    return bytes(1 if w == objective.player else 0 for w in win)


# --------------------------------------------------------------------------- strategies


@dataclass(frozen=True, slots=True)
class ELStrategy:
    """A finite-memory strategy: memory is a vertex of the memory product.

    Parameters
    ----------
    player : int
    base : array('i')
        Memory-product vertex -> arena vertex.
    entry : array('i')
        Arena vertex -> memory-product vertex of a play starting there.
    succ : list of dict
        ``succ[m][w]``: the memory after entering arena vertex ``w`` from memory ``m``.
    choice : array('i')
        ``choice[m]``: the arena vertex to enter from memory ``m`` (-1: none; only at the
        player's vertices of its winning region).
    """

    player: int
    base: array
    entry: array
    succ: list = field(repr=False)
    choice: array = field(repr=False)

    def __post_init__(self) -> None:
        if len(self.base) != len(self.succ) or len(self.base) != len(self.choice):
            raise GameError("EL strategy: base, succ and choice need one entry per memory state")

    def start(self, vertex: int) -> int:
        """The memory of a play that starts at ``vertex``."""
        return self.entry[vertex]

    def advance(self, memory: int, vertex: int) -> int:
        """The memory after the play enters ``vertex``."""
        return self.succ[memory][vertex]

    def choose(self, memory: int) -> int | None:
        """The arena vertex to move to, or None (not the player's winning vertex)."""
        c = self.choice[memory]
        return None if c < 0 else c


@dataclass(frozen=True, slots=True)
class ELSolution:
    """Winner per arena vertex and a winning strategy of each player.

    Parameters
    ----------
    winner : bytes
        Per arena vertex, the player who wins from there.
    strategies : tuple of ELStrategy
        ``strategies[p]`` wins for ``p`` from every vertex ``v`` with ``winner[v] == p``.
    stats : dict
        ``memory_vertices`` (size of the memory product), ``sets``.
    """

    winner: bytes
    strategies: tuple
    stats: dict = field(default_factory=dict)


class _AppearanceRecord:
    """Index appearance records: the indices in order of last visit (states are interned
    orders); the priority of a step is ``2 (h + 1)``, plus 1 when the condition fails on the
    first ``h + 1`` indices, ``h`` being the largest old position of an index just visited."""

    def __init__(self, cond: Condition, k: int) -> None:
        self.cond = cond
        self.orders: list[tuple[int, ...]] = [tuple(range(k))]
        self.ids = {self.orders[0]: 0}
        self.verdict: dict[frozenset[int], bool] = {}

    initial = 0

    def step(self, state: int, col: frozenset[int]) -> tuple[int, int]:
        perm = self.orders[state]
        if col:
            hit = max(i for i, j in enumerate(perm) if j in col)
            perm = tuple([j for j in perm if j in col] + [j for j in perm if j not in col])
        else:
            hit = -1
        top = frozenset(perm[:hit + 1])
        ok = self.verdict.get(top)
        if ok is None:
            ok = self.verdict[top] = holds(self.cond, top)
        nxt = self.ids.setdefault(perm, len(self.orders))
        if nxt == len(self.orders):
            self.orders.append(perm)
        return nxt, 2 * (hit + 1) + (0 if ok else 1)


class _ZielonkaTree:
    """The Zielonka tree of the condition over index sets; states are its leaves.

    A node is labelled by a set of indices; its children are the maximal subsets on which the
    condition flips.  Reading a colour ``c`` at leaf ``l``: ``m`` is the deepest node above
    ``l`` (or ``l``) whose label contains ``c``; the next state is ``l`` when ``m = l``, else
    the leftmost leaf below the next child of ``m`` after the one towards ``l`` (cyclically);
    the priority is ``2 (depth_max - depth(m))``, plus 1 when the condition fails on the
    label of ``m``.
    """

    def __init__(self, cond: Condition, k: int) -> None:
        self.label: list[frozenset[int]] = []
        self.parent: list[int] = []
        self.kids: list[list[int]] = []
        self.depth: list[int] = []
        self.win: list[bool] = []
        todo = [(frozenset(range(k)), -1)]
        while todo:
            lab, par = todo.pop(0)
            node = len(self.label)
            if node >= MAX_TREE_NODES:
                raise LimitExceededError(f"Emerson-Lei condition: its Zielonka tree has more than "
                                         f"{MAX_TREE_NODES} nodes (try memory='appearance-record')")
            self.label.append(lab)
            self.parent.append(par)
            self.kids.append([])
            self.depth.append(0 if par < 0 else self.depth[par] + 1)
            self.win.append(holds(cond, lab))
            if par >= 0:
                self.kids[par].append(node)
            todo.extend((d, node) for d in _children(cond, lab))
        self.top = max(self.depth)
        self.memo: dict[tuple[int, frozenset[int]], tuple[int, int]] = {}
        self.initial = self._leftmost(0)

    def _leftmost(self, node: int) -> int:
        while self.kids[node]:
            node = self.kids[node][0]
        return node

    def step(self, leaf: int, col: frozenset[int]) -> tuple[int, int]:
        hit = self.memo.get((leaf, col))
        if hit is not None:
            return hit
        below, m = -1, leaf
        while not col <= self.label[m]:
            below, m = m, self.parent[m]
        if below < 0:
            nxt = leaf
        else:
            sib = self.kids[m]
            nxt = self._leftmost(sib[(sib.index(below) + 1) % len(sib)])
        out = (nxt, 2 * (self.top - self.depth[m]) + (0 if self.win[m] else 1))
        self.memo[(leaf, col)] = out
        return out


MEMORIES = {"zielonka-tree": _ZielonkaTree, "appearance-record": _AppearanceRecord}


def solve_emerson_lei(arena: Arena, objective: EmersonLei, *, memory: str = "zielonka-tree",
                      max_vertices: int = 2_000_000, parity_algorithm: str = "zielonka"
                      ) -> ELSolution:
    """Solve the zero-sum game of ``objective``, with finite-memory strategies.

    Parameters
    ----------
    arena : Arena
        Every vertex has a successor.
    objective : EmersonLei
    memory : {"zielonka-tree", "appearance-record"}
        The memory structure: leaves of the condition's Zielonka tree (fewer states), or
        index appearance records.
    max_vertices : int
        Limit on the memory product (arena × memory states × step priorities).
    parity_algorithm : str
        See :func:`hrspec.solver.parity.solve_parity`.

    Returns
    -------
    ELSolution

    Notes
    -----
    The memory reads each vertex's set of indices and gives every step a priority such that
    the max-parity condition equals the objective; the parity game on the memory product is
    solved with positional strategies, i.e. finite-memory strategies on the arena.
    """
    obj = _checked(arena, objective)
    cond0 = obj.condition if obj.player == 0 else negate(obj.condition)
    n = arena.num_vertices
    k = len(obj.sets)
    try:
        mem = MEMORIES[memory](cond0, k)
    except KeyError:
        raise GameError(f"unknown Emerson-Lei memory {memory!r} (choose from {', '.join(MEMORIES)})") from None
    base, entry, msucc, prio = _memory_product(arena, obj.colours(n), mem, max_vertices)
    off, tgt = csr_from_lists([list(d.values()) for d in msucc])
    owner = bytes(arena.owner[v] for v in base)
    parena = Arena.trusted(owner, off, tgt, [f"{arena.names[v]}#{m}" for m, v in enumerate(base)],
                           [arena.labels[v] for v in base])
    sol = solve_parity(parena, prio, parity_algorithm)
    strategies = []
    for p in (0, 1):
        ch = array("i", (base[sol.choice[m]] if owner[m] == p and sol.winner[m] == p and sol.choice[m] >= 0
                         else -1 for m in range(len(base))))
        strategies.append(ELStrategy(p, base, entry, msucc, ch))
    winner = bytes(sol.winner[entry[v]] for v in range(n))
    return ELSolution(winner, tuple(strategies), {"memory_vertices": len(base), "sets": k})


def _memory_product(arena: Arena, col: list[frozenset[int]], mem, max_vertices: int
                    ) -> tuple[array, array, list[dict[int, int]], list[int]]:
    """``(base, entry, succ, priority)`` of the reachable arena × memory, from every vertex:
    vertex -> arena vertex, arena vertex -> its start vertex, successor maps (arena vertex
    entered -> vertex) and the priority of the step into each vertex."""
    n = arena.num_vertices
    succ, _ = _lists(arena)
    index: dict[tuple[int, int, int], int] = {}
    keys: list[tuple[int, int, int]] = []

    def add(v: int, state: int) -> int:
        key = (v, *mem.step(state, col[v]))
        m = index.get(key)
        if m is None:
            if len(keys) >= max_vertices:
                raise LimitExceededError(f"Emerson-Lei game: more than {max_vertices} memory-product vertices")
            m = index[key] = len(keys)
            keys.append(key)
        return m

    entry = array("i", (add(v, mem.initial) for v in range(n)))
    msucc: list[dict[int, int]] = []
    while len(msucc) < len(keys):
        _, state, _ = keys[len(msucc)]
        msucc.append({w: add(w, state) for w in succ[keys[len(msucc)][0]]})
    return array("i", (v for v, _, _ in keys)), entry, msucc, [p for _, _, p in keys]
