"""hrspec's LTLf → minimal DFA against MONA (through LTLf2DFA's MONA encoding) and Lydia,
formula by formula, interleaved in one run.

For every formula: hrspec's in-process CPU time for ``ltlf_to_dfa`` (parsing excluded; the
translator is warmed up once), then the CPU time of the ``mona`` process on the program
LTLf2DFA writes for the formula (its Python side excluded: "the MONA call"), then the CPU
time of a ``lydia`` process on the formula (optional, ``--lydia PATH`` or ``LYDIA=PATH``),
the state counts and the ratios hrspec / tool.  MONA's count is less its extra initial
state; Lydia's (``lydia -s``) is that of its minimal complete DFA, sink included, as
hrspec's.  Formulas come from the files of ``families/`` (one per line, bare ``X`` strong)
and from :mod:`generated`; they are printed in LTLf2DFA's syntax for MONA (``W``, ``M``,
``N`` rewritten) and in Lydia's syntax for Lydia (:func:`to_lydia`).

All formulas run in one hrspec process, which keeps what it keeps between translations (the
minimal automata of parts of the same shape; ``--forget-parts`` empties that memory before
each formula); with ``--kernels auto`` the row of the formula during which the process
loaded the compiled kernels says so, with the CPU time of the loading (part of its time)
and the ratio without it.  The previous formula's automaton is freed before the clock
starts (freeing a large one costs more than translating a small formula).

Usage::

    python benchmarks/ltlf/compare.py [--families a,b] [--max-n N] [--timeout S] [--no-mona]
                                      [--lydia PATH] [--lydia-mem GB] [--check-lydia-syntax]
                                      [--kernels auto|loaded|off] [--forget-parts]

Needs ``pip install ltlf2dfa`` and the ``mona`` binary (Debian package ``mona``) for the
MONA columns, a ``lydia`` binary for the Lydia columns; missing tools print ``-``.  Every
row has the same columns (``-`` for none), so :mod:`summarize` can read it.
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


def _printer(simple: dict, atom, prefix: dict):
    """A fully parenthesised printer with the given constants, atom spelling and unary
    operators; ``W`` and ``M`` rewritten (neither target tool has both)."""
    infix = {Op.AND: " & ", Op.OR: " | ", Op.IMPLIES: " -> ", Op.IFF: " <-> ",
             Op.UNTIL: " U ", Op.RELEASE: " R "}

    def show(f: Formula) -> str:
        a = [show(k) for k in f.args]
        op = f.op
        if op in simple:
            return simple[op]
        if op is Op.ATOM:
            return atom(f.name)
        if op is Op.NOT:
            return f"!({a[0]})"
        if op in infix:
            return "(" + infix[op].join(f"({x})" for x in a) + ")"
        if op in prefix:
            return f"{prefix[op]}({a[0]})"
        if op is Op.WUNTIL:
            return f"((({a[0]}) U ({a[1]})) | G({a[0]}))"
        if op is Op.SRELEASE:
            return f"(({a[1]}) U (({a[0]}) & ({a[1]})))"
        raise ValueError(op)

    return show


_to_ltlf2dfa = _printer({Op.TRUE: "true", Op.FALSE: "false", Op.LAST: "WX(false)"}, str,
                        {Op.NEXT: "X", Op.WNEXT: "WX", Op.EVENTUALLY: "F", Op.ALWAYS: "G"})


def to_ltlf2dfa(f: Formula) -> str:
    """``f`` in LTLf2DFA's syntax (derived operators rewritten)."""
    return _to_ltlf2dfa(f)


_LYDIA_NAME = re.compile(r"[a-z_][a-z0-9_]*")
_LYDIA_WORDS = frozenset({"tt", "ff", "true", "false", "last", "end"})


def lydia_atom(name: str) -> str:
    """``name`` as a Lydia atom: bare if Lydia's lexer reads it as one, else quoted."""
    if _LYDIA_NAME.fullmatch(name) and name not in _LYDIA_WORDS:
        return name
    for quote in ('"', "'"):
        if not any(c in name for c in quote + "\t\r\n"):
            return f"{quote}{name}{quote}"
    raise ValueError(f"atom {name!r} cannot be written in Lydia's syntax")


_to_lydia = _printer({Op.TRUE: "!(false)", Op.FALSE: "false", Op.LAST: "X(false)"},
                     lydia_atom,
                     {Op.NEXT: "X[!]", Op.WNEXT: "X", Op.EVENTUALLY: "F", Op.ALWAYS: "G"})


def to_lydia(f: Formula) -> str:
    """``f`` in Lydia's LTLf syntax, fully parenthesised, with the same meaning on every
    trace, the empty one included.

    Lydia's ``true`` and ``last`` are false on the empty trace where hrspec's are true, so
    ``true`` is written ``!(false)`` and ``last`` ``X(false)`` (Lydia's bare ``X`` is weak);
    ``W`` and ``M`` are rewritten (Lydia has neither).
    """
    return _to_lydia(f)


def child_cpu(cmd: list[str], timeout: float, mem_gb: float | None = None
              ) -> tuple[str | None, float, int]:
    """Run ``cmd``: ``(stdout and stderr, or None on timeout; CPU seconds; exit status)``.
    ``mem_gb`` bounds the child's address space."""
    def limit() -> None:
        if mem_gb:
            size = int(mem_gb * 2 ** 30)
            resource.setrlimit(resource.RLIMIT_AS, (size, size))

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            preexec_fn=limit)
    try:
        out, _ = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        out = None
        proc.communicate()
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out, cpu, proc.returncode


def lydia_time(formula: Formula, exe: str, timeout: float, mem_gb: float
               ) -> tuple[int | None, float | None, str]:
    """``(states, CPU seconds of the lydia process, note)``: ``lydia -l ltlf -s`` on
    :func:`to_lydia` of ``formula`` (read from a file; parsing included)."""
    with tempfile.NamedTemporaryFile("w", suffix=".ltlf", delete=False) as fh:
        fh.write(to_lydia(formula))  # no newline: Lydia's parser rejects one
    try:
        out, cpu, rc = child_cpu([exe, "-l", "ltlf", "-s", "-f", fh.name], timeout, mem_gb)
    finally:
        os.unlink(fh.name)
    if out is None:
        return None, None, f"lydia timeout {timeout:.0f}s"
    m = re.search(r"Number of states (\d+)", out)
    if m is None or rc != 0:
        last = out.strip().splitlines()[-1:] or [f"exit status {rc}"]
        why = "out of memory" if "bad_alloc" in out or "memory" in out.lower() else last[0]
        return None, None, f"lydia failed (rc={rc}: {why[:60]})"
    return int(m.group(1)), cpu, ""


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
        return None, None, f"mona failed after {cpu:.2f} s"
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


def check_lydia_syntax(todo: list[tuple[str, int, Formula]]) -> int:
    """Read every :func:`to_lydia` text back with hrspec's ``syntax="lydia"`` and check that
    its DFA is equivalent to the formula's; print the failures, return their number."""
    from hrspec.automata.ops import equivalent

    bad = 0
    for name, n, f in todo:
        back = parse_formula(to_lydia(f), logic="ltlf", syntax="lydia")
        same, word = equivalent(ltlf_to_dfa(f), ltlf_to_dfa(back))
        if not same:
            bad += 1
            print(f"{name} {n}: to_lydia changes the meaning (word {word})", flush=True)
    print(f"# to_lydia: {len(todo) - bad} of {len(todo)} formulas read back equivalent")
    return bad


HEADER = ("family", "n", "atoms", "states", "hrspec_s", "mona_st", "mona_s", "m_ratio",
          "lydia_st", "lydia_s", "l_ratio")


class Total:
    """Totals of hrspec against one tool over the formulas both finished."""

    def __init__(self, tool: str) -> None:
        self.tool, self.hrspec, self.other, self.both, self.slower = tool, 0.0, 0.0, 0, 0

    def add(self, secs: float, other: float | None) -> str:
        """Count one formula; its ratio as text (``-`` when the tool did not finish)."""
        if other is None:
            return "-"
        self.both += 1
        self.hrspec += secs
        self.other += other
        self.slower += secs > 1.2 * max(other, 1e-3)
        return f"{secs / max(other, 1e-3):.2f}"

    def line(self) -> str:
        return (f"# {self.both} formulas with both: hrspec {self.hrspec:.2f} s, {self.tool} "
                f"{self.other:.2f} s; hrspec slower than 1.2x {self.tool} ({self.tool} time "
                f"floored at 1 ms) on {self.slower}")


def _kernels(mode: str) -> list[float]:
    """Set up hrspec's compiled kernels as ``--kernels`` says; the CPU seconds of each
    loading by the translator itself are appended to the list returned (``auto``)."""
    from hrspec.automata import diagram

    loads: list[float] = []
    if mode == "off":
        diagram._JIT_STATE[:] = [None]
    elif mode == "loaded":
        t = time.process_time()
        diagram.load_kernels()
        print(f"# hrspec kernels loaded in {time.process_time() - t:.2f} s CPU (not timed)")
    else:
        load = diagram.load_kernels

        def timed_load():
            t = time.process_time()
            try:
                return load()
            finally:
                loads.append(time.process_time() - t)

        diagram.load_kernels = timed_load
    return loads


def _cell(value: object, fmt: str = "") -> str:
    return "-" if value is None else format(value, fmt)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--families", default="")
    ap.add_argument("--max-n", type=int, default=10 ** 9)
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--no-mona", action="store_true")
    ap.add_argument("--lydia", default=os.environ.get("LYDIA"),
                    help="the lydia binary (default: $LYDIA; none: no Lydia columns)")
    ap.add_argument("--lydia-mem", type=float, default=6.0,
                    help="address-space bound of a lydia process, GB")
    ap.add_argument("--kernels", choices=("auto", "loaded", "off"), default="auto",
                    help="hrspec's compiled product and minimisation kernels: as the "
                         "translator uses them (loaded by a translation after 0.8 s of its own "
                         "large products in Python, the loading timed with that formula), "
                         "loaded before the first formula "
                         "(not timed; its time is printed), or never")
    ap.add_argument("--forget-parts", action="store_true",
                    help="translate each formula with hrspec's memory of the parts of earlier "
                         "formulas emptied (as a process of its own would)")
    ap.add_argument("--check-lydia-syntax", action="store_true",
                    help="only check to_lydia on the formulas (no timing)")
    args = ap.parse_args(argv)
    todo = formulas(set(filter(None, args.families.split(","))), args.max_n)
    if args.check_lydia_syntax:
        return 1 if check_lydia_syntax(todo) else 0
    ltlf_to_dfa(parse_formula("F a & G b", logic="ltlf"))  # imports, managers
    loads = _kernels(args.kernels)
    if args.forget_parts:
        from hrspec.translators import ltlf2dfa as translator
    print(" ".join(f"{h:>9}" if k else f"{h:20}" for k, h in enumerate(HEADER)) + "  note",
          flush=True)
    mona, lydia = Total("MONA"), Total("Lydia")
    dfa = None
    for name, n, f in todo:
        if args.forget_parts:
            translator._PARTS.clear()
        dfa = None  # freeing the previous formula's automaton is not this one's time
        loaded = len(loads)
        t = time.process_time()
        dfa = ltlf_to_dfa(f)
        secs = time.process_time() - t
        mst, msecs, note = (None, None, "") if args.no_mona else mona_time(f, args.timeout)
        lst, lsecs, lnote = ((None, None, "") if not args.lydia
                             else lydia_time(f, args.lydia, args.timeout, args.lydia_mem))
        notes = [x for x in (note, lnote) if x]
        if len(loads) > loaded:
            without = ("" if msecs is None else
                       f"; ratio without it {(secs - loads[-1]) / max(msecs, 1e-3):.2f}")
            notes.append(f"hrspec kernels loaded here ({loads[-1]:.2f} s CPU of it{without})")
        for tool, st in (("mona", mst), ("lydia", lst)):
            if st is not None and st != dfa.num_states:
                notes.append(f"{tool} states differ ({st} vs {dfa.num_states})")
        row = [name, str(n), str(len(dfa.atoms)), str(dfa.num_states), f"{secs:.4f}",
               _cell(mst), _cell(msecs, ".3f"), mona.add(secs, msecs),
               _cell(lst), _cell(lsecs, ".3f"), lydia.add(secs, lsecs)]
        print(" ".join(f"{c:>9}" if k else f"{c:20}" for k, c in enumerate(row)) + "  "
              + "; ".join(notes), flush=True)
    for total in (mona, lydia):
        if total.both:
            print(total.line())
    return 0


if __name__ == "__main__":
    sys.exit(main())
