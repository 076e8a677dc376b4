"""hrspec's LTLf → minimal DFA against MONA (through LTLf2DFA's MONA encoding), formula by
formula, interleaved in one run.

For every formula: hrspec's in-process CPU time for ``ltlf_to_dfa`` (parsing excluded; the
translator is warmed up once), then the CPU time of the ``mona`` process on the program
LTLf2DFA writes for the formula (its Python side excluded: "the MONA call"), both state
counts (MONA's count less its extra initial state) and the ratio.  Formulas come from the
files of ``families/`` (one per line, bare ``X`` strong) and from :mod:`generated`; the
formulas are printed in LTLf2DFA's syntax for MONA (``W``, ``M``, ``N`` rewritten).

Usage::

    python benchmarks/ltlf/compare.py [--families a,b] [--max-n N] [--timeout S] [--no-mona]

Needs ``pip install ltlf2dfa`` and the ``mona`` binary (Debian package ``mona``) for the
MONA column; without them only hrspec is timed.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from generated import GENERATED, pathological  # noqa: E402

from hrspec.grammar.formula import parse_formula  # noqa: E402
from hrspec.logic.ast import Formula, Op  # noqa: E402
from hrspec.translators.ltlf2dfa import ltlf_to_dfa  # noqa: E402


def to_ltlf2dfa(f: Formula) -> str:
    """``f`` in LTLf2DFA's syntax (derived operators rewritten)."""
    a = [to_ltlf2dfa(k) for k in f.args]
    op = f.op
    simple = {Op.TRUE: "true", Op.FALSE: "false", Op.LAST: "WX(false)"}
    if op in simple:
        return simple[op]
    if op is Op.ATOM:
        return f.name  # type: ignore[return-value]
    if op is Op.NOT:
        return f"!({a[0]})"
    infix = {Op.AND: " & ", Op.OR: " | ", Op.IMPLIES: " -> ", Op.IFF: " <-> ",
             Op.UNTIL: " U ", Op.RELEASE: " R "}
    if op in infix:
        return "(" + infix[op].join(f"({x})" for x in a) + ")"
    prefix = {Op.NEXT: "X", Op.WNEXT: "WX", Op.EVENTUALLY: "F", Op.ALWAYS: "G"}
    if op in prefix:
        return f"{prefix[op]}({a[0]})"
    if op is Op.WUNTIL:
        return f"((({a[0]}) U ({a[1]})) | G({a[0]}))"
    if op is Op.SRELEASE:
        return f"(({a[1]}) U (({a[0]}) & ({a[1]})))"
    raise ValueError(op)


def mona_time(formula: Formula, timeout: float) -> tuple[int | None, float | None, str]:
    """``(states, CPU seconds of the mona process, note)``."""
    try:
        from ltlf2dfa.ltlf2dfa import MonaProgram
        from ltlf2dfa.parser.ltlf import LTLfParser
    except ImportError:
        return None, None, "ltlf2dfa not installed"
    if shutil.which("mona") is None:
        return None, None, "mona not installed"
    program = MonaProgram(LTLfParser()(to_ltlf2dfa(formula))).mona_program()
    with tempfile.NamedTemporaryFile("w", suffix=".mona", delete=False) as fh:
        fh.write(program)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.Popen(["mona", "-q", "-u", "-w", fh.name], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        return None, None, f"mona timeout {timeout:.0f}s"
    finally:
        os.unlink(fh.name)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if "Formula is unsatisfiable" in out:
        return 1, cpu, ""
    m = re.search(r"Automaton has (\d+) states", out)
    if m is None:
        return None, cpu, "mona failed"
    return int(m.group(1)) - 1, cpu, ""


def formulas(families: set[str], max_n: int) -> list[tuple[str, int, Formula]]:
    out = []
    for path in sorted((HERE / "families").glob("*.ltlf")):
        name = path.stem.removeprefix("fam_")
        if families and name not in families:
            continue
        lines = [ln for ln in path.read_text(encoding="utf-8").splitlines()
                 if ln.strip() and not ln.lstrip().startswith("#")]
        for n, line in enumerate(lines[:max_n], start=1):
            out.append((name, n, parse_formula(line, logic="ltlf", next_mode="strong")))
    for name, (make, sizes) in GENERATED.items():
        if not families or name in families:
            out += [(name, n, parse_formula(make(n), logic="ltlf", next_mode="strong"))
                    for n in sizes if n <= max_n]
    if not families or "pathological" in families:
        out.append(("pathological", 1, parse_formula(pathological(), logic="ltlf",
                                                     next_mode="strong")))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", default="")
    ap.add_argument("--max-n", type=int, default=10 ** 9)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--no-mona", action="store_true")
    args = ap.parse_args(argv)
    todo = formulas(set(filter(None, args.families.split(","))), args.max_n)
    ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))  # imports, managers
    print(f"{'family':20} {'n':>3} {'atoms':>5} {'states':>7} {'hrspec s':>9} "
          f"{'mona st':>7} {'mona s':>8} {'ratio':>6}  note", flush=True)
    tot_h = tot_m = 0.0
    slower = compared = 0
    for name, n, f in todo:
        t = time.process_time()
        dfa = ltlf_to_dfa(f)
        secs = time.process_time() - t
        states, msecs, note = (None, None, "") if args.no_mona else mona_time(f, args.timeout)
        if states is not None and states != dfa.num_states:
            note = f"states differ ({states} vs {dfa.num_states})"
        ratio = ""
        if msecs is not None:
            compared += 1
            tot_h += secs
            tot_m += msecs
            ratio = f"{secs / max(msecs, 1e-3):.2f}"
            slower += secs > 1.2 * max(msecs, 1e-3)
        print(f"{name:20} {n:>3} {len(dfa.atoms):>5} {dfa.num_states:>7} {secs:>9.4f} "
              f"{'' if states is None else states:>7} "
              f"{'' if msecs is None else f'{msecs:.3f}':>8} {ratio:>6}  {note}", flush=True)
    if compared:
        print(f"# {compared} formulas with both: hrspec {tot_h:.2f} s, MONA {tot_m:.2f} s; "
              f"hrspec slower than 1.2x MONA (MONA time floored at 1 ms) on {slower}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
