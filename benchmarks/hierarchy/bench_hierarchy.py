"""Hierarchical controller against monolithic synthesis on generated buildings (issue 7).

For every building ``F floors × R rooms × C×C cells`` and mission (reach, patrol), all in one run:

* **hier** — ``run_mission(env="random", seed=0)`` on the generated spec, in a child process
  with the same timeout as the baselines: local solves, total solve seconds, steps, verdict,
  per-step latency p50/p99 after warm-up (every step of replays of the missions with env seeds
  0…4, each after a first run solved the strategies it needs: a 1-floor mission has a few
  steps only, most of which solve), and a second, scripted run (controller driven directly) where every door of
  the start room closes at step 1 and reopens at step 9: the local solves and solve seconds
  that closing triggered (``close`` columns);
* **aa** — the flat layer-0 game solved with hrspec's explicit AA solver (``flat.py``);
* **gr1** — the flat GR(1) game with omega + dd.cudd (``flat.py``), when installed.

Peak memory is each child's VmHWM (it includes the interpreter and imports, ~50–80 MB).
A size is skipped for a method once the method timed out or hit its size limit on a building
with no more floors, rooms and cells (same mission): every method's cost grows with all three.

    python benchmarks/hierarchy/bench_hierarchy.py --quick      # a few small sizes
    python benchmarks/hierarchy/bench_hierarchy.py              # the issue's grid; writes docs
"""

from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for p in (str(ROOT), str(HERE)):
    if p not in sys.path:
        sys.path.insert(0, p)

from flat import TIMEOUT, gr1_available, run_baseline, run_child  # noqa: E402

from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402

FLOORS = (1, 2, 4, 6, 12)
ROOMS = (2, 4, 8)
CELLS = (2, 3, 5)
MISSIONS = ("reach", "patrol")
QUICK = [(f, r, c) for f in (1, 2, 4) for r in (2, 4) for c in (2, 3)]
# the target points plus the floor sweep, for a bounded run (about 15 min)
TARGETS = ([(f, 2, c) for c in (2, 5) for f in FLOORS] + [(f, 4, 3) for f in (1, 4, 12)]
           + [(1, 8, 2), (6, 8, 2), (6, 8, 5)])
STEPS = 3000
LATENCY_SEEDS = 5  # environment seeds whose warm steps make the p50/p99 sample
DOCS = ROOT / "docs"
TIMEOUTS: dict[str, float] = {}
SECTION = "## Hierarchy vs flat"


def pct(values, q):
    if not values:
        return None
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))]


# --------------------------------------------------------------------------- hierarchical child


def _warm_steps(spec, seed: int, steps: int = STEPS) -> list[float]:
    """Milliseconds of every step of a replay of the mission with env seed ``seed``, after
    a first run solved every strategy it needs (the replay plays the same play)."""
    from hrspec.controller.algorithm import Controller
    from hrspec.controller.environments import make_environment
    from hrspec.world.problem import WorldProblem
    from hrspec.world import open_atom

    doors = tuple(spec.world.doors)
    problem = WorldProblem(spec, open_doors=make_environment("random", doors, seed, ()).initial())
    times: list[float] = []
    for replay in (False, True):
        env = make_environment("random", doors, seed, ())
        ctl = Controller(problem)
        for k in range(steps):
            if ctl.finished:
                break
            rec = ctl.step(frozenset(open_atom(d) for d in env.next(k)))
            if replay and rec.solve_seconds == 0:
                times.append(rec.seconds * 1000)
    return times


def hier_measure(p: BuildingParams, steps: int = STEPS) -> dict:
    from hrspec.controller.algorithm import Controller
    from hrspec.controller.run import run_mission
    from hrspec.world.problem import WorldProblem
    from hrspec.world import open_atom

    spec = building_spec(p)
    t0 = time.perf_counter()
    r = run_mission(spec, env="random", seed=0, steps=steps)
    wall = time.perf_counter() - t0
    warm = [t for seed in range(LATENCY_SEEDS) for t in _warm_steps(spec, seed, steps)]
    out = {"status": "ok", "verdict": r.controller.finished or "RUNNING", "steps": r.steps,
           "solves": r.problem.solves, "shared": r.problem.reused,
           "solve_s": r.controller.solve_seconds, "run_s": wall,
           "p50_ms": pct(warm, .5), "p99_ms": pct(warm, .99),
           "max_step_ms": max((s.seconds * 1000 for s in r.records), default=None),
           "doors": len(spec.world.doors)}
    # scripted closing: every door of the start room shut during steps 1..8
    w = spec.world
    start_room = w.room_of(w.start)
    shut = {open_atom(d) for d in w.room_doors(start_room)}
    everything = frozenset(open_atom(d) for d in w.doors)
    problem = WorldProblem(spec)
    ctl = Controller(problem)
    close_solves, close_s = 0, 0.0
    for k in range(14):
        if ctl.finished:
            break
        rec = ctl.step(everything - shut if 1 <= k <= 8 else everything)
        if 1 <= k <= 9:
            close_s += rec.solve_seconds
            close_solves += sum(1 for s in rec.layers if s.resolved)
    out["close_solves"] = close_solves
    out["close_s"] = close_s
    return out


def unshared_measure(p: BuildingParams, steps: int = STEPS) -> dict:
    """The same mission with every context solved by itself (``share=False``)."""
    from hrspec.controller.run import run_mission

    r = run_mission(building_spec(p), env="random", seed=0, steps=steps, share=False)
    return {"status": "ok", "unshared_solves": r.problem.solves,
            "unshared_s": r.controller.solve_seconds}


def run_hier(p: BuildingParams, timeout: float = TIMEOUT) -> dict:
    """Both measurements, each in a fresh child process (no cache carried over)."""
    args = [p.floors, p.rooms, p.cells, p.doors_per_wall, p.seed, p.mission, p.doors]
    me = [sys.executable, str(Path(__file__).resolve())]
    out = run_child(me + ["--child", json.dumps(args)], timeout)
    if out.get("status") == "ok":
        alone = run_child(me + ["--child", json.dumps(args + ["unshared"])], timeout)
        if alone.get("status") == "ok":
            out.update(unshared_solves=alone["unshared_solves"], unshared_s=alone["unshared_s"])
    return out


def _child(arg: str) -> int:
    from hrspec.errors import LimitExceededError

    f, r, c, k, seed, mission, doors, *mode = json.loads(arg)
    p = BuildingParams(f, r, c, k, seed, mission, doors)
    try:
        out = unshared_measure(p) if mode == ["unshared"] else hier_measure(p)
    except LimitExceededError as exc:
        out = {"status": "limit", "error": str(exc)}
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(out), flush=True)
    return 0


# --------------------------------------------------------------------------- table


def fmt_s(res: dict, key: str = "seconds") -> str:
    st = res.get("status")
    if st == "ok":
        v = res.get(key)
        return "—" if v is None else f"{v:.3f}"
    return {"timeout": f">{res.get('timeout', TIMEOUT):.0f}", "limit": "limit", "missing": "n/a",
            "skip": "skip"}.get(st, "error")


def fmt(v, spec=".2f") -> str:
    return "—" if v is None else format(v, spec)


def fmt_mb(res: dict) -> str:
    v = res.get("peak_mb")
    return "—" if v in (None, 0) or res.get("status") in ("skip", "missing") else f"{v:.0f}"


HEADER = ("| F×R×C | mission | doors | cells | hier verdict | steps | solves | solve s | unshared | "
          "p50 ms | p99 ms | close solves | close s | hier MB | flat AA s | AA MB | GR(1) s | "
          "GR(1) MB |")


def row(p: BuildingParams, cells: int, doors: int, h: dict, aa: dict, g: dict) -> str:
    if h.get("status") == "ok":
        solves = str(h["solves"]) + (f"+{h['shared']}" if h.get("shared") else "")
        alone = (f"{h['unshared_s']:.3f} ({h['unshared_solves']})" if "unshared_s" in h else "—")
        hv = [h["verdict"], str(h["steps"]), solves, f"{h['solve_s']:.3f}", alone,
              fmt(h["p50_ms"]), fmt(h["p99_ms"]), str(h["close_solves"]), f"{h['close_s']:.3f}"]
    else:
        hv = [fmt_s(h), "", "", "", "", "", "", "", ""]
    return ("| " + " | ".join([f"{p.floors}×{p.rooms}×{p.cells}", p.mission, str(doors), str(cells),
                               *hv, fmt_mb(h), fmt_s(aa), fmt_mb(aa), fmt_s(g), fmt_mb(g)]) + " |")


def plot(results: list[dict], path: Path) -> str | None:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    for ax, mission in zip(axes, MISSIONS):
        for key, label, marker in (("hier", "hierarchical (total solve)", "o"),
                                   ("aa", "flat explicit AA", "s"), ("gr1", "flat GR(1) omega+CUDD", "^")):
            xs, ys, xt = [], [], []
            for res in results:
                if res["mission"] != mission:
                    continue
                r = res[key]
                v = r.get("solve_s") if key == "hier" else r.get("seconds")
                if r.get("status") == "ok" and v is not None:
                    xs.append(res["cells"])
                    ys.append(max(v, 1e-4))
                elif r.get("status") in ("timeout", "limit"):
                    xt.append((res["cells"], TIMEOUTS.get(key, TIMEOUT) if r.get("status") ==
                               "timeout" else TIMEOUT))
            line = ax.scatter(xs, ys, marker=marker, label=label, s=22)
            if xt:
                ax.scatter([a for a, _ in xt], [b for _, b in xt], marker="x", color=line.get_facecolor()[0],
                           s=30, label=f"{label}: timeout / limit")
        ax.axhline(TIMEOUT, color="grey", lw=0.6, ls="--")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(f"{mission}")
        ax.set_xlabel("building size (cells = F·R·C²)")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("seconds (log)")
    axes[1].legend(fontsize=7, loc="lower right")
    fig.suptitle("Hierarchical controller vs monolithic synthesis (timeout 120 s)")
    fig.tight_layout()
    fig.savefig(path)
    return str(path)


def write_docs(text: str) -> None:
    doc = DOCS / "benchmarks.md"
    old = doc.read_text(encoding="utf-8") if doc.exists() else "# Benchmarks\n"
    if SECTION in old:
        head, _, rest = old.partition(SECTION)
        nxt = rest.find("\n## ")
        tail = rest[nxt + 1:] if nxt >= 0 else ""
        new = head + text.rstrip() + "\n" + ("\n" + tail if tail else "")
    else:
        new = old.rstrip() + "\n\n" + text.rstrip() + "\n"
    doc.write_text(new, encoding="utf-8")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="hierarchical vs flat synthesis on generated buildings")
    ap.add_argument("--quick", action="store_true", help="small sizes only (development)")
    ap.add_argument("--targets", action="store_true",
                    help="the issue's target sizes and a floor sweep only (bounded run)")
    ap.add_argument("--aa-timeout", type=float, default=TIMEOUT,
                    help=f"timeout of the flat explicit AA baseline (default {TIMEOUT:.0f} s)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="run the hierarchical controller and GR(1) N times per row and report "
                    "the fastest run of each (default 1)")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--no-docs", action="store_true", help="do not write docs/benchmarks.md")
    ap.add_argument("--json", metavar="OUT", help="also write raw results as JSON")
    ap.add_argument("--from-json", metavar="IN", help="rewrite the docs section and plot from the "
                    "raw results of an earlier run (no measuring)")
    args = ap.parse_args(argv)
    if args.child:
        return _child(args.child)
    sizes = (QUICK if args.quick else TARGETS if args.targets else
             [(f, r, c) for r in ROOMS for c in CELLS for f in FLOORS])
    have_gr1 = gr1_available()
    results: list[dict] = []
    # (method, mission) -> sizes (F, R, C) where it timed out or hit a limit; every method's cost
    # grows with F, R and C, so a size at least as large in all three is skipped
    failed: dict[tuple, list] = {}
    print(HEADER)
    print("|" + "|".join("---" for _ in HEADER.split("|")[1:-1]) + "|")
    started = time.perf_counter()
    if args.from_json:
        saved = json.loads(Path(args.from_json).read_text(encoding="utf-8"))
        results, total, sizes = saved["results"], saved["total"], []
        for res in results:
            if res["aa"].get("status") == "timeout":
                res["aa"].setdefault("timeout", args.aa_timeout)
    for mission in MISSIONS if not args.from_json else ():
        for (f, r, c) in sizes:
            p = BuildingParams(f, r, c, mission=mission)
            w = building_spec(p).world
            res = {"floors": f, "rooms": r, "cells_side": c, "mission": mission,
                   "cells": len(w.cell_room), "doors": len(w.doors)}
            for key, fn in (("hier", lambda: run_hier(p)), ("aa", lambda: run_baseline("aa", p, args.aa_timeout)),
                            ("gr1", lambda: run_baseline("gr1", p))):
                if key == "gr1" and not have_gr1:
                    res[key] = {"status": "missing"}
                elif any(f0 <= f and r0 <= r and c0 <= c
                         for f0, r0, c0 in failed.get((key, mission), ())):
                    res[key] = {"status": "skip"}
                else:
                    res[key] = best_of(fn, args.repeat, "solve_s" if key == "hier" else "seconds")
                    if key == "aa" and res[key].get("status") == "timeout":
                        res[key]["timeout"] = args.aa_timeout
                    if res[key].get("status") in ("timeout", "limit"):
                        failed.setdefault((key, mission), []).append((f, r, c))
            results.append(res)
            print(row(p, res["cells"], res["doors"], res["hier"], res["aa"], res["gr1"]), flush=True)
    if not args.from_json:
        total = time.perf_counter() - started
    if args.json:
        Path(args.json).write_text(json.dumps({"results": results, "total": total}, indent=1),
                                   encoding="utf-8")
    if args.quick or args.no_docs:
        return 0
    TIMEOUTS["aa"] = args.aa_timeout
    png = plot(results, DOCS / "hierarchy_vs_flat.png")
    lines = [SECTION, "", TABLE_INTRO.format(cmd=(" --targets" if args.targets else "") + (
        f" --repeat {args.repeat}" if args.repeat > 1 else "") + (
        f" --aa-timeout {args.aa_timeout:.0f}" if args.aa_timeout != TIMEOUT else ""), timeout=TIMEOUT, aa_timeout=args.aa_timeout, total=total, gr1="omega " + _version(
        "omega") + " + dd.cudd " + _version("dd") if have_gr1 else "not installed"), "", HEADER,
             "|" + "|".join("---" for _ in HEADER.split("|")[1:-1]) + "|"]
    for res in results:
        p = BuildingParams(res["floors"], res["rooms"], res["cells_side"], mission=res["mission"])
        lines.append(row(p, res["cells"], res["doors"], res["hier"], res["aa"], res["gr1"]))
    if png:
        lines += ["", "![time against building size](hierarchy_vs_flat.png)"]
    lines += ["", "Raw results: `python benchmarks/hierarchy/bench_hierarchy.py --json OUT.json`."]
    write_docs("\n".join(lines) + "\n" + (DOCS_NOTES.read_text(encoding="utf-8")
                                           if DOCS_NOTES.exists() else ""))
    return 0


def best_of(fn, n: int, key: str) -> dict:
    """The run of ``fn`` with the least ``key`` of ``n`` (each a fresh child process); the
    others' values are kept in ``runs``. This machine's speed drifts by up to 2x within
    minutes; the minimum is each method's time in its fastest phase."""
    runs = [fn() for _ in range(max(1, n))]
    ok = [r for r in runs if r.get("status") == "ok" and r.get(key) is not None]
    if not ok:
        return runs[0]
    best = dict(min(ok, key=lambda r: r[key]))
    if n > 1:
        best["runs"] = [r.get(key) for r in ok]
    return best


def _version(dist: str) -> str:
    try:
        from importlib.metadata import version
        return version(dist)
    except Exception:
        return "?"


DOCS_NOTES = HERE / "notes.md"
TABLE_INTRO = (
    "Generated by `python benchmarks/hierarchy/bench_hierarchy.py{cmd}` (one run, every row measured "
    "in it; total {total:.0f} s on the shared 2-core machine). Worlds from `hrspec generate "
    "building --floors F --rooms R --cells C` (K = 1 door per wall, doors on every wall between "
    "grid-adjacent rooms, seed 0). hier: `run_mission(env=random, seed=0, steps=3000)`; solves: "
    "local solves made + strategies shared from a congruent context's solve; unshared: solve "
    "seconds (solves) of the same run with `share=False`; p50/p99 "
    f"over every step of warm replays (strategies solved) of the missions with env seeds "
    f"0…{LATENCY_SEEDS - 1}; with "
    "`--repeat N`, hier and GR(1) seconds are the fastest of N runs; close: local solves / solve seconds triggered while every "
    "door of the start room is shut (steps 1–8, scripted). Flat AA: hrspec's explicit AA solver "
    "on `flat_game` (|X|·|Y| ≤ 2·10⁶, product ≤ 10⁶ vertices, else `limit`; the hierarchy's local games use the solver's default 5·10⁶). GR(1): {gr1}. "
    "Timeout {timeout:.0f} s per method and size (child process; flat AA: {aa_timeout:.0f} s); `skip` = a smaller building of "
    "no more floors, rooms and cells of the same mission already timed out or hit the limit. MB = peak RSS of the child.")


if __name__ == "__main__":
    sys.exit(main())
