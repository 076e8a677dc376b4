"""Start-up of a one-formula ``hrspec ltlf2dfa`` process against ``python -c pass``.

Runs the installed ``hrspec`` entry point (``hrspec ltlf2dfa -f "F a"``) and the same
interpreter with ``-c pass`` alternately, ``--repeat`` times each, and prints the median CPU
time (user + system, from ``RUSAGE_CHILDREN``) of each and their ratio.  By default the
children may write and use bytecode caches (``PYTHONDONTWRITEBYTECODE`` removed, one warm-up
run of each first), as an installed package does; ``--no-bytecode-cache`` keeps the
caller's environment.

Usage::

    python benchmarks/ltlf/startup.py [--repeat 15] [--no-bytecode-cache] [--formula "F a"]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys


def cpu_of(cmd: list[str], env: dict[str, str]) -> float:
    """CPU seconds (user + system) of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--formula", default="F a")
    ap.add_argument("--no-bytecode-cache", action="store_true")
    args = ap.parse_args(argv)
    exe = shutil.which("hrspec", path=os.path.dirname(sys.executable)) or shutil.which("hrspec")
    if exe is None:
        print("the hrspec entry point is not installed (pip install -e .)", file=sys.stderr)
        return 1
    env = dict(os.environ)
    if not args.no_bytecode_cache:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    cmds = {"python -c pass": [sys.executable, "-c", "pass"],
            f"hrspec ltlf2dfa -f {args.formula!r}": [exe, "ltlf2dfa", "-f", args.formula]}
    for cmd in cmds.values():  # warm-up: bytecode caches, file system caches
        cpu_of(cmd, env)
    times: dict[str, list[float]] = {k: [] for k in cmds}
    for _ in range(args.repeat):
        for name, cmd in cmds.items():
            times[name].append(cpu_of(cmd, env))
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, m in med.items():
        print(f"{name:32} median {m * 1000:7.1f} ms CPU  (min {min(times[name]) * 1000:.1f}, "
              f"max {max(times[name]) * 1000:.1f}; {args.repeat} runs)")
    base, ours = med.values()
    print(f"ratio hrspec / python: {ours / base:.2f}; hrspec minus python: "
          f"{(ours - base) * 1000:.1f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
