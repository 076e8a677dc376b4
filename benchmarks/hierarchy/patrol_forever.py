"""Patrol forever: the hierarchical controller against flat GR(1) with the same ``G F`` goals.

Per generated building (``hrspec generate building --mission patrol-forever``, K = 1 door per
wall, seed 0), in one run with the methods interleaved (their order rotates from row to row),
each in a fresh child process:

* ``hier``: the controller (Algorithm 1) against random doors (seed 0), stepped directly.
  A *lap* is one round of the goal rooms ``f1.rP, f2.rP, …, fF.rP, f1.r1`` (a round-robin
  counter over the recurrence goals, read on the robot's room from position 1 on; ``rP`` is
  the patrol room ``r(R//2+1)``). Reported: the CPU seconds inside ``WorldProblem.strategy``
  (building and solving local games) until laps 1, 3 and 10 complete, the steps and solves at
  each, and the CPU time of every step (``time.process_time`` around ``Controller.step``) of
  the ``--window`` steps after lap 1: p50, p99 and max over all of them, p99 over those that
  asked for no new local strategy (solved or shared), and how many did; the same over every
  step after lap 1 until the run stops (``after_lap1``: at lap 10, or at the window's end). Building the spec is outside the clock.
* ``omega``: the flat GR(1) game of :mod:`flat` (``solve_flat_gr1``, mission
  ``patrol-forever``: ``G F`` each patrol room and ``G F`` the start room under ``G F open(d)``
  for every door) with omega over dd.cudd; CPU seconds of building the spec, the BDDs and
  solving (imports excluded).
* ``slugs``: the same game for slugs (:mod:`flat_slugs`, with ``--slugs DIR`` or
  ``$SLUGS_DIR``); CPU seconds of the slugs process.

A method that times out on a size is skipped on every larger size (no fewer floors, rooms and
cells). With ``--repeat N`` the target building (6×8×5) is measured N times per method, every
method once per round; its row keeps each method's fastest round and all values go to the
JSON. Results go to ``results_patrol_forever.json`` next to this script::

    SLUGS_DIR=~/src/slugs python benchmarks/hierarchy/patrol_forever.py --repeat 3
    python benchmarks/hierarchy/patrol_forever.py --quick          # three small rows, no slugs
    python benchmarks/hierarchy/patrol_forever.py --latency-ab 6x8x5 # step CPU, patrol vs forever
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
for _p in (str(ROOT), str(HERE)):
    if _p not in sys.path:
        sys.path.insert(0, _p)

from flat import gr1_available, run_child  # noqa: E402
from flat_slugs import slugs_dir, solve_flat_slugs  # noqa: E402

from hrspec.world.generate import BuildingParams  # noqa: E402

MISSION = "patrol-forever"
SIZES = [(2, 2, 2), (2, 4, 3), (4, 4, 3), (2, 8, 5), (4, 8, 3), (6, 4, 5), (6, 8, 3),
         (4, 8, 5), (6, 8, 5)]
QUICK = [(2, 2, 2), (2, 4, 3), (4, 4, 3)]
TARGET = (6, 8, 5)
METHODS = ("hier", "omega", "slugs")
TIMEOUT = {"hier": 300.0, "omega": 600.0, "slugs": 300.0}
LAPS = (1, 3, 10)
WINDOW = 2000
MAX_STEPS = 40_000


def goal_rooms(p: BuildingParams) -> list[str]:
    """The recurrence goals in lap order: each floor's patrol room, then the start room."""
    return [f"f{f}.r{p.rooms // 2 + 1}" for f in range(1, p.floors + 1)] + ["f1.r1"]


def pct(values: list[float], q: float) -> float | None:
    """The ``q``-quantile (nearest rank below) of ``values``; None when empty."""
    if not values:
        return None
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


# --------------------------------------------------------------------------- hier child


class _SolveClock:
    """Counts the CPU seconds of ``problem.strategy`` calls of one problem."""

    def __init__(self, problem: Any) -> None:
        self.seconds = 0.0
        self._strategy = problem.strategy
        problem.strategy = self

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        started = time.process_time()
        try:
            return self._strategy(*args, **kwargs)
        finally:
            self.seconds += time.process_time() - started


def hier_measure(p: BuildingParams, window: int = WINDOW) -> dict:
    """Laps, solving CPU until each of :data:`LAPS` and steady step CPU of one random play."""
    from hrspec.controller.algorithm import Controller
    from hrspec.controller.environments import make_environment
    from hrspec.world import open_atom
    from hrspec.world.generate import building_spec
    from hrspec.world.problem import WorldProblem

    t0 = time.process_time()
    spec = building_spec(p)
    out: dict = {"spec_cpu": time.process_time() - t0, "doors": len(spec.world.doors)}
    w = spec.world
    goals = goal_rooms(p)
    env = make_environment("random", tuple(w.doors), 0, (), spec.assumptions)
    problem: Any = WorldProblem(spec, open_doors=env.initial())
    clock = _SolveClock(problem)
    ctl = Controller(problem)
    laps: list[dict] = []
    steady: list[tuple[float, bool]] = []
    nxt, run_cpu = 0, 0.0
    for k in range(MAX_STEPS):
        if ctl.finished or (len(laps) >= LAPS[-1] and len(steady) >= window):
            break
        x = frozenset(open_atom(d) for d in env.next(k))
        known, started = len(problem.cache), time.process_time()
        ctl.step(x)
        cpu = time.process_time() - started
        run_cpu += cpu
        if laps:
            steady.append((cpu, len(problem.cache) > known))
        pose: Any = ctl.play[-1][1]
        if w.room_of(pose.cell) == goals[nxt]:
            nxt = (nxt + 1) % len(goals)
            if nxt == 0:
                laps.append({"lap": len(laps) + 1, "step": len(ctl.play) - 1,
                             "solve_cpu": clock.seconds, "run_cpu": run_cpu,
                             "solves": problem.solves, "shared": problem.reused})
    out.update(finished=ctl.finished or "RUNNING", steps=len(ctl.play) - 1,
               laps=[lap for lap in laps if lap["lap"] in LAPS], solves=problem.solves,
               shared=problem.reused, solve_cpu=clock.seconds)
    out.update(_latency(steady[:window]))
    out["after_lap1"] = _latency(steady)
    return out


def _latency(steady: list[tuple[float, bool]]) -> dict:
    """p50/p99/max (ms) of the steady steps, and p99 of those that solved nothing."""
    ms = [cpu * 1000 for cpu, _ in steady]
    calm = [cpu * 1000 for cpu, solved in steady if not solved]
    return {"window": len(ms), "p50_ms": pct(ms, .5), "p99_ms": pct(ms, .99),
            "max_ms": max(ms, default=None), "p99_calm_ms": pct(calm, .99),
            "solving_steps": len(ms) - len(calm)}


def latency_ab(size: tuple[int, int, int], steps: int = 3000) -> dict:
    """Step CPU (ms) of the finite ``patrol`` and of ``patrol-forever`` on one building, the two
    controllers stepped alternately in this process (same machine phase): every step after
    step 50 that asked for no new local strategy, until the finite patrol is DONE (its
    steps) and up to ``steps`` (patrol-forever)."""
    from hrspec.controller.algorithm import Controller
    from hrspec.controller.environments import make_environment
    from hrspec.world import open_atom
    from hrspec.world.generate import building_spec
    from hrspec.world.problem import WorldProblem

    runs: dict[str, tuple[Any, Any, Any, list[float]]] = {}
    for mission in ("patrol", MISSION):
        spec = building_spec(BuildingParams(*size, mission=mission))
        env = make_environment("random", tuple(spec.world.doors), 0, (), spec.assumptions)
        problem: Any = WorldProblem(spec, open_doors=env.initial())
        runs[mission] = (problem, Controller(problem), env, [])
    for k in range(steps):
        for problem, ctl, env, ms in runs.values():
            if ctl.finished:
                continue
            x = frozenset(open_atom(d) for d in env.next(k))
            known, started = len(problem.cache), time.process_time()
            ctl.step(x)
            if k > 50 and len(problem.cache) == known:
                ms.append((time.process_time() - started) * 1000)
    return {m: {"n": len(ms), "p50_ms": pct(ms, .5), "p99_ms": pct(ms, .99),
                "finished": ctl.finished or "RUNNING"} for m, (_, ctl, _, ms) in runs.items()}


def omega_measure(p: BuildingParams) -> dict:
    """:func:`flat.solve_flat_gr1` in CPU seconds (imports and first use outside the clock)."""
    from flat import solve_flat_gr1

    solve_flat_gr1(BuildingParams(2, 2, 2, mission=MISSION))
    started = time.process_time()
    out = solve_flat_gr1(p)
    out.update(status="ok", cpu=time.process_time() - started)
    return out


# --------------------------------------------------------------------------- driver


def measure(which: str, p: BuildingParams, window: int) -> dict:
    """One method on one building, in a child process (slugs: its own children)."""
    if which == "slugs":
        return solve_flat_slugs(p, TIMEOUT["slugs"])
    if which == "omega" and not gr1_available():
        return {"status": "missing", "cpu": None}
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", which, "--size",
           f"{p.floors}x{p.rooms}x{p.cells}", "--window", str(window)]
    result = run_child(cmd, TIMEOUT[which])
    if result.get("status") == "error":  # once more: a tree edited while the child started
        result = {**run_child(cmd, TIMEOUT[which]), "first_error": result.get("error")}
    return result


def _dominates(a: tuple, b: tuple) -> bool:
    return all(x >= y for x, y in zip(a, b))


def _key(which: str, r: dict) -> float:
    """What "fastest" means for a method's result (first-lap solving for hier)."""
    if r.get("status") != "ok":
        return float("inf")
    if which == "hier":
        return r["laps"][0]["solve_cpu"] if r.get("laps") else float("inf")
    return r.get("cpu") or float("inf")


def run_row(i: int, size: tuple[int, int, int], rounds: int, window: int, failed: dict
            ) -> dict:
    """Every method on one building, ``rounds`` times, interleaved."""
    p = BuildingParams(size[0], size[1], size[2], mission=MISSION)
    row: dict = {"size": "×".join(map(str, size)), "runs": {m: [] for m in METHODS}}
    order = METHODS[i % 3:] + METHODS[:i % 3]
    for _ in range(rounds):
        for m in order:
            if m == "slugs" and slugs_dir() is None:
                continue
            if any(_dominates(size, bad) for bad in failed[m]):
                continue
            result = measure(m, p, window)
            row["runs"][m].append(result)
            if result.get("status") in ("timeout", "limit"):
                failed[m].append(size)
            print(f"{row['size']} {m}: {result.get('status')} {_brief(m, result)}",
                  file=sys.stderr, flush=True)
    for m in METHODS:
        runs = row["runs"][m]
        row[m] = min(runs, key=lambda r: _key(m, r)) if runs else None
    return row


def _brief(which: str, r: dict) -> str:
    if which == "hier" and r.get("laps"):
        return f"lap 1 solve {r['laps'][0]['solve_cpu']:.3f} s, p99 {r['p99_ms']:.3f} ms"
    return f"{r.get('cpu')}"


# --------------------------------------------------------------------------- table


def _lap(h: dict | None, n: int, key: str, spec: str = ".3f") -> str:
    for lap in (h or {}).get("laps", ()):
        if lap["lap"] == n:
            return format(lap[key], spec)
    return "—"


def _cpu(r: dict | None, which: str) -> str:
    if r is None:
        return "skip"
    if r.get("status") == "timeout":
        return f">{r.get('wall', TIMEOUT[which]):.0f} wall"
    return "—" if r.get("cpu") is None else f"{r['cpu']:.2f}"


def _ratio(h: dict | None, flat: dict | None) -> str:
    """First-lap solving / flat CPU, as ``1/N`` (``—`` against a timeout: its CPU is unknown)."""
    if not h or not h.get("laps") or not flat:
        return "—"
    lap1 = h["laps"][0]["solve_cpu"]
    if flat.get("status") != "ok" or not flat.get("cpu"):
        return "—"
    r = lap1 / flat["cpu"]
    return f"1/{1 / r:.0f}" if r < 0.5 else f"{r:.2f}"


def _ms(v: float | None) -> str:
    return "—" if v is None else f"{v:.2f}"


def table(rows: list[dict]) -> str:
    """The markdown table of the results."""
    out = ["| building | doors | lap 1: steps, solves (+shared), solve CPU s | lap 3 solve s | "
           "lap 10 solve s | steady p50 / p99 / max ms (p99 w/o new strategy; steps with one) | "
           "omega CPU s | slugs CPU s | lap 1 / omega | lap 1 / slugs |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        h, g, sl = row.get("hier"), row.get("omega"), row.get("slugs")
        if h and h.get("laps"):
            first = h["laps"][0]
            lap1 = f"{first['step']}, {first['solves']}+{first['shared']}, {first['solve_cpu']:.3f}"
            lat = (f"{_ms(h['p50_ms'])} / {_ms(h['p99_ms'])} / {_ms(h['max_ms'])} "
                   f"({_ms(h['p99_calm_ms'])}; {h['solving_steps']} of {h['window']})")
        else:
            lap1, lat = (h or {}).get("status", "skip"), "—"
        out.append(f"| {row['size']} | {(h or {}).get('doors', '—')} | {lap1} | "
                   f"{_lap(h, 3, 'solve_cpu')} | {_lap(h, 10, 'solve_cpu')} | {lat} | "
                   f"{_cpu(g, 'omega')} | {_cpu(sl, 'slugs')} | {_ratio(h, g)} | "
                   f"{_ratio(h, sl)} |")
    return "\n".join(out) + "\n"


def _size(text: str) -> tuple[int, int, int]:
    f, r, c = map(int, text.split("x"))
    return f, r, c


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="three small rows")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="rounds on the target building 6×8×5 (default 1)")
    ap.add_argument("--window", type=int, default=WINDOW, metavar="STEPS",
                    help=f"steps after lap 1 whose CPU time is sampled (default {WINDOW})")
    ap.add_argument("--sizes", metavar="FxRxC,…", help="only these buildings")
    ap.add_argument("--timeout", action="append", default=[], metavar="METHOD=SECONDS",
                    help="wall-clock limit of one method's child "
                         f"(default {', '.join(f'{m}={t:.0f}' for m, t in TIMEOUT.items())})")
    ap.add_argument("--latency-ab", metavar="FxRxC",
                    help="only compare the step CPU of patrol and patrol-forever on this "
                         "building, the two stepped alternately in one process")
    ap.add_argument("--table", metavar="JSON", help="only print the table of a results file")
    ap.add_argument("--child", choices=("hier", "omega"), help=argparse.SUPPRESS)
    ap.add_argument("--size", help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(HERE / "results_patrol_forever.json"))
    args = ap.parse_args(argv)
    if args.child:
        f, r, c = map(int, args.size.split("x"))
        p = BuildingParams(f, r, c, mission=MISSION)
        res = hier_measure(p, args.window) if args.child == "hier" else omega_measure(p)
        print(json.dumps({"status": "ok", **res}), flush=True)
        return 0
    for item in args.timeout:
        method, _, seconds = item.partition("=")
        TIMEOUT[method] = float(seconds)
    if args.table:
        print(table(json.loads(Path(args.table).read_text(encoding="utf-8"))["rows"]), end="")
        return 0
    if args.latency_ab:
        print(json.dumps(latency_ab(_size(args.latency_ab))), flush=True)
        return 0
    sizes = QUICK if args.quick else SIZES
    if args.sizes:
        sizes = [_size(s) for s in args.sizes.split(",")]
    rows: list[dict] = []
    failed: dict[str, list[tuple]] = {m: [] for m in METHODS}
    started = time.perf_counter()
    for i, size in enumerate(sizes):
        rounds = args.repeat if size == TARGET else 1
        rows.append(run_row(i, size, rounds, args.window, failed))
    text = table(rows)
    print(text, end="")
    Path(args.out).write_text(json.dumps({"rows": rows, "wall": time.perf_counter() - started},
                                         indent=1, sort_keys=True) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
