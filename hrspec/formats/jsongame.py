"""Small explicit games as JSON, for ``hrspec game`` (one game, one task, one assumption).

Format::

    {"vertices": [{"id": "s0", "player": "sys", "labels": ["atom", ...]}, ...],
     "edges": [["s0", "e"], ...],
     "initial": "s0",
     "task": "F g",
     "assumption": "G F so",
     "exits": ["x1"]}

* ``player`` is ``"sys"`` (the system, who is synthesised) or ``"env"``.
* ``labels`` (optional, default none) are the atoms true at the vertex.
* ``initial`` is a vertex id, or a list of ids (a history: a path of the graph whose
  last vertex is where the play continues).
* ``task`` (LTLf) holds when some non-empty prefix of the play satisfies it; the
  letters are the labels of *every* visited vertex, system and environment alike,
  starting with the initial vertex.  Bare ``X`` is an error (docs/syntax.md) unless a
  ``next_mode`` is given.
* ``objective`` (LTL), the alternative to ``task`` for an infinite-word goal such as a
  patrol ``G F r1 & G F r2``, ``G (req -> F grant)`` or ``G safe & G F goal``: it holds
  when the infinite play (the same letters, the initial vertex's first) satisfies it.  It
  must be in the recurrence class that :func:`hrspec.translators.ltl2dba.ltl_to_dba`
  translates (``hrspec game`` reports other formulas, e.g. ``F G p``).  A play that ends at
  an exit satisfies it iff the automaton is in an accepting state there.  Exactly one of
  ``task`` and ``objective`` must be given.
* ``assumption`` (LTL, optional; absent, ``null`` or ``"true"`` means none) is read over
  the same letters of the infinite play.
* ``exits`` (optional) are vertices where the play ends (the local games of a hierarchy:
  docs/semantics.md, "Exits are sinks"); an exit needs no edges, and
  any edges it has are ignored.

Every other vertex needs at least one outgoing edge (add a self-loop to make a vertex
absorbing).  Errors name the file and the JSON path, e.g.
``game.json: edges[3]: unknown vertex 'q'``.  Every field is type-checked.  A file is read up
to :data:`hrspec.limits.MAX_INPUT_BYTES` (UTF-8, a byte-order mark is dropped) and may nest
arrays and objects at most :data:`hrspec.limits.MAX_JSON_DEPTH` deep.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from hrspec.errors import GameError, InputError
from hrspec.games.arena import ENVIRONMENT, SYSTEM, Arena
from hrspec.grammar.formula import NextMode, parse_formula
from hrspec.limits import MAX_JSON_DEPTH, read_input
from hrspec.logic import ast as A

__all__ = ["JsonGame", "parse_game", "load_game", "decode_json", "PLAYERS"]

PLAYERS = {"sys": SYSTEM, "env": ENVIRONMENT}
_TOP_KEYS = ("vertices", "edges", "initial", "task", "objective", "assumption", "exits")
_VERTEX_KEYS = ("id", "player", "labels")


@dataclass(frozen=True, slots=True)
class JsonGame:
    """A validated JSON game.

    Parameters
    ----------
    arena : Arena
        The arena (vertices in file order; exits get a self-loop in place of their edges).
    initial : tuple of int
        The initial history (at least one vertex; consecutive vertices are edges).
    task : Formula or None
        The LTLf task (None when the game has an ``objective`` instead).
    assumption : Formula or None
        The LTL assumption, None when there is none (``true``).
    exits : frozenset of int
        Exit vertices (the play ends there).
    source : str
        File name (or ``<game>``) used in messages.
    warnings : tuple of str
        Non-fatal problems (e.g. task atoms that no vertex carries).
    objective : Formula or None
        The LTL (infinite-word) objective, None when the game has a ``task``.
    """

    arena: Arena
    initial: tuple[int, ...]
    task: A.Formula | None
    assumption: A.Formula | None
    exits: frozenset[int]
    source: str = "<game>"
    warnings: tuple[str, ...] = ()
    objective: A.Formula | None = None

    def __post_init__(self) -> None:
        if (self.task is None) == (self.objective is None):
            raise GameError(f"{self.source}: a game has exactly one of a task and an objective")
        n = self.arena.num_vertices
        if not self.initial:
            raise GameError(f"{self.source}: initial: empty history")
        for v in (*self.initial, *self.exits):
            if not isinstance(v, int) or not 0 <= v < n:
                raise GameError(f"{self.source}: vertex index {v!r} out of range")

    @property
    def task_text(self) -> str:
        """The task, or the objective when there is no task, printed."""
        return str(self.task if self.task is not None else self.objective)

    @property
    def assumption_text(self) -> str:
        """The assumption, printed (``"true"`` when there is none)."""
        return "true" if self.assumption is None else str(self.assumption)


def _err(source: str, path: str, message: str) -> GameError:
    return GameError(f"{source}: {path}: {message}" if path else f"{source}: {message}")


def _string(value: Any, source: str, path: str, what: str) -> str:
    if not isinstance(value, str):
        raise _err(source, path, f"{what} must be a string, not {_kind(value)}")
    if not value:
        raise _err(source, path, f"{what} must not be empty")
    return value


def _show(value: Any) -> str:
    """``value`` as JSON, shortened to a readable length."""
    try:
        text = json.dumps(value)
    except (TypeError, ValueError, RecursionError):
        text = _kind(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    return {bool: "a boolean", int: "a number", float: "a number", str: "a string",
            list: "a list", dict: "an object"}.get(type(value), type(value).__name__)


def parse_game(data: Any, *, source: str = "<game>", next_mode: NextMode = None) -> JsonGame:
    """Validate decoded JSON and build a :class:`JsonGame`.

    Parameters
    ----------
    data : object
        The decoded JSON document.
    source : str
        Name used in error messages (usually the file name).
    next_mode : {"strong", "weak", None}
        How to read a bare ``X`` in the task (None: it is an error).

    Raises
    ------
    GameError
        With the JSON path of the offending value.
    SpecSyntaxError
        When a formula does not parse (position inside the formula; the source names the
        JSON field).
    """
    warnings: list[str] = []
    _check_fields(data, source, warnings)
    index, owners, labels = _read_vertices(data["vertices"], source, warnings)
    names = list(index)
    exits = _read_exits(data.get("exits", []), source, index)
    succs = _read_edges(data["edges"], source, index, exits, warnings)
    history = _read_initial(data["initial"], source, index, succs, exits)
    task, objective, assumption = _read_formulas(data, source, next_mode)
    carried = frozenset().union(*labels)
    for field_name, f in (("task", task), ("objective", objective), ("assumption", assumption)):
        if f is None:
            continue
        missing = sorted(A.atoms_of(f) - carried)
        if missing:
            warnings.append(f"{source}: {field_name}: no vertex carries "
                            f"{'atoms' if len(missing) > 1 else 'atom'} "
                            f"{', '.join(repr(m) for m in missing)} (always false)")
    arena = Arena.from_edges([(names[v], owners[v], labels[v]) for v in range(len(names))],
                             [(names[v], names[w]) for v in range(len(names)) for w in succs[v]])
    return JsonGame(arena, tuple(history), task, assumption, frozenset(exits), source, tuple(warnings),
                    objective)


def _check_fields(data: Any, source: str, warnings: list[str]) -> None:
    """The document is an object with the required fields and one of task and objective."""
    if not isinstance(data, Mapping):
        raise _err(source, "", f"the game must be a JSON object, not {_kind(data)}")
    for key in data:
        if key not in _TOP_KEYS:
            warnings.append(f"{source}: {key}: unknown field ignored (known: {', '.join(_TOP_KEYS)})")
    for key in ("vertices", "edges", "initial"):
        if key not in data:
            raise _err(source, "", f"missing field {key!r}")
    if "task" in data and "objective" in data:
        raise _err(source, "objective", "give either \"task\" (LTLf, met by a finite prefix) or "
                   "\"objective\" (LTL, met by the infinite play), not both")
    if "task" not in data and "objective" not in data:
        raise _err(source, "", "missing field 'task' (LTLf, met by a finite prefix) or "
                   "'objective' (LTL, met by the infinite play)")


def _read_vertices(verts: Any, source: str, warnings: list[str]
                   ) -> tuple[dict[str, int], list[int], list[frozenset[str]]]:
    """Vertex index by id, owners and labels, in file order."""
    if not isinstance(verts, list):
        raise _err(source, "vertices", f"must be a list, not {_kind(verts)}")
    if not verts:
        raise _err(source, "vertices", "the game needs at least one vertex")
    index: dict[str, int] = {}
    owners: list[int] = []
    labels: list[frozenset[str]] = []
    for i, item in enumerate(verts):
        path = f"vertices[{i}]"
        if not isinstance(item, Mapping):
            raise _err(source, path, f"must be an object with 'id' and 'player', not {_kind(item)}")
        for key in item:
            if key not in _VERTEX_KEYS:
                warnings.append(f"{source}: {path}.{key}: unknown field ignored")
        if "id" not in item:
            raise _err(source, path, "missing 'id'")
        vid = _string(item["id"], source, f"{path}.id", "a vertex id")
        if vid in index:
            raise _err(source, f"{path}.id", f"duplicate vertex id {vid!r} (first at vertices[{index[vid]}])")
        if "player" not in item:
            raise _err(source, path, f"vertex {vid!r}: missing 'player' (\"sys\" or \"env\")")
        player = item["player"]
        if not isinstance(player, str) or player not in PLAYERS:
            raise _err(source, f"{path}.player", f"must be \"sys\" or \"env\", not {_show(player)}")
        labs = item.get("labels", [])
        if not isinstance(labs, list):
            raise _err(source, f"{path}.labels", f"must be a list of atom names, not {_kind(labs)}")
        for j, lab in enumerate(labs):
            _string(lab, source, f"{path}.labels[{j}]", "an atom name")
        index[vid] = i
        owners.append(PLAYERS[player])
        labels.append(frozenset(labs))
    return index, owners, labels


def _read_exits(raw_exits: Any, source: str, index: dict[str, int]) -> set[int]:
    exits: set[int] = set()
    if raw_exits is None:
        raw_exits = []
    if not isinstance(raw_exits, list):
        raise _err(source, "exits", f"must be a list of vertex ids, not {_kind(raw_exits)}")
    for j, x in enumerate(raw_exits):
        xid = _string(x, source, f"exits[{j}]", "a vertex id")
        if xid not in index:
            raise _err(source, f"exits[{j}]", f"unknown vertex {xid!r}")
        exits.add(index[xid])
    return exits


def _read_edges(edges: Any, source: str, index: dict[str, int], exits: set[int],
                warnings: list[str]) -> list[list[int]]:
    """The successors of every vertex (an exit's are its self-loop)."""
    names = list(index)
    if not isinstance(edges, list):
        raise _err(source, "edges", f"must be a list of [source, target] pairs, not {_kind(edges)}")
    succs: list[list[int]] = [[] for _ in names]
    seen_edges: dict[tuple[int, int], int] = {}
    for k, e in enumerate(edges):
        path = f"edges[{k}]"
        if not isinstance(e, list) or len(e) != 2:
            raise _err(source, path, f"must be a pair [source, target], not {_show(e)}")
        a = _string(e[0], source, f"{path}[0]", "a vertex id")
        b = _string(e[1], source, f"{path}[1]", "a vertex id")
        if a not in index:
            raise _err(source, path, f"unknown vertex {a!r}")
        if b not in index:
            raise _err(source, path, f"unknown vertex {b!r} (an edge to nowhere)")
        key = (index[a], index[b])
        if key in seen_edges:
            raise _err(source, path, f"duplicate edge [{a!r}, {b!r}] (first at edges[{seen_edges[key]}])")
        seen_edges[key] = k
        succs[key[0]].append(key[1])
    for v, lst in enumerate(succs):
        if v in exits:
            if lst:
                warnings.append(f"{source}: vertices[{v}]: exit {names[v]!r}: its outgoing edges are "
                                "ignored (the play ends at an exit)")
            succs[v] = [v]
        elif not lst:
            raise _err(source, f"vertices[{v}]",
                       f"vertex {names[v]!r} is a dead end (no outgoing edge); add the self-loop "
                       f"[{json.dumps(names[v])}, {json.dumps(names[v])}] to make it absorbing, or "
                       "list it in \"exits\"")
    return succs


def _read_initial(init: Any, source: str, index: dict[str, int], succs: list[list[int]],
                  exits: set[int]) -> list[int]:
    """The initial history: a path of the graph that does not continue after an exit."""
    names = list(index)
    if isinstance(init, str):
        init_list = [init]
        paths = ["initial"]
    elif isinstance(init, list) and init:
        init_list = init
        paths = [f"initial[{j}]" for j in range(len(init))]
    else:
        raise _err(source, "initial", f"must be a vertex id or a non-empty list of ids, not {_kind(init)}")
    history: list[int] = []
    for path, vid in zip(paths, init_list):
        vid = _string(vid, source, path, "a vertex id")
        if vid not in index:
            raise _err(source, path, f"unknown vertex {vid!r}")
        v = index[vid]
        if history and v not in succs[history[-1]]:
            raise _err(source, path, f"{names[history[-1]]!r} -> {vid!r} is not an edge (the initial "
                       "history must be a path)")
        if history and history[-1] in exits:
            raise _err(source, path, f"the initial history continues after exit {names[history[-1]]!r}")
        history.append(v)
    return history


def _read_formulas(data: Mapping, source: str, next_mode: NextMode
                   ) -> tuple[A.Formula | None, A.Formula | None, A.Formula | None]:
    """The task, the objective and the assumption (None where absent; ``true`` is none)."""
    task = objective = None
    if "task" in data:
        task_text = _string(data["task"], source, "task", "the task")
        task = parse_formula(task_text, logic="ltlf", next_mode=next_mode, source=f"{source}: task")
    else:
        obj_text = _string(data["objective"], source, "objective", "the objective")
        objective = parse_formula(obj_text, logic="ltl", source=f"{source}: objective")
    assumption = None
    raw_ass = data.get("assumption")
    if raw_ass is not None:
        ass_text = _string(raw_ass, source, "assumption", "the assumption")
        assumption = parse_formula(ass_text, logic="ltl", source=f"{source}: assumption")
        if assumption == A.TRUE:
            assumption = None
    return task, objective, assumption


def load_game(path: str | os.PathLike, *, next_mode: NextMode = None) -> JsonGame:
    """Read and validate a JSON game file (see the module docstring for the format).

    Raises
    ------
    GameError
        If the file cannot be read, is not JSON, or is not a valid game.
    """
    source = os.fspath(path)
    if source == "-":
        source = "<stdin>"
    try:
        text = read_input(path, source=source)
    except InputError as exc:
        raise GameError(str(exc)) from None
    return parse_game(decode_json(text, source), source=source, next_mode=next_mode)


# Strings (escapes first), then everything but brackets, are dropped to measure the nesting.
_ESCAPE = re.compile(r"\\.", re.S)
_STRING = re.compile(r'"[^"]*"')
_NOT_BRACKET = re.compile(r"[^\[\]{}]+")
_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[\[\]{}]', re.S)


def decode_json(text: str, source: str = "<game>") -> Any:
    """The JSON document ``text``, after checking it nests at most
    :data:`hrspec.limits.MAX_JSON_DEPTH` arrays and objects deep.

    Raises
    ------
    GameError
        ``SOURCE:LINE:COL: message`` when the text is not JSON or nests too deeply.
    """
    brackets = _NOT_BRACKET.sub("", _STRING.sub("", _ESCAPE.sub("", text)))
    depth = deepest = 0
    for ch in brackets:
        depth += 1 if ch in "[{" else -1
        if depth > deepest:
            deepest = depth
            if deepest > MAX_JSON_DEPTH:
                line, col = _too_deep_at(text)
                raise GameError(f"{source}:{line}:{col}: JSON nested deeper than {MAX_JSON_DEPTH} "
                                "levels (the limit hrspec.limits.MAX_JSON_DEPTH)")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise GameError(f"{source}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    except (ValueError, RecursionError):  # an integer with more digits than Python converts
        raise GameError(f"{source}: not valid JSON: a number with too many digits") from None


def _too_deep_at(text: str) -> tuple[int, int]:
    depth = 0
    for m in _TOKEN.finditer(text):
        ch = m.group()
        if ch in "[{":
            depth += 1
            if depth > MAX_JSON_DEPTH:
                pos = m.start()
                return text.count("\n", 0, pos) + 1, pos - (text.rfind("\n", 0, pos) + 1) + 1
        elif ch in "]}":
            depth -= 1
    return 1, 1
