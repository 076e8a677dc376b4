"""``hrspec game``: output format, the four concepts on the door, bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hrspec.cli import main

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "games"


def run(capsys, *argv):
    rc = main(["game", *map(str, argv)])
    out = capsys.readouterr()
    return rc, out.out, out.err


def test_door_gf_aa(capsys):
    rc, out, err = run(capsys, FIXTURES / "door_gf.json")
    assert rc == 0
    assert out.splitlines() == ["REALIZABLE", "s0 -> e", "so -> g"]


@pytest.mark.parametrize("concept,first", [("aa", "REALIZABLE"), ("winning", "UNREALIZABLE"),
                                           ("cooperative", "REALIZABLE"), ("naive", "REALIZABLE")])
def test_door_gf_concepts(capsys, concept, first):
    rc, out, _ = run(capsys, FIXTURES / "door_gf.json", "--concept", concept)
    assert rc == (0 if first == "REALIZABLE" else 1) and out.splitlines()[0] == first


def test_door_true_unrealizable_explains(capsys):
    rc, out, _ = run(capsys, FIXTURES / "door_true.json")
    lines = out.splitlines()
    assert rc == 1 and lines[0] == "UNREALIZABLE"  # as ltlsynt: 1 is unrealizable
    assert any(ln.startswith("env region:") and "s0" in ln and "e" in ln for ln in lines)
    assert "env strategy: e -> s0" in lines
    reason = [ln for ln in lines if ln.startswith("reason: ")]
    assert len(reason) == 1 and "no assumption forbids it" in reason[0]


def test_naive_locks(capsys):
    rc, out, _ = run(capsys, FIXTURES / "door_env_pass.json", "--concept", "naive")
    assert out.splitlines()[:2] == ["REALIZABLE", "s0 -> lk"]


def test_dot_output(capsys):
    rc, out, _ = run(capsys, FIXTURES / "door_gf.json", "-o", "dot")
    assert rc == 0 and out.startswith("digraph") and "Val=(0,0)" in out and "penwidth=2" in out


def test_memory_is_printed_when_moves_depend_on_it(capsys, tmp_path):
    # the system must visit a and then b; at hub its move depends on the task state
    game = {"vertices": [{"id": "hub", "player": "sys"}, {"id": "a", "player": "sys", "labels": ["a"]},
                         {"id": "b", "player": "sys", "labels": ["b"]}],
            "edges": [["hub", "a"], ["hub", "b"], ["a", "hub"], ["b", "hub"]],
            "initial": "hub", "task": "F (a & X[!] F b)"}
    f = tmp_path / "g.json"
    f.write_text(json.dumps(game))
    rc, out, _ = run(capsys, f)
    lines = out.splitlines()
    assert lines[0] == "REALIZABLE"
    hub = [ln for ln in lines if ln.startswith("hub @ ")]
    assert len(hub) == 2 and {ln.split(" -> ")[1] for ln in hub} == {"a", "b"}


def _bad(tmp_path, **change):
    d = json.loads((FIXTURES / "door_gf.json").read_text())
    d.update(change)
    f = tmp_path / "game.json"
    f.write_text(json.dumps(d))
    return f


BASE = json.loads((FIXTURES / "door_gf.json").read_text())


@pytest.mark.parametrize("change,message", [
    ({"edges": BASE["edges"] + [["s0", "q"]]}, "edges[8]: unknown vertex 'q'"),
    ({"edges": BASE["edges"] + [["q", "s0"]]}, "edges[8]: unknown vertex 'q'"),
    ({"edges": [e for e in BASE["edges"] if e[0] != "g"]}, "vertices[3]: vertex 'g' is a dead end"),
    ({"vertices": BASE["vertices"] + [{"id": "e", "player": "env"}]}, "vertices[5].id: duplicate vertex id 'e'"),
    ({"vertices": [{"id": "s0", "player": "robot"}] + BASE["vertices"][1:]}, "vertices[0].player"),
    ({"initial": "nowhere"}, "initial: unknown vertex 'nowhere'"),
    ({"assumption": "F G so"}, "assumption: F G so has no deterministic Büchi automaton"),
    ({"task": "F (so & X g)"}, "task:1:9: bare 'X' is ambiguous"),
    ({"task": "F (g &"}, "task:1:"),
])
def test_bad_input(capsys, tmp_path, change, message):
    rc, out, err = run(capsys, _bad(tmp_path, **change))
    assert rc == 2 and out == ""
    assert message in err, err
    assert "Traceback" not in err
    assert err.startswith(str(tmp_path / "game.json"))


def test_missing_atom_is_a_warning(capsys, tmp_path):
    rc, out, err = run(capsys, _bad(tmp_path, task="F (g | zz)"))
    assert rc == 0 and out.startswith("REALIZABLE")
    assert "warning:" in err and "'zz'" in err and err.rstrip().endswith("[-W unused-atom]")


def test_game_warnings_are_named_and_can_be_silenced_or_made_errors(capsys, tmp_path):
    path = _bad(tmp_path, task="F (g | zz)")
    rc, out, err = run(capsys, path, "-W", "no-unused-atom")
    assert rc == 0 and out.startswith("REALIZABLE") and err == ""
    for flags in (["--strict"], ["-W", "error"], ["-W", "error=unused-atom"]):
        rc, out, err = run(capsys, path, *flags)
        assert rc == 2 and out == "", flags
        assert err.startswith("error: ") and "'zz'" in err and "[-W error=unused-atom]" in err
    rc, out, err = run(capsys, path, "-W", "error=unknown-field")  # another category
    assert rc == 0 and "warning: " in err
    rc, out, err = run(capsys, path, "-q")
    assert rc == 0 and err == ""
    rc, out, err = run(capsys, path, "-W", "no-such-thing")
    assert rc == 2 and out == "" and "unknown warning 'such-thing'" in err


def test_invalid_json(capsys, tmp_path):
    f = tmp_path / "game.json"
    f.write_text('{"vertices": [,]}')
    rc, _, err = run(capsys, f)
    assert rc == 2 and "not valid JSON" in err and ":1:" in err
