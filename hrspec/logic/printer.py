"""Printing formulas in hrspec's (default, Spot-compatible) syntax; the output re-parses with
``parse_formula(text)`` to the same AST.

>>> from hrspec.logic.ast import atom, until, eventually, and_
>>> to_str(and_(atom("a"), until(atom("b"), eventually(atom("c")))))
'a & b U F c'
"""

from __future__ import annotations

import functools
from typing import Literal

from hrspec.logic.ast import ATOM_RE, Formula, Op

__all__ = ["to_str", "atom_to_str"]

# Lower-case words that the parser does not read as atoms (xor is an operator after an operand).
_KEYWORDS = frozenset({"true", "false", "tt", "ff", "last", "xor"})

# Binding strength (higher binds tighter), the grammar's levels: -> and <-> share one level,
# so do U R W M; both levels nest to the right.
_PREC = {Op.IFF: 1, Op.IMPLIES: 1, Op.OR: 2, Op.AND: 3, Op.UNTIL: 4,
         Op.RELEASE: 4, Op.WUNTIL: 4, Op.SRELEASE: 4}
_UNARY_PREC = 5
_ATOMIC = 6
_SYMBOL = {Op.IFF: "<->", Op.IMPLIES: "->", Op.OR: "|", Op.AND: "&", Op.UNTIL: "U",
           Op.RELEASE: "R", Op.WUNTIL: "W", Op.SRELEASE: "M"}
_RIGHT_ASSOC = {Op.IFF, Op.IMPLIES, Op.UNTIL, Op.RELEASE, Op.WUNTIL, Op.SRELEASE}
_SPACED = {op: f" {sym} " for op, sym in _SYMBOL.items()}
_WORDS_LTL = {Op.NOT: "!", Op.NEXT: "X ", Op.WNEXT: "WX ", Op.EVENTUALLY: "F ", Op.ALWAYS: "G "}
_WORDS_LTLF = {**_WORDS_LTL, Op.NEXT: "X[!] "}


def atom_to_str(name: str) -> str:
    """An atom as written: bare when it is a plain lower-case name, else quoted (``\\``
    escapes ``"`` and ``\\`` inside the quotes)."""
    if ATOM_RE.match(name) and name not in _KEYWORDS:
        return name
    if "\n" in name:
        raise ValueError(f"atom name {name!r} cannot be written in formula syntax")
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


@functools.lru_cache(maxsize=4096)
def _atom(name: str) -> str:
    return atom_to_str(name)


def _prec(f: Formula) -> int:
    if f.op in _PREC:
        return _PREC[f.op]
    if f.args:
        return _UNARY_PREC
    return _ATOMIC


def to_str(f: Formula, logic: Literal["ltl", "ltlf"] = "ltlf") -> str:
    """The formula as text with minimal parentheses.

    In ``"ltlf"`` strong next prints as ``X[!]``; in ``"ltl"`` as ``X``.
    """
    parts: list[str] = []
    stack: list[Formula | str] = [f]
    words = _WORDS_LTLF if logic == "ltlf" else _WORDS_LTL
    push, emit = stack.append, parts.append
    while stack:
        item = stack.pop()
        if type(item) is str:
            emit(item)
            continue
        op = item.op  # type: ignore[union-attr]
        args = item.args  # type: ignore[union-attr]
        if op is Op.ATOM:
            emit(_atom(item.name or ""))  # type: ignore[union-attr]
        elif not args:
            emit(op.value)
        elif len(args) == 1:
            emit(words[op])
            _push(push, args[0], _UNARY_PREC)
        else:
            prec = _PREC[op]
            symbol = _SPACED[op]
            last = len(args) - 1
            right = op in _RIGHT_ASSOC
            for i in range(last, -1, -1):
                _push(push, args[i], prec if right and i == last else prec + 1)
                if i:
                    push(symbol)
    return "".join(parts)


def _push(push, child: Formula, need: int) -> None:
    """Push ``child`` for printing, in parentheses when it binds looser than ``need``
    (in reverse: the stack pops the opening one first)."""
    if _prec(child) >= need:
        push(child)
    else:
        push(")")
        push(child)
        push("(")
