"""hrspec's LTLf → minimal DFA in two source trees (e.g. before and after a change), formula
by formula, interleaved: one worker process per tree, each formula translated by the
first tree, then the second, ``--repeat`` times; the best CPU time of each per formula,
totals per family and the ratio new / old.

Usage::

    python benchmarks/ltlf/trees.py OLD_TREE NEW_TREE [--families a,b] [--max-n N]
                                    [--repeat 3] [--kernels auto|loaded|off]

A tree is a directory holding the ``hrspec`` package (``git archive HEAD hrspec | tar -x
-C DIR``).  Formulas as in :mod:`compare`.  ``--kernels`` applies to trees that have the
compiled diagram kernels (as ``compare.py --kernels``; ``loaded``: loaded before the first
formula, not timed).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

HERE = Path(__file__).resolve().parent

WORKER = r"""
import json, sys, time
sys.path.insert(0, sys.argv[1])
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))
try:
    from hrspec.automata import diagram
except ImportError:
    diagram = None
if diagram is not None and hasattr(diagram, "load_kernels"):
    if sys.argv[2] == "off":
        diagram._JIT_STATE[:] = [None]
    elif sys.argv[2] == "loaded":
        diagram.load_kernels()
print("ready", flush=True)
for line in sys.stdin:
    f = parse_formula(json.loads(line), logic="ltlf", next_mode="strong")
    t = time.process_time()
    d = ltlf_to_dfa(f)
    print(json.dumps([time.process_time() - t, d.num_states]), flush=True)
"""


def _worker(tree: str, kernels: str) -> subprocess.Popen:
    p = subprocess.Popen([sys.executable, "-c", WORKER, str(Path(tree).resolve()), kernels],
                         stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    if p.stdout.readline().strip() != "ready":
        raise SystemExit(f"worker for {tree} did not start")
    return p


def _ask(p: subprocess.Popen, text: str) -> tuple[float, int]:
    p.stdin.write(json.dumps(text) + "\n")
    p.stdin.flush()
    secs, states = json.loads(p.stdout.readline())
    return secs, states


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--families", default="")
    ap.add_argument("--max-n", type=int, default=10 ** 9)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--kernels", choices=("auto", "loaded", "off"), default="auto")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(HERE))
    from compare import formulas

    from hrspec.logic.printer import to_str

    todo = formulas(set(filter(None, args.families.split(","))), args.max_n)
    workers = [_worker(args.old, args.kernels), _worker(args.new, args.kernels)]
    totals: dict[str, list[float]] = defaultdict(lambda: [0.0, 0.0, 0])
    print(f"{'family':20} {'n':>3} {'states':>7} {'old_s':>8} {'new_s':>8} {'new/old':>8}")
    for name, n, f in todo:
        text = to_str(f)
        best = [float("inf"), float("inf")]
        states = set()
        for _ in range(args.repeat):
            for k, w in enumerate(workers):
                secs, st = _ask(w, text)
                best[k] = min(best[k], secs)
                states.add(st)
        if len(states) != 1:
            raise SystemExit(f"{name} {n}: the trees disagree on the number of states")
        t = totals[name]
        t[0] += best[0]
        t[1] += best[1]
        t[2] += 1
        print(f"{name:20} {n:>3} {states.pop():>7} {best[0]:8.4f} {best[1]:8.4f} "
              f"{best[1] / max(best[0], 1e-6):8.2f}", flush=True)
    print(f"\n{'family':20} {'formulas':>8} {'old_s':>8} {'new_s':>8} {'new/old':>8}")
    all_old = all_new = 0.0
    for name, (old, new, count) in totals.items():
        all_old += old
        all_new += new
        print(f"{name:20} {count:>8} {old:8.3f} {new:8.3f} {new / max(old, 1e-9):8.2f}")
    print(f"{'all':20} {len(todo):>8} {all_old:8.3f} {all_new:8.3f} "
          f"{all_new / max(all_old, 1e-9):8.2f}")
    for w in workers:
        w.stdin.close()
        w.wait()
    return 0


if __name__ == "__main__":
    sys.exit(main())
