"""Formula families generated for the LTLf → DFA comparison (LTLf2DFA syntax: bare ``X`` is
strong next), besides the files of ``families/``.

* ``counter(n)``: an n-bit counter with carries, incremented by ``inc``; if ``inc`` never
  stays off twice in a row, the counter eventually reads 0 (after the Syft/Lisa counter
  benchmarks);
* ``counters(n)``: an environment and a system counter; if the environment never
  increments twice in a row, the two eventually agree;
* ``pick_deliver(n)``: pick object 1, deliver it, pick object 2, ..., deliver object n, in
  this order (2n + 2 states);
* ``pathological()``: a random formula (seven atoms) whose minimal DFA has 3 states;
* ``random_formula(rng)``: a random formula over 1–7 atoms of depth 3–6 with every operator
  (hrspec syntax), for the search for slow formulas with small minimal DFAs.
"""

from __future__ import annotations

import random

__all__ = ["counter", "counters", "pick_deliver", "pathological", "random_formula",
           "GENERATED"]


def counter(n: int) -> str:
    parts = [f"(counter{i} <-> initcounter{i})" for i in range(n)]
    parts.append("G(carry0 <-> inc)")
    parts += [f"G(carry{i} <-> (counter{i - 1} & carry{i - 1}))" for i in range(1, n)]
    parts += [f"G((X(counter{i}) -> !(counter{i} <-> carry{i})) & "
              f"(X(!counter{i}) -> (counter{i} <-> carry{i})))" for i in range(n)]
    parts.append("(G(!inc -> X(inc)) -> F(" + " & ".join(f"!counter{i}" for i in range(n)) + "))")
    return " & ".join(parts)


def counters(n: int) -> str:
    parts = [f"(counterenv{i} <-> initcounter{i})" for i in range(n)]
    parts += [f"!countersys{i}" for i in range(n)]
    parts += ["G(carryenv0 <-> incenv)", "G(carrysys0 <-> incsys)"]
    for w in ("env", "sys"):
        parts += [f"G(carry{w}{i} <-> (counter{w}{i - 1} & carry{w}{i - 1}))" for i in range(1, n)]
    for i in range(n):
        for w in ("env", "sys"):
            parts.append(f"G((X(counter{w}{i}) -> !(counter{w}{i} <-> carry{w}{i})) & "
                         f"(X(!counter{w}{i}) -> (counter{w}{i} <-> carry{w}{i})))")
    parts.append("(G(incenv -> !X(incenv)) -> F("
                 + " & ".join(f"(counterenv{i} <-> countersys{i})" for i in range(n)) + "))")
    return " & ".join(parts)


def pick_deliver(n: int) -> str:
    parts = [f"F(deliver{n})"]
    parts += [f"(!deliver{i} U pick{i})" for i in range(1, n + 1)]
    parts += [f"(!pick{i + 1} U deliver{i})" for i in range(1, n)]
    return " & ".join(parts)


def pathological() -> str:
    # hrspec syntax (W, M, WX, N); LTLf2DFA reads only its rewritten form (bench_compare.py)
    return ("((((((p5) U (p3)) -> (WX(p3))) W (((false) <-> (p3)) W (!(p1)))) -> ((p3) <-> "
            "(G(p4)))) U ((F(((p2) -> (p1)) <-> (G(p0)))) & (p3))) W ((((((p0) M (false)) <-> "
            "(WX(p5))) M ((p2) W (N(last)))) M (p4)) W (!(F(((p5) -> (p1)) W (p5)))))")


_UNARY = ("!", "X[!]", "WX", "F", "G")
_BINARY = ("&", "|", "->", "<->", "U", "R", "W", "M")


def random_formula(rng: random.Random) -> str:
    """A random formula in hrspec syntax over ``p0 … p(k-1)`` (``k`` in 1–7) of depth 3–6:
    leaves are atoms (sometimes ``true``, ``false``, ``last``), inner nodes any operator."""
    atoms = [f"p{i}" for i in range(rng.randint(1, 7))]

    def build(depth: int) -> str:
        r = rng.random()
        if depth == 0 or r < 0.15:
            if rng.random() < 0.9:
                return rng.choice(atoms)
            return rng.choice(("true", "false", "last"))
        if r < 0.45:
            return f"{rng.choice(_UNARY)}({build(depth - 1)})"
        return f"({build(depth - 1)}) {rng.choice(_BINARY)} ({build(depth - 1)})"

    return build(rng.randint(3, 6))


# family name -> (generator, sizes)
GENERATED = {
    "counter": (counter, range(1, 11)),
    "counters": (counters, range(1, 6)),
    "pick_deliver": (pick_deliver, range(1, 21)),
}
