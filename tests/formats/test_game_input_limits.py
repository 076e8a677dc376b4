"""Game files on hostile input: PGSolver integers and headers, JSON types and nesting."""

from __future__ import annotations

import json

import pytest

from hrspec.cli import main
from hrspec.errors import GameError
from hrspec.formats.jsongame import load_game, parse_game
from hrspec.formats.pgsolver import parse_pgsolver, read_pgsolver

INT_MAX = 2 ** 31 - 1
JSON_DEPTH = 64


# ------------------------------------------------------------------ PGSolver

def _pg_error(text: str) -> str:
    with pytest.raises(GameError) as exc:
        parse_pgsolver(text, "<t>")
    return str(exc.value)


@pytest.mark.parametrize("field, text", [
    ("priority", f"0 {INT_MAX + 1} 0 0;\n"),
    ("priority", "0 " + "9" * 5000 + " 0 0;\n"),
    ("vertex id", f"{2 ** 64} 1 0 {2 ** 64};\n"),
    ("successor", f"0 1 0 0,{INT_MAX + 1};\n"),
    ("header", f"parity {2 ** 40};\n0 1 0 0;\n"),
])
def test_pgsolver_integers_over_the_limit(field, text):
    message = _pg_error(text)
    line = 2 if text.startswith("parity") and field != "header" else 1
    assert message.startswith(f"<t>:{line}: {field} ")
    assert "MAX_PGSOLVER_INT" in message and len(message) < 200


def test_pgsolver_largest_priority_is_solved(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(f"parity 1;\n0 {INT_MAX} 0 1;\n1 {INT_MAX - 1} 1 0,1;\n")
    assert main(["solve", str(f)]) == 0
    # the cycle 0 -> 1 -> 0 has odd maximum 2**31-1: player 1 wins by returning to 0
    assert capsys.readouterr().out.splitlines()[1:] == ["0 1 -;", "1 1 0;"]


@pytest.mark.parametrize("text, message", [
    ("parity 5;\n0 1 0 1;\n1 2 1 0;\n",
     "<t>:1: the header 'parity 5;' says the largest vertex id is 5, but it is 1 (2 vertices)"),
    ("\nparity 0;\n0 1 0 0;\n1 2 1 0;\n", "<t>:4: vertex id 1 exceeds the header's maximum id 0"),
    ("parity 1;\nstart 7;\n0 1 0 1;\n1 2 1 0;\n", "<t>:2: start vertex 7 is not defined"),
    ("start 0;\n0 1 0 0;\nstart 0;\n", "<t>:3: a second 'start' line (the first is line 1)"),
])
def test_pgsolver_headers_must_agree_with_the_body(text, message):
    assert _pg_error(text) == message


def test_pgsolver_consistent_headers_are_accepted():
    g = parse_pgsolver("parity 7;\nstart 7;\n3 1 0 7;\n7 2 1 3;\n", "<t>")
    assert g.ids == (3, 7)


def test_pgsolver_file_reading(tmp_path):
    f = tmp_path / "bom.pg"
    f.write_bytes(b"\xef\xbb\xbfparity 0;\r\n0 1 0 0;\r\n")
    assert read_pgsolver(str(f)).ids == (0,)
    bad = tmp_path / "bad.pg"
    bad.write_bytes(b"parity 0;\n0 1 0 0 \"\xff\";\n")
    with pytest.raises(GameError, match=r"bad\.pg:2: not UTF-8"):
        read_pgsolver(str(bad))
    with pytest.raises(GameError, match="MAX_PGSOLVER_BYTES"):
        read_pgsolver("/dev/zero")


def test_pgsolver_files_have_their_own_limit(tmp_path):
    from hrspec.limits import MAX_INPUT_BYTES, MAX_PGSOLVER_BYTES

    # one vertex whose name makes the file larger than the general input limit
    f = tmp_path / "big.pg"
    f.write_text('parity 0;\n0 1 0 0 "' + "n" * (MAX_INPUT_BYTES + 1) + '";\n')
    assert MAX_INPUT_BYTES < f.stat().st_size <= MAX_PGSOLVER_BYTES
    assert read_pgsolver(str(f)).ids == (0,)


def test_cli_solve_bad_files_exit_2(tmp_path, capsys):
    f = tmp_path / "g.pg"
    f.write_text(f"0 {2 ** 31} 0 0;\n")
    assert main(["solve", str(f)]) == 2
    assert main(["solve", "/dev/zero"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and err.count("hrspec.limits") == 2


# ------------------------------------------------------------------ JSON games

GAME = {"vertices": [{"id": "a", "player": "sys", "labels": ["g"]},
                     {"id": "b", "player": "env"}],
        "edges": [["a", "b"], ["b", "a"]], "initial": "a", "task": "F g"}


def _with(path: list, value):
    game = json.loads(json.dumps(GAME))
    node = game
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return game


@pytest.mark.parametrize("path, where", [
    (["vertices", 0, "player"], "vertices[0].player"),
    (["vertices", 1, "id"], "vertices[1].id"),
    (["vertices", 0, "labels"], "vertices[0].labels"),
    (["vertices", 0], "vertices[0]"),
    (["vertices"], "vertices"),
    (["edges", 1], "edges[1]"),
    (["edges", 0, 1], "edges[0][1]"),
    (["edges"], "edges"),
    (["initial"], "initial"),
    (["task"], "task"),
])
@pytest.mark.parametrize("value", [[], {}, 3, None, True, 1.5, [[]], {"x": []}])
def test_json_every_field_is_type_checked(path, where, value):
    if path[-1] == "labels" and value == []:
        pytest.skip("no labels is valid")
    with pytest.raises(GameError) as exc:  # never a TypeError or KeyError
        parse_game(_with(path, value), source="g.json")
    message = str(exc.value)
    assert message.startswith("g.json: ")
    if not isinstance(value, list):  # a wrong type: the message names the field's path
        assert message.startswith(f"g.json: {where}: "), message


def test_json_optional_fields_are_type_checked():
    for key, value, where in [("exits", {}, "exits"), ("exits", [[]], "exits[0]"),
                              ("assumption", [], "assumption"), ("assumption", 3, "assumption")]:
        game = dict(GAME, **{key: value})
        with pytest.raises(GameError) as exc:
            parse_game(game, source="g.json")
        assert str(exc.value).startswith(f"g.json: {where}:")


def test_json_deep_nesting_is_refused_before_parsing(tmp_path):
    f = tmp_path / "deep.json"
    f.write_text("[" * 100_000 + "]" * 100_000)
    with pytest.raises(GameError) as exc:
        load_game(f)
    assert str(exc.value) == (f"{f}:1:{JSON_DEPTH + 1}: JSON nested deeper than {JSON_DEPTH} "
                              "levels (the limit hrspec.limits.MAX_JSON_DEPTH)")
    deep_ok = tmp_path / "ok.json"
    deep_ok.write_text(json.dumps(dict(GAME, extra=json.loads("[" * (JSON_DEPTH - 1) + "]" * (JSON_DEPTH - 1)))))
    assert load_game(deep_ok).arena.num_vertices == 2


def test_json_brackets_inside_strings_do_not_count(tmp_path):
    f = tmp_path / "s.json"
    f.write_text(json.dumps(dict(GAME, note="[" * 1000 + "\\\"{" * 100)))
    assert load_game(f).arena.num_vertices == 2


def test_json_file_reading(tmp_path):
    f = tmp_path / "bom.json"
    f.write_bytes(b"\xef\xbb\xbf" + json.dumps(GAME).encode())
    assert load_game(f).arena.num_vertices == 2
    bad = tmp_path / "bad.json"
    bad.write_bytes(b'{"vertices": ["\xff"]}')
    with pytest.raises(GameError, match="not UTF-8"):
        load_game(bad)
    big = tmp_path / "num.json"
    big.write_text('{"vertices": ' + "1" * 5000 + "}")
    with pytest.raises(GameError, match="not valid JSON"):
        load_game(big)
    with pytest.raises(GameError, match="MAX_INPUT_BYTES"):
        load_game("/dev/zero")


def test_cli_game_hostile_json_exit_2(tmp_path, capsys):
    for i, text in enumerate(["[" * 100_000, json.dumps(_with(["vertices", 0, "player"], []))]):
        f = tmp_path / f"g{i}.json"
        f.write_text(text)
        assert main(["game", str(f)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and "MAX_JSON_DEPTH" in err and "player" in err
