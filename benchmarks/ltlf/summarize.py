"""Per-family summary of a ``compare.py`` run, as Markdown tables: one against MONA, one
against Lydia (for each tool the run has times of).

Per family: the formulas where both hrspec and the tool finished, hrspec's and the tool's
total CPU seconds on those, their ratio, the formula with the largest ratio (n, both times),
the formulas slower than 1.2x the tool (its time floored at 1 ms, as ``compare.py`` counts
them) and the formulas the tool did not finish with hrspec's time on them.  The Lydia table
also counts the formulas where hrspec was faster and the state counts that agree.

Usage::

    python benchmarks/ltlf/compare.py > run.txt; python benchmarks/ltlf/summarize.py run.txt
    python benchmarks/ltlf/summarize.py before.txt --after after.txt [--tool Lydia]

With ``--after``: one table of the two runs side by side (e.g. the tree before and after a
change): per family, the formulas both tools finished in both runs, hrspec's and the tool's
seconds in each run and the two ratios.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field

# columns of compare.py's rows (its HEADER), for each tool: (states, seconds)
TOOLS = {"MONA": ("mona_st", "mona_s"), "Lydia": ("lydia_st", "lydia_s")}


@dataclass
class Family:
    hrspec: float = 0.0
    other: float = 0.0
    both: int = 0
    slower: int = 0
    faster: int = 0
    agree: int = 0
    worst: tuple[float, int, float, float] | None = None  # (ratio, n, hrspec s, tool s)
    alone: list[tuple[int, float]] = field(default_factory=list)  # tool unfinished


def _float(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def parse(lines: list[str], tool: str) -> dict[str, Family]:
    """Per family, hrspec against ``tool`` (a key of :data:`TOOLS`) in a ``compare.py`` run."""
    fams: dict[str, Family] = {}
    index: dict[str, int] = {}
    for line in lines:
        cols = line.split()
        if line.startswith("family"):
            index = {h: k for k, h in enumerate(cols)}
            continue
        if len(cols) < 5 or line.startswith("#") or not index:
            continue
        name, n, states, secs = cols[0], int(cols[1]), cols[3], float(cols[4])
        fam = fams.setdefault(name, Family())
        st_col, s_col = (index.get(c) for c in TOOLS[tool])
        other = None if s_col is None or s_col >= len(cols) else _float(cols[s_col])
        if other is None or st_col is None or _float(cols[st_col]) is None:  # failed
            fam.alone.append((n, secs))
            continue
        fam.both += 1
        fam.hrspec += secs
        fam.other += other
        ratio = secs / max(other, 1e-3)
        fam.slower += ratio > 1.2
        fam.faster += secs < other
        fam.agree += cols[st_col] == states
        if fam.worst is None or ratio > fam.worst[0]:
            fam.worst = (ratio, n, secs, other)
    return fams


def table(fams: dict[str, Family], tool: str) -> list[str]:
    """The Markdown table of :func:`parse`'s result."""
    extra = tool == "Lydia"
    head = (f"| family | both finished | hrspec s | {tool} s | hrspec / {tool} "
            f"| worst ratio (n: hrspec / {tool} s) | > 1.2x {tool} "
            + ("| hrspec faster | states agree " if extra else "")
            + f"| {tool} unfinished (hrspec s) |")
    out = [head, "|---" * (head.count("|") - 1) + "|"]
    for name, f in fams.items():
        worst = "–" if f.worst is None else (f"{f.worst[0]:.2f} (n={f.worst[1]}: "
                                            f"{f.worst[2]:.3f} / {f.worst[3]:.3f})")
        alone = ", ".join(f"n={n}: {s:.2f}" for n, s in f.alone) or "–"
        ratio = f"{f.hrspec / f.other:.2f}" if f.other else "–"
        more = f"{f.faster} | {f.agree} | " if extra else ""
        out.append(f"| {name} | {f.both} | {f.hrspec:.3f} | {f.other:.3f} | {ratio} | {worst} | "
                   f"{f.slower} | {more}{alone} |")
    th = sum(f.hrspec for f in fams.values())
    to = sum(f.other for f in fams.values())
    both = sum(f.both for f in fams.values())
    slower = sum(f.slower for f in fams.values())
    more = (f"{sum(f.faster for f in fams.values())} | {sum(f.agree for f in fams.values())} | "
            if extra else "")
    out.append(f"| all | {both} | {th:.2f} | {to:.2f} | {th / max(to, 1e-9):.2f} | | {slower} | "
               f"{more}{sum(len(f.alone) for f in fams.values())} formulas |")
    return out


def rows(lines: list[str], tool: str) -> dict[tuple[str, int], tuple[float, float]]:
    """``(family, n) -> (hrspec s, tool s)`` of the formulas both finished in a run."""
    out: dict[tuple[str, int], tuple[float, float]] = {}
    index: dict[str, int] = {}
    st_col = s_col = None
    for line in lines:
        cols = line.split()
        if line.startswith("family"):
            index = {h: k for k, h in enumerate(cols)}
            st_col, s_col = (index.get(c) for c in TOOLS[tool])
            continue
        if len(cols) < 5 or line.startswith("#") or not index or s_col is None:
            continue
        other = _float(cols[s_col]) if s_col < len(cols) else None
        if other is not None and st_col is not None and _float(cols[st_col]) is not None:
            out[(cols[0], int(cols[1]))] = (float(cols[4]), other)
    return out


def before_after(before: list[str], after: list[str], tool: str) -> list[str]:
    """The Markdown table of two runs side by side, per family (formulas both tools
    finished in both runs)."""
    b, a = rows(before, tool), rows(after, tool)
    fams: dict[str, list[float]] = {}
    for key in b:
        if key in a:
            f = fams.setdefault(key[0], [0, 0.0, 0.0, 0.0, 0.0])
            f[0] += 1
            f[1] += b[key][0]
            f[2] += b[key][1]
            f[3] += a[key][0]
            f[4] += a[key][1]
    head = (f"| family | formulas | before: hrspec s | {tool} s | hrspec / {tool} "
            f"| after: hrspec s | {tool} s | hrspec / {tool} | hrspec after / before |")
    out = [head, "|---" * (head.count("|") - 1) + "|"]
    tot = [0, 0.0, 0.0, 0.0, 0.0]
    for name, f in list(fams.items()) + [("all", tot)]:
        if name != "all":
            tot[:] = [x + y for x, y in zip(tot, f)]
        out.append(f"| {name} | {f[0]} | {f[1]:.3f} | {f[2]:.3f} | {f[1] / max(f[2], 1e-9):.2f} "
                   f"| {f[3]:.3f} | {f[4]:.3f} | {f[3] / max(f[4], 1e-9):.2f} "
                   f"| {f[3] / max(f[1], 1e-9):.2f} |")
    return out


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if "--after" in argv:
        k = argv.index("--after")
        tool = argv[argv.index("--tool") + 1] if "--tool" in argv else "Lydia"
        read = [open(x, encoding="utf-8").read().splitlines() for x in (argv[0], argv[k + 1])]
        print("\n".join(before_after(read[0], read[1], tool)))
        return 0
    text = open(argv[0], encoding="utf-8").read() if argv else sys.stdin.read()
    lines = text.splitlines()
    for tool in TOOLS:
        fams = parse(lines, tool)
        if any(f.both for f in fams.values()):
            print("\n".join(table(fams, tool)) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
