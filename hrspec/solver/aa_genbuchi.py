"""Assume-admissible synthesis under a generalised Büchi assumption on the arena's vertices.

The assumption is ``ζ = ∧_d G F S_d`` for sets ``S_d`` of arena vertices (``marks``), read
as an objective of the environment on the plays of the arena itself (no automaton; exits and
the vertices where the product stops count as in every set). It is prefix-independent, so
the environment's values are those of the arena's vertices, and the AA reduction of
:mod:`hrspec.solver.assume_admissible` applies with ``φ_2 = ∧_d Inf S_d``. In copy 0 the
system wins ``Inf B_1 ∨ (Inf M_1 ∧ Fin M_2 ∧ ¬φ_2)``, i.e.

    ``Inf B ∨ ∨_d (Inf M ∧ Fin T_d)``   with ``T_d = S_d ∪ M_2``,

and in copy 1 ``Inf (B_1 ∪ M_1)`` (docs/semantics.md, "Generalised Büchi assumptions on the
arena"). This Rabin condition is solved by Zielonka's recursion over its Zielonka tree (the
root's only child drops ``B``, its children drop one ``T_d`` each, their children drop ``M``),
which gives the system a positional strategy on product × copy bit: no counter over the
conjuncts is needed, where a deterministic Büchi automaton of ``ζ`` has ``k + 1`` states.
"""

from __future__ import annotations

import time
from array import array
from collections.abc import Iterable, Sequence

from hrspec.automata.dfa import DBA
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena
from hrspec.games.product import ProductGame, build_product_game
from hrspec.graphs import strongly_connected_components
from hrspec.solver.admissibility import Admissibility, dominated_edges, help_states
from hrspec.solver.attractor import reach_within
from hrspec.solver.assume_admissible import (AASolution, AAStrategy, Memory, aa_parity_game,
                                             system_admissibility)

__all__ = ["genbuchi_region", "genbuchi_values", "solve_aa_genbuchi"]


class _Graph:
    """Successor and predecessor lists and owners of an arena, with attractors inside a
    mask of live vertices (choices of the attracting player recorded in ``choice``)."""

    __slots__ = ("succ", "pred", "owner", "choice")

    def __init__(self, arena: Arena, sinks: bytes | None = None) -> None:
        off, tgt = arena.succ_offsets.tolist(), arena.succ_targets.tolist()
        n = arena.num_vertices
        self.succ = [[v] if sinks and sinks[v] else tgt[off[v]:off[v + 1]] for v in range(n)]
        self.pred: list[list[int]] = [[] for _ in range(n)]
        for v, out in enumerate(self.succ):
            for w in out:
                self.pred[w].append(v)
        self.owner = arena.owner
        self.choice = array("i", [-1]) * n

    def attract(self, player: int, seeds: Iterable[int], live: bytearray) -> list[int]:
        """``player``'s attractor to ``seeds`` inside ``live`` (a list, seeds first)."""
        succ, pred, owner, choice = self.succ, self.pred, self.owner, self.choice
        inside = bytearray(len(succ))
        out = []
        for v in seeds:
            if live[v] and not inside[v]:
                inside[v] = 1
                out.append(v)
        count: dict[int, int] = {}
        for v in out:
            for u in pred[v]:
                if not live[u] or inside[u]:
                    continue
                if owner[u] == player:
                    inside[u] = 1
                    choice[u] = v
                    out.append(u)
                else:
                    c = count.get(u)
                    if c is None:
                        c = sum(1 for w in succ[u] if live[w])
                    c -= 1
                    count[u] = c
                    if c == 0:
                        inside[u] = 1
                        out.append(u)
        return out

    def stay(self, vs: Iterable[int], player: int, live: bytearray) -> None:
        """Give ``player``'s vertices of ``vs`` a successor inside ``live``."""
        succ, owner, choice = self.succ, self.owner, self.choice
        for v in vs:
            if owner[v] == player:
                for w in succ[v]:
                    if live[w]:
                        choice[v] = w
                        break


def _minus(live: bytearray, vs: Iterable[int]) -> bytearray:
    out = bytearray(live)
    for v in vs:
        out[v] = 0
    return out


def _members(live: bytearray) -> list[int]:
    return [v for v, b in enumerate(live) if b]


def genbuchi_region(arena: Arena, sets: Sequence[bytes | bytearray], player: int,
                    won: bytes | None = None) -> bytearray:
    """The region where ``player`` wins ``∧_d G F sets[d]`` (masks), with the vertices of
    ``won`` absorbing and in every set: from the whole arena, a player keeps what it can
    attract to each set in turn, its opponent takes its attractor to the rest."""
    g = _Graph(arena, won)
    n = arena.num_vertices
    live = bytearray([1]) * n
    sets = [bytes(s) if won is None else bytes(a | b for a, b in zip(s, won)) for s in sets]
    changed = True
    while changed:
        changed = False
        for s in sets:
            seeds = [v for v in range(n) if s[v] and live[v]]
            inside = bytearray(n)
            for v in g.attract(player, seeds, live):
                inside[v] = 1
            rest = [v for v in range(n) if live[v] and not inside[v]]
            if rest:
                live = _minus(live, g.attract(1 - player, rest, live))
                changed = True
                break
    return live


def _cooperative(g: _Graph, sets: Sequence[bytes | bytearray], n: int) -> bytearray:
    """Vertices with a play through every set infinitely often (a reachable strongly
    connected set with an edge, meeting each set)."""
    live = bytearray([1]) * n
    while True:
        comps = strongly_connected_components(g.succ, live)
        good = [c for c in comps if _cyclic(g, c, live) and all(any(s[v] for v in c)
                                                                 for s in sets)]
        keep = bytearray(n)
        for c in good:
            for v in c:
                keep[v] = 1
        if keep == live or not good:
            break
        live = keep
    seen = bytearray(n)
    todo = _members(live) if good else []
    for v in todo:
        seen[v] = 1
    for v in todo:
        for u in g.pred[v]:
            if not seen[u]:
                seen[u] = 1
                todo.append(u)
    return seen


def _cyclic(g: _Graph, comp: list[int], live: bytearray) -> bool:
    if len(comp) > 1:
        return True
    v = comp[0]
    return v in g.succ[v]


def genbuchi_values(arena: Arena, sets: Sequence[bytes | bytearray], player: int) -> array:
    """``Val`` of ``player`` for ``∧_d G F sets[d]``: 1 (wins alone), 0 (some play
    satisfies it), -1."""
    n = arena.num_vertices
    alone = genbuchi_region(arena, sets, player)
    if all(alone):
        return array("b", [1]) * n
    helped = _cooperative(_Graph(arena), sets, n)
    return array("b", [1 if a else (0 if c else -1) for a, c in zip(alone, helped)])


def _aa_regions(g: _Graph, n: int, b: bytearray, m: bytearray, ts: list[bytearray]
                ) -> bytearray:
    """Where the system wins ``Inf b ∨ ∨_d (Inf m ∧ Fin ts[d])`` (masks over ``g``), its
    positional strategy left in ``g.choice``: the root of the condition's Zielonka tree."""
    live = bytearray([1]) * n
    while True:
        attr = g.attract(SYSTEM, (v for v in range(n) if b[v] and live[v]), live)
        g.stay((v for v in range(n) if b[v] and live[v]), SYSTEM, live)
        sub = _minus(live, attr)
        lost = _drop_one(g, n, sub, m, ts)
        if not lost:
            return live
        live = _minus(live, g.attract(ENVIRONMENT, lost, live))


def _drop_one(g: _Graph, n: int, live: bytearray, m: bytearray, ts: list[bytearray]
              ) -> list[int]:
    """The environment's region of ``Fin m ∨ ∧_d Inf ts[d]`` inside ``live`` (the system's
    regions it removes keep their strategies in ``g.choice``)."""
    while True:
        for t in ts:
            avoid = _minus(live, g.attract(ENVIRONMENT, (v for v in range(n)
                                                         if t[v] and live[v]), live))
            won = _buchi(g, n, avoid, m) if any(avoid) else []
            if won:
                live = _minus(live, g.attract(SYSTEM, won, live))
                break
        else:
            return _members(live)


def _buchi(g: _Graph, n: int, live: bytearray, m: bytearray) -> list[int]:
    """The system's Büchi region for ``m`` inside ``live``, with its strategy."""
    while True:
        seeds = [v for v in range(n) if m[v] and live[v]]
        attr = g.attract(SYSTEM, seeds, live)
        if len(attr) == sum(live):
            g.stay(seeds, SYSTEM, live)
            return attr
        inside = bytearray(n)
        for v in attr:
            inside[v] = 1
        rest = [v for v in range(n) if live[v] and not inside[v]]
        live = _minus(live, g.attract(ENVIRONMENT, rest, live))


def _lift(game: ProductGame, marks: Sequence[frozenset[int]], k: int) -> list[bytearray]:
    """The sets ``S_d`` on the product: product vertices whose arena vertex carries mark
    ``d``, tails and stopped vertices (the play has ended, or the task is done)."""
    n = game.num_vertices
    out = [bytearray(n) for _ in range(k)]
    tail, stopped, base = game.tail, game.stopped, game.base
    for p in range(n):
        if tail[p] or (stopped and stopped[p]):
            for s in out:
                s[p] = 1
        else:
            for d in marks[base[p]]:
                out[d][p] = 1
    return out


def _env_admissibility(game: ProductGame, sets: list[bytearray]) -> Admissibility:
    val = genbuchi_values(game.arena, sets, ENVIRONMENT)
    return Admissibility(ENVIRONMENT, val, dominated_edges(game.arena, val, ENVIRONMENT),
                         help_states(game.arena, val, ENVIRONMENT))


def _colours(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
             sets: list[bytearray], copies: int) -> tuple[bytearray, bytearray, list[bytearray]]:
    """``(B, M, [T_d])`` on product × copy (see the module docstring)."""
    n = game.num_vertices
    v1, v2 = sys_adm.value, env_adm.value
    h1, h2 = sys_adm.help, env_adm.help
    done = game.accept
    m1 = bytearray(1 if (v1[p] < 0 or p in h1) else 0 for p in range(n))
    m2 = bytearray(1 if (v2[p] < 0 or p in h2) else 0 for p in range(n))
    b = bytearray(done) + (bytearray(1 if (done[p] or m1[p]) else 0 for p in range(n))
                           if copies == 2 else bytearray())
    m = m1 + bytearray(n * (copies - 1))
    ts = [bytearray(a | c for a, c in zip(s, m2)) + bytearray(n * (copies - 1)) for s in sets]
    return b, m, ts


def solve_aa_genbuchi(arena: Arena, task, marks: Sequence[frozenset[int]], k: int, *,
                      initial=None, exits: Iterable[int] = (), read: str | Iterable[int] = "env",
                      prune_done: bool = False, max_vertices: int = 5_000_000,
                      alone: bool | None = None) -> AASolution:
    """``Sol(G, I, φ, ζ)`` for the concept ``aa`` with ``ζ = ∧_{d < k} G F S_d``,
    ``S_d = {v : d ∈ marks[v]}`` (arena vertices; exits count as in every set).

    The same parameters and result as
    :func:`hrspec.solver.assume_admissible.solve_assume_admissible` (``merge`` off: the sets
    are read on the product's arena vertices); ``prune_done`` stops the product where the
    task is done when the environment wins ``ζ`` from every vertex of the arena; ``alone``
    says whether it does, when known (:attr:`hrspec.world.arenas.MarkedVertices.alone`;
    None: computed). The ``reason`` of an unrealizable solution is short (no counter-play).
    """
    t0 = time.perf_counter()
    starts = sorted({0} if initial is None else {initial} if isinstance(initial, int)
                    else set(initial))
    exit_set = frozenset(exits)
    exit_ids = sorted(exit_set)
    n0 = arena.num_vertices
    if alone is None:
        arena_sets = [bytes(1 if d in marks[v] else 0 for v in range(n0)) for d in range(k)]
        alone = _alone(arena, arena_sets, starts, exit_set)
    alone = alone and prune_done
    stop = alone and not isinstance(task, DBA)
    game = build_product_game(arena, task, None, initial=starts, exits=exit_ids, read=read,
                              max_vertices=max_vertices, stop_when_done=stop)
    t1 = time.perf_counter()
    sys_adm = system_admissibility(game)
    sets = _lift(game, marks, k)
    env_adm = (Admissibility(ENVIRONMENT, array("b", [1]) * game.num_vertices, frozenset(),
                             frozenset()) if alone else _env_admissibility(game, sets))
    t2 = time.perf_counter()
    table, env_region = _solve(game, sys_adm, env_adm, sets)
    strategy = AAStrategy(game, table, frozenset(env_adm.dominated), sys_adm.value, True)
    inits = tuple(strategy.start((v,)) for v in starts)
    realizable = all(mem not in env_region for mem in inits)
    reason = "" if realizable else ("no assume-admissible strategy from every start "
                                    "(generalised Büchi assumption)")
    stats = {"product_vertices": game.num_vertices, "product_edges": game.arena.num_edges,
             "seconds_product": t1 - t0, "seconds_values": t2 - t1,
             "seconds": time.perf_counter() - t0}
    return AASolution("aa", realizable, reason, strategy, inits, frozenset(env_region), {},
                      game, sys_adm, env_adm, stats)


def _alone(arena: Arena, sets: list[bytes], starts: list[int], exits: frozenset[int]) -> bool:
    """Whether the environment wins the assumption from every vertex a play from ``starts``
    reaches before an exit (exits absorbing, in every set)."""
    won = bytes(1 if v in exits else 0 for v in range(arena.num_vertices))
    return reach_within(arena, genbuchi_region(arena, sets, ENVIRONMENT, won), starts, exits)


def _solve(game: ProductGame, sys_adm: Admissibility, env_adm: Admissibility,
           sets: list[bytearray]) -> tuple[dict[tuple[int, int], int], set[Memory]]:
    """The AA game on product × copy bit, solved for the condition of the module docstring:
    the system's moves ``{(product vertex, copy): arena vertex entered}`` and the
    environment's region."""
    n = game.num_vertices
    parena, _ = aa_parity_game(game, sys_adm, env_adm, full=False)
    copies = parena.num_vertices // n
    b, m, ts = _colours(game, sys_adm, env_adm, sets, copies)
    g = _Graph(parena)
    won = _aa_regions(g, parena.num_vertices, b, m, ts)
    table: dict[tuple[int, int], int] = {}
    region: set[Memory] = set()
    owner = game.arena.owner
    for k in range(parena.num_vertices):
        p, c = k % n, k // n
        if not won[k]:
            region.add(Memory(p, c))
        elif owner[p] == SYSTEM and g.choice[k] >= 0:
            table[(p, c)] = game.entered(p, g.choice[k] % n)
    return table, region
