"""The assumption monitor: did the environment of a run break the spec's assumptions?

A run's environment letters x(0..n) are only a prefix of an infinite word; an assumption
such as ``G F open(d)`` is decided by the whole word. The monitor completes the play with the
environment's own known future (:meth:`~hrspec.controller.environments.Environment.continuation`:
``spiteful`` and ``script`` always have one, ``admissible`` commits to one) and evaluates each
``assume`` line on the resulting lasso word straight from the LTL semantics
(:func:`hrspec.logic.evaluate.holds_lasso`, no automaton). A broken assumption is reported as
the user wrote it, with its file and line, the doors at fault and the step from which the
environment's behaviour broke it:

* when only the environment's behaviour from some step on is to blame (changing what some
  doors do forever after makes the assumption hold), the step from which those doors kept
  that behaviour: ``d2 stayed closed from step 4``;
* otherwise (a safety-like violation) the first step after which no continuation the monitor
  tries satisfies the assumption, with the doors whose state at that step is to blame:
  ``d1 closed at step 4``.

Conjuncts that also read the robot's atoms (``at_*``, ``holding_*``) depend on the robot's
future too. Given the robot's poses, the monitor reads them three-valued (:func:`holds_lasso3`:
the robot's atoms are unknown after the play) and reports one only when it fails whatever the
robot does next; otherwise it is left undecided (counted in
:attr:`AssumptionReport.unchecked`). Against ``random``, whose future is not committed, an
assumption is reported only when no future can mend the play (the same three-valued reading,
with the doors unknown after the play too); otherwise the report is ``ok`` with
``decided=False``.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import combinations, product
from math import gcd
from typing import Literal

from hrspec.logic import ast as A
from hrspec.logic.ast import Formula, Op
from hrspec.world import LoadedSpec, Pose, at_atom, holding_atom, open_atom

__all__ = ["AssumptionReport", "check_assumptions", "assumption_text", "holds_lasso3",
           "MAX_BLAME_SUBSETS",
           "MAX_BLAME_TRIES", "EXHAUSTIVE_ATOMS", "MAX_CANDIDATES"]

#: At most this many sets of doors are tried when looking for the doors to blame.
MAX_BLAME_SUBSETS = 64
#: Over at most this many doors, every short loop is tried as a continuation ...
EXHAUSTIVE_ATOMS = 3
#: ... up to this many loops (and as many patterns per set of blamed doors).
MAX_CANDIDATES = 100
#: At most this many evaluations when looking for the doors to blame for a liveness violation.
MAX_BLAME_TRIES = 400

Letter = frozenset[str]


@dataclass(frozen=True, slots=True)
class AssumptionReport:
    """Whether the environment kept the spec's assumptions, and if not, the first it broke.

    Parameters
    ----------
    ok : bool
        False when an assumption is broken.
    decided : bool
        Whether ``ok`` is a verdict on the environment's whole behaviour (False: its future
        is not known, or some conjuncts read the robot's atoms; ``ok`` then means "not broken
        so far").
    text : str
        The broken ``assume`` line as the user wrote it (after ``assume``).
    source : str
        The spec's file name.
    lineno, column : int
        Position of the ``assume`` keyword (1-based).
    step : int
        The step from which the environment broke it.
    doors : tuple of str
        The doors at fault (sorted).
    detail : str
        In words, e.g. ``d2 stayed closed from step 4``.
    unchecked : int
        Number of conjuncts over the robot's atoms whose value depends on what the robot does
        next (or that were not judged, without the robot's poses).
    """

    ok: bool
    decided: bool = True
    text: str = ""
    source: str = ""
    lineno: int = 0
    column: int = 0
    step: int = -1
    doors: tuple[str, ...] = ()
    detail: str = ""
    unchecked: int = 0

    def __post_init__(self) -> None:
        if not self.ok:
            if not self.decided:
                raise ValueError("a broken assumption is a decided verdict")
            if not self.text or self.step < 0 or self.lineno < 1:
                raise ValueError("a broken assumption needs its text, line and step")
        if self.unchecked < 0:
            raise ValueError("unchecked must be at least 0")
        if list(self.doors) != sorted(set(self.doors)):
            raise ValueError("doors must be sorted and distinct")

    @property
    def where(self) -> str:
        """``file.hrs:12`` (``line 12`` when the spec has no file name)."""
        if self.source and not self.source.startswith("<"):
            return f"{self.source}:{self.lineno}"
        return f"line {self.lineno}"

    def line(self) -> str:
        """``assumptions: ok`` | ``assumptions: ok so far (...)`` |
        ``assume G F open(d) (spec.hrs:12): d2 stayed closed from step 4``."""
        if not self.ok:
            return f"assume {self.text} ({self.where}): {self.detail}"
        if self.decided:
            return "assumptions: ok"
        reasons = [self.detail] if self.detail else []
        if self.unchecked:
            reasons.append(f"{self.unchecked} conjunct{'s' if self.unchecked != 1 else ''} "
                           "over the robot's atoms undecided")
        if not reasons:
            reasons.append("the environment's future is not known")
        return f"assumptions: ok so far ({'; '.join(reasons)})"


def assumption_text(spec: LoadedSpec, line: int, column: int, text: str) -> str:
    """The ``assume`` line at ``line:column`` as written: ``forall d in doors: G F open(d)``
    for a quantified one, else ``text``."""
    for decl in spec.spec.assumptions:
        if decl.line == line and decl.column == column and decl.variable is not None \
                and decl.domain is not None:
            return f"forall {decl.variable.text} in {decl.domain.text}: {text}"
    return text


# ====================================================================== the check


def check_assumptions(spec: LoadedSpec, play_env: Sequence[Iterable[str]],
                      environment, poses: Sequence[Pose] | None = None) -> AssumptionReport:
    """Judge the environment of a play against the spec's ``assume`` lines.

    Parameters
    ----------
    spec : LoadedSpec
        The spec (its assumptions, doors and file name).
    play_env : sequence of sets of str
        The environment letters x(0..n) of the play: the ``open_*`` atoms of the open doors
        (other atoms are ignored).
    environment : Environment
        The environment that played them, asked for its future after step n.
    poses : sequence of Pose, optional
        The robot's poses y(0..n). With them, a conjunct that also reads the robot's atoms
        (``at_*``, ``holding_*``) is reported broken when it fails whatever the robot does
        after the play (a three-valued reading: the robot's atoms are unknown after step n);
        without them such conjuncts are not judged.

    Returns
    -------
    AssumptionReport
        The broken assumption with the earliest step (file order among equal steps), or
        ``ok``.
    """
    from hrspec.logic.evaluate import holds_lasso

    door_of = {open_atom(d): d for d in spec.world.doors}
    n = len(play_env) - 1
    prefix = [frozenset(a for a in x if a in door_of) for x in play_env]
    cont = environment.continuation(n)
    unchecked = 0
    unknown = False
    found: list[tuple[int, int, _Violation]] = []
    robot = _robot_labels(spec, poses, len(play_env)) if poses is not None else None
    for ai, assumption in enumerate(spec.assumptions):
        broken: list[_Violation] = []
        for c in assumption.conjuncts:
            if not A.atoms_of(c) <= door_of.keys():
                v = None
                if robot is not None:
                    v = _robot_conjunct(c, prefix, cont, robot, door_of)
                if v is None:
                    unchecked += 1
                elif v is not True:
                    broken.append(v)
                continue
            if cont is None:
                # the future is not known: broken only if no future can mend the play
                doors = frozenset(door_of)
                if prefix and holds_lasso3(c, [(x, frozenset()) for x in prefix],
                                           [(frozenset(), doors)]) is False:
                    broken.append(_describe(holds_lasso, c, prefix, prefix[-1:], door_of))
                else:
                    unknown = True
                continue
            word = prefix + [frozenset(open_atom(d) for d in x) for x in cont[0]]
            loop = [frozenset(open_atom(d) for d in x) for x in cont[1]]
            if holds_lasso(c, word, loop):
                continue
            broken.append(_describe(holds_lasso, c, word, loop, door_of))
        if broken:
            step = min(v.step for v in broken)
            found.append((step, ai, _merge([v for v in broken if v.step == step])))
    if found:
        step, ai, v = min(found, key=lambda t: (t[0], t[1]))
        a = spec.assumptions[ai]
        return AssumptionReport(False, True, assumption_text(spec, a.line, a.column, a.text),
                                spec.spec.source, a.line, a.column, step, v.doors, v.text(),
                                unchecked)
    detail = "the environment's future is not known" if unknown else ""
    return AssumptionReport(True, not (unknown or unchecked), detail=detail, unchecked=unchecked)


# ====================================================================== conjuncts over robot atoms


def _robot_labels(spec: LoadedSpec, poses: Sequence[Pose], n: int) -> tuple[
        frozenset[str], list[frozenset[str]]]:
    """The robot's atoms of the world, and those true at each step of the play."""
    if len(poses) != n:
        raise ValueError(f"{len(poses)} poses for {n} environment letters")
    w = spec.world
    atoms = frozenset({at_atom(r) for r in w.rooms} | {at_atom(f.name) for f in w.floors}
                      | {holding_atom(i) for i in w.items})
    labels = [frozenset({at_atom(w.room_of(y.cell)), at_atom(y.cell.floor)}
                        | {holding_atom(i) for i in y.held}) for y in poses]
    return atoms, labels


def _robot_conjunct(c: Formula, prefix: list[Letter], cont, robot, door_of: dict[str, str]
                    ) -> _Violation | Literal[True] | None:
    """A conjunct over door and robot atoms on the play and the environment's future (``cont``;
    None: unknown): True when it holds whatever the robot (and an unknown environment) does
    next, a violation when it fails whatever they do, None when that depends on them (or on
    atoms the monitor does not know)."""
    atoms, labels = robot
    if not A.atoms_of(c) <= door_of.keys() | atoms:
        return None
    n = len(prefix)
    if cont is None:
        env = list(prefix)
        loop: list[frozenset[str]] = [frozenset()]
        later = atoms | frozenset(door_of)  # unknown in the loop
    else:
        env = prefix + [frozenset(open_atom(d) for d in x) for x in cont[0]]
        loop = [frozenset(open_atom(d) for d in x) for x in cont[1]]
        later = atoms

    def value(known: int) -> bool | None:
        """The conjunct's value with the robot's atoms known at steps 0..known-1 only."""
        word = [(x | labels[k], frozenset()) if k < known else (x, atoms)
                for k, x in enumerate(env)]
        return holds_lasso3(c, word, [(x, later) for x in loop])

    v = value(n)
    if v is not False:
        return None if v is None else True
    lo, hi = 0, n  # value(hi) is False
    while lo < hi:
        mid = (lo + hi) // 2
        if value(mid) is False:
            hi = mid
        else:
            lo = mid + 1
    step = max(lo - 1, 0)
    doors = sorted(door_of[a] for a in A.atoms_of(c) if a in door_of)
    names = _names(doors) if doors else "the doors"
    return _Violation(step, "other", (), f"{names} as the environment plays them break it from "
                      f"step {step}, whatever the robot does next", tuple(doors))


def holds_lasso3(formula: Formula, prefix: Sequence[tuple[frozenset[str], frozenset[str]]],
                 loop: Sequence[tuple[frozenset[str], frozenset[str]]]) -> bool | None:
    """The three-valued (Kleene) value of an LTL formula on a lasso word with unknown atoms.

    Each letter is ``(true, unknown)``: the atoms known true and the atoms whose value is not
    known (any other atom is false). The value is True (False) when every word that fills in
    the unknown atoms, at every position independently, satisfies (violates) ``formula``, and
    None when the unknown atoms decide.
    """
    letters = list(prefix) + list(loop)
    if not loop:
        raise ValueError("the loop of a lasso word must be non-empty")
    n, start = len(letters), len(prefix)
    succ = list(range(1, n)) + [start]
    val: dict[Formula, list[Tri]] = {}
    for node in A.postorder(formula):
        val[node] = _values3(node, [val[c] for c in node.args], letters, succ)
    return val[formula][0]


Tri = bool | None  # Kleene's three values: True, False, None (unknown)


def _and3(x: Tri, y: Tri) -> Tri:
    if x is False or y is False:
        return False
    return None if x is None or y is None else True


def _or3(x: Tri, y: Tri) -> Tri:
    if x is True or y is True:
        return True
    return None if x is None or y is None else False


def _not3(x: Tri) -> Tri:
    return None if x is None else not x


def _neg3(a: list[Tri]) -> list[Tri]:
    return [_not3(x) for x in a]


def _until3(a: list[Tri], b: list[Tri], succ: list[int]) -> list[Tri]:
    """The least fixpoint of ``r = b | (a & X r)`` in the order False < None < True."""
    n = len(succ)
    r: list[Tri] = [False] * n
    changed = True
    while changed:
        changed = False
        for p in range(n - 1, -1, -1):
            v = _or3(b[p], _and3(a[p], r[succ[p]]))
            if v != r[p]:
                r[p], changed = v, True
    return r


def _values3(node: Formula, k: list[list[Tri]],
             letters: list[tuple[frozenset[str], frozenset[str]]], succ: list[int]) -> list[Tri]:
    """The three-valued value of ``node`` at each position, from its arguments' values ``k``."""
    op, n = node.op, len(succ)
    true: list[Tri] = [True] * n
    if op is Op.TRUE:
        return true
    if op in (Op.FALSE, Op.LAST):
        return [False] * n
    if op is Op.ATOM:
        return [None if node.name in unknown else node.name in known for known, unknown in letters]
    if op is Op.NOT:
        return _neg3(k[0])
    if op in (Op.AND, Op.OR):
        f = _and3 if op is Op.AND else _or3
        r = list(k[0])
        for other in k[1:]:
            r = [f(x, y) for x, y in zip(r, other)]
        return r
    if op is Op.IMPLIES:
        return [_or3(_not3(x), y) for x, y in zip(k[0], k[1])]
    if op is Op.IFF:
        return [None if x is None or y is None else x == y for x, y in zip(k[0], k[1])]
    if op in (Op.NEXT, Op.WNEXT):
        return [k[0][succ[p]] for p in range(n)]
    if op is Op.EVENTUALLY:
        return _until3(true, k[0], succ)
    if op is Op.ALWAYS:
        return _neg3(_until3(true, _neg3(k[0]), succ))
    if op is Op.UNTIL:
        return _until3(k[0], k[1], succ)
    if op is Op.RELEASE:
        return _neg3(_until3(_neg3(k[0]), _neg3(k[1]), succ))
    if op is Op.WUNTIL:
        g = _neg3(_until3(true, _neg3(k[0]), succ))
        return [_or3(x, y) for x, y in zip(_until3(k[0], k[1], succ), g)]
    if op is Op.SRELEASE:
        return _until3(k[1], [_and3(x, y) for x, y in zip(k[0], k[1])], succ)
    raise AssertionError(op)  # pragma: no cover


# ====================================================================== describing a violation


@dataclass(frozen=True, slots=True)
class _Violation:
    """``kind`` "stayed" (doors kept a state forever from ``step``), "at" (doors' states at
    ``step`` leave no model) or "other"; ``states`` maps door -> "open"/"closed"."""

    step: int
    kind: str
    states: tuple[tuple[str, str], ...]
    note: str = ""
    named: tuple[str, ...] = ()

    @property
    def doors(self) -> tuple[str, ...]:
        return tuple(sorted({d for d, _ in self.states} | set(self.named)))

    def text(self) -> str:
        if self.kind == "other":
            return self.note
        groups: dict[str, list[str]] = {}
        for d, s in sorted(self.states):
            groups.setdefault(s, []).append(d)
        if self.kind == "stayed":
            parts = [f"{_names(ds)} {'stayed ' + s if s in ('open', 'closed') else s}"
                     for s, ds in sorted(groups.items())]
            return f"{' and '.join(parts)} from step {self.step}"
        parts = [f"{_names(ds)} {s}" for s, ds in sorted(groups.items())]
        note = f" ({self.note})" if self.note else ""
        return f"{' and '.join(parts)} at step {self.step}{note}"


def _names(doors: Sequence[str], most: int = 6) -> str:
    """``d1, d2`` (at most ``most`` names, then ``and N more``)."""
    if len(doors) <= most:
        return ", ".join(doors)
    return f"{', '.join(doors[:most - 1])} and {len(doors) - most + 1} more"


def _merge(vs: list[_Violation]) -> _Violation:
    """Violations of one assumption at one step as one (e.g. every door of a ``forall``)."""
    first = vs[0]
    same = [v for v in vs if v.kind == first.kind and v.kind != "other"]
    if len(same) < 2:
        return first
    states = tuple(sorted({s for v in same for s in v.states}))
    return _Violation(first.step, first.kind, states, first.note)


def _state(atom: str, letter: Letter) -> str:
    return "open" if atom in letter else "closed"


def _flip(letter: Letter, atoms: Iterable[str]) -> Letter:
    return letter ^ frozenset(atoms)


def _describe(holds_lasso, c: Formula, word: list[Letter], loop: list[Letter],
              door_of: dict[str, str]) -> _Violation:
    """Why the lasso ``word · loop^ω`` violates conjunct ``c``."""
    atoms = sorted(A.atoms_of(c), key=lambda a: door_of[a])
    if not atoms:
        return _Violation(0, "other", (), "no door behaviour satisfies it")
    n = len(word)
    # enough laps of the loop that a violation inside it shows in a finite prefix
    depth = _next_depth(c)
    laps = 2 + -(-(depth + 1) // len(loop))
    full = word + loop * laps
    last = len(full) - 1

    def extendable(k: int, letters: Sequence[Letter] | None = None) -> bool:
        pre = list(full[:k + 1]) if letters is None else list(letters)
        return any(holds_lasso(c, pre + list(cp), list(cl))
                   for cp, cl in _candidates(pre[-1], atoms, depth + 2))

    if not extendable(last):
        # 1. a prefix without a model: the first one no candidate continuation extends
        lo, hi = 0, last  # extendable(hi) is False
        while lo < hi:
            mid = (lo + hi) // 2
            if extendable(mid):
                lo = mid + 1
            else:
                hi = mid
        k = lo
        culprits = [a for a in atoms if extendable(k, full[:k] + [_flip(full[k], [a])])]
        if culprits:
            return _Violation(k, "at", tuple((door_of[a], _state(a, full[k])) for a in culprits))
        return _Violation(k, "at", tuple((door_of[a], _state(a, full[k])) for a in atoms),
                          "no continuation satisfies it")
    # 2. the behaviour forever after: the fewest doors that, behaving otherwise in the loop
    #    (flipped, or a short pattern of their own), satisfy it
    subsets = tries = 0
    for size in range(1, len(atoms) + 1):
        for blame in combinations(atoms, size):
            subsets += 1
            if subsets > MAX_BLAME_SUBSETS or tries > MAX_BLAME_TRIES:
                break
            for new_loop in _replacements(loop, blame, depth + 2):
                tries += 1
                if holds_lasso(c, word, new_loop):
                    return _stayed(blame, word + loop, n, loop, door_of)
                if tries > MAX_BLAME_TRIES:
                    break
    return _Violation(n, "other", (), f"the environment's behaviour from step {n} on never "
                      f"satisfies it (doors {', '.join(door_of[a] for a in atoms)})")


def _replacements(loop: list[Letter], blame: Sequence[str], longest: int
                  ) -> Iterable[list[Letter]]:
    """The loop with the doors ``blame`` flipped, then with them following every pattern of
    up to ``longest`` letters (at least two; at most :data:`MAX_CANDIDATES` patterns) and the
    other doors as in the loop."""
    yield [_flip(x, blame) for x in loop]
    own = frozenset(blame)
    letters = [frozenset(a for j, a in enumerate(blame) if i >> j & 1)
               for i in range(1 << len(blame))]
    count = 0
    for size in range(1, max(2, longest) + 1):
        if size > 2 and count + len(letters) ** size > MAX_CANDIDATES:
            return
        for pattern in product(letters, repeat=size):
            count += 1
            period = len(loop) * size // gcd(len(loop), size)
            yield [(loop[i % len(loop)] - own) | pattern[i % size] for i in range(period)]


def _next_depth(f: Formula) -> int:
    """The deepest nesting of next operators in ``f``."""
    return A.fold(f, lambda node, kids: max(kids, default=0)
                  + (node.op in (Op.NEXT, Op.WNEXT)))


def _stayed(blame: Sequence[str], full: list[Letter], n: int, loop: list[Letter],
            door_of: dict[str, str]) -> _Violation:
    """The doors ``blame`` kept their behaviour of the loop from the returned step on."""
    states = []
    step = 0
    for a in blame:
        values = {a in x for x in loop}
        if len(values) == 1:
            v = values.pop()
            s = n
            while s > 0 and (a in full[s - 1]) == v:
                s -= 1
            states.append((door_of[a], "open" if v else "closed"))
        else:
            s = n
            states.append((door_of[a], f"repeated the same {len(loop)}-step pattern"))
        step = max(step, s)
    return _Violation(step, "stayed", tuple(states))


def _candidates(end: Letter, atoms: Sequence[str], longest: int
                ) -> list[tuple[tuple[Letter, ...], tuple[Letter, ...]]]:
    """Continuations tried for a prefix ending in ``end``: over at most
    :data:`EXHAUSTIVE_ATOMS` doors, every loop of up to ``longest`` letters (at least two,
    at most :data:`MAX_CANDIDATES` loops in all); over more, every door as at the end, all
    open, all closed, alternating, and the end with one door changed."""
    every = frozenset(atoms)
    at_end = end & every
    if len(atoms) <= EXHAUSTIVE_ATOMS:
        letters = [frozenset(a for j, a in enumerate(atoms) if i >> j & 1)
                   for i in range(1 << len(atoms))]
        letters.sort(key=lambda x: x != at_end)  # "as at the end" first
        loops: list[tuple[Letter, ...]] = []
        for size in range(1, max(2, longest) + 1):
            if size > 2 and len(loops) + len(letters) ** size > MAX_CANDIDATES:
                break
            loops += product(letters, repeat=size)
    else:
        none: Letter = frozenset()
        loops = [(at_end,), (every,), (none,), (every, none), (none, every),
                 (at_end, every - at_end)]
        loops += [(_flip(at_end, [a]),) for a in atoms]
    return [((), lp) for lp in dict.fromkeys(loops)]
