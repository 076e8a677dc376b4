"""What ``hrspec compile`` gives Graphviz is decided by size, never by a timer; large games are
drawn by system state; output trees are byte-identical across runs and ``PYTHONHASHSEED``.

A stand-in ``dot`` (a shell script that logs its input, waits and prints a fixed SVG) makes
these tests independent of whether Graphviz is installed and of how fast it is.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from hrspec.cli import main
from hrspec.render import compile_page as C
from hrspec.render.compile_page import write_compile_output
from hrspec.render.dot import game_summary_dot
from hrspec.world import load_reference_spec

SPEC = load_reference_spec()
NODE = re.compile(r"^\s+(\w+) \[")


def tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.fixture()
def slow_dot(tmp_path, monkeypatch):
    """A ``dot`` that takes 0.05 s per run and logs every graph it is given."""
    log = tmp_path / "dot-log"
    log.mkdir()
    script = tmp_path / "dot"
    script.write_text("#!/bin/sh\n"
                      f'f=$(mktemp "{log}/g.XXXXXX")\n'
                      'cat > "$f"\n'
                      "sleep 0.05\n"
                      "for g in $(grep '^digraph' \"$f\" | cut -c1-7); do\n"  # an SVG per graph
                      "  echo '<?xml version=\"1.0\"?>'\n"
                      "  echo '<svg xmlns=\"http://www.w3.org/2000/svg\"><g/></svg>'\n"
                      "done\n")
    script.chmod(0o755)
    monkeypatch.setattr(shutil, "which", lambda name, *a, **k: str(script) if name == "dot"
                        else None)
    return log


def graph_sizes(log: Path) -> list[tuple[int, int, str]]:
    """``(nodes, edges, first line)`` of every graph the stand-in ``dot`` received."""
    out = []
    graphs = []
    for p in sorted(log.iterdir()):  # one file per dot process, maybe several graphs each
        for text in re.split(r"^(?=digraph)", p.read_text(encoding="utf-8"), flags=re.M):
            if text:
                graphs.append(text.splitlines())
    for lines in graphs:
        nodes = sum(1 for ln in lines if NODE.match(ln) and not ln.strip().startswith(
            ("__start", "node", "edge")))
        edges = sum(1 for ln in lines if " -> " in ln and not ln.strip().startswith("__start"))
        out.append((nodes, edges, lines[0]))
    return out


def test_summary_of_a_hand_made_game():
    # plays start at A; the system may stay at A or move to the exit B
    data = {"layer": 0, "context": "r", "num_vertices": 4, "num_edges": 4, "vertices": [
        {"id": 0, "owner": "env", "env": [], "sys": "A", "initial": True, "exit": False},
        {"id": 1, "owner": "sys", "env": [], "sys": "A", "initial": False, "exit": False},
        {"id": 2, "owner": "env", "env": [], "sys": "B", "initial": False, "exit": True},
        {"id": 3, "owner": "sys", "env": [], "sys": "B", "initial": False, "exit": True}],
        "edges": [{"from": 0, "to": 1}, {"from": 1, "to": 0}, {"from": 1, "to": 2},
                  {"from": 2, "to": 3}]}
    dot, nodes, edges = game_summary_dot(data)
    assert (nodes, edges) == (2, 2)  # A -> A (stay), A -> B; env moves are not drawn
    lines = [ln.strip() for ln in dot.splitlines()]
    assert '0 [label="A", style=filled, fillcolor="#d9ead3"];' in lines
    assert '1 [label="B", style=filled, fillcolor="#f4cccc"];' in lines
    assert [ln for ln in lines if "->" in ln] == ["0 -> 0;", "0 -> 1;"]


def test_size_rule_not_timer(tmp_path, slow_dot, monkeypatch):
    # a timer of 20 ms per graph would drop every picture (the old DOT_TIMEOUT): none is dropped
    monkeypatch.setattr(C, "DOT_TIMEOUT", 0.02, raising=False)
    write_compile_output(SPEC, tmp_path / "out")
    index = (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    assert "timed out" not in index
    assert index.count("<svg") == 3 + 8 + 8 + 17 and "<?xml" not in index
    sizes = graph_sizes(slow_dot)
    assert len(sizes) == 36
    assert all(n <= C.MAX_RENDERED_VERTICES and m <= C.MAX_RENDERED_EDGES for n, m, _ in sizes)
    # the kitchen game (144 vertices, 504 edges) is drawn by system state: 20 cell states
    summaries = [s for s in sizes if s[2].startswith("digraph local_game_summary")]
    assert [(n, m) for n, m, _ in summaries] == [(20, 64)]
    assert "drawn by system state (20 states, 64 moves)" in index


def test_too_large_even_summarised(tmp_path, slow_dot, monkeypatch):
    monkeypatch.setattr(C, "MAX_RENDERED_VERTICES", 10)
    monkeypatch.setattr(C, "MAX_RENDERED_EDGES", 30)
    write_compile_output(SPEC, tmp_path / "out")
    index = (tmp_path / "out" / "index.html").read_text(encoding="utf-8")
    assert "game and its summary not drawn: 144 vertices, 504 edges" in index
    assert "at most 10 vertices and 30 edges" in index
    assert all(n <= 10 and m <= 30 for n, m, _ in graph_sizes(slow_dot))
    # the files are complete whatever is drawn
    dot = (tmp_path / "out" / "games" / "l0_f1-kitchen.dot").read_text(encoding="utf-8")
    assert dot.count(" -> ") == 504


def test_same_tree_with_a_slow_or_fast_dot(tmp_path, slow_dot):
    write_compile_output(SPEC, tmp_path / "a")
    write_compile_output(SPEC, tmp_path / "b")
    assert tree(tmp_path / "a") == tree(tmp_path / "b")


def test_progress(tmp_path, slow_dot, capsys):
    lines: list[str] = []
    write_compile_output(SPEC, tmp_path / "out", progress=lines.append)
    assert lines[:3] == ["assumption 1/3", "assumption 2/3", "assumption 3/3"]
    assert "context 1/8: layer 0 f1.kitchen" in lines
    assert lines[-2] == "drawing: 36/36 graphs"
    assert lines[-1] == "writing the output directory"
    # the command line shows progress only on a terminal
    assert main(["compile", "-O", str(tmp_path / "cli")]) == 0
    out, err = capsys.readouterr()
    assert err == "" and out.count("\n") == 1


@pytest.mark.slow  # tests/cli/test_compile.py::test_independent_of_hash_seed runs by default
def test_byte_identical_across_hash_seeds(tmp_path):
    """The real command, twice, with different hash seeds (and Graphviz if installed)."""
    env = dict(os.environ)
    procs = []
    for seed in ("1", "2"):
        env["PYTHONHASHSEED"] = seed
        procs.append(subprocess.Popen([sys.executable, "-m", "hrspec", "compile", "-O",
                                       f"out{seed}"], cwd=tmp_path, env=dict(env),
                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE))
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err.decode()
    a, b = tree(tmp_path / "out1"), tree(tmp_path / "out2")
    assert len(a) == 74 and a == b
    if shutil.which("dot"):
        assert a["index.html"].count(b"<svg") == 36


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz dot is not installed")
def test_batched_drawing_equals_one_graph_at_a_time(tmp_path):
    from hrspec.render.graphviz import render_svgs, run_dot

    write_compile_output(SPEC, tmp_path / "out")
    texts = [p.read_text(encoding="utf-8")
             for p in sorted((tmp_path / "out" / "tasks").glob("*.dot"))]
    texts += [(tmp_path / "out" / "games" / "l2_building.dot").read_text(encoding="utf-8")]
    dot = shutil.which("dot")
    alone = []
    for t in texts:
        svg = run_dot(t, dot)
        alone.append(svg[svg.find("<svg"):].strip())
    for workers in (1, 3):
        assert render_svgs(texts * 2, dot, workers=workers) == [(s, "") for s in alone * 2]


def test_a_graph_dot_refuses_is_named(tmp_path, monkeypatch):
    from hrspec.render.graphviz import render_svgs

    script = tmp_path / "dot"  # fails on any input holding "bad", else one SVG per graph
    script.write_text("#!/bin/sh\n"
                      f'f=$(mktemp "{tmp_path}/in.XXXXXX")\ncat > "$f"\n'
                      'if grep -q bad "$f"; then echo "syntax error near bad" >&2; exit 1; fi\n'
                      "for g in $(grep '^digraph' \"$f\" | cut -c1-7); do\n"
                      "  echo '<svg>ok</svg>'\n"
                      "done\n")
    script.chmod(0o755)
    texts = ["digraph a {}\n", "digraph bad {}\n", "digraph c {}\n"]
    got = render_svgs(texts, str(script), workers=2)
    assert got[0] == ("<svg>ok</svg>", "") and got[2] == ("<svg>ok</svg>", "")
    assert got[1][0] == "" and "syntax error near bad" in got[1][1]
