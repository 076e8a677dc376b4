"""``hrspec compile``: files written for the bundled spec, JSON round trips, determinism,
and output without Graphviz."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from hrspec.formats.automaton import from_json
from hrspec.cli import main
from hrspec.render import compile_page as C
from hrspec.render.compile_page import safe_name, write_compile_output
from hrspec.hierarchy.specs import local_spec
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.world import contexts, load_reference_spec, local_game, post

SPEC = load_reference_spec()

# Derived by hand from robot_building.hrs: rooms kitchen/lab/hall on f1, office/storage on f2;
# d1 kitchen-lab, d2 kitchen-hall, d3 office-storage, stair st lab-office.
ROOMS = ["f1.kitchen", "f1.lab", "f1.hall", "f2.office", "f2.storage"]
ROOM_POST = {"f1.kitchen": ["f1.hall", "f1.lab"], "f1.lab": ["f1.kitchen", "f2.office"],
             "f1.hall": ["f1.kitchen"], "f2.office": ["f1.lab", "f2.storage"],
             "f2.storage": ["f2.office"]}
FLOOR_POST = {"f1": ["f2"], "f2": ["f1"]}


def _m(name: str) -> str:
    return name.replace(".", "-")


def expected_files() -> set[str]:
    out = {"index.html"}
    for n in range(3):  # G F open(d) for d1, d2, d3
        out |= {f"assumptions/{n}.dot", f"assumptions/{n}.json"}
    for layer, ctxs in ((0, ROOMS), (1, ["f1", "f2"]), (2, ["building"])):
        for c in ctxs:
            out |= {f"tasks/{_m(c)}.{e}" for e in ("dot", "json")}
            out |= {f"games/l{layer}_{_m(c)}.{e}" for e in ("dot", "json")}
    for layer, posts in ((0, ROOM_POST), (1, FLOOR_POST)):
        for c, targets in posts.items():
            for t in [*targets, c]:
                out |= {f"concat/l{layer}_{_m(c)}__{_m(t)}.{e}" for e in ("dot", "json")}
    return out


def tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def no_dot_tree(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setattr(shutil, "which", lambda *a, **k: None)
    try:
        root = tmp_path_factory.mktemp("nodot")
        paths = write_compile_output(SPEC, root)
    finally:
        mp.undo()
    return root, paths


def test_hand_derived_layout_matches_world():
    assert list(contexts(SPEC.world, 0)) == ROOMS
    for c in ROOMS:
        assert list(post(SPEC.world, 0, c)) == ROOM_POST[c]
    for c in ("f1", "f2"):
        assert list(post(SPEC.world, 1, c)) == FLOOR_POST[c]
    assert len(SPEC.assumption_conjuncts) == 3


def test_expected_files(no_dot_tree):
    root, paths = no_dot_tree
    assert set(tree(root)) == expected_files() | {".hrspec-manifest.json"}
    assert len(paths) == len(expected_files()) == 73
    assert paths[-1] == root / "index.html"


def test_task_json_round_trip(no_dot_tree):
    root, _ = no_dot_tree
    for layer in (0, 1, 2):
        for c in contexts(SPEC.world, layer):
            text = (root / "tasks" / f"{safe_name(c)}.json").read_text(encoding="utf-8")
            data = json.loads(text)
            dfa = ltlf_to_dfa(SPEC.task(c))
            back = from_json(data)
            assert data["kind"] == "dfa" and data["context"] == c and data["layer"] == layer
            assert back.num_states == dfa.num_states == len(data["states"])
            assert back.accepting == dfa.accepting and back.num_edges == dfa.num_edges


def test_assumption_json_round_trip(no_dot_tree):
    root, _ = no_dot_tree
    for n, conj in enumerate(SPEC.assumption_conjuncts):
        data = json.loads((root / "assumptions" / f"{n}.json").read_text(encoding="utf-8"))
        dba = ltl_to_dba(conj)
        back = from_json(data)
        assert data["kind"] == "dba"
        assert back.num_states == dba.num_states
        assert back.accepting == dba.accepting


def test_concat_json_round_trip(no_dot_tree):
    root, _ = no_dot_tree
    for layer, posts in ((0, ROOM_POST), (1, FLOOR_POST)):
        for c, targets in posts.items():
            task = ltlf_to_dfa(SPEC.task(c))
            for t in [*targets, c]:
                p = root / "concat" / f"l{layer}_{_m(c)}__{_m(t)}.json"
                data = json.loads(p.read_text(encoding="utf-8"))
                aut = local_spec(task, c, t)
                back = from_json(data)
                assert (data["context"], data["target"]) == (c, t)
                assert back.num_states == aut.num_states
                assert back.accepting == aut.accepting
                assert f"ctx:{t}" in back.atoms
                # a trivially-true task: one letter inside, then (for an exit) the exit
                # letter is accepted; the exit letter alone is not (no inside part)
                word = [{f"ctx:{c}"}] + ([] if t == c else [{f"ctx:{t}"}])
                if SPEC.task(c).op.name == "TRUE":
                    assert back.accepts(word)
                if t != c:
                    assert not back.accepts([{f"ctx:{t}"}])
                    assert not back.accepts([set()])


def test_game_json(no_dot_tree):
    root, _ = no_dot_tree
    for layer in (0, 1, 2):
        for c in contexts(SPEC.world, layer):
            data = json.loads((root / "games" / f"l{layer}_{safe_name(c)}.json")
                              .read_text(encoding="utf-8"))
            g = local_game(SPEC.world, layer, c)
            assert data["env_atoms"] == list(g.env_atoms)
            assert data["truncated"] is False
            n = data["num_vertices"]
            assert [v["id"] for v in data["vertices"]] == list(range(n))
            assert len(data["edges"]) == data["num_edges"]
            assert all(0 <= e["from"] < n and 0 <= e["to"] < n for e in data["edges"])
            owners = {v["id"]: v["owner"] for v in data["vertices"]}
            # turn-based: env -> sys -> env, except the self-loops of exit sinks
            for e in data["edges"]:
                if e["from"] != e["to"]:
                    assert owners[e["from"]] != owners[e["to"]]
            initial = [v for v in data["vertices"] if v["initial"]]
            assert len(initial) == sum(1 for y in g.inside for _ in g.env_states_at(y))
            exits = {v["sys"] for v in data["vertices"] if v["exit"]}
            assert exits <= {g.name(y) for y in g.exits}
            if layer < 2:
                assert exits  # every room and floor here has a way out
            # assumptions: G F open(d) for the context's own doors
            want = [n for n, a in enumerate(("open_d1", "open_d2", "open_d3"))
                    if a in g.env_atoms]
            # as solved: a floor reads G F open(d) on observed doors
            doors = [a[len("open_"):] for a in ("open_d1", "open_d2", "open_d3") if a in g.env_atoms]
            spelled = "G F !closed_{}" if layer == 1 else "G F open_{}"
            assert data["assumptions_solved"] == [spelled.format(d) for d in doors]
            assert data["assumptions"] == want
            dot = (root / "games" / f"l{layer}_{safe_name(c)}.dot").read_text(encoding="utf-8")
            assert dot.startswith("digraph") and dot.count(" -> ") == data["num_edges"]


def test_game_arena_matches_json_sizes():
    arena, ids, _ = C.game_arena(SPEC, 0, "f1.kitchen")
    assert len(ids) == len(arena.names) == 144  # 64 env letters, 64 sys, 16 exit letters


def test_index_without_dot(no_dot_tree):
    root, _ = no_dot_tree
    text = (root / "index.html").read_text(encoding="utf-8")
    assert "<svg" not in text and "dot</code> was not found" in text
    for rel in expected_files() - {"index.html"}:
        assert f'href="{rel}"' in text
    for c in ROOMS + ["f1", "f2", "building"]:
        assert f"<code>{c}</code>" in text


def test_byte_identical(no_dot_tree, tmp_path, monkeypatch):
    root, _ = no_dot_tree
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    again = tmp_path / "again"
    write_compile_output(SPEC, again)
    assert tree(again) == tree(root)
    # recompiling into a used directory gives the same tree (files hrspec did not write
    # are kept: tests/test_output.py)
    write_compile_output(SPEC, again)
    assert tree(again) == tree(root)


def test_oversized_game_not_drawn(tmp_path, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    monkeypatch.setattr(C, "MAX_DRAWN_VERTICES", 50)
    write_compile_output(SPEC, tmp_path, max_game_vertices=100)
    k = json.loads((tmp_path / "games" / "l0_f1-kitchen.json").read_text())  # 144 vertices
    assert k["truncated"] is True and k["vertices"] == []
    hall = json.loads((tmp_path / "games" / "l0_f1-hall.json").read_text())  # 84 vertices
    assert hall["truncated"] is False and hall["num_vertices"] == 84
    assert "too large to draw" in (tmp_path / "games" / "l0_f1-hall.dot").read_text()
    index = (tmp_path / "index.html").read_text(encoding="utf-8")
    assert "too large to draw" in index and "not built" in index


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot is not installed")
def test_with_dot_embeds_svg_and_is_deterministic(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    write_compile_output(SPEC, a)
    write_compile_output(SPEC, b)
    assert tree(a) == tree(b)
    text = (a / "index.html").read_text(encoding="utf-8")
    assert text.count("<svg") == 3 + 8 + 8 + 17
    assert "<?xml" not in text


def test_safe_name_injective():
    names = ["f1.hall", "f1_hall", "f1-hall", "a~b", "é", "x y", ""]
    mangled = [safe_name(n) for n in names]
    assert len(set(mangled)) == len(names)
    assert all(m and all(ch.isalnum() or ch in "_-~" for ch in m) for m in mangled)


def test_cli(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)
    out_dir = tmp_path / "out"
    assert main(["compile", "-O", str(out_dir)]) == 0
    out, _ = capsys.readouterr()
    assert out.count("\n") == 1
    assert out.startswith("robot_building: wrote 73 files")
    assert "8 task DFAs, 3 assumption DBAs, 8 local games, 17 φ·ψ automata" in out
    assert set(tree(out_dir)) == expected_files() | {".hrspec-manifest.json"}


def test_cli_bad_input(tmp_path, capsys):
    bad = tmp_path / "bad.hrs"
    bad.write_text("spec x\nworld w {\n", encoding="utf-8")
    assert main(["compile", str(bad), "-O", str(tmp_path / "o")]) == 2
    _, err = capsys.readouterr()
    assert str(bad) in err and "Traceback" not in err
    assert main(["compile", str(tmp_path / "missing.hrs"), "-O", str(tmp_path / "o")]) == 2
    blocker = tmp_path / "file"
    blocker.write_text("x")
    assert main(["compile", "-O", str(blocker)]) == 2
    _, err = capsys.readouterr()
    assert "not a directory" in err


def test_independent_of_hash_seed(no_dot_tree, tmp_path):
    import os
    import subprocess
    import sys

    root, _ = no_dot_tree
    code = ("import shutil, sys; shutil.which = lambda *a, **k: None\n"
            "from hrspec.world import load_reference_spec\n"
            "from hrspec.render.compile_page import write_compile_output\n"
            "write_compile_output(load_reference_spec(), sys.argv[1])\n")
    out = tmp_path / "seeded"
    env = dict(os.environ, PYTHONHASHSEED="12345")
    subprocess.run([sys.executable, "-c", code, str(out)], env=env, check=True, timeout=300)
    assert tree(out) == tree(root)
