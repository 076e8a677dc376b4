"""Benchmark: hrspec's LTLf → minimal DFA on the families in benchmarks/ltlf/families/.

Prints, per family and n (line number): atoms, states, seconds for hrspec, and — when the
``ltlf2dfa`` package and the ``mona`` binary are installed — LTLf2DFA's state count and time,
flagging state-count disagreements.  The files use LTLf2DFA syntax (bare X strong), read with
``next_mode="strong"``.

Usage: ``python benchmarks/ltlf/bench_ltlf.py [--dir DIR] [--families a,b] [--timeout S]``
"""

from __future__ import annotations

import argparse
import os
import platform
import re
import shutil
import sys
import time
from pathlib import Path

from hrspec.errors import HrspecError
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltlf2dfa import ltlf_to_dfa

DEFAULT_DIR = Path(__file__).resolve().parent / "families"


def _ltlf2dfa_states(text: str, timeout: float) -> tuple[int | None, float | None, str]:
    """States of LTLf2DFA's DFA (MONA), excluding MONA's extra initial state when it only
    exists to read the empty word ... returns (states, seconds, note)."""
    try:
        from ltlf2dfa.parser.ltlf import LTLfParser
    except ImportError:
        return None, None, "ltlf2dfa not installed"
    if shutil.which("mona") is None:
        return None, None, "mona not installed"
    import multiprocessing as mp

    def work(q):
        try:
            t = time.perf_counter()
            dot = LTLfParser()(text).to_dfa()
            q.put((dot, time.perf_counter() - t))
        except Exception as exc:  # pragma: no cover - external tool
            q.put((None, repr(exc)))

    q: mp.Queue = mp.Queue()
    p = mp.Process(target=work, args=(q,))
    p.start()
    p.join(timeout)
    if p.is_alive():
        p.kill()
        return None, None, f"timeout {timeout:.0f}s"
    dot, secs = q.get()
    if dot is None:
        return None, None, f"error {secs}"
    nodes = set(re.findall(r"^\s*(\d+)\s*(?:\[|;|->)", dot, re.M))
    nodes |= set(re.findall(r"->\s*(\d+)", dot))
    return len(nodes), secs, ""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--dir", default=str(DEFAULT_DIR))
    ap.add_argument("--families", default="")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--max-n", type=int, default=10 ** 9)
    ap.add_argument("--no-ltlf2dfa", action="store_true")
    args = ap.parse_args(argv)
    files = sorted(Path(args.dir).glob("*.ltlf"))
    if args.families:
        wanted = set(args.families.split(","))
        files = [f for f in files if f.stem in wanted]
    print(f"# machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cpus, "
          f"Python {platform.python_version()}")
    print(f"{'family':28} {'n':>3} {'atoms':>5} {'states':>7} {'seconds':>9}  "
          f"{'ltlf2dfa':>8} {'seconds':>9}  note")
    total = {}
    for path in files:
        fam_total = 0.0
        for n, line in enumerate(path.read_text().splitlines(), start=1):
            if n > args.max_n or not line.strip() or line.lstrip().startswith("#"):
                continue
            try:
                f = parse_formula(line, next_mode="strong", source=str(path), line=n)
                t = time.perf_counter()
                dfa = ltlf_to_dfa(f)
                secs = time.perf_counter() - t
            except HrspecError as exc:
                print(f"{path.stem:28} {n:>3} error: {exc}")
                continue
            fam_total += secs
            other, osecs, note = (None, None, "skipped") if args.no_ltlf2dfa else \
                _ltlf2dfa_states(line, args.timeout)
            if other is not None and other != dfa.num_states:
                note = f"differs ({other} vs {dfa.num_states})"
            print(f"{path.stem:28} {n:>3} {len(dfa.atoms):>5} {dfa.num_states:>7} {secs:>9.4f}  "
                  f"{'' if other is None else other:>8} "
                  f"{'' if osecs is None else f'{osecs:.4f}':>9}  {note}", flush=True)
        total[path.stem] = fam_total
    print("# totals (hrspec seconds): " + ", ".join(f"{k} {v:.3f}" for k, v in total.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
