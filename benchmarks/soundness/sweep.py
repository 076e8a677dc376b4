"""Soundness sweep (issue 14): many runs over random worlds, judged independently of the code.

Worlds, tasks and assumptions come from ``tests/worlds.py`` (its plain
generator, seeded by ``random.Random``): 1-2 floors, 2-4 rooms each, tasks at every layer
(reach, avoid, ordered visits, door- and item-conditioned), per-door liveness or recovery
assumptions and sometimes a joint ``G F (open(d1) & open(d2))``; then a fixed sample of
``hrspec generate building`` buildings (1-3 floors, 2-4 rooms of 2-3 cells, reach and patrol
missions, ``G F open(d)`` for every door: the family of issue 14's livelock); then worlds made
for ``--replan`` (``worlds.replan_world``: two ways out of the start room, one of them
unrealizable for the room game). Each is run against
every environment kind (``random``, ``admissible``, the scripted ``adversary`` that closes a
door whenever the robot stands next to it, within the assumption, and the scripted ``stingy``
that opens each door as rarely as its assumption allows) × env seeds, and once
against ``spiteful`` (every door shut: it breaks the assumptions), × ``--replan`` off/on ×
semantics ``whole``/``prefix``. A run is classified by its verdict (DONE, STUCK with
its cause, RUNNING at the step limit), its monitors line, the independent checker of
``worlds.check_tasks`` (finished local plays' inside parts and, at DONE, every current
play against the tasks by the direct LTLf semantics) and whether the environment broke a
recovery assumption ``G (!open(d) -> X open(d))`` on the play.

The issue's target: 0 monitor failures, and 0 runs in which an assumption-satisfying
environment meets a realizable mission and the play neither ends DONE nor STUCK with a reason
(here: RUNNING at the step limit against any kind but ``spiteful``; a RUNNING
run never met an unrealizable local game, which would have made it STUCK).

    python benchmarks/soundness/sweep.py [--quick] [--worlds N] [--buildings B]
                                         [--replan-worlds W] [--seeds S] [--steps K] [--json OUT]

CPU time is ``time.process_time`` per run (the adversary's time includes its reruns). Run it on
one core; the default ((280 worlds + 40 buildings + 60 replan worlds) x (4 kinds x 2 seeds +
1) x 4 = 13,680 runs) takes about ten minutes.
"""

from __future__ import annotations

import argparse
import collections
import json
import random
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hrspec.world import load_spec  # noqa: E402
from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402
from tests.worlds import (  # noqa: E402
    ENV_KINDS, assumption_broken, check_tasks, geometry_of_plan, plan_of_spec, random_world,
    replan_world, run_env)

SEMANTICS = ("whole", "prefix")
#: The kinds that satisfy the assumptions, and ``spiteful`` (every door shut for good), which
#: breaks them: soundness (monitors, finished local plays) must hold against it too, but it may
#: leave a run RUNNING, and breaking a recovery assumption is what it is for.
KINDS = ENV_KINDS + ("spiteful",)


def run_one(plan, spec, env: str, seed: int, replan: bool, semantics: str, steps: int) -> dict:
    """One run, classified."""
    started = time.process_time()
    error = None
    try:
        result = run_env(spec, plan, env, seed=seed, steps=steps, replan=replan,
                         semantics=semantics)
    except Exception as exc:  # a crash is a result of the sweep, not the end of it
        error = f"{type(exc).__name__}: {exc}"
        result = None
    cpu = time.process_time() - started
    row = {"env": env, "seed": seed, "replan": replan, "semantics": semantics, "cpu": cpu}
    if result is None:
        row.update(verdict="ERROR", cause=None, steps=0, monitors=error, checker=[], env_broke=None)
        return row
    verdict = result.verdict_line.removeprefix("verdict: ")
    kind = verdict.split(" (", 1)[0]
    stuck = result.controller.stuck_at
    cause = stuck[3] if kind == "STUCK" and stuck is not None and len(stuck) > 3 else None
    if kind == "STUCK" and not verdict.rstrip(")").split(": ", 1)[-1].strip():
        kind = "STUCK-without-reason"
    play = result.controller.play
    violations = check_tasks(spec, play, result.verdict_line, semantics=semantics,
                             geometry=geometry_of_plan(plan))
    row.update(verdict=kind, detail=verdict if kind != "DONE" else "", cause=cause,
               steps=result.steps, replans=getattr(result.controller, "replans", 0),
               monitors="ok" if result.monitors.ok else result.monitors.line(),
               checker=[str(v) for v in violations],
               env_broke=assumption_broken(plan, play))
    return row


def problems(row: dict) -> list[str]:
    """The guarantees of issue 14 that a run breaks."""
    out = []
    if row["verdict"] == "ERROR":
        out.append("error")
    if row["monitors"] != "ok" and row["verdict"] != "ERROR":
        out.append("monitor")
    if row["checker"]:
        out.append("checker")
    if row["env_broke"] and row["env"] in ENV_KINDS:
        out.append("env-broke-assumption")
    if row["verdict"] not in ("DONE", "STUCK", "ERROR") and row["env"] in ENV_KINDS:
        out.append("neither-done-nor-stuck")
    return out


def buildings(n: int) -> list[BuildingParams]:
    """``n`` generated buildings (``hrspec generate building``), the same ones every time:
    1-3 floors, 2-4 rooms of 2-3 cells a side, both door layouts, reach and patrol missions,
    door seeds 0-2 (the family of issue 14's livelock)."""
    grid = [BuildingParams(f, r, c, seed=s, mission=m, doors=d)
            for f in (1, 2, 3) for r in (2, 3, 4) for c in (2, 3) for d in ("adjacent", "serpentine")
            for m in ("reach", "patrol") for s in (0, 1, 2)]
    return random.Random(14).sample(grid, min(n, len(grid)))


def _runs(plan, spec, seeds: int, steps: int, tag: dict) -> list[dict]:
    rows = []
    for env in KINDS:
        for seed in range(seeds if env != "spiteful" else 1):
            for replan in (False, True):
                for semantics in SEMANTICS:
                    row = run_one(plan, spec, env, seed, replan, semantics, steps)
                    row.update(tag)
                    rows.append(row)
    return rows


def sweep(worlds: int, seeds: int, steps: int, first_world: int = 0, n_buildings: int = 0,
          n_replan: int = 0, progress: bool = True) -> list[dict]:
    """The rows of every run: ``worlds`` random worlds from ``first_world`` on, then
    ``n_buildings`` generated buildings (with ``2 * steps`` steps: they are larger), then
    ``n_replan`` worlds made for ``--replan``."""
    rows = []
    t0 = time.process_time()

    def report(done: int, total: int, what: str) -> None:
        if progress and (done % 20 == 0 or done == total):
            bad = sum(1 for r in rows if problems(r))
            print(f"  {done}/{total} {what}, {len(rows)} runs, {bad} with a problem, "
                  f"{time.process_time() - t0:.0f} s CPU", file=sys.stderr, flush=True)

    for i, w in enumerate(range(first_world, first_world + worlds), 1):
        plan = random_world(random.Random(w))
        spec = load_spec(plan.text, f"world{w}.hrs")
        rows += _runs(plan, spec, seeds, steps, {"world": w})
        report(i, worlds, "worlds")
    for i, params in enumerate(buildings(n_buildings), 1):
        spec = building_spec(params)
        rows += _runs(plan_of_spec(spec), spec, seeds, 2 * steps, {"building": params.name})
        report(i, n_buildings, "buildings")
    for i in range(1, n_replan + 1):
        plan = replan_world(random.Random(i - 1))
        spec = load_spec(plan.text, f"replan{i - 1}.hrs")
        rows += _runs(plan, spec, seeds, steps, {"replan_world": i - 1})
        report(i, n_replan, "replan worlds")
    return rows


def table(rows: list[dict]) -> str:
    """Markdown tables: verdicts by env kind and semantics; problems; CPU time."""
    lines = []
    groups = collections.OrderedDict()
    for env in KINDS:
        for sem in SEMANTICS:
            groups[(env, sem)] = [r for r in rows if r["env"] == env and r["semantics"] == sem]
    verdicts = ["DONE", "STUCK unrealizable", "STUCK environment", "STUCK system",
                "STUCK (other)", "RUNNING", "other verdict", "ERROR"]

    def vkey(r):
        if r["verdict"] == "STUCK":
            return f"STUCK {r['cause']}" if r["cause"] in ("unrealizable", "environment",
                                                            "system") else "STUCK (other)"
        return r["verdict"] if r["verdict"] in verdicts else "other verdict"

    lines.append("| env | semantics | runs | " + " | ".join(verdicts) + " | monitors ok | "
                 "monitors FAILED | checker disagrees | env broke assumption |")
    lines.append("|---|---|---:|" + "---:|" * (len(verdicts) + 4))
    for (env, sem), rs in list(groups.items()) + [(("all", ""), rows)]:
        c = collections.Counter(vkey(r) for r in rs)
        mon_ok = sum(1 for r in rs if r["monitors"] == "ok")
        lines.append(f"| {env} | {sem} | {len(rs)} | "
                     + " | ".join(str(c.get(v, 0)) for v in verdicts)
                     + f" | {mon_ok} | {len(rs) - mon_ok} | "
                     f"{sum(1 for r in rs if r['checker'])} | "
                     f"{sum(1 for r in rs if r['env_broke'])} |")
    theorems = collections.Counter()
    for r in rows:
        if r["monitors"] != "ok" and r["verdict"] != "ERROR":
            theorems[r["monitors"].split("(", 1)[1].split(",", 1)[0]] += 1
    if theorems:
        lines.append("")
        lines.append("Monitor failures by theorem: " + ", ".join(
            f"{t} {n}" for t, n in theorems.most_common()))
    others = collections.Counter(r["detail"][:80] for r in rows if vkey(r) == "other verdict")
    if others:
        lines.append("")
        lines.append("Other verdicts: " + "; ".join(f"{n} × `{v}`" for v, n in others.most_common(5)))
    kinds = collections.Counter(p for r in rows for p in problems(r))
    lines.append("")
    lines.append(f"Runs with a problem: {sum(1 for r in rows if problems(r))} of {len(rows)}"
                 + ("" if not kinds else " (" + ", ".join(f"{k} {n}" for k, n in
                                                          kinds.most_common()) + ")"))
    replanned = [r for r in rows if r.get("replans")]
    lines.append(f"Runs in which --replan chose another target: {len(replanned)} "
                 f"({sum(1 for r in replanned if r['verdict'] == 'DONE')} of them DONE)")
    cpu = sorted(r["cpu"] for r in rows)
    if cpu:
        lines.append(f"CPU per run: median {cpu[len(cpu) // 2] * 1000:.0f} ms, "
                     f"p99 {cpu[min(len(cpu) - 1, int(len(cpu) * .99))] * 1000:.0f} ms, "
                     f"max {cpu[-1]:.2f} s, total {sum(cpu):.0f} s")
    return "\n".join(lines)


def _commit() -> str:
    try:
        out = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"],
                             capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--",
                                "hrspec"], capture_output=True, text=True).stdout.strip()
        return out + ("+dirty hrspec/" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="soundness sweep over random worlds (issue 14)")
    ap.add_argument("--quick", action="store_true", help="20 worlds x 1 seed (400 runs) unless "
                    "--worlds/--seeds say otherwise; output sweep_quick.json")
    ap.add_argument("--worlds", type=int, default=None, help="number of worlds (default 280; "
                    "quick: 20)")
    ap.add_argument("--first-world", type=int, default=0, help="first world seed (default 0)")
    ap.add_argument("--seeds", type=int, default=None,
                    help="env seeds per world and kind (default 2; quick: 1)")
    ap.add_argument("--buildings", type=int, default=None,
                    help="generated buildings after the worlds (default 40; quick: 4)")
    ap.add_argument("--replan-worlds", type=int, default=None,
                    help="worlds made for --replan after the buildings (default 60; quick: 6)")
    ap.add_argument("--steps", type=int, default=300,
                    help="step limit per run (default 300; buildings: twice as many)")
    ap.add_argument("--json", metavar="OUT", default=None,
                    help="write summary and every run with a problem as JSON "
                         "(default benchmarks/soundness/sweep.json; quick: sweep_quick.json)")
    args = ap.parse_args(argv)
    if args.worlds is None:
        args.worlds = 20 if args.quick else 280
    if args.seeds is None:
        args.seeds = 1 if args.quick else 2
    if args.buildings is None:
        args.buildings = 4 if args.quick else 40
    if args.replan_worlds is None:
        args.replan_worlds = 6 if args.quick else 60
    out = Path(args.json) if args.json else HERE / ("sweep_quick.json" if args.quick
                                                    else "sweep.json")
    commit = _commit()
    started = time.process_time()
    rows = sweep(args.worlds, args.seeds, args.steps, args.first_world, args.buildings,
                 args.replan_worlds)
    print(f"soundness sweep at {commit}: ({args.worlds} random worlds from {args.first_world} "
          f"+ {args.buildings} generated buildings + {args.replan_worlds} replan worlds) x "
          f"({len(ENV_KINDS)} env kinds x {args.seeds} seeds + spiteful x 1 seed) x replan "
          f"off/on x whole/prefix = {len(rows)} runs, {args.steps} steps each "
          f"({2 * args.steps} in buildings)")
    families = {"random worlds": [r for r in rows if "world" in r],
                "generated buildings": [r for r in rows if "building" in r],
                "replan worlds": [r for r in rows if "replan_world" in r]}
    text = table(rows)
    print(text)
    for name, part in families.items():
        if part and len(part) < len(rows):
            print(f"\n{name[0].upper() + name[1:]} only:\n" + table(part))
    summary = {
        "commit": commit, "worlds": args.worlds, "first_world": args.first_world,
        "seeds": args.seeds, "steps": args.steps, "buildings": args.buildings, "runs": len(rows),
        "cpu_seconds": time.process_time() - started, "table": text,
        "replan_worlds": args.replan_worlds,
        "tables": {name: table(part) for name, part in families.items() if part},
        "counts": collections.Counter(("building/" if "building" in r else
                                       "replan/" if "replan_world" in r else "world/")
                                      + f"{r['env']}/{r['semantics']}/{r['verdict']}"
                                      + (f"/{r['cause']}" if r.get("cause") else "")
                                      for r in rows),
        "problems": [dict(r, problems=problems(r)) for r in rows if problems(r)],
    }
    out.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
