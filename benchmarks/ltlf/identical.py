"""Fingerprints of the DFAs hrspec's LTLf translator returns, to check that a change of the
translator's internals leaves every output identical (diagram, numbering, accepting states,
label, atoms).

Run it once with the tree before the change and once with the tree after it, each in its own
process, and compare the two files::

    python benchmarks/ltlf/identical.py --tree OLD --out old.txt [--random 1500] [--timeout 3]
    python benchmarks/ltlf/identical.py --tree NEW --only old.txt --out new.txt
    cmp old.txt new.txt

``--paths compiled`` runs every product and minimisation through the compiled kernels
(``--paths python``: none), whatever their size.

Formulas: every line of ``families/``, the generated families, and ``--random`` formulas of
:func:`generated.random_formula` (seed ``--seed``).  A formula that takes more than
``--timeout`` seconds of CPU is written as ``skip``; with ``--only FILE`` only the formulas
that FILE did not skip are translated.
"""

from __future__ import annotations

import argparse
import hashlib
import random
import resource
import signal
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


class _Timeout(Exception):
    pass


def _alarm(signum, frame):  # noqa: ARG001
    raise _Timeout


def todo(seed: int, count: int) -> list[tuple[str, str]]:
    """``(name, text)`` of every formula, in hrspec syntax with bare ``X`` strong."""
    from generated import GENERATED, random_formula

    out = []
    for path in sorted((HERE / "families").glob("*.ltlf")):
        lines = [ln for ln in path.read_text(encoding="utf-8").splitlines()
                 if ln.strip() and not ln.lstrip().startswith("#")]
        out += [(f"{path.stem}:{i}", ln) for i, ln in enumerate(lines, start=1)]
    for name, (make, sizes) in GENERATED.items():
        out += [(f"{name}:{n}", make(n)) for n in sizes]
    rng = random.Random(seed)
    out += [(f"random:{i}", random_formula(rng)) for i in range(count)]
    return out


def fingerprint(dfa) -> str:
    """A hash of everything the DFA shows: atoms, initial and accepting states, label and
    the diagram (level order, nodes and roots)."""
    d = dfa.diagram
    text = repr((dfa.atoms, dfa.initial, sorted(dfa.accepting), dfa.label, d.atoms, d.nodes,
                 d.roots))
    return f"{len(d.roots)} {hashlib.sha256(text.encode()).hexdigest()[:20]}"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--tree", required=True, help="the directory holding the hrspec package")
    ap.add_argument("--out", required=True)
    ap.add_argument("--random", type=int, default=1500)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--timeout", type=float, default=3.0)
    ap.add_argument("--only", default="")
    ap.add_argument("--paths", choices=("auto", "compiled", "python"), default="auto",
                    help="products and minimisations: as the translator chooses, all by the "
                         "compiled kernels, or all in Python (trees that have them)")
    args = ap.parse_args(argv)
    sys.path.insert(0, str(Path(args.tree).resolve()))
    sys.path.insert(1, str(HERE))
    import hrspec
    from hrspec.grammar.formula import parse_formula
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    if args.paths != "auto":
        from hrspec.automata import diagram

        diagram.JIT_MIN_NODES = 0 if args.paths == "compiled" else 1 << 60
        diagram.JIT_LOAD_AFTER = diagram.JIT_LOAD_AFTER_NUMBA = 0.0
    print(f"# hrspec from {Path(hrspec.__file__).parent}", file=sys.stderr)
    skip: set[str] = set()
    if args.only:
        for line in Path(args.only).read_text().splitlines():
            name, _, rest = line.partition(" ")
            if rest == "skip":
                skip.add(name)
    signal.signal(signal.SIGVTALRM, _alarm)
    lines = []
    for name, text in todo(args.seed, args.random):
        if name in skip:
            lines.append(f"{name} skip")
            continue
        f = parse_formula(text, logic="ltlf", next_mode="strong")
        signal.setitimer(signal.ITIMER_VIRTUAL, args.timeout if not args.only else 0)
        try:
            lines.append(f"{name} {fingerprint(ltlf_to_dfa(f))}")
        except _Timeout:
            lines.append(f"{name} skip")
        finally:
            signal.setitimer(signal.ITIMER_VIRTUAL, 0)
    Path(args.out).write_text("\n".join(lines) + "\n")
    cpu = resource.getrusage(resource.RUSAGE_SELF).ru_utime
    print(f"# {len(lines)} formulas, {sum(ln.endswith(' skip') for ln in lines)} skipped, "
          f"{cpu:.1f} s CPU", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
