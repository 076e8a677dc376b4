"""Completeness of the AA reduction: where some strategy is AA-winning, ``solve`` finds one.

Brute force over every strategy that is positional on the checker's product × copy bit
(the memory the theory says suffices for one Büchi assumption), each judged by the
independent checker, on small random games.
"""

from __future__ import annotations

import itertools
import random

from hrspec.games.arena import Arena
from hrspec.solver.assume_admissible import solve_assume_admissible
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import Table

ATOMS = ("g", "a", "b", "e")




def _random_game(rng):
    n = rng.randint(2, 6)
    owners = [rng.randint(0, 1) for _ in range(n)]
    succs = [sorted(set(rng.randrange(n) for _ in range(rng.randint(1, 3)))) for _ in range(n)]
    labels = [frozenset(rng.sample(ATOMS, rng.randint(0, 2))) for _ in range(n)]
    off, tgt = [0], []
    for s in succs:
        tgt.extend(s)
        off.append(len(tgt))
    return Arena.from_csr(owners, off, tgt, [f"v{i}" for i in range(n)], labels)


def test_brute_force_finds_nothing_the_solver_misses():
    rng = random.Random(7)
    checked = found = 0
    for _ in range(400):
        arena = _random_game(rng)
        dfa = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")])
        dbas = [AU.dba_gf("e")]
        cp = CK.build(arena, dfa, dbas, [CK.start_node(arena, dfa, dbas, 0)], frozenset())
        val = CK.compute_values(cp, True)
        keys, options = [], []
        for node in cp.nodes:
            if cp.owner[node] != CK.SYS or node in cp.done:
                continue
            opts = [w for w in arena.successors(node[0])
                    if val.v1[CK.next_node(arena, dfa, dbas, node, w)] >= val.v1[node]]
            for c in (0, 1):
                keys.append((node, c))
                options.append(opts)
        total = 1
        for o in options:
            total *= len(o)
        if total > 64:
            continue
        checked += 1
        sol = solve_assume_admissible(arena, dfa, dbas, concept="aa", initial=0, read="all")
        exists = False
        for combo in itertools.product(*options):
            strat = Table(arena, dfa, dbas, val, dict(zip(keys, combo)))
            if CK.check_aa(arena, dfa, dbas, strat, [0]).ok:
                exists = True
                break
        found += exists
        assert sol.realizable == exists, (arena.owner, [list(arena.successors(v)) for v in range(arena.num_vertices)],
                                          arena.labels, dfa.label)
    assert checked >= 100 and found >= 10, (checked, found)


def test_the_environment_does_not_shoot_itself_in_the_foot():
    """Only a dominated environment move (into a trap where ``G F e`` fails) stops the
    task: AA is realizable, plain winning is not."""
    arena = Arena.from_edges([("x", 1), ("bad", 0), ("win", 0, {"g", "e"})],
                             [("x", "bad"), ("x", "win"), ("bad", "bad"), ("win", "win")])
    dfa, dbas = AU.dfa_eventually("g"), [AU.dba_gf("e")]
    assert solve_assume_admissible(arena, dfa, dbas, concept="aa", initial="x", read="all").realizable
    assert not solve_assume_admissible(arena, dfa, dbas, concept="winning", initial="x", read="all").realizable
