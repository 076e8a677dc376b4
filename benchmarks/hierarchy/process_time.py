"""End-to-end CPU time of ``hrspec run`` on a generated building, against its solving time.

Each repetition runs, interleaved, fresh child processes of:

* ``python -c pass`` (the interpreter alone);
* ``python -c "import <module>"`` for the import stages of a run (the CLI parser, the
  controller, the translators, ``dd``);
* ``python -m hrspec run FILE`` (the whole process: start, imports, parse, world, solves,
  steps, monitors);
* the same run in a wrapper that adds up the CPU seconds of every local solve
  (``WorldProblem.strategy``; its imports are not part of the figure).

CPU seconds are the child's user + system time (``RUSAGE_CHILDREN``); the table shows the
median over the repetitions and the ratio process / solving::

    python benchmarks/hierarchy/process_time.py --floors 6 --rooms 8 --cells 5 --repeat 5
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

STAGES = {
    "interpreter": "pass",
    "import hrspec.cli (parser)": "import hrspec.cli; hrspec.cli.build_parser()",
    "import dd": "import dd",
    "import hrspec.controller.run": "import hrspec.controller.run",
}

WRAPPER = """
import sys, time, json
from hrspec.controller.world_problem import WorldProblem
total = [0.0]
strategy = WorldProblem.strategy
def timed(self, *a, **k):
    t = time.process_time()
    try:
        return strategy(self, *a, **k)
    finally:
        total[0] += time.process_time() - t
WorldProblem.strategy = timed
from hrspec.cli import main
import io, contextlib
with contextlib.redirect_stdout(io.StringIO()):
    main(["run", sys.argv[1]])
print(json.dumps({"solve_cpu": total[0]}))
"""


def child_cpu(cmd: list[str]) -> tuple[float, str]:
    """``(CPU seconds, stdout)`` of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), done.stdout


def measure(spec: str, repeat: int) -> dict:
    """Median CPU seconds of every stage, the whole run and its solving."""
    py = sys.executable
    samples: dict[str, list[float]] = {k: [] for k in (*STAGES, "hrspec run", "solving")}
    for _ in range(repeat):
        for name, code in STAGES.items():
            samples[name].append(child_cpu([py, "-c", code])[0])
        samples["hrspec run"].append(child_cpu([py, "-m", "hrspec", "run", spec])[0])
        _, out = child_cpu([py, "-c", WRAPPER, spec])
        samples["solving"].append(json.loads(out.strip().splitlines()[-1])["solve_cpu"])
    return {k: {"median": statistics.median(v), "runs": v} for k, v in samples.items()}


def table(result: dict) -> str:
    run, solve = result["hrspec run"]["median"], result["solving"]["median"]
    lines = ["| stage | CPU s (median) |", "|---|---|"]
    lines += [f"| {k} | {v['median']:.3f} |" for k, v in result.items()]
    lines.append(f"| **process / solving** | **{run / solve:.1f}×** |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--floors", type=int, default=6)
    ap.add_argument("--rooms", type=int, default=8)
    ap.add_argument("--cells", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", metavar="OUT", help="also write the samples as JSON")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        spec = str(Path(tmp) / "building.hrs")
        subprocess.run([sys.executable, "-m", "hrspec", "generate", "building", "--floors",
                        str(args.floors), "--rooms", str(args.rooms), "--cells", str(args.cells),
                        "-O", spec], check=True, cwd=ROOT)
        result = measure(spec, args.repeat)
    print(table(result), end="")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
