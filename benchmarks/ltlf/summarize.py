"""Per-family summary of a ``compare.py`` run, as a Markdown table.

Reads the output of ``compare.py`` (standard input or a file) and prints, per family: the
formulas where both tools finished, hrspec's and MONA's total CPU seconds on those, their
ratio, the formula with the largest ratio (n, both times), the formulas slower than 1.2x
MONA (MONA's time floored at 1 ms, as ``compare.py`` counts them), and the formulas MONA did
not finish with hrspec's time on them.

Usage::

    python benchmarks/ltlf/compare.py > run.txt; python benchmarks/ltlf/summarize.py run.txt
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field


@dataclass
class Family:
    hrspec: float = 0.0
    mona: float = 0.0
    both: int = 0
    slower: int = 0
    worst: tuple[float, int, float, float] | None = None  # (ratio, n, hrspec s, MONA s)
    alone: list[tuple[int, float]] = field(default_factory=list)  # MONA unfinished


def parse(lines: list[str]) -> dict[str, Family]:
    fams: dict[str, Family] = {}
    for line in lines:
        cols = line.split()
        if len(cols) < 5 or line.startswith(("#", "family")):
            continue
        name, n, secs = cols[0], int(cols[1]), float(cols[4])
        fam = fams.setdefault(name, Family())
        if len(cols) >= 8 and not cols[6].startswith("timeout"):
            try:
                mona = float(cols[6])
            except ValueError:
                fam.alone.append((n, secs))
                continue
            fam.both += 1
            fam.hrspec += secs
            fam.mona += mona
            ratio = secs / max(mona, 1e-3)
            fam.slower += ratio > 1.2
            if fam.worst is None or ratio > fam.worst[0]:
                fam.worst = (ratio, n, secs, mona)
        else:
            fam.alone.append((n, secs))
    return fams


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    text = open(argv[0], encoding="utf-8").read() if argv else sys.stdin.read()
    fams = parse(text.splitlines())
    print("| family | both finished | hrspec s | MONA s | hrspec / MONA | worst ratio (n: hrspec / MONA s) "
          "| > 1.2x MONA | MONA unfinished (hrspec s) |")
    print("|---|---|---|---|---|---|---|---|")
    th = tm = 0.0
    for name, f in fams.items():
        th += f.hrspec
        tm += f.mona
        worst = "–" if f.worst is None else (f"{f.worst[0]:.2f} (n={f.worst[1]}: "
                                            f"{f.worst[2]:.3f} / {f.worst[3]:.3f})")
        alone = ", ".join(f"n={n}: {s:.2f}" for n, s in f.alone) or "–"
        ratio = f"{f.hrspec / f.mona:.2f}" if f.mona else "–"
        print(f"| {name} | {f.both} | {f.hrspec:.3f} | {f.mona:.3f} | {ratio} | {worst} | "
              f"{f.slower} | {alone} |")
    both = sum(f.both for f in fams.values())
    slower = sum(f.slower for f in fams.values())
    print(f"| all | {both} | {th:.2f} | {tm:.2f} | {th / max(tm, 1e-9):.2f} | | {slower} | |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
