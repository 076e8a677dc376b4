"""Infinite top tasks: steps per second, laps and lassos of ``hrspec run`` on patrol-forever
buildings (``hrspec generate building --mission patrol-forever``: the top task is
``task building (ltl): G F at(f1) & … & G F at(fF)``).

Per building and environment, one :func:`hrspec.controller.run.run_mission` of ``--steps``
steps (the whole run: solving, stepping, the theorem monitors, the laps and the lasso check),
measured in CPU seconds (``time.process_time``); with the lasso watch on and off, interleaved
(on, off, on, off, …, ``--repeat`` rounds), the fastest round of each kept, and their ratio::

    python benchmarks/infinite/bench_laps.py                 # 2x4x3, 4x6x4, 6x8x5, 2000 steps
    python benchmarks/infinite/bench_laps.py --quick         # 2x4x3 only, 300 steps
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hrspec.controller import laps as laps_module  # noqa: E402
from hrspec.controller.run import run_mission  # noqa: E402
from hrspec.world import load_spec  # noqa: E402
from hrspec.world.generate import BuildingParams, generate_building  # noqa: E402

SIZES = ((2, 4, 3), (4, 6, 4), (6, 8, 5))


def _run(spec, env: str, steps: int, watch: bool):
    observe = laps_module.LassoWatch.observe
    if not watch:
        laps_module.LassoWatch.observe = lambda self, controller, environment: None  # type: ignore[method-assign]
    try:
        start = time.process_time()
        result = run_mission(spec, env=env, steps=steps)
        return time.process_time() - start, result
    finally:
        laps_module.LassoWatch.observe = observe  # type: ignore[method-assign]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    sizes, steps = (SIZES[:1], 300) if args.quick else (SIZES, args.steps)
    print(f"{'building':>9} {'env':>10} {'steps':>6} {'CPU s':>7} {'steps/s':>8} {'laps':>5} "
          f"{'last':>6} {'lasso (start, period)':>22} {'watch/no watch':>15} {'monitors':>9}")
    for floors, rooms, cells in sizes:
        text = generate_building(BuildingParams(floors, rooms, cells, mission="patrol-forever"))
        spec = load_spec(text, "bench.hrs")
        for env in ("random", "admissible"):
            best = {True: float("inf"), False: float("inf")}
            result = None
            for _ in range(args.repeat):
                for watch in (True, False):
                    seconds, r = _run(spec, env, steps, watch)
                    best[watch] = min(best[watch], seconds)
                    if watch:
                        result = r
            assert result is not None and result.laps is not None
            laps = result.laps
            lasso = ("-" if laps.lasso is None else
                     f"{laps.lasso.start}, {laps.lasso.period}")
            print(f"{floors}x{rooms}x{cells:<5} {env:>10} {result.steps:>6} {best[True]:>7.2f} "
                  f"{result.steps / best[True]:>8.0f} {laps.count:>5} {str(laps.last):>6} "
                  f"{lasso:>22} {best[True] / best[False]:>15.2f} "
                  f"{'ok' if result.monitors.ok else 'FAILED':>9}")


if __name__ == "__main__":
    main()
