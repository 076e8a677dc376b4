"""Printing formulas in hrspec's (default, Spot-compatible) syntax; the output re-parses with
``parse_formula(text)`` to the same AST.

>>> from hrspec.logic.ast import atom, until, eventually, and_
>>> to_str(and_(atom("a"), until(atom("b"), eventually(atom("c")))))
'a & b U F c'
"""

from __future__ import annotations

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


def atom_to_str(name: str) -> str:
    """An atom as written: bare when it is a plain lower-case name, else quoted (``\\``
    escapes ``"`` and ``\\`` inside the quotes)."""
    if ATOM_RE.match(name) and name not in _KEYWORDS:
        return name
    if "\n" in name:
        raise ValueError(f"atom name {name!r} cannot be written in formula syntax")
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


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
    stack: list[object] = [f]
    strong = "X[!] " if logic == "ltlf" else "X "
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            parts.append(item)
            continue
        assert isinstance(item, Formula)
        op = item.op
        if op is Op.ATOM:
            parts.append(atom_to_str(item.name or ""))
        elif op in (Op.TRUE, Op.FALSE, Op.LAST):
            parts.append(op.value)
        elif op is Op.NOT:
            stack.extend(_wrap(item.args[0], _UNARY_PREC)[::-1])
            parts.append("!")
        elif len(item.args) == 1:
            word = {Op.NEXT: strong, Op.WNEXT: "WX ", Op.EVENTUALLY: "F ", Op.ALWAYS: "G "}[op]
            parts.append(word)
            stack.extend(_wrap(item.args[0], _UNARY_PREC)[::-1])
        else:
            prec = _PREC[op]
            pieces: list[object] = []
            last = len(item.args) - 1
            for i, child in enumerate(item.args):
                if op in _RIGHT_ASSOC:
                    need = prec if i == last else prec + 1
                else:  # n-ary & and |
                    need = prec + 1
                if i:
                    pieces.append(f" {_SYMBOL[op]} ")
                pieces.extend(_wrap(child, need))
            stack.extend(pieces[::-1])
    return "".join(parts)


def _wrap(child: Formula, need: int) -> list[object]:
    if _prec(child) >= need:
        return [child]
    return ["(", child, ")"]
