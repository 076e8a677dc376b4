"""Parsing ``.hrs`` spec files (docs/dsl.md) into a positioned, immutable AST.

The spec grammar (``hrs.lark``) reads the structure; formulas are raw text spans
parsed with :func:`hrspec.grammar.formula.parse_formula` (LTL for ``assume``,
LTLf for tasks and scenario expectations) with positions shifted into the file.
Maps are dedented and checked for tabs and ragged rows here; every other map
check (glyphs, rooms, doors, stairs) is semantic and lives in :mod:`hrspec.world`.

>>> spec = parse_spec('spec s\\nworld w { }\\ntask w: F at(f1)\\n')
>>> spec.tasks[0].context.text, str(spec.tasks[0].formula)
('w', 'F "at(f1)"')
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Literal, cast


from hrspec.errors import SpecError, SpecSyntaxError
from hrspec.errors import make_error
from hrspec.grammar._lalr import (Token, Tree, UnexpectedCharacters, UnexpectedInput,
                                  UnexpectedToken, parser_for)
from hrspec.grammar.formula import Logic, NextMode, parse_formula
from hrspec.logic.ast import Formula

MAX_STEP_DIGITS = 18  # as door scripts read them

__all__ = [
    "Name", "MapBlock", "LegendEntry", "FloorDecl", "WorldDecl", "AssumeDecl", "TaskDecl",
    "SemanticsDecl", "NextDecl", "EnvStmt", "ExpectStmt", "DoneStmt", "VisitsStmt", "ScenarioDecl",
    "Spec", "parse_spec", "parse_spec_collect", "normalize_newlines", "RESERVED_WORDS",
    "SEMANTICS_WORDS", "NEXT_WORDS", "BARE_X_HINT", "TASK_LOGICS",
]

#: Words that may not be used as names (formula operators and constants).
RESERVED_WORDS = frozenset({"G", "F", "X", "U", "R", "W", "M", "N", "V", "WX", "last", "true",
                            "false", "tt", "ff"})

#: The words of a ``semantics`` line: how a task judges the local plays of its context.
#: ``whole`` (the default): the whole part of every local play inside the context is in the
#: task; ``prefix`` (the paper's reading): some non-empty prefix of it is.
SEMANTICS_WORDS = ("whole", "prefix")

#: How a task line reads its formula: ``task CTX: F`` is LTLf (finite local plays),
#: ``task WORLD (ltl): F`` LTL over the infinite top play (the top task only).
TASK_LOGICS = ("ltlf", "ltl")

#: The words of a ``next`` line: how a bare ``X`` in the spec's LTLf formulas (tasks and
#: scenario expectations) is read: ``strong`` as ``X[!]``, ``weak`` as ``WX``.
NEXT_WORDS = ("strong", "weak")

#: The hint of a bare ``X`` in a ``.hrs`` spec: what fixes it there.
BARE_X_HINT = ("write X[!] for strong next (a next position must exist) or WX (also N) for "
               "weak next (true at the last position); or read every bare X one way with a "
               "`next strong` or `next weak` line in the spec, or with --next strong or "
               "--next weak on hrspec check, run, compile and test")

LegendKind = Literal["room", "door", "stair", "item", "start"]
TaskLogic = Literal["ltlf", "ltl"]
EnvAction = Literal["open", "close"]
ExpectKind = Literal["eventually", "always", "never"]
NextWord = Literal["strong", "weak"]


def _check_pos(line: int, column: int) -> None:
    if not (isinstance(line, int) and isinstance(column, int)) or line < 1 or column < 1:
        raise ValueError(f"positions are 1-based, got {line}:{column}")


@dataclass(frozen=True, slots=True)
class Name:
    """An identifier as written, with its 1-based file position."""

    text: str
    line: int
    column: int

    def __post_init__(self) -> None:
        if not isinstance(self.text, str) or not self.text:
            raise ValueError("a Name needs non-empty text")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class MapBlock:
    """A dedented map: ``rows[r][c]`` sits at file position ``(row_lines[r], indent + c + 1)``.

    Attributes
    ----------
    rows : tuple of str
        Dedented rows, trailing blanks removed (all of the same width once checked).
    row_lines : tuple of int
        File line of each row.
    indent : int
        Number of columns removed by the dedent.
    line, column : int
        Position of the opening ``\"\"\"``.
    """

    rows: tuple[str, ...]
    row_lines: tuple[int, ...]
    indent: int
    line: int
    column: int

    def __post_init__(self) -> None:
        if len(self.rows) != len(self.row_lines):
            raise ValueError("rows and row_lines differ in length")
        if self.indent < 0:
            raise ValueError("indent must be >= 0")
        _check_pos(self.line, self.column)

    def position(self, row: int, col: int) -> tuple[int, int]:
        """File (line, column) of the map cell ``(row, col)`` (0-based, after dedent)."""
        return self.row_lines[row], self.indent + col + 1

    @property
    def height(self) -> int:
        """Number of rows."""
        return len(self.rows)

    @property
    def width(self) -> int:
        """Width of the first row (0 for an empty map)."""
        return len(self.rows[0]) if self.rows else 0


@dataclass(frozen=True, slots=True)
class LegendEntry:
    """``GLYPH = room NAME | door NAME | stair NAME in ROOM | item NAME in ROOM | start in ROOM``."""

    glyph: str
    kind: LegendKind
    name: Name | None
    room: Name | None
    line: int
    column: int

    def __post_init__(self) -> None:
        if len(self.glyph) != 1:
            raise ValueError(f"a glyph is one character, got {self.glyph!r}")
        if self.kind not in ("room", "door", "stair", "item", "start"):
            raise ValueError(f"unknown legend kind {self.kind!r}")
        if (self.name is None) != (self.kind == "start"):
            raise ValueError("every legend kind but 'start' has a name")
        if (self.room is None) != (self.kind in ("room", "door")):
            raise ValueError("stair, item and start entries name their room")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class FloorDecl:
    """``floor NAME { map \"\"\"...\"\"\" legend { ... } }`` (``map`` is None if it failed to read)."""

    name: Name
    map: MapBlock | None
    legend: tuple[LegendEntry, ...]
    line: int
    column: int

    def __post_init__(self) -> None:
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class WorldDecl:
    """``world NAME { floor ... }``."""

    name: Name
    floors: tuple[FloorDecl, ...]
    line: int
    column: int

    def __post_init__(self) -> None:
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class AssumeDecl:
    """``assume [forall VAR in DOMAIN:] LTL`` (``formula`` None if it did not parse).

    ``atom_positions`` holds ``(atom, line, column)`` of each atom's first occurrence.
    """

    variable: Name | None
    domain: Name | None
    text: str
    formula: Formula | None
    atom_positions: tuple[tuple[str, int, int], ...]
    line: int
    column: int

    def __post_init__(self) -> None:
        if (self.variable is None) != (self.domain is None):
            raise ValueError("forall needs both a variable and a domain")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class TaskDecl:
    """``task CONTEXT: LTLf`` or ``task CONTEXT (ltl): LTL`` (``formula`` None if it did not
    parse); ``logic`` is one of :data:`TASK_LOGICS`."""

    context: Name
    text: str
    formula: Formula | None
    atom_positions: tuple[tuple[str, int, int], ...]
    line: int
    column: int
    text_line: int = 1
    text_column: int = 1
    logic: TaskLogic = "ltlf"

    def __post_init__(self) -> None:
        if self.logic not in TASK_LOGICS:
            raise ValueError(f"logic must be one of {', '.join(TASK_LOGICS)}, not {self.logic!r}")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class SemanticsDecl:
    """``semantics whole|prefix``: the task semantics of the spec.

    ``word`` is one of :data:`SEMANTICS_WORDS`; (``line``, ``column``) is the keyword's position.
    """

    word: Name
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.word.text not in SEMANTICS_WORDS:
            raise ValueError(f"semantics must be one of {', '.join(SEMANTICS_WORDS)}, not "
                             f"{self.word.text!r}")
        _check_pos(self.line, self.column)

    @property
    def semantics(self) -> str:
        """The chosen semantics, ``"whole"`` or ``"prefix"``."""
        return self.word.text


@dataclass(frozen=True, slots=True)
class NextDecl:
    """``next strong|weak``: how the spec's LTLf formulas read a bare ``X``.

    ``word`` is one of :data:`NEXT_WORDS`; (``line``, ``column``) is the keyword's position.
    """

    word: Name
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.word.text not in NEXT_WORDS:
            raise ValueError(f"next must be one of {', '.join(NEXT_WORDS)}, not "
                             f"{self.word.text!r}")
        _check_pos(self.line, self.column)

    @property
    def mode(self) -> NextWord:
        """``"strong"`` or ``"weak"``."""
        return cast(NextWord, self.word.text)  # checked in __post_init__


@dataclass(frozen=True, slots=True)
class EnvStmt:
    """``env open|close DOOR [during A..B | at K]`` (no range: for the whole run)."""

    action: EnvAction
    door: Name
    start: int | None
    end: int | None
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.action not in ("open", "close"):
            raise ValueError(f"action must be open or close, not {self.action!r}")
        if (self.start is None) != (self.end is None):
            raise ValueError("a step range needs both ends")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class ExpectStmt:
    """``expect eventually|always|never LTLf-state-formula``."""

    kind: ExpectKind
    text: str
    formula: Formula | None
    atom_positions: tuple[tuple[str, int, int], ...]
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.kind not in ("eventually", "always", "never"):
            raise ValueError(f"unknown expectation {self.kind!r}")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class DoneStmt:
    """``expect done within N``: the top-level task completes within N steps."""

    within: int
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.within < 0:
            raise ValueError("within must be >= 0")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class VisitsStmt:
    """``expect visits FORMULA at least N within M``: among the first M steps of the play,
    at least N are visits (a step where FORMULA holds after a step where it did not, or the
    initial step when it holds there)."""

    text: str
    formula: Formula | None
    atom_positions: tuple[tuple[str, int, int], ...]
    count: int
    within: int
    line: int
    column: int

    def __post_init__(self) -> None:
        if self.count < 0 or self.within < 0:
            raise ValueError("count and within must be >= 0")
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class ScenarioDecl:
    """``scenario NAME { statements }``."""

    name: Name
    statements: tuple[EnvStmt | ExpectStmt | DoneStmt | VisitsStmt, ...]
    line: int
    column: int

    def __post_init__(self) -> None:
        _check_pos(self.line, self.column)


@dataclass(frozen=True, slots=True)
class Spec:
    """A parsed ``.hrs`` file (syntax only; names are resolved by :mod:`hrspec.world`).

    ``world`` is None only when the file has no world block (a reported error).
    ``text`` is the file text with newlines normalised to ``\\n``.
    ``semantics`` is the file's ``semantics`` line (None: there is none, or it was wrong);
    ``next`` its ``next`` line, likewise.
    """

    name: Name
    world: WorldDecl | None
    assumptions: tuple[AssumeDecl, ...]
    tasks: tuple[TaskDecl, ...]
    scenarios: tuple[ScenarioDecl, ...]
    source: str
    text: str = field(repr=False, compare=False)
    semantics: SemanticsDecl | None = None
    next: NextDecl | None = None


def normalize_newlines(text: str) -> str:
    """``text`` with CRLF and lone CR turned into LF (columns are unchanged)."""
    return text.replace("\r\n", "\n").replace("\r", "\n")


def parse_spec(text: str, source: str = "<spec>", *, next_mode: str | None = None) -> Spec:
    """Parse the text of a ``.hrs`` file.

    Parameters
    ----------
    text : str
        File contents (LF, CRLF or CR newlines; a final newline is optional).
    source : str
        File name used in error messages.
    next_mode : {"strong", "weak", None}
        How a bare ``X`` in LTLf formulas is read, over the file's own ``next`` line
        (None: as that line says; without one a bare ``X`` is an error).

    Returns
    -------
    Spec
        The syntax tree with file positions.

    Raises
    ------
    SpecError
        Every syntax-level error found (structure, formulas, tabbed/ragged maps,
        unterminated ``\"\"\"``), each as ``FILE:line:col: message``.
    """
    spec, errors = parse_spec_collect(text, source, next_mode=next_mode)
    if errors:
        raise SpecError(errors)
    assert spec is not None
    return spec


def parse_spec_collect(text: str, source: str = "<spec>", *, next_mode: str | None = None
                       ) -> tuple[Spec | None, list[SpecSyntaxError]]:
    """Like :func:`parse_spec` but return ``(spec, errors)`` without raising.

    ``spec`` is None only when the structure itself does not parse; otherwise parts
    that failed (a formula, a map) are None in the returned tree and listed in ``errors``.
    """
    text = normalize_newlines(text)
    if text.startswith("\ufeff"):  # a byte-order mark before `spec` (columns stay right)
        text = text[1:]
    try:
        tree = parser_for("hrs").parse(text)
    except UnexpectedInput as exc:
        return None, [_structure_error(exc, text, source)]
    if next_mode not in (None,) + NEXT_WORDS:
        raise ValueError(f"next_mode must be one of {', '.join(NEXT_WORDS)} or None, not "
                         f"{next_mode!r}")
    builder = _Builder(text, source, cast(NextMode, next_mode))  # checked just above
    spec = builder.spec(tree)
    return spec, builder.errors


# --------------------------------------------------------------------------- structure errors

_KEYWORD_HINT = {
    "start": "a spec starts with `spec NAME`",
}


def _structure_error(exc: UnexpectedInput, text: str, source: str) -> SpecSyntaxError:
    line, column = exc.line, exc.column
    if isinstance(exc, UnexpectedCharacters):
        pos = exc.pos_in_stream
        if text.startswith('"""', pos) or (text.startswith('"', pos)
                                            and text.rfind('"""', 0, pos + 3) >= pos - 2):
            return make_error('unterminated """ (the map has no closing """)', text, source,
                              line, column, 'close the map with """ on its own line')
        char = text[pos] if pos < len(text) else "?"
        if char == "\t":
            return make_error("unexpected tab", text, source, line, column)
        return make_error(f"unexpected character {char!r}", text, source, line, column,
                          _expected_hint(exc.allowed))
    if isinstance(exc, UnexpectedToken):
        token = exc.token
        expected = set(exc.expected)
        if _after_keyword(exc) == "SEMANTICS":
            expected = {"SEMANTICS_WORD"}
        elif _after_keyword(exc) == "NEXT":
            expected = {"NEXT_WORD"}
        if token.type == "$END":
            lines = text.rstrip().split("\n")
            line, column = len(lines), len(lines[-1]) + 1
            if "RBRACE" in expected:
                return make_error("unexpected end of file: missing '}'", text, source, line,
                                  column, _expected_hint(expected))
            return make_error("unexpected end of file", text, source, line, column,
                              _expected_hint(expected))
        value = token.value
        if value.startswith('"""') and "MAPSTR" in expected:
            return make_error('unterminated """ (the map has no closing """)', text, source,
                              token.line, token.column, 'close the map with """ on its own line')
        if token.type == "RAWLINE" and "RAWLINE" not in expected:
            value = re.match(r"[A-Za-z0-9_.]+|\S", value).group(0)  # type: ignore[union-attr]
        if token.type == "MAPSTR":
            what = 'a map """...""" here'
        else:
            what = repr(value) if len(value) <= 40 else repr(value[:37] + "...")
        return make_error(f"unexpected {what}", text, source, token.line, token.column,
                          _expected_hint(expected))
    return make_error("syntax error", text, source, line, column)


_TERMINAL_WORDS = {
    "NAME": "a name", "INT": "a number", "GLYPH": "a legend glyph", "MAPSTR": 'a map """..."""',
    "RAWLINE": "a formula", "LBRACE": "'{'", "RBRACE": "'}'", "COLON": "':'", "EQUAL": "'='",
    "SEMICOLON": "';'", "ASSUME": "'assume'", "TASK": "'task'", "SEMANTICS": "'semantics'",
    "ENV": "'env'",
    "EXPECT": "'expect'", "ACTION": "'open' or 'close'", "EXPECT_KIND": "'eventually', 'always', "
    "'never', 'done' or 'visits'", "VISITS": "'visits'", "LPAR": "'('", "RPAR": "')'", "$END": "the end of the file",
    "SEMANTICS_WORD": " or ".join(repr(w) for w in SEMANTICS_WORDS),
    "NEXT": "'next'", "NEXT_WORD": " or ".join(repr(w) for w in NEXT_WORDS),
}


def _after_keyword(exc: UnexpectedInput) -> str | None:
    """The type of the token just before the error (None when the parser holds none)."""
    return exc.previous.type if isinstance(exc.previous, Token) else None


def _expected_hint(expected: Iterable[str] | None) -> str:
    if not expected:
        return ""
    words = []
    for name in sorted(expected):
        word = _TERMINAL_WORDS.get(name)
        if word is None:
            word = f"'{name.lower()}'" if name.isupper() else name
        if word not in words:
            words.append(word)
    return "expected " + ", ".join(words)


# --------------------------------------------------------------------------- tree → AST

# what _Builder.formula reads from a formula's line: (text, formula or None when it does not
# parse, atom positions, line, column)
_ParsedFormula = tuple[str, Formula | None, tuple[tuple[str, int, int], ...], int, int]

_FORALL = re.compile(r"forall\s+([A-Za-z_][A-Za-z0-9_]*)\s+in\s+([A-Za-z_][A-Za-z0-9_]*)\s*:\s*")
_FORALL_START = re.compile(r"forall\b")
_VISITS_TAIL = re.compile(r"\s+at\s+least\s+(\S+)\s+within\s+(\S+)$")


class _Builder:
    def __init__(self, text: str, source: str, next_mode: NextMode = None) -> None:
        self.text = text
        self.source = source
        self.errors: list[SpecSyntaxError] = []
        self.next_mode = next_mode  # the caller's reading of a bare X, over the `next` line
        self.next_decl: NextDecl | None = None

    def error(self, message: str, line: int, column: int, hint: str = "") -> None:
        self.errors.append(make_error(message, self.text, self.source, line, column, hint))

    @staticmethod
    def name(tok: Token) -> Name:
        return Name(str(tok), tok.line, tok.column)

    def spec(self, tree: Tree) -> Spec:
        head, *items = tree.children
        name = self.name(head.children[0])
        world: WorldDecl | None = None
        assumptions: list[AssumeDecl] = []
        tasks: list[TaskDecl] = []
        scenarios: list[ScenarioDecl] = []
        semantics: SemanticsDecl | None = None
        first_semantics: Token | None = None
        self.next_lines([i for i in items if i.data == "next_line"])
        for item in items:
            kind = item.data
            if kind == "world":
                w = self.world(item)
                if world is None:
                    world = w
                else:
                    self.error(f"a spec has one world block (the first is at {world.line}:"
                               f"{world.column})", w.line, w.column,
                               "put every floor into the first world block")
            elif kind == "assume":
                assumptions.append(self.assume(item))
            elif kind == "task":
                tasks.append(self.task(item))
            elif kind == "semantics":
                kw = item.children[0]
                if first_semantics is not None:
                    self.error(f"a second semantics line (the first is at {first_semantics.line}:"
                               f"{first_semantics.column})", kw.line, kw.column,
                               "a spec has at most one: `semantics whole` or `semantics prefix`")
                    continue
                first_semantics = kw
                semantics = self.semantics(item)
            elif kind == "next_line":
                continue
            else:
                scenarios.append(self.scenario(item))
        if world is None:
            self.error("the spec has no world block", name.line, name.column,
                       "add `world NAME { floor NAME { map \"\"\"...\"\"\" legend { ... } } }`")
        return Spec(name, world, tuple(assumptions), tuple(tasks), tuple(scenarios), self.source,
                    self.text, semantics, self.next_decl)

    def next_lines(self, items: list[Tree]) -> None:
        """Read the ``next`` lines before any formula: they apply to the whole file."""
        for item in items:
            kw, word = item.children
            if self.next_decl is not None:
                first = self.next_decl
                self.error(f"a second next line (the first is at {first.line}:{first.column})",
                           kw.line, kw.column,
                           "a spec has at most one: `next strong` or `next weak`")
                continue
            if str(word) not in NEXT_WORDS:
                self.error(f"unknown next {str(word)!r}; choose " + " or ".join(NEXT_WORDS),
                           word.line, word.column,
                           "`next strong`: a bare X is X[!] (a next position must exist); "
                           "`next weak`: a bare X is WX (true at the last position)")
                continue
            self.next_decl = NextDecl(self.name(word), kw.line, kw.column)
        if self.next_mode is None and self.next_decl is not None:
            self.next_mode = self.next_decl.mode

    def world(self, tree: Tree) -> WorldDecl:
        tok, *floors = tree.children
        return WorldDecl(self.name(tok), tuple(self.floor(f) for f in floors), tok.line, tok.column)

    def floor(self, tree: Tree) -> FloorDecl:
        tok, *parts = tree.children
        mapblock: MapBlock | None = None
        legend: tuple[LegendEntry, ...] = ()
        has_map = False
        for part in parts:
            if part.data == "map_decl":
                has_map = True
                mapblock = self.map_block(part.children[0])
            else:
                legend = tuple(self.entry(e) for e in part.children)
        if not has_map:
            self.error(f"floor {tok} has no map", tok.line, tok.column,
                       'add map """ ... """ with one row per line')
        return FloorDecl(self.name(tok), mapblock, legend, tok.line, tok.column)

    def entry(self, tree: Tree) -> LegendEntry:
        glyph, kind = tree.children
        args = kind.children
        if kind.data == "room":
            return LegendEntry(str(glyph), "room", self.name(args[0]), None, glyph.line, glyph.column)
        if kind.data == "door":
            return LegendEntry(str(glyph), "door", self.name(args[0]), None, glyph.line, glyph.column)
        if kind.data == "start_cell":
            return LegendEntry(str(glyph), "start", None, self.name(args[0]), glyph.line, glyph.column)
        return LegendEntry(str(glyph), kind.data, self.name(args[0]), self.name(args[1]),
                           glyph.line, glyph.column)

    def map_block(self, tok: Token) -> MapBlock | None:
        body = tok.value[3:-3]
        first_line = tok.line
        lines = body.split("\n")
        ok = True
        if len(lines) < 2:
            self.error('a map """ must end its line: put the rows on the following lines',
                       tok.line, tok.column + 3)
            return None
        if lines[0].strip():
            self.error('map rows start on the line after the opening """', tok.line,
                       tok.column + 3 + (len(lines[0]) - len(lines[0].lstrip(" \t"))))
            ok = False
        if lines[-1].strip():
            self.error('the closing """ must be on its own line', first_line + len(lines) - 1,
                       1 + len(lines[-1]) - len(lines[-1].lstrip(" \t")))
            ok = False
        raw = lines[1:-1]
        row_lines = [first_line + 1 + i for i in range(len(raw))]
        # Tabs are rejected wherever they are (indent or row), with their position.
        for ln, row in zip(row_lines, raw):
            if "\t" in row:
                self.error("tab in map row (maps use spaces only)", ln, row.index("\t") + 1,
                           "replace the tab by spaces")
                ok = False
        if not ok:
            return None
        stripped = [r.rstrip(" ") for r in raw]
        nonblank = [r for r in stripped if r]
        if not nonblank:
            self.error("empty map", tok.line, tok.column, "write one row of glyphs per line")
            return None
        indent = min(len(r) - len(r.lstrip(" ")) for r in nonblank)
        rows = tuple(r[indent:] for r in stripped)
        width = len(rows[0])
        for i, row in enumerate(rows):
            if len(row) != width:
                col = indent + min(len(row), width) + 1
                self.error(f"ragged map: row {i + 1} has width {len(row)}, row 1 has width "
                           f"{width}", row_lines[i], col,
                           "every map row must have the same width (pad with '#')")
                ok = False
        if not ok:
            return None
        return MapBlock(rows, tuple(row_lines), indent, tok.line, tok.column)

    def formula(self, tok: Token, logic: Logic, skip: int = 0) -> _ParsedFormula:
        """Parse RAWLINE ``tok`` from character ``skip`` on; (text, formula, positions, line, col)."""
        raw = tok.value.rstrip()
        text = raw[skip:]
        column = tok.column + skip
        positions: dict[str, tuple[int, int]] = {}
        try:
            f = parse_formula(text, logic=logic, source=self.source, line=tok.line, column=column,
                              positions=positions,
                              next_mode=self.next_mode if logic == "ltlf" else None)
        except SpecSyntaxError as exc:
            hint = BARE_X_HINT if exc.message.startswith("bare 'X'") else exc.hint
            self.errors.append(make_error(exc.message, self.text, self.source, exc.line,
                                          exc.column, hint))
            f = None
        pos = tuple((a, ln, c) for a, (ln, c) in positions.items())
        return text, f, pos, tok.line, column

    def assume(self, tree: Tree) -> AssumeDecl:
        kw, raw = tree.children
        variable = domain = None
        skip = 0
        m = _FORALL.match(raw.value)
        if m:
            variable = Name(m.group(1), raw.line, raw.column + m.start(1))
            domain = Name(m.group(2), raw.line, raw.column + m.start(2))
            skip = m.end()
            if domain.text != "doors":
                self.error(f"forall ranges over doors only, not {domain.text!r}", domain.line,
                           domain.column, "write `assume forall d in doors: G F open(d)`")
            if variable.text in RESERVED_WORDS:
                self.error(f"reserved word {variable.text!r} used as a name", variable.line,
                           variable.column, _reserved_hint())
        elif _FORALL_START.match(raw.value):
            self.error("malformed forall", raw.line, raw.column,
                       "write `assume forall d in doors: LTL`")
            return AssumeDecl(None, None, raw.value, None, (), kw.line, kw.column)
        text, f, pos, _, _ = self.formula(raw, "ltl", skip)
        return AssumeDecl(variable, domain, text, f, pos, kw.line, kw.column)

    def task(self, tree: Tree) -> TaskDecl:
        kw, ctx, *mark, raw = tree.children
        logic: TaskLogic = "ltlf"
        if mark:
            word = mark[0].children[0]
            if str(word) == "ltl":
                logic = "ltl"
            else:
                self.error(f"unknown task logic {str(word)!r}; write `(ltl)` or nothing",
                           word.line, word.column,
                           "`task CONTEXT: F` reads F in LTLf on finite local plays; "
                           "`task WORLD (ltl): F` reads the top task in LTL on the infinite "
                           "top play")
        text, f, pos, ln, col = self.formula(raw, logic)
        return TaskDecl(self.name(ctx), text, f, pos, kw.line, kw.column, ln, col, logic)

    def semantics(self, tree: Tree) -> SemanticsDecl | None:
        kw, word = tree.children
        if str(word) not in SEMANTICS_WORDS:
            self.error(f"unknown semantics {str(word)!r}; choose "
                       + " or ".join(SEMANTICS_WORDS), word.line, word.column,
                       "`semantics whole`: a task constrains its context's whole local play; "
                       "`semantics prefix`: some non-empty prefix of it must satisfy the task")
            return None
        return SemanticsDecl(self.name(word), kw.line, kw.column)

    def scenario(self, tree: Tree) -> ScenarioDecl:
        tok, *stmts = tree.children
        out: list[EnvStmt | ExpectStmt | DoneStmt | VisitsStmt] = []
        for st in stmts:
            if st.data == "env_stmt":
                kw, action, door, *rng = st.children
                start = end = None
                if rng:
                    nums = rng[0].children
                    start = self.step(nums[0])
                    end = self.step(nums[-1])
                    if end < start:
                        self.error(f"empty step range {start}..{end}", nums[0].line,
                                   nums[0].column, "write A..B with A <= B")
                        start, end = end, start
                act = cast(EnvAction, str(action))  # the grammar's ACTION terminal
                out.append(EnvStmt(act, self.name(door), start, end, kw.line, kw.column))
            elif st.data == "expect_stmt":
                kw, kind, raw = st.children
                text, f, pos, _, _ = self.formula(raw, "ltlf")
                expect = cast(ExpectKind, str(kind))  # the grammar's EXPECT_KIND, but done
                out.append(ExpectStmt(expect, text, f, pos, kw.line, kw.column))
            elif st.data == "visits_stmt":
                visits = self.visits(st)
                if visits is not None:
                    out.append(visits)
            else:
                kw, n = st.children
                out.append(DoneStmt(self.step(n), kw.line, kw.column))
        return ScenarioDecl(self.name(tok), tuple(out), tok.line, tok.column)

    def visits(self, st: Tree) -> VisitsStmt | None:
        """``expect visits FORMULA at least N within M`` (None after a reported error)."""
        kw, _, raw = st.children
        value = raw.value.rstrip()
        m = _VISITS_TAIL.search(value)
        if m is None:
            self.error("malformed visits expectation", raw.line, raw.column,
                       "write `expect visits FORMULA at least N within M`, e.g. "
                       "`expect visits at(f2) at least 3 within 2000`")
            return None
        numbers = []
        for group in (1, 2):
            word = m.group(group)
            col = raw.column + m.start(group)
            if not word.isdigit() or len(word) > MAX_STEP_DIGITS:
                what = "a count" if group == 1 else "a step number"
                self.error(f"{what} must be a number of at most {MAX_STEP_DIGITS} digits, not "
                           f"{word!r}", raw.line, col,
                           "write `expect visits FORMULA at least N within M`")
                return None
            numbers.append(int(word))
        head = Token("RAWLINE", value[:m.start()], raw.start_pos, raw.line, raw.column)
        text, f, pos, _, _ = self.formula(head, "ltlf")
        return VisitsStmt(text, f, pos, numbers[0], numbers[1], kw.line, kw.column)

    def step(self, tok: Token) -> int:
        """A step number of a scenario (an error beyond :data:`MAX_STEP_DIGITS` digits)."""
        if len(str(tok)) > MAX_STEP_DIGITS:
            self.error(f"a step number has at most {MAX_STEP_DIGITS} digits", tok.line,
                       tok.column)
            return 0
        return int(tok)


def _reserved_hint() -> str:
    return ("formula operators and constants (" + " ".join(sorted(RESERVED_WORDS)) +
            ") cannot be names; pick another name")
