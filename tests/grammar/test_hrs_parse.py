"""The .hrs grammar: AST shape and positions (hand-derived), comments, one-line blocks."""

from __future__ import annotations

import pytest

from hrspec.errors import SpecError
from hrspec.grammar.hrs import DoneStmt, EnvStmt, ExpectStmt, parse_spec
from hrspec.logic import ast as A
from hrspec.world import reference_spec_text

ONE_LINE = ('spec s // c\nworld w { floor f { map """\n  #a#\n  """ legend { a = room r // x\n'
            '  } } }\nassume G F open(d) ; task w: F at(f)\n'
            'scenario z { env open d; expect eventually at(r); expect never at(q); '
            'env close d at 3; expect done within 5 }\n')


def test_reference_positions():
    spec = parse_spec(reference_spec_text(), "rb.hrs")
    assert spec.name.text == "robot_building" and (spec.name.line, spec.name.column) == (3, 6)
    f1, f2 = spec.world.floors
    assert f1.name.text == "f1" and (f1.name.line, f1.name.column) == (6, 9)
    assert [e.glyph for e in f1.legend] == ["k", "l", "h", "1", "2", "^", "@"]
    stair = f1.legend[5]
    assert stair.kind == "stair" and stair.name.text == "st" and stair.room.text == "lab"
    assert (stair.line, stair.column) == (21, 7)
    assert f2.map.rows[1] == "#^ooo3pppp#" and f2.map.row_lines[1] == 28
    task = spec.tasks[3]
    assert task.context.text == "f1" and task.text == "holding(bottle) -> F at(kitchen)"
    assert dict((a, (ln, c)) for a, ln, c in task.atom_positions) == {
        "holding(bottle)": (52, 16), "at(kitchen)": (52, 37)}
    (assume,) = spec.assumptions
    assert assume.variable.text == "d" and assume.domain.text == "doors"
    assert assume.formula == A.always(A.eventually(A.atom("open(d)")))


def test_one_line_blocks_semicolons_and_comments():
    spec = parse_spec(ONE_LINE, "o.hrs")
    assert spec.world.floors[0].map.rows == ("#a#",)
    assert spec.world.floors[0].map.position(0, 1) == (3, 4)
    assert str(spec.tasks[0].formula) == 'F "at(f)"'
    (sc,) = spec.scenarios
    kinds = [type(s) for s in sc.statements]
    assert kinds == [EnvStmt, ExpectStmt, ExpectStmt, EnvStmt, DoneStmt]
    assert sc.statements[0].start is None and (sc.statements[3].start, sc.statements[3].end) == (3, 3)
    assert sc.statements[2].kind == "never" and sc.statements[4].within == 5


def test_formula_error_inside_file_is_shifted():
    text = reference_spec_text().replace("task f2:       F at(storage)", "task f2:       F at(storage) &")
    with pytest.raises(SpecError) as info:
        parse_spec(text, "rb.hrs")
    (err,) = info.value.errors
    assert err.line == 50 and err.source == "rb.hrs"
    assert "F at(storage) &" in err.excerpt


def test_unterminated_map_at_end_of_file():
    with pytest.raises(SpecError) as info:
        parse_spec('spec s\nworld w {\n  floor f {\n    map """\n      #a#\n', "u.hrs")
    (err,) = info.value.errors
    assert (err.line, err.column) == (4, 9) and err.message.startswith('unterminated """')


# --------------------------------------------------------------------------- next strong|weak


def test_next_line_is_parsed_with_its_position():
    from hrspec.grammar.hrs import NextDecl

    spec = parse_spec("spec s\nworld w { }\n  next weak;\ntask w: X true\n")
    assert spec.next == NextDecl(spec.next.word, 3, 3) and spec.next.mode == "weak"
    assert spec.next.word.line == 3 and spec.next.word.column == 8
    assert spec.tasks[0].formula.op is A.Op.WNEXT
    assert parse_spec("spec s\nworld w { }\n").next is None


def test_next_mode_argument_overrides_the_line():
    text = "spec s\nworld w { }\nnext weak\ntask w: X true\n"
    ops = {m: parse_spec(text, next_mode=m).tasks[0].formula.op for m in ("strong", "weak")}
    assert ops == {"strong": A.Op.NEXT, "weak": A.Op.WNEXT}
    with pytest.raises(ValueError):
        parse_spec(text, next_mode="both")


def test_next_without_a_word_names_the_words():
    with pytest.raises(SpecError) as info:
        parse_spec("spec s\nworld w { }\nnext\n", "n.hrs")
    text = str(info.value)
    assert text.startswith("n.hrs:3:5: unexpected end of file") and "'strong' or 'weak'" in text


def test_a_room_may_be_called_next():
    spec = parse_spec('spec s\nworld w {\n floor f1 {\n  map """\n   ###\n   #@#\n   ###\n  """\n'
                      '  legend {\n   @ = start in next\n  }\n }\n}\n')
    assert spec.world.floors[0].legend[0].room.text == "next"
