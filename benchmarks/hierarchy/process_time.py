"""End-to-end CPU time of ``hrspec run`` on a generated building, against its solving time.

Each repetition runs, interleaved, fresh child processes of:

* ``python -c pass`` (the interpreter alone);
* ``python -c "import <module>"`` for the import stages of a run (the CLI parser with every
  command, ``dd`` as hrspec imports it, the controller);
* ``python -m hrspec run FILE`` (the whole process: start, imports, parse, world, solves,
  steps, monitors);
* the same run in a wrapper that adds up the CPU seconds of every local solve
  (``WorldProblem.strategy``; its imports are not part of the figure).

CPU seconds are the child's user + system time (``RUSAGE_CHILDREN``); the table shows the
median over the repetitions and the ratio process / solving.  The children may write and use
bytecode caches (``PYTHONDONTWRITEBYTECODE`` removed, one warm-up run per tree first), as an
installed package has them; without caches every changed module is compiled in every run. ``--tree NAME=DIR`` (repeatable)
measures the source trees ``DIR`` (``PYTHONPATH``) side by side, interleaved — e.g. two ``git
archive`` exports before and after a change::

    python benchmarks/hierarchy/process_time.py --floors 6 --rooms 8 --cells 5 --repeat 5
    python benchmarks/hierarchy/process_time.py --tree before=/tmp/a --tree after=/tmp/b
"""

from __future__ import annotations

import argparse
import json
import os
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
    "import dd (through hrspec.automata.bdd)": "import hrspec.automata.bdd",
    "import hrspec.controller.run": "import hrspec.controller.run",
}

WRAPPER = """
import sys, time, json
from hrspec.world.problem import WorldProblem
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


def child_cpu(cmd: list[str], tree: Path = ROOT) -> tuple[float, str]:
    """``(CPU seconds, stdout)`` of one child process importing hrspec from ``tree``; the
    child may write and use bytecode caches, as an installed package has them."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=tree, check=True, env=env)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), done.stdout


def measure(spec: str, repeat: int, trees: dict[str, Path]) -> dict:
    """Per tree, the median CPU seconds of every stage, the whole run and its solving."""
    py = sys.executable
    names = (*STAGES, "hrspec run", "solving")
    samples = {t: {k: [] for k in names} for t in trees}
    for tree in trees.values():  # warm-up: bytecode caches, file system caches
        child_cpu([py, "-m", "hrspec", "run", spec], tree)
    for _ in range(repeat):
        for t, tree in trees.items():
            for name, code in STAGES.items():
                samples[t][name].append(child_cpu([py, "-c", code], tree)[0])
            samples[t]["hrspec run"].append(child_cpu([py, "-m", "hrspec", "run", spec], tree)[0])
            _, out = child_cpu([py, "-c", WRAPPER, spec], tree)
            samples[t]["solving"].append(json.loads(out.strip().splitlines()[-1])["solve_cpu"])
    return {t: {k: {"median": statistics.median(v), "runs": v} for k, v in per.items()}
            for t, per in samples.items()}


def table(result: dict) -> str:
    trees = list(result)
    lines = ["| stage | " + " | ".join(f"{t} CPU s" for t in trees) + " |",
             "|---|" + "---|" * len(trees)]
    for k in next(iter(result.values())):
        lines.append(f"| {k} | " + " | ".join(f"{result[t][k]['median']:.3f}" for t in trees)
                     + " |")
    ratios = [result[t]["hrspec run"]["median"] / result[t]["solving"]["median"] for t in trees]
    lines.append("| **process / solving** | " + " | ".join(f"**{r:.1f}×**" for r in ratios)
                 + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--floors", type=int, default=6)
    ap.add_argument("--rooms", type=int, default=8)
    ap.add_argument("--cells", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--tree", action="append", metavar="NAME=DIR",
                    help="a source tree to measure (default: this checkout)")
    ap.add_argument("--json", metavar="OUT", help="also write the samples as JSON")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        spec = str(Path(tmp) / "building.hrs")
        subprocess.run([sys.executable, "-m", "hrspec", "generate", "building", "--floors",
                        str(args.floors), "--rooms", str(args.rooms), "--cells", str(args.cells),
                        "-O", spec], check=True, cwd=ROOT, stderr=subprocess.DEVNULL)
        trees = dict((t.split("=", 1)[0], Path(t.split("=", 1)[1])) for t in args.tree or ())
        result = measure(spec, args.repeat, trees or {"this tree": ROOT})
    print(table(result), end="")
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
