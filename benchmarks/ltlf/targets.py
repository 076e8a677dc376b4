"""Timing of the issue-2 targets for hrspec's LTLf → minimal DFA (medians of repeats).

Each measurement runs in a child process with a time limit (the machine may be shared), the
formula parsed beforehand (the timer covers ``ltlf_to_dfa`` only, CPU time of the child).  Small formulas ("each"
rows) are translated ``--inner`` times per process (default 5, median; ``--inner 1``: only
the first translation of each formula in its process, after one warm-up formula); every row
is the median over ``--repeat`` processes.

Usage: ``python benchmarks/ltlf/targets.py [--repeat 3] [--timeout 300] [--only NAME,...]
[--inner 5]``
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import statistics
import sys
import time
from pathlib import Path

BENCH = Path(__file__).resolve().parent / "families"


def _lines(name: str, sel=None) -> list[str]:
    lines = [ln for ln in (BENCH / name).read_text().splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    return lines if sel is None else [lines[i - 1] for i in sel]


def _fconj(n: int) -> str:
    return " & ".join(f"F p{i}" for i in range(1, n + 1))


def _until(n: int) -> str:
    s = f"p{n}"
    for i in range(n - 1, 0, -1):
        s = f"p{i} U ({s})"
    return s


def _seqf(n: int) -> str:
    s = f"F p{n}"
    for i in range(n - 1, 0, -1):
        s = f"F(p{i} & X[!] {s})"
    return s


def targets() -> dict[str, tuple[list[str], float]]:
    """name -> (formulas in LTLf2DFA syntax, limit in seconds for the total)."""
    robot = _lines("fam_robot_patrol.ltlf", range(1, 5)) + \
        _lines("fam_robot_visit_order.ltlf", range(1, 6)) + \
        ["G(request -> F grant) & G(!(grant & busy))", "F(a & X(F b)) & G(c -> WX !c)",
         "(!door U key) & F door & G(alarm -> F reset)"]
    return {
        "robot (each, max)": (robot, 0.005),
        "random_lydia_ltlf1 (total)": (_lines("random_lydia_ltlf1.ltlf"), 5.0),
        "F-conj n=12": ([_fconj(12)], 1.0),
        "F-conj n=16": ([_fconj(16)], 30.0),
        "until chain n=20": ([_until(20)], 1.0),
        "nested F/X[!] n=16": ([_seqf(16)], 1.0),
    }


def _work(formulas: list[str], q, inner: int) -> None:
    from hrspec.grammar.formula import parse_formula
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    parsed = [parse_formula(f, logic="ltlf", next_mode="strong") for f in formulas]
    ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))  # warm up imports and managers
    out = []
    for f in parsed:
        times = []
        for _ in range(inner):
            t = time.process_time()
            d = ltlf_to_dfa(f)
            times.append(time.process_time() - t)
            if times[-1] > 0.5:
                break
        out.append((statistics.median(times), d.num_states))
    q.put(out)


def measure(formulas: list[str], timeout: float, inner: int = 1):
    ctx = mp.get_context("fork")
    q = ctx.Queue()
    p = ctx.Process(target=_work, args=(formulas, q, inner))
    p.start()
    p.join(timeout)
    if p.is_alive():
        p.kill()
        p.join()
        return None
    return q.get() if not q.empty() else None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--only", default="")
    ap.add_argument("--inner", type=int, default=5)
    args = ap.parse_args(argv)
    only = set(filter(None, args.only.split(",")))
    for name, (formulas, limit) in targets().items():
        if only and not any(o in name for o in only):
            continue
        runs = []
        for _ in range(args.repeat):
            r = measure(formulas, args.timeout, args.inner if "each" in name else 1)
            if r is None:
                break
            runs.append(r)
        if not runs:
            print(f"{name:28} timeout > {args.timeout:.0f} s   (target {limit} s)", flush=True)
            continue
        per = [statistics.median(r[i][0] for r in runs) for i in range(len(formulas))]

        stat = max(per) if "each" in name else sum(per)
        ok = "ok" if stat < limit else "MISSED"
        extra = f" median per formula {statistics.median(per) * 1e3:.2f} ms" if "each" in name else ""
        print(f"{name:28} {stat:9.4f} s  states {[s for _, s in runs[0]][:6]}  "
              f"(target < {limit} s: {ok}; {len(runs)} runs){extra}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
