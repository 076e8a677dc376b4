"""A small LALR(1) parser with a contextual lexer, run from tables that
``scripts/gen_parse_tables.py`` generates from a ``.lark`` grammar (``_tables_NAME.py``).

It parses as lark's ``Lark(grammar, parser="lalr", propagate_positions=True,
maybe_placeholders=False)`` does, without importing lark: the same tokens (the terminals a
parser state accepts, in lark's matching order, with lark's keyword folding), the same trees
(``?rule`` inlining, ``_rule`` splicing, anonymous tokens dropped, a tree's position is its
first token's) and the same errors (:class:`UnexpectedCharacters` where no terminal matches,
:class:`UnexpectedToken` with lark's set of expected terminals otherwise).
"""

from __future__ import annotations

import functools
import importlib
import re
from typing import Any

__all__ = ["Token", "Tree", "UnexpectedInput", "UnexpectedCharacters", "UnexpectedToken",
           "Parser", "parser_for"]


class Token(str):
    """A token: its text (the string itself, also ``value``), its terminal ``type`` and where
    it starts."""

    __slots__ = ("type", "value", "start_pos", "line", "column")

    type: str
    value: str
    start_pos: int
    line: int
    column: int

    def __new__(cls, type_: str, value: str, start_pos: int, line: int, column: int) -> Token:
        token = super().__new__(cls, value)
        token.type, token.value, token.start_pos = type_, value, start_pos
        token.line, token.column = line, column
        return token

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {self.value!r})"


class Tree:
    """A node of the parse tree: the rule's (or alias's) name, its children (tokens and
    trees) and the position of its first token."""

    __slots__ = ("data", "children", "line", "column")

    def __init__(self, data: str, children: list[Any], line: int, column: int) -> None:
        self.data = data
        self.children = children
        self.line = line
        self.column = column

    def __repr__(self) -> str:
        return f"Tree({self.data!r}, {self.children!r})"


class UnexpectedInput(Exception):
    """A syntax error at ``line``:``column`` (1-based); ``previous``: the last value the
    parser holds (a :class:`Token` or a :class:`Tree`; None at the start)."""

    def __init__(self, line: int, column: int) -> None:
        super().__init__(f"syntax error at {line}:{column}")
        self.line = line
        self.column = column
        self.previous: Token | Tree | None = None


class UnexpectedCharacters(UnexpectedInput):
    """No terminal matches at offset ``pos_in_stream``; ``allowed``: the terminals the
    parser state accepts."""

    def __init__(self, pos: int, line: int, column: int, allowed: frozenset[str]) -> None:
        super().__init__(line, column)
        self.pos_in_stream = pos
        self.allowed = allowed


class UnexpectedToken(UnexpectedInput):
    """``token`` (type ``$END`` at the end of the text) cannot come here; ``expected``: the
    terminals that could."""

    def __init__(self, token: Token, expected: frozenset[str]) -> None:
        super().__init__(token.line, token.column)
        self.token = token
        self.expected = expected


class _Lexer:
    """The terminals of one parser state, matched in order at a position."""

    __slots__ = ("pattern", "unless", "allowed")

    def __init__(self, names: tuple[str, ...], unless: dict[str, dict[str, str]],
                 allowed: tuple[str, ...], patterns: dict[str, str]) -> None:
        self.pattern = re.compile("|".join(f"(?P<{n}>{patterns[n]})" for n in names))
        self.unless = unless
        self.allowed = frozenset(allowed)


class _Text:
    """The text being lexed, the offset reached and its line and column (as lark counts)."""

    __slots__ = ("text", "pos", "line", "column", "line_start")

    def __init__(self, text: str) -> None:
        self.text = text
        self.pos, self.line, self.column, self.line_start = 0, 1, 1, 0

    def feed(self, value: str, newline: bool) -> None:
        if newline:
            count = value.count("\n")
            if count:
                self.line += count
                self.line_start = self.pos + value.rindex("\n") + 1
        self.pos += len(value)
        self.column = self.pos - self.line_start + 1


class Parser:
    """The parser of one generated table module."""

    def __init__(self, tables: Any) -> None:
        self._t = tables
        self._ignore = frozenset(tables.IGNORE)
        self._newline = frozenset(tables.NEWLINE)
        self._lexers: dict[int, _Lexer] = {}

    def _lexer(self, index: int) -> _Lexer:
        lexer = self._lexers.get(index)
        if lexer is None:
            names, unless, allowed = self._t.LEXERS[index]
            lexer = _Lexer(names, unless, allowed, self._t.PATTERNS)
            self._lexers[index] = lexer
        return lexer

    def _next(self, lexer: _Lexer, src: _Text) -> Token | None:
        """The next token, or None at the end of the text."""
        text = src.text
        while src.pos < len(text):
            m = lexer.pattern.match(text, src.pos)
            if m is None:
                raise UnexpectedCharacters(src.pos, src.line, src.column, lexer.allowed)
            value, kind = m.group(0), m.lastgroup or ""
            token = Token(kind, value, src.pos, src.line, src.column)
            src.feed(value, kind in self._newline)
            if kind not in self._ignore:
                folded = lexer.unless.get(kind)
                if folded is not None:
                    token.type = folded.get(value, kind)
                return token
        return None

    def _token(self, state: int, src: _Text) -> Token | None:
        """The next token in ``state``; a terminal the state does not accept is reported with
        the state's terminals, as lark's contextual lexer does."""
        lexer = self._lexer(self._t.STATE_LEXER[state])
        try:
            return self._next(lexer, src)
        except UnexpectedCharacters as exc:
            try:
                token = self._next(self._lexer(self._t.ROOT_LEXER), src)
            except UnexpectedCharacters:
                raise exc from None
            assert token is not None  # a character is there: the state's lexer stopped at it
            raise UnexpectedToken(token, exc.allowed) from None

    def _reduce(self, rule: tuple[str, str, bool, int, Any], values: list[Any],
                starts: list[tuple[int, int]]) -> tuple[Any, tuple[int, int]]:
        _, name, expand1, size, keep = rule
        children = values[len(values) - size:]
        start = starts[len(starts) - size]
        del values[len(values) - size:]
        del starts[len(starts) - size:]
        if keep is not None:
            kept: list[Any] = []
            for i, splice in keep:
                if splice and not kept:  # a left-recursive list: grow it in place
                    kept = children[i].children
                elif splice:
                    kept.extend(children[i].children)
                else:
                    kept.append(children[i])
            children = kept
        if expand1 and len(children) == 1:
            return children[0], start
        return Tree(name, children, *start), start

    def parse(self, text: str) -> Any:
        """The parse tree of ``text``.

        Raises
        ------
        UnexpectedInput
            :class:`UnexpectedCharacters` or :class:`UnexpectedToken`, as lark would.
        """
        values: list[Any] = []
        try:
            return self._run(text, values)
        except UnexpectedInput as exc:
            exc.previous = values[-1] if values else None
            raise

    def _run(self, text: str, values: list[Any]) -> Any:
        t = self._t
        src = _Text(text)
        states, starts = [t.START], []
        token = last = self._token(t.START, src)
        while True:
            end = token is None
            if end:
                token = (Token("$END", "", last.start_pos, last.line, last.column)
                         if last is not None else Token("$END", "", 0, 1, 1))
            assert token is not None
            while True:
                action = t.ACTIONS[states[-1]].get(token.type)
                if action is None:
                    raise UnexpectedToken(token, frozenset(t.ACTIONS[states[-1]]))
                if action >= 0:
                    states.append(action)
                    values.append(token)
                    starts.append((token.line, token.column))
                    break
                rule = t.RULES[-1 - action]
                value, start = self._reduce(rule, values, starts)
                del states[len(states) - rule[3]:]
                states.append(t.GOTO[states[-1]][rule[0]])
                values.append(value)
                starts.append(start)
                if end and states[-1] == t.END:
                    return values[-1]
            last = token
            token = self._token(states[-1], src)


@functools.cache
def parser_for(name: str) -> Parser:
    """The parser of grammar ``hrspec/grammar/NAME.lark``, from its generated tables."""
    return Parser(importlib.import_module(f"hrspec.grammar._tables_{name}"))
