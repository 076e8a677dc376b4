"""Formula families generated for the LTLf → DFA comparison (LTLf2DFA syntax: bare ``X`` is
strong next), besides the files of ``families/``.

* ``counter(n)``: an n-bit counter with carries, incremented by ``inc``; if ``inc`` never
  stays off twice in a row, the counter eventually reads 0 (after the Syft/Lisa counter
  benchmarks);
* ``counters(n)``: an environment and a system counter; if the environment never
  increments twice in a row, the two eventually agree;
* ``pick_deliver(n)``: pick object 1, deliver it, pick object 2, ..., deliver object n, in
  this order (2n + 2 states);
* ``pathological()``: a random formula (seven atoms) whose minimal DFA has 3 states.
"""

from __future__ import annotations

__all__ = ["counter", "counters", "pick_deliver", "pathological", "GENERATED"]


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


# family name -> (generator, sizes)
GENERATED = {
    "counter": (counter, range(1, 11)),
    "counters": (counters, range(1, 6)),
    "pick_deliver": (pick_deliver, range(1, 21)),
}
