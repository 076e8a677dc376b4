"""Writing output that is never half-written.

Every file a command writes goes through :func:`write_text` / :func:`write_bytes`: the data is
written to a temporary file in the destination's directory, flushed to disk and renamed over
the destination (``os.replace``), so a reader sees either the previous file or the complete
new one; an interruption, a full disk or a read-only directory never truncates a previous good
file. Destinations that are not regular files (``/dev/stdout``, a FIFO) are written directly;
a destination that is a symbolic link is refused (hrspec never writes through a link).

Write failures raise :class:`OutputError` (an :class:`~hrspec.errors.HrspecError`) with a
one-line message naming the file, so the command line reports them with exit status 2.

:func:`deferred_signals` holds SIGINT and SIGTERM back while a short critical section (the
renames that swap an output tree into place) runs; :class:`Terminated` is what SIGTERM raises
once :func:`handle_termination` is installed. Graphviz is run by :mod:`hrspec.render.graphviz`.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import shutil
import stat
import tempfile
from pathlib import Path

from hrspec.errors import HrspecError
from hrspec.signals import Terminated, deferred_signals, handle_termination

__all__ = ["OutputError", "Terminated", "AtomicFile", "write_text", "write_bytes",
           "check_writable_path", "deferred_signals", "handle_termination", "OutputTree",
           "MANIFEST_NAME"]

class OutputError(HrspecError):
    """An output file or directory could not be written (the message names it)."""


def _reason(exc: OSError) -> str:
    return exc.strerror or str(exc)


def check_writable_path(path: Path | str) -> Path:
    """``path`` as a :class:`Path` if a file may be written there; :class:`OutputError` if it
    is a symbolic link or a directory, or its directory does not exist."""
    p = Path(path)
    if p.is_symlink():
        raise OutputError(f"{p}: is a symbolic link; hrspec does not write through links "
                          "(remove it or name the target)")
    if p.is_dir():
        raise OutputError(f"{p}: is a directory")
    parent = p.parent
    if not parent.is_dir():
        code = errno.ENOTDIR if parent.exists() else errno.ENOENT
        if code == errno.ENOENT and any(a.exists() and not a.is_dir() for a in parent.parents):
            code = errno.ENOTDIR
        raise OutputError(f"{p}: cannot write: {os.strerror(code)}")
    return p


class AtomicFile:
    """An output file written in pieces and renamed into place by :meth:`commit` (see the
    module docstring); :meth:`discard`, or leaving its ``with`` block by an exception, leaves
    the destination as it was. Every :meth:`write` is flushed, so a reader of a device or
    FIFO destination sees results as they come.

    Raises
    ------
    OutputError
        From the constructor if ``path`` is a symbolic link, a directory, or its directory
        cannot be written; from :meth:`write` and :meth:`commit` if the data cannot be
        written (the message names the file and the reason).
    """

    def __init__(self, path: Path | str, *, fsync: bool = True) -> None:
        self.path = check_writable_path(path)
        self.fsync = fsync
        p = self.path
        try:
            st = p.stat()
        except FileNotFoundError:
            st = None
        except OSError as exc:
            raise OutputError(f"{p}: cannot write: {_reason(exc)}") from None
        self._mode = stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~_umask()
        self._tmp: str | None = None
        try:
            if st is not None and not stat.S_ISREG(st.st_mode):
                self._fh = open(p, "wb")  # a device or FIFO: nothing to protect
            else:
                fd, self._tmp = tempfile.mkstemp(dir=p.parent, prefix=f".{p.name}.",
                                                 suffix=".tmp")
                self._fh = os.fdopen(fd, "wb")
        except OSError as exc:
            raise OutputError(f"{p}: cannot write: {_reason(exc)}") from None

    def __enter__(self) -> AtomicFile:
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()

    def _fail(self, exc: OSError) -> OutputError:
        self.discard()
        return OutputError(f"{self.path}: cannot write: {_reason(exc)}")

    def write(self, text: str) -> None:
        """Append ``text`` (UTF-8) and flush it."""
        try:
            self._fh.write(text.encode("utf-8"))
            self._fh.flush()
        except OSError as exc:
            raise self._fail(exc) from None

    def commit(self) -> None:
        """Make the written data the file's content (no-op once done or discarded)."""
        if self._fh.closed:
            return
        try:
            try:
                self._fh.flush()
                if self.fsync and self._tmp is not None:
                    os.fsync(self._fh.fileno())
            finally:
                self._fh.close()
            if self._tmp is not None:
                os.chmod(self._tmp, self._mode)
                os.replace(self._tmp, self.path)
                self._tmp = None
        except OSError as exc:
            raise self._fail(exc) from None
        except BaseException:
            self.discard()
            raise

    def discard(self) -> None:
        """Drop what was written: the destination keeps its previous content."""
        with contextlib.suppress(OSError):
            self._fh.close()
        if self._tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(self._tmp)
            self._tmp = None


def write_bytes(path: Path | str, data: bytes, *, fsync: bool = True) -> Path:
    """Write ``data`` to ``path`` atomically (see the module docstring); return the path.

    Raises
    ------
    OutputError
        If ``path`` is a symbolic link or a directory, or the data cannot be written (the
        message names the file and the reason, e.g. ``No space left on device``).
    """
    with AtomicFile(path, fsync=fsync) as fh:
        try:
            fh._fh.write(data)
        except OSError as exc:
            raise fh._fail(exc) from None
    return fh.path


def write_text(path: Path | str, text: str, *, fsync: bool = True) -> Path:
    """:func:`write_bytes` of ``text`` encoded as UTF-8."""
    return write_bytes(path, text.encode("utf-8"), fsync=fsync)


_UMASK: int | None = None


def _umask() -> int:
    global _UMASK
    if _UMASK is None:
        _UMASK = os.umask(0o022)
        os.umask(_UMASK)
    return _UMASK


# --------------------------------------------------------------------------- output trees

#: The file, in an output directory, listing what hrspec wrote there.
MANIFEST_NAME = ".hrspec-manifest.json"
_STAGING = ".hrspec-staging-"


def _inside(path: Path, root: Path) -> bool:
    try:
        path.relative_to(root)
    except ValueError:
        return False
    return True


def _fsync_dir(path: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(path, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


class OutputTree:
    """A directory of outputs rebuilt as a whole: files are written into a staging directory
    and swapped in by :meth:`commit`; an interrupted or failed build leaves the old tree as
    it was.

    The directory keeps a manifest (:data:`MANIFEST_NAME`) of the files hrspec wrote. A
    rebuild replaces those files, drops the listed files it does not write again, and keeps
    every other file and directory untouched. A non-empty directory without a manifest is
    refused unless ``force`` (then its files are kept, except those a new output replaces);
    a symbolic link anywhere inside it is always refused.

    Use as a context manager: leaving the block without :meth:`commit` discards the staging
    directory.

    Parameters
    ----------
    root : Path or str
        The output directory (created with its parents if missing).
    force : bool
        Write into a non-empty directory hrspec did not write, and over files of the same
        names.
    writer : str
        Who writes the tree (recorded in the manifest, named in messages).
    """

    def __init__(self, root: Path | str, *, force: bool = False,
                 writer: str = "hrspec compile") -> None:
        self.shown = Path(root)
        self.root = Path(os.path.abspath(root))
        self.force = force
        self.writer = writer
        self._files: list[str] = []
        self._owned: set[str] = set()
        self._user_files: list[str] = []
        self._user_dirs: list[str] = []
        self._exists = False
        self._mode: int | None = None
        self._staging: Path | None = None
        self._in_place = False
        self._inspect()

    # -- messages
    def _show(self, rel: str = "") -> str:
        return str(self.shown / rel) if rel else str(self.shown)

    def _error(self, rel: str, what: str) -> OutputError:
        return OutputError(f"{self._show(rel)}: {what}")

    # -- what is there
    def _inspect(self) -> None:
        root = self.root
        if root.is_symlink():
            raise self._error("", "is a symbolic link; hrspec does not write through links "
                                  "(name the directory it points to, or another one)")
        if root.exists() and not root.is_dir():
            raise self._error("", "exists and is not a directory")
        if not root.exists():
            return
        self._exists = True
        try:
            self._mode = stat.S_IMODE(root.stat().st_mode)
            files, dirs = self._scan()
        except OSError as exc:
            raise self._error("", f"cannot read the output directory: {_reason(exc)}") from None
        manifest = self._read_manifest() if MANIFEST_NAME in files else None
        if manifest is None and files - {MANIFEST_NAME} | dirs and not self.force:
            raise self._error("", f"is not empty and has no {MANIFEST_NAME}, so it was not "
                                  f"written by {self.writer}; choose a new or empty directory, "
                                  "or pass --force to write into it (its other files are kept)")
        self._owned = (manifest or set()) & files
        self._user_files = sorted(files - self._owned - {MANIFEST_NAME})
        self._user_dirs = sorted(dirs)

    def _scan(self) -> tuple[set[str], set[str]]:
        files: set[str] = set()
        dirs: set[str] = set()
        for top, dnames, fnames in os.walk(self.root, followlinks=False):
            base = Path(top)
            for name in sorted(dnames + fnames):
                p = base / name
                rel = p.relative_to(self.root).as_posix()
                if base == self.root and name.startswith(_STAGING):
                    continue  # left by an interrupted in-place build
                if p.is_symlink():
                    raise self._error(rel, f"is a symbolic link; {self.writer} never writes "
                                           "through or deletes via a link (remove it, or "
                                           "choose another directory)")
                if name in dnames:
                    dirs.add(rel)
                else:
                    files.add(rel)
            dnames[:] = [d for d in dnames
                         if not (base == self.root and d.startswith(_STAGING))]
        return files, dirs

    def _read_manifest(self) -> set[str] | None:
        path = self.root / MANIFEST_NAME
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            files = data["files"]
            if not isinstance(data, dict) or not isinstance(files, list) or \
                    not all(isinstance(f, str) for f in files):
                raise ValueError
        except (OSError, ValueError, KeyError, TypeError, UnicodeDecodeError):
            if self.force:
                return None
            raise self._error(MANIFEST_NAME, "is not a manifest hrspec wrote; remove it or "
                                             "pass --force") from None
        return {f for f in files if self._valid_rel(f)}

    @staticmethod
    def _valid_rel(rel: str) -> bool:
        parts = rel.split("/")
        return bool(rel) and not rel.startswith("/") and all(p not in ("", ".", "..")
                                                             for p in parts)

    # -- building
    def __enter__(self) -> OutputTree:
        self._open()
        return self

    def __exit__(self, *exc) -> None:
        self.discard()

    def _open(self) -> None:
        root = self.root
        for up in root.parents:  # mkdir would say "File exists" for a file on the way
            if up.exists() or up.is_symlink():
                if not up.is_dir():
                    raise self._error("", "cannot create the output directory: "
                                          f"{os.strerror(errno.ENOTDIR)} ({up})")
                break
        try:
            root.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise self._error("", f"cannot create the output directory: {_reason(exc)}") \
                from None
        cwd = Path(os.path.abspath(os.getcwd()))
        # the directory the shell is in, or a mount point, is updated in place (a rename
        # would leave the shell in a deleted directory, or fail)
        self._in_place = self._exists and (_inside(cwd, root) or os.path.ismount(root))
        if not self._in_place:
            try:
                self._staging = Path(tempfile.mkdtemp(dir=root.parent,
                                                      prefix=f".{root.name}.hrspec-"))
                return
            except OSError as exc:
                if not self._exists:
                    raise self._error("", f"cannot create the output directory: "
                                          f"{_reason(exc)}") from None
                self._in_place = True
        try:
            self._staging = Path(tempfile.mkdtemp(dir=root, prefix=_STAGING))
        except OSError as exc:
            raise self._error("", f"cannot write: {_reason(exc)}") from None

    def write(self, rel: str, text: str) -> Path:
        """Stage ``text`` as the file ``rel`` (a ``/``-separated path inside the tree); the
        path it will have after :meth:`commit`, as the caller named the directory."""
        if self._staging is None:
            raise RuntimeError("OutputTree.write outside its with block")
        if not self._valid_rel(rel) or rel == MANIFEST_NAME or rel in self._files:
            raise ValueError(f"bad or repeated output path {rel!r}")
        p = self._staging / rel
        try:
            p.parent.mkdir(parents=True, exist_ok=True)
            with open(p, "wb") as fh:
                fh.write(text.encode("utf-8"))
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise self._error(rel, f"cannot write: {_reason(exc)}") from None
        self._files.append(rel)
        return self.shown / rel

    def _conflicts(self) -> None:
        new = set(self._files)
        new_dirs = {"/".join(f.split("/")[:i]) for f in new for i in range(1, f.count("/") + 1)}
        for rel in self._user_files:
            if rel in new and not self.force:
                raise self._error(rel, f"exists and was not written by {self.writer}; move it "
                                       "away or pass --force to replace it")
            if rel in new_dirs:
                raise self._error(rel, f"is a file where {self.writer} writes a directory; "
                                       "move it away")
        for rel in self._user_dirs:
            if rel in new:
                raise self._error(rel, f"is a directory where {self.writer} writes a file; "
                                       "move it away")

    def _manifest_text(self) -> str:
        return json.dumps({"written_by": self.writer, "files": sorted(self._files)},
                          indent=2, ensure_ascii=False) + "\n"

    def commit(self) -> None:
        """Swap the staged files in (see the class docstring)."""
        if self._staging is None:
            raise RuntimeError("OutputTree.commit outside its with block")
        self._conflicts()
        staging = self._staging
        try:
            if self._in_place:
                self._commit_in_place(staging)
            else:
                self._commit_swap(staging)
        except OSError as exc:
            raise self._error("", f"cannot write: {_reason(exc)}") from None

    def _commit_swap(self, staging: Path) -> None:
        root = self.root
        new = set(self._files)
        # carry the user's files over (hard links: nothing is copied, the old tree stays
        # whole until the swap); a directory only hrspec's files were in is not kept
        owned_dirs = {"/".join(f.split("/")[:i]) for f in self._owned
                      for i in range(1, f.count("/") + 1)}
        for rel in self._user_files:
            if rel in new:
                continue  # --force: the new output replaces it
            src, dst = root / rel, staging / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            try:
                os.link(src, dst, follow_symlinks=False)
            except OSError:
                shutil.copy2(src, dst, follow_symlinks=False)
        for rel in self._user_dirs:
            d = staging / rel
            if not d.exists() and rel not in owned_dirs:
                d.mkdir(parents=True)  # an empty directory of the user's
            if d.exists():
                with contextlib.suppress(OSError):
                    shutil.copystat(root / rel, d, follow_symlinks=False)
        _write_plain(staging / MANIFEST_NAME, self._manifest_text())
        os.chmod(staging, self._mode if self._mode is not None else 0o777 & ~_umask())
        old = None
        with deferred_signals():
            if self._exists:
                old = Path(tempfile.mkdtemp(dir=root.parent, prefix=f".{root.name}.hrspec-old-"))
                try:
                    os.rename(root, old)
                except OSError:
                    old.rmdir()
                    raise
                try:
                    os.rename(staging, root)
                except OSError:
                    os.rename(old, root)
                    raise
            else:
                os.rename(staging, root)
            self._staging = None
        _fsync_dir(root.parent)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)

    def _commit_in_place(self, staging: Path) -> None:
        root = self.root
        with deferred_signals():
            for rel in self._files:
                dst = root / rel
                dst.parent.mkdir(parents=True, exist_ok=True)
                os.replace(staging / rel, dst)
            for rel in sorted(self._owned - set(self._files)):
                p = root / rel
                if p.is_file() and not p.is_symlink():
                    p.unlink()
                    if p.parent != root:
                        with contextlib.suppress(OSError):
                            p.parent.rmdir()  # only if now empty
            _write_plain(staging / MANIFEST_NAME, self._manifest_text())
            os.replace(staging / MANIFEST_NAME, root / MANIFEST_NAME)
        _fsync_dir(root)

    def discard(self) -> None:
        """Remove the staging directory (the tree is left as it was before)."""
        if self._staging is not None:
            shutil.rmtree(self._staging, ignore_errors=True)
            self._staging = None


def _write_plain(path: Path, text: str) -> None:
    with open(path, "wb") as fh:
        fh.write(text.encode("utf-8"))
        fh.flush()
        os.fsync(fh.fileno())
