"""The ``semantics whole|prefix`` line: where it may stand, what it sets, and its errors.

Positions are counted by hand from the texts below (or, in the random test, from where the
line was put), never read back from the parser.
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.errors import SpecError
from hrspec.grammar.hrs import SEMANTICS_WORDS, parse_spec, parse_spec_collect
from hrspec.world import load_spec

#  1 spec t
#  2 world w {
#  3   floor f1 {
#  4     map """
#  5       #######
#  6       #a@1bb#
#  7       #######
#  8     """
#  9     legend {
# 10       a = room alpha
# 11       b = room beta
# 12       1 = door d1
# 13       @ = start in alpha
# 14     }
# 15   }
# 16 }
HEAD = [
    "spec t",
    "world w {",
    "  floor f1 {",
    '    map """',
    "      #######",
    "      #a@1bb#",
    "      #######",
    '    """',
    "    legend {",
    "      a = room alpha",
    "      b = room beta",
    "      1 = door d1",
    "      @ = start in alpha",
    "    }",
    "  }",
    "}",
]
ITEMS = [
    "assume G F open(d1)",
    "task f1: F at(beta)",
    "task alpha: G !open(d1) | F open(d1)",
    "scenario s {\n  env close d1 during 0..2\n  expect eventually at(beta)\n}",
]


def text(*tail: str) -> str:
    return "\n".join(HEAD + list(tail)) + "\n"


def errors(src: str) -> list:
    with pytest.raises(SpecError) as info:
        load_spec(src, "t.hrs")
    return info.value.errors


def only_error(src: str):
    errs = errors(src)
    assert len(errs) == 1, [e.format() for e in errs]
    return errs[0]


# --------------------------------------------------------------------------- accepted


def test_words_are_whole_and_prefix():
    assert SEMANTICS_WORDS == ("whole", "prefix")


def test_semantics_words_match_the_hierarchy():
    from hrspec.hierarchy.specs import SEMANTICS

    assert set(SEMANTICS) == set(SEMANTICS_WORDS)


def test_no_line_means_whole():
    spec = parse_spec(text(*ITEMS), "t.hrs")
    assert spec.semantics is None
    assert load_spec(text(*ITEMS), "t.hrs").semantics == "whole"


@pytest.mark.parametrize("word", ["whole", "prefix"])
def test_line_sets_the_semantics_and_its_positions(word):
    src = text("task f1: F at(beta)", f"  semantics   {word} ;")
    decl = parse_spec(src, "t.hrs").semantics
    assert decl is not None
    assert decl.semantics == word
    assert (decl.line, decl.column) == (18, 3)
    assert (decl.word.text, decl.word.line, decl.word.column) == (word, 18, 15)
    assert load_spec(src, "t.hrs").semantics == word


def test_line_between_items_with_comment_and_crlf():
    src = text("assume G F open(d1)", "semantics prefix // the paper's reading",
               "task f1: F at(beta)")
    loaded = load_spec(src.replace("\n", "\r\n"), "t.hrs")
    assert loaded.semantics == "prefix"
    assert [t.context for t in loaded.tasks] == ["f1"]
    assert loaded.spec.semantics.line == 18


def test_semantics_is_still_a_name():
    """The keyword only counts where an item starts: rooms, floors, doors may be called so."""
    src = "\n".join(HEAD).replace("room beta", "room semantics").replace(
        "door d1", "door prefix") + "\nsemantics whole\ntask semantics: G open(prefix)\n"
    loaded = load_spec(src, "t.hrs")
    assert loaded.semantics == "whole"
    assert {t.context for t in loaded.tasks} == {"f1.semantics"}


@settings(max_examples=60, deadline=None)
@given(st.permutations(range(len(ITEMS))), st.integers(0, len(ITEMS)),
       st.sampled_from(SEMANTICS_WORDS), st.integers(0, 6), st.booleans())
def test_line_anywhere_after_the_world(order, where, word, indent, semicolon):
    items = [ITEMS[i] for i in order]
    line = " " * indent + f"semantics {word}" + (";" if semicolon else "")
    items.insert(where, line)
    src = text(*items)
    expected_line = len(HEAD) + 1 + sum(item.count("\n") + 1 for item in items[:where])
    loaded = load_spec(src, "t.hrs")
    assert loaded.semantics == word
    decl = loaded.spec.semantics
    assert (decl.line, decl.column) == (expected_line, indent + 1)
    assert (decl.word.line, decl.word.column) == (expected_line, indent + 11)
    assert len(loaded.tasks) == 2 and len(loaded.scenarios) == 1


# --------------------------------------------------------------------------- errors


def test_unknown_word_lists_the_choices():
    e = only_error(text("task f1: F at(beta)", "semantics paper"))
    assert (e.line, e.column) == (18, 11)
    assert e.message == "unknown semantics 'paper'; choose whole or prefix"
    assert "semantics whole" in e.hint and "semantics prefix" in e.hint
    assert e.format().startswith("t.hrs:18:11: unknown semantics 'paper'")


def test_word_is_case_sensitive():
    e = only_error(text("semantics Whole"))
    assert (e.line, e.column, e.message) == (17, 11, "unknown semantics 'Whole'; choose whole "
                                                     "or prefix")


def test_second_line_is_an_error_at_its_keyword():
    e = only_error(text("semantics whole", "task f1: F at(beta)", "   semantics whole"))
    assert (e.line, e.column) == (19, 4)
    assert e.message == "a second semantics line (the first is at 17:1)"


def test_second_line_after_a_bad_first_one():
    errs = errors(text("semantics wholly", "semantics prefix"))
    assert [(e.line, e.column) for e in errs] == [(17, 11), (18, 1)]
    assert errs[1].message == "a second semantics line (the first is at 17:1)"


def test_errors_come_with_other_errors():
    errs = errors(text("task f1: F at(gamma)", "semantics both"))
    assert [(e.line, e.column) for e in errs] == [(17, 15), (18, 11)]
    assert "undefined place 'gamma'" in errs[0].message


@pytest.mark.parametrize("tail, pos, unexpected", [
    (["semantics"], (17, 10), "unexpected end of file"),
    (["semantics ;"], (17, 11), "unexpected ';'"),
    (["semantics }"], (17, 11), "unexpected '}'"),
    (["semantics whole prefix"], (17, 17), "unexpected 'prefix'"),
    (['semantics "whole"'], (17, 11), "unexpected '\"'"),
])
def test_missing_or_extra_word_is_a_syntax_error(tail, pos, unexpected):
    spec, errs = parse_spec_collect(text(*tail), "t.hrs")
    assert spec is None and len(errs) == 1
    e = errs[0]
    assert (e.line, e.column) == pos
    assert e.message == unexpected
    if unexpected != "unexpected 'prefix'":
        assert e.hint == "expected 'whole' or 'prefix'"


def test_semantics_inside_a_block_is_a_syntax_error():
    src = text("scenario s {", "  semantics whole", "}")
    spec, errs = parse_spec_collect(src, "t.hrs")
    assert spec is None
    assert (errs[0].line, errs[0].column) == (18, 3)
