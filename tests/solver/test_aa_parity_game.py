"""``aa_parity_game(..., full=False)``: copy 1 is left out exactly when the environment has no
dominated move, and then the pruned game is the copy-0 part of the full game, with the same
winners there; ``solve_assume_admissible(..., concept="aa")`` (which prunes) agrees with the full reduction.

The dominated moves are recomputed here from the environment's values (not read from
``Admissibility.dominated``) and the copy-0 part is cut out of the full game by hand.
"""

from __future__ import annotations

import pytest
import random
from unittest import mock

from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st

from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena
from hrspec.games.product import ProductGame, build_product_game
from hrspec.solver.admissibility import Admissibility
from hrspec.solver import assume_admissible as aa
from hrspec.solver.parity import solve_parity
from hrspec.solver.assume_admissible import Memory, solve_assume_admissible
from tests.solver import automata as AU
from tests.solver.strategies import arenas, assumptions, buchi_tasks, door_rings, random_arena, tasks

SETTINGS = settings(max_examples=200, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
LABELS = ("e", "e1", "e2", "g", "a", "b")


def _trap_arena(owners, succs, labels, d, d_succ):
    """An arena whose last vertex is an unlabelled sink (a trap for the assumption) and whose
    vertex ``d`` is an environment vertex that may enter the trap or go to ``d_succ``:
    random games where the environment has dominated moves far more often."""
    n = len(owners) + 1
    owners = list(owners) + [SYSTEM]
    owners[d] = ENVIRONMENT
    succs = [set(s) for s in succs] + [{n - 1}]
    succs[d] |= {n - 1, d_succ}
    labels = list(labels) + [frozenset()]
    off, tgt = [0], []
    for s in succs:
        tgt.extend(sorted(s))
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)


@st.composite
def trap_arenas(draw, max_vertices=7):
    m = draw(st.integers(2, max_vertices - 1))  # vertices besides the trap
    owners = draw(st.lists(st.integers(0, 1), min_size=m, max_size=m))
    succs = [draw(st.lists(st.integers(0, m), min_size=1, max_size=3)) for _ in range(m)]
    labels = [draw(st.frozensets(st.sampled_from(LABELS), max_size=3)) for _ in range(m)]
    arena = _trap_arena(owners, succs, labels, draw(st.integers(0, m - 1)), draw(st.integers(0, m - 1)))
    ex = frozenset(draw(st.sets(st.integers(1, m - 1), max_size=1)))
    return arena, ex


def _seeded_trap_arena(rng, max_vertices=7):
    m = rng.randint(2, max_vertices - 1)
    return _trap_arena([rng.randint(0, 1) for _ in range(m)],
                       [[rng.randrange(m + 1) for _ in range(rng.randint(1, 3))] for _ in range(m)],
                       [frozenset(rng.sample(LABELS, rng.randint(0, 3))) for _ in range(m)],
                       rng.randrange(m), rng.randrange(m))


def _env_dominated(game: ProductGame, env_adm: Admissibility) -> set[tuple[int, int]]:
    """The environment's dominated moves, from its values: ``s -> t`` with Val_2(t) < Val_2(s)."""
    pa, val = game.arena, env_adm.value
    return {(s, t) for s in range(pa.num_vertices) if pa.owner[s] == ENVIRONMENT
            for t in pa.successors(s) if val[t] < val[s]}


def _check_pruned(game: ProductGame) -> bool:
    """All the checks of one product game; returns whether the environment has a dominated
    move (so that callers can count both cases)."""
    s1, s2 = aa.system_admissibility(game), aa.environment_admissibility(game)
    n = game.num_vertices
    dominated = _env_dominated(game, s2)
    assert set(s2.dominated) == dominated
    full_arena, full_prio = aa.aa_parity_game(game, s1, s2, full=True)
    got_arena, got_prio = aa.aa_parity_game(game, s1, s2, full=False)
    assert full_arena.num_vertices == 2 * n and len(full_prio) == 2 * n
    if dominated:
        # (a) copy 1 is reachable: the pruned game is the full one, unchanged.
        assert got_arena == full_arena
        assert got_prio == full_prio
        assert got_arena.names == full_arena.names and got_arena.labels == full_arena.labels
        # ... and some copy-0 edge does lead into copy 1 (the reason it is kept).
        assert any(t >= n for v in range(n) for t in full_arena.successors(v))
        return True
    # (b) no dominated move: copy 0 of the full game never leads into copy 1 ...
    assert all(t < n for v in range(n) for t in full_arena.successors(v))
    # ... and the pruned game is exactly that copy-0 part.
    assert got_arena.num_vertices == n and len(got_prio) == n
    assert got_prio == full_prio[:n]
    for v in range(n):
        assert got_arena.owner[v] == full_arena.owner[v]
        assert list(got_arena.successors(v)) == list(full_arena.successors(v)), v
        assert got_arena.names[v] == full_arena.names[v]
        assert got_arena.labels[v] == full_arena.labels[v]
    assert got_arena.num_edges == sum(len(full_arena.successors(v)) for v in range(n))
    assert all(name.endswith("/0") for name in got_arena.names)
    # Same winners on every copy-0 vertex; the pruned game's strategies win in the full game.
    full_sol = solve_parity(full_arena, full_prio, "zielonka")
    got_sol = solve_parity(got_arena, got_prio, "zielonka")
    for v in range(n):
        assert got_sol.winner[v] == full_sol.winner[v], v
        c = got_sol.choice[v]
        if c >= 0:
            assert got_arena.owner[v] == got_sol.winner[v]
            assert c in full_arena.successors(v)
            assert full_sol.winner[c] == got_sol.winner[v]
    return False


def _solve_both(arena, task, dbas, exits, read="all"):
    """``solve_assume_admissible(..., concept="aa")`` as shipped (pruned) and with the full reduction."""
    kw = {"concept": "aa", "initial": 0, "exits": exits, "read": read}
    pruned = solve_assume_admissible(arena, task, dbas, **kw)
    real = aa.aa_parity_game

    def full(game, s1, s2, *, full=True):
        return real(game, s1, s2, full=True)

    with mock.patch.object(aa, "aa_parity_game", full):
        reference = solve_assume_admissible(arena, task, dbas, **kw)
    return pruned, reference


def _check_solve(arena, task, dbas, exits, read="all"):
    pruned, reference = _solve_both(arena, task, dbas, exits, read)
    game = pruned.game
    n = game.num_vertices
    dominated = _env_dominated(game, pruned.env_adm)
    assert pruned.stats["parity_vertices"] == (2 * n if dominated else n)
    assert reference.stats["parity_vertices"] == 2 * n
    assert pruned.realizable == reference.realizable
    assert pruned.reason == reference.reason
    assert pruned.initial == reference.initial
    if dominated:
        assert pruned.env_region == reference.env_region
    else:
        # Copy 1 is never entered: only copy-0 memories matter, and they agree.
        assert all(m.copy == 0 for m in pruned.env_region)
        assert pruned.env_region == {m for m in reference.env_region if m.copy == 0}
    return bool(dominated)


@pytest.mark.slow
@SETTINGS
@given(st.one_of(arenas(), trap_arenas(), trap_arenas()), st.one_of(tasks(), buchi_tasks()), assumptions(),
       st.sampled_from(["all", "env"]), st.booleans())
def test_pruned_parity_game_equals_the_full_game_or_its_copy_0(game, task, dbas, read, two_inits):
    arena, exits = game
    inits = [0, arena.num_vertices - 1] if two_inits else [0]
    g = build_product_game(arena, task, dbas, initial=inits, exits=exits, read=read)
    event("env has a dominated move" if _check_pruned(g) else "no dominated env move")


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(door_rings(), st.sampled_from([AU.dba_gf2("a", "b"), AU.dba_response("a", "b"),
                                      AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")]),
       st.sampled_from([None, [AU.dba_gf("e")], [AU.dba_gf2()], [AU.dba_gf("e1"), AU.dba_gf("e2")]]))
def test_pruned_parity_game_on_door_rings(game, task, dbas):
    arena, exits = game
    g = build_product_game(arena, task, dbas, initial=[0], exits=exits, read="all")
    event("env has a dominated move" if _check_pruned(g) else "no dominated env move")


@pytest.mark.slow
@SETTINGS
@given(st.one_of(arenas(), trap_arenas(), trap_arenas()), st.one_of(tasks(), buchi_tasks()), assumptions())
def test_solve_aa_with_the_pruned_game_agrees_with_the_full_reduction(game, task, dbas):
    arena, exits = game
    event("env has a dominated move" if _check_solve(arena, task, dbas, exits) else "no dominated env move")


def test_both_cases_occur_often_on_seeded_random_games():
    """The property tests above need both branches: count them on seeded random games."""
    rng = random.Random(20261214)
    counts = {True: 0, False: 0}
    solve_counts = {True: 0, False: 0}
    task_pool = [AU.dfa_eventually("g"), AU.dfa_sequence("a", "b"), AU.dba_gf2("a", "b"),
                 AU.dba_gf("g")]
    dbas_pool = [None, [AU.dba_gf("e")], [AU.dba_gf2()], [AU.dba_gf("e1"), AU.dba_gf("e2")]]
    for i in range(300):
        arena = random_arena(rng) if i % 3 == 0 else _seeded_trap_arena(rng)
        task, dbas = rng.choice(task_pool), rng.choice(dbas_pool)
        g = build_product_game(arena, task, dbas, initial=[0], read="all")
        counts[_check_pruned(g)] += 1
        solve_counts[_check_solve(arena, task, dbas, frozenset())] += 1
    assert counts[True] >= 30 and counts[False] >= 30, counts
    assert solve_counts == counts


# --------------------------------------------------------------------------- hand-built


def door_game(bad_branch: bool) -> Arena:
    """``s`` (system) -> door ``d`` (environment) -> ``good`` (labelled ``e`` and ``g``,
    looping) or, with ``bad_branch``, -> ``bad`` (no label, looping).  Under ``G F e`` the
    environment wins alone from ``d`` by going to ``good``; going to ``bad`` loses its
    assumption for good: that move is dominated."""
    vertices = [("s", SYSTEM), ("d", ENVIRONMENT), ("good", SYSTEM, {"e", "g"})]
    edges = [("s", "d"), ("d", "good"), ("good", "good")]
    if bad_branch:
        vertices.append(("bad", SYSTEM))
        edges += [("d", "bad"), ("bad", "bad")]
    else:
        vertices.append(("good2", SYSTEM, {"e"}))
        edges += [("d", "good2"), ("good2", "good")]
    return Arena.from_edges(vertices, edges)


def _product_vertex(game: ProductGame, name: str) -> list[int]:
    src = game.source.index(name)
    return [p for p in range(game.num_vertices) if game.base[p] == src and not game.tail[p]]


def test_a_dominated_environment_move_keeps_copy_1():
    arena = door_game(bad_branch=True)
    task, dbas = AU.dfa_eventually("g"), [AU.dba_gf("e")]
    game = build_product_game(arena, task, dbas, initial=[0], read="all")
    n = game.num_vertices
    s1, s2 = aa.system_admissibility(game), aa.environment_admissibility(game)
    [d], [bad], [good] = (_product_vertex(game, x) for x in ("d", "bad", "good"))
    assert (s2.value[d], s2.value[good], s2.value[bad]) == (1, 1, -1)
    assert s2.dominated == {(d, bad)}
    pruned, prio = aa.aa_parity_game(game, s1, s2, full=False)
    full, full_prio = aa.aa_parity_game(game, s1, s2, full=True)
    assert pruned.num_vertices == 2 * n
    assert pruned == full and prio == full_prio
    # The dominated move leads into copy 1, the other one stays in copy 0.
    assert sorted(pruned.successors(d)) == sorted([good, n + bad])
    assert pruned.names[n + bad] == f"{game.arena.names[bad]}/1"
    # Copy 1 has 'Φ_1^adm' priorities only (2 on B1 ∪ M, 1 elsewhere): bad is losing for
    # the system (M), so 2; copy 0 gives it 3 (the environment's losing region L_2 ⊆ A).
    assert prio[n + bad] == 2 and prio[bad] == 3
    # solve_assume_admissible() keeps copy 1 here, and the AA strategy wins where plain winning does not.
    sol = solve_assume_admissible(arena, task, dbas, concept="aa", initial="s", read="all")
    assert sol.stats["parity_vertices"] == 2 * n
    assert sol.realizable
    assert not solve_assume_admissible(arena, task, dbas, concept="winning", initial="s", read="all").realizable
    # After the dominated move the strategy's memory is in copy 1.
    mem = sol.strategy.start([0])
    mem = sol.strategy.advance(sol.strategy.advance(mem, arena.index("d")), arena.index("bad"))
    assert mem == Memory(bad, 1)


def test_no_dominated_environment_move_drops_copy_1():
    arena = door_game(bad_branch=False)
    task, dbas = AU.dfa_eventually("g"), [AU.dba_gf("e")]
    game = build_product_game(arena, task, dbas, initial=[0], read="all")
    n = game.num_vertices
    s1, s2 = aa.system_admissibility(game), aa.environment_admissibility(game)
    assert all(x == 1 for x in s2.value) and not s2.dominated
    pruned, prio = aa.aa_parity_game(game, s1, s2, full=False)
    full, full_prio = aa.aa_parity_game(game, s1, s2)
    assert pruned.num_vertices == n and len(prio) == n and full.num_vertices == 2 * n
    assert prio == full_prio[:n]
    sol = solve_assume_admissible(arena, task, dbas, concept="aa", initial="s", read="all")
    assert sol.stats["parity_vertices"] == n
    assert sol.realizable


def test_without_assumption_copy_1_is_dropped():
    """No assumption: ``goal`` is every vertex, the environment wins it alone everywhere
    (every vertex has a successor), so it has no dominated move."""
    arena = door_game(bad_branch=True)
    sol = solve_assume_admissible(arena, AU.dfa_eventually("g"), None, concept="aa", initial="s", read="all")
    assert sol.stats["parity_vertices"] == sol.game.num_vertices
    assert not sol.realizable  # the environment may go to 'bad'
