"""Readable guards and DOT / HOA v1 / JSON output of symbolic automata; JSON input.

Guards print as irredundant sums of products (Minato–Morreale ISOP computed over the atoms
in sorted-name order, so the text depends only on the guard, not on the BDD variable order),
using ``! & | true false`` and atoms in formula syntax; the text re-parses with
:func:`hrspec.grammar.formula.parse_formula` to the same guard.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from typing import Any

from hrspec.automata.bdd import Guard, manager, var
from hrspec.automata.dfa import DBA, DFA, SymbolicAutomaton
from hrspec.errors import HrspecError, LimitExceededError, SpecSyntaxError
from hrspec.logic import ast as A
from hrspec.logic.ast import Op
from hrspec.logic.printer import atom_to_str

__all__ = ["guard_cubes", "guard_to_str", "to_dot", "to_hoa", "to_json", "to_json_dict",
           "from_json", "AutomatonFormatError"]


class AutomatonFormatError(HrspecError):
    """A malformed automaton file; the message names the JSON path of the problem."""


# --- guards ------------------------------------------------------------------------------


#: At most this many cubes in the cover of one guard (a sum of products can be exponential in
#: the atoms: ``G (p1 -> q1) & … & G (pn -> qn)`` needs 2^n); more raises LimitExceededError.
MAX_GUARD_CUBES = 20_000


def guard_cubes(guard: Guard, atoms: Iterable[str]) -> list[list[tuple[str, bool]]]:
    """An irredundant sum-of-products cover of ``guard``: a list of cubes, each a list of
    ``(atom, positive)`` literals, atoms in sorted order.  ``[]`` is false, ``[[]]`` true.

    Raises
    ------
    LimitExceededError
        If the cover needs more than :data:`MAX_GUARD_CUBES` cubes."""
    bdd = manager()
    order = sorted(set(atoms) | bdd.support(guard))
    # keyed by the guards themselves: the table holds every node it is keyed by (a node id
    # of a freed BDD may be reused by another one), and it is freed on return (no cycle)
    memo: dict[tuple[Guard, Guard, int], tuple[Guard, list]] = {}
    return _isop(bdd, order, memo, guard, guard, 0)[1]


def _isop(bdd: Any, order: list[str], memo: dict, lo: Guard, hi: Guard, start: int
          ) -> tuple[Guard, list]:
    """Minato–Morreale: a cover ``c`` with ``lo <= c <= hi`` and its cubes over
    ``order[start:]``."""
    if lo == bdd.false:
        return bdd.false, []
    if hi == bdd.true:
        return bdd.true, [[]]
    key = (lo, hi, start)
    hit = memo.get(key)
    if hit is not None:
        return hit
    supp = bdd.support(lo) | bdd.support(hi)
    i = start
    while order[i] not in supp:
        i += 1
    x = order[i]
    vx = var(x)
    l0, l1 = bdd.let({x: False}, lo), bdd.let({x: True}, lo)
    u0, u1 = bdd.let({x: False}, hi), bdd.let({x: True}, hi)
    c0, k0 = _isop(bdd, order, memo, l0 & ~u1, u0, i + 1)
    c1, k1 = _isop(bdd, order, memo, l1 & ~u0, u1, i + 1)
    rest_lo = (l0 & ~c0) | (l1 & ~c1)
    cs, ks = _isop(bdd, order, memo, rest_lo, u0 & u1, i + 1)
    cover = (~vx & c0) | (vx & c1) | cs
    if len(k0) + len(k1) + len(ks) > MAX_GUARD_CUBES:
        raise LimitExceededError(
            f"a guard needs more than {MAX_GUARD_CUBES:,} cubes as a sum of products (the "
            f"limit hrspec.automata.export.MAX_GUARD_CUBES); `-o stats` needs no guards")
    cubes = [[(x, False)] + c for c in k0] + [[(x, True)] + c for c in k1] + ks
    memo[key] = (cover, cubes)
    return cover, cubes


def guard_to_str(guard: Guard, atoms: Iterable[str] = ()) -> str:
    """The guard as text, e.g. ``a & !b | c``, ``true``, ``false``."""
    cubes = guard_cubes(guard, atoms)
    if not cubes:
        return "false"
    if cubes == [[]]:
        return "true"
    return " | ".join(" & ".join(("" if pos else "!") + atom_to_str(a) for a, pos in cube)
                      for cube in cubes)


class _GuardText:
    """Memoised guard printing for one automaton."""

    def __init__(self, atoms: tuple[str, ...]) -> None:
        self.atoms = atoms
        self.memo: dict[Guard, str] = {}

    def __call__(self, g: Guard) -> str:
        s = self.memo.get(g)
        if s is None:
            s = self.memo[g] = guard_to_str(g, self.atoms)
        return s


# --- DOT ---------------------------------------------------------------------------------


def _dot_escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def to_dot(aut: SymbolicAutomaton, label: str | None = None) -> str:
    """Graphviz DOT text: one edge per (source, target) with its guard, accepting states as
    double circles, an arrow into the initial state, the label (default: the automaton's)
    as graph label."""
    text = _GuardText(aut.atoms)
    title = aut.label if label is None else label
    lines = ["digraph automaton {", "  rankdir=LR;",
             f'  label="{_dot_escape(title)}";', '  labelloc="t";',
             '  node [shape=circle];', '  __start [shape=point, label=""];',
             f"  __start -> {aut.initial};"]
    for q in range(aut.num_states):
        shape = "doublecircle" if q in aut.accepting else "circle"
        lines.append(f'  {q} [shape={shape}];')
    for q, row in enumerate(aut.edges):
        for t, g in row:
            lines.append(f'  {q} -> {t} [label="{_dot_escape(text(g))}"];')
    lines.append("}")
    return "\n".join(lines) + "\n"


# --- HOA ---------------------------------------------------------------------------------


def _hoa_label(g: Guard, index: dict[str, int], atoms: tuple[str, ...]) -> str:
    cubes = guard_cubes(g, atoms)
    if not cubes:
        return "f"
    if cubes == [[]]:
        return "t"
    parts = ["&".join(("" if pos else "!") + str(index[a]) for a, pos in cube) for cube in cubes]
    return " | ".join(parts)


def _hoa_quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'


def to_hoa(aut: SymbolicAutomaton, alive: str = "alive") -> str:
    """HOA v1 text, using only the header items of the HOA v1 format (any HOA reader reads it).

    * A :class:`DBA` is written as is: state-based Büchi acceptance, ``Acceptance: 1 Inf(0)``.
    * A :class:`DFA` is written as the Büchi automaton of Spot's finite-word convention
      (``spot.from_finite``; the ``alive`` encoding of ``ltlfilt --from-ltlf``): an extra
      atomic proposition ``alive`` (renamed ``alive_``, ``alive__``… if an atom has that
      name), the last one of ``AP:``, is true on every letter of the finite word and false
      forever after.  Each DFA edge gets ``& alive``; every accepting state gets an edge
      ``!alive`` to one extra state (the last state), which loops on ``!alive`` and is the
      only Büchi state.  So the finite word ``w`` is accepted by the DFA iff ``w`` (with
      ``alive``) followed by ``{!alive}^ω`` is accepted by the HOA automaton;
      ``spot.to_finite(aut, "alive")`` recovers the DFA.  The output is deterministic but not
      complete.
    """
    atoms = aut.atoms
    if isinstance(aut, DFA):
        while alive in atoms:
            alive += "_"
        aps = atoms + (alive,)
    else:
        aps = atoms
    index = {a: i for i, a in enumerate(aps)}
    n = aut.num_states
    finite = isinstance(aut, DFA)
    total = n + 1 if finite else n
    head = ["HOA: v1"]
    if aut.label:
        head.append(f"name: {_hoa_quote(aut.label)}")
    head += [f"States: {total}", f"Start: {aut.initial}",
             f"AP: {len(aps)}" + "".join(" " + _hoa_quote(a) for a in aps),
             "acc-name: Buchi", "Acceptance: 1 Inf(0)"]
    props = "properties: trans-labels explicit-labels state-acc deterministic"
    head.append(props + ("" if finite else " complete"))
    body = ["--BODY--"]
    memo: dict[Guard, str] = {}
    for q, row in enumerate(aut.edges):
        acc = (not finite) and q in aut.accepting
        body.append(f"State: {q}" + (" {0}" if acc else ""))
        for t, g in row:
            lab = memo.get(g)
            if lab is None:
                lab = memo[g] = _hoa_label(g, index, atoms)
            if finite:
                a = str(index[alive])
                lab = a if lab == "t" else f"({lab})&{a}" if "|" in lab else f"{lab}&{a}"
            body.append(f"  [{lab}] {t}")
        if finite and q in aut.accepting:
            body.append(f"  [!{index[alive]}] {n}")
    if finite:
        body.append(f"State: {n} {{0}}")
        body.append(f"  [!{index[alive]}] {n}")
    body.append("--END--")
    return "\n".join(head + body) + "\n"


# --- JSON --------------------------------------------------------------------------------


def to_json_dict(aut: SymbolicAutomaton) -> dict[str, Any]:
    """The JSON object of docs/ltl2dba.md (``kind``, ``atoms``, ``initial``, ``states``, ``edges``)."""
    text = _GuardText(aut.atoms)
    return {
        "kind": aut.kind,
        "atoms": list(aut.atoms),
        "initial": aut.initial,
        "states": [{"id": q, "accepting": q in aut.accepting} for q in range(aut.num_states)],
        "edges": [{"from": q, "to": t, "guard": text(g)}
                  for q, row in enumerate(aut.edges) for t, g in row],
    }


def to_json(aut: SymbolicAutomaton, indent: int | None = None) -> str:
    """The automaton as JSON text (one line unless ``indent`` is given)."""
    return json.dumps(to_json_dict(aut), indent=indent)


_PROPOSITIONAL = {Op.TRUE, Op.FALSE, Op.ATOM, Op.NOT, Op.AND, Op.OR, Op.IMPLIES, Op.IFF}


def _guard_from_text(text: str, atoms: set[str], where: str) -> Guard:
    from hrspec.grammar.formula import parse_formula

    try:
        f = parse_formula(text, logic="ltlf", source=where)
    except SpecSyntaxError as exc:
        raise AutomatonFormatError(f"{where}: bad guard: {exc.message} (column {exc.column})"
                                   ) from None
    bdd = manager()

    def build(node: A.Formula, kids: tuple) -> Guard:
        op = node.op
        if op not in _PROPOSITIONAL:
            raise AutomatonFormatError(f"{where}: guard must be propositional, found "
                                       f"'{op.value}'")
        if op is Op.TRUE:
            return bdd.true
        if op is Op.FALSE:
            return bdd.false
        if op is Op.ATOM:
            if node.name not in atoms:
                raise AutomatonFormatError(f"{where}: atom {node.name!r} is not in $.atoms")
            return var(node.name)  # type: ignore[arg-type]
        if op is Op.NOT:
            return ~kids[0]
        if op is Op.AND:
            r = bdd.true
            for k in kids:
                r &= k
            return r
        if op is Op.OR:
            r = bdd.false
            for k in kids:
                r |= k
            return r
        if op is Op.IMPLIES:
            return ~kids[0] | kids[1]
        return kids[0].equiv(kids[1])

    return A.fold(f, build)


def _req(obj: Any, key: str, typ: type | tuple, where: str) -> Any:
    if not isinstance(obj, dict):
        raise AutomatonFormatError(f"{where}: expected an object")
    if key not in obj:
        raise AutomatonFormatError(f"{where}: missing key {key!r}")
    val = obj[key]
    if not isinstance(val, typ) or (typ is int and isinstance(val, bool)):
        name = typ.__name__ if isinstance(typ, type) else " or ".join(t.__name__ for t in typ)
        raise AutomatonFormatError(f"{where}.{key}: expected {name}, got {type(val).__name__}")
    return val


def from_json(data: str | dict[str, Any], source: str = "<json>") -> DFA | DBA:
    """Read an automaton written by :func:`to_json` (or by hand, same schema).

    Raises
    ------
    AutomatonFormatError
        With ``SOURCE: $.path: message`` for malformed input, overlapping or missing guards.
    """
    if isinstance(data, str):
        try:
            data = json.loads(data)
        except json.JSONDecodeError as exc:
            raise AutomatonFormatError(f"{source}:{exc.lineno}:{exc.colno}: invalid JSON: "
                                       f"{exc.msg}") from None
    root = f"{source}: $"
    kind = _req(data, "kind", str, root)
    if kind not in ("dfa", "dba"):
        raise AutomatonFormatError(f"{root}.kind: expected \"dfa\" or \"dba\", got {kind!r}")
    atoms = _req(data, "atoms", list, root)
    for i, a in enumerate(atoms):
        if not isinstance(a, str) or not a or a.startswith("#"):
            raise AutomatonFormatError(f"{root}.atoms[{i}]: expected an atom name")
    if len(set(atoms)) != len(atoms):
        raise AutomatonFormatError(f"{root}.atoms: repeated atom")
    states = _req(data, "states", list, root)
    n = len(states)
    if n == 0:
        raise AutomatonFormatError(f"{root}.states: an automaton needs at least one state")
    accepting: set[int] = set()
    seen: set[int] = set()
    for i, s in enumerate(states):
        where = f"{root}.states[{i}]"
        q = _req(s, "id", int, where)
        if not 0 <= q < n or q in seen:
            raise AutomatonFormatError(f"{where}.id: ids must be 0..{n - 1}, each once")
        seen.add(q)
        if _req(s, "accepting", bool, where):
            accepting.add(q)
    initial = _req(data, "initial", int, root)
    if not 0 <= initial < n:
        raise AutomatonFormatError(f"{root}.initial: state {initial} out of range 0..{n - 1}")
    atom_set = set(atoms)
    bdd = manager()
    rows: list[dict[int, Guard]] = [{} for _ in range(n)]
    for i, e in enumerate(_req(data, "edges", list, root)):
        where = f"{root}.edges[{i}]"
        src, dst = _req(e, "from", int, where), _req(e, "to", int, where)
        for key, q in (("from", src), ("to", dst)):
            if not 0 <= q < n:
                raise AutomatonFormatError(f"{where}.{key}: state {q} out of range 0..{n - 1}")
        g = _guard_from_text(_req(e, "guard", str, where), atom_set, f"{where}.guard")
        row = rows[src]
        taken = bdd.false
        for h in row.values():
            taken |= h
        if (taken & g) != bdd.false:
            raise AutomatonFormatError(f"{where}: guard overlaps another edge of state {src} "
                                       f"(not deterministic)")
        if g != bdd.false:
            row[dst] = row[dst] | g if dst in row else g
    for q, row in enumerate(rows):
        cover = bdd.false
        for h in row.values():
            cover |= h
        if cover != bdd.true:
            raise AutomatonFormatError(f"{root}.edges: the guards of state {q} do not cover "
                                       f"every letter (not complete)")
    cls = DFA if kind == "dfa" else DBA
    label = data.get("label", "") if isinstance(data.get("label", ""), str) else ""
    try:
        return cls(tuple(sorted(atoms)), initial, frozenset(accepting),
                   tuple(tuple(sorted(row.items())) for row in rows), label)
    except ValueError as exc:  # pragma: no cover - checked above
        raise AutomatonFormatError(f"{root}: {exc}") from None
