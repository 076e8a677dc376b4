"""``hrspec equiv --ltl``: what the search for a *shortest* lasso costs over the first lasso
found along a cycle of the product, on random pairs of recurrence-class formulas.

For each pair (seeded), the two DBAs are built once; then, interleaved in one run, the
cycle-only witness (``_Product`` + ``_cycle_witness``, then ``_tidy``) and the full
``omega_equivalent`` are timed in CPU time (``time.process_time``), ``--repeat`` times each.
Prints a table: pairs, differing pairs, pairs whose shortest lasso is shorter than the
cycle witness, total CPU of each, the ratio and the slowest pair.

    python benchmarks/equiv/bench_equiv.py --pairs 300 --seed 1
"""

from __future__ import annotations

import argparse
import random
import time

from hrspec.automata import ops
from hrspec.errors import HrspecError
from hrspec.logic import ast as A
from hrspec.translators.ltl2dba import ltl_to_dba

ATOMS = ("a", "b", "c")


def literal(rng: random.Random) -> A.Formula:
    x = A.atom(rng.choice(ATOMS))
    return A.not_(x) if rng.random() < 0.3 else x


def grow(rng: random.Random, depth: int, unary, binary) -> A.Formula:
    if depth == 0 or rng.random() < 0.25:
        return literal(rng)
    if rng.random() < 0.4:
        return rng.choice(unary)(grow(rng, depth - 1, unary, binary))
    op = rng.choice(binary)
    return op(grow(rng, depth - 1, unary, binary), grow(rng, depth - 1, unary, binary))


def recurrence(rng: random.Random, depth: int = 3) -> A.Formula:
    """A formula of the syntactic recurrence class: G/X/&/| over co-safety and safety parts."""
    if depth == 0 or rng.random() < 0.3:
        if rng.random() < 0.5:
            return grow(rng, 2, (A.next_, A.eventually), (A.and_, A.or_, A.until))
        return grow(rng, 2, (A.next_, A.always), (A.and_, A.or_, A.release, A.wuntil))
    k = rng.random()
    if k < 0.4:
        return A.always(recurrence(rng, depth - 1))
    if k < 0.55:
        return A.next_(recurrence(rng, depth - 1))
    op = A.and_ if k < 0.8 else A.or_
    return op(recurrence(rng, depth - 1), recurrence(rng, depth - 1))


def cycle_only(a, b):
    prod = ops._Product(a, b, 10 ** 5)
    found = [ops._cycle_witness(prod, lambda j: prod.pairs[j][0] in a.accepting,
                                lambda j: prod.pairs[j][1] not in b.accepting),
             ops._cycle_witness(prod, lambda j: prod.pairs[j][1] in b.accepting,
                                lambda j: prod.pairs[j][0] not in a.accepting)]
    found = [w for w in found if w is not None]
    return None if not found else ops._tidy(min(found, key=lambda w: w[0])[1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=300)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    pairs = []
    while len(pairs) < args.pairs:
        try:
            pairs.append((ltl_to_dba(recurrence(rng)), ltl_to_dba(recurrence(rng))))
        except HrspecError:
            continue
    cpu = {"cycle": 0.0, "shortest": 0.0}
    differ = shorter = 0
    worst = 0.0
    for a, b in pairs:
        for _ in range(args.repeat):
            t = time.process_time()
            w1 = cycle_only(a, b)
            cpu["cycle"] += time.process_time() - t
            t = time.process_time()
            same, w2 = ops.omega_equivalent(a, b)
            spent = time.process_time() - t
            cpu["shortest"] += spent
            worst = max(worst, spent)
        if not same:
            differ += 1
            shorter += sum(map(len, w2)) < sum(map(len, w1))
    print("| pairs | differ | shorter than the cycle witness | cycle only (CPU s) | "
          "shortest (CPU s) | ratio | slowest pair, shortest (CPU ms) |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    print(f"| {len(pairs)} | {differ} | {shorter} | {cpu['cycle']:.3f} | "
          f"{cpu['shortest']:.3f} | {cpu['shortest'] / max(cpu['cycle'], 1e-9):.2f} | "
          f"{worst * 1000:.1f} |")


if __name__ == "__main__":
    main()
