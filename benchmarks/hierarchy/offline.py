"""Offline synthesis of the whole building against flat GR(1) (omega and slugs).

Per generated building (``hrspec generate building``, K = 1, seed 0), in one run with the four
methods interleaved (their order rotates from row to row), each in a fresh child process:

* ``synth``: :func:`hrspec.controller.synth.synthesize` — every local game a run could need,
  congruent contexts sharing; CPU seconds of building the spec and solving (imports excluded);
* ``online``: ``run_mission(env=random, seed=0, steps=3000)`` — only the games the play visits;
  CPU seconds of building the spec and the whole run, and the controller's solving seconds;
* ``omega``: the flat GR(1) game of :mod:`flat` with omega over dd.cudd; CPU seconds of
  building the spec, the BDDs and solving (imports excluded);
* ``slugs``: the same game for slugs (:mod:`flat_slugs`); CPU seconds of the slugs process
  (reading the compiled spec and solving; slugs' own spec compiler is reported apart).

A method that times out on a size is skipped on every larger size (no fewer floors, rooms and
cells). Ratios are GR(1) CPU / synth CPU. Results go to ``results_offline.json``::

    SLUGS_DIR=~/src/slugs python benchmarks/hierarchy/offline.py   # reach rows up to 6×8×5
    python benchmarks/hierarchy/offline.py --quick                 # three small rows, no slugs
    python benchmarks/hierarchy/offline.py --tree before=/tmp/old --tree after=. --size 6x8x5

With ``--tree`` it measures only synth (of each tree) and omega on one building, interleaved.
"""

from __future__ import annotations

import argparse
import inspect
import json
import statistics
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
for p in (str(ROOT), str(HERE)):
    if p not in sys.path:
        sys.path.insert(0, p)

from flat import gr1_available, run_child  # noqa: E402
from flat_slugs import solve_flat_slugs  # noqa: E402

from hrspec.world.generate import BuildingParams  # noqa: E402

SIZES = [(1, 2, 2), (1, 4, 3), (2, 4, 3), (2, 4, 5), (4, 4, 5), (2, 8, 5), (4, 8, 5), (6, 8, 3),
         (6, 8, 5)]
QUICK = [(1, 2, 2), (1, 4, 3), (2, 4, 3)]
METHODS = ("synth", "online", "omega", "slugs")
TIMEOUT = {"synth": 120.0, "online": 120.0, "omega": 600.0, "slugs": 600.0}


def _count_solve_cpu() -> list[float]:
    """Count the CPU seconds of every ``WorldProblem.strategy`` call (in this child only) into
    the returned one-element list."""
    from hrspec.world.problem import WorldProblem

    total = [0.0]
    strategy = WorldProblem.strategy

    def timed(self, *args, **kwargs):
        t = time.process_time()
        try:
            return strategy(self, *args, **kwargs)
        finally:
            total[0] += time.process_time() - t

    WorldProblem.strategy = timed  # type: ignore[method-assign]
    return total


def _child(which: str, p: BuildingParams) -> dict:
    """One measurement in this (child) process; imports are done before the clock starts."""
    from hrspec.controller.run import run_mission
    from hrspec.controller.synth import synthesize
    from hrspec.world.generate import building_spec

    if which in ("synth", "online"):  # imports and first-use set-up outside the clock
        from hrspec.world import load_reference_spec

        if which == "synth" and "compiled" in inspect.signature(synthesize).parameters:
            synthesize(load_reference_spec(), compiled=True)  # loads the compiled kernels
        else:
            synthesize(load_reference_spec())
    else:
        from flat import solve_flat_gr1

        solve_flat_gr1(BuildingParams(1, 2, 2, mission="patrol" if p.mission == "reach"
                                      else "reach"))
    started = time.process_time()
    if which == "synth":
        report = synthesize(building_spec(p))
        out = {"games": len(report.games), "solves": report.solves, "shared": report.shared,
               "unrealizable": len(report.unrealizable)}
    elif which == "online":
        solving = _count_solve_cpu()
        result = run_mission(building_spec(p), env="random", seed=0, steps=3000)
        out = {"verdict": result.verdict_line, "steps": result.steps,
               "solves": result.problem.solves, "shared": result.problem.reused,
               "solve_seconds": solving[0]}
    else:
        out = solve_flat_gr1(p)
    out.update(status="ok", cpu=time.process_time() - started)
    return out


def measure(which: str, p: BuildingParams) -> dict:
    """One method on one building, in a child process (slugs: its own children)."""
    if which == "slugs":
        return solve_flat_slugs(p, TIMEOUT["slugs"])
    if which == "omega" and not gr1_available():
        return {"status": "missing", "cpu": None}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", which, "--size",
           f"{p.floors}x{p.rooms}x{p.cells}", "--mission", p.mission]
    result = run_child(cmd, TIMEOUT[which])
    if result.get("status") == "error":  # once more: a tree edited while the child started
        result = {**run_child(cmd, TIMEOUT[which]), "first_error": result.get("error")}
    return result


def _dominates(a: tuple, b: tuple) -> bool:
    return all(x >= y for x, y in zip(a, b))


def _cpu(r: dict | None) -> str:
    if r is None:
        return "skip"
    if r.get("status") == "timeout":
        return f">{TIMEOUT.get(r.get('method', ''), 0):.0f}" if r.get("method") else "timeout"
    return "—" if r.get("cpu") is None else f"{r['cpu']:.3f}"


def _ratio(num: dict | None, den: dict | None) -> str:
    """``num / den`` of CPU seconds, as ``1/N`` below 1 (``—`` without both)."""
    if not num or not den or num.get("cpu") is None or not den.get("cpu"):
        return "—"
    r = num["cpu"] / den["cpu"]
    return f"1/{1 / r:.0f}" if r < 0.5 else f"{r:.2f}"


def table(rows: list[dict]) -> str:
    """The markdown table of the results."""
    out = ["| building | games | synth solves (+shared) | synth CPU s | online solves (+shared) "
           "| online CPU s (solving CPU s) | omega CPU s | slugs CPU s | synth/omega | synth/slugs |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        s, o, g, sl = (row.get(m) for m in METHODS)
        games = s.get("games", "—") if s else "skip"
        ss = f"{s['solves']}+{s['shared']}" if s and "solves" in s else "—"
        os_ = f"{o['solves']}+{o['shared']}" if o and "solves" in o else "—"
        online = (f"{o['cpu']:.3f} ({o['solve_seconds']:.3f})" if o and o.get("cpu") is not None
                  else _cpu(o))
        out.append(f"| {row['size']} {row['mission']} | {games} | {ss} | {_cpu(s)} | {os_} | "
                   f"{online} | {_cpu(g)} | {_cpu(sl)} | {_ratio(s, g)} | {_ratio(s, sl)} |")
    return "\n".join(out) + "\n"


def compare_trees(trees: list[str], size: str, repeat: int, mission: str,
                  omega: bool = True) -> str:
    """synth of each source tree (``NAME=PATH``, each child run by that tree's own copy of
    this script) and omega on one building, interleaved ``repeat`` times in a rotating
    order; a table of median CPU seconds and the ratio to omega's median (without omega:
    the ratio to the first tree's)."""
    runs: dict[str, list[float]] = {}
    solves: dict[str, str] = {}
    jobs = [("omega", None)] * omega + [tuple(t.split("=", 1)) for t in trees]
    for r in range(repeat):
        for name, path in jobs[r % len(jobs):] + jobs[:r % len(jobs)]:
            if name == "omega":
                f, ro, c = map(int, size.split("x"))
                result = measure("omega", BuildingParams(f, ro, c, mission=mission))
            else:
                script = Path(path) / "benchmarks" / "hierarchy" / "offline.py"
                result = run_child([sys.executable, str(script), "--child", "synth", "--size",
                                    size, "--mission", mission], TIMEOUT["synth"])
                solves[name] = f"{result.get('solves')}+{result.get('shared')}"
            runs.setdefault(name, []).append(result.get("cpu") or float("nan"))
            print(f"{size} {name}: {result.get('status')} {_cpu(result)}", file=sys.stderr,
                  flush=True)
    ref = "omega" if omega else jobs[0][0]
    den = statistics.median(runs[ref])
    out = [f"| {size} {mission} | solves (+shared) | CPU s (median of {repeat}) | runs | "
           f"/ {ref} |", "|---|---|---|---|---|"]
    for name, cpus in runs.items():
        med = statistics.median(cpus)
        ratio = "" if name == ref else _ratio({"cpu": med}, {"cpu": den})
        out.append(f"| {name} | {solves.get(name, '—')} | {med:.3f} | "
                   f"{', '.join(f'{x:.3f}' for x in cpus)} | {ratio} |")
    return "\n".join(out) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="three small rows")
    ap.add_argument("--mission", default="reach", choices=("reach", "patrol"))
    ap.add_argument("--child", choices=("synth", "online", "omega"), help=argparse.SUPPRESS)
    ap.add_argument("--size", help="with --tree: the building FxRxC (default 6x8x5)")
    ap.add_argument("--out", default=str(HERE / "results_offline.json"))
    ap.add_argument("--tree", action="append", metavar="NAME=PATH",
                    help="compare synth of these source trees with omega on --size only")
    ap.add_argument("--repeat", type=int, default=3, help="runs per method with --tree")
    ap.add_argument("--no-omega", action="store_true",
                    help="with --tree: the trees only, ratios to the first tree")
    args = ap.parse_args(argv)
    if args.tree:
        print(compare_trees(args.tree, args.size or "6x8x5", args.repeat, args.mission,
                            not args.no_omega), end="")
        return 0
    if args.child:
        f, r, c = map(int, args.size.split("x"))
        print(json.dumps(_child(args.child, BuildingParams(f, r, c, mission=args.mission))),
              flush=True)
        return 0
    rows: list[dict] = []
    failed: dict[str, list[tuple]] = {m: [] for m in METHODS}
    started = time.perf_counter()
    for i, size in enumerate(QUICK if args.quick else SIZES):
        p = BuildingParams(*size, mission=args.mission)
        row: dict = {"size": "×".join(map(str, size)), "mission": args.mission}
        order = METHODS[i % 4:] + METHODS[:i % 4]
        for m in order:
            if any(_dominates(size, bad) for bad in failed[m]):
                row[m] = None
                continue
            result = measure(m, p)
            result["method"] = m
            row[m] = result
            if result.get("status") in ("timeout", "limit"):
                failed[m].append(size)
            print(f"{row['size']} {m}: {result.get('status')} {_cpu(result)}", file=sys.stderr,
                  flush=True)
        rows.append(row)
    text = table(rows)
    print(text, end="")
    Path(args.out).write_text(json.dumps({"rows": rows, "wall": time.perf_counter() - started},
                                         indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
