"""Automaton files: HOA v1 and JSON output of symbolic automata, JSON input.

Guards are written as :func:`hrspec.automata.guards.guard_to_str` prints them; a JSON file's
guards are read back with the formula grammar (:func:`guard_from_text`).
"""

from __future__ import annotations

import json
from typing import Any

from hrspec.automata.bdd import Guard, manager, var
from hrspec.automata.dfa import DBA, DFA, SymbolicAutomaton
from hrspec.automata.guards import GuardText, guard_cubes
from hrspec.errors import HrspecError, SpecSyntaxError
from hrspec.logic import ast as A
from hrspec.logic.ast import Op

__all__ = ["to_hoa", "to_json", "to_json_dict", "from_json", "guard_from_text",
           "AutomatonFormatError"]


class AutomatonFormatError(HrspecError):
    """A malformed automaton file; the message names the JSON path of the problem."""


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
    text = GuardText(aut.atoms)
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


def guard_from_text(text: str, atoms: set[str], where: str) -> Guard:
    """The guard written ``text`` (a propositional formula over ``atoms``).

    Raises
    ------
    AutomatonFormatError
        ``WHERE: message`` when the text does not parse, is not propositional or names an
        atom outside ``atoms``.
    """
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
            return var(node.name)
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
    doc: Any = data
    if isinstance(data, str):
        try:
            doc = json.loads(data)
        except json.JSONDecodeError as exc:
            raise AutomatonFormatError(f"{source}:{exc.lineno}:{exc.colno}: invalid JSON: "
                                       f"{exc.msg}") from None
    root = f"{source}: $"
    kind = _req(doc, "kind", str, root)
    if kind not in ("dfa", "dba"):
        raise AutomatonFormatError(f"{root}.kind: expected \"dfa\" or \"dba\", got {kind!r}")
    atoms = _read_atoms(doc, root)
    n, accepting = _read_states(doc, root)
    initial = _req(doc, "initial", int, root)
    if not 0 <= initial < n:
        raise AutomatonFormatError(f"{root}.initial: state {initial} out of range 0..{n - 1}")
    rows = _read_edges(doc, root, n, set(atoms))
    cls = DFA if kind == "dfa" else DBA
    label = doc.get("label", "") if isinstance(doc.get("label", ""), str) else ""
    try:
        return cls(tuple(sorted(atoms)), initial, frozenset(accepting),
                   tuple(tuple(sorted(row.items())) for row in rows), label)
    except ValueError as exc:  # pragma: no cover - checked above
        raise AutomatonFormatError(f"{root}: {exc}") from None


def _read_atoms(doc: Any, root: str) -> list[str]:
    atoms = _req(doc, "atoms", list, root)
    for i, a in enumerate(atoms):
        if not isinstance(a, str) or not a or a.startswith("#"):
            raise AutomatonFormatError(f"{root}.atoms[{i}]: expected an atom name")
    if len(set(atoms)) != len(atoms):
        raise AutomatonFormatError(f"{root}.atoms: repeated atom")
    return atoms


def _read_states(doc: Any, root: str) -> tuple[int, set[int]]:
    """The number of states and the accepting ones."""
    states = _req(doc, "states", list, root)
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
    return n, accepting


def _read_edges(doc: Any, root: str, n: int, atoms: set[str]) -> list[dict[int, Guard]]:
    """Per state, its targets with their guards; deterministic and complete."""
    bdd = manager()
    rows: list[dict[int, Guard]] = [{} for _ in range(n)]
    for i, e in enumerate(_req(doc, "edges", list, root)):
        where = f"{root}.edges[{i}]"
        src, dst = _req(e, "from", int, where), _req(e, "to", int, where)
        for key, q in (("from", src), ("to", dst)):
            if not 0 <= q < n:
                raise AutomatonFormatError(f"{where}.{key}: state {q} out of range 0..{n - 1}")
        g = guard_from_text(_req(e, "guard", str, where), atoms, f"{where}.guard")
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
    return rows
