"""Fuzz the hrspec command line with generated and mutated inputs of every kind.

Kinds: ``formula`` (``ltlf2dfa``/``ltl2dba -f``), ``hrs`` (``check`` of mutations of the
bundled example), ``pgsolver`` (``solve``) and ``json`` (``game``).  Every case runs through
``hrspec.cli.main`` in this process (with a 10 s alarm); a sample also runs as
``python -m hrspec`` subprocesses with a timeout.  Counted as failures: tracebacks (any
exception other than a clean exit), hangs over 10 s, and exit statuses other than 0, 1, 2.

Usage: ``python benchmarks/fuzz/run.py [--cases 10000] [--subprocess 200] [--seed 1]
[--kinds formula,hrs,pgsolver,json] [--report benchmarks/fuzz/report.json]``
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

HANG = 10.0
TOKENS = ["a", "b", "p1", "at(f1.hall)", '"q r"', "true", "false", "last", "!", "&", "|", "->",
          "<->", "X", "X[!]", "WX", "N", "F", "G", "U", "R", "W", "M", "(", ")", " ", ",", "[",
          "]", "#", "~", "&&", "||", "=>", "A", "1"]
FORMULAS = ["G (req -> F grant)", "F a & G !b", "(a U b) R X[!] c", "!(p1 <-> WX q)",
            "G F at(f1.hall) & F holding(bottle)", "a W (b M c)", "G (a -> X[!] F b)",
            "F (a & X[!] (F b & X[!] F c))", "G F a & G F b"]
PG = 'parity 3;\nstart 0;\n0 2 0 1,2 "a";\n1 1 1 0;\n2 3 1 2,0;\n3 0 0 3;\n'
GAME = {"vertices": [{"id": "s0", "player": "sys", "labels": ["g"]},
                     {"id": "e", "player": "env", "labels": []}, {"id": "x", "player": "sys"}],
        "edges": [["s0", "e"], ["e", "s0"], ["e", "x"]], "initial": "s0", "task": "F g",
        "assumption": "G F g", "exits": ["x"]}


def mutate(rng: random.Random, text: str, extra: list[str]) -> str:
    """``text`` after 1-6 random deletions, insertions, replacements and repetitions."""
    for _ in range(rng.randint(1, 6)):
        pos = rng.randint(0, len(text))
        length = rng.randint(0, 40)
        kind = rng.randrange(5)
        piece = rng.choice(extra) if rng.random() < 0.7 else "".join(
            chr(rng.choice([rng.randint(0, 127), rng.randint(0, 0x2FFF)])) for _ in range(rng.randint(1, 4)))
        if kind == 0:
            text = text[:pos] + text[pos + length:]
        elif kind == 1:
            text = text[:pos] + piece + text[pos:]
        elif kind == 2:
            text = text[:pos] + piece + text[pos + length:]
        elif kind == 3:
            text = text[:pos] + text[pos:pos + length] * rng.randint(2, 50) + text[pos + length:]
        else:
            lines = text.split("\n")
            rng.shuffle(lines) if rng.random() < 0.3 else lines.insert(
                rng.randint(0, len(lines)), rng.choice(lines))
            text = "\n".join(lines)
    return text


def _json_value(rng: random.Random, depth: int = 0):
    r = rng.random()
    if depth > 3 or r < 0.4:
        return rng.choice([None, True, False, 0, -1, 2 ** 40, 1.5, "", "s0", "e", "x", "sys",
                           "env", "F g", "G F g", "g", "X g", "((", []])
    if r < 0.7:
        return [_json_value(rng, depth + 1) for _ in range(rng.randint(0, 4))]
    keys = ["id", "player", "labels", "vertices", "edges", "initial", "task", "objective",
            "assumption", "exits", "other"]
    return {rng.choice(keys): _json_value(rng, depth + 1) for _ in range(rng.randint(0, 4))}


def generate(kind: str, rng: random.Random, spec: str) -> tuple[list[str], str, str]:
    """``(argv, file name, file text)`` of one case (``{FILE}`` in argv is the file)."""
    if kind == "formula":
        r = rng.random()
        if r < 0.4:
            text = "".join(rng.choice(TOKENS) for _ in range(rng.randint(0, 30)))
        else:
            text = mutate(rng, rng.choice(FORMULAS), TOKENS)
        if rng.random() < 0.5:
            return [rng.choice(["ltlf2dfa", "ltl2dba"]), "-f", text,
                    rng.choice(["--stats", "--json", "-H", "-d"]), "--max-states", "200"], "", ""
        return [rng.choice(["ltlf2dfa", "ltl2dba"]), "-F", "{FILE}", "--stats",
                "--max-states", "200"], "f.ltlf", text.replace(" ", "\n", rng.randint(0, 2))
    if kind == "hrs":
        return ["check", "{FILE}"], "s.hrs", mutate(rng, spec, ["floor", "room", "door", "{", "}",
                                                             "task", "F at(", ")", "\"\"\"",
                                                             "legend", "=", "#", "\n", "|"])
    if kind == "pgsolver":
        text = mutate(rng, PG, ["parity", "start", "0", "1", "3", "-1", "2147483648", ",", ";",
                                "\n", '"x"', "99999999999999999999"])
        return ["solve", "{FILE}", "-o", rng.choice(["sol", "stats", "dot"])], "g.pg", text
    if kind == "json":
        if rng.random() < 0.5:
            game = json.loads(json.dumps(GAME))
            for _ in range(rng.randint(1, 3)):
                game[rng.choice(list(GAME) + ["objective"])] = _json_value(rng)
            text = json.dumps(game)
        else:
            text = mutate(rng, json.dumps(GAME), ['"', "[", "]", "{", "}", ",", ":", "null",
                                                   '"sys"', "[[[[", "1e999"])
        return ["game", "{FILE}"], "g.json", text
    raise ValueError(kind)


class Hang(Exception):
    """Raised by the alarm when a case runs longer than HANG seconds."""


def _alarm(signum, frame):
    raise Hang()


def run_inprocess(argv: list[str]) -> tuple[str, int | None, str]:
    """``(outcome, status, detail)``: outcome is ok, traceback, hang or bad-exit."""
    from hrspec.cli import main

    out, err = io.StringIO(), io.StringIO()
    signal.setitimer(signal.ITIMER_REAL, HANG)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv)
            except SystemExit as exc:  # argparse
                status = exc.code if isinstance(exc.code, int) else 2
    except Hang:
        return "hang", None, ""
    except BaseException:  # noqa: BLE001 - counting exactly these
        return "traceback", None, traceback.format_exc(limit=-6)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    if "Traceback (most recent call last)" in err.getvalue():
        return "traceback", status, err.getvalue()[-2000:]
    if status not in (0, 1, 2):
        return "bad-exit", status, err.getvalue()[-500:]
    return "ok", status, ""


def run_subprocess(argv: list[str]) -> tuple[str, int | None, str]:
    try:
        p = subprocess.run([sys.executable, "-m", "hrspec", *argv], capture_output=True,
                           text=True, errors="replace", timeout=HANG, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return "hang", None, ""
    if "Traceback (most recent call last)" in p.stderr:
        return "traceback", p.returncode, p.stderr[-2000:]
    if p.returncode not in (0, 1, 2):
        return "bad-exit", p.returncode, p.stderr[-500:]
    return "ok", p.returncode, ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=10_000, help="in-process cases per kind")
    ap.add_argument("--subprocess", type=int, default=200, help="subprocess cases per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--kinds", default="formula,hrs,pgsolver,json")
    ap.add_argument("--report", default=str(Path(__file__).with_name("report.json")))
    args = ap.parse_args(argv)
    from hrspec.world import reference_spec_text

    spec = reference_spec_text()
    report: dict = {"seed": args.seed, "hang_seconds": HANG, "kinds": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for kind in args.kinds.split(","):
            row: dict = {}
            for mode, count, runner in (("inprocess", args.cases, run_inprocess),
                                        ("subprocess", args.subprocess, run_subprocess)):
                rng = random.Random(f"{args.seed}-{kind}-{mode}")
                counts = {"ok": 0, "traceback": 0, "hang": 0, "bad-exit": 0}
                statuses: dict[str, int] = {}
                examples: list[dict] = []
                slowest = 0.0
                start = time.monotonic()
                for i in range(count):
                    case_argv, name, text = generate(kind, rng, spec)
                    if name:
                        path = os.path.join(tmp, name)
                        with open(path, "w", encoding="utf-8", errors="surrogatepass") as fh:
                            fh.write(text)
                        case_argv = [path if a == "{FILE}" else a for a in case_argv]
                    t = time.monotonic()
                    outcome, status, detail = runner(case_argv)
                    slowest = max(slowest, time.monotonic() - t)
                    counts[outcome] += 1
                    if (i + 1) % 2000 == 0:
                        print(f"  {kind} {mode}: {i + 1} cases, {counts}", flush=True)
                    statuses[str(status)] = statuses.get(str(status), 0) + 1
                    if outcome != "ok" and len(examples) < 10:
                        examples.append({"argv": case_argv[:1] + ["..."], "text": text[:300] or
                                         case_argv, "outcome": outcome, "detail": detail})
                row[mode] = {"cases": count, **counts, "statuses": statuses,
                             "slowest_seconds": round(slowest, 3),
                             "seconds": round(time.monotonic() - start, 1), "examples": examples}
                print(f"{kind:9s} {mode:10s} {count:6d} cases: {counts} slowest "
                      f"{slowest:.2f}s statuses {statuses}", flush=True)
            report["kinds"][kind] = row
            Path(args.report).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    Path(args.report).write_text(json.dumps(report, indent=1) + "\n", encoding="utf-8")
    bad = sum(r[m][k] for r in report["kinds"].values() for m in r
              for k in ("traceback", "hang", "bad-exit"))
    print(f"failures: {bad} (report: {args.report})")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
