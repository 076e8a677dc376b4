"""Step latency at 12 floors against 1 floor, measured side by side (issue 7's p50 target).

The grid of ``bench_hierarchy.py`` measures each building in its own child process, minutes
apart; this machine's speed drifts by up to 2x in that time, which is the size of the effect
the target asks about (a step costs 0.05-0.1 ms). Here each pair (R rooms, C cells, mission)
is measured in one child process, the two buildings alternating seed by seed over several
rounds, so that both see the same machine: every step of warm replays (strategies solved,
:func:`bench_hierarchy._warm_steps`) of the missions with env seeds 0..4.

    python benchmarks/hierarchy/latency.py [--rounds 3] [--json OUT]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
for p in (str(ROOT), str(HERE)):
    if p not in sys.path:
        sys.path.insert(0, p)

from bench_hierarchy import LATENCY_SEEDS, _warm_steps, pct  # noqa: E402
from flat import TIMEOUT, run_child  # noqa: E402

from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402

PAIRS = [(2, 2), (2, 5), (4, 3)]
FLOORS = (1, 12)


def measure(rooms: int, cells: int, mission: str, rounds: int) -> dict:
    """Warm step times (ms) of the 1-floor and 12-floor buildings, interleaved."""
    specs = {f: building_spec(BuildingParams(f, rooms, cells, mission=mission)) for f in FLOORS}
    samples: dict[int, list[float]] = {f: [] for f in FLOORS}
    for _ in range(rounds):
        for seed in range(LATENCY_SEEDS):
            for f in FLOORS:
                samples[f] += _warm_steps(specs[f], seed)
    out = {"rooms": rooms, "cells_side": cells, "mission": mission, "status": "ok"}
    for f in FLOORS:
        out[f"n_{f}"] = len(samples[f])
        out[f"p50_{f}"] = pct(samples[f], .5)
        out[f"p99_{f}"] = pct(samples[f], .99)
    out["ratio"] = out["p50_12"] / out["p50_1"]
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description="step latency, 12 floors vs 1 floor, side by side")
    ap.add_argument("--rounds", type=int, default=3, help="rounds over the seeds (default 3)")
    ap.add_argument("--json", metavar="OUT", help="also write the results as JSON")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        r, c, mission = json.loads(args.child)
        print(json.dumps(measure(r, c, mission, args.rounds)), flush=True)
        return 0
    print("| R×C | mission | steps 1 floor | steps 12 floors | p50 ms 1 floor | p50 ms 12 floors "
          "| ratio | p99 ms 1 / 12 |")
    print("|---|---|---|---|---|---|---|---|")
    results = []
    for mission in ("reach", "patrol"):
        for r, c in PAIRS:
            res = run_child([sys.executable, str(Path(__file__).resolve()), "--rounds",
                             str(args.rounds), "--child", json.dumps([r, c, mission])], TIMEOUT)
            results.append(res)
            if res.get("status") != "ok":
                print(f"| {r}×{c} | {mission} | {res.get('status')} | | | | | |")
                continue
            print(f"| {r}×{c} | {mission} | {res['n_1']} | {res['n_12']} | {res['p50_1']:.3f} | "
                  f"{res['p50_12']:.3f} | {res['ratio']:.2f} | {res['p99_1']:.2f} / "
                  f"{res['p99_12']:.2f} |", flush=True)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1), encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
