"""LTLf → minimal DFA by symbolic progression (docs/syntax.md).

States of the unminimised automaton are LTLf formulas identified up to propositional
equivalence: each temporal subformula (after rewriting every operator into strong next
``X[!]`` and ``U``) and each atom "at the next position" is a BDD variable, and a state is a
BDD over those variables.  Successors come from one vector composition per state with the
expansion laws; the resulting BDD (atoms ordered above state variables) is split into
letters and successor states by walking its atom part, which gives all transitions as one
shared decision diagram (:mod:`hrspec.automata.diagram`, hash-consed across states).  The
automaton is then minimised by partition refinement on that diagram and numbered in BFS
order, the new targets of a state in :func:`hrspec.automata.bdd.guard_key` order.  Large
Boolean combinations of temporal formulas are translated part by part and combined by
minimised products of diagrams.

No step enumerates the ``2^|AP|`` letters: the work is proportional to diagram sizes.

>>> from hrspec.grammar.formula import parse_formula
>>> dfa = ltlf_to_dfa(parse_formula("F a", logic="ltlf"))
>>> dfa.num_states, dfa.accepts([]), dfa.accepts([{"a"}])
(2, False, True)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hrspec.automata import bdd as _shared  # first: it imports dd without networkx
from hrspec.automata.bdd import cudd_module
from hrspec.automata.dfa import DFA
from hrspec.automata.diagram import (Diagram, DiagramEdges, NodeTable, minimize_diagram,
                                     product_pruned)
from hrspec.automata.minimize import build_unchecked
from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op

__all__ = ["ltlf_to_dfa", "TranslationStats"]

_cudd = cudd_module()

_LEAF_LEVEL = 2 ** 31 - 1  # level CUDD reports for the constants


@dataclass(slots=True)
class TranslationStats:
    """What one translation explored: pass an empty one as ``ltlf_to_dfa(..., stats=)``.

    Attributes
    ----------
    progressions : list of (int, int)
        ``(explored states, state variables)`` of each progression run (parts, operators
        over operand automata, attempts that ran over their budget).
    products : list of (int, int)
        ``(states, diagram nodes)`` of each product of two parts, before minimisation.
    """

    progressions: list[tuple[int, int]] = field(default_factory=list)
    products: list[tuple[int, int]] = field(default_factory=list)

    @property
    def explored_states(self) -> int:
        """States explored by all progressions together."""
        return sum(n for n, _ in self.progressions)

    @property
    def state_variables(self) -> int:
        """The most state variables of one progression."""
        return max((v for _, v in self.progressions), default=0)


# --------------------------------------------------------------------------------------------
# Each translation gets its own BDD manager (cheap to create): the formula's atoms occupy the
# top levels, in order of first occurrence in the whole formula (a good static order for
# most specs; the same for every part of a compositional translation, so that their
# diagrams combine), the state variables ``#o<k>`` lie below them, and the order is never
# changed.  This makes splitting a successor BDD into (letter, successor state) a walk over
# its top part, which is the DFA's shared transition diagram.


class _Manager:
    def __init__(self, atoms: list[str], state_order: list[int] | None = None,
                 small: bool = False) -> None:
        # a small initial cache (CUDD grows it on demand): creating a manager with the
        # default 256k-slot cache costs ~8 ms, more than translating a typical formula; a
        # small memory estimate (for small formulas) saves another 0.1 ms
        self.bdd = _cudd.BDD(memory_estimate=2 ** 22 if small else 2 ** 26,
                             initial_cache_size=2 ** 10 if small else 2 ** 12)
        self.bdd.configure(reordering=False)
        self.atoms = list(atoms)
        if atoms:
            self.bdd.declare(*atoms)
        self.pool: list[str] = []
        if state_order is not None:
            # state variable k (k-th created) is declared at position state_order.index(k)
            names = [f"#o{k}" for k in state_order]
            if names:
                self.bdd.declare(*names)
            self.pool = [f"#o{k}" for k in range(len(state_order))]

    def state_var(self, k: int) -> str:
        while len(self.pool) <= k:
            name = f"#o{len(self.pool)}"
            self.bdd.declare(name)
            self.pool.append(name)
        return self.pool[k]


_PLAN: list[_Manager] = []


def _plan_manager() -> _Manager:
    """One process-wide manager for the planning pass (state variables only, in creation
    order; no atoms are declared, none are needed)."""
    if not _PLAN:
        _PLAN.append(_Manager([]))
    return _PLAN[0]


# --------------------------------------------------------------------------------------------
# Rewriting into X[!] / U / booleans.  On the empty trace every X[!] and U is false, which
# gives the empty-trace rule (docs/syntax.md) for the derived operators (G, R, W, WX, last true; F, M false).


def _neg(f: Formula) -> Formula:
    return f.args[0] if f.op is Op.NOT else A.not_(f)


def _core(node: Formula, kids: tuple[Formula, ...]) -> Formula:
    op = node.op
    if op in (Op.TRUE, Op.FALSE, Op.ATOM):
        return node
    if op is Op.LAST:
        return _neg(A.next_(A.TRUE))
    if op is Op.NOT:
        return _neg(kids[0])
    if op in (Op.AND, Op.OR, Op.IMPLIES, Op.IFF):
        return A.make(op, kids)
    if op is Op.NEXT:
        return A.next_(kids[0])
    if op is Op.WNEXT:
        return _neg(A.next_(_neg(kids[0])))
    if op is Op.EVENTUALLY:
        return A.until(A.TRUE, kids[0])
    if op is Op.ALWAYS:
        return _neg(A.until(A.TRUE, _neg(kids[0])))
    if op is Op.UNTIL:
        return A.until(kids[0], kids[1])
    if op is Op.RELEASE:
        return _neg(A.until(_neg(kids[0]), _neg(kids[1])))
    if op is Op.WUNTIL:
        return _neg(A.until(_neg(kids[1]), A.and_(_neg(kids[0]), _neg(kids[1]))))
    if op is Op.SRELEASE:
        return A.until(kids[1], A.and_(kids[0], kids[1]))
    raise AssertionError(op)  # pragma: no cover


# --------------------------------------------------------------------------------------------


class _Encoder:
    """Builds, for every subformula χ, ``enc(χ)`` (χ holds on the remaining suffix, as a BDD
    over state variables) and ``cur(χ)`` (χ holds on ``a·ξ``, over the atoms of ``a`` and
    state variables speaking of ``ξ``)."""

    def __init__(self, mgr: _Manager, plan: bool = False,
                 leaves: dict[str, _Aut] | None = None) -> None:
        self.mgr = mgr
        # placeholder atom -> the minimal automaton of the subformula it stands for; its
        # states become state variables (see :meth:`_leaf`)
        self.leaves = leaves or {}
        self.leaf_vars: list[Any] = []
        # plan mode: only enc() and the creation order / dependencies of state variables
        # (no expansions, no facts), used to choose the state variable order
        self.plan = plan
        self.deps: dict[int, list[int]] = {}
        self.atom_index: set[int] = set()
        self.bdd = mgr.bdd
        self.nvars = 0
        self.subst: dict[str, Any] = {}      # state variable -> cur(variable's formula)
        self.keys: dict[tuple, Any] = {}     # (op, operand BDDs) -> state variable BDD
        # "atom a at the next position" variables are created on first use, next to the
        # temporal variables that read them (a static order that keeps facts local)
        self.atom_state: dict[str, Any] = {}
        self.nonempty = None
        # facts true of every suffix, used to pick one representative per state
        # (two state BDDs that agree under them denote the same suffix language)
        self.care = self.bdd.true

    @property
    def _atom_vars(self) -> list[Any]:
        return list(self.atom_state.values())

    def _atom(self, a: str) -> Any:
        v = self.atom_state.get(a)
        if v is None:
            v = self.atom_state[a] = self._fresh()
            self.atom_index.add(self.nvars - 1)
            self.subst[self._name] = self.bdd.true if self.plan else self.bdd.var(a)
        return v

    def _fresh(self) -> Any:
        self._name = self.mgr.state_var(self.nvars)
        self.nvars += 1
        return self.bdd.var(self._name)

    def _temporal(self, key: tuple, make_cur, facts=None, reads=()) -> Any:
        v = self.keys.get(key)
        if v is None:
            v = self._fresh()
            name = self._name
            self.keys[key] = v
            if self.plan:
                sup: set[str] = set()
                for u in reads:
                    sup |= self.bdd.support(u)
                self.deps[self.nvars - 1] = sorted(int(x[2:]) for x in sup)
                self.subst[name] = self.bdd.true
                return v
            if facts is not None:
                self.care &= facts(v)
            # the expansion is kept modulo the valid facts known so far: its sub-diagrams
            # below the atoms are then (nearly) canonical, which keeps it small when many
            # propositionally distinct obligations are equivalent (until chains)
            self.subst[name] = make_cur(v) & self.care
        return v

    def encode(self, root: Formula) -> Any:
        bdd = self.bdd
        enc: dict[Formula, Any] = {}
        cur: dict[Formula, Any] = {}
        for node in A.postorder(root):
            op = node.op
            if op is Op.TRUE:
                e = c = bdd.true
            elif op is Op.FALSE:
                e = c = bdd.false
            elif op is Op.ATOM and node.name in self.leaves:
                e, c = self._leaf(node.name)
            elif op is Op.ATOM:
                name = str(node.name)
                e = self._atom(name)
                c = bdd.true if self.plan else bdd.var(name)
            elif op is Op.NOT:
                e, c = ~enc[node.args[0]], ~cur[node.args[0]]
            elif op is Op.AND:
                e, c = bdd.true, bdd.true
                for k in node.args:
                    e &= enc[k]
                    c &= cur[k]
            elif op is Op.OR:
                e, c = bdd.false, bdd.false
                for k in node.args:
                    e |= enc[k]
                    c |= cur[k]
            elif op is Op.IMPLIES:
                x, y = node.args
                e, c = ~enc[x] | enc[y], ~cur[x] | cur[y]
            elif op is Op.IFF:
                x, y = node.args
                e, c = enc[x].equiv(enc[y]), cur[x].equiv(cur[y])
            elif op is Op.NEXT:
                inner = enc[node.args[0]]
                ne = self._nonempty()
                e = self._temporal(("X", inner), lambda v: ne & inner,
                                   lambda v: ~v | ne, (inner,))
                c = self.subst_of(e)
            elif op is Op.UNTIL:
                x, y = node.args
                cx, cy = cur[x], cur[y]
                ne = self._nonempty()
                ex, ey = enc[x], enc[y]
                # non-empty and psi => phi U psi;  phi U psi => non-empty and (phi or psi)
                e = self._temporal(("U", ex, ey), lambda v: cy | (cx & v),
                                   lambda v: (~ne | ~ey | v) & (~v | ne), (ex, ey))
                c = self.subst_of(e)
            else:  # pragma: no cover - _core leaves nothing else
                raise AssertionError(op)
            enc[node] = e
            cur[node] = c
        return enc[root]

    def _leaf(self, name: str) -> tuple[Any, Any]:
        """``(enc, cur)`` of a subformula given by its minimal automaton: one state variable
        per state that is not a sink, meaning "the rest of the word is accepted from it"
        (rejecting states) or "... rejected from it" (accepting ones), so that every state
        variable is false on the empty word."""
        d, acc = self.leaves[name]
        bdd = self.bdd
        lit: list[Any] = []
        names: list[tuple[int, str]] = []
        for q, r in enumerate(d.roots):
            if r == ~q:  # a sink: the same state on every letter
                lit.append(bdd.true if q in acc else bdd.false)
                continue
            v = self._fresh()
            names.append((q, self._name))
            self.leaf_vars.append(v)
            lit.append(~v if q in acc else v)
            if self.plan:
                self.deps[self.nvars - 1] = []
                self.subst[self._name] = bdd.true
        if self.plan:
            return lit[0], bdd.true
        node_bdd: list[Any] = []
        for lev, lo, hi in d.nodes:  # children first
            x = bdd.var(d.atoms[lev])
            low = lit[~lo] if lo < 0 else node_bdd[lo]
            high = lit[~hi] if hi < 0 else node_bdd[hi]
            node_bdd.append(bdd.ite(x, high, low))
        cur = [lit[~r] if r < 0 else node_bdd[r] for r in d.roots]
        for q, var_name in names:
            self.subst[var_name] = (~cur[q] if q in acc else cur[q]) & self.care
        return lit[0], cur[0]

    def variable_order(self) -> list[int]:
        """State variables in creation order, except that each next-atom variable comes
        just before the first temporal variable reading it (facts stay local)."""
        out: list[int] = []
        placed: set[int] = set()
        for k in range(self.nvars):
            if k in self.atom_index:
                continue
            for d in self.deps.get(k, ()):
                if d in self.atom_index and d not in placed:
                    placed.add(d)
                    out.append(d)
            out.append(k)
        out.extend(k for k in sorted(self.atom_index) if k not in placed)
        return out

    def subst_of(self, v: Any) -> Any:
        return self.subst[v.var]

    def _nonempty(self) -> Any:
        # "the suffix is non-empty" = true U true, whose expansion is true
        return self._temporal(("U", self.bdd.true, self.bdd.true),
                              lambda v: self.bdd.true)


class _Splitter:
    """Turns successor BDDs (atoms above state variables) into one shared diagram: a node
    per atom-level BDD node (hash-consed across states), a leaf per successor state."""

    def __init__(self, natoms: int, state_of) -> None:
        self.natoms = natoms
        self.state_of = state_of
        self.build = NodeTable()
        self.ref: dict[Any, int] = {}  # BDD -> diagram ref (the keys hold their nodes)

    def split(self, root: Any) -> int:
        """The diagram ref of ``root``; new successor states are numbered (via
        ``state_of``) in order of their least letter."""
        ref, natoms = self.ref, self.natoms
        stack: list[Any] = [root]
        while stack:
            u = stack[-1]
            if u in ref:
                stack.pop()
                continue
            if u.level >= natoms:
                ref[u] = ~self.state_of(u)
                stack.pop()
                continue
            lo, hi = u.low, u.high
            if u.negated:
                lo, hi = ~lo, ~hi
            rlo, rhi = ref.get(lo), ref.get(hi)
            if rlo is None or rhi is None:
                if rhi is None:
                    stack.append(hi)
                if rlo is None:
                    stack.append(lo)
                continue
            stack.pop()
            ref[u] = self.build.mk(u.level, rlo, rhi)
        return ref[root]


def ltlf_to_dfa(formula: Formula, *, max_states: int = 10 ** 6, label: str | None = None,
                minimal: bool = True, compositional: bool = True,
                stats: TranslationStats | None = None) -> DFA:
    """The minimal complete DFA of an LTLf formula (docs/syntax.md convention, ε included).

    Parameters
    ----------
    formula : Formula
        The formula (text is parsed by the caller:
        ``parse_formula(text, logic="ltlf")``).
    max_states : int
        Abort when more states than this are explored.
    label : str, optional
        Label of the automaton (default: the formula as text).
    minimal : bool
        Minimise (default).  ``False`` returns the progression automaton (states identified
        up to propositional equivalence), which accepts the same language.
    compositional : bool
        Translate the temporal operands of the top-level Boolean structure separately and
        combine them by minimised products (default; much smaller intermediate automata
        for conjunctions of requirements).  Ignored when ``minimal`` is False.
    stats : TranslationStats, optional
        Filled with the sizes this translation explored (for benchmarks).

    Returns
    -------
    DFA
        Atoms = atoms of the formula (sorted); states numbered in BFS order from 0.

    Raises
    ------
    TypeError
        When ``formula`` is not a :class:`Formula` (text included).
    LimitExceededError
        When more than ``max_states`` states are explored.
    """
    if not isinstance(formula, Formula):
        hint = (" (parse text first: hrspec.grammar.formula.parse_formula(text, logic='ltlf'))"
                if isinstance(formula, str) else "")
        raise TypeError(f"a Formula is expected, got {type(formula).__name__}{hint}")
    if label is None:
        from hrspec.logic.printer import to_str

        label = to_str(formula)
    order = _atom_order(formula)
    if minimal and compositional:
        final, accepting = _compositional(formula, max_states, order, stats)
    else:
        raw, acc_list = _explore(formula, max_states, order, stats=stats)
        final, accepting = minimize_diagram(raw, 0, acc_list.__getitem__, merge=minimal)
    _shared.declare(final.atoms)  # new atoms enter the shared manager in level order
    dfa = build_unchecked(DFA, tuple(sorted(final.atoms)), 0, accepting, DiagramEdges(final),
                          label)
    return dfa

_BOOL = (Op.NOT, Op.AND, Op.OR, Op.IMPLIES, Op.IFF)

_Aut = tuple[Diagram, frozenset[int]]  # a minimal automaton (initial state 0), not numbered


def _atom_order(root: Formula) -> list[str]:
    """The order of the atoms in the BDDs and diagrams of a translation: the order of first
    occurrence, left to right (MONA's, through LTLf2DFA's encoding), which keeps the atoms
    of each requirement together; sorted for formulas with few atoms, where any order gives
    small diagrams and the sorted one makes the canonical numbering a plain walk."""
    seen: dict[str, None] = {}
    for node in A.postorder(root):
        if node.op is Op.ATOM:
            seen.setdefault(node.name, None)  # type: ignore[arg-type]
    first = list(seen)
    return sorted(first) if len(first) <= _SORTED_MAX_ATOMS else first


_SORTED_MAX_ATOMS = 6


def _temporal_flags(formula: Formula) -> tuple[dict[Formula, bool], dict[Formula, int]]:
    temporal: dict[Formula, bool] = {}
    size: dict[Formula, int] = {}
    for node in A.postorder(formula):
        temporal[node] = node.op in A.TEMPORAL_OPS or any(temporal[k] for k in node.args)
        size[node] = 1 + sum(size[k] for k in node.args)
    return temporal, size


def _compositional(formula: Formula, max_states: int, order: list[str],
                   stats: TranslationStats | None) -> _Aut:
    """The minimal automaton of ``formula``, built part by part: small parts by one
    progression (with a state budget), Boolean combinations by products, temporal
    operators over the automata of their operands when the budget runs out."""
    temporal, size = _temporal_flags(formula)
    done: dict[Formula, _Aut] = {}
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if node in done:
            continue
        canon = node is formula  # the result: numbered canonically
        if not temporal[node] or (len(node.args) == 1 and node.op not in _BOOL
                                  and size[node] > _CHAIN_MIN_SIZE):
            # propositional; or a long chain of unary operators, where one automaton per
            # level would cost quadratic time: one progression
            done[node] = _minimal(node, max_states, order, canon=canon, stats=stats)
            continue
        if not expanded:
            # a small formula is cheaper to translate in one go than in parts: try that first
            # with a small exploration budget, split only when it runs out (for a large
            # Boolean combination, the attempt alone costs more than the parts)
            if size[node] <= _TRY_MAX_SIZE or node.op not in _BOOL:
                try:
                    done[node] = _minimal(node, max_states, order, budget=_TRY_BUDGET,
                                          canon=canon, stats=stats)
                    continue
                except _OverBudget:
                    pass
            stack.append((node, True))
            stack.extend((k, False) for k in _operands(node, temporal))
            continue
        if node.op in _BOOL:
            res = _combine(node, [done[k] for k in _operands(node, temporal)], order,
                           max_states, canon, stats)
        else:
            res = _over_operands(node, done, temporal, max_states, order, canon, stats)
        done[node] = res
    return done[formula]


def _operands(node: Formula, temporal: dict[Formula, bool]) -> list[Formula]:
    """The parts of ``node`` translated on their own: the temporal operands of a temporal
    operator; all operands of a Boolean one, its propositional operands of ``&``/``|`` as
    one part."""
    if node.op not in _BOOL:
        return [k for k in node.args if temporal[k]]
    if node.op not in (Op.AND, Op.OR):
        return list(node.args)
    plain = [k for k in node.args if not temporal[k]]
    rest = [k for k in node.args if temporal[k]]
    if len(plain) > 1:
        joined = A.make(node.op, tuple(plain))
        temporal.setdefault(joined, False)
        plain = [joined]
    return plain + rest


def _over_operands(node: Formula, done: dict[Formula, _Aut], temporal: dict[Formula, bool],
                   max_states: int, order: list[str], canon: bool,
                   stats: TranslationStats | None) -> _Aut:
    """The automaton of a temporal operator whose temporal operands are given by their
    minimal automata (each a placeholder atom during the progression)."""
    leaves: dict[str, _Aut] = {}
    args = []
    for k in node.args:
        if temporal[k]:
            name = f"#L{len(leaves)}"
            leaves[name] = done[k]
            args.append(A.atom(name))
        else:
            args.append(k)
    return _minimal(A.make(node.op, tuple(args)), max_states, order, leaves=leaves,
                    canon=canon, stats=stats)


def _combine(node: Formula, kids: list[_Aut], order: list[str], max_states: int,
             canon: bool, stats: TranslationStats | None) -> _Aut:
    """The minimal automaton of a Boolean operator over the minimal automata of its
    operands (products; ``and``/``or`` the two smallest first, as in a Huffman code)."""
    if node.op is Op.NOT:  # the complement keeps the numbering, canonical or not
        return _complement(kids[0])
    if node.op in (Op.AND, Op.OR):
        how = "and" if node.op is Op.AND else "or"
        parts = list(kids)
        while len(parts) > 1:
            i, j = _next_pair(parts)
            z = _product(parts[i], parts[j], how, order, max_states, canon and len(parts) == 2,
                         stats)
            parts[i] = z
            del parts[j]
        return parts[0]
    if node.op is Op.IMPLIES:
        return _product(_complement(kids[0]), kids[1], "or", order, max_states, canon, stats)
    return _complement(_product(kids[0], kids[1], "xor", order, max_states, canon, stats))


_PAIRING_MAX_PARTS = 64
_UNRELATED_GAIN = 4  # a pair sharing no atom goes first only when this much smaller


def _next_pair(parts: list[_Aut]) -> tuple[int, int]:
    """Which two parts to combine next (``i < j``): the pair with the smallest product of
    sizes among those sharing an atom (parts that constrain each other stay small
    together; unrelated ones multiply), unless a pair sharing none is much smaller (which
    keeps the products balanced); beyond ``_PAIRING_MAX_PARTS`` parts, the two smallest."""
    sizes = [len(d.roots) for d, _ in parts]
    if len(parts) > _PAIRING_MAX_PARTS:
        i, j = sorted(sorted(range(len(parts)), key=sizes.__getitem__)[:2])
        return i, j
    atoms = [set(d.atoms) for d, _ in parts]
    best: dict[bool, tuple[int, int, int]] = {}
    for i in range(len(parts)):
        for j in range(i + 1, len(parts)):
            key = (sizes[i] * sizes[j], i, j)
            apart = atoms[i].isdisjoint(atoms[j])
            if apart not in best or key < best[apart]:
                best[apart] = key
    near, far = best.get(False), best.get(True)
    if far is not None and (near is None or _UNRELATED_GAIN * far[0] <= near[0]):
        return far[1], far[2]
    if near is None:  # pragma: no cover - two or more parts make a pair
        raise AssertionError("no pair")
    return near[1], near[2]


def _complement(x: _Aut) -> _Aut:
    d, acc = x
    return d, frozenset(range(len(d.roots))) - acc


def _product(x: _Aut, y: _Aut, how: str, order: list[str], max_states: int,
             canon: bool = False, stats: TranslationStats | None = None) -> _Aut:
    (a, acc_a), (b, acc_b) = x, y
    d, accepting = product_pruned(a, acc_a, b, acc_b, how, levels=order)
    if stats is not None:
        stats.products.append((len(d.roots), len(d.nodes)))
    res = _minimize(d, accepting, canon)
    if len(res[0].roots) > max_states:
        raise LimitExceededError(f"LTLf to DFA: more than {max_states} states; raise "
                                 f"max_states (--max-states) to go further")
    return res


def _minimize(d: Diagram, accepting: list[bool], canon: bool) -> _Aut:
    if canon:
        return minimize_diagram(d, 0, accepting.__getitem__)
    return minimize_diagram(d, 0, accepting.__getitem__, canonical=False)


_TRY_BUDGET = 64
_SMALL_VARS = 16  # state variables of a translation with a small manager
_TRY_MAX_SIZE = 60
_CHAIN_MIN_SIZE = 500


class _OverBudget(Exception):
    pass


def _minimal(formula: Formula, max_states: int, order: list[str], budget: int | None = None,
             leaves: dict[str, _Aut] | None = None, canon: bool = False,
             stats: TranslationStats | None = None) -> _Aut:
    raw, accepting = _explore(formula, max_states, order, budget, leaves, stats)
    return _minimize(raw, accepting, canon)


def _explore(formula: Formula, max_states: int, atom_order: list[str],
             budget: int | None = None,
             leaves: dict[str, _Aut] | None = None,
             stats: TranslationStats | None = None) -> tuple[Diagram, list[bool]]:
    """The progression automaton of ``formula`` (its states numbered as explored) and
    which states accept."""
    leaves = leaves or {}
    core = A.fold(formula, _core)
    present = set(A.atoms_of(core)) - leaves.keys()
    for d, _ in leaves.values():
        present.update(d.atoms)
    natoms = len(present)
    # the diagram's levels: ``atom_order`` restricted to the formula's atoms
    levels = [a for a in atom_order if a in present]
    plan = _Encoder(_plan_manager(), plan=True, leaves=leaves)
    plan.encode(core)
    mgr = _Manager(levels, plan.variable_order(), small=plan.nvars <= _SMALL_VARS)
    bdd = mgr.bdd
    enc = _Encoder(mgr, leaves=leaves)
    init = enc.encode(core)
    if enc.nvars != plan.nvars:  # pragma: no cover - both passes create the same variables
        raise RuntimeError("the planning and the encoding pass disagree")
    ne = enc._nonempty()
    care = enc.care
    for v in enc._atom_vars + enc.leaf_vars:
        care &= ~v | ne
    # substitutes agreeing with the expansions on the care set suffice (successors are
    # conjoined with it); CUDD's restrict makes them small
    subst = {k: v & care for k, v in enc.subst.items()}

    ids: dict[Any, int] = {}  # state BDD (modulo the facts) -> state (the keys hold their nodes)
    states: list[Any] = []

    def state_of(u: Any) -> int:
        # identity modulo the valid facts; a small representative (CUDD's restrict to the
        # care set) is kept for composition: composing ``care`` itself would blow up
        u = u & care
        q = ids.get(u)
        if q is None:
            q = len(states)
            if budget is not None and q >= budget:
                if stats is not None:
                    stats.progressions.append((q, enc.nvars))
                raise _OverBudget
            if q >= max_states:
                raise LimitExceededError(
                    f"LTLf to DFA: more than {max_states} states explored for a formula over "
                    f"{natoms} atoms; raise max_states (--max-states) to go further")
            ids[u] = q
            states.append(_cudd.restrict(u, care))
        return q

    splitter = _Splitter(natoms, state_of)
    state_of(init)
    roots: list[int] = []
    accepting: list[bool] = []
    q = 0
    while q < len(states):
        s = states[q]
        accepting.append(_eval_zero(s, bdd))
        succ = (bdd.let(subst, s) & care) if s.level != _LEAF_LEVEL else s
        roots.append(splitter.split(succ))
        q += 1
    diagram = Diagram.unchecked(tuple(levels), splitter.build.nodes, roots)
    if stats is not None:
        stats.progressions.append((len(states), enc.nvars))
    del splitter, subst
    states.clear()
    ids.clear()
    return diagram, accepting


def _eval_zero(u: Any, bdd: Any) -> bool:
    """Value of ``u`` when every variable is false (the empty suffix: every state variable
    stands for an X[!], U or next-atom obligation, all false on the empty trace)."""
    while u.level != _LEAF_LEVEL:
        lo = u.low
        u = ~lo if u.negated else lo
    return u == bdd.true


