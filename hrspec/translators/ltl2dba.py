"""LTL → deterministic Büchi automaton for the syntactic recurrence class.

Supported formulas (after negation normal form and simplification) are the syntactic
recurrence formulas: Boolean combinations built with ``& | X G R W`` over co-safety
subformulas (literals with ``& | X F U M``) and safety subformulas, plus ``φ U ψ`` with ψ
co-safety and ``φ M ψ`` with φ co-safety (rewritten to ``(φ W ψ) & F ψ`` and
``(φ R ψ) & F φ``). ``G F p``, ``G (p -> F q)``, ``G safe``, ``F goal`` and their
conjunctions are in the class. Anything else raises
:class:`~hrspec.errors.UnsupportedFormulaError` naming the smallest offending subformula
and its class; ``F G p`` and other persistence shapes, which have no deterministic Büchi
automaton, say exactly that.

Construction (see ``docs/ltl2dba.md`` for the proof sketch):

* **Progression.** A state tracks, for each top-level conjunct φ_i, the formula that the
  rest of the word must satisfy (``af``, "after" function), as a BDD over one variable per
  temporal subformula, so states are identified up to propositional equivalence. ``G F g``
  is kept as a single prefix-independent variable (``G F g ≡ X G F g``), so it spawns no
  obligations.
* **Breakpoint rounds, one conjunct at a time.** Conjuncts that contain an eventuality get
  a phase; in phase i the automaton carries the *round formula* B: the co-safety part of
  conjunct i's state at the round start (each ``G F g`` replaced by ``F g``, every other
  ``G``/``R``/``W`` by ``true``), progressed letter by letter. When B becomes ``true`` the
  phase ends and the next begins (on the same letter if it can); after the last phase the
  automaton enters an accepting state. Safety violations lead to a rejecting sink. For
  ``G F p1 & ... & G F pn`` this is the classical round-robin counter.
* **Reduction.** Empty-language states are merged into one sink; accepting marks are
  normalised without changing the language (an accepting state all of whose cycles meet
  another accepting state may lose its mark, a rejecting state all of whose cycles meet an
  accepting state may gain one); then states are merged by partition refinement on
  (acceptance, successor blocks per guard). States are numbered in BFS order, edges visited
  in :func:`~hrspec.automata.bdd.guard_key` order.

Guards are BDDs: successors are found by picking a letter, computing its successor and the
exact set of letters with the same successor, never by enumerating letters.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from typing import Any

from hrspec.automata.bdd import Guard, guard_key, manager, pick_letter, var
from hrspec.automata.dfa import DBA
from hrspec.errors import LimitExceededError, UnsupportedFormulaError
from hrspec.graphs import strongly_connected_components
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op
from hrspec.logic.printer import to_str
from hrspec.translators._ltl2dba_classify import (
    COS,
    Prepared,
    is_gf,
    is_propositional,
    prepare,
    prop_guard,
)

__all__ = ["ltl_to_dba", "DEFAULT_MAX_STATES"]

DEFAULT_MAX_STATES = 100_000
_SINK = "sink"
_GREEDY_LIMIT = 20_000


class _Symbols:
    """BDD variables of the temporal subformulas and their one-step unfoldings."""

    def __init__(self, prep: Prepared) -> None:
        self.bdd = manager()
        self.flags = prep.flags
        self.cur: dict[Formula, str] = {}     # node -> current-state variable name
        self.nxt: dict[Formula, str] = {}     # node -> next-state variable name
        self.node_of: dict[str, Formula] = {}  # current variable name -> node
        self.now: dict[str, Guard] = {}       # current variable name -> unfolding (letters, next)
        self.proj: dict[str, Guard] = {}      # current variable name -> round-start projection
        self.to_cur: dict[str, str] = {}      # next name -> current name
        bdd = self.bdd
        struct: dict[Formula, Guard] = {}
        now: dict[Formula, Guard] = {}
        for node in A.postorder(prep.formula):
            op = node.op
            if op is Op.TRUE:
                struct[node] = now[node] = bdd.true
                continue
            if op is Op.FALSE:
                struct[node] = now[node] = bdd.false
                continue
            if op in (Op.AND, Op.OR):
                s, u = (bdd.true, bdd.true) if op is Op.AND else (bdd.false, bdd.false)
                for k in node.args:
                    if op is Op.AND:
                        s, u = s & struct[k], u & now[k]
                    else:
                        s, u = s | struct[k], u | now[k]
                struct[node], now[node] = s, u
                continue
            c, n = f"#ltl2dba.c{node.uid}", f"#ltl2dba.n{node.uid}"
            missing = [v for v in (c, n) if v not in bdd.vars]
            if missing:
                bdd.declare(*missing)
            self.cur[node], self.nxt[node] = c, n
            self.node_of[c] = node
            self.to_cur[n] = c
            nv = bdd.var(n)
            struct[node] = nv
            args = node.args
            if op is Op.ATOM:
                u = var(node.name)  # type: ignore[arg-type]
            elif op is Op.NOT:
                u = ~var(args[0].name)  # type: ignore[arg-type]
            elif op is Op.NEXT:
                u = struct[args[0]]
            elif op is Op.EVENTUALLY:
                u = now[args[0]] | nv
            elif op is Op.ALWAYS:
                u = nv if is_gf(node) else now[args[0]] & nv
            elif op is Op.UNTIL or op is Op.WUNTIL:
                u = now[args[1]] | (now[args[0]] & nv)
            elif op is Op.RELEASE or op is Op.SRELEASE:
                u = now[args[1]] & (now[args[0]] | nv)
            else:  # pragma: no cover - prepare() admits nothing else
                raise AssertionError(op)
            now[node] = u
            self.now[c] = u
        for node, c in self.cur.items():
            if self.flags[node] & COS:
                self.proj[c] = bdd.var(c)
            elif is_gf(node):
                self.proj[c] = bdd.var(self.cur[node.args[0]])
            else:
                self.proj[c] = bdd.true
        self._struct = struct

    def initial(self, conjuncts: list[Formula]) -> Guard:
        """The conjunction of subformulas ``conjuncts`` as a state (current-state variables)."""
        u = self.bdd.true
        for f in conjuncts:
            u &= self._struct[f]
        return self.rename(u)

    def step(self, u: Guard) -> Guard:
        """The state ``u`` unfolded by one letter: a BDD over atoms and next-state variables."""
        sup = self.bdd.support(u)
        if not sup:
            return u
        return self.bdd.let({v: self.now[v] for v in sup}, u)

    def project(self, u: Guard) -> Guard:
        """The co-safety round formula of state ``u`` (see the module docstring)."""
        sup = self.bdd.support(u)
        if not sup:
            return u
        return self.bdd.let({v: self.proj[v] for v in sup}, u)

    def rename(self, u: Guard) -> Guard:
        """Next-state variables renamed to current-state variables."""
        sup = self.bdd.support(u)
        if not sup:
            return u
        return self.bdd.let({v: self.to_cur[v] for v in sup}, u)

    def fix(self, u: Guard, letter: dict[str, bool]) -> Guard:
        """``u`` with the atoms set as in ``letter``."""
        sup = self.bdd.support(u)
        vals = {a: letter[a] for a in sup if a in letter}
        return self.bdd.let(vals, u) if vals else u

    def same(self, u: Guard, value: Guard) -> Guard:
        """The letters on which ``u`` (atoms and next variables) equals ``value`` (next only)."""
        bdd = self.bdd
        eq = u.equiv(value)
        qvars = {v for v in bdd.support(eq) if v in self.to_cur}
        return bdd.forall(qvars, eq) if qvars else eq


def _conjuncts(f: Formula) -> list[Formula]:
    return list(f.args) if f.op is Op.AND else [f]


def _has_eventuality(f: Formula) -> bool:
    return any(n.op in (Op.EVENTUALLY, Op.UNTIL, Op.SRELEASE) for n in A.postorder(f))


State = Any  # (tuple of BDDs, phase, round BDD, accepting) or _SINK


def _explore(prep: Prepared, atoms: tuple[str, ...], max_states: int
             ) -> tuple[list[State], list[dict[int, Guard]]]:
    """Reachable states of the construction and their edges (target -> guard)."""
    ex = _Exploration(prep, atoms, max_states)
    i = 0
    while i < len(ex.states):
        ex.edges.append(ex.expand(ex.states[i]))
        i += 1
    return ex.states, ex.edges


class _Exploration:
    """The states found so far (numbered as found, 0 initial) and the expansion of one."""

    def __init__(self, prep: Prepared, atoms: tuple[str, ...], max_states: int) -> None:
        self.prep, self.atoms, self.max_states = prep, atoms, max_states
        self.sym = _Symbols(prep)
        self.bdd = self.sym.bdd
        conj = _conjuncts(prep.formula)
        phased = [c for c in conj if _has_eventuality(c)]
        safe = [c for c in conj if not _has_eventuality(c)]
        parts: list[list[Formula]] = [[c] for c in phased] + ([safe] if safe else [])
        self.k = len(phased)
        S0 = tuple(self.sym.initial(part) for part in parts)
        start = self.make(S0, 0, self.sym.project(S0[0]) if self.k else self.bdd.true, True)
        self.index: dict[State, int] = {start: 0}
        self.states: list[State] = [start]
        self.edges: list[dict[int, Guard]] = []

    def make(self, S: tuple[Guard, ...], phase: int, B: Guard, acc: bool) -> State:
        if any(s == self.bdd.false for s in S) or B == self.bdd.false:
            return _SINK
        return (S, phase, B, acc or self.k == 0)

    def intern(self, s: State) -> int:
        i = self.index.get(s)
        if i is None:
            if len(self.states) >= self.max_states:
                raise LimitExceededError(
                    f"ltl2dba: more than {self.max_states} states for "
                    f"{to_str(self.prep.formula, 'ltl')} (raise max_states)")
            i = self.index[s] = len(self.states)
            self.states.append(s)
        return i

    def expand(self, st: State) -> dict[int, Guard]:
        """The edges of ``st`` (target -> guard), one letter class at a time."""
        sym, bdd = self.sym, self.bdd
        out: dict[int, Guard] = {}
        if st == _SINK:
            out[self.index[st]] = bdd.true
            return out
        S, phase, B, _acc = st
        TS = [sym.step(s) for s in S]
        TB = sym.step(B) if self.k else bdd.true
        fresh: dict[int, Guard] = {}
        sink = bdd.false
        for t in TS:
            sink |= sym.same(t, bdd.false)
        if sink != bdd.false:
            out[self.intern(_SINK)] = sink
        remaining = ~sink
        while remaining != bdd.false:
            values = pick_letter(remaining, self.atoms)
            if values is None:  # pragma: no cover - remaining is satisfiable
                raise AssertionError("no letter")
            letter = dict(zip(self.atoms, values))
            guard, succ = self._on_letter(S, phase, TS, TB, letter, remaining, fresh)
            j = self.intern(succ)
            out[j] = out[j] | guard if j in out else guard
            remaining &= ~guard
        return out

    def _on_letter(self, S: tuple[Guard, ...], phase: int, TS: list[Guard], TB: Guard,
                   letter: dict[str, bool], guard: Guard, fresh: dict[int, Guard]
                   ) -> tuple[Guard, State]:
        """The letters of ``guard`` that behave as ``letter`` does, and their successor."""
        sym, bdd, k = self.sym, self.bdd, self.k
        Sl = [sym.fix(t, letter) for t in TS]
        for t, v in zip(TS, Sl):
            guard &= sym.same(t, v)
        S2 = tuple(sym.rename(v) for v in Sl)
        if k == 0:
            return guard, self.make(S2, 0, bdd.true, True)
        Bl = sym.fix(TB, letter)
        if Bl != bdd.true:
            guard &= sym.same(TB, Bl)
            return guard, self.make(S2, phase, sym.rename(Bl), False)
        guard &= sym.same(TB, bdd.true)
        for p in range(phase + 1, k):
            # start phase p before this letter: its round formula read on it
            F = fresh.get(p)
            if F is None:
                F = fresh[p] = sym.step(sym.project(S[p]))
            Fl = sym.fix(F, letter)
            guard &= sym.same(F, Fl)
            if Fl != bdd.true:
                return guard, self.make(S2, p, sym.rename(Fl), False)
        return guard, self.make(S2, 0, sym.project(S2[0]), True)


def _sccs(n: int, succ: list[list[int]]) -> list[int]:
    """Strongly connected component id of each state."""
    comp = [-1] * n
    for i, states in enumerate(strongly_connected_components(succ)):
        for q in states:
            comp[q] = i
    return comp


def _reduce(n: int, accepting: list[bool], edges: list[dict[int, Guard]], atoms: tuple[str, ...],
            label: str) -> DBA:
    """Merge empty-language states and bisimilar states; number canonically."""
    succ = [list(e) for e in edges]
    comp = _sccs(n, succ)
    live = _live_states(n, succ, comp, accepting, edges)
    gid: dict[Any, int] = {}
    best: tuple[int, list[int], list[bool]] | None = None
    for acc in _mark_variants(n, succ, comp, accepting, live):
        block, nblocks = _bisimulation(n, edges, live, acc, gid)
        if best is None or nblocks < best[0]:
            best = (nblocks, block, acc)
    if best is None:  # pragma: no cover - there is always the base marking
        raise AssertionError("no marking")
    _, block, acc = best
    return _quotient(edges, live, block, acc, atoms, label)


def _live_states(n: int, succ: list[list[int]], comp: list[int], accepting: list[bool],
                 edges: list[dict[int, Guard]]) -> list[bool]:
    """Which states can reach an accepting cycle."""
    size: dict[int, int] = {}
    for c in comp:
        size[c] = size.get(c, 0) + 1
    cyclic = [size[comp[q]] > 1 or q in edges[q] for q in range(n)]
    good = {comp[q] for q in range(n) if cyclic[q] and accepting[q]}
    preds: list[list[int]] = [[] for _ in range(n)]
    for q in range(n):
        for t in succ[q]:
            preds[t].append(q)
    live = [comp[q] in good for q in range(n)]
    todo = [q for q in range(n) if live[q]]
    while todo:
        q = todo.pop()
        for p in preds[q]:
            if not live[p]:
                live[p] = True
                todo.append(p)
    return live


def _on_cycle(q: int, blocked: list[bool], comp: list[int], succ: list[list[int]]) -> bool:
    """Whether q lies on a cycle of its SCC that avoids the blocked states."""
    c = comp[q]
    seen = set()
    todo = [t for t in succ[q] if comp[t] == c]
    while todo:
        v = todo.pop()
        if v == q:
            return True
        if v in seen or blocked[v]:
            continue
        seen.add(v)
        todo.extend(t for t in succ[v] if comp[t] == c)
    return False


def _mark_variants(n: int, succ: list[list[int]], comp: list[int], accepting: list[bool],
                   live: list[bool]) -> list[list[bool]]:
    """Accepting markings with the same language: the given one (on live states) and, for
    small automata, two greedy variants that may merge more states."""
    base = [accepting[q] and live[q] for q in range(n)]
    if n > _GREEDY_LIMIT:
        return [base]
    # An accepting state every cycle of which meets another accepting state needs no
    # mark; a rejecting state every cycle of which meets an accepting state may get one.
    off = list(base)
    for q in range(n):
        if off[q]:
            off[q] = False
            if _on_cycle(q, off, comp, succ):
                off[q] = True
    on = list(base)
    for q in range(n):
        if live[q] and not on[q]:
            if not _on_cycle(q, on, comp, succ):
                on[q] = True
    return [base, off, on]


def _bisimulation(n: int, edges: list[dict[int, Guard]], live: list[bool], acc: list[bool],
                  gid: dict[Any, int]) -> tuple[list[int], int]:
    """The coarsest partition (block of each state, number of blocks) of states with the
    same marking and the same guards to the same blocks; dead states form one block."""
    block = [0 if not live[q] else (1 if acc[q] else 2) for q in range(n)]
    nblocks = len(set(block))
    while True:
        sigs: dict[tuple, int] = {}
        new = [0] * n
        for q in range(n):
            if not live[q]:
                sig: tuple = ("dead",)
            else:
                merged: dict[int, Guard] = {}
                for t, g in edges[q].items():
                    b = block[t]
                    merged[b] = merged[b] | g if b in merged else g
                sig = (acc[q], tuple(sorted((b, gid.setdefault(g, len(gid)))
                                            for b, g in merged.items())))
            new[q] = sigs.setdefault(sig, len(sigs))
        block = new
        if len(sigs) == nblocks:
            return block, nblocks
        nblocks = len(sigs)


def _quotient(edges: list[dict[int, Guard]], live: list[bool], block: list[int],
              acc: list[bool], atoms: tuple[str, ...], label: str) -> DBA:
    """The quotient by ``block``, numbered breadth-first from the initial state (0), a
    state's new targets in guard_key order."""
    bdd = manager()
    rep: dict[int, int] = {}
    for q in range(len(block)):
        rep.setdefault(block[q], q)
    new_id = {block[0]: 0}
    order = [block[0]]
    out_edges: list[tuple[tuple[int, Guard], ...]] = []
    accepting_out: set[int] = set()
    i = 0
    while i < len(order):
        b = order[i]
        q = rep[b]
        if acc[q] and live[q]:
            accepting_out.add(i)
        i += 1
        merged: dict[int, Guard] = {}
        if not live[q]:
            merged[b] = bdd.true
        else:
            for t, g in edges[q].items():
                tb = block[t]
                merged[tb] = merged[tb] | g if tb in merged else g
        row = []
        for tb, g in sorted(merged.items(), key=lambda e: guard_key(e[1], atoms)):
            j = new_id.get(tb)
            if j is None:
                j = new_id[tb] = len(order)
                order.append(tb)
            row.append((j, g))
        out_edges.append(tuple(row))
    return DBA(atoms, 0, frozenset(accepting_out), tuple(out_edges), label)


def ltl_to_dba(formula: Formula, *, max_states: int = DEFAULT_MAX_STATES,
               atoms: Iterable[str] | None = None, label: str | None = None) -> DBA:
    """A deterministic Büchi automaton accepting exactly the infinite words satisfying ``formula``.

    Parameters
    ----------
    formula : Formula
        An LTL formula in the syntactic recurrence class (see the module docstring).
    max_states : int
        Limit on the number of states built before reduction.
    atoms : iterable of str, optional
        The automaton's alphabet: these atoms together with those of ``formula``.
    label : str, optional
        The automaton's label (default: the formula, printed).

    Returns
    -------
    DBA
        Complete and deterministic, language-reduced, states numbered in BFS order from the
        initial state 0 with edges visited in ``guard_key`` order; ``label`` is the formula.

    Raises
    ------
    TypeError
        When ``formula`` is not a :class:`Formula` (text included).
    UnsupportedFormulaError
        If ``formula`` is outside the supported class; the message names the offending
        subformula and its class (``F G p``: no deterministic Büchi automaton exists).
    LimitExceededError
        If more than ``max_states`` states are needed.
    """
    if not isinstance(formula, Formula):
        hint = (" (parse text first: hrspec.grammar.formula.parse_formula(text, logic='ltl'))"
                if isinstance(formula, str) else "")
        raise TypeError(f"a Formula is expected, got {type(formula).__name__}{hint}")
    own = A.atoms_of(formula)
    alphabet = tuple(sorted(set(atoms) | own if atoms is not None else own))
    for a in alphabet:
        var(a)
    text = to_str(formula, logic="ltl") if label is None else label
    # The construction depends on the atoms only through their order, so formulas equal up
    # to an order-preserving renaming (G F open(d) for the doors of each room) share one
    # translation.  Errors are raised by the direct translation, which names the user's atoms.
    width = len(str(len(alphabet)))  # zero-padded, so the names sort as the atoms do
    canon = {a: f"#a{i:0{width}d}" for i, a in enumerate(alphabet)}
    try:
        shared = _translate(_renamed(formula, canon), tuple(canon.values()), max_states)
    except (UnsupportedFormulaError, LimitExceededError):
        return _translate(formula, alphabet, max_states, text)
    bdd = manager()
    back = {c: var(a) for a, c in canon.items()}
    edges = tuple(tuple((t, bdd.let(back, g) if back else g) for t, g in out)
                  for out in shared.edges)
    return DBA(alphabet, shared.initial, shared.accepting, edges, text)


def _renamed(formula: Formula, names: dict[str, str]) -> Formula:
    def step(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if node.op is Op.ATOM:
            return A.atom(names[node.name])  # type: ignore[index]
        return A.make(node.op, kids, node.name) if node.args else node

    return A.fold(formula, step)


@functools.lru_cache(maxsize=1024)
def _translate(formula: Formula, alphabet: tuple[str, ...], max_states: int,
               label: str = "") -> DBA:
    for a in alphabet:
        var(a)
    prep = prepare(formula)
    goals = _recurrence_goals(prep.formula)
    if goals is not None:
        accepting, edges = _round_robin(goals)
        return _reduce(len(edges), accepting, edges, alphabet, label)
    states, edges = _explore(prep, alphabet, max_states)
    accepting = [s != _SINK and s[3] for s in states]
    return _reduce(len(states), accepting, edges, alphabet, label)


def _recurrence_goals(f: Formula) -> list[Guard] | None:
    """The guards ``g_i`` of a normal form ``G F g_1 & … & G F g_k`` with propositional
    ``g_i`` (in conjunct order), else None."""
    conj = _conjuncts(f)
    if not all(is_gf(c) and is_propositional(c.args[0].args[0]) for c in conj):
        return None
    return [prop_guard(c.args[0].args[0]) for c in conj]


def _round_robin(goals: list[Guard]) -> tuple[list[bool], list[dict[int, Guard]]]:
    """The states :func:`_explore` reaches for ``G F g_1 & … & G F g_k``, built directly:
    phase ``p`` waits for ``g_p``; a letter completes the phases it satisfies in order, and
    completing the last one enters the accepting state (phase 0 again, also the initial
    state)."""
    bdd = manager()
    k = len(goals)
    index: dict[tuple[int, bool], int] = {(0, True): 0}
    order = [(0, True)]
    edges: list[dict[int, Guard]] = []
    i = 0
    while i < len(order):
        p = order[i][0]
        i += 1
        out: dict[int, Guard] = {}
        prefix = bdd.true
        for q in range(p, k + 1):
            succ = (0, True) if q == k else (q, False)
            guard = prefix if q == k else prefix & ~goals[q]
            if guard != bdd.false:
                j = index.get(succ)
                if j is None:
                    j = index[succ] = len(order)
                    order.append(succ)
                out[j] = guard
            if q < k:
                prefix &= goals[q]
                if prefix == bdd.false:
                    break
        edges.append(out)
    return [acc for _, acc in order], edges
