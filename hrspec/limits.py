"""Documented size limits on every input hrspec reads, and the bounded reader.

Every limit fails fast with a :class:`hrspec.errors.HrspecError` whose message names the
limit (``hrspec.limits.NAME``), so no input can make hrspec read, parse or recurse without
bound.  The limits are far above what real inputs need (the largest benchmark formula has
198 distinct subformulas, depth 29 and 20 atoms):

=========================  ===================  ==============================================
limit                      value                applies to
=========================  ===================  ==============================================
``MAX_INPUT_BYTES``        16 MiB               every file and standard input that is read
``MAX_PGSOLVER_BYTES``     128 MiB              a PGSolver game file (≈ 3·10\\ :sup:`6` vertices)
``MAX_FORMULA_CHARS``      65,536 characters    the text of one formula
``MAX_FORMULA_DEPTH``      256 levels           operator nesting of one formula
``MAX_FORMULA_ATOMS``      512 atoms            distinct atoms of one formula
``MAX_FORMULA_SIZE``       4,096 subformulas    distinct subformulas of one formula
``MAX_JSON_DEPTH``         64 levels            ``[``/``{`` nesting of a JSON game file
``MAX_PGSOLVER_INT``       2\\ :sup:`31` − 1      vertex ids and priorities of a PGSolver file
=========================  ===================  ==============================================

>>> from hrspec.limits import MAX_FORMULA_DEPTH
>>> MAX_FORMULA_DEPTH
256
"""

from __future__ import annotations

import os
import sys
from typing import BinaryIO

from hrspec.errors import InputError

__all__ = [
    "MAX_INPUT_BYTES",
    "MAX_PGSOLVER_BYTES",
    "MAX_FORMULA_CHARS",
    "MAX_FORMULA_DEPTH",
    "MAX_FORMULA_ATOMS",
    "MAX_FORMULA_SIZE",
    "MAX_JSON_DEPTH",
    "MAX_PGSOLVER_INT",
    "read_input",
    "decode_input",
]

#: Largest input (file or standard input) read, in bytes.
MAX_INPUT_BYTES = 16 * 1024 * 1024
#: Largest PGSolver game file read, in bytes (a game of 10**6 vertices takes about 40 MB).
MAX_PGSOLVER_BYTES = 128 * 1024 * 1024
#: Longest formula text, in characters.
MAX_FORMULA_CHARS = 65_536
#: Deepest operator nesting of a formula (an atom has depth 1, ``F a`` depth 2; a chain
#: ``a & b & c`` is one level).
MAX_FORMULA_DEPTH = 256
#: Most distinct atoms in one formula.
MAX_FORMULA_ATOMS = 512
#: Most distinct subformulas in one formula.
MAX_FORMULA_SIZE = 4096
#: Deepest nesting of JSON arrays and objects in a game file.
MAX_JSON_DEPTH = 64
#: Largest vertex id and priority of a PGSolver file (a signed 32-bit integer).
MAX_PGSOLVER_INT = 2 ** 31 - 1


def _mib(n: int) -> str:
    return f"{n // (1024 * 1024)} MiB" if n % (1024 * 1024) == 0 else f"{n} bytes"


def read_input(path: str | os.PathLike, *, source: str | None = None,
               limit: int = MAX_INPUT_BYTES, limit_name: str = "MAX_INPUT_BYTES") -> str:
    """The text of a file, or of standard input for ``"-"``, read up to ``limit`` bytes.

    The bytes are decoded as UTF-8 (a leading byte-order mark is dropped) and CRLF and lone CR
    line ends become LF.  Works the same on regular files, FIFOs, devices and pipes: at most
    ``limit + 1`` bytes are ever read.

    Parameters
    ----------
    path : str or path-like
        A file name, or ``"-"`` for standard input.
    source : str, optional
        The name used in messages (default: the path, ``<stdin>`` for ``"-"``).
    limit : int
        Most bytes accepted (default :data:`MAX_INPUT_BYTES`).
    limit_name : str
        The name of that limit in ``hrspec.limits``, for the message.

    Raises
    ------
    InputError
        If the input cannot be read, is larger than ``limit`` or is not UTF-8.
    """
    name = os.fspath(path)
    stdin = name == "-"
    if source is None:
        source = "<stdin>" if stdin else name
    try:
        if stdin:
            buffer = getattr(sys.stdin, "buffer", None)
            if buffer is None:  # a text stream put in place of stdin (tests, embedding)
                text = sys.stdin.read(limit + 1)
                if len(text) > limit:
                    raise _too_large(source, limit, limit_name)
                return _clean(text)
            data = _read_bounded(buffer, limit + 1)
        else:
            if os.path.isdir(name):
                raise InputError(source, "is a directory, not a file")
            with open(name, "rb") as fh:
                data = _read_bounded(fh, limit + 1)
    except OSError as exc:
        raise InputError(source, f"cannot read {'standard input' if stdin else 'file'}: "
                                 f"{exc.strerror or exc}") from None
    if len(data) > limit:
        raise _too_large(source, limit, limit_name)
    return decode_input(data, source)


def _read_bounded(stream: BinaryIO, most: int) -> bytes:
    # A pipe or FIFO may return fewer bytes than asked before its end: read until EOF or `most`.
    chunks: list[bytes] = []
    got = 0
    while got < most:
        chunk = stream.read(min(most - got, 1 << 20))
        if not chunk:
            break
        chunks.append(chunk)
        got += len(chunk)
    return b"".join(chunks)


def decode_input(data: bytes, source: str) -> str:
    """``data`` decoded as UTF-8 (BOM dropped, line ends made LF); InputError if it is not UTF-8."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise InputError(source, f"not UTF-8 text ({exc.reason} at byte {exc.start + 1})",
                         line=line) from None
    return _clean(text)


def _clean(text: str) -> str:
    if text.startswith("\ufeff"):
        text = text[1:]
    if "\r" in text:
        text = text.replace("\r\n", "\n").replace("\r", "\n")
    return text


def _too_large(source: str, limit: int, name: str) -> InputError:
    return InputError(source, f"input larger than {_mib(limit)} (the limit hrspec.limits.{name})")
