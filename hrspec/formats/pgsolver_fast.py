"""Whole-text reader for well-formed PGSolver files (numpy and regular expressions).

:func:`parse_well_formed` accepts only files every line of which is blank, a ``parity N;``
header first, one ``start I;`` line before the vertices, or
``id priority owner succ,...[ "name"];`` with plain decimal numbers separated by spaces or
tabs, ids distinct, every successor defined, no repeated successor on a line, numbers at
most :data:`hrspec.limits.MAX_PGSOLVER_INT`, and no line break other than ``\\n``.  For
such a file it returns what :func:`hrspec.formats.pgsolver.parse_pgsolver_reference`
returns; for any other text it returns None, and the caller uses the reference reader
(which gives the error message).
"""

from __future__ import annotations

import re
from array import array

import numpy as np

from hrspec.games.arena import Arena
from hrspec.limits import MAX_PGSOLVER_INT

__all__ = ["parse_well_formed"]

_ROW = re.compile(r'^[ \t]*(\d+)[ \t]+(\d+)[ \t]+([01])[ \t]+(\d+(?:,\d+)*)'
                  r'(?:[ \t]+("[^"\n]*"))?[ \t]*;[ \t]*$', re.M)
_BLANK = re.compile(r"^[ \t]*\n", re.M)
_HEAD = re.compile(r"[ \t]*(parity|start)[ \t]+(\d{1,10})[ \t]*;[ \t]*")
# ASCII line breaks of str.splitlines other than "\n" (non-ASCII text is not read here).
_ODD = ("\r", "\x0b", "\x0c", "\x1c", "\x1d", "\x1e")
_DIGITS = len(str(MAX_PGSOLVER_INT))


def _prefix(text: str) -> tuple[int, int | None, int | None] | None:
    """End of the leading blank/header/start lines, the header and the start id."""
    pos, header, start = 0, None, None
    while pos < len(text):
        nl = text.find("\n", pos)
        end = len(text) if nl < 0 else nl
        line = text[pos:end]
        if line.strip(" \t"):
            m = _HEAD.fullmatch(line)
            if m is None:
                break
            if m[1] == "parity":
                if header is not None or start is not None:
                    return None
                header = int(m[2])
            else:
                if start is not None:
                    return None
                start = int(m[2])
        pos = end + 1
    return pos, header, start


def _ints(parts, sep: str) -> np.ndarray:
    joined = sep.join(parts)
    return np.fromstring(joined, dtype=np.int64, sep=sep) if joined else np.zeros(0, np.int64)


def _degrees(succs: tuple[str, ...]) -> tuple[np.ndarray, int]:
    """Number of comma-separated entries of each successor text, and the longest entry."""
    buf = np.frombuffer(";".join(succs).encode("ascii") + b";", dtype=np.uint8)
    comma = buf == ord(",")
    end = buf == ord(";")
    seps = np.flatnonzero(comma | end)
    longest = int(np.diff(np.r_[-1, seps]).max()) - 1
    at_end = np.cumsum(comma, dtype=np.int32)[end]
    return np.diff(np.r_[0, at_end]) + 1, longest


def _has_repeat(rows: np.ndarray, tgt: np.ndarray, degs: np.ndarray) -> bool:
    """Whether some row lists a successor twice (edges grouped by row)."""
    top = int(degs.max())
    if top <= 8:
        for k in range(1, top):
            if np.any((rows[k:] == rows[:-k]) & (tgt[k:] == tgt[:-k])):
                return True
        return False
    key = np.sort(rows * (int(tgt.max()) + 1) + tgt)
    return bool(np.any(key[1:] == key[:-1]))


def parse_well_formed(text: str):
    """The :class:`~hrspec.formats.pgsolver.ParityGame` of a well-formed file, else None."""
    from hrspec.formats.pgsolver import ParityGame

    if not text.isascii() or any(c in text for c in _ODD):
        return None
    head = _prefix(text)
    if head is None:
        return None
    pos, header, start = head
    body = text[pos:]
    cols = _columns_regex(body) if '"' in body else _columns_numpy(body)
    if cols is None:
        return None
    ids, prio, own, succ_ids, degs, quoted = cols
    n = ids.size
    if (ids.max() > MAX_PGSOLVER_INT or prio.max() > MAX_PGSOLVER_INT
            or succ_ids.max() > MAX_PGSOLVER_INT or succ_ids.size != int(degs.sum())):
        return None
    ordered = n == 1 or bool(np.all(ids[1:] > ids[:-1]))
    perm = np.arange(n) if ordered else np.argsort(ids, kind="stable")
    sids = ids if ordered else ids[perm]
    if not ordered and np.any(sids[1:] == sids[:-1]):
        return None
    if header is not None and header != int(sids[-1]):
        return None
    if start is not None and not _member(sids, np.array([start]))[0]:
        return None
    if sids[0] == 0 and sids[-1] == n - 1:  # the ids are 0 .. n-1
        tgt = succ_ids
        if tgt.max() >= n:
            return None
    else:
        tgt = np.searchsorted(sids, succ_ids)
        if np.any(tgt >= n) or np.any(sids[np.minimum(tgt, n - 1)] != succ_ids):
            return None
    if _has_repeat(np.repeat(np.arange(n), degs), tgt, degs):
        return None
    return _game(ParityGame, sids, None if ordered else perm, prio, own, degs, tgt, quoted)


def _columns_regex(body: str):
    """Columns of a body with vertex names (one regular-expression pass), or None."""
    rows = _ROW.findall(body)
    if not rows:
        return None
    tail = body[body.rfind("\n") + 1:]
    lines = body.count("\n") + (1 if tail.strip(" \t") else 0)
    if lines != len(rows) and lines - len(_BLANK.findall(body)) != len(rows):
        return None
    cid, cprio, cown, csucc, cname = zip(*rows)
    degs, longest = _degrees(csucc)
    if max(longest, len(max(cid, key=len)), len(max(cprio, key=len))) > _DIGITS:
        return None
    own = np.frombuffer("".join(cown).encode(), np.uint8) - 48
    return (_ints(cid, " "), _ints(cprio, " "), own, _ints(csucc, ","), degs,
            cname if any(cname) else None)


# Character classes of the numpy reader: digit, blank, comma, semicolon, newline, other.
_D, _S, _C, _E, _N, _X = range(6)
_CLASS = np.full(256, _X, dtype=np.uint8)
_CLASS[np.frombuffer(b"0123456789", np.uint8)] = _D
_CLASS[[ord(" "), ord("\t")]] = _S
_CLASS[ord(",")], _CLASS[ord(";")], _CLASS[ord("\n")] = _C, _E, _N
_BLANKED = bytes.maketrans(b",;", b"  ")
_HEAD7 = np.array([_D, _S, _D, _S, _D, _S, _D], dtype=np.uint8)


def _columns_numpy(body: str):
    """Columns of a body without names, checked and split by numpy, or None.

    The body is cut into runs (a run of digits, a run of blanks, or one punctuation
    character).  After dropping the blanks the format allows (at a line's start and end and
    around ``;``) and the blank lines, every line must read ``D S D S D S D (, D)* ; newline``:
    its first seven runs are ``D S D S D S D``, its last two ``; newline``, the body has three
    blank runs and one ``;`` per line, and every comma lies between two digit runs.
    """
    raw = body.encode("ascii")
    if not raw.endswith(b"\n"):
        raw += b"\n"
    buf = np.frombuffer(raw, dtype=np.uint8)
    cls = _CLASS[buf]
    if cls.max() == _X:
        return None
    new = np.empty(cls.size, dtype=bool)
    new[0] = True
    np.not_equal(cls[1:], cls[:-1], out=new[1:])
    new |= cls >= _C
    starts = np.flatnonzero(new).astype(np.int32)
    rc = cls[starts]
    digits = np.flatnonzero(rc == _D)  # a digit run is never last: the body ends in "\n"
    if digits.size and int((starts[digits + 1] - starts[digits]).max()) > _DIGITS:
        return None
    prev = np.empty_like(rc)
    prev[0], prev[1:] = _N, rc[:-1]
    nxt = np.empty_like(rc)
    nxt[-1], nxt[:-1] = _N, rc[1:]
    drop = (rc == _S) & ((prev == _N) | (prev == _E) | (nxt == _E) | (nxt == _N))
    drop |= (rc == _N) & (prev == _N)  # blank lines (their blanks are dropped too)
    if drop.any():
        keep = ~drop
        rc, starts = rc[keep], starts[keep]
        drop = (rc == _N) & np.concatenate(([True], rc[:-1] == _N))
        if drop.any():
            rc, starts = rc[~drop], starts[~drop]
    ends = np.flatnonzero(rc == _N)
    lines = ends.size
    if lines == 0 or rc[-1] != _N:
        return None
    first = np.empty_like(ends)
    first[0], first[1:] = 0, ends[:-1] + 1
    if np.any(ends - first < 8):
        return None
    for j in range(7):
        if np.any(rc[first + j] != _HEAD7[j]):
            return None
    if (np.any(rc[ends - 1] != _E) or np.count_nonzero(rc == _S) != 3 * lines
            or np.count_nonzero(rc == _E) != lines):
        return None
    comma = np.flatnonzero(rc == _C)
    if comma.size and (np.any(rc[comma - 1] != _D) or np.any(rc[comma + 1] != _D)):
        return None
    degs = (ends - first - 6) // 2
    own_at = starts[first + 4]
    own = buf[own_at] - 48
    if np.any(own > 1) or np.any(cls[own_at + 1] == _D):
        return None
    tok = np.fromstring(raw.translate(_BLANKED), dtype=np.int64, sep=" ")
    tstart = np.cumsum(degs + 3) - (degs + 3)
    rest = np.ones(tok.size, dtype=bool)
    rest[tstart] = rest[tstart + 1] = rest[tstart + 2] = False
    return tok[tstart], tok[tstart + 1], own, tok[rest], degs, None


def _member(sorted_ids: np.ndarray, xs: np.ndarray) -> np.ndarray:
    at = np.minimum(np.searchsorted(sorted_ids, xs), sorted_ids.size - 1)
    return sorted_ids[at] == xs


def _i32(a: np.ndarray) -> array:
    out = array("i")
    out.frombytes(a.astype(np.int32).tobytes())
    return out


def _game(cls, sids, perm, prio, own, degs, tgt, cname):
    """The game with rows in id order (vertex ``v`` = the ``v``-th smallest id); ``perm``
    lists the rows in that order (None: already in order)."""
    n = sids.size
    if perm is not None:
        starts = np.cumsum(degs) - degs
        d = degs[perm]
        idx = np.repeat(starts[perm] - (np.cumsum(d) - d), d) + np.arange(int(d.sum()))
        tgt, degs = tgt[idx], d
    if perm is not None:
        prio, own = prio[perm], own[perm]
        if cname is not None:
            cname = [cname[i] for i in perm.tolist()]
    sorted_ids = sids.tolist()
    names = _names(sorted_ids, cname)
    if names is None:
        return None
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(degs, out=offsets[1:])
    src = np.repeat(np.arange(n, dtype=np.int32), degs)
    m = tgt.size
    # distinct keys: sorting them orders edges by target, then by source, whatever the algorithm
    order = np.sort(tgt.astype(np.int64) * m + np.arange(m)) % m
    tgt = tgt.astype(np.int32)
    poff = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(np.bincount(tgt, minlength=n), out=poff[1:])
    arena = Arena.trusted(own.astype(np.uint8).tobytes(), _i32(offsets), _i32(tgt), names,
                          (frozenset(),) * n, pred=(_i32(poff), _i32(src[order])))
    return cls(arena, _i32(prio), tuple(sorted_ids))


def _names(ids: list[int], quoted: list[str] | None) -> tuple[str, ...] | None:
    """Vertex names as the reference reader gives them (id, or the label when unused);
    None if two would be equal (the reference reader reports that)."""
    if quoted is None:
        return tuple(map(str, ids))
    used: set[str] = set()
    out = []
    for i, (vid, q) in enumerate(zip(ids, quoted)):
        name = q[1:-1] if q else None
        nm = str(vid) if name is None or name in used else name
        if nm in used:
            nm = f"{vid}#{i}"
        used.add(nm)
        out.append(nm)
    return tuple(out) if len(used) == len(out) else None
