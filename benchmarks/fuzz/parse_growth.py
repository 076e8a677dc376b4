"""How formula parsing time grows with the input, up to the formula limits.

    python benchmarks/fuzz/parse_growth.py

Prints CPU seconds of ``parse_formula`` on nested parentheses and long conjunctions of growing
length and the ratio between consecutive rows (linear growth gives ~2 per doubling, quadratic
~4). Not a test: speed is measured here, the limits themselves are tested in tests/grammar.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from hrspec.grammar.formula import parse_formula  # noqa: E402


def cpu(text: str, repeat: int = 3) -> float:
    """Least CPU seconds of ``repeat`` parses of ``text``."""
    best = float("inf")
    for _ in range(repeat):
        t = time.process_time()
        parse_formula(text)
        best = min(best, time.process_time() - t)
    return best


def main() -> None:
    shapes = {
        "nested ( )": lambda n: "(" * n + "a" + ")" * n,
        "a & b & ...": lambda n: " & ".join(["a", "b"] * (n // 2)),
    }
    print(f"{'shape':<14}{'n':>8}{'cpu s':>10}{'ratio':>8}")
    for name, make in shapes.items():
        last = None
        for n in (2_000, 4_000, 8_000, 16_000):
            t = cpu(make(n))
            ratio = f"{t / last:.1f}" if last else ""
            print(f"{name:<14}{n:>8}{t:>10.4f}{ratio:>8}")
            last = max(t, 1e-6)


if __name__ == "__main__":
    main()
