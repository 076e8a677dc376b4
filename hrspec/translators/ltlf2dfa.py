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
minimised products of diagrams; a temporal operator whose progression is too large is
built over the minimal automata of its operands, its states identified by the value
vectors that suffixes realise (:mod:`hrspec.translators._suffix_vectors`), so that it
explores only the minimal automaton's states.

No step enumerates the ``2^|AP|`` letters: the work is proportional to diagram sizes.

>>> from hrspec.grammar.formula import parse_formula
>>> dfa = ltlf_to_dfa(parse_formula("F a", logic="ltlf"))
>>> dfa.num_states, dfa.accepts([]), dfa.accepts([{"a"}])
(2, False, True)
"""

from __future__ import annotations

import operator
from dataclasses import dataclass, field
from typing import Any

from hrspec.automata import bdd as _shared  # first: it imports dd without networkx
from hrspec.automata.bdd import cudd_module
from hrspec.automata.dfa import DFA
from hrspec.automata.diagram import (Diagram, DiagramEdges, NodeTable,
                                     acceptance_combinations, minimize_diagram, new_python_work,
                                     product_pruned)
from hrspec.automata.minimize import build_unchecked
from hrspec.collector import collector_paused
from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op
from hrspec.translators._suffix_vectors import SuffixSystem, holds, suffix_system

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
        over operand automata, attempts that ran over their budget); a part of the same
        shape as one the process translated before counts that one's progression.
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
# A translation's BDD manager has the formula's atoms on the top levels, in order of first
# occurrence in the whole formula (a good static order for most specs; the same for every
# part of a compositional translation, so that their diagrams combine), the state variables
# below them, and the order is never changed.  This makes splitting a successor BDD into
# (letter, successor state) a walk over its top part, which is the DFA's shared transition
# diagram.  Variables are slots named by level (``#a<i>``: the atom of level i, ``#s<p>``:
# the state variable at position p), so that small translations can share one manager
# (creating one and declaring its variables costs as much as translating a small formula);
# a translation holds no BDD of its manager when it returns.


class _Manager:
    def __init__(self, atom_slots: int, state_slots: int, small: bool = False) -> None:
        # a small initial cache (CUDD grows it on demand): creating a manager with the
        # default 256k-slot cache costs ~8 ms, more than translating a typical formula; a
        # small memory estimate (for small formulas) saves another 0.1 ms
        self.bdd = _cudd.BDD(memory_estimate=2 ** 22 if small else 2 ** 26,
                             initial_cache_size=2 ** 10 if small else 2 ** 12)
        self.bdd.configure(reordering=False)
        names = [f"#a{i}" for i in range(atom_slots)] + [f"#s{p}" for p in range(state_slots)]
        if names:
            self.bdd.declare(*names)
        self.atom_slots = atom_slots
        self.state_slots = state_slots
        self.atom_name: dict[str, str] = {}

    def bind(self, levels: list[str]) -> None:
        """Start a translation: atom ``levels[i]`` in slot ``i``."""
        if len(levels) > self.atom_slots:  # pragma: no cover - callers check
            raise ValueError("more atoms than slots")
        self.atom_name = {a: f"#a{i}" for i, a in enumerate(levels)}

    def atom(self, a: str) -> Any:
        return self.bdd.var(self.atom_name[a])


_SHARED: list[_Manager] = []
_SHARED_ATOMS = 16   # atoms of a translation on the shared manager, at most
_SHARED_STATES = 64  # state variables of a translation on the shared manager, at most


def _shared_manager() -> _Manager:
    """One process-wide manager for small translations (at most ``_SHARED_ATOMS`` atoms
    and ``_SHARED_STATES`` state variables)."""
    if not _SHARED:
        _SHARED.append(_Manager(_SHARED_ATOMS, _SHARED_STATES, small=True))
    return _SHARED[0]


# --------------------------------------------------------------------------------------------
# Temporal operators are read as combinations of X[!] and U (the only temporal variables):
# WX φ = ¬X[!]¬φ, last = ¬X[!] true, F φ = true U φ, G φ = ¬(true U ¬φ),
# φ R ψ = ¬(¬φ U ¬ψ), φ W ψ = ¬(¬ψ U (¬φ ∧ ¬ψ)), φ M ψ = ψ U (φ ∧ ψ).  On the empty trace
# every X[!] and U is false, which gives the empty-trace rule (docs/syntax.md) for the
# derived operators (G, R, W, WX, last true; F, M false).

_Pair = tuple[Any, Any]  # (enc, cur) of a subformula (see _Encoder)


def _not(x: _Pair) -> _Pair:
    return ~x[0], ~x[1]


def _and(x: _Pair, y: _Pair) -> _Pair:
    return x[0] & y[0], x[1] & y[1]


def _encode_order(root: Formula) -> list[Formula]:
    """The distinct nodes of ``root``, children first; the second operand of ``W`` and ``M``
    first (where the rewriting into U reads it first)."""
    out: list[Formula] = []
    seen: set[Formula] = set()
    stack: list[tuple[Formula, bool]] = [(root, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            out.append(node)
            continue
        if node in seen:
            continue
        seen.add(node)
        stack.append((node, True))
        kids = node.args
        if node.op is not Op.WUNTIL and node.op is not Op.SRELEASE:
            kids = kids[::-1]
        stack.extend((k, False) for k in kids if k not in seen)
    return out


_NONEMPTY = "non-empty"  # the plan's item of "the suffix is non-empty"


def _plan(nodes: list[Formula], leaves: dict[str, _Aut]) -> tuple[dict[object, int], list[str]]:
    """The position of each state variable the encoding of ``formula`` may create, keyed by
    what it stands for (a temporal node, ``("atom", a)`` for "``a`` at the next position",
    ``(placeholder, q)`` for state ``q`` of a leaf automaton, or ``_NONEMPTY``): creation
    order, except that each next-atom variable comes just before the first temporal
    variable that reads it outside temporal operators (facts stay local); and the atoms
    of ``nodes`` (a formula's :func:`_encode_order`), placeholders excluded."""
    created: list[object] = []
    deps: dict[object, list[str]] = {}
    direct: dict[Formula, list[str]] = {}  # atoms read outside temporal operators
    atom_rank: dict[str, int] = {}
    for node in nodes:
        op = node.op
        if op is Op.ATOM:
            name = str(node.name)
            aut = leaves.get(name)
            if aut is not None:
                created.extend((name, q) for q, r in enumerate(aut[0].roots) if r != ~q)
                direct[node] = []
            else:
                if name not in atom_rank:
                    atom_rank[name] = len(atom_rank)
                    created.append(("atom", name))
                direct[node] = [name]
        elif op in A.TEMPORAL_OPS:
            if _NONEMPTY not in deps:
                deps[_NONEMPTY] = []
                created.append(_NONEMPTY)
            deps[node] = sorted({a for k in node.args for a in direct[k]},
                                key=atom_rank.__getitem__)
            created.append(node)
            direct[node] = []
        else:
            direct[node] = [a for k in node.args for a in direct[k]]
    if _NONEMPTY not in deps:
        created.append(_NONEMPTY)
    order: list[object] = []
    placed: set[str] = set()
    for item in created:
        if isinstance(item, tuple) and item[0] == "atom":
            continue
        for a in deps.get(item, ()):
            if a not in placed:
                placed.add(a)
                order.append(("atom", a))
        order.append(item)
    order.extend(("atom", a) for a in atom_rank if a not in placed)
    return {item: p for p, item in enumerate(order)}, list(atom_rank)


class _Encoder:
    """Builds, for every subformula χ, ``enc(χ)`` (χ holds on the remaining suffix, as a BDD
    over state variables) and ``cur(χ)`` (χ holds on ``a·ξ``, over the atoms of ``a`` and
    state variables speaking of ``ξ``); the state variable of item ``i`` (see
    :func:`_plan`) is slot ``#s<plan[i]>``."""

    def __init__(self, mgr: _Manager, plan: dict[object, int],
                 leaves: dict[str, _Aut] | None = None) -> None:
        self.mgr = mgr
        self.plan = plan
        # placeholder atom -> the minimal automaton of the subformula it stands for; its
        # states become state variables (see :meth:`_leaf`)
        self.leaves = leaves or {}
        self.leaf_vars: list[Any] = []
        self.leaf_lits: dict[str, list[Any]] = {}  # placeholder -> "accepted from q" per state
        self.bdd = mgr.bdd
        self.nvars = 0
        self.subst: dict[str, Any] = {}      # state variable -> cur(variable's formula)
        self.raw: dict[str, Any] = {}        # the same, not reduced by the facts
        self.keys: dict[tuple, Any] = {}     # (op, operand BDDs) -> state variable BDD
        self.atom_state: dict[str, Any] = {}  # atom -> its "at the next position" variable
        # facts true of every suffix, used to pick one representative per state
        # (two state BDDs that agree under them denote the same suffix language)
        self.care = self.bdd.true

    @property
    def _atom_vars(self) -> list[Any]:
        return list(self.atom_state.values())

    def _atom(self, a: str) -> Any:
        v = self.atom_state.get(a)
        if v is None:
            v = self.atom_state[a] = self._fresh(("atom", a))
            self.subst[self._name] = self.raw[self._name] = self.mgr.atom(a)
        return v

    def _fresh(self, item: object) -> Any:
        self._name = f"#s{self.plan[item]}"
        self.nvars += 1
        return self.bdd.var(self._name)

    def _temporal(self, key: tuple, item: object, make_cur, facts=None) -> Any:
        v = self.keys.get(key)
        if v is None:
            v = self._fresh(item)
            name = self._name
            self.keys[key] = v
            if facts is not None:
                self.care &= facts(v)
            # the expansion is kept modulo the valid facts known so far: its sub-diagrams
            # below the atoms are then (nearly) canonical, which keeps it small when many
            # propositionally distinct obligations are equivalent (until chains)
            raw = self.raw[name] = make_cur(v)
            self.subst[name] = raw & self.care
        return v

    def encode(self, nodes: list[Formula]) -> Any:
        """``enc`` of the last of ``nodes`` (children before parents), creating the state
        variables of its temporal subformulas."""
        pairs: dict[Formula, _Pair] = {}
        for node in nodes:
            pairs[node] = self._pair(node, [pairs[k] for k in node.args])
        return pairs[nodes[-1]][0]

    def _pair(self, node: Formula, kids: list[_Pair]) -> _Pair:
        """``(enc, cur)`` of ``node`` from those of its operands."""
        op, bdd = node.op, self.bdd
        if op is Op.ATOM:
            name = str(node.name)
            if name in self.leaves:
                return self._leaf(name)
            return self._atom(name), self.mgr.atom(name)
        if op is Op.NOT:
            return _not(kids[0])
        if op is Op.AND or op is Op.OR:
            e, c = kids[0]
            for ke, kc in kids[1:]:
                e, c = (e & ke, c & kc) if op is Op.AND else (e | ke, c | kc)
            return e, c
        if op is Op.IMPLIES:
            (ex, cx), (ey, cy) = kids
            return ~ex | ey, ~cx | cy
        if op is Op.IFF:
            (ex, cx), (ey, cy) = kids
            return ex.equiv(ey), cx.equiv(cy)
        if op is Op.TRUE or op is Op.FALSE:
            t = bdd.true if op is Op.TRUE else bdd.false
            return t, t
        return self._temporal_pair(node, kids)

    def _temporal_pair(self, node: Formula, kids: list[_Pair]) -> _Pair:
        """``(enc, cur)`` of a temporal operator, read as X[!] and U (see above)."""
        op = node.op
        t = (self.bdd.true, self.bdd.true)
        if op is Op.NEXT:
            return self._next(node, kids[0])
        if op is Op.WNEXT:
            return _not(self._next(node, _not(kids[0])))
        if op is Op.LAST:
            return _not(self._next(node, t))
        if op is Op.EVENTUALLY:
            return self._until(node, t, kids[0])
        if op is Op.ALWAYS:
            return _not(self._until(node, t, _not(kids[0])))
        x, y = kids
        if op is Op.UNTIL:
            return self._until(node, x, y)
        if op is Op.RELEASE:
            return _not(self._until(node, _not(x), _not(y)))
        if op is Op.WUNTIL:
            return _not(self._until(node, _not(y), _and(_not(x), _not(y))))
        if op is Op.SRELEASE:
            return self._until(node, y, _and(x, y))
        raise AssertionError(op)  # pragma: no cover - every operator is handled

    def _next(self, node: Formula, x: _Pair) -> _Pair:
        inner = x[0]
        ne = self._nonempty()
        e = self._temporal(("X", inner), node, lambda v: ne & inner, lambda v: ~v | ne)
        return e, self.subst_of(e)

    def _until(self, node: Formula, x: _Pair, y: _Pair) -> _Pair:
        (ex, cx), (ey, cy) = x, y
        ne = self._nonempty()
        # non-empty and psi => phi U psi;  phi U psi => non-empty and (phi or psi)
        e = self._temporal(("U", ex, ey), node, lambda v: cy | (cx & v),
                           lambda v: (~ne | ~ey | v) & (~v | ne))
        return e, self.subst_of(e)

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
            v = self._fresh((name, q))
            names.append((q, self._name))
            self.leaf_vars.append(v)
            lit.append(~v if q in acc else v)
        self.leaf_lits[name] = lit
        node_bdd: list[Any] = []
        for lev, lo, hi in d.nodes:  # children first
            x = self.mgr.atom(d.atoms[lev])
            low = lit[~lo] if lo < 0 else node_bdd[lo]
            high = lit[~hi] if hi < 0 else node_bdd[hi]
            node_bdd.append(bdd.ite(x, high, low))
        cur = [lit[~r] if r < 0 else node_bdd[r] for r in d.roots]
        for q, var_name in names:
            raw = self.raw[var_name] = ~cur[q] if q in acc else cur[q]
            self.subst[var_name] = raw & self.care
        return lit[0], cur[0]

    def subst_of(self, v: Any) -> Any:
        return self.subst[v.var]

    def _nonempty(self) -> Any:
        # "the suffix is non-empty" = true U true, whose expansion is true
        return self._temporal(("U", self.bdd.true, self.bdd.true), _NONEMPTY,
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
    # the translation allocates many tuples and creates no reference cycles: the cyclic
    # collector would only walk all of the process's objects again and again (a third of
    # the time of some translations)
    with collector_paused():
        new_python_work()
        order, temporal, size = _scan(formula)
        if minimal and compositional:
            final, accepting = _compositional(formula, max_states, order, temporal, size,
                                              stats)
        else:
            raw, acc_list = _explore(formula, max_states, order, stats=stats)
            final, accepting = minimize_diagram(raw, 0, acc_list.__getitem__, merge=minimal)
    _shared.declare(final.atoms)  # new atoms enter the shared manager in level order
    dfa = build_unchecked(DFA, tuple(sorted(final.atoms)), 0, accepting, DiagramEdges(final),
                          label)
    return dfa

_BOOL = (Op.NOT, Op.AND, Op.OR, Op.IMPLIES, Op.IFF)

_Aut = tuple[Diagram, frozenset[int]]  # a minimal automaton (initial state 0), not numbered


def _scan(root: Formula) -> tuple[list[str], dict[Formula, bool], dict[Formula, int]]:
    """The order of the atoms in the BDDs and diagrams of a translation, and for each node
    whether it is temporal (has a temporal operator) and its size as a tree.

    The order is that of first occurrence, left to right (MONA's, through LTLf2DFA's
    encoding), which keeps the atoms of each requirement together; sorted for formulas
    with few atoms, where any order gives small diagrams and the sorted one makes the
    canonical numbering a plain walk."""
    seen: dict[str, None] = {}
    temporal: dict[Formula, bool] = {}
    size: dict[Formula, int] = {}
    tops = A.TEMPORAL_OPS
    for node in A.postorder(root):
        args = node.args
        if not args:
            if node.op is Op.ATOM:
                seen.setdefault(node.name, None)  # type: ignore[arg-type]
            temporal[node] = node.op is Op.LAST
            size[node] = 1
            continue
        t, n = node.op in tops, 1
        for k in args:
            t = t or temporal[k]
            n += size[k]
        temporal[node], size[node] = t, n
    first = list(seen)
    return (sorted(first) if len(first) <= _SORTED_MAX_ATOMS else first), temporal, size


_SORTED_MAX_ATOMS = 6


def _compositional(formula: Formula, max_states: int, order: list[str],
                   temporal: dict[Formula, bool], size: dict[Formula, int],
                   stats: TranslationStats | None) -> _Aut:
    """The minimal automaton of ``formula``, built part by part: small parts by one
    progression (with a state budget), Boolean combinations by products, temporal
    operators over the automata of their operands when the budget runs out."""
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
            # Boolean combination, or some temporal operators with many state variables, the
            # attempt alone costs more than the parts)
            if _worth_trying(node, size, temporal):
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


def _worth_trying(node: Formula, size: dict[Formula, int],
                  temporal: dict[Formula, bool]) -> bool:
    """Whether to try translating ``node`` (temporal) in one progression before its parts."""
    if node.op in _BOOL:
        # each explored state costs about the size times the atoms (composition, split),
        # while parts of the same shape are translated once
        return (size[node] <= _TRY_MAX_SIZE
                and size[node] * len(A.atoms_of(node)) <= _TRY_MAX_WORK
                and not _independent_product(node, temporal))
    if len(node.args) < 2 or not all(temporal[k] for k in node.args):
        return True
    # a binary operator over two temporal operands with many state variables mostly runs
    # out of the budget, or explores many more states than its minimal automaton's, each
    # a composition over all of them; it is then built over its operands' automata,
    # explored exactly (an attempt of a few states costs more than it saves: over the
    # random formulas of benchmarks/ltlf, 16 states at most, halved, cost 4% more in all)
    return len(_plan(_encode_order(node), {})[0]) <= _TRY_MAX_VARS


# over the random formulas of benchmarks/ltlf, the parts cost less in all than the
# attempts from 15 variables on (some formulas more, a few ms at most)
_TRY_MAX_VARS = 14


def _independent_product(node: Formula, temporal: dict[Formula, bool]) -> bool:
    """Whether one progression of the ``&``/``|`` ``node`` would explore the product of
    at least ``_PRODUCT_MIN_GROUPS`` groups of temporal operands that share no atom
    (``F p1 & F p2 & F p3``): each group at least doubles the states of the others', except
    invariants (``G`` of a propositional formula under ``&``, ``F`` under ``|``) and
    conditions on the last letter (``G F`` or ``F G`` of a propositional formula).
    Products of the groups' automata build it for less (and the attempt often runs over
    its budget)."""
    if node.op not in (Op.AND, Op.OR):
        return False
    neutral = Op.ALWAYS if node.op is Op.AND else Op.EVENTUALLY
    group: dict[str, str] = {}  # union-find over atoms

    def find(a: str) -> str:
        while group[a] != a:
            group[a] = a = group[group[a]]
        return a

    doubling: list[str] = []  # an atom of each operand that doubles the states
    for k in node.args:
        if not temporal[k]:
            continue
        names = sorted(A.atoms_of(k))
        for a in names:
            group.setdefault(a, a)
        for a in names[1:]:
            group[find(a)] = find(names[0])
        if names and not _keeps_states(k, neutral, temporal):
            doubling.append(names[0])
    return len({find(a) for a in doubling}) >= _PRODUCT_MIN_GROUPS


# over the families and random formulas of benchmarks/ltlf, the products cost less than
# the attempt from three groups (eight states at least) on; from two, some cost more
_PRODUCT_MIN_GROUPS = 3


def _keeps_states(k: Formula, neutral: Op, temporal: dict[Formula, bool]) -> bool:
    """Whether operand ``k`` of a ``&``/``|`` whose invariants are ``neutral`` (G or F of a
    propositional formula) leaves the number of states of the others as it is."""
    if k.op is neutral and not temporal[k.args[0]]:
        return True
    inner = k.args[0] if k.op in (Op.ALWAYS, Op.EVENTUALLY) else None
    return (inner is not None and inner.op in (Op.ALWAYS, Op.EVENTUALLY)
            and inner.op is not k.op and not temporal[inner.args[0]])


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
                    canon=canon, stats=stats, exact=True)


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
    bit: dict[str, int] = {}
    masks = []  # the atoms of each part as bits
    for d, _ in parts:
        m = 0
        for x in d.atoms:
            m |= bit.setdefault(x, 1 << len(bit))
        masks.append(m)
    # the first pair of least size product of each kind (pairs in (i, j) order)
    near = far = None
    near_size = far_size = 0
    for i in range(len(parts)):
        si, mi = sizes[i], masks[i]
        for j in range(i + 1, len(parts)):
            size = si * sizes[j]
            if mi & masks[j]:
                if near is None or size < near_size:
                    near, near_size = (i, j), size
            elif far is None or size < far_size:
                far, far_size = (i, j), size
    if far is not None and (near is None or _UNRELATED_GAIN * far_size <= near_size):
        return far
    if near is None:  # pragma: no cover - two or more parts make a pair
        raise AssertionError("no pair")
    return near


def _complement(x: _Aut) -> _Aut:
    d, acc = x
    return d, frozenset(range(len(d.roots))) - acc


def _product(x: _Aut, y: _Aut, how: str, order: list[str], max_states: int,
             canon: bool = False, stats: TranslationStats | None = None) -> _Aut:
    (a, acc_a), (b, acc_b) = x, y
    d, accepting = product_pruned(a, acc_a, b, acc_b, how, levels=order)
    if stats is not None:
        stats.products.append((len(d.roots), len(d.nodes)))
    # a product is numbered as its own minimisation would number it when no states merge
    res = minimize_diagram(d, 0, accepting.__getitem__, canonical=canon, numbered=True)
    if len(res[0].roots) > max_states:
        raise LimitExceededError(f"LTLf to DFA: more than {max_states} states; raise "
                                 f"max_states (--max-states) to go further")
    return res


def _minimize(d: Diagram, accepting: list[bool], canon: bool) -> _Aut:
    if canon:
        return minimize_diagram(d, 0, accepting.__getitem__)
    return minimize_diagram(d, 0, accepting.__getitem__, canonical=False)


_TRY_BUDGET = 64
_MANY_VARS = 24  # a translation with more state variables tries half the budget
_SMALL_VARS = 16  # state variables of a translation with a small manager
_TRY_MAX_SIZE = 60
_TRY_MAX_WORK = 350  # size times atoms (over the families, the parts cost less beyond)
_CHAIN_MIN_SIZE = 500


class _OverBudget(Exception):
    pass


def _minimal(formula: Formula, max_states: int, order: list[str], budget: int | None = None,
             leaves: dict[str, _Aut] | None = None, canon: bool = False,
             stats: TranslationStats | None = None, exact: bool = False) -> _Aut:
    if leaves or canon:
        raw, accepting = _explore(formula, max_states, order, budget, leaves, stats, exact)
        return _minimize(raw, accepting, canon)
    shape, levels = _shape(formula, order)
    key = (shape, budget, max_states, exact)
    known = _PARTS.get(key)
    if known is None:
        run = TranslationStats()
        try:
            raw, accepting = _explore(formula, max_states, order, budget, None, run, exact)
        except _OverBudget:
            known = _remember(key, (None, run.progressions))
        else:
            d, acc = _minimize(raw, accepting, False)
            known = (d.nodes, d.roots, acc), run.progressions
            if d.num_nodes <= _PART_MAX_NODES:
                _remember(key, known)
    aut, explored = known
    if stats is not None:
        stats.progressions += explored
    if aut is None:
        raise _OverBudget
    nodes, roots, acc = aut
    return Diagram.unchecked(tuple(levels), nodes, roots), acc


# Parts of the same shape (the same formula up to a renaming of its atoms that keeps their
# order in the levels: the G(!(p_i & p_j)) of a mutual exclusion, the G(r_i -> F g_i) of a
# response family) have the same progression and the same intermediate minimal automaton
# over their own levels; a process remembers the last ones (the parts that ran over their
# budget too), with what their progression explored (for ``stats``).  Not for the result of
# a translation, whose numbering depends on the names.
_PARTS: dict[tuple, Any] = {}  # key -> ((nodes, roots, accepting) or None, progressions)
_PARTS_MAX = 512  # of at most _PART_MAX_NODES nodes each: some 10 MB at worst
_PART_MAX_NODES = 256


def _remember(key: tuple, value: Any) -> Any:
    """Store ``value`` for ``key`` (the oldest entry dropped when full); returns it."""
    if _PARTS_MAX > 0:
        oldest = next(iter(_PARTS), None) if len(_PARTS) >= _PARTS_MAX else None
        if oldest is not None:
            _PARTS.pop(oldest, None)
        _PARTS[key] = value
    return value


def _shape(formula: Formula, order: list[str]) -> tuple[tuple, list[str]]:
    """``formula``'s shape (:func:`hrspec.logic.ast.shape`) with atoms by their rank in its
    levels (``order`` restricted to its atoms), and those levels."""
    present = A.atoms_of(formula)
    levels = [a for a in order if a in present]
    rank = {a: i for i, a in enumerate(levels)}
    return A.shape(formula, rank.__getitem__), levels


def _encode(formula: Formula, atom_order: list[str],
            leaves: dict[str, _Aut]) -> tuple[_Encoder, Any, list[str]]:
    """An encoder of ``formula`` over a manager with its atoms on the top levels in
    ``atom_order`` (the shared manager for small formulas, else one of its own),
    ``enc(formula)`` and the levels."""
    nodes = _encode_order(formula)
    plan, atoms = _plan(nodes, leaves)
    present = set(atoms)
    for d, _ in leaves.values():
        present.update(d.atoms)
    # the diagram's levels: ``atom_order`` restricted to the formula's atoms
    levels = [a for a in atom_order if a in present]
    if len(plan) <= _SHARED_STATES and len(levels) <= _SHARED_ATOMS:
        mgr = _shared_manager()
    else:
        mgr = _Manager(len(levels), len(plan), small=len(plan) <= _SMALL_VARS)
    mgr.bind(levels)
    enc = _Encoder(mgr, plan, leaves=leaves)
    return enc, enc.encode(nodes), levels


def _explore(formula: Formula, max_states: int, atom_order: list[str],
             budget: int | None = None,
             leaves: dict[str, _Aut] | None = None,
             stats: TranslationStats | None = None,
             exact: bool = False) -> tuple[Diagram, list[bool]]:
    """The progression automaton of ``formula`` (its states numbered as explored) and
    which states accept; ``exact``: states identified by their suffix languages when the
    suffix vectors stay within their limits (no two explored states are equivalent)."""
    leaves = leaves or {}
    enc, init, levels = _encode(formula, atom_order, leaves)
    if budget is not None and len(enc.plan) > _MANY_VARS:
        # every state costs more with many variables (and such attempts fail more often)
        budget //= 2
    limits = _Limits(len(levels), max_states, budget, enc.nvars, stats)
    system = None
    if exact:
        system = suffix_system(enc.bdd, enc.raw, len(levels), enc.mgr.atom_slots,
                               _MAX_VECTORS, _MAX_CLASSES)
    if system is not None:
        start = {i for i, x in enumerate(system.vectors)
                 if holds(init, x, enc.mgr.atom_slots, enc.bdd)}
        del init, enc
        nodes, roots, accepting = _walk_vectors(system, start, limits)
    else:
        care = _care(enc, leaves)
        limits.nvars = enc.nvars  # with "non-empty", which the care set may create
        # substitutes agreeing with the expansions on the care set suffice (successors are
        # conjoined with it); CUDD's restrict to it is sometimes much smaller, but
        # composing it can cost exponentially more (nested F/X[!] chains), so the
        # conjunction is kept
        subst = {k: v & care for k, v in enc.subst.items()}
        nodes, roots, accepting = _walk_symbolic(enc.bdd, subst, care, init, limits)
    if stats is not None:
        stats.progressions.append((len(roots), limits.nvars))
    return Diagram.unchecked(tuple(levels), nodes, roots), accepting


def _care(enc: _Encoder, leaves: dict[str, _Aut]) -> Any:
    """Facts true of every suffix: the encoder's, every next-atom and leaf variable
    implies a non-empty suffix, and the leaf automata's (when they are small)."""
    ne = enc._nonempty()
    care = enc.care
    for v in enc._atom_vars + enc.leaf_vars:
        care &= ~v | ne
    if leaves and sum(len(d.roots) for d, _ in leaves.values()) <= _FACT_MAX_STATES:
        care &= _leaf_facts(enc, leaves)
    return care


class _Limits:
    """What bounds one progression: its atoms, ``max_states``, the attempt budget; and
    what it reports when it stops."""

    __slots__ = ("natoms", "max_states", "budget", "nvars", "stats", "bound")

    def __init__(self, natoms: int, max_states: int, budget: int | None, nvars: int,
                 stats: TranslationStats | None) -> None:
        self.natoms, self.max_states, self.budget = natoms, max_states, budget
        self.nvars, self.stats = nvars, stats
        # the number of states below which neither the budget nor the limit is reached
        self.bound = max_states if budget is None else min(budget, max_states)

    def fail(self, q: int) -> None:
        """Raise for state ``q`` (0-based), which reaches the budget or the limit."""
        if self.budget is not None and q >= self.budget:
            if self.stats is not None:
                self.stats.progressions.append((q, self.nvars))
            raise _OverBudget
        raise LimitExceededError(
            f"LTLf to DFA: more than {self.max_states} states explored for a formula "
            f"over {self.natoms} atoms; raise max_states (--max-states) to go further")


def _walk_symbolic(bdd: Any, subst: dict[str, Any], care: Any, init: Any, limits: _Limits
                   ) -> tuple[list, list[int], list[bool]]:
    """The progression from ``init`` by composition with ``subst``, states identified
    modulo ``care``: the diagram's nodes, roots and accepting flags."""
    ids: dict[Any, int] = {}  # state BDD (modulo the facts) -> state (the keys hold their nodes)
    states: list[Any] = []
    bound = limits.bound

    def state_of(u: Any) -> int:
        # identity modulo the valid facts; a small representative (CUDD's restrict to the
        # care set) is kept for composition: composing ``care`` itself would blow up
        u = u & care
        q = ids.get(u)
        if q is None:
            q = len(states)
            if q >= bound:
                limits.fail(q)
            ids[u] = q
            states.append(_cudd.restrict(u, care))
        return q

    splitter = _Splitter(limits.natoms, state_of)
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
    nodes = splitter.build.nodes
    del splitter
    states.clear()
    ids.clear()
    return nodes, roots, accepting


def _walk_vectors(system: SuffixSystem, start: set[int], limits: _Limits
                  ) -> tuple[list, list[int], list[bool]]:
    """The automaton whose states are the sets of suffix vectors on which the remaining
    obligation holds (element ``i``: vector ``i``), from ``start``: the diagram's nodes,
    roots and accepting flags (vector 0 is the empty suffix)."""
    kinds: dict[tuple[int, ...], int] = {}  # distinct steps (several classes may share one)
    kind_of = [kinds.setdefault(tuple(st), len(kinds)) for st in system.steps]
    sets = (_SmallSets if len(system.vectors) <= _SMALL_SETS else _LargeSets)(
        list(kinds), len(system.vectors))
    ids: dict[bytes, int] = {}  # a set's key -> state
    keys: list[bytes] = []

    def state_of(key: bytes) -> int:
        q = ids.get(key)
        if q is None:
            q = len(keys)
            if q >= limits.bound:
                limits.fail(q)
            ids[key] = q
            keys.append(key)
        return q

    state_of(sets.key(start))
    table = NodeTable()
    roots: list[int] = []
    accepting: list[bool] = []
    q = 0
    while q < len(keys):
        key = keys[q]
        accepting.append(sets.has_empty(key))
        succ = [~state_of(k) for k in sets.preimages(key)]
        roots.append(_relabel_classes(system, [succ[k] for k in kind_of], table))
        q += 1
    return table.nodes, roots, accepting


_SMALL_SETS = 256  # sets of suffix vectors up to this many as bytes, beyond as numpy arrays


class _SmallSets:
    """Sets of suffix vectors as ``bytes`` (one 0/1 byte per vector) and their preimages
    under the letter steps by ``operator.itemgetter``."""

    def __init__(self, steps: list[tuple[int, ...]], nvec: int) -> None:
        self.nvec = nvec
        self.getters = [operator.itemgetter(*st) for st in steps]

    def key(self, members: set[int]) -> bytes:
        return bytes(int(i in members) for i in range(self.nvec))

    def has_empty(self, key: bytes) -> bool:
        return bool(key[0])

    def preimages(self, key: bytes) -> list[bytes]:
        if self.nvec == 1:
            return [bytes((g(key),)) for g in self.getters]
        return [bytes(g(key)) for g in self.getters]


class _LargeSets:
    """Sets of suffix vectors as packed bit strings, their preimages as one gather of
    numpy arrays per set."""

    def __init__(self, steps: list[tuple[int, ...]], nvec: int) -> None:
        import numpy as np  # only here: importing it costs more than most translations

        self.np = np
        self.nvec = nvec
        self.steps = np.array(steps, dtype=np.intp)

    def key(self, members: set[int]) -> bytes:
        m = self.np.zeros(self.nvec, dtype=bool)
        m[sorted(members)] = True
        return self.np.packbits(m).tobytes()

    def has_empty(self, key: bytes) -> bool:
        return bool(key[0] & 0x80)

    def preimages(self, key: bytes) -> list[bytes]:
        np = self.np
        m = np.unpackbits(np.frombuffer(key, dtype=np.uint8), count=self.nvec).astype(bool)
        return [row.tobytes() for row in np.packbits(m[self.steps], axis=1)]


def _relabel_classes(system: SuffixSystem, leaf: list[int], table: NodeTable) -> int:
    """The letter-class diagram of ``system`` with leaf ``~c`` replaced by ``leaf[c]``,
    hash-consed in ``table``."""
    ref: list[int] = []
    for lev, lo, hi in system.nodes:
        ref.append(table.mk(lev, leaf[~lo] if lo < 0 else ref[lo],
                            leaf[~hi] if hi < 0 else ref[hi]))
    root = system.root
    return leaf[~root] if root < 0 else ref[root]


_MAX_VECTORS = 4096
_MAX_CLASSES = 512


def _leaf_facts(enc: _Encoder, leaves: dict[str, _Aut]) -> Any:
    """The two-literal facts between the leaf automata's state variables: for states ``p``,
    ``q`` and acceptances ``x``, ``y`` that no word realises together ("accepted from
    ``p``" is ``x`` and "accepted from ``q``" is ``y``), the clause excluding them.
    Inclusions, disjointness and coverings between the operands' residual languages are
    then known to the state identification (a pending set that contains a state and one
    whose language includes it is the same state as the set without the latter)."""
    bdd = enc.bdd
    names = list(leaves)
    fact = bdd.true
    for i, m in enumerate(names):
        for n in names[i:]:
            (da, acc_a), (db, acc_b) = leaves[m], leaves[n]
            lm, ln = enc.leaf_lits[m], enc.leaf_lits[n]
            sa = [q for q, r in enumerate(da.roots) if r != ~q]
            sb = [q for q, r in enumerate(db.roots) if r != ~q]
            combos = acceptance_combinations(da, acc_a, db, acc_b, sa, sb)
            for (p, q), mask in combos.items():
                if mask == 15 or (m == n and p >= q):
                    continue
                for x in (0, 1):
                    for y in (0, 1):
                        if not mask >> (2 * x + y) & 1:
                            lp = ~lm[p] if x else lm[p]
                            lq = ~ln[q] if y else ln[q]
                            new = fact & (lp | lq)
                            if len(new) <= _FACT_NODES:
                                fact = new
    return fact


_FACT_MAX_STATES = 64  # leaf automata with more states in all get no facts (quadratic)
_FACT_NODES = 2000  # a fact that would make the conjunction of facts larger is left out


def _eval_zero(u: Any, bdd: Any) -> bool:
    """Value of ``u`` when every variable is false (the empty suffix: every state variable
    stands for an X[!], U or next-atom obligation, all false on the empty trace)."""
    while u.level != _LEAF_LEVEL:
        lo = u.low
        u = ~lo if u.negated else lo
    return u == bdd.true


