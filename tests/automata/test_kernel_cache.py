"""Whether numba's cache holds the diagram kernels for the current source: read from the
cache index files (what numba itself compares: the source's SHA-256 from numba 0.68 on,
its time before), on fake index files."""

from __future__ import annotations

import hashlib
import os
import pickle
import sys

from hrspec.automata import diagram as D

TAG = f"py{sys.version_info.major}{sys.version_info.minor}"


def _index(folder, name: str, stamp: object, line: int = 100) -> os.PathLike:
    """A cache index as numba writes it: its version, then the stamp and the overloads."""
    path = folder / f"diagram_jit.{name}-{line}.{TAG}.nbi"
    path.write_bytes(pickle.dumps("0.68.1") + pickle.dumps((stamp, {})))
    return path


def _older(path, than) -> None:
    t = os.stat(than).st_mtime - 100
    os.utime(path, (t, t))


def test_an_index_with_the_source_hash_counts_even_when_older(tmp_path):
    src = tmp_path / "diagram_jit.py"
    src.write_text("def f():\n    return 1\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    digest = hashlib.sha256(src.read_bytes()).digest()
    for name in ("_product", "_minimize"):
        _older(_index(cache, name, digest), src)
    assert D._cached_for(src, "_product") and D._cached_for(src, "_minimize")


def test_an_older_index_of_another_source_does_not_count(tmp_path):
    src = tmp_path / "diagram_jit.py"
    src.write_text("def f():\n    return 1\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    old = hashlib.sha256(b"def f():\n    return 2\n").digest()
    _older(_index(cache, "_product", old), src)
    assert not D._cached_for(src, "_product")
    assert not D._cached_for(src, "_minimize")  # no index at all


def test_a_newer_index_counts_as_with_older_numba(tmp_path):
    src = tmp_path / "diagram_jit.py"
    src.write_text("def f():\n    return 1\n")
    cache = tmp_path / "__pycache__"
    cache.mkdir()
    st = os.stat(src)
    _index(cache, "_minimize", (st.st_mtime, st.st_size))  # written after the source
    assert D._cached_for(src, "_minimize")
