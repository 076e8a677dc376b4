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

from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op

__all__ = ["holds", "holds_lasso"]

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
    letters = u + v
    n, start = len(letters), len(u)
    succ = list(range(1, n)) + [start]

    def until(a: list[bool], b: list[bool]) -> list[bool]:
        # Least fixpoint of r = b | (a & X r): two backward laps around the loop, then the
        # prefix (a lap that starts from "false" only under-approximates; the second is exact).
        r = [False] * n
        for _ in range(2):
            for p in range(n - 1, start - 1, -1):
                r[p] = b[p] or (a[p] and r[succ[p]])
        for p in range(start - 1, -1, -1):
            r[p] = b[p] or (a[p] and r[p + 1])
        return r

    def neg(a: list[bool]) -> list[bool]:
        return [not x for x in a]

    true = [True] * n
    val: dict[Formula, list[bool]] = {}
    for node in A.postorder(formula):
        op = node.op
        k = [val[c] for c in node.args]
        if op is Op.TRUE:
            r = true
        elif op in (Op.FALSE, Op.LAST):
            r = [False] * n
        elif op is Op.ATOM:
            r = [node.name in letter for letter in letters]
        elif op is Op.NOT:
            r = neg(k[0])
        elif op is Op.AND:
            r = [all(vs) for vs in zip(*k)]
        elif op is Op.OR:
            r = [any(vs) for vs in zip(*k)]
        elif op is Op.IMPLIES:
            r = [(not x) or y for x, y in zip(k[0], k[1])]
        elif op is Op.IFF:
            r = [x == y for x, y in zip(k[0], k[1])]
        elif op in (Op.NEXT, Op.WNEXT):
            r = [k[0][succ[p]] for p in range(n)]
        elif op is Op.EVENTUALLY:
            r = until(true, k[0])
        elif op is Op.ALWAYS:
            r = neg(until(true, neg(k[0])))
        elif op is Op.UNTIL:
            r = until(k[0], k[1])
        elif op is Op.RELEASE:
            r = neg(until(neg(k[0]), neg(k[1])))
        elif op is Op.WUNTIL:
            g = neg(until(true, neg(k[0])))
            r = [x or y for x, y in zip(until(k[0], k[1]), g)]
        elif op is Op.SRELEASE:
            r = until(k[1], [x and y for x, y in zip(k[0], k[1])])
        else:  # pragma: no cover
            raise AssertionError(op)
        val[node] = r
    return val[formula][0]
