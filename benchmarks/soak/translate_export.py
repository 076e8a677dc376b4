"""Soak test: many LTLf → DFA translations and exports in ONE process.

A child process translates ``--n`` formulas (random formulas over 1–8 atoms, and every
``--family-every``-th one a formula of the benchmark families: ``F p1 & … & F pn``,
``G(p1 -> F q1) & …``, ``G p1 & … & G pn`` (release form), ``p1 U (p2 U …)``, nested
``F(p1 & X[!] F …)``, a modulo counter, ``(G F)``-style conjunctions) and exports each DFA
as JSON, DOT or HOA in turn; every ``--check-every``-th DFA is also read back from its JSON
text and compared with the translator's DFA on random words.  With ``--families DIR`` the
formulas of ``DIR/*.ltlf`` (one per line, ``#`` comments, bare ``X`` read as strong next)
join the family list.

The parent process reports the child's exit status (an abort in CUDD is a signal, e.g.
``-6``), the lines of the child's stderr saying that BDD nodes were still referenced upon
shutdown, the child's peak memory (``resource.getrusage``), CPU time, and the child's own
counts: translations, exports, formulas over ``--max-states``, other errors, read-back
mismatches, the BDD nodes and dd ``Function`` objects still alive after everything was
dropped, and the number of formula nodes interned by :mod:`hrspec.logic.ast` (its table keeps
every node ever built, which is most of the memory growth of a long run).

Usage::

    python benchmarks/soak/translate_export.py                 # 100,000 formulas
    python benchmarks/soak/translate_export.py --n 2000        # a quick run
    python benchmarks/soak/translate_export.py --out benchmarks/soak/result.json
"""

from __future__ import annotations

import argparse
import json
import os
import random
import resource
import subprocess
import sys
import time
from pathlib import Path

# --- formulas ----------------------------------------------------------------------------------

_UNARY = ["!", "X[!] ", "WX ", "F ", "G "]
_BINARY = ["&", "|", "->", "<->", "U", "R", "W", "M"]


def random_formula(rng: random.Random) -> str:
    """A random LTLf formula (text) over 1–8 atoms ``p1 … pk``: 1–3 conjuncts of depth ≤ 3."""
    atoms = [f"p{k}" for k in range(1, rng.randint(1, 8) + 1)]

    def build(depth: int) -> str:
        r = rng.random()
        if depth == 0 or r < 0.2:
            return rng.choice(atoms) if rng.random() < 0.95 else rng.choice(["true", "false"])
        if r < 0.55:
            return rng.choice(_UNARY) + "(" + build(depth - 1) + ")"
        return "(" + build(depth - 1) + ") " + rng.choice(_BINARY) + " (" + build(depth - 1) + ")"

    parts = [build(3) for _ in range(rng.randint(1, 3))]
    # make sure every atom drawn for this formula has a chance to occur
    if rng.random() < 0.5:
        parts.append("F " + rng.choice(atoms))
    return " & ".join(parts)


def _conj(template: str, n: int) -> str:
    return " & ".join(template.format(i=i) for i in range(1, n + 1))


def _nest(inner: str, outer: str, n: int) -> str:
    s = inner.format(i=n)
    for i in range(n - 1, 0, -1):
        s = outer.format(i=i, s=s)
    return s


def family_formulas(extra_dir: Path | None = None) -> list[str]:
    """The family formulas (small to medium sizes: the medium ones are those whose exports
    used to abort)."""
    fams: list[str] = []
    fams += [_conj("F(p{i})", n) for n in range(1, 10)]                      # conj_F
    fams += [_conj("G(p{i} -> F q{i})", n) for n in range(1, 7)]             # response
    fams += [_conj("G(p{i})", n) for n in range(1, 10)]                      # release_conj
    fams += [_nest("p{i}", "p{i} U ({s})", n) for n in range(2, 13)]         # until chain
    fams += [_nest("F p{i}", "F(p{i} & X[!] {s})", n) for n in range(2, 9)]  # nested F/X[!]
    # counter: p1 toggles at every step, carries into p2 when it falls, …
    for n in range(1, 10):
        parts = ["!p1", "G(p1 <-> WX !p1)"] + [
            f"G((p{i} & !X[!] p{i}) -> (p{i + 1} <-> WX !p{i + 1}))" for i in range(1, n)]
        fams.append(" & ".join(parts))
    fams += [_conj("G(F(p{i}))", n) for n in range(1, 8)]
    if extra_dir is not None:
        for path in sorted(extra_dir.glob("*.ltlf")):
            for line in path.read_text(encoding="utf-8").splitlines():
                line = line.strip()
                if line and not line.startswith("#"):
                    fams.append("strong:" + line)
    return fams


# --- the child ---------------------------------------------------------------------------------


def _random_words(atoms, rng, count=20, max_len=10):
    return [tuple(frozenset(a for a in atoms if rng.random() < 0.4)
                  for _ in range(rng.randint(0, max_len))) for _ in range(count)]


def child(args: argparse.Namespace) -> int:
    import gc

    from hrspec.automata.bdd import manager
    from hrspec.formats.automaton import from_json, to_hoa, to_json
    from hrspec.render import to_dot
    from hrspec.errors import HrspecError, LimitExceededError
    from hrspec.grammar.formula import parse_formula
    from hrspec.logic import ast
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    if args.gc_threshold:
        gc.set_threshold(args.gc_threshold)
    rng = random.Random(args.seed)
    fams = family_formulas(Path(args.families) if args.families else None)
    exporters = [("json", to_json), ("dot", to_dot), ("hoa", to_hoa)]
    counts = {"translations": 0, "exports": {"json": 0, "dot": 0, "hoa": 0},
              "family_formulas": 0, "over_max_states": 0, "errors": 0, "unexpected": 0,
              "read_back_checks": 0, "read_back_mismatches": 0, "output_chars": 0}
    first_errors: list[str] = []
    t0 = time.process_time()
    wall0 = time.perf_counter()
    fam_i = 0
    for i in range(args.n):
        if args.family_every and i % args.family_every == 0:
            text = fams[fam_i % len(fams)]
            fam_i += 1
            counts["family_formulas"] += 1
        else:
            text = random_formula(rng)
        mode = None
        if text.startswith("strong:"):
            text, mode = text[len("strong:"):], "strong"
        try:
            f = parse_formula(text, logic="ltlf", next_mode=mode)
            dfa = ltlf_to_dfa(f, max_states=args.max_states)
            counts["translations"] += 1
            name, export = exporters[i % 3]
            out = export(dfa)
            counts["exports"][name] += 1
            counts["output_chars"] += len(out)
            if args.check_every and i % args.check_every == 0:
                back = from_json(out if name == "json" else to_json(dfa))
                counts["read_back_checks"] += 1
                if any(back.accepts(w) != dfa.accepts(w)
                       for w in _random_words(dfa.atoms, rng)):
                    counts["read_back_mismatches"] += 1
                    if len(first_errors) < 5:
                        first_errors.append(f"read-back mismatch: {text}")
        except LimitExceededError:
            counts["over_max_states"] += 1
        except HrspecError as exc:
            counts["errors"] += 1
            if len(first_errors) < 5:
                first_errors.append(f"{type(exc).__name__}: {exc} [{text}]")
        except Exception as exc:  # noqa: BLE001 - the soak counts every kind of failure
            counts["unexpected"] += 1
            if len(first_errors) < 5:
                first_errors.append(f"{type(exc).__name__}: {exc} [{text}]")
        if args.progress and (i + 1) % args.progress == 0:
            rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
            print(json.dumps({"progress": i + 1, "cpu_s": round(time.process_time() - t0, 1),
                              "peak_rss_kib": rss, "live_bdd_nodes": len(manager()),
                              "interned_formulas": len(ast._TABLE)}),
                  flush=True)
    dfa = f = out = back = None  # noqa: F841 - drop the last automaton before counting
    del dfa, f, out, back
    gc.collect()
    import dd.cudd

    alive = sum(1 for o in gc.get_objects() if isinstance(o, dd.cudd.Function))
    result = {"n": args.n, **counts, "first_errors": first_errors,
              "cpu_s": round(time.process_time() - t0, 2),
              "wall_s": round(time.perf_counter() - wall0, 2),
              "peak_rss_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
              "live_bdd_nodes_at_end": len(manager()), "live_functions_at_end": alive,
              # the formula AST interns every node it ever built (a strong table)
              "interned_formulas_at_end": len(ast._TABLE)}
    print("RESULT " + json.dumps(result), flush=True)
    return 0


# --- the parent --------------------------------------------------------------------------------


def parent(args: argparse.Namespace) -> int:
    cmd = [sys.executable, os.path.abspath(__file__), "--child", "--n", str(args.n),
           "--seed", str(args.seed), "--max-states", str(args.max_states),
           "--family-every", str(args.family_every), "--check-every", str(args.check_every),
           "--progress", str(args.progress), "--gc-threshold", str(args.gc_threshold)]
    if args.families:
        cmd += ["--families", args.families]
    started = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    result = None
    assert proc.stdout is not None and proc.stderr is not None
    for line in proc.stdout:
        if line.startswith("RESULT "):
            result = json.loads(line[len("RESULT "):])
        else:
            print(line.rstrip(), file=sys.stderr, flush=True)
    stderr = proc.stderr.read()
    rc = proc.wait()
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    leak_lines = [ln for ln in stderr.splitlines() if "referenced upon shutdown" in ln]
    report = {
        "python": sys.version.split()[0],
        "dd": _dd_version(),
        "child_exit_status": rc,
        "aborted": rc < 0,
        "abort_signal": -rc if rc < 0 else None,
        "shutdown_leak_messages": len(leak_lines),
        "child_peak_rss_mib": round(usage.ru_maxrss / 1024, 1),
        "child_cpu_s": round(usage.ru_utime + usage.ru_stime, 1),
        "wall_s": round(time.perf_counter() - started, 1),
        "child": result,
        "child_stderr_tail": stderr[-2000:],
    }
    text = json.dumps(report, indent=2)
    print(text)
    if args.out:
        Path(args.out).write_text(text + "\n", encoding="utf-8")
    ok = (rc == 0 and not leak_lines and result is not None and result["unexpected"] == 0
          and result["read_back_mismatches"] == 0)
    return 0 if ok else 1


def _dd_version() -> str:
    try:
        import dd

        return dd.__version__
    except Exception:  # noqa: BLE001 - informational only
        return "?"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=100_000, help="formulas to translate and export")
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--max-states", type=int, default=2000,
                    help="per-formula state limit (formulas over it are counted, not failures)")
    ap.add_argument("--family-every", type=int, default=250,
                    help="every k-th formula is a family formula (0: none)")
    ap.add_argument("--check-every", type=int, default=50,
                    help="every k-th DFA is read back from JSON and compared (0: never)")
    ap.add_argument("--families", help="a directory of *.ltlf files to add to the families")
    ap.add_argument("--progress", type=int, default=10_000, help="progress line every k formulas")
    ap.add_argument("--gc-threshold", type=int, default=0,
                    help="Python's gc generation-0 threshold in the child (0: default)")
    ap.add_argument("--out", help="also write the report (JSON) to this file")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.n < 0:
        ap.error("--n must be >= 0")
    return child(args) if args.child else parent(args)


if __name__ == "__main__":
    sys.exit(main())
