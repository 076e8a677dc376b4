"""Golden table: every error case of docs/dsl.md with its exact message, line and column.

Positions were worked out by hand from the texts below (map rows are indented by six
spaces, so the map column c (1-based) is file column 6 + c; legend glyphs sit at column 7).
"""

from __future__ import annotations

import pytest

from hrspec.errors import SpecError
from hrspec.world import load_spec

# Line numbers of BASE (1-based):
#  1 spec t
#  2 world w {
#  3   floor f1 {
#  4     map """
#  5       #########
#  6       #a@1bb2c#
#  7       #########
#  8     """
#  9     legend {
# 10       a = room alpha
# 11       b = room beta
# 12       c = room gamma
# 13       1 = door d1
# 14       2 = door d2
# 15       @ = start in alpha
# 16     }
# 17   }
# 18 }
# 19 task alpha: F at(beta)
BASE_LINES = [
    "spec t",
    "world w {",
    "  floor f1 {",
    '    map """',
    "      #########",
    "      #a@1bb2c#",
    "      #########",
    '    """',
    "    legend {",
    "      a = room alpha",
    "      b = room beta",
    "      c = room gamma",
    "      1 = door d1",
    "      2 = door d2",
    "      @ = start in alpha",
    "    }",
    "  }",
    "}",
    "task alpha: F at(beta)",
]


def spec(replace: dict[int, str] | None = None, append: list[str] | None = None,
         insert: dict[int, list[str]] | None = None) -> str:
    """BASE with 1-based lines replaced, lines inserted before line n, and lines appended."""
    lines = list(BASE_LINES)
    for n, text in (replace or {}).items():
        lines[n - 1] = text
    for n in sorted(insert or {}, reverse=True):
        lines[n - 1:n - 1] = insert[n]
    lines += append or []
    return "\n".join(lines) + "\n"


# Two floors, each with a room called hall, linked by a stair.
TWO_HALLS = "\n".join([
    "spec t",                       # 1
    "world w {",                    # 2
    "  floor f1 {",                 # 3
    '    map """',                  # 4
    "      ####",                   # 5
    "      #h^#",                   # 6
    "      #@h#",                   # 7
    "      ####",                   # 8
    '    """',                      # 9
    "    legend {",                 # 10
    "      h = room hall",          # 11
    "      ^ = stair s in hall",    # 12
    "      @ = start in hall",      # 13
    "    }",                        # 14
    "  }",                          # 15
    "  floor f2 {",                 # 16
    '    map """',                  # 17
    "      ####",                   # 18
    "      #hv#",                   # 19
    "      ####",                   # 20
    '    """',                      # 21
    "    legend {",                 # 22
    "      h = room hall",          # 23
    "      v = stair s in hall",    # 24
    "    }",                        # 25
    "  }",                          # 26
    "}",                            # 27
    "task f1: F at(hall)",          # 28
]) + "\n"

GOLDEN = [
    # ragged map rows: row 3 is one column short; reported at its end (map col 9 → file col 15)
    ("ragged", spec({7: "      ########"}),
     "ragged map: row 3 has width 8, row 1 has width 9", 7, 15),
    # a tab in a map row, reported at the tab
    ("tab", spec({6: "      #a@1b\tb2c#"}),
     "tab in map row (maps use spaces only)", 6, 12),
    # unterminated """: drop the closing quotes and everything after
    ("unterminated", "\n".join(BASE_LINES[:7]) + "\n",
     'unterminated """ (the map has no closing """)', 4, 9),
    # unknown glyph x at map row 2, col 6
    ("unknown glyph", spec({6: "      #a@1bx2c#"}),
     "unknown glyph 'x' in the map of floor f1", 6, 12),
    # unused legend glyph
    ("unused glyph", spec(insert={16: ["      z = item zeta in beta"]}),
     "legend glyph 'z' is not used in the map of floor f1", 16, 7),
    # room split in two: beta at map cols 5 and 7
    ("split room", spec({5: "      ##########", 6: "      #a@1b#b2c#", 7: "      ##########"}),
     "room beta on floor f1 is split in two: the cells at 6:11 and 6:13 are not connected",
     6, 13),
    # door with a wall on one side
    ("door not between rooms", spec({6: "      #a@1#b2c#"}),
     "door d1 is not between exactly two rooms (left alpha, right wall, above wall, below wall)",
     6, 10),
    # door with the same room on both sides
    ("door same room", spec({6: "      #aa1a@2c#", 11: "      b = room beta",
                             19: "task alpha: F at(gamma)"}),
     "door d1 is not between exactly two rooms (left alpha, right alpha, above wall, below wall)",
     6, 10),
    # stair used once
    ("stair once", spec({6: "      #a@1b^2c#"}, insert={16: ["      ^ = stair up in beta"]}),
     "stair up is used once (floor f1); a stair links two floors", 16, 7),
    # stair used twice on one floor
    ("stair twice", spec({6: "      #a@1^v2c#", 11: "      ^ = stair up in beta",
                          12: "      v = stair up in beta"},
                         insert={13: ["      c = room gamma"]}),
     None, None, None),  # placeholder replaced below
    # duplicate room names on a floor
    ("duplicate room", spec({12: "      c = room alpha"}),
     "duplicate room name 'alpha' on floor f1 (first at 10:16)", 12, 16),
    # ambiguous unqualified name
    ("ambiguous", TWO_HALLS, "ambiguous name 'hall': it could be room f1.hall, room f2.hall",
     28, 15),
    # undefined names with a did-you-mean
    ("undefined context", spec({19: "task alpah: F at(beta)"}),
     "undefined context 'alpah'; did you mean 'alpha'?", 19, 6),
    ("undefined place", spec({19: "task alpha: F at(betta)"}),
     "undefined place 'betta'; did you mean 'beta'?", 19, 18),
    ("undefined door", spec({19: "task alpha: F open(d11)"}),
     "undefined door 'd11'; did you mean 'd1'?", 19, 20),
    ("undefined room in legend", spec({15: "      @ = start in alfa"}),
     "undefined room 'alfa' on floor f1; did you mean 'alpha'?", 15, 20),
    # reserved words as names
    ("reserved room", spec({11: "      b = room F", 19: "task alpha: true"}),
     "reserved word 'F' used as a room name", 11, 16),
    ("reserved door", spec({13: "      1 = door last"}),
     "reserved word 'last' used as a door name", 13, 16),
    # bare X in a task
    ("bare X", spec({19: "task alpha: X at(beta)"}),
     "bare 'X' is ambiguous on finite traces", 19, 13),
    # a task mentioning atoms outside its context
    ("outside context", spec({19: "task alpha: F open(d2)"}),
     "task f1.alpha mentions open_d2, which is not visible in the local game of room f1.alpha "
     "(layer 0)", 19, 15),
    # the start cell in a wall: '@' in the top wall row above beta
    ("start in wall", spec({5: "      ####@####", 6: "      #aa1bb2c#"}),
     "start cell is in a wall: no neighbouring cell belongs to room alpha", 5, 11),
    # a scenario naming an unknown door or context
    ("scenario door", spec(append=["scenario s {", "  env close d9 during 0..3", "}"]),
     "scenario s names an unknown door 'd9'", 21, 13),
    ("scenario context", spec(append=["scenario s {", "  expect eventually at(kitchen)", "}"]),
     "undefined place 'kitchen'", 21, 24),
    # names that mangle alike
    ("mangle alike", spec({12: "      c = room Alpha", 19: "task alpha: true"}),
     "room f1.Alpha and room f1.alpha both become the atom at_f1_alpha (first at 10:16)", 12, 16),
    # duplicate singletons
    ("door twice", spec({6: "      #a@1bb1c#", 14: "      # = door d2"}),
     None, None, None),  # placeholder replaced below
    ("second start", spec({6: "      #a@1bb2$#"}, insert={16: ["      $ = start in gamma"]}),
     "a second start cell (the first is at 15:7)", 16, 7),
]

# stair twice: both stair cells in the bottom wall row under alpha's cells (map cols 2, 3)
GOLDEN[9] = (
    "stair twice",
    spec({7: "      #^v######"},
         insert={16: ["      ^ = stair up in alpha", "      v = stair up in alpha"]}),
    "stair up is used twice on floor f1; a stair links two different floors", 17, 7)
# door twice: the door glyph 1 appears at map cols 4 and 7 (d2's glyph removed from the map and
# legend; line 14 is a comment)
GOLDEN[24] = (
    "door twice",
    spec({6: "      #a@1bb1c#", 14: "      // no d2"}),
    "glyph '1' (door d1) appears 2 times in the map; it marks one cell (first at 6:10)", 6, 13)
# step numbers beyond 18 digits (int() refuses 4,300 digits with a traceback)
GOLDEN += [
    ("long step range", spec(append=["scenario s {", "  env close d1 during 0.." + "9" * 5000,
                                     "}"]),
     "a step number has at most 18 digits", 21, 26),
    ("long done bound", spec(append=["scenario s {", "  expect done within 1" + "0" * 18, "}"]),
     "a step number has at most 18 digits", 21, 22),
]


def _errors(text: str):
    with pytest.raises(SpecError) as info:
        load_spec(text, "t.hrs")
    return info.value.errors


@pytest.mark.parametrize("case,text,message,line,column", GOLDEN, ids=[g[0] for g in GOLDEN])
def test_golden_error(case, text, message, line, column):
    errors = _errors(text)
    found = [(e.message, e.line, e.column) for e in errors]
    assert (message, line, column) in found, found
    for e in errors:
        assert e.source == "t.hrs"
        assert e.format().startswith(f"t.hrs:{e.line}:{e.column}: {e.message}")


def test_base_is_valid():
    loaded = load_spec(spec(), "t.hrs")
    assert sorted(loaded.world.rooms) == ["f1.alpha", "f1.beta", "f1.gamma"]


def test_unknown_glyph_hint_lists_legend_keys():
    (err,) = _errors(spec({6: "      #a@1bx2c#"}))
    assert err.hint.startswith("the legend defines 'a', 'b', 'c', '1', '2', '@'")


def test_outside_context_lists_allowed_atoms():
    (err,) = _errors(spec({19: "task alpha: F open(d2)"}))
    assert err.hint == "allowed atoms: at_f1, at_f1_alpha, at_f1_beta, open_d1"


def test_ambiguous_asks_for_qualified_name():
    (err,) = _errors(TWO_HALLS)
    assert "f1.hall" in err.hint


def test_bare_x_gives_both_fixes():
    (err,) = _errors(spec({19: "task alpha: X at(beta)"}))
    assert "X[!]" in err.hint and "WX" in err.hint


def test_only_the_expected_error_for_simple_cases():
    for case, text, _message, _line, _column in GOLDEN:
        if case in ("ragged", "tab", "unterminated", "unknown glyph", "unused glyph",
                    "undefined context", "bare X", "outside context", "start in wall",
                    "scenario door", "duplicate room", "mangle alike"):
            errors = _errors(text)
            assert len(errors) == 1, (case, [e.format() for e in errors])


def test_several_errors_collected_in_one_run():
    text = spec({6: "      #a@1bx2c#", 19: "task alpah: X at(beta)"},
                append=["task beta: F at(betta)", "scenario s {", "  env open d7", "}"])
    errors = _errors(text)
    got = [(e.line, e.column, e.message) for e in errors]
    assert (6, 12, "unknown glyph 'x' in the map of floor f1") in got
    assert (19, 13, "bare 'X' is ambiguous on finite traces") in got
    assert (19, 6, "undefined context 'alpah'; did you mean 'alpha'?") in got
    assert (20, 17, "undefined place 'betta'; did you mean 'beta'?") in got
    assert (22, 12, "scenario s names an unknown door 'd7'") in got
    assert got == sorted(got, key=lambda t: (t[0], t[1]))


def test_several_map_errors_on_several_floors_and_ragged_plus_formula():
    text = spec({7: "      ########", 19: "task alpha: F (at(beta)"})
    got = [(e.line, e.column) for e in _errors(text)]
    assert (7, 15) in got
    assert len(got) == 2


def test_syntax_error_in_structure_is_positioned():
    errors = _errors(spec({19: "task : F at(beta)"}))
    assert len(errors) == 1
    assert (errors[0].line, errors[0].column) == (19, 6)
    assert errors[0].message == "unexpected ':'"


def test_no_start_cell():
    errors = _errors(spec({6: "      #aa1bb2c#", 15: "      // no start"}))
    assert [(e.message, e.line, e.column) for e in errors] == [
        ("the world has no start cell", 2, 7)]


def test_forall_over_unknown_domain():
    errors = _errors(spec(append=["assume forall r in rooms: G F at(r)"]))
    assert [(e.message, e.line, e.column) for e in errors] == [
        ("forall ranges over doors only, not 'rooms'", 20, 20)]
