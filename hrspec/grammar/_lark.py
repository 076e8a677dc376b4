"""lark's parse results as the package's parsers make them, for the type checker.

lark types a token's position as optional (a token made by hand has none) and a tree's
children as tokens or trees. The package's parsers keep positions (``propagate_positions``)
and each rule of its grammars fixes which of its children are tokens and which are trees, so
the grammar modules read parse results through the two names here. At run time they are
lark's own classes; for the type checker a :class:`Token` always has its position and a
child of a :class:`Tree` is what its rule makes it (``Any``, typed where it is read).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, cast

import lark
from lark.exceptions import UnexpectedCharacters

__all__ = ["Token", "Tree", "parsed", "char_offset"]

if TYPE_CHECKING:
    class Token(lark.Token):
        """A token of a package parser: its position is known."""

        value: str
        start_pos: int
        line: int
        column: int
        end_line: int
        end_column: int
        end_pos: int

    class Tree(lark.Tree[Token]):
        """A parse tree of a package parser (children as the grammar rule makes them)."""

        children: list[Any]
else:
    Token = lark.Token
    Tree = lark.Tree


def parsed(tree: lark.Tree[lark.Token]) -> Tree:
    """``tree``, the result of a package parser, read as a :class:`Tree`."""
    return cast(Tree, tree)  # positions are kept by every package parser (see _load.lalr)


def char_offset(exc: UnexpectedCharacters) -> int:
    """The offset in the text of the character the lexer stopped at."""
    return cast(int, exc.pos_in_stream)  # lark declares it on the base class, as None
