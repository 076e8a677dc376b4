"""Words written as text: finite traces and lassos, their parsing, printing and membership.

A *letter* is written ``{…}`` with the atoms that are true, separated by commas: ``{a,b}``,
``{}`` (no atom true). A *finite word* is a sequence of letters separated by white space:
``{a,b} {b} {}``; the empty text is the empty word ε. A *lasso* ``u (v)`` stands for the
infinite word ``u v v v …``: the letters of the loop ``v`` (at least one) are in parentheses
after those of ``u``, optionally followed by ``^w`` or ``^ω``: ``{a} ({b} {})`` and
``{a} ({b} {})^w`` are the same word.

An atom is a name without white space, commas, braces, parentheses or quotes, optionally
followed by an argument list in parentheses, as in ``at(f1.hall)`` (commas allowed there), or
any text in double quotes (``"my atom"``). Errors are :class:`hrspec.errors.SpecSyntaxError`
at ``<word>:1:COLUMN``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import cast

from hrspec.automata.dfa import DBA, DFA
from hrspec.errors import SpecSyntaxError
from hrspec.limits import MAX_FORMULA_CHARS

__all__ = ["Word", "Lasso", "MAX_WORD_CHARS", "MAX_WORD_LETTERS", "parse_word", "parse_lasso",
           "accepts", "format_word", "format_lasso", "format_letter", "word_atoms"]

Word = tuple[frozenset[str], ...]
Lasso = tuple[Word, Word]

#: The longest word text read.
MAX_WORD_CHARS = MAX_FORMULA_CHARS
#: The most letters in a word (prefix and loop together for a lasso).
MAX_WORD_LETTERS = 10_000

_STOP = set(" \t\r\n,{}()\"")
_LOOP_MARKS = ("^w", "^ω")


class _Reader:
    """A cursor over the text of one word; ``error`` places messages at the cursor."""

    __slots__ = ("text", "pos", "source", "letters")

    def __init__(self, text: str, source: str) -> None:
        self.text, self.pos, self.source, self.letters = text, 0, source, 0

    def error(self, message: str, pos: int | None = None, hint: str = "") -> SpecSyntaxError:
        from hrspec.errors import excerpt

        col = (self.pos if pos is None else pos) + 1
        return SpecSyntaxError(message, source=self.source, line=1, column=col,
                               excerpt=excerpt(self.text, 1, col), hint=hint)

    def skip_space(self) -> None:
        while self.pos < len(self.text) and self.text[self.pos] in " \t":
            self.pos += 1

    def peek(self) -> str:
        return self.text[self.pos] if self.pos < len(self.text) else ""

    def letters_until(self, stop: str) -> Word:
        """Letters up to the end of the text (``stop`` = "") or to ``stop`` (not consumed)."""
        out: list[frozenset[str]] = []
        while True:
            self.skip_space()
            c = self.peek()
            if c == stop or c == "":  # the caller judges a missing stop
                return tuple(out)
            if c != "{":
                raise self.error(_unexpected(c, stop), hint=_HINT)
            out.append(self.letter())

    def letter(self) -> frozenset[str]:
        start = self.pos
        self.pos += 1  # '{'
        self.letters += 1
        if self.letters > MAX_WORD_LETTERS:
            raise self.error(f"word has more than {MAX_WORD_LETTERS:,} letters (the limit "
                             "hrspec.automata.words.MAX_WORD_LETTERS)", start)
        atoms: list[str] = []
        self.skip_space()
        if self.peek() == "}":
            self.pos += 1
            return frozenset()
        while True:
            self.skip_space()
            atoms.append(self.atom())
            self.skip_space()
            c = self.peek()
            if c == "}":
                self.pos += 1
                return frozenset(atoms)
            if c != ",":
                what = "the end of the word" if c == "" else repr(c)
                raise self.error(f"expected ',' or '}}' in the letter opened at column "
                                 f"{start + 1}, found {what}", hint=_HINT)
            self.pos += 1

    def atom(self) -> str:
        text, start = self.text, self.pos
        if self.peek() == '"':
            end = text.find('"', start + 1)
            if end < 0:
                raise self.error("unterminated quoted atom: missing the closing '\"'", start)
            if end == start + 1:
                raise self.error("empty quoted atom", start)
            self.pos = end + 1
            return text[start + 1:end]
        while self.pos < len(text) and text[self.pos] not in _STOP:
            self.pos += 1
        if self.pos == start:
            c = self.peek()
            what = "the end of the word" if c == "" else repr(c)
            raise self.error(f"expected an atom, found {what}", hint=_HINT)
        if self.peek() == "(":
            self.arguments()
        return text[start:self.pos]

    def arguments(self) -> None:
        """Skip a balanced ``( … )`` after an atom name (its arguments)."""
        open_at, depth = self.pos, 0
        while self.pos < len(self.text):
            c = self.text[self.pos]
            if c in "{}\"":
                break
            self.pos += 1
            if c == "(":
                depth += 1
            elif c == ")":
                depth -= 1
                if depth == 0:
                    return
        raise self.error("unclosed '(' in an atom's arguments", open_at)


_HINT = ('a word is letters separated by spaces, each {…} with the true atoms separated by '
         'commas: {a,b} {b} {}; a lasso puts its loop in parentheses: {a} ({b} {})')


def _unexpected(c: str, stop: str) -> str:
    if c == "(":
        if stop == ")":
            return "a lasso has one loop: '(' inside the loop"
        return "a finite word has no loop: '(' starts the loop of a lasso"
    if c in ")}":
        return f"unexpected {c!r} (no matching opening bracket)"
    if c == "^":
        return "'^w' may only follow the loop of a lasso: ({…} …)^w"
    return f"expected a letter '{{…}}', found {c!r}"


def _reader(text: str, source: str) -> _Reader:
    if not isinstance(text, str):
        raise TypeError(f"a word is text, not {type(text).__name__}")
    if len(text) > MAX_WORD_CHARS:
        raise SpecSyntaxError(f"word longer than {MAX_WORD_CHARS:,} characters (the limit "
                              "hrspec.automata.words.MAX_WORD_CHARS)", source=source)
    bad = next((i for i, c in enumerate(text) if c in "\r\n"), None)
    r = _Reader(text, source)
    if bad is not None:
        raise r.error("a word is one line of text", bad)
    return r


def parse_word(text: str, *, source: str = "<word>") -> Word:
    """The finite word written ``text`` (see the module docstring; ``""`` is ε).

    Raises
    ------
    SpecSyntaxError
        At ``source:1:COLUMN``; also beyond :data:`MAX_WORD_CHARS` characters or
        :data:`MAX_WORD_LETTERS` letters.
    """
    return _reader(text, source).letters_until("")


def parse_lasso(text: str, *, source: str = "<word>") -> Lasso:
    """``(prefix, loop)`` of the lasso written ``text``: ``u (v)`` or ``u (v)^w`` (``v``
    non-empty), standing for ``u v v v …``.

    Raises
    ------
    SpecSyntaxError
        At ``source:1:COLUMN`` (a missing or empty loop included); also beyond
        :data:`MAX_WORD_CHARS` characters or :data:`MAX_WORD_LETTERS` letters.
    """
    r = _reader(text, source)
    prefix = r.letters_until("(")
    if r.peek() != "(":
        raise r.error("a lasso needs a loop: put the letters that repeat in parentheses, as "
                      "in {a} ({b} {})", hint=_HINT)
    open_at = r.pos
    r.pos += 1
    loop = r.letters_until(")")
    if r.peek() != ")":
        raise r.error(f"missing ')' closing the loop opened at column {open_at + 1}", hint=_HINT)
    if not loop:
        raise r.error("the loop of a lasso needs at least one letter", open_at)
    r.pos += 1
    for mark in _LOOP_MARKS:
        if r.text.startswith(mark, r.pos):
            r.pos += len(mark)
            break
    r.skip_space()
    if r.peek():
        raise r.error("nothing may follow the loop of a lasso", hint=_HINT)
    return prefix, loop


def accepts(aut: DFA | DBA, word: Word | Lasso) -> bool:
    """Whether ``aut`` accepts ``word``: a finite word for a DFA, ``(prefix, loop)`` for a
    DBA. Atoms the automaton does not read are ignored."""
    if isinstance(aut, DBA):
        prefix, loop = cast(Lasso, word)  # a DBA is given a lasso
        return aut.accepts_lasso(prefix, loop)
    if isinstance(aut, DFA):
        return aut.accepts(cast(Word, word))  # a DFA is given a finite word
    raise TypeError(f"a DFA or DBA is expected, got {type(aut).__name__}")


def format_letter(letter: Iterable[str]) -> str:
    """``{a,b}``: the atoms sorted, quoted when their name would not read back."""
    return "{" + ",".join(_atom_text(a) for a in sorted(letter)) + "}"


def _atom_text(name: str) -> str:
    r = _Reader(name, "<atom>")
    try:
        bare = bool(name) and r.atom() == name
    except SpecSyntaxError:
        bare = False
    return name if bare or '"' in name else f'"{name}"'


def format_word(word: Sequence[Iterable[str]]) -> str:
    """The text of a finite word (``ε`` for the empty word); :func:`parse_word` reads it
    back, except ``ε``, which is written ``""``."""
    return " ".join(format_letter(x) for x in word) if word else "ε"


def format_lasso(prefix: Sequence[Iterable[str]], loop: Sequence[Iterable[str]]) -> str:
    """The text ``u (v)`` of a lasso, which :func:`parse_lasso` reads back."""
    head = " ".join(format_letter(x) for x in prefix)
    body = "(" + " ".join(format_letter(x) for x in loop) + ")"
    return f"{head} {body}" if head else body


def word_atoms(word: Word | Lasso, lasso: bool = False) -> frozenset[str]:
    """Every atom that is true somewhere in the word."""
    if lasso:
        prefix, loop = cast(Lasso, word)
        letters: Word = (*prefix, *loop)
    else:
        letters = cast(Word, word)
    return frozenset().union(*letters) if letters else frozenset()
