"""Output that is never half-written and never destroys the user's files.

``hrspec compile -O DIR`` keeps a manifest of what it wrote and deletes nothing else, refuses
foreign non-empty directories (without ``--force``) and symbolic links, and swaps a tree built
beside DIR into place; every other output file is written to a temporary file and renamed;
write errors are one line with exit status 2; SIGINT/SIGTERM give one line and 130/143.
"""

from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

import hrspec.output as output
from hrspec.cli import main
from hrspec.render import compile_page as C

MANIFEST = ".hrspec-manifest.json"


@pytest.fixture(autouse=True)
def no_dot(monkeypatch):
    """Graphviz hidden: these tests are about files, not pictures (and stay fast)."""
    monkeypatch.setattr(shutil, "which", lambda *a, **k: None)


def tree(root: Path) -> dict[str, bytes]:
    return {p.relative_to(root).as_posix(): p.read_bytes()
            for p in sorted(root.rglob("*")) if p.is_file() and not p.is_symlink()}


def leftovers(parent: Path) -> list[str]:
    """Staging or temporary entries hrspec may have left in ``parent``."""
    return sorted(p.name for p in parent.iterdir() if p.name != MANIFEST and
                  (".hrspec-" in p.name or p.name.endswith(".tmp")))


def compile_cli(capsys, *argv: str) -> tuple[int, str, str]:
    status = main(["compile", *argv])
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """A compiled tree of the bundled spec (Graphviz hidden)."""
    mp = pytest.MonkeyPatch()
    mp.setattr(shutil, "which", lambda *a, **k: None)
    try:
        root = tmp_path_factory.mktemp("ref") / "out"
        assert main(["compile", "-O", str(root)]) == 0
    finally:
        mp.undo()
    return tree(root)


# --------------------------------------------------------------------------- compile -O DIR


def test_manifest_lists_exactly_the_written_files(tmp_path, capsys, reference):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    data = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    assert sorted(data["files"]) == sorted(set(reference) - {MANIFEST})
    assert "index.html" in data["files"] and len(data["files"]) == 73


def test_foreign_non_empty_directory_is_refused(tmp_path, capsys):
    out = tmp_path / "mine"
    (out / "games").mkdir(parents=True)
    (out / "games" / "notes.json").write_text("my notes")
    (out / "todo.txt").write_text("todo")
    before = tree(out)
    status, stdout, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and stdout == ""
    assert err.count("\n") == 1 and "Traceback" not in err
    assert str(out) in err and MANIFEST in err and "--force" in err
    assert tree(out) == before and sorted(p.name for p in out.iterdir()) == ["games", "todo.txt"]
    assert leftovers(tmp_path) == []


def test_force_writes_and_keeps_the_users_files(tmp_path, capsys, reference):
    out = tmp_path / "mine"
    (out / "games").mkdir(parents=True)
    (out / "games" / "notes.json").write_text("my notes")
    (out / "empty").mkdir()
    (out / "index.html").write_text("the user's page")  # --force: replaced by the new one
    assert compile_cli(capsys, "-O", str(out), "--force")[0] == 0
    got = tree(out)
    assert got.pop("games/notes.json") == b"my notes"
    assert got == reference
    assert (out / "empty").is_dir()
    assert leftovers(tmp_path) == []


def test_recompile_keeps_user_files_and_drops_only_stale_own_files(tmp_path, capsys, reference):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    # the user's own files, among and beside hrspec's
    (out / "games" / "mine.json").write_text('{"mine": true}')
    (out / "tasks" / "mine.dot").write_text("digraph mine {}")
    (out / "notes").mkdir()
    (out / "notes" / "a.txt").write_text("a")
    # a file an earlier compile wrote (listed in its manifest) that this one does not write
    (out / "games" / "l9_old.json").write_text("{}")
    data = json.loads((out / MANIFEST).read_text())
    data["files"].append("games/l9_old.json")
    (out / MANIFEST).write_text(json.dumps(data))
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    got = tree(out)
    assert got.pop("games/mine.json") == b'{"mine": true}'
    assert got.pop("tasks/mine.dot") == b"digraph mine {}"
    assert got.pop("notes/a.txt") == b"a"
    assert "games/l9_old.json" not in got
    assert got == reference
    assert leftovers(tmp_path) == []


def test_user_file_with_an_output_name_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    data = json.loads((out / MANIFEST).read_text())
    data["files"].remove("tasks/f1-hall.json")  # now the user's file, as far as hrspec knows
    (out / MANIFEST).write_text(json.dumps(data))
    (out / "tasks" / "f1-hall.json").write_text("the user's")
    before = tree(out)
    status, _, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and "tasks/f1-hall.json" in err and "--force" in err
    assert tree(out) == before


@pytest.mark.parametrize("where", ["index.html", "games", "tasks/f1-hall.dot"])
def test_symlinks_inside_the_directory_are_refused(tmp_path, capsys, where):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "precious.json").write_text("precious")
    (outside / "precious.html").write_text("precious page")
    link = out / where
    if link.is_dir():
        shutil.rmtree(link)
        link.symlink_to(outside, target_is_directory=True)
    else:
        link.unlink()
        link.symlink_to(outside / "precious.html")
    before = tree(out)
    status, _, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and "symbolic link" in err and where in err
    assert err.count("\n") == 1
    assert link.is_symlink() and tree(out) == before
    assert tree(outside) == {"precious.json": b"precious", "precious.html": b"precious page"}


def test_symlinked_output_directory_is_refused(tmp_path, capsys):
    real = tmp_path / "real"
    real.mkdir()
    (real / "keep.txt").write_text("keep")
    link = tmp_path / "link"
    link.symlink_to(real, target_is_directory=True)
    status, _, err = compile_cli(capsys, "-O", str(link))
    assert status == 2 and "symbolic link" in err
    assert tree(real) == {"keep.txt": b"keep"} and link.is_symlink()


def test_interrupted_compile_leaves_the_old_tree(tmp_path, capsys, monkeypatch, reference):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    (out / "mine.txt").write_text("mine")
    before = tree(out)
    calls = []

    def interrupt(*a, **k):
        calls.append(1)
        raise KeyboardInterrupt

    monkeypatch.setattr(C, "_index_html", interrupt)  # after every other file is staged
    status, stdout, err = compile_cli(capsys, "-O", str(out))
    assert calls and status == 130 and stdout == ""
    assert err == "hrspec compile: interrupted\n"
    assert tree(out) == before
    assert leftovers(tmp_path) == [] and leftovers(out) == []


def test_failed_swap_restores_the_old_tree(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    before = tree(out)
    real_rename = os.rename
    seen = []

    def rename(src, dst):  # the second rename (staging -> DIR) fails
        seen.append((src, dst))
        if len(seen) == 2:
            raise OSError(errno.EIO, "Input/output error")
        return real_rename(src, dst)

    monkeypatch.setattr(output.os, "rename", rename)
    status, _, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and "Input/output error" in err and err.count("\n") == 1
    assert tree(out) == before
    assert leftovers(tmp_path) == []


def test_failed_first_rename_leaves_nothing_behind(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    before = tree(out)

    def busy(src, dst):
        raise OSError(errno.EBUSY, "Device or resource busy")

    monkeypatch.setattr(output.os, "rename", busy)
    status, _, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and "Device or resource busy" in err
    assert tree(out) == before and leftovers(tmp_path) == []


def test_full_disk_during_compile(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    before = tree(out)
    count = []

    def fsync(fd):
        count.append(fd)
        if len(count) > 10:
            raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(output.os, "fsync", fsync)
    status, _, err = compile_cli(capsys, "-O", str(out))
    assert status == 2 and err.count("\n") == 1
    assert "No space left on device" in err and str(out) in err
    assert tree(out) == before and leftovers(tmp_path) == []


def test_compile_into_a_path_below_a_file(tmp_path, capsys):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    status, _, err = compile_cli(capsys, "-O", str(blocker / "sub"))
    assert status == 2 and err.count("\n") == 1 and "Not a directory" in err
    assert blocker.read_text() == "x"


def test_compile_dot_inside_the_tree(tmp_path, capsys, monkeypatch, reference):
    """``-O .`` from inside an earlier output tree updates it in place (the directory the
    shell is in is never renamed away)."""
    out = tmp_path / "out"
    assert compile_cli(capsys, "-O", str(out))[0] == 0
    (out / "mine.txt").write_text("mine")
    inode = out.stat().st_ino
    monkeypatch.chdir(out)
    assert compile_cli(capsys, "-O", ".")[0] == 0
    got = tree(out)
    assert got.pop("mine.txt") == b"mine" and got == reference
    assert out.stat().st_ino == inode and leftovers(out) == []


# --------------------------------------------------------------------------- single files


def _commands(tmp: Path, target: str) -> list[list[str]]:
    return [
        ["run", "--steps", "5", "--trace", target],
        ["run", "--steps", "5", "--svg", target],
        ["run", "--steps", "5", "--html", target],
        ["generate", "building", "--floors", "1", "--rooms", "2", "--cells", "2", "-O", target],
        ["ltlf2dfa", "-f", "F a", "-O", target],
        ["ltl2dba", "-f", "G F a", "-H", "-O", target],
    ]


@pytest.mark.parametrize("n", range(6))
def test_write_errors_are_one_line_exit_2(tmp_path, capsys, n):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    for target, reason in [("/dev/full", "No space left on device"),
                           (str(blocker / "out"), "Not a directory"),
                           (str(tmp_path / "missing" / "out"), "No such file or directory"),
                           (str(tmp_path), "is a directory")]:
        argv = _commands(tmp_path, target)[n]
        status = main(argv)
        _, err = capsys.readouterr()
        assert status == 2, (argv, err)
        assert err.count("\n") == 1 and "Traceback" not in err, err
        assert target in err and reason in err, err
    assert blocker.read_text() == "x" and sorted(os.listdir(tmp_path)) == ["file"]


@pytest.mark.parametrize("n", range(6))
def test_a_previous_good_file_is_never_truncated(tmp_path, capsys, monkeypatch, n):
    good = tmp_path / "good.out"
    good.write_text("previous good content\n")
    argv = _commands(tmp_path, str(good))[n]

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(output.os, "fsync", full)
    assert main(argv) == 2
    _, err = capsys.readouterr()
    assert err == f"{good}: cannot write: No space left on device\n"
    assert good.read_text() == "previous good content\n"
    assert sorted(os.listdir(tmp_path)) == ["good.out"]
    monkeypatch.undo()
    # and a good write replaces it whole, keeping its mode (run: 5 steps end RUNNING, status 4)
    assert main(argv) == (4 if argv[0] == "run" else 0)
    capsys.readouterr()
    assert good.read_text() != "previous good content\n"
    assert sorted(os.listdir(tmp_path)) == ["good.out"]


def test_read_only_directory(tmp_path, capsys, monkeypatch):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o555)
    try:
        probe = ro / "probe"
        try:
            probe.write_text("")
            probe.unlink()
            writable = True  # root ignores the mode: simulate the read-only file system
        except OSError:
            writable = False
        if writable:
            def refuse(*a, **k):
                raise OSError(errno.EROFS, "Read-only file system")
            monkeypatch.setattr(output.tempfile, "mkstemp", refuse)
            monkeypatch.setattr(output.tempfile, "mkdtemp", refuse)
        for argv in (["ltlf2dfa", "-f", "F a", "-O", str(ro / "a.dot")],
                     ["run", "--steps", "3", "--trace", str(ro / "t.json")],
                     ["compile", "-O", str(ro / "out")]):
            assert main(argv) == 2
            _, err = capsys.readouterr()
            assert err.count("\n") == 1 and "Traceback" not in err
            assert ("Read-only file system" in err or "Permission denied" in err), err
        assert os.listdir(ro) == []
    finally:
        ro.chmod(0o755)


def test_symlinked_output_file_is_refused(tmp_path, capsys):
    target = tmp_path / "target.txt"
    target.write_text("keep")
    link = tmp_path / "link.dot"
    link.symlink_to(target)
    assert main(["ltlf2dfa", "-f", "F a", "-O", str(link)]) == 2
    _, err = capsys.readouterr()
    assert "symbolic link" in err and target.read_text() == "keep" and link.is_symlink()


def test_atomic_file_keeps_the_mode(tmp_path):
    p = tmp_path / "x.txt"
    p.write_text("old")
    p.chmod(0o640)
    output.write_text(p, "new")
    assert p.read_text() == "new" and (p.stat().st_mode & 0o777) == 0o640


# --------------------------------------------------------------------------- signals


def _catches_sigterm(pid: int) -> bool:
    """Whether process ``pid`` has a SIGTERM handler installed (Linux ``/proc``)."""
    try:
        text = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    mask = next(int(line.split()[1], 16) for line in text.splitlines()
                if line.startswith("SigCgt:"))
    return bool(mask & (1 << (signal.SIGTERM - 1)))


def _spawn(argv: list[str], cwd: Path) -> subprocess.Popen:
    env = dict(os.environ, PATH=str(cwd / "empty-path"))  # no Graphviz: steady timing
    (cwd / "empty-path").mkdir(exist_ok=True)
    return subprocess.Popen([sys.executable, "-m", "hrspec", *argv], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _signal_when_ready(proc: subprocess.Popen, sig: int, delay: float) -> tuple[str, str]:
    deadline = time.monotonic() + 60
    while not _catches_sigterm(proc.pid):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.01)
    time.sleep(delay)
    assert proc.poll() is None, "finished before the signal: make the work longer"
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    return out.decode(), err.decode()


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, status, word", [(signal.SIGINT, 130, "interrupted"),
                                               (signal.SIGTERM, 143, "terminated")])
def test_signal_during_compile(tmp_path, sig, status, word):
    spec = tmp_path / "big.hrs"
    assert main(["generate", "building", "--floors", "3", "--rooms", "5", "--cells", "3",
                 "-O", str(spec)]) == 0
    out = tmp_path / "out"
    assert main(["compile", "-O", str(out)]) == 0  # an old tree to keep
    before = tree(out)
    proc = _spawn(["compile", str(spec), "-O", str(out)], tmp_path)
    stdout, err = _signal_when_ready(proc, sig, 0.2)
    assert proc.returncode == status, err
    assert err == f"hrspec compile: {word}\n" and stdout == ""
    assert tree(out) == before
    assert leftovers(tmp_path) == []


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("sig, status, word", [(signal.SIGINT, 130, "interrupted"),
                                               (signal.SIGTERM, 143, "terminated")])
def test_signal_during_run(tmp_path, sig, status, word):
    trace = tmp_path / "trace.json"
    trace.write_text("previous trace\n")
    proc = _spawn(["run", "--env", "spiteful", "--steps", "1000000", "--trace", str(trace),
                   "--html", str(tmp_path / "page.html")], tmp_path)
    stdout, err = _signal_when_ready(proc, sig, 0.3)
    assert proc.returncode == status, err
    assert err == f"hrspec run: {word}\n" and stdout == ""
    assert trace.read_text() == "previous trace\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["empty-path", "trace.json"]


def test_deferred_signals_hold_sigint_until_the_block_ends():
    steps = []
    with pytest.raises(KeyboardInterrupt):
        with output.deferred_signals():
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
            steps.append("finished the block")
    assert steps == ["finished the block"]


def test_tempfile_names_stay_in_the_destination_directory(tmp_path, monkeypatch):
    made = []
    real = tempfile.mkstemp

    def spy(*a, **k):
        made.append(k.get("dir"))
        return real(*a, **k)

    monkeypatch.setattr(output.tempfile, "mkstemp", spy)
    output.write_text(tmp_path / "x.txt", "x")
    assert made == [tmp_path]


@pytest.mark.parametrize("argv", [["ltlf2dfa", "-f", "F a"], ["compile", "-O", "out"],
                                  ["run", "--steps", "3"]])
def test_full_standard_output(tmp_path, argv):
    with open("/dev/full", "w") as full:
        res = subprocess.run([sys.executable, "-m", "hrspec", *argv], cwd=tmp_path,
                             stdout=full, stderr=subprocess.PIPE, timeout=120,
                             env=dict(os.environ, PATH=str(tmp_path)))
    err = res.stderr.decode()
    assert res.returncode == 2
    assert err == f"hrspec {argv[0]}: cannot write standard output: No space left on device\n"


def test_run_checks_its_output_paths_before_running(tmp_path, capsys, monkeypatch):
    import hrspec.controller.run as R

    monkeypatch.setattr(R, "run_mission", lambda *a, **k: pytest.fail("ran anyway"))
    for target in (tmp_path / "missing" / "t.json", tmp_path):
        assert main(["run", "--trace", str(target)]) == 2
        _, err = capsys.readouterr()
        assert err.startswith(f"{target}: ") and err.count("\n") == 1
