"""hrspec's parity solvers and PGSolver reader against oink (a script, not a test).

Random games (every vertex 2-5 distinct random successors, random owners, priorities uniform
in ``0..d-1`` for d = 10 and d = |V|), 10^3 .. 10^6 vertices.  Every measurement runs in a
fresh process, the tools interleaved within each round:

* ``hrspec <algorithm>``: CPU time (``time.process_time``) of ``parse_pgsolver`` on the file's
  text and of ``solve_parity``; peak RSS of the process (``ru_maxrss``, imports included).
  ``zielonka`` and ``pp-jit`` run compiled kernels: the child loads the kernel first (a
  two-vertex solve; the "load s" column, with the imports in "imports s"), as a long-lived
  process would have.
  ``ref`` rows use the line-by-line reader and the pure-Python Zielonka.
* ``oink``: the solver's own report of its preprocessing and solving time, plus its peak
  memory.  Stock oink reports wall-clock seconds; the numbers in docs/benchmarks.md come from
  a build whose ``src/oink.cpp`` reads ``CLOCK_PROCESS_CPUTIME_ID`` instead (see there), so
  both sides are CPU time.  ``-w -1`` runs oink's solvers sequentially.

Every hrspec algorithm must find the same winners (checked); ratios are hrspec's solve time
over oink's.

Usage: python benchmarks/games/bench_parity_oink.py [--oink PATH] [--sizes 3,4,5,6]
       [--prios 10,n] [--rounds 3] [--rounds-big 1] [--ref-max-exp 5] [--seed 1]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def random_game_text(n: int, d: int, seed: int) -> str:
    """PGSolver text of a random game (numpy generator; successors sorted per vertex)."""
    import numpy as np

    rng = np.random.default_rng(seed)
    deg = rng.integers(2, 6, n)
    rows = np.repeat(np.arange(n), deg)
    tgt = rng.integers(0, n, rows.size)
    while True:
        key = rows * n + tgt
        order = np.argsort(key, kind="stable")
        dup = np.zeros(key.size, dtype=bool)
        dup[order[1:]] = key[order[1:]] == key[order[:-1]]
        if not dup.any():
            break
        tgt[dup] = rng.integers(0, n, int(dup.sum()))
    tgt = tgt[np.lexsort((tgt, rows))]
    owner = rng.integers(0, 2, n)
    prio = rng.integers(0, d, n)
    off = np.r_[0, np.cumsum(deg)].tolist()
    succ, prio, owner = list(map(str, tgt.tolist())), prio.tolist(), owner.tolist()
    lines = [f"parity {n - 1};"]
    for v in range(n):
        lines.append(f"{v} {prio[v]} {owner[v]} {','.join(succ[off[v]:off[v + 1]])};")
    return "\n".join(lines) + "\n"


def generate(path: str, n: str, d: str, seed: str) -> None:
    """Write a random game (in a child process: the driver stays small, and a child's peak
    RSS starts from its parent's)."""
    text = random_game_text(int(n), int(d), int(seed))
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)
    print(text.count(",") + int(n))


def child(path: str, algorithm: str, reader: str) -> None:
    """Measure one hrspec run (in this fresh process) and print it as JSON.

    Imports are not timed; for the compiled kernels (``zielonka``, ``zielonka-jit``,
    ``pp-jit``) the one-off loading of the machine code (a two-vertex solve) is reported
    apart, as "load"."""
    t0 = time.process_time()
    sys.path.insert(0, ROOT)
    import hrspec.formats.pgsolver_fast  # noqa: F401
    import hrspec.solver.parity_fast  # noqa: F401
    from hrspec.formats.pgsolver import parse_pgsolver, parse_pgsolver_reference
    from hrspec.solver.parity import solve_parity

    load = 0.0
    if algorithm in ("zielonka", "zielonka-jit", "pp-jit"):  # the compiled kernels
        import hrspec.solver.parity_jit  # noqa: F401
        import hrspec.solver.pp_jit  # noqa: F401
        from hrspec.games.arena import Arena

        t1 = time.process_time()
        solve_parity(Arena.from_csr([0, 1], [0, 1, 2], [1, 0]), [0, 1],
                     "pp-jit" if algorithm == "pp-jit" else "zielonka-jit")
        load = time.process_time() - t1
    t1 = time.process_time() - load
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    parse = parse_pgsolver if reader == "fast" else parse_pgsolver_reference
    t2 = time.process_time()
    game = parse(text, path)
    t3 = time.process_time()
    del text
    sol = solve_parity(game.arena, game.priorities, algorithm)
    t4 = time.process_time()
    print(json.dumps({"imports": t1 - t0, "load": load, "parse": t3 - t2, "solve": t4 - t3,
                      "rss": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                      "win": hashlib.sha1(sol.winner).hexdigest()[:12]}))


def run_hrspec(path: str, algorithm: str, reader: str) -> dict:
    out = subprocess.run([sys.executable, __file__, "--child", path, algorithm, reader],
                         capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"hrspec {algorithm} failed: {out.stderr[-1000:]}")
    return json.loads(out.stdout)


def run_oink(oink: str, path: str, flags: list[str]) -> dict:
    out = subprocess.run([oink, *flags, "-w", "-1", path], capture_output=True, text=True)
    text = out.stdout + out.stderr
    if out.returncode != 0:
        raise RuntimeError(f"oink {' '.join(flags)} failed: {text[-300:]}")
    pre = re.search(r"preprocessing took ([\d.]+)", text)
    sol = re.search(r"solving took ([\d.]+)", text)
    peak = re.search(r"peak memory usage: ([\d.]+) MB", text)
    parse = re.search(r"parsing took ([\d.]+)", text)
    return {"parse": float(parse[1]) if parse else float("nan"),
            "solve": (float(pre[1]) if pre else 0.0) + (float(sol[1]) if sol else 0.0),
            "rss": float(peak[1]) if peak else float("nan"),
            "preprocessor": "solved by preprocessor" in text}


def measure(path: str, n_exp: int, args, rounds: int) -> dict[str, list[dict]]:
    """All tools on one game, interleaved, ``rounds`` times."""
    tools: list[tuple[str, object]] = [
        ("hrspec zielonka", lambda: run_hrspec(path, "zielonka", "fast")),
        ("oink --no --zlk", lambda: run_oink(args.oink, path, ["--no", "--zlk"])),
        ("hrspec pp", lambda: run_hrspec(path, "pp", "fast")),
        ("hrspec pp-jit", lambda: run_hrspec(path, "pp-jit", "fast")),
        ("hrspec zielonka-numpy", lambda: run_hrspec(path, "zielonka-numpy", "fast")),
        ("oink --zlk", lambda: run_oink(args.oink, path, ["--zlk"])),
        ("oink --pp", lambda: run_oink(args.oink, path, ["--pp"])),
        ("oink --tl", lambda: run_oink(args.oink, path, ["--tl"])),
    ]
    if n_exp <= args.ref_max_exp:
        tools.append(("hrspec ref (reader + zielonka-ref)", lambda: run_hrspec(path, "zielonka-ref", "ref")))
    if not args.oink:
        tools = [t for t in tools if not t[0].startswith("oink")]
    runs: dict[str, list[dict]] = {name: [] for name, _ in tools}
    for _ in range(rounds):
        for name, fn in tools:
            runs[name].append(fn())
    return runs


def best(rows: list[dict], key: str) -> float:
    return min(r[key] for r in rows)


def report(n: int, d: int, edges: int, runs: dict[str, list[dict]]) -> None:
    wins = {r["win"] for name, rs in runs.items() if name.startswith("hrspec") for r in rs}
    if len(wins) != 1:
        raise SystemExit(f"hrspec algorithms disagree on n={n}, d={d}: {wins}")
    print(f"\nrandom game: {n} vertices, {edges} edges, {d} priorities (best of {len(next(iter(runs.values())))})")
    oz = best(runs["oink --no --zlk"], "solve") if "oink --no --zlk" in runs else None
    oink_fast = [k for k in runs if k.startswith("oink") and k != "oink --no --zlk"]
    fastest = min(oink_fast, key=lambda k: best(runs[k], "solve")) if oink_fast else None
    of = best(runs[fastest], "solve") if fastest else None
    print(f"{'tool':<36} {'parse s':>8} {'solve s':>9} {'peak MiB':>9} {'/ oink zlk':>10} {'/ oink best':>11}"
          f" {'imports s':>9} {'load s':>7}")
    for name, rs in runs.items():
        s = best(rs, "solve")
        r1 = f"{s / oz:10.2f}" if oz and name.startswith("hrspec") else f"{'':>10}"
        r2 = f"{s / of:11.2f}" if of and name.startswith("hrspec") else f"{'':>11}"
        tag = " (preprocessor)" if rs[0].get("preprocessor") else ""
        extra = (f" {best(rs, 'imports'):9.3f} {best(rs, 'load'):7.3f}" if name.startswith("hrspec")
                 else "")
        print(f"{name + tag:<36} {best(rs, 'parse'):8.3f} {s:9.5f} {best(rs, 'rss'):9.0f} {r1} {r2}{extra}")
    if fastest:
        print(f"oink's fastest here: {fastest}")


def main() -> None:
    if len(sys.argv) > 1 and sys.argv[1] == "--child":
        child(*sys.argv[2:5])
        return
    if len(sys.argv) > 1 and sys.argv[1] == "--generate":
        generate(*sys.argv[2:6])
        return
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oink", default=os.environ.get("OINK") or shutil.which("oink"),
                    help="oink executable (default: $OINK, else oink on PATH; none: hrspec only)")
    ap.add_argument("--sizes", default="3,4,5,6", help="vertex counts as powers of ten")
    ap.add_argument("--prios", default="10,n", help="priority counts ('n' = one per vertex)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--rounds-big", type=int, default=1, help="rounds at 10^6 vertices")
    ap.add_argument("--ref-max-exp", type=int, default=5,
                    help="largest power of ten also run with the reference reader and Zielonka")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        for e in map(int, args.sizes.split(",")):
            n = 10 ** e
            for dtext in args.prios.split(","):
                d = n if dtext == "n" else int(dtext)
                path = os.path.join(tmp, f"random_{n}_{d}.pg")
                out = subprocess.run([sys.executable, __file__, "--generate", path, str(n), str(d),
                                      str(args.seed)], capture_output=True, text=True, check=True)
                rounds = args.rounds if e < 6 else min(args.rounds, args.rounds_big)
                report(n, d, int(out.stdout), measure(path, e, args, rounds))
                os.unlink(path)


if __name__ == "__main__":
    main()
