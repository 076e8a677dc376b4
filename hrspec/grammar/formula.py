"""Parsing LTL and LTLf formulas (docs/syntax.md): hrspec's syntax, which reads Spot's infix
syntax as Spot does (the default), or Lydia's (``syntax="lydia"``).

>>> from hrspec.grammar.formula import parse_formula
>>> str(parse_formula("G (req -> F grant)"))
'G (req -> F grant)'
>>> str(parse_formula("[] (Req -> <> grant)"))
'G ("Req" -> F grant)'
>>> str(parse_formula("a & b U c", syntax="lydia"))
'(a & b) U c'
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Literal

from hrspec import limits
from hrspec.errors import SpecSyntaxError, make_error
from hrspec.grammar._lalr import (Token, Tree, UnexpectedCharacters, UnexpectedInput,
                                  UnexpectedToken, parser_for)
from hrspec.logic import ast as A

__all__ = ["parse_formula", "Logic", "NextMode", "Syntax"]

Logic = Literal["ltl", "ltlf"]
NextMode = Literal["strong", "weak"] | None
Syntax = Literal["spot", "lydia"]

_GRAMMARS = {"spot": "formula", "lydia": "formula_lydia"}
_ESCAPE = re.compile(r"\\(.)")

_CONSTANTS = {"TRUE": A.TRUE, "TT": A.TRUE, "FALSE": A.FALSE, "FF": A.FALSE, "LAST": A.LAST}
_BINARY: dict[str, Callable[[A.Formula, A.Formula], A.Formula]] = {
    "IFF": A.iff, "IMPLIES": A.implies, "OR": A.or_, "AND": A.and_, "UNTIL": A.until,
    "RELEASE": A.release, "WUNTIL": A.wuntil, "SRELEASE": A.srelease,
    "XOR": lambda x, y: A.not_(A.iff(x, y))}  # Spot's xor: exactly one of the two
_UNARY: dict[str, Callable[[A.Formula], A.Formula]] = {
    "NOT": A.not_, "SNEXT": A.next_, "WNEXT": A.wnext, "EVENTUALLY": A.eventually,
    "ALWAYS": A.always}

# Tokens that start an operand ('(' alone after an atom only starts a predicate's arguments).
_OPERAND = {"NAME", "QNAME", "SQNAME", "TRUE", "TT", "FALSE", "FF", "LAST", "END", "NOT",
            "SNEXT", "WNEXT", "XNEXT", "EVENTUALLY", "ALWAYS"}
_BINOPS = set(_BINARY)
_SYNTAX_HINTS = {
    "spot": ("operators: ! & | xor -> <-> X[!] WX N F G U R W M; atoms are names such as p1, "
             "at_hall or Door2, or \"quoted\" text"),
    "lydia": ("operators: ! & | -> <-> X[!] X F G U R (and hrspec's WX N W M); atoms are "
              "lower-case names such as p1 or at_hall, or \"quoted\" or 'quoted' text"),
}
_BARE_X_HINT = ("write X[!] for strong next (a next position must exist) or WX (also N) for weak "
                "next (true at the last position); or pass --next strong or --next weak to read "
                "every bare X one way")


class _Build:
    """Builds the hash-consed AST from the parse tree, one node a call (:func:`_transform`
    walks the tree without recursion)."""

    def __init__(self, logic: Logic, next_mode: NextMode, syntax: Syntax, text: str,
                 source: str, positions: dict[str, tuple[int, int]] | None) -> None:
        self.logic = logic
        self.next_mode = next_mode
        self.syntax = syntax
        self.text = text
        self.source = source
        self.positions = positions

    def _atom(self, name: str, token: Token) -> A.Formula:
        if self.positions is not None and name not in self.positions:
            self.positions[name] = (token.line, token.column)
        return A.atom(name)

    def _finite_only(self, tok: Token) -> None:
        if self.logic == "ltl":
            raise make_error(f"'{tok.value}' is only meaningful on finite traces (LTLf)",
                             self.text, self.source, tok.line, tok.column,
                             "in LTL there is no last position; write \"" + tok.value
                             + "\" to use an atom named " + tok.value)

    def constant(self, children: list) -> A.Formula:
        (tok,) = children
        if tok.type == "LAST":
            self._finite_only(tok)
        return _CONSTANTS[tok.type]

    # Lydia's constants are LDLf formulas: true and tt are <true>tt (a current position exists,
    # false on the empty trace), last is <true>end, end is [true]ff (no current position).
    def lydia_true(self, children: list) -> A.Formula:
        return A.TRUE if self.logic == "ltl" else A.eventually(A.TRUE)

    def lydia_last(self, children: list) -> A.Formula:
        self._finite_only(children[0])
        return A.and_(A.LAST, A.eventually(A.TRUE))

    def lydia_end(self, children: list) -> A.Formula:
        self._finite_only(children[0])
        return A.always(A.FALSE)

    def _name(self, tok: Token) -> str:
        if tok.type == "SQNAME" or (tok.type == "QNAME" and self.syntax == "lydia"):
            return tok.value[1:-1]
        if tok.type == "QNAME":
            return _ESCAPE.sub(r"\1", tok.value[1:-1])
        return tok.value

    def atom(self, children: list) -> A.Formula:
        (tok,) = children
        name = self._name(tok)
        if not name:
            raise make_error("empty quoted atom", self.text, self.source, tok.line, tok.column)
        return self._atom(name, tok)

    def predicate(self, children: list) -> A.Formula:
        head, _lpar, args, _rpar = children
        parts = [self._name(t) for t in args.children]
        return self._atom(f"{head.value}({','.join(parts)})", head)

    def group(self, children: list) -> A.Formula:
        return children[1]

    def unary(self, children: list) -> A.Formula:
        op, arg = children
        if op.type == "XNEXT":
            mode = self.next_mode or ("weak" if self.syntax == "lydia" else None)
            if self.logic == "ltl" or mode == "strong":
                return A.next_(arg)
            if mode == "weak":
                return A.wnext(arg)
            raise make_error("bare 'X' is ambiguous on finite traces", self.text, self.source,
                             op.line, op.column, _BARE_X_HINT)
        return _UNARY[op.type](arg)

    def binary(self, children: list) -> A.Formula:
        left, op, right = children
        return _BINARY[op.type](left, right)

    xor = binary

    def nary(self, children: list) -> A.Formula:
        # children: operand, OP, operand, OP, ... (one operator kind per node)
        build = A.and_ if children[1].type == "AND" else A.or_
        return build(*children[0::2])


def parse_formula(text: str, *, logic: Logic = "ltlf", next_mode: NextMode = None,
                  source: str = "<formula>", line: int = 1, column: int = 1,
                  positions: dict[str, tuple[int, int]] | None = None,
                  syntax: Syntax = "spot") -> A.Formula:
    """Parse one LTL or LTLf formula.

    Parameters
    ----------
    text : str
        The formula.
    logic : {"ltlf", "ltl"}
        ``"ltlf"``: finite traces, bare ``X`` is an error unless ``next_mode`` is given.
        ``"ltl"``: infinite traces, ``X`` is plain next and ``last`` is rejected.
    next_mode : {"strong", "weak", None}
        How to read a bare ``X`` in LTLf (``None``: an error in the ``"spot"`` syntax, weak
        next in the ``"lydia"`` syntax).
    source, line, column
        Where ``text`` starts, for error positions (``line``/``column`` shift the reported
        position when the formula is embedded in a larger file).
    positions : dict, optional
        Filled with the first (line, column) of each atom name.
    syntax : {"spot", "lydia"}
        ``"spot"`` (the default, also used for ``.hrs`` files): hrspec's syntax, which reads
        every formula Spot accepts in its infix LTL syntax as Spot does, within the operators
        of docs/syntax.md. ``"lydia"``: Lydia's precedence (``U`` and ``R`` bind weaker than
        ``&`` and ``|``), its constants ``tt``, ``ff``, ``end``, ``last`` with Lydia's
        meaning, and ``'single quoted'`` atoms.

    Raises
    ------
    SpecSyntaxError
        With position, caret excerpt and a hint in words; also when the formula exceeds a
        limit of :mod:`hrspec.limits` (``MAX_FORMULA_CHARS`` characters, nesting deeper than
        ``MAX_FORMULA_DEPTH``, more than ``MAX_FORMULA_ATOMS`` distinct atoms or
        ``MAX_FORMULA_SIZE`` distinct subformulas), checked while parsing.
    """
    if logic not in ("ltl", "ltlf"):
        raise ValueError(f"logic must be 'ltl' or 'ltlf', not {logic!r}")
    if next_mode not in (None, "strong", "weak"):
        raise ValueError(f"next_mode must be 'strong', 'weak' or None, not {next_mode!r}")
    if syntax not in _GRAMMARS:
        raise ValueError(f"syntax must be 'spot' or 'lydia', not {syntax!r}")
    local_positions: dict[str, tuple[int, int]] | None = {} if positions is not None else None
    try:
        result = _parse(text, logic, next_mode, syntax, local_positions)
    except SpecSyntaxError as exc:
        raise _shift(exc, text, source, line, column) from None
    if positions is not None and local_positions is not None:
        for name, (ln, col) in local_positions.items():
            positions.setdefault(name, _shift_pos(ln, col, line, column))
    return result


def _parse(text: str, logic: Logic, next_mode: NextMode, syntax: Syntax,
           positions: dict[str, tuple[int, int]] | None) -> A.Formula:
    if text.startswith("\ufeff"):  # a byte-order mark is not part of the formula
        text = " " + text[1:]
    if len(text) > limits.MAX_FORMULA_CHARS:
        line, column = _position_of(text, limits.MAX_FORMULA_CHARS)
        raise make_error(f"formula longer than {limits.MAX_FORMULA_CHARS:,} characters (the limit "
                         "hrspec.limits.MAX_FORMULA_CHARS)", text, "", line, column,
                         "split it into several formulas (a task per part) or shorten atom names")
    if not text.strip():
        raise make_error("empty formula", text, "", 1, 1, "write a formula such as F goal")
    parser = parser_for(_GRAMMARS[syntax])
    builder = _Build(logic, next_mode, syntax, text, "", positions)
    try:
        tree = parser.parse(text)
    except UnexpectedInput as exc:
        raise _describe(exc, text, syntax) from None
    # The tree may be deep: transform it bottom-up with an explicit stack.
    return _transform(tree, builder)


def _position_of(text: str, offset: int) -> tuple[int, int]:
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


class _Measure:
    """Depth, distinct subformulas and atoms of the formula being built, against the limits."""

    __slots__ = ("depth", "atoms", "text")

    def __init__(self, text: str) -> None:
        self.depth: dict[A.Formula, int] = {}
        self.atoms: set[str] = set()
        self.text = text

    def _depth(self, f: A.Formula) -> int:
        d = self.depth.get(f)
        if d is None:  # not built by this parse (cannot happen for LALR reductions): compute it
            for g in A.postorder(f):
                if g not in self.depth:
                    self.depth[g] = 1 + max((self.depth[a] for a in g.args), default=0)
            d = self.depth[f]
        return d

    def add(self, f: A.Formula, line: int, column: int) -> None:
        if f in self.depth:
            return
        d = 1 + max((self._depth(a) for a in f.args), default=0)
        if d > limits.MAX_FORMULA_DEPTH:
            raise make_error(f"formula nested deeper than {limits.MAX_FORMULA_DEPTH} levels (the "
                             "limit hrspec.limits.MAX_FORMULA_DEPTH)", self.text, "", line, column,
                             "split it into several formulas or reduce its nesting")
        self.depth[f] = d
        if len(self.depth) > limits.MAX_FORMULA_SIZE:
            raise make_error(f"formula has more than {limits.MAX_FORMULA_SIZE:,} distinct "
                             "subformulas (the limit hrspec.limits.MAX_FORMULA_SIZE)", self.text,
                             "", line, column, "split it into several formulas")
        if f.op is A.Op.ATOM and f.name not in self.atoms:
            self.atoms.add(f.name)  # type: ignore[arg-type]
            if len(self.atoms) > limits.MAX_FORMULA_ATOMS:
                raise make_error(f"formula has more than {limits.MAX_FORMULA_ATOMS} distinct atoms "
                                 "(the limit hrspec.limits.MAX_FORMULA_ATOMS); this is atom "
                                 f"number {len(self.atoms)}", self.text, "", line, column,
                                 "split it into several formulas")


def _transform(tree: Tree, builder: _Build) -> A.Formula:
    measure = _Measure(builder.text)
    stack: list[tuple[object, bool]] = [(tree, False)]
    out: list[object] = []
    while stack:
        node, expanded = stack.pop()
        if not isinstance(node, Tree) or node.data == "args":
            out.append(node)
            continue
        if not expanded:
            stack.append((node, True))
            for child in reversed(node.children):
                stack.append((child, False))
            continue
        n = len(node.children)
        children = out[len(out) - n:] if n else []
        del out[len(out) - n:]
        value = getattr(builder, str(node.data))(children)
        if isinstance(value, A.Formula):
            measure.add(value, node.line, node.column)
        out.append(value)
    (result,) = out
    assert isinstance(result, A.Formula)
    return result


_WORD_FIXES = {"LAST": "last", "AND": "&", "OR": "|", "NOT": "!", "IMPLIES": "->",
               "IFF": "<->", "NEXT": "X[!] or WX", "XOR": "xor (or ^)", "UNTIL": "U",
               "END": "end (with --syntax lydia)"}
_OPERATOR_CHARS = "<>=-!&|~"


def _describe(exc: UnexpectedInput, text: str, syntax: Syntax) -> SpecSyntaxError:
    base_hint = _SYNTAX_HINTS[syntax]
    line, column = exc.line, exc.column
    if isinstance(exc, UnexpectedCharacters):
        return _describe_character(exc.pos_in_stream, text, line, column, syntax)
    if isinstance(exc, UnexpectedToken):
        found_token = exc.token
        expected = set(exc.expected)
        token: Token | None = None  # None at the end of the input
        if found_token is not None and found_token.type != "$END":
            token = found_token
        at_end = token is None
        if token is None:
            line, column = _end_position(text)
        found = "end of input" if token is None else _describe_token(token)
        before = text if token is None else text[:token.start_pos]
        opened = _unclosed_paren(before)
        if at_end and "RPAR" in expected and not (expected & _OPERAND):
            msg = "missing ')'"
            if opened:
                msg += f" to close the '(' at {opened[0]}:{opened[1]}"
            return make_error(msg, text, "", line, column, "")
        if expected and expected <= {"COMMA", "RPAR"}:
            return make_error(f"unexpected {found} in the arguments of a predicate; expected "
                              "',' or ')'", text, "", line, column,
                              "predicate arguments are names or \"quoted\" text, as in "
                              "at(f1.hall) or at(\"Room 1\")")
        if expected and expected <= {"NAME", "QNAME"}:
            return make_error(f"unexpected {found}; expected a predicate argument (a name or "
                              "\"quoted\" text)", text, "", line, column,
                              "predicates look like at(f1.hall) or at(robot, \"Room 1\")")
        if token is not None and token.type == "RPAR" and not opened and not (expected & _OPERAND):
            return make_error("unmatched ')'", text, "", line, column,
                              "remove it or add a '(' before")
        if expected & _OPERAND:
            wanted = "a formula (an atom, a constant, a unary operator or '(')"
            if token is None:
                hint = "the formula is incomplete: an operand is missing at the end"
            elif token.type in _BINOPS:
                hint = (f"'{token.value}' joins two formulas; an operand is missing before it")
            else:
                hint = base_hint
            return make_error(f"unexpected {found}; expected {wanted}", text, "", line, column,
                              hint)
        # An operand has just ended: only a binary operator, ')' or the end may follow.
        follow = "')'" if opened else "the end of the formula"
        if token is not None and token.value[:1].isupper():
            word = _word_at(text, token.start_pos)
            if token.type == "NAME" or len(word) > len(token.value):  # e.g. AND, XOR
                return _unknown_word(word, text, line, column, syntax)
        hint = "join two formulas with a binary operator, as in 'a & b' or 'a U b'"
        if token is not None and token.value == "<>":
            hint = "<> is eventually (F), a unary operator; equivalence is written <->"
        elif token is not None and token.type == "LPAR":
            hint = ("only atom names take arguments, as in at(f1.hall); join formulas with "
                    "an operator")
        elif token is not None and token.type in ("NAME", "QNAME"):
            hint += "; quote an atom whose name has spaces, as in \"my atom\""
        return make_error(f"unexpected {found}; expected a binary operator or {follow}",
                          text, "", line, column, hint)
    return make_error("syntax error", text, "", line, column, base_hint)


def _unknown_word(word: str, text: str, line: int, column: int,
                  syntax: Syntax) -> SpecSyntaxError:
    fix = _WORD_FIXES.get(word.upper())
    if fix is not None:
        hint = f"write {fix}"
    elif syntax == "lydia":
        hint = (f"Lydia's atoms are lower-case; write \"{word}\" to quote it; "
                f"{_SYNTAX_HINTS[syntax]}")
    else:
        hint = (f"a capitalised word is an atom only where a formula is expected (as in "
                f"F {word}; \"{word}\" quotes it); {_SYNTAX_HINTS[syntax]}")
    return make_error(f"unknown operator '{word}'", text, "", line, column, hint)


def _describe_character(pos: int, text: str, line: int, column: int,
                        syntax: Syntax) -> SpecSyntaxError:
    char = text[pos] if pos < len(text) else "?"
    if char.isupper():
        return _unknown_word(_word_at(text, pos), text, line, column, syntax)
    if char == "'" and syntax == "spot":
        return make_error("unexpected character \"'\"", text, "", line, column,
                          "single-quoted atoms are Lydia's ('a b' with --syntax lydia); "
                          "hrspec quotes atoms with \"...\"")
    if char in "\"'":
        shown = "'\"'" if char == '"' else "\"'\""
        return make_error(f"unterminated quoted atom: missing the closing {shown}", text, "",
                          line, column, f"a quoted atom ends with {shown} on the same line")
    if char.isdigit():
        word = _word_at(text, pos)
        return make_error(f"an atom cannot start with a digit: '{word}'", text, "", line, column,
                          f"atoms start with a letter or '_'; write \"{word}\" to "
                          "quote it")
    if char == "[":
        return make_error("unexpected '['", text, "", line, column,
                          "strong next is written X[!] and always also [] (X[n], F[n..m], "
                          "G[n..m] are not supported)")
    if char in _OPERATOR_CHARS:
        end = pos
        while end < len(text) and text[end] in _OPERATOR_CHARS:
            end += 1
        word = text[pos:end]
        return make_error(f"unknown operator '{word}'", text, "", line, column,
                          "implication is -> (or =>), equivalence <-> (or <=>), negation ! "
                          "(or ~), and & (or &&), or | (or ||)")
    shown = char if char.isprintable() else repr(char)
    return make_error(f"unexpected character '{shown}'", text, "", line, column,
                      _SYNTAX_HINTS[syntax])


def _describe_token(token: Token) -> str:
    if token.type in ("NAME", "QNAME"):
        return f"atom {token.value}"
    return f"'{token.value}'"


def _word_at(text: str, pos: int) -> str:
    end = pos
    while end < len(text) and (text[end].isalnum() or text[end] in "_."):
        end += 1
    return text[pos:end] or text[pos]


def _end_position(text: str) -> tuple[int, int]:
    stripped = text.rstrip()
    lines = stripped.splitlines() or [""]
    return len(lines), len(lines[-1].rstrip("\r")) + 1


def _unclosed_paren(text: str) -> tuple[int, int] | None:
    stack: list[tuple[int, int]] = []
    line, col = 1, 1
    in_quote = False
    for ch in text:
        if ch == '"':
            in_quote = not in_quote
        elif not in_quote and ch == "(":
            stack.append((line, col))
        elif not in_quote and ch == ")" and stack:
            stack.pop()
        if ch == "\n":
            line, col = line + 1, 1
        else:
            col += 1
    return stack[-1] if stack else None


def _shift_pos(ln: int, col: int, line: int, column: int) -> tuple[int, int]:
    return (line + ln - 1, column + col - 1 if ln == 1 else col)


def _shift(exc: SpecSyntaxError, text: str, source: str, line: int, column: int) -> SpecSyntaxError:
    ln, col = _shift_pos(exc.line, exc.column, line, column)
    pad = " " * (column - 1) if exc.line == 1 else ""
    shifted = make_error(exc.message, text, source, exc.line, exc.column, exc.hint)
    shifted = SpecSyntaxError(exc.message, source=source, line=ln, column=col,
                              excerpt=_pad_excerpt(shifted.excerpt, pad), hint=exc.hint)
    return shifted


def _pad_excerpt(excerpt: str, pad: str) -> str:
    if not pad or not excerpt:
        return excerpt
    # Indent the shown formula line like its caret, so the caret stays under the culprit.
    first, _, second = excerpt.partition("\n")
    return f"  {pad}{first[2:]}\n  {pad}{second[2:]}"
