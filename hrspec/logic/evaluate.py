"""Direct evaluation of formulas on traces, independent of the automata translators.

These functions decide a formula on a given word straight from the semantics, without
building an automaton, so that they can check the translators and the controller:

* :func:`holds` — LTLf on a finite trace (the empty trace included, with the ε rule of
  ``docs/syntax.md``: on ε atoms are false, ``X[!]``, ``F``, ``U``, ``M`` are false and
  ``WX``, ``G``, ``R``, ``W``, ``last`` are true);
* :func:`prefix_holds` — the value of :func:`holds` on every prefix of a trace at once;
* :func:`holds_lasso` — LTL on an ultimately periodic word ``prefix · loop^ω``;
* :func:`can_extend` / :func:`witness` — whether (and how) a finite trace can be continued
  into a trace satisfying an LTLf formula, i.e. whether it lies in the prefix closure of
  the formula's language.

All of them are iterative (no recursion on the depth of the formula), so formulas of any
depth are fine.  :func:`holds` and :func:`holds_lasso` are linear in the number of distinct
subformulas times the length of the word.

>>> from hrspec.grammar.formula import parse_formula
>>> f = parse_formula("G !at.ward & F at.exit")
>>> holds(f, [frozenset(), frozenset({"at.exit"})])
True
>>> can_extend(f, [frozenset({"at.ward"})])
False
>>> witness(f, [frozenset()])
[frozenset({'at.exit'})]
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Sequence
from typing import Any

from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op

__all__ = ["holds", "prefix_holds", "holds_lasso", "can_extend", "witness",
           "DEFAULT_MAX_STATES"]

Letter = frozenset[str]

DEFAULT_MAX_STATES = 100_000

# Truth value on the empty trace of the temporal operators and constants.
_EMPTY = {Op.NEXT: False, Op.EVENTUALLY: False, Op.UNTIL: False, Op.SRELEASE: False,
          Op.WNEXT: True, Op.ALWAYS: True, Op.RELEASE: True, Op.WUNTIL: True,
          Op.LAST: True, Op.TRUE: True, Op.FALSE: False, Op.ATOM: False}


def _letters(trace: Iterable[Iterable[str]]) -> list[Letter]:
    out = []
    for letter in trace:
        if isinstance(letter, (str, bytes)) or not isinstance(letter, Iterable):
            raise TypeError(f"a letter is a set of atom names, got {letter!r}")
        out.append(frozenset(letter))
    return out


def _check_formula(formula: object) -> Formula:
    if not isinstance(formula, Formula):
        raise TypeError(f"a Formula is expected, got {type(formula).__name__}")
    return formula


def _boolean_value(node: Formula, kids: list[bool]) -> bool:
    op = node.op
    if op is Op.NOT:
        return not kids[0]
    if op is Op.AND:
        return all(kids)
    if op is Op.OR:
        return any(kids)
    if op is Op.IMPLIES:
        return (not kids[0]) or kids[1]
    if op is Op.IFF:
        return kids[0] == kids[1]
    raise AssertionError(op)  # pragma: no cover


def _empty_value(formula: Formula) -> bool:
    """Whether the empty trace satisfies ``formula``."""
    val: dict[Formula, bool] = {}
    for node in A.postorder(formula):
        if node.op in _EMPTY:
            val[node] = _EMPTY[node.op]
        else:
            val[node] = _boolean_value(node, [val[c] for c in node.args])
    return val[formula]


# ----------------------------------------------------------------------------- finite traces
#
# Each subformula gets one integer used as a bit vector over the positions of the trace,
# position p stored at bit n-1-p (bit 0 is the last position).  The value at p of "next"
# operators then sits one bit lower, and a U b is the carry chain
# r_i = b_i | (a_i & r_{i-1}), which one integer addition computes.

def _until_bits(a: int, b: int, full: int) -> int:
    x, y = a | b, b
    carries = (x + y) ^ x ^ y
    return (carries >> 1) & full


def holds(formula: Formula, trace: Sequence[Iterable[str]]) -> bool:
    """Whether the finite trace ``trace`` satisfies the LTLf formula ``formula``.

    Parameters
    ----------
    formula : Formula
        Any formula (``last`` included); ``X[!]`` is strong and ``WX`` weak next.
    trace : sequence of sets of str
        The letters; a letter is the set of atoms true there.  May be empty.

    Returns
    -------
    bool
    """
    _check_formula(formula)
    letters = _letters(trace)
    n = len(letters)
    if n == 0:
        return _empty_value(formula)
    full = (1 << n) - 1
    atom_bits: dict[str, int] = {}
    for p, letter in enumerate(letters):
        bit = 1 << (n - 1 - p)
        for name in letter:
            atom_bits[name] = atom_bits.get(name, 0) | bit
    val: dict[Formula, int] = {}
    for node in A.postorder(formula):
        op = node.op
        k = [val[c] for c in node.args]
        if op is Op.TRUE:
            r = full
        elif op is Op.FALSE:
            r = 0
        elif op is Op.ATOM:
            r = atom_bits.get(node.name, 0)  # type: ignore[arg-type]
        elif op is Op.LAST:
            r = 1
        elif op is Op.NOT:
            r = full & ~k[0]
        elif op is Op.AND:
            r = full
            for v in k:
                r &= v
        elif op is Op.OR:
            r = 0
            for v in k:
                r |= v
        elif op is Op.IMPLIES:
            r = (full & ~k[0]) | k[1]
        elif op is Op.IFF:
            r = full & ~(k[0] ^ k[1])
        elif op is Op.NEXT:
            r = (k[0] << 1) & full
        elif op is Op.WNEXT:
            r = ((k[0] << 1) & full) | 1
        elif op is Op.EVENTUALLY:
            r = _until_bits(full, k[0], full)
        elif op is Op.ALWAYS:
            r = full & ~_until_bits(full, full & ~k[0], full)
        elif op is Op.UNTIL:
            r = _until_bits(k[0], k[1], full)
        elif op is Op.RELEASE:   # a R b = !(!a U !b)
            r = full & ~_until_bits(full & ~k[0], full & ~k[1], full)
        elif op is Op.WUNTIL:    # a W b = (a U b) | G a
            r = _until_bits(k[0], k[1], full) | (full & ~_until_bits(full, full & ~k[0], full))
        elif op is Op.SRELEASE:  # a M b = b U (a & b)
            r = _until_bits(k[1], k[0] & k[1], full)
        else:  # pragma: no cover
            raise AssertionError(op)
        val[node] = r
    return bool(val[formula] >> (n - 1) & 1)


# ----------------------------------------------------------------------------- lasso words

def holds_lasso(formula: Formula, prefix: Sequence[Iterable[str]],
                loop: Sequence[Iterable[str]]) -> bool:
    """Whether the infinite word ``prefix · loop^ω`` satisfies the LTL formula ``formula``.

    On infinite words ``X[!]`` and ``WX`` are both plain next, and ``last`` (there is no last
    position) is false everywhere.

    Parameters
    ----------
    formula : Formula
    prefix : sequence of sets of str
        The finite part u (may be empty).
    loop : sequence of sets of str
        The repeated part v (non-empty).

    Returns
    -------
    bool

    Raises
    ------
    ValueError
        If ``loop`` is empty.
    """
    _check_formula(formula)
    u, v = _letters(prefix), _letters(loop)
    if not v:
        raise ValueError("the loop of a lasso word must be non-empty")
    word = _Lasso(u + v, len(u))
    val: dict[Formula, list[bool]] = {}
    for node in A.postorder(formula):
        val[node] = word.values(node, [val[c] for c in node.args])
    return val[formula][0]


class _Lasso:
    """The positions of a lasso word ``letters[:start] · letters[start:]^ω``."""

    def __init__(self, letters: list[Letter], start: int) -> None:
        self.letters = letters
        self.n = n = len(letters)
        self.start = start
        self.succ = list(range(1, n)) + [start]
        self.true = [True] * n

    def until(self, a: list[bool], b: list[bool]) -> list[bool]:
        # Least fixpoint of r = b | (a & X r): two backward laps around the loop, then the
        # prefix (a lap that starts from "false" only under-approximates; the second is exact).
        n, start, succ = self.n, self.start, self.succ
        r = [False] * n
        for _ in range(2):
            for p in range(n - 1, start - 1, -1):
                r[p] = b[p] or (a[p] and r[succ[p]])
        for p in range(start - 1, -1, -1):
            r[p] = b[p] or (a[p] and r[p + 1])
        return r

    def values(self, node: Formula, k: list[list[bool]]) -> list[bool]:
        """The truth of ``node`` at each position, given those of its children ``k``."""
        op, n, true, until = node.op, self.n, self.true, self.until
        if op is Op.TRUE:
            return true
        if op in (Op.FALSE, Op.LAST):
            return [False] * n
        if op is Op.ATOM:
            return [node.name in letter for letter in self.letters]
        if op is Op.NOT:
            return _neg_bits(k[0])
        if op is Op.AND:
            return [all(vs) for vs in zip(*k)]
        if op is Op.OR:
            return [any(vs) for vs in zip(*k)]
        if op is Op.IMPLIES:
            return [(not x) or y for x, y in zip(k[0], k[1])]
        if op is Op.IFF:
            return [x == y for x, y in zip(k[0], k[1])]
        if op in (Op.NEXT, Op.WNEXT):
            return [k[0][self.succ[p]] for p in range(n)]
        if op is Op.EVENTUALLY:
            return until(true, k[0])
        if op is Op.ALWAYS:
            return _neg_bits(until(true, _neg_bits(k[0])))
        if op is Op.UNTIL:
            return until(k[0], k[1])
        if op is Op.RELEASE:
            return _neg_bits(until(_neg_bits(k[0]), _neg_bits(k[1])))
        if op is Op.WUNTIL:
            g = _neg_bits(until(true, _neg_bits(k[0])))
            return [x or y for x, y in zip(until(k[0], k[1]), g)]
        if op is Op.SRELEASE:
            return until(k[1], [x and y for x, y in zip(k[0], k[1])])
        raise AssertionError(op)  # pragma: no cover


def _neg_bits(a: list[bool]) -> list[bool]:
    return [not x for x in a]


# ----------------------------------------------------------------------------- extension
#
# LTLf progression.  A formula that must hold "now" (at a position that exists) unfolds into
# a disjunction of *terms*: literals on the current letter plus obligations for the next
# position, each strong (X[!] g: the next position must exist and satisfy g) or weak
# (WX g: if there is a next position, it satisfies g).  A conjunction of obligations is a
# *node* (strong, gs): "the rest of the trace is non-empty if strong, and if it is non-empty
# every g in gs holds at its first position".  A node accepts the end of the trace iff it is
# not strong.  Nodes are canonical (frozensets of interned formulas) and come from a finite
# set (subformulas, their negations and their X/WX wrappers), so the search is finite.

_Term = tuple[frozenset[str], frozenset[str], bool, frozenset[Formula]]  # (pos, neg, strong, gs)
_Node = tuple[bool, frozenset[Formula]]
_Expansion = tuple[Any, ...]  # see _expand
_TRUE_TERM: _Term = (frozenset(), frozenset(), False, frozenset())


def _neg(f: Formula) -> Formula:
    return f.args[0] if f.op is Op.NOT else A.not_(f)


def _expand(f: Formula) -> _Expansion:
    """The meaning of ``f`` at an existing position, one unfolding step deep.

    One of ``("const", b)``, ``("lit", name, positive)``, ``("and", kids)``, ``("or", kids)``,
    ``("obl", strong, g)``.
    """
    while f.op is Op.NOT and f.args[0].op is Op.NOT:
        f = f.args[0].args[0]
    return _expand_negation(f) if f.op is Op.NOT else _expand_positive(f)


def _expand_positive(f: Formula) -> _Expansion:
    """:func:`_expand` of a formula that is not a negation."""
    op = f.op
    if op is Op.TRUE:
        return ("const", True)
    if op is Op.FALSE:
        return ("const", False)
    if op is Op.ATOM:
        return ("lit", f.name, True)
    if op is Op.LAST:
        return ("obl", False, A.FALSE)
    if op is Op.NEXT:
        return ("obl", True, f.args[0])
    if op is Op.WNEXT:
        return ("obl", False, f.args[0])
    if op is Op.AND:
        return ("and", f.args)
    if op is Op.OR:
        return ("or", f.args)
    if op is Op.IMPLIES:
        return ("or", (_neg(f.args[0]), f.args[1]))
    if op is Op.IFF:
        x, y = f.args
        return ("or", (A.and_(x, y), A.and_(_neg(x), _neg(y))))
    if op is Op.EVENTUALLY:
        return ("or", (f.args[0], A.next_(f)))
    if op is Op.ALWAYS:
        return ("and", (f.args[0], A.wnext(f)))
    if op is Op.UNTIL:
        x, y = f.args
        return ("or", (y, A.and_(x, A.next_(f))))
    if op is Op.RELEASE:
        x, y = f.args
        return ("and", (y, A.or_(x, A.wnext(f))))
    if op is Op.WUNTIL:
        x, y = f.args
        return ("or", (y, A.and_(x, A.wnext(f))))
    if op is Op.SRELEASE:
        x, y = f.args
        return ("and", (y, A.or_(x, A.next_(f))))
    raise AssertionError(op)  # pragma: no cover


def _expand_negation(f: Formula) -> _Expansion:
    """:func:`_expand` of ``f = !g`` where ``g`` is not a negation."""
    g = f.args[0]
    op = g.op
    if op is Op.TRUE:
        return ("const", False)
    if op is Op.FALSE:
        return ("const", True)
    if op is Op.ATOM:
        return ("lit", g.name, False)
    if op is Op.LAST:
        return ("obl", True, A.TRUE)
    if op is Op.NEXT:
        return ("obl", False, _neg(g.args[0]))
    if op is Op.WNEXT:
        return ("obl", True, _neg(g.args[0]))
    if op is Op.AND:
        return ("or", tuple(_neg(x) for x in g.args))
    if op is Op.OR:
        return ("and", tuple(_neg(x) for x in g.args))
    if op is Op.IMPLIES:
        return ("and", (g.args[0], _neg(g.args[1])))
    if op is Op.IFF:
        x, y = g.args
        return ("or", (A.and_(x, _neg(y)), A.and_(_neg(x), y)))
    if op is Op.EVENTUALLY:   # !F h = !h & WX !F h
        return ("and", (_neg(g.args[0]), A.wnext(f)))
    if op is Op.ALWAYS:       # !G h = !h | X[!] !G h
        return ("or", (_neg(g.args[0]), A.next_(f)))
    x, y = g.args
    if op is Op.UNTIL:        # !(x U y) = !y & (!x | WX !(x U y))
        return ("and", (_neg(y), A.or_(_neg(x), A.wnext(f))))
    if op is Op.RELEASE:      # !(x R y) = !y | (!x & X[!] !(x R y))
        return ("or", (_neg(y), A.and_(_neg(x), A.next_(f))))
    if op is Op.WUNTIL:       # !(x W y) = !y & (!x | X[!] !(x W y))
        return ("and", (_neg(y), A.or_(_neg(x), A.next_(f))))
    if op is Op.SRELEASE:     # !(x M y) = !y | (!x & WX !(x M y))
        return ("or", (_neg(y), A.and_(_neg(x), A.wnext(f))))
    raise AssertionError(op)  # pragma: no cover


def _conj(s: _Term, t: _Term) -> _Term | None:
    pos, neg = s[0] | t[0], s[1] | t[1]
    if pos & neg:
        return None
    strong, gs = s[2] or t[2], s[3] | t[3]
    if A.FALSE in gs:
        if strong:
            return None
        gs = frozenset({A.FALSE})
    return (pos, neg, strong, gs)


class _Search:
    """Terms of formulas and successors of nodes, cached, with a size budget."""

    def __init__(self, max_states: int) -> None:
        if not isinstance(max_states, int) or isinstance(max_states, bool) or max_states < 1:
            raise ValueError(f"max_states must be a positive integer, got {max_states!r}")
        self.max_states = max_states
        self._terms: dict[Formula, tuple[_Term, ...]] = {}
        self._succ: dict[_Node, tuple[tuple[frozenset, frozenset, _Node], ...]] = {}

    def _limit(self, what: str, count: int) -> None:
        if count > self.max_states:
            raise LimitExceededError(
                f"deciding whether the trace can be extended needs more than {self.max_states} "
                f"{what} (max_states); raise max_states or simplify the formula")

    def _product(self, parts: Iterable[tuple[_Term, ...]]) -> tuple[_Term, ...]:
        acc: set[_Term] = {_TRUE_TERM}
        for part in parts:
            nxt: set[_Term] = set()
            for s in acc:
                for t in part:
                    u = _conj(s, t)
                    if u is not None:
                        nxt.add(u)
            self._limit("terms in one unfolding", len(nxt))
            acc = nxt
            if not acc:
                break
        return tuple(acc)

    def terms(self, root: Formula) -> tuple[_Term, ...]:
        """The disjunction of terms equivalent to ``root`` at an existing position."""
        memo = self._terms
        stack: list[tuple[Formula, bool]] = [(root, False)]
        while stack:
            f, ready = stack.pop()
            if f in memo:
                continue
            e = _expand(f)
            kind = e[0]
            if kind in ("and", "or"):
                kids = e[1]
                if not ready:
                    stack.append((f, True))
                    stack.extend((k, False) for k in kids if k not in memo)
                    continue
                if kind == "and":
                    memo[f] = self._product(memo[k] for k in kids)
                else:
                    union = {t for k in kids for t in memo[k]}
                    self._limit("terms in one unfolding", len(union))
                    memo[f] = tuple(union)
            elif kind == "const":
                memo[f] = (_TRUE_TERM,) if e[1] else ()
            elif kind == "lit":
                name = frozenset({e[1]})
                memo[f] = ((name, frozenset(), False, frozenset()) if e[2] else
                           (frozenset(), name, False, frozenset()),)
            else:
                _, strong, g = e
                if g is A.TRUE:
                    memo[f] = ((frozenset(), frozenset(), strong, frozenset()),)
                elif g is A.FALSE and strong:
                    memo[f] = ()
                else:
                    memo[f] = ((frozenset(), frozenset(), strong, frozenset({g})),)
        return memo[root]

    def successors(self, node: _Node) -> tuple[tuple[frozenset, frozenset, _Node], ...]:
        """``(positive, negative, next node)`` for the letters the node's first position can have."""
        out = self._succ.get(node)
        if out is None:
            _, gs = node
            terms = self._product(self.terms(g) for g in gs) if gs else (_TRUE_TERM,)
            out = tuple((pos, neg, (strong, nxt)) for pos, neg, strong, nxt in terms)
            self._succ[node] = out
        return out

    def run(self, formula: Formula, letters: Sequence[Letter]) -> list[set[_Node]]:
        """The node sets after each prefix of ``letters`` (index i: after i letters)."""
        current: set[_Node] = {(True, frozenset({formula}))}
        out = [current]
        for letter in letters:
            nxt: set[_Node] = set()
            for node in current:
                for pos, neg, succ in self.successors(node):
                    if pos <= letter and not (neg & letter):
                        nxt.add(succ)
            self._limit("states while reading the trace", len(nxt))
            current = nxt
            out.append(current)
        return out


def prefix_holds(formula: Formula, trace: Sequence[Iterable[str]], *,
                 max_states: int = DEFAULT_MAX_STATES) -> list[bool]:
    """Whether each prefix of ``trace`` satisfies ``formula`` (LTLf).

    Parameters
    ----------
    formula : Formula
    trace : sequence of sets of str
    max_states : int
        Bound on the number of progression states kept while reading the trace.

    Returns
    -------
    list of bool
        ``out[i]`` is whether ``trace[:i]`` satisfies ``formula``, for ``i = 0 .. len(trace)``.

    Raises
    ------
    LimitExceededError
        If more than ``max_states`` states are needed.
    """
    _check_formula(formula)
    letters = _letters(trace)
    search = _Search(max_states)
    sets = search.run(formula, letters)
    return [_empty_value(formula)] + [any(not strong for strong, _ in s) for s in sets[1:]]


def witness(formula: Formula, trace: Sequence[Iterable[str]], *,
            max_states: int = DEFAULT_MAX_STATES) -> list[Letter] | None:
    """A shortest finite continuation ``v`` with ``trace · v`` satisfying ``formula``, or None.

    Letters of the continuation are subsets of the formula's atoms; ``[]`` means the trace
    itself satisfies the formula.

    Parameters
    ----------
    formula : Formula
        An LTLf formula.
    trace : sequence of sets of str
        The prefix read so far (may be empty).
    max_states : int
        Bound on the number of states the search may visit.

    Returns
    -------
    list of frozenset of str, or None
        None iff no finite continuation satisfies the formula.

    Raises
    ------
    LimitExceededError
        If the search needs more than ``max_states`` states.
    """
    _check_formula(formula)
    letters = _letters(trace)
    if not letters and _empty_value(formula):
        return []
    search = _Search(max_states)
    start = search.run(formula, letters)[-1]
    parent: dict[_Node, tuple[_Node, Letter] | None] = {node: None for node in start}
    queue = deque(start)
    while queue:
        node = queue.popleft()
        if not node[0]:
            path: list[Letter] = []
            step = parent[node]
            while step is not None:
                node, letter = step
                path.append(letter)
                step = parent[node]
            return path[::-1]
        for pos, _neg, succ in search.successors(node):
            if succ not in parent:
                parent[succ] = (node, pos)
                search._limit("states in the search", len(parent))
                queue.append(succ)
    return None


def can_extend(formula: Formula, trace: Sequence[Iterable[str]], *,
               max_states: int = DEFAULT_MAX_STATES) -> bool:
    """Whether some finite continuation ``v`` (possibly empty) gives ``trace · v ⊨ formula``.

    That is, whether ``trace`` is in the prefix closure of the formula's finite-trace language.

    Parameters
    ----------
    formula : Formula
        An LTLf formula.
    trace : sequence of sets of str
    max_states : int
        Bound on the number of states the search may visit.

    Returns
    -------
    bool

    Raises
    ------
    LimitExceededError
        If the search needs more than ``max_states`` states.
    """
    return witness(formula, trace, max_states=max_states) is not None
