"""BDD ownership (see :mod:`hrspec.automata.bdd`): exports of medium DFAs do not crash CUDD,
guard covers are never stale, no BDD lives in a reference cycle, nothing is left referenced
at shutdown.

The crash killed the process (SIGABRT in CUDD), so every check that could meet it runs in a
child process and reads its exit status.
"""

from __future__ import annotations

import gc
import json
import random
import re
import subprocess
import sys
import textwrap

import dd.cudd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.automata.bdd import manager, var
from hrspec.automata.guards import guard_cubes
from hrspec.formats.automaton import from_json, to_hoa, to_json
from hrspec.render import to_dot
from hrspec.grammar.formula import parse_formula
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.ltlf_text import ltlf_to_dfa

F8 = " & ".join(f"F(p{i})" for i in range(1, 9))
RESPONSE6 = " & ".join(f"G(p{i} -> F q{i})" for i in range(1, 7))

# --- readers of the three text formats (independent of hrspec's writers) --------------------


def _test_of(text: str):
    """The test of a guard printed as a sum of products (``a & !b | c``, ``true``,
    ``false``), as a function of the letter."""
    t = _COMPILED.get(text)
    if t is None:
        if text in ("true", "false"):
            expr = text.capitalize()
        else:
            expr = " or ".join(
                "(" + " and ".join(f"({lit[1:]!r} not in L)" if lit.startswith("!")
                                   else f"({lit!r} in L)" for lit in cube.split(" & ")) + ")"
                for cube in text.split(" | "))
        t = _COMPILED[text] = eval("lambda L: " + expr)
    return t


_COMPILED: dict[str, object] = {}


class _Explicit:
    """An automaton read back from text: ``edges[q]`` is a list of (guard test, target)."""

    def __init__(self, initial, accepting, edges):
        self.initial, self.accepting, self.edges = initial, accepting, edges
        self.memo: dict = {}

    def run(self, word) -> int:
        q = self.initial
        for letter in word:
            key = (q, letter)
            t = self.memo.get(key)
            if t is None:
                hits = [t for test, t in self.edges[q] if test(letter)]
                assert len(hits) == 1, f"state {q}: {len(hits)} edges on {sorted(letter)}"
                t = self.memo[key] = hits[0]
            q = t
        return q

    def accepts(self, word) -> bool:
        return self.run(word) in self.accepting


def read_json(text: str) -> _Explicit:
    data = json.loads(text)
    edges = {s["id"]: [] for s in data["states"]}
    for e in data["edges"]:
        edges[e["from"]].append((_test_of(e["guard"]), e["to"]))
    acc = {s["id"] for s in data["states"] if s["accepting"]}
    return _Explicit(data["initial"], acc, edges)


def read_dot(text: str) -> _Explicit:
    edges: dict[int, list] = {}
    acc: set[int] = set()
    initial = None
    for line in text.splitlines():
        if m := re.fullmatch(r"\s*(\d+) \[shape=(circle|doublecircle)\];", line):
            edges.setdefault(int(m[1]), [])
            if m[2] == "doublecircle":
                acc.add(int(m[1]))
        elif m := re.fullmatch(r"\s*__start -> (\d+);", line):
            initial = int(m[1])
        elif m := re.fullmatch(r'\s*(\d+) -> (\d+) \[label="(.*)"\];', line):
            text = m[3].replace('\\"', '"').replace("\\\\", "\\")
            edges.setdefault(int(m[1]), []).append((_test_of(text), int(m[2])))
    assert initial is not None and edges, "no automaton in the DOT text"
    return _Explicit(initial, acc, edges)


def read_hoa(text: str) -> _Explicit:
    """A finite-word automaton in the ``alive`` convention: a word is accepted iff reading
    it with ``alive`` true, then one letter with ``alive`` false (and no atom true), reaches
    a Büchi state."""
    head, body = text.split("--BODY--")
    aps = re.findall(r'"([^"]*)"', re.search(r"^AP: \d+(.*)$", head, re.M)[1])
    alive = aps[-1]  # to_hoa puts the alive proposition last
    start = int(re.search(r"^Start: (\d+)", head, re.M)[1])
    edges: dict[int, list] = {}
    marked: set[int] = set()
    q = None
    for line in body.splitlines():
        if m := re.fullmatch(r"State: (\d+)( \{0\})?", line.strip()):
            q = int(m[1])
            edges[q] = []
            if m[2]:
                marked.add(q)
        elif m := re.fullmatch(r"\[(.*)\] (\d+)", line.strip()):
            py = {"!": " not ", "&": " and ", "|": " or ", "(": "(", ")": ")", "t": " True ",
                  "f": " False "}
            expr = "".join(py[t] if t in py else f"({aps[int(t)]!r} in L)"
                           for t in re.findall(r"\d+|[!&|()tf]", m[1]))
            test = _COMPILED.get(expr)
            if test is None:
                test = _COMPILED[expr] = eval("lambda L: " + expr)
            edges[q].append((test, int(m[2])))
    dead = frozenset()  # the letter after the word: alive (and every atom) false
    accepting = {p for p in edges if any(test(dead) and t in marked for test, t in edges[p])}
    live = {p: [(lambda letter, test=test: test(letter | {alive}), t) for test, t in out]
            for p, out in edges.items()}
    return _Explicit(start, accepting, live)


READERS = {"json": read_json, "dot": read_dot, "hoa": read_hoa}

_DFAS: dict[str, object] = {}


def translated(formula: str):
    """The translator's DFA of ``formula`` in this process (once per formula)."""
    d = _DFAS.get(formula)
    if d is None:
        d = _DFAS[formula] = ltlf_to_dfa(formula)
    return d


def random_words(atoms, count, rng, max_len=12, p=0.35):
    return [tuple(frozenset(a for a in atoms if rng.random() < p)
                  for _ in range(rng.randint(0, max_len))) for _ in range(count)]


def _run(code: str, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True,
                          text=True, timeout=timeout)


# --- the exports ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def exports():
    """The issue's failing exports, produced by child processes running in parallel: the
    CLI for ``F p1 & ... & F p8`` in the three formats, a script for the response formula."""
    cli = {fmt: subprocess.Popen([sys.executable, "-m", "hrspec", "ltlf2dfa", "-f", F8,
                                  "-o", fmt], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True) for fmt in READERS}
    script = subprocess.Popen([sys.executable, "-c", textwrap.dedent(f"""
        import json
        from hrspec.formats.automaton import to_hoa, to_json
        from hrspec.render import to_dot
        from hrspec.grammar.formula import parse_formula
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa
        d = ltlf_to_dfa(parse_formula({RESPONSE6!r}, logic="ltlf"))
        print(json.dumps({{"json": to_json(d), "dot": to_dot(d), "hoa": to_hoa(d)}}))
        """)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    out = {}
    for fmt, proc in cli.items():
        stdout, stderr = proc.communicate(timeout=300)
        out[(F8, fmt)] = (proc.returncode, stdout, stderr)
    stdout, stderr = script.communicate(timeout=300)
    texts = json.loads(stdout) if script.returncode == 0 else {}
    for fmt in READERS:
        out[(RESPONSE6, fmt)] = (script.returncode, texts.get(fmt, ""), stderr)
    return out


@pytest.mark.slow
@pytest.mark.parametrize("formula", [F8, RESPONSE6], ids=["conj_F8", "response6"])
@pytest.mark.parametrize("fmt", sorted(READERS))
def test_medium_dfa_exports_and_reads_back_the_same_language(exports, formula, fmt):
    rc, text, stderr = exports[(formula, fmt)]
    assert rc == 0, f"exit status {rc}: {stderr[-500:]}"
    assert "referenced" not in stderr
    explicit = READERS[fmt](text)
    dfa = translated(formula)
    assert len(explicit.edges) >= dfa.num_states
    rng = random.Random(f"{formula}/{fmt}")
    words = random_words(dfa.atoms, 80, rng)
    words += [tuple(frozenset([a]) for a in dfa.atoms)]  # every atom once: accepted by both
    verdicts = [dfa.accepts(w) for w in words]
    assert any(verdicts) and not all(verdicts)  # the words tell accepted from rejected
    assert [explicit.accepts(w) for w in words] == verdicts


# --- guard_cubes ------------------------------------------------------------------------------

ATOMS = ("a", "b", "c", "d", "e")


def _from_table(bits: int, atoms=ATOMS):
    bdd = manager()
    g = bdd.false
    for m in range(2 ** len(atoms)):
        if bits >> m & 1:
            cube = bdd.true
            for i, a in enumerate(atoms):
                cube &= var(a) if m >> i & 1 else ~var(a)
            g |= cube
    return g


def _cover(cubes):
    bdd = manager()
    g = bdd.false
    for cube in cubes:
        c = bdd.true
        for a, pos in cube:
            c &= var(a) if pos else ~var(a)
        g |= c
    return g


def _check_cover(g, atoms=ATOMS):
    bdd = manager()
    cubes = guard_cubes(g, atoms)
    assert _cover(cubes) == g
    for cube in cubes:
        names = [a for a, _ in cube]
        assert names == sorted(set(names))
    for i in range(len(cubes)):  # irredundant: no cube is covered by the others
        assert _cover(cubes[:i] + cubes[i + 1:]) != g
    if g == bdd.false:
        assert cubes == []
    if g == bdd.true:
        assert cubes == [[]]


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2 ** 32 - 1), st.integers(0, 2 ** 32 - 1))
def test_guard_cubes_cover_exactly_their_guard(x, y):
    # several calls on related guards per example, hundreds in this process: a memo entry
    # that outlived its nodes would give some guard another guard's cover
    g, h = _from_table(x), _from_table(y)
    for u in (g, h, ~g, g & h, g | h, g & ~h, g.equiv(h)):
        _check_cover(u)


def test_guard_cubes_many_calls_with_frequent_collections_in_a_child():
    # Python's cyclic collector on (nearly) every allocation: a BDD kept in a reference
    # cycle would be freed inside dd's wrapping of a CUDD result and abort CUDD
    res = _run("""
        import gc, random
        gc.set_threshold(1)
        from hrspec.automata.bdd import manager, var
        from hrspec.automata.guards import guard_cubes
        bdd = manager()
        atoms = [f"x{k}" for k in range(10)]
        rng = random.Random(3)
        for i in range(150):
            g = bdd.false
            for _ in range(rng.randint(0, 14)):
                c = bdd.true
                for a in rng.sample(atoms, rng.randint(2, 6)):
                    c &= var(a) if rng.random() < 0.5 else ~var(a)
                g |= c
            for _ in range(3):  # again: the same intermediate covers
                cover = bdd.false
                for cube in guard_cubes(g, atoms):
                    c = bdd.true
                    for a, pos in cube:
                        c &= var(a) if pos else ~var(a)
                    cover |= c
                assert cover == g, i
        print("ok")
        """)
    assert res.returncode == 0 and res.stdout.strip() == "ok", res.stderr[-800:]


# --- ownership: no cycles, nothing referenced at shutdown --------------------------------------


def test_no_bdd_is_left_in_a_reference_cycle():
    """Translations, exports, JSON input and DBA construction leave every BDD ``Function``
    to reference counting (none is reachable only through a cycle)."""
    was = gc.isenabled()
    gc.collect()
    gc.disable()
    gc.set_debug(gc.DEBUG_SAVEALL)
    try:
        for f in ["F(p1) & F(p2) & F(p3)", "G(p1 -> F q1) & G(p2 -> F q2)",
                  "a U (b & X[!] c)", "!(a U b) | G F c"]:
            d = ltlf_to_dfa(f)
            for text in (to_json(d), to_dot(d), to_hoa(d)):
                assert text
            from_json(to_json(d))
        to_hoa(ltl_to_dba(parse_formula("G(a -> F b)", logic="ltl")))
        del d
        gc.collect()
        leaked = [o for o in gc.garbage if isinstance(o, (dd.cudd.Function, dd.cudd.BDD))]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
        if was:
            gc.enable()
    assert leaked == []


@pytest.mark.slow
def test_a_long_translate_and_export_run_leaves_nothing_referenced_at_shutdown():
    res = _run("""
        import gc, random
        gc.set_threshold(50)
        from hrspec.formats.automaton import from_json, to_hoa, to_json
        from hrspec.render import to_dot
        from hrspec.errors import LimitExceededError
        from hrspec.grammar.formula import parse_formula
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa
        rng = random.Random(15)
        UN = ["!", "X[!] ", "WX ", "F ", "G "]
        BIN = ["&", "|", "->", "U", "R", "W"]
        def formula(atoms, depth):
            if depth == 0 or rng.random() < 0.25:
                return rng.choice(atoms)
            if rng.random() < 0.4:
                return rng.choice(UN) + "(" + formula(atoms, depth - 1) + ")"
            return ("(" + formula(atoms, depth - 1) + ") " + rng.choice(BIN) + " ("
                    + formula(atoms, depth - 1) + ")")
        done = 0
        for i in range(300):
            atoms = [f"p{k}" for k in range(1, rng.randint(1, 8) + 1)]
            f = " & ".join(formula(atoms, 3) for _ in range(rng.randint(1, 3)))
            try:
                d = ltlf_to_dfa(parse_formula(f, logic="ltlf"), max_states=500)
            except LimitExceededError:
                continue
            to_dot(d), to_hoa(d)
            assert from_json(to_json(d)).num_states == d.num_states
            done += 1
        print(done)
        """, timeout=300)
    assert res.returncode == 0, res.stderr[-800:]
    assert int(res.stdout) >= 250
    assert "referenced upon shutdown" not in res.stderr
    assert res.stderr == ""
