"""Messages in the user's terms.

The controller and the solver explain themselves over the encodings of the local games:
mangled atoms (``at_f1_hall``, ``open_d1``), the floor layer's observed doors
(``closed_d1``), context atoms (``"ctx:f2"``), vertex names (``env(closed_d2|f1.hall)``) and
automaton labels (``(F holding_bottle) · F (last & "ctx:f2") [whole]``, ``G F !closed_d1``).
:class:`Wording` rewrites such a sentence for the spec it came from: tasks and assumptions as
the user wrote them with their ``file:line``, places and doors by their names, door states in
words.
"""

from __future__ import annotations

import re

from hrspec.logic import ast as A
from hrspec.logic.printer import to_str
from hrspec.world import TOP_LAYER, LoadedSpec, at_atom, closed_atom, holding_atom, open_atom

__all__ = ["Wording", "user_atoms"]

_VERTEX = r"(?:(?:env|sys)\([^|()]*\|[^()]*\)|[A-Za-z]+#\d+\([^()]*\))"
_VERTEX_PARTS = re.compile(r"(env|sys)\(([^|()]*)\|([^()]*)\)")
_STEP_VERTEX = re.compile(r"[A-Za-z]+#\d+\(([^()]*)\)")  # an intermediate vertex at a state
_CHOOSING = re.compile(r" \(choosing (?:[^()]|\([^()]*\))*\)")
_CYCLE = re.compile(rf"repeat the cycle ({_VERTEX}(?: -> {_VERTEX})*) forever")
_POSE = re.compile(r"(?P<room>[^@+]+)@(?P<row>\d+),(?P<col>\d+)(?P<held>(?:\+[^+]+)*)\Z")
_TASK_LABEL = re.compile(r'the task \((?P<task>.*?)\) · (?:G "ctx:[^"]*"|F \(last & "ctx:(?P<to>[^"]*)"\))'
                         r"(?: \[(?P<sem>whole|prefix)\])?")
_ASSUMPTION_LABEL = re.compile(r"the assumption (?P<label>.+?)"
                               r"(?=, so |, and the system| cannot be satisfied|\Z)")
_TASK_OF = re.compile(r"\bthe task of ([A-Za-z_][A-Za-z0-9_.]*[A-Za-z0-9_])")
_POSE_TEXT = re.compile(r"\b([A-Za-z_][A-Za-z0-9_]*):(\d+),(\d+)((?:\+[A-Za-z_][A-Za-z0-9_]*)*)")
_WORD = re.compile(r"!?[A-Za-z_][A-Za-z0-9_]*")
_QUOTED = re.compile(r'"((?:at|open|holding)\([^"()]*\))"')


def user_atoms(spec: LoadedSpec) -> dict[str, str]:
    """Each internal atom of ``spec``'s world → its spelling in the DSL (``at_f1_hall`` →
    ``at(hall)``, or ``at(f1.hall)`` when another floor has a ``hall``; ``closed_d1`` →
    ``!open(d1)``)."""
    world = spec.world
    shorts: dict[str, int] = {}
    for q in world.rooms:
        shorts[q.split(".", 1)[1]] = shorts.get(q.split(".", 1)[1], 0) + 1
    out = {at_atom(f.name): f"at({f.name})" for f in world.floors}
    for q in world.rooms:
        short = q.split(".", 1)[1]
        out[at_atom(q)] = f"at({short if shorts[short] == 1 and short not in out else q})"
    for d in world.doors:
        out[open_atom(d)] = f"open({d})"
        out[closed_atom(d)] = f"!open({d})"
    for i in world.items:
        out[holding_atom(i)] = f"holding({i})"
    return out


class Wording:
    """Rewrites the controller's and the solver's sentences about ``spec`` in its own terms."""

    def __init__(self, spec: LoadedSpec) -> None:
        self.spec = spec
        self.world = spec.world
        self.atoms = user_atoms(spec)
        self._doors = {a: d for d in self.world.doors for a in (open_atom(d), closed_atom(d))}
        self._items = {holding_atom(i): i for i in self.world.items}

    # ------------------------------------------------------------------ pieces
    def where(self, line: int) -> str:
        """``spec.hrs:12`` (``line 12`` when the spec has no file name)."""
        source = self.spec.spec.source
        return f"{source}:{line}" if source and not source.startswith("<") else f"line {line}"

    def context_name(self, layer: int, context: object) -> str:
        """The context as the spec names it (the top layer's is the world's name)."""
        return self.world.name if layer >= TOP_LAYER or context is None else str(context)

    def task(self, context: str) -> str:
        """``the task `F at(storage)` of f2 (spec.hrs:52)``, or ``the task `true` of f2 (it
        has none)``."""
        for t in self.spec.tasks:
            if t.context == context:
                return f"the task `{t.text}` of {context} ({self.where(t.line)})"
        return f"the task `true` of {context} (it has none)"

    def formula(self, f: A.Formula) -> str:
        """``f`` (over internal atoms) printed with the DSL's atoms."""
        def fn(node: A.Formula, args: tuple[A.Formula, ...]) -> A.Formula:
            if node.op is A.Op.ATOM:
                name = node.name or ""
                if name in self._doors and name.startswith("closed_"):
                    return A.not_(A.atom(f"open({self._doors[name]})"))
                return A.atom(self.atoms.get(name, name))
            if node.op is A.Op.NOT and args[0].op is A.Op.NOT:  # !closed_d is open(d)
                return args[0].args[0]
            return A.make(node.op, args, node.name)

        return _QUOTED.sub(r"\1", to_str(A.fold(f, fn)))

    def assumptions(self, layer: int, context: str) -> str:
        """The ``assume`` lines the local game of ``context`` reads, with their doors and
        places: ```forall d in doors: G F open(d)` for d1, d2 (spec.hrs:44)``; empty when
        it reads none."""
        from hrspec.controller.assumptions import assumption_text
        from hrspec.world import local_game

        local = set(local_game(self.world, layer, context).env_atoms)
        parts = []
        for a in self.spec.assumptions:
            own = [c for c in a.conjuncts if A.atoms_of(c) <= local]
            if not own:
                continue
            text = assumption_text(self.spec, a.line, a.column, a.text)
            doors = sorted({self._doors[x] for c in own for x in A.atoms_of(c) if x in self._doors})
            scope = (f" for {', '.join(doors)}" if text.startswith("forall") and doors
                     and len(own) < len(a.conjuncts) else "")
            parts.append(f"`{text}`{scope} ({self.where(a.line)})")
        return " and ".join(parts)

    def vertex(self, layer: int, context: str, x_text: str, y_text: str, *,
               waiting: bool = True) -> str:
        """A local-game vertex ``env(x|y)`` in words: ``f1.hall (d2 closed, robot waiting)``
        (without ``waiting``, never the note ``robot waiting``)."""
        from hrspec.world import local_game

        place, *extra = re.split(r"[;,] ", y_text)  # the state, then "stayed", automaton notes
        waiting = waiting and "stayed" in extra
        held: list[str] = []
        m = _POSE.match(place)
        if m:
            place = f"{m['room']}@{m['row']},{m['col']}"
            held = [h for h in m["held"].split("+") if h]
        x = set(a for a in x_text.split(",") if a)
        notes = []
        env = local_game(self.world, layer, context).env_atoms
        for d in sorted({self._doors[a] for a in env if a in self._doors}):
            if open_atom(d) in x:
                notes.append(f"{d} open")
            elif closed_atom(d) in x or layer == 0:
                notes.append(f"{d} closed")
        held += sorted(self._items[a] for a in x if a in self._items)
        if held:
            notes.append("holding " + ", ".join(held))
        if waiting:
            notes.append("robot waiting")
        return f"{place} ({', '.join(notes)})" if notes else place

    # ------------------------------------------------------------------ sentences
    def reason(self, layer: int, context: object, text: str) -> str:
        """``text`` (a sentence about the local game of ``context`` at ``layer``) in the
        user's terms; parts it cannot map keep their text, with atoms spelled as in the DSL."""
        ctx = self.context_name(layer, context)
        text = _CHOOSING.sub("", text)
        text = self._task_labels(ctx, text)
        text = self._assumption_label(layer, ctx, text)

        def cycle(m: re.Match) -> str:
            # the players' vertices only; one stop per place and doors (waiting there or not)
            stops: list[list] = []
            for v in _VERTEX_PARTS.finditer(m.group(1)):
                key = self.vertex(layer, ctx, v.group(2), v.group(3), waiting=False)
                waiting = self.vertex(layer, ctx, v.group(2), v.group(3)) != key
                if stops and stops[-1][0] == key:
                    stops[-1][1] = stops[-1][1] or waiting
                else:
                    stops.append([key, waiting])
            if len(stops) > 1 and stops[-1][0] == stops[0][0]:
                stops[0][1] = stops[0][1] or stops.pop()[1]
            phrases = [_waiting(key) if waiting else key for key, waiting in stops]
            if len(phrases) == 1:
                return f"keep the play at {phrases[0]}"
            return f"repeat the cycle {' -> '.join(phrases + phrases[:1])}"

        text = _CYCLE.sub(lambda m: cycle(m) + " forever", text)
        text = _VERTEX_PARTS.sub(lambda v: self.vertex(layer, ctx, v.group(2), v.group(3)), text)
        text = _STEP_VERTEX.sub(lambda v: v.group(1), text)
        text = _TASK_OF.sub(lambda m: self.task(m[1]) if self._is_context(m[1]) else m[0], text)
        text = _POSE_TEXT.sub(self._pose, text)
        return self.atoms_in(text)

    def _is_context(self, name: str) -> bool:
        w = self.world
        return name == w.name or name in w.rooms or name in w.floor_names

    def _pose(self, m: re.Match) -> str:
        """A layer-0 state ``f1:1,5+bottle`` as ``f1.hall@1,5 holding bottle``."""
        from hrspec.world import Cell

        floor, row, col, held = m[1], int(m[2]), int(m[3]), m[4]
        if floor not in self.world.floor_names:
            return m[0]
        room = self.world.cell_room.get(Cell(floor, row, col))
        if room is None:
            return m[0]
        items = [h for h in held.split("+") if h]
        return f"{room}@{row},{col}" + (f" holding {', '.join(items)}" if items else "")

    def atoms_in(self, text: str) -> str:
        """``text`` with every internal atom spelled as in the DSL."""
        def word(m: re.Match) -> str:
            w = m.group(0)
            if w.startswith("!") and w[1:] in self._doors and w.startswith("!closed_"):
                return f"open({self._doors[w[1:]]})"
            bang, name = ("!", w[1:]) if w.startswith("!") else ("", w)
            return bang + self.atoms[name] if name in self.atoms else w

        return _WORD.sub(word, text)

    def _task_labels(self, ctx: str, text: str) -> str:
        """The local specification's label of ``ctx`` (``(task) · ψ [semantics]``) in words."""
        def phrase(m: re.Match) -> str:
            out = self.task(ctx)
            if m["to"]:
                out += f" and then a move into {m['to']}"
            return out + (" (read by prefix)" if m["sem"] == "prefix" else "")

        return _TASK_LABEL.sub(phrase, text)

    def _assumption_label(self, layer: int, ctx: str, text: str) -> str:
        """The local assumption automaton's label in ``text`` → the ``assume`` lines the local
        game of ``ctx`` reads."""
        words = self.assumptions(layer, ctx)
        if not words:
            return text
        return _ASSUMPTION_LABEL.sub(lambda m: "the assumption " + words, text)


def _waiting(phrase: str) -> str:
    """``phrase`` (a place, maybe with notes in parentheses) with the note ``robot waiting``."""
    if phrase.endswith(")"):
        return phrase[:-1] + ", robot waiting)"
    return phrase + " (robot waiting)"
