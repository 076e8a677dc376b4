"""Emerson–Lei AA reduction against the 4-priority Büchi reduction, CPU time, interleaved.

On random games (every vertex read, task ``F g``), the assumption ``G F e & G F f`` solved by
``solve_assume_admissible`` (degeneralised, 4 priorities) and by ``solve_aa_general``
(Emerson–Lei); and ``G F e & F G !f``, which only the general reduction takes.  Each row is
the mean of ``REPS`` interleaved runs; ``ratio`` is general / Büchi.

    python benchmarks/aa_general/bench_aa_general.py
"""

from __future__ import annotations

import random
import time

from hrspec.automata.bdd import letter_to_guard, manager
from hrspec.automata.dfa import DBA, DFA
from hrspec.games.arena import Arena
from hrspec.solver.aa_general import Assumption, solve_aa_general
from hrspec.solver.assume_admissible import solve_assume_admissible
from hrspec.solver.emerson_lei import And, Fin, Inf

REPS = 3
SIZES = (200, 1000, 4000)


def _automaton(cls, atom: str):
    """State 1 (accepting) after a letter with ``atom``; a DFA stays there (``F atom``), a
    DBA leaves on the next letter without it (``G F atom``)."""
    yes, no = letter_to_guard([atom], (atom,)), letter_to_guard([], (atom,))
    edges = ((0, no), (1, yes))
    second = ((1, manager().true),) if cls is DFA else edges
    return cls((atom,), 0, frozenset({1}), (edges, second), label=atom)


def _arena(rng: random.Random, n: int) -> Arena:
    owner = [rng.randint(0, 1) for _ in range(n)]
    succ = [sorted({rng.randrange(n) for _ in range(rng.randint(1, 3))}) for _ in range(n)]
    labels = [frozenset(a for a in ("g", "e", "f") if rng.random() < 0.2) for _ in range(n)]
    off, tgt = [0], []
    for s in succ:
        tgt.extend(s)
        off.append(len(tgt))
    return Arena.from_csr(owner, off, tgt, [f"v{i}" for i in range(n)], labels)


def main() -> None:
    task = _automaton(DFA, "g")
    dbas = [_automaton(DBA, "e"), _automaton(DBA, "f")]
    gf2 = Assumption(tuple(dbas), And((Inf(0), Inf(1))))
    mixed = Assumption(tuple(dbas), And((Inf(0), Fin(1))))
    print(f"{'vertices':>8} {'buchi s':>8} {'general s':>9} {'ratio':>6} {'GFe&FG!f s':>10} "
          f"{'memory vertices':>15} {'sets':>4}")
    for n in SIZES:
        arena = _arena(random.Random(n), n)
        t = [0.0, 0.0, 0.0]
        for _ in range(REPS):
            runs = (lambda: solve_assume_admissible(arena, task, dbas, concept="aa", initial=0, read="all"),
                    lambda: solve_aa_general(arena, task, gf2, initial=[0], read="all"),
                    lambda: solve_aa_general(arena, task, mixed, initial=[0], read="all"))
            out = []
            for i, run in enumerate(runs):
                t0 = time.process_time()
                out.append(run())
                t[i] += time.process_time() - t0
            if out[0].realizable != out[1].realizable:
                raise SystemExit(f"disagreement on {n} vertices")
        st = out[1].result.stats
        print(f"{n:>8} {t[0] / REPS:>8.3f} {t[1] / REPS:>9.3f} {t[1] / t[0]:>6.1f} "
              f"{t[2] / REPS:>10.3f} {st['memory_vertices']:>15} {st['sets']:>4}")


if __name__ == "__main__":
    main()
