"""``-F FILE`` batches of ``hrspec ltlf2dfa`` / ``ltl2dba``: a bad line is reported as
``FILE:LINE: message`` and the batch goes on (as Spot's tools do), exit 2 at the end if any
line failed, results are written as they are computed and never lost to another line's
failure."""

from __future__ import annotations

import json
import os
import select
import subprocess
import sys

import pytest

from hrspec.cli import main

BATCH = (
    "F a\n"           # 1: fine in both logics
    "G (b &\n"        # 2: syntax error at column 7 (end of input)
    "\n"
    "# a comment\n"
    "F G p\n"         # 5: no DBA (ltl2dba); fine for ltlf2dfa
    "G F c\n"         # 6: fine in both
)


def _lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line]


def test_ltl2dba_batch_goes_on_past_bad_lines(tmp_path, capsys):
    src = tmp_path / "batch.ltl"
    src.write_text(BATCH)
    assert main(["ltl2dba", "-F", str(src), "--stats"]) == 2
    out, err = capsys.readouterr()
    got = _lines(out)
    assert [line.split(":")[1] for line in got] == ["1", "6"]
    assert all(line.startswith(f"{src}:") and "states=" in line for line in got)
    errors = [line for line in _lines(err) if line.startswith(str(src))]
    assert errors[0].startswith(f"{src}:2:7: ")
    assert errors[1] == (f"{src}:5: F G p has no deterministic Büchi automaton: "
                         "it is a persistence property")
    assert len(errors) == 2 and "Traceback" not in err


def test_ltlf2dfa_json_lines_keep_the_good_results(tmp_path, capsys):
    src = tmp_path / "batch.ltlf"
    src.write_text(BATCH)
    dest = tmp_path / "out.jsonl"
    dest.write_text("old content\n")
    assert main(["ltlf2dfa", "-F", str(src), "--json", "-O", str(dest)]) == 2
    out, err = capsys.readouterr()
    assert out == ""
    records = [json.loads(line) for line in dest.read_text().splitlines()]
    assert [r["atoms"] for r in records] == [["a"], ["p"], ["c"]]
    assert err.startswith(f"{src}:2:7: ")
    assert sorted(os.listdir(tmp_path)) == ["batch.ltlf", "out.jsonl"]


def test_limits_per_line(tmp_path, capsys):
    src = tmp_path / "limits.ltlf"
    src.write_text("a\nF a & F b & F c\nb\n")
    assert main(["ltlf2dfa", "-F", str(src), "--stats", "--max-states", "3"]) == 2
    out, err = capsys.readouterr()
    assert [line.split(":")[1] for line in _lines(out)] == ["1", "3"]
    assert err.startswith(f"{src}:2: ") and err.count("\n") == 1


def test_all_good_exits_0(tmp_path, capsys):
    src = tmp_path / "good.ltl"
    src.write_text("G F a\nG (r -> F g)\n")
    assert main(["ltl2dba", "-F", str(src), "-H"]) == 0
    out, err = capsys.readouterr()
    assert out.count("HOA: v1") == 2 and err == ""


def test_interrupted_batch_keeps_the_previous_file(tmp_path, capsys, monkeypatch):
    import hrspec.translators.ltlf2dfa as T

    src = tmp_path / "batch.ltlf"
    src.write_text("F a\nF b\nF c\n")
    dest = tmp_path / "out.dot"
    dest.write_text("previous\n")
    real = T.ltlf_to_dfa
    calls = []

    def translate(formula, **kw):
        calls.append(formula)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(formula, **kw)

    monkeypatch.setattr(T, "ltlf_to_dfa", translate)
    assert main(["ltlf2dfa", "-F", str(src), "-O", str(dest)]) == 130
    _, err = capsys.readouterr()
    assert err == "hrspec ltlf2dfa: interrupted\n"
    assert dest.read_text() == "previous\n"
    assert sorted(os.listdir(tmp_path)) == ["batch.ltlf", "out.dot"]


def _readline(stream, timeout: float) -> bytes:
    ready, _, _ = select.select([stream], [], [], timeout)
    assert ready, f"no output line within {timeout} s"
    return stream.readline()


@pytest.mark.skipif(sys.platform == "win32", reason="select on pipes")
def test_results_come_as_lines_do(tmp_path):
    """With ``-F -`` each result is printed before the next line is even read."""
    proc = subprocess.Popen([sys.executable, "-m", "hrspec", "ltl2dba", "-F", "-",
                             "--stats"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, cwd=tmp_path)
    try:
        proc.stdin.write(b"G F a\n")
        proc.stdin.flush()
        first = _readline(proc.stdout, 60)
        assert first.startswith(b"<stdin>:1: atoms=1 states=2")
        proc.stdin.write(b"F G b\n")  # a failure on stderr, and the batch goes on
        proc.stdin.write(b"G F c\n")
        proc.stdin.flush()
        second = _readline(proc.stdout, 60)
        assert second.startswith(b"<stdin>:3: atoms=1")
        assert proc.poll() is None  # still waiting for more input
        proc.stdin.close()
        rest, err = proc.stdout.read(), proc.stderr.read()
        proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert rest == b"" and proc.returncode == 2
    assert err.decode().startswith("<stdin>:2: F G b has no deterministic")
    assert os.listdir(tmp_path) == []  # nothing left behind
