"""The random formulas that used to stall hrspec's LTLf → DFA translator, against MONA (and
Lydia), interleaved formula by formula.

Formulas: ``generated.random_formula`` with seed 2026 at the given indices (default 834, 986,
1411, which did not finish within minutes before the suffix-vector exploration, and 870,
which took over 5 s), then the pathological formula.  Columns: hrspec's in-process CPU time
of ``ltlf_to_dfa`` (parsing excluded, translator warmed up), its state count and largest
progression (explored states, state variables), MONA's CPU time and states (through
LTLf2DFA's MONA program, as ``compare.py``), Lydia's when ``--lydia PATH`` is given.

Usage::

    python benchmarks/ltlf/outliers.py [--index 834,986,1411,870] [--timeout 60]
                                       [--lydia PATH] [--repeat 1]
"""

from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from compare import lydia_time, mona_time  # noqa: E402
from generated import pathological, random_formula  # noqa: E402

from hrspec.grammar.formula import parse_formula  # noqa: E402
from hrspec.translators.ltlf2dfa import TranslationStats, ltlf_to_dfa  # noqa: E402


def chosen(indices: list[int], seed: int = 2026) -> list[tuple[str, str]]:
    """``(name, text)`` of the random formulas at ``indices`` and the pathological one."""
    rng = random.Random(seed)
    texts = [random_formula(rng) for _ in range(max(indices, default=-1) + 1)]
    return [(f"rand {i}", texts[i]) for i in indices] + [("pathological", pathological())]


def _hrspec(text: str, repeat: int) -> tuple[float, int, tuple[int, int]]:
    f = parse_formula(text, logic="ltlf")
    times = []
    for _ in range(repeat):
        stats = TranslationStats()
        t = time.process_time()
        dfa = ltlf_to_dfa(f, stats=stats)
        times.append(time.process_time() - t)
    biggest = max(stats.progressions, default=(0, 0))
    return min(times), dfa.num_states, biggest


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--index", default="834,986,1411,870")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--lydia", default="")
    ap.add_argument("--lydia-mem", type=float, default=6.0)
    ap.add_argument("--repeat", type=int, default=1)
    args = ap.parse_args(argv)
    ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))  # warm up imports and managers
    indices = [int(x) for x in args.index.split(",") if x]
    print(f"{'formula':14} {'states':>7} {'explored':>14} {'hrspec_s':>9} {'mona_st':>8} "
          f"{'mona_s':>8} {'ratio':>6} {'lydia_s':>8}  note")
    for name, text in chosen(indices):
        secs, states, (explored, nvars) = _hrspec(text, args.repeat)
        f = parse_formula(text, logic="ltlf")
        m_states, m_secs, note = mona_time(f, args.timeout)
        l_secs = None
        if args.lydia:
            _, l_secs, l_note = lydia_time(f, args.lydia, args.timeout, args.lydia_mem)
            note = "; ".join(x for x in (note, l_note) if x)
        ratio = f"{secs / max(m_secs, 1e-3):.2f}" if m_secs is not None else "-"
        print(f"{name:14} {states:7d} {f'{explored} ({nvars} v)':>14} {secs:9.4f} "
              f"{m_states if m_states is not None else '-':>8} "
              f"{f'{m_secs:.3f}' if m_secs is not None else '-':>8} {ratio:>6} "
              f"{f'{l_secs:.3f}' if l_secs is not None else '-':>8}  {note}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
