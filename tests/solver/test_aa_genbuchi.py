"""AA synthesis under a generalised Büchi assumption on the arena's vertices
(:mod:`hrspec.solver.aa_genbuchi`) against the degeneralised Büchi reduction of
:mod:`hrspec.solver.assume_admissible` (``G F`` DBAs reading every vertex) and the independent
synthesis checker of ``tests/solver/checker.py``."""

from __future__ import annotations

import random

from hrspec.solver.aa_genbuchi import genbuchi_values, solve_aa_genbuchi
from hrspec.solver.assume_admissible import solve_assume_admissible
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import random_labelled_arena

MARKS = ("e", "f", "a")


def _marks(arena, k):
    return tuple(frozenset(i for i, a in enumerate(MARKS[:k]) if a in arena.labels[v])
                 for v in range(arena.num_vertices))


def _case(rng):
    arena = random_labelled_arena(rng, 7)
    task = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")])
    k = rng.randint(1, 3)
    exits = [v for v in range(1, arena.num_vertices) if rng.random() < 0.15]
    return arena, task, k, exits


def test_realizability_is_that_of_the_buchi_reduction_from_every_vertex():
    rng = random.Random(5)
    compared = wins = 0
    for _ in range(90):
        arena, task, k, exits = _case(rng)
        dbas = [AU.dba_gf(a) for a in MARKS[:k]]
        for v in range(arena.num_vertices):
            if v in exits:
                continue
            for prune in (False, True):
                old = solve_assume_admissible(arena, task, dbas, concept="aa", initial=v,
                                              read="all", exits=exits, prune_done=prune)
                new = solve_aa_genbuchi(arena, task, _marks(arena, k), k, initial=v,
                                        read="all", exits=exits, prune_done=prune)
                assert old.realizable == new.realizable, (v, exits, k, prune)
                compared += 1
                wins += new.realizable
    assert compared > 400 and 0 < wins < compared


def test_the_strategies_pass_the_independent_checker():
    rng = random.Random(11)
    checked = 0
    for _ in range(200):
        arena, task, k, exits = _case(rng)
        dbas = [AU.dba_gf(a) for a in MARKS[:k]]
        sol = solve_aa_genbuchi(arena, task, _marks(arena, k), k, initial=0, read="all",
                                exits=exits)
        if sol.realizable:
            rep = CK.check_aa(arena, task, dbas, sol.strategy, [0], frozenset(exits))
            assert rep.ok, rep.reason
            checked += 1
    assert checked >= 20


def test_environment_values_are_those_of_the_buchi_reduction():
    rng = random.Random(2)
    seen = set()
    for _ in range(150):
        arena, task, k, exits = _case(rng)
        dbas = [AU.dba_gf(a) for a in MARKS[:k]]
        old = solve_assume_admissible(arena, task, dbas, concept="aa", initial=0, read="all")
        new = solve_aa_genbuchi(arena, task, _marks(arena, k), k, initial=0, read="all")
        # product vertices of both are (arena vertex, task state) up to the counter copies
        want: dict = {}
        g = old.game
        for p in range(g.num_vertices):
            want.setdefault((g.base[p], g.task_state[p], bool(g.tail[p])), set()).add(
                old.env_adm.value[p])
        h = new.game
        for p in range(h.num_vertices):
            key = (h.base[p], h.task_state[p], bool(h.tail[p]))
            assert want[key] == {new.env_adm.value[p]}, key
            seen.add(new.env_adm.value[p])
    assert seen == {-1, 0, 1}


def test_values_of_an_arena_without_marks_are_losing_where_no_play_ends():
    arena = random_labelled_arena(random.Random(1), 4)
    assert list(genbuchi_values(arena, [bytes(arena.num_vertices)], 1)) == \
        [-1] * arena.num_vertices
