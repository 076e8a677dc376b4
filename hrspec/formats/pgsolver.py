"""PGSolver parity game files: reading and writing.

Format (PGSolver): an optional header ``parity N;`` (N is the largest vertex id), an
optional ``start I;`` line, then one vertex per line::

    id priority owner succ,succ,... "name";

``owner`` is 0 (even player, system) or 1 (odd player, environment); the name is
optional.  Ids need not be contiguous; they are kept for output.  The header, when given,
must name the largest id, and ``start`` a vertex of the file.  Ids and priorities are at most
:data:`hrspec.limits.MAX_PGSOLVER_INT` (2**31 - 1); a file is read up to
:data:`hrspec.limits.MAX_PGSOLVER_BYTES` (128 MiB).

:func:`parse_pgsolver` reads well-formed files in a few whole-text passes (regular
expressions and numpy); on anything it does not accept as well-formed it hands over to
:func:`parse_pgsolver_reference`, the line-by-line reader that reports the error, so both
give the same game or the same message.
"""

from __future__ import annotations

import re
from array import array
from dataclasses import dataclass

from hrspec.errors import GameError, InputError
from hrspec.games.arena import Arena
from hrspec.limits import MAX_PGSOLVER_BYTES, MAX_PGSOLVER_INT, read_input

__all__ = ["ParityGame", "parse_pgsolver", "parse_pgsolver_reference", "read_pgsolver",
           "write_pgsolver", "format_solution"]


@dataclass(frozen=True, slots=True)
class ParityGame:
    """A parity game: an arena, a priority per vertex and the file's vertex ids.

    Parameters
    ----------
    arena : Arena
        The game graph (vertex ``v`` of the arena has file id ``ids[v]``).
    priorities : array('i')
        Non-negative priority per vertex (max-parity: even is won by player 0).
    ids : tuple of int
        PGSolver id of each vertex, strictly increasing.
    """

    arena: Arena
    priorities: array
    ids: tuple[int, ...]

    def __post_init__(self) -> None:
        n = self.arena.num_vertices
        if len(self.priorities) != n or len(self.ids) != n:
            raise GameError("parity game: need one priority and one id per vertex")
        if n and min(self.priorities) < 0:
            raise GameError("parity game: priorities must be non-negative")


_LINE = re.compile(
    r'^\s*(?P<id>\S+)\s+(?P<prio>\S+)\s+(?P<owner>\S+)\s+(?P<succ>[^\s";]+)'
    r'(?:\s+"(?P<name>[^"]*)")?\s*;\s*$')
_HEADER = re.compile(r"^\s*parity\s+(?P<n>\S+)\s*;\s*$")
_START = re.compile(r"^\s*start\s+(?P<n>\S+)\s*;\s*$")


_INT_DIGITS = len(str(MAX_PGSOLVER_INT))


def _int(text: str, what: str, where: str) -> int:
    if not re.fullmatch(r"[+-]?\d+", text):
        shown = text if len(text) <= 40 else text[:40] + "..."
        raise GameError(f"{where}: {what} {shown!r} is not an integer")
    digits = text.lstrip("+-").lstrip("0")
    if len(digits) > _INT_DIGITS or abs(int(text)) > MAX_PGSOLVER_INT:
        shown = text if len(text) <= 40 else text[:40] + "..."
        if text.startswith("-"):
            raise GameError(f"{where}: {what} {shown} is negative")
        raise GameError(f"{where}: {what} {shown} is larger than {MAX_PGSOLVER_INT} (the limit "
                        "hrspec.limits.MAX_PGSOLVER_INT)")
    return int(text)


def parse_pgsolver(text: str, source: str = "<input>") -> ParityGame:
    """Parse PGSolver text.

    Parameters
    ----------
    text : str
        File contents.
    source : str
        Name used in error messages (``SOURCE:LINE: message``).

    Raises
    ------
    GameError
        As :func:`parse_pgsolver_reference` (which handles every input the fast reader
        does not accept).
    """
    from hrspec.formats.pgsolver_fast import parse_well_formed

    game = parse_well_formed(text)
    return game if game is not None else parse_pgsolver_reference(text, source)


def parse_pgsolver_reference(text: str, source: str = "<input>") -> ParityGame:
    """Parse PGSolver text line by line (the reference reader; reports every error).

    Parameters
    ----------
    text : str
        File contents.
    source : str
        Name used in error messages (``SOURCE:LINE: message``).

    Raises
    ------
    GameError
        On a malformed line, duplicate id, unknown successor, vertex without
        successors, non-integer, negative or too large (above
        :data:`hrspec.limits.MAX_PGSOLVER_INT`) id or priority, bad owner, a header that is not
        the largest id, or a ``start`` vertex that is not defined.
    """
    rows, header, start = _read_lines(text, source)
    if not rows:
        raise GameError(f"{source}: no vertices")
    if header is not None:
        _check_header(rows, header, source)
    if start is not None and start[0] not in {r[0] for r in rows}:
        raise GameError(f"{source}:{start[1]}: start vertex {start[0]} is not defined")
    return _build_game(sorted(rows, key=lambda r: r[0]), source)


#: A vertex line: id, priority, owner, successors, name, line number.
_Row = tuple[int, int, int, list[int], str | None, int]


def _read_lines(text: str, source: str
                ) -> tuple[list[_Row], tuple[int, int] | None, tuple[int, int] | None]:
    """The vertex lines, the header (largest id, line) and the start line (vertex, line)."""
    rows: list[_Row] = []
    header: tuple[int, int] | None = None
    start: tuple[int, int] | None = None
    seen: dict[int, int] = {}
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        where = f"{source}:{lineno}"
        m = _HEADER.match(line)
        if m:
            if header is not None or rows:
                raise GameError(f"{where}: 'parity' header must come first and only once")
            n = _int(m["n"], "header", where)
            if n < 0:
                raise GameError(f"{where}: header {n} is negative")
            header = (n, lineno)
            continue
        m = _START.match(line)
        if m:
            if start is not None:
                raise GameError(f"{where}: a second 'start' line (the first is line {start[1]})")
            start = (_int(m["n"], "start vertex", where), lineno)
            continue
        row = _vertex_line(line, where, lineno)
        if row[0] in seen:
            raise GameError(f"{where}: duplicate vertex id {row[0]} (first defined on line {seen[row[0]]})")
        seen[row[0]] = lineno
        rows.append(row)
    return rows, header, start


def _vertex_line(line: str, where: str, lineno: int) -> _Row:
    m = _LINE.match(line)
    if not m:
        if not line.endswith(";"):
            raise GameError(f"{where}: malformed line (missing ';'): {line!r}")
        parts = line.rstrip(";").split()
        if len(parts) == 3 and all(re.fullmatch(r"[+-]?\d+", x) for x in parts):
            raise GameError(f"{where}: vertex {int(parts[0])} has no successors")
        if len(parts) < 4:
            raise GameError(f"{where}: malformed line (expected 'id priority owner successors;'): {line!r}")
        raise GameError(f"{where}: malformed line: {line!r}")
    vid = _int(m["id"], "vertex id", where)
    if vid < 0:
        raise GameError(f"{where}: vertex id {vid} is negative")
    prio = _int(m["prio"], "priority", where)
    if prio < 0:
        raise GameError(f"{where}: priority {prio} is negative")
    own = _int(m["owner"], "owner", where)
    if own not in (0, 1):
        raise GameError(f"{where}: owner {own} must be 0 or 1")
    succ_text = m["succ"]
    if succ_text.strip(",") == "" or ",," in succ_text or succ_text.startswith(",") or succ_text.endswith(","):
        raise GameError(f"{where}: vertex {vid} has an empty successor in {succ_text!r}")
    succs = [_int(x, "successor", where) for x in succ_text.split(",")]
    return vid, prio, own, succs, m["name"], lineno


def _check_header(rows: list[_Row], header: tuple[int, int], source: str) -> None:
    largest_id, header_line = header
    for vid, _, _, _, _, lineno in rows:
        if vid > largest_id:
            raise GameError(f"{source}:{lineno}: vertex id {vid} exceeds the header's maximum id {largest_id}")
    largest = max(r[0] for r in rows)
    if largest != largest_id:
        raise GameError(f"{source}:{header_line}: the header 'parity {largest_id};' says the largest "
                        f"vertex id is {largest_id}, but it is {largest} ({len(rows)} "
                        f"{'vertex' if len(rows) == 1 else 'vertices'})")


def _build_game(rows: list[_Row], source: str) -> ParityGame:
    """The game of the vertex lines sorted by id (repeated successors dropped, names made
    unique)."""
    idx = {r[0]: i for i, r in enumerate(rows)}
    owners = bytearray(len(rows))
    prios = array("i")
    offsets = array("i", [0])
    targets = array("i")
    names: list[str] = []
    used_names: set[str] = set()
    for i, (vid, prio, own, succs, name, lineno) in enumerate(rows):
        owners[i] = own
        prios.append(prio)
        dup = set()
        for s in succs:
            j = idx.get(s)
            if j is None:
                raise GameError(f"{source}:{lineno}: vertex {vid} has successor {s}, which is not defined")
            if j in dup:
                continue
            dup.add(j)
            targets.append(j)
        offsets.append(len(targets))
        nm = str(vid) if name is None or name in used_names else name
        if nm in used_names:
            nm = f"{vid}#{i}"
        used_names.add(nm)
        names.append(nm)
    arena = Arena.from_csr(owners, offsets, targets, names)
    return ParityGame(arena, prios, tuple(r[0] for r in rows))


def read_pgsolver(path: str) -> ParityGame:
    """Read a PGSolver file (``"-"``: standard input), at most
    :data:`hrspec.limits.MAX_PGSOLVER_BYTES`; GameError if it cannot be read or parsed."""
    source = "<stdin>" if path == "-" else path
    try:
        text = read_input(path, source=source, limit=MAX_PGSOLVER_BYTES,
                          limit_name="MAX_PGSOLVER_BYTES")
    except InputError as exc:
        raise GameError(str(exc)) from None
    return parse_pgsolver(text, source)


def write_pgsolver(arena: Arena, priorities, ids=None, *, names: bool = True) -> str:
    """PGSolver text of a parity game.

    Parameters
    ----------
    arena : Arena
    priorities : sequence of int
    ids : sequence of int, optional
        File ids (default: the vertex numbers).
    names : bool
        Write the arena's vertex names as quoted labels (when they contain no '"').
    """
    n = arena.num_vertices
    ids = list(range(n)) if ids is None else list(ids)
    out = [f"parity {max(ids) if ids else -1};"]
    off, tgt = arena.succ_offsets, arena.succ_targets
    for v in range(n):
        succ = ",".join(str(ids[t]) for t in tgt[off[v]:off[v + 1]])
        line = f"{ids[v]} {priorities[v]} {arena.owner[v]} {succ}"
        nm = arena.names[v]
        if names and '"' not in nm and nm != str(ids[v]):
            line += f' "{nm}"'
        out.append(line + ";")
    return "\n".join(out) + "\n"


def format_solution(game: ParityGame, winner, strategy) -> str:
    """PGSolver solution text: ``paritysol N;`` then ``id winner strategy;`` per vertex.

    ``strategy`` is the successor's id where the winner owns the vertex and ``-``
    elsewhere.  ``winner[v]`` is 0 or 1; ``strategy[v]`` a vertex index or -1.
    """
    ids = game.ids
    own = game.arena.owner
    lines = [f"paritysol {max(ids)};"]
    for v in range(len(ids)):
        w = winner[v]
        s = strategy[v]
        st = str(ids[s]) if own[v] == w and s >= 0 else "-"
        lines.append(f"{ids[v]} {w} {st};")
    return "\n".join(lines) + "\n"
