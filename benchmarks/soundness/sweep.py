"""Soundness sweep (issue 14): many runs over random worlds, judged independently of the code.

Worlds, tasks and assumptions come from ``tests/controller/random_worlds.py`` (its plain
generator, seeded by ``random.Random``): 1-2 floors, 2-4 rooms each, tasks at every layer
(reach, avoid, ordered visits, door- and item-conditioned), per-door liveness or recovery
assumptions and sometimes a joint ``G F (open(d1) & open(d2))``. Each world is run against
every environment kind (``random``, ``admissible``, the scripted ``adversary`` that closes a
door whenever the robot stands next to it, within the assumption, and the scripted ``stingy``
that opens each door as rarely as its assumption allows) × env seeds, and once
against ``spiteful`` (every door shut: it breaks the assumptions), × ``--replan`` off/on ×
semantics ``whole``/``prefix``. A run is classified by its verdict (DONE, STUCK with
its cause, RUNNING at the step limit), its monitors line, the independent checker of
``random_worlds.check_tasks`` (finished local plays' inside parts and, at DONE, every current
play against the tasks by the direct LTLf semantics) and whether the environment broke a
recovery assumption ``G (!open(d) -> X open(d))`` on the play.

The issue's target: 0 monitor failures, and 0 runs in which an assumption-satisfying
environment meets a realizable mission and the play neither ends DONE nor STUCK with a reason
(here: RUNNING at the step limit against any kind but ``spiteful``; a RUNNING
run never met an unrealizable local game, which would have made it STUCK).

    python benchmarks/soundness/sweep.py [--quick] [--worlds N] [--seeds S] [--steps K]
                                         [--json OUT]

CPU time is ``time.process_time`` per run (the adversary's time includes its reruns). Run it on
one core; the default (280 worlds x (4 kinds x 2 seeds + 1) x 4 = 10,080 runs) takes a few
minutes.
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
from tests.controller.random_worlds import (  # noqa: E402
    ENV_KINDS, assumption_broken, check_tasks, geometry_of_plan, random_world, run_env)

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
    verdict = result.verdict.removeprefix("verdict: ")
    kind = verdict.split(" (", 1)[0]
    stuck = result.controller.stuck_at
    cause = stuck[3] if kind == "STUCK" and stuck is not None and len(stuck) > 3 else None
    if kind == "STUCK" and not verdict.rstrip(")").split(": ", 1)[-1].strip():
        kind = "STUCK-without-reason"
    play = result.controller.play
    violations = check_tasks(spec, play, result.verdict, semantics=semantics,
                             geometry=geometry_of_plan(plan))
    row.update(verdict=kind, detail=verdict if kind != "DONE" else "", cause=cause,
               steps=result.steps,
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


def sweep(worlds: int, seeds: int, steps: int, first_world: int = 0,
          progress: bool = True) -> list[dict]:
    rows = []
    t0 = time.process_time()
    for w in range(first_world, first_world + worlds):
        plan = random_world(random.Random(w))
        spec = load_spec(plan.text, f"world{w}.hrs")
        for env in KINDS:
            for seed in range(seeds if env != "spiteful" else 1):
                for replan in (False, True):
                    for semantics in SEMANTICS:
                        row = run_one(plan, spec, env, seed, replan, semantics, steps)
                        row["world"] = w
                        rows.append(row)
        if progress and (w + 1 - first_world) % 20 == 0:
            bad = sum(1 for r in rows if problems(r))
            print(f"  {w + 1 - first_world}/{worlds} worlds, {len(rows)} runs, {bad} with a "
                  f"problem, {time.process_time() - t0:.0f} s CPU", file=sys.stderr, flush=True)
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
    ap.add_argument("--steps", type=int, default=300, help="step limit per run (default 300)")
    ap.add_argument("--json", metavar="OUT", default=None,
                    help="write summary and every run with a problem as JSON "
                         "(default benchmarks/soundness/sweep.json; quick: sweep_quick.json)")
    args = ap.parse_args(argv)
    if args.worlds is None:
        args.worlds = 20 if args.quick else 280
    if args.seeds is None:
        args.seeds = 1 if args.quick else 2
    out = Path(args.json) if args.json else HERE / ("sweep_quick.json" if args.quick
                                                    else "sweep.json")
    commit = _commit()
    started = time.process_time()
    rows = sweep(args.worlds, args.seeds, args.steps, args.first_world)
    text = table(rows)
    print(f"soundness sweep at {commit}: {args.worlds} worlds (from {args.first_world}) x "
          f"({len(ENV_KINDS)} env kinds x {args.seeds} seeds + spiteful x 1 seed) x replan "
          f"off/on x whole/prefix = {len(rows)} runs, {args.steps} steps each")
    print(text)
    summary = {
        "commit": commit, "worlds": args.worlds, "first_world": args.first_world,
        "seeds": args.seeds, "steps": args.steps, "runs": len(rows),
        "cpu_seconds": time.process_time() - started, "table": text,
        "counts": collections.Counter(f"{r['env']}/{r['semantics']}/{r['verdict']}"
                                      + (f"/{r['cause']}" if r.get("cause") else "")
                                      for r in rows),
        "problems": [dict(r, problems=problems(r)) for r in rows if problems(r)],
    }
    out.write_text(json.dumps(summary, indent=1, sort_keys=True) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
