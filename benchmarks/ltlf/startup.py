"""Start-up of a one-formula ``hrspec ltlf2dfa`` process against ``python -c pass``.

Runs the installed ``hrspec`` entry point (``hrspec ltlf2dfa -f "F a"``), ``python -m hrspec``
with the same words and the same interpreter with ``-c pass`` alternately, ``--repeat`` times
each, and prints the median CPU time (user + system, from ``RUSAGE_CHILDREN``) of each and its
ratio to ``python -c pass``.  By default the
children may write and use bytecode caches (``PYTHONDONTWRITEBYTECODE`` removed, one warm-up
run of each first), as an installed package does; ``--no-bytecode-cache`` keeps the
caller's environment.

``--against DIR`` also runs the command from the ``hrspec`` package in ``DIR`` (for example an
older commit unpacked with ``git archive COMMIT hrspec | tar -x -C DIR``), interleaved with
the others, through the same launcher as this checkout's package (``python -P -c`` calling
``hrspec.cli.main``), so that both are measured alike.  ``--breakdown`` prints where the CPU
time of one process goes (median over ``--repeat`` fresh processes): the imports and steps of
the command, in the order the command takes them, and the interpreter's shutdown (the whole
process's CPU time less the steps'); with ``--against DIR`` for both packages, interleaved.

The interpreter of this checkout's environment may start slowly for reasons outside hrspec:
``.pth`` files in its site-packages (an editable install's import finder, which imports
``pathlib`` and ``importlib.resources``; others) run in every process, ``python -c pass``
included.  ``--clean`` adds, interleaved, the rows ``python -S -c pass`` and ``python -I -c
pass`` and the same commands in a throw-away virtual environment (``venv`` without pip)
whose only ``.pth`` file lists this checkout and the directory holding ``dd`` (plain path
lines, no code), with a console script written as pip writes it (``import re, sys; from
hrspec._console import main``): what a user install of hrspec starts like.

Usage::

    python benchmarks/ltlf/startup.py [--repeat 15] [--no-bytecode-cache] [--formula "F a"]
                                      [--command WORDS] [--against DIR] [--breakdown]
                                      [--clean]
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# The console script's entry, or ``hrspec.cli.main`` in trees older than ``hrspec._console``.
LAUNCH = ("import sys\ntry:\n    from hrspec._console import main\n"
          "except ImportError:\n    from hrspec.cli import main\nsys.exit(main())")

# One fresh process: CPU seconds of each step of ``hrspec ltlf2dfa -f FORMULA`` (as
# hrspec.cli.main takes them), printed as JSON.
PHASES = r"""
import json, sys, time, io, contextlib
clock = time.process_time
marks = [("interpreter start-up", clock())]
def mark(name):
    marks.append((name, clock()))
import argparse, dataclasses
mark("argparse, dataclasses (stdlib)")
import hrspec.cli as cli
getattr(cli, "_freeze_at_exit", lambda: None)()  # what hrspec.cli.main does first
starting = getattr(cli, "starting", contextlib.nullcontext)  # main's start-up blocks
mark("hrspec.cli")
with starting():
    args = cli.build_parser("ltlf2dfa").parse_args(["ltlf2dfa", "-f", sys.argv[1]])
mark("command module, argument parser")
with starting():
    import hrspec.automata.bdd
    mark("dd.cudd (hrspec.automata.bdd)")
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa
mark("translator modules")
from hrspec.cli._translate import parse
formula = parse(sys.argv[1], logic="ltlf")
mark("formula parser, parse")
aut = ltlf_to_dfa(formula, label=sys.argv[1])
mark("translation")
from hrspec.render.dot import automaton_dot
text = automaton_dot(aut)
mark("DOT writer, output")
out, last = {}, 0.0
for name, t in marks:
    out[name], last = t - last, t
print(json.dumps(out))
"""


def cpu_of(cmd: list[str], env: dict[str, str]) -> float:
    """CPU seconds (user + system) of one run of ``cmd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def _env(args: argparse.Namespace, path: str | None = None) -> dict[str, str]:
    env = dict(os.environ)
    if not args.no_bytecode_cache:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
    if path is not None:
        env["PYTHONPATH"] = path
    return env


# The console script pip writes for ``hrspec = "hrspec._console:main"``.
CONSOLE_SCRIPT = """#!{python}
# -*- coding: utf-8 -*-
import re
import sys
from hrspec._console import main
if __name__ == '__main__':
    sys.argv[0] = re.sub(r'(-script\\.pyw|\\.exe)?$', '', sys.argv[0])
    sys.exit(main())
"""


def clean_env(folder: Path) -> tuple[str, str]:
    """A virtual environment in ``folder`` that sees this checkout and dd through one ``.pth``
    file of plain paths; returns its interpreter and its ``hrspec`` console script."""
    import dd
    import venv

    venv.EnvBuilder(with_pip=False).create(folder)
    python = str(folder / "bin" / "python")
    site = subprocess.run([python, "-c", "import site; print(site.getsitepackages()[0])"],
                          capture_output=True, text=True, check=True).stdout.strip()
    dd_home = str(Path(dd.__file__).resolve().parents[1])
    (Path(site) / "hrspec_checkout.pth").write_text(f"{ROOT}\n{dd_home}\n")
    script = folder / "bin" / "hrspec"
    script.write_text(CONSOLE_SCRIPT.format(python=python))
    script.chmod(0o755)
    return python, str(script)


def _clean_commands(args: argparse.Namespace, words: list[str], folder: Path) -> dict:
    python, script = clean_env(folder)
    here = _env(args)
    return {"python -S -c pass": ([sys.executable, "-S", "-c", "pass"], here),
            "python -I -c pass": ([sys.executable, "-I", "-c", "pass"], here),
            "clean venv: python -c pass": ([python, "-c", "pass"], here),
            "clean venv: hrspec (pip script)": ([script, *words], here),
            **({"clean venv: this checkout": ([python, "-P", "-c", LAUNCH, *words],
                                              _env(args, str(ROOT))),
                f"clean venv: {args.against}": ([python, "-P", "-c", LAUNCH, *words],
                                               _env(args, str(Path(args.against).resolve())))}
               if args.against else {})}


def compare(args: argparse.Namespace, exe: str) -> None:
    """Print the interleaved medians of the commands and their ratios to ``python -c pass``."""
    words = shlex.split(args.command) if args.command else ["ltlf2dfa", "-f", args.formula]
    here = _env(args)
    cmds = {"python -c pass": ([sys.executable, "-c", "pass"], here),
            f"hrspec {shlex.join(words)}": ([exe, *words], here),
            "python -m hrspec (same words)": ([sys.executable, "-m", "hrspec", *words], here)}
    with tempfile.TemporaryDirectory() as tmp:
        if args.clean:
            cmds.update(_clean_commands(args, words, Path(tmp)))
        _compare(args, words, cmds)


def _compare(args: argparse.Namespace, words: list[str], cmds: dict) -> None:
    if args.against:
        cmds["this checkout (launcher)"] = ([sys.executable, "-P", "-c", LAUNCH, *words],
                                            _env(args, str(ROOT)))
        cmds[f"{args.against} (launcher)"] = ([sys.executable, "-P", "-c", LAUNCH, *words],
                                              _env(args, str(Path(args.against).resolve())))
    for cmd, env in cmds.values():  # warm-up: bytecode caches, file system caches
        cpu_of(cmd, env)
    times: dict[str, list[float]] = {k: [] for k in cmds}
    for _ in range(args.repeat):
        for name, (cmd, env) in cmds.items():
            times[name].append(cpu_of(cmd, env))
    med = {k: statistics.median(v) for k, v in times.items()}
    for name, m in med.items():  # clean-venv rows against the clean venv's interpreter
        base = med["clean venv: python -c pass" if name.startswith("clean") else "python -c pass"]
        print(f"{name:34} median {m * 1000:7.1f} ms CPU  (min {min(times[name]) * 1000:.1f}, "
              f"max {max(times[name]) * 1000:.1f}; {args.repeat} runs)  "
              f"ratio {m / base:.2f}, +{(m - base) * 1000:.1f} ms")


def _steps(cmd: list[str], env: dict[str, str]) -> dict[str, float]:
    """CPU seconds of each step of one run of the PHASES child, and of its shutdown."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    steps = json.loads(out)
    whole = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    steps["interpreter shutdown"] = whole - sum(steps.values())
    return steps


def breakdown(args: argparse.Namespace) -> None:
    """Print the median CPU milliseconds of each step of one process (with ``--against``, of
    this checkout's package and DIR's, runs interleaved)."""
    children = {"this checkout": ([sys.executable, "-P", "-c", PHASES, args.formula],
                                  _env(args, str(ROOT)))}
    if args.against:
        children["--against DIR"] = ([sys.executable, "-P", "-c", PHASES, args.formula],
                                  _env(args, str(Path(args.against).resolve())))
    for cmd, env in children.values():  # warm-up
        subprocess.run(cmd, env=env, capture_output=True, check=True)
    runs: dict[str, list[dict[str, float]]] = {k: [] for k in children}
    for _ in range(args.repeat):
        for name, (cmd, env) in children.items():
            runs[name].append(_steps(cmd, env))
    print(f"{'step':34}" + "".join(f" {name:>16}" for name in children))
    for step in runs["this checkout"][0]:
        print(f"{step:34}" + "".join(
            f" {statistics.median(r[step] for r in rs) * 1000:13.1f} ms" for rs in runs.values()))
    print(f"{'whole process (median)':34}" + "".join(
        f" {statistics.median(sum(r.values()) for r in rs) * 1000:13.1f} ms"
        for rs in runs.values()))


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--formula", default="F a")
    ap.add_argument("--no-bytecode-cache", action="store_true")
    ap.add_argument("--command", metavar="WORDS",
                    help="another hrspec command line to time instead of ltlf2dfa -f FORMULA "
                         "(e.g. 'check hrspec/data/robot_building.hrs'; not with --breakdown)")
    ap.add_argument("--against", metavar="DIR",
                    help="also run the hrspec package in DIR (its parent of hrspec/)")
    ap.add_argument("--breakdown", action="store_true",
                    help="print where one process's CPU time goes instead")
    ap.add_argument("--clean", action="store_true",
                    help="also time the interpreter with -S and -I and the command in a "
                         "throw-away venv without this environment's .pth files")
    args = ap.parse_args(argv)
    if args.breakdown:
        breakdown(args)
        return 0
    exe = shutil.which("hrspec", path=os.path.dirname(sys.executable)) or shutil.which("hrspec")
    if exe is None:
        print("the hrspec entry point is not installed (pip install -e .)", file=sys.stderr)
        return 1
    compare(args, exe)
    return 0


if __name__ == "__main__":
    sys.exit(main())
