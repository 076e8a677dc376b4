"""Doors per wall: hierarchical solving against flat GR(1) as the doors of a wall multiply.

For each doors-per-wall value ``k`` of one generated building (default 6 floors × 8 rooms ×
5×5 cells, reach mission), in one run and interleaved (hier, GR(1), next ``k``), each in a
fresh child process:

* **hier** — the run of ``run_mission(env="random", seed=0)``: CPU seconds of the whole online run
  (every local solve and every step; ``time.process_time`` in the child), verdict, solves;
  the local games as ``WorldProblem`` builds them by default (``games="auto"``: marked
  where the assumption is ``G F`` of doors, else reduced, explicit where that is small;
  ``--games`` another kind); with ``--explicit`` also every local game explicit
  (``games="explicit"``, every door state a vertex), which stops at its size limit from 3
  doors per wall;
* **gr1** — the flat GR(1) game with omega over dd.cudd (``flat.solve_flat_gr1``): CPU
  seconds of building and solving, killed after ``--timeout`` seconds of wall time (the
  table then gives the CPU seconds it had used: a lower bound).

    python benchmarks/hierarchy/doors.py                      # k = 1..4, 6x8x5 reach
    python benchmarks/hierarchy/doors.py --floors 1 --doors 1,2,3 --timeout 60
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
for p in (str(ROOT), str(HERE)):
    if p not in sys.path:
        sys.path.insert(0, p)

from flat import gr1_available  # noqa: E402

from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402


def _hier(p: BuildingParams, games: str) -> dict:
    """The online run of ``run_mission(env="random", seed=0)``, with the local games built as
    ``games`` says (:class:`hrspec.world.problem.WorldProblem`)."""
    from hrspec.controller.algorithm import Controller
    from hrspec.controller.environments import make_environment
    from hrspec.world.problem import WorldProblem
    from hrspec.errors import LimitExceededError
    from hrspec.world import open_atom

    spec = building_spec(p)
    t0 = time.process_time()
    env = make_environment("random", tuple(spec.world.doors), 0, (), spec.assumptions)
    problem = WorldProblem(spec, open_doors=env.initial(), games=games)
    ctl = Controller(problem)
    steps = 0
    try:
        while not ctl.finished and steps < 3000:
            ctl.step(frozenset(open_atom(d) for d in env.next(steps)))
            steps += 1
    except LimitExceededError as exc:
        return {"status": "limit", "error": str(exc)[:200], "cpu": time.process_time() - t0}
    return {"status": "ok", "cpu": time.process_time() - t0,
            "verdict": ctl.finished or "RUNNING", "steps": steps,
            "solves": problem.solves, "shared": problem.reused,
            "doors": len(spec.world.doors)}


def _gr1(p: BuildingParams) -> dict:
    from flat import solve_flat_gr1

    t0 = time.process_time()
    out = solve_flat_gr1(p)
    out["cpu"] = time.process_time() - t0
    out["status"] = "ok"
    return out


def _child(arg: str) -> int:
    which, fields = json.loads(arg)
    p = BuildingParams(*fields)
    out = _gr1(p) if which == "gr1" else _hier(p, {"hier": "auto"}.get(which, which))
    print(json.dumps(out), flush=True)
    return 0


def _cpu_of(pid: int) -> float | None:
    """CPU seconds (user + system) of a running process, from /proc."""
    try:
        with open(f"/proc/{pid}/stat") as fh:
            fields = fh.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError):
        return None


def run(which: str, p: BuildingParams, timeout: float) -> dict:
    """One child; a child killed at ``timeout`` wall seconds reports the CPU seconds it had
    used (``cpu_at_kill``)."""
    fields = [p.floors, p.rooms, p.cells, p.doors_per_wall, p.seed, p.mission, p.doors]
    cmd = [sys.executable, str(Path(__file__).resolve()), "--child", json.dumps([which, fields])]
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONHASHSEED": "0"})
    cpu = None
    while True:
        try:
            stdout, stderr = proc.communicate(timeout=0.5)
            break
        except subprocess.TimeoutExpired:
            cpu = _cpu_of(proc.pid)
            if time.perf_counter() - start > timeout:
                proc.kill()
                proc.communicate()
                return {"status": "timeout", "wall": time.perf_counter() - start,
                        "cpu_at_kill": cpu}
    lines = [ln for ln in stdout.splitlines() if ln.startswith("{")]
    out = json.loads(lines[-1]) if lines else {"status": "error",
                                               "error": (stderr.strip().splitlines() or ["?"])[-1]}
    out["wall"] = time.perf_counter() - start
    return out


def _cpu(res: dict) -> str:
    if res.get("status") == "timeout" and res.get("cpu_at_kill") is not None:
        return f"> {res['cpu_at_kill']:.0f} (killed after {res['wall']:.0f} s wall)"
    if res.get("status") != "ok":
        return f"{res.get('status')} ({res.get('wall', 0):.0f} s wall)"
    return f"{res['cpu']:.2f}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--floors", type=int, default=6)
    ap.add_argument("--rooms", type=int, default=8)
    ap.add_argument("--cells", type=int, default=5)
    ap.add_argument("--mission", default="reach")
    ap.add_argument("--doors", default="1,2,3,4", help="doors-per-wall values (comma list)")
    ap.add_argument("--timeout", type=float, default=900, help="wall seconds per child")
    ap.add_argument("--explicit", action="store_true", help="also the explicit local games")
    ap.add_argument("--games", default="auto", choices=("auto", "reduced", "marked"),
                    help="how the hier run builds its local games (default auto)")
    ap.add_argument("--no-gr1", action="store_true")
    ap.add_argument("--json", metavar="OUT")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return _child(args.child)
    ks = [int(k) for k in args.doors.split(",")]
    gr1 = gr1_available() and not args.no_gr1
    rows = []
    print("| doors/wall | doors | hier verdict (solves+shared) | hier CPU s | "
          + ("explicit CPU s | " if args.explicit else "")
          + "GR(1) CPU s | hier / GR(1) | hier / hier(k=1) |")
    print("|---|---|---|---|" + ("---|" if args.explicit else "") + "---|---|---|")
    base = None
    for k in ks:
        p = BuildingParams(args.floors, args.rooms, args.cells, doors_per_wall=k,
                           mission=args.mission)
        h = run("hier" if args.games == "auto" else args.games, p, args.timeout)
        e = run("explicit", p, args.timeout) if args.explicit else None
        g = run("gr1", p, args.timeout) if gr1 else {"status": "missing"}
        rows.append({"k": k, "hier": h, "explicit": e, "gr1": g})
        ok = h.get("status") == "ok"
        if ok and base is None:
            base = h["cpu"]
        ratio = (f"1/{g['cpu'] / h['cpu']:.0f}" if ok and g.get("status") == "ok" else
                 f"< 1/{g['cpu_at_kill'] / h['cpu']:.0f}"
                 if ok and g.get("status") == "timeout" and g.get("cpu_at_kill") else "")
        print(f"| {k} | {h.get('doors', '')} | {h.get('verdict', '')} "
              f"({h.get('solves', '')}+{h.get('shared', '')}) | {_cpu(h)} | "
              + (f"{_cpu(e)} | " if e is not None else "")
              + f"{_cpu(g)} | {ratio} | "
              + (f"{h['cpu'] / base:.1f}" if ok and base else "") + " |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
