"""Driving a simulated environment under assumptions beyond DBA.

:mod:`hrspec.controller.environments` plays, per component of door conjuncts, a run of the
product of their deterministic Büchi automata that visits every automaton's accepting states
infinitely often. A persistence conjunct (``F G open(d)``) or a Boolean combination of
safety, recurrence and persistence conjuncts has no such automaton; it is an Emerson–Lei
condition over deterministic automata (:func:`hrspec.solver.aa_general.assumption_from_ltl`).
The environment then commits to one disjunct ``(I, F)`` of the condition's disjunctive normal
form: "the automata of I accept infinitely often, those of F finitely often". The product is
extended by a step counter up to ``commit``: for the first ``commit`` steps anything goes;
afterwards a letter into an accepting state of an automaton of F leads to a dead state, and
the environment must visit the accepting states of the automata of I (and the live states)
infinitely often — a generalised Büchi condition the existing driver meets with its deadlines.
Every such play satisfies the disjunct, hence the component's conjuncts. The first disjunct
(in order) that can be met from the start is taken.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from hrspec.controller.environments import product_states
from hrspec.errors import HrspecError, LimitExceededError
from hrspec.logic.ast import Formula
from hrspec.solver.emerson_lei import TRUE, And, Const, Fin, Inf, Or, and_
from hrspec.world.general_aa import is_recurrence, shift_condition
from hrspec.world.model import open_atom

__all__ = ["dnf", "general_automata", "general_product", "MAX_DISJUNCTS"]

#: At most this many disjuncts of the condition's DNF are tried.
MAX_DISJUNCTS = 64


def dnf(cond: Any) -> list[tuple[frozenset[int], frozenset[int]]]:
    """The disjuncts ``(Inf indices, Fin indices)`` of an Emerson–Lei condition, in order.

    Raises
    ------
    LimitExceededError
        With more than :data:`MAX_DISJUNCTS` disjuncts.
    """
    if isinstance(cond, Const):
        return [(frozenset(), frozenset())] if cond.value else []
    if isinstance(cond, Inf):
        return [(frozenset({cond.index}), frozenset())]
    if isinstance(cond, Fin):
        return [(frozenset(), frozenset({cond.index}))]
    if isinstance(cond, Or):
        out = [d for p in cond.parts for d in dnf(p)]
    else:
        assert isinstance(cond, And)
        out = [(frozenset(), frozenset())]
        for p in cond.parts:
            out = [(a | c, b | d) for a, b in out for c, d in dnf(p)]
            if len(out) > MAX_DISJUNCTS:
                break
    if len(out) > MAX_DISJUNCTS:
        raise LimitExceededError(f"the assumption's condition has more than {MAX_DISJUNCTS} "
                                 "disjuncts in disjunctive normal form")
    return list(dict.fromkeys(out))


def general_automata(conjuncts: Sequence[Formula]) -> tuple[list, Any]:
    """The deterministic automata of the conjuncts and their Emerson–Lei condition
    (a conjunct with a DBA is ``Inf`` of it)."""
    from hrspec.solver.aa_general import assumption_from_ltl
    from hrspec.translators.ltl2dba import ltl_to_dba

    automata: list = []
    parts = []
    for c in conjuncts:
        if is_recurrence(c):
            automata.append(ltl_to_dba(c))
            parts.append(Inf(len(automata) - 1))
        else:
            a = assumption_from_ltl(c)
            parts.append(shift_condition(a.condition, len(automata)))
            automata.extend(a.automata)
    return automata, (and_(*parts) if parts else TRUE)


def _extended(states: list[tuple], trans: list[list[int]], automata: list,
              disjunct: tuple[frozenset[int], frozenset[int]], commit: int
              ) -> tuple[tuple[tuple[int, ...], ...], tuple[frozenset[int], ...]]:
    """Product × step counter 0..commit and a dead state, with the accepting sets of the
    disjunct's ``Inf`` automata (after ``commit`` steps) and the live states."""
    inf, fin = sorted(disjunct[0]), disjunct[1]
    n, width = len(states), commit + 1
    dead = n * width

    def bad(s: int) -> bool:
        return any(states[s][j] in automata[j].accepting for j in fin)

    rows: list[tuple[int, ...]] = []
    for k in range(width):
        k2 = min(k + 1, commit)
        for s in range(n):
            rows.append(tuple(dead if k2 == commit and bad(t) else k2 * n + t
                              for t in trans[s]))
    rows.append(tuple([dead] * len(trans[0])))
    late = range(commit * n, width * n)
    accepting = [frozenset(v for v in late if states[v - commit * n][j] in automata[j].accepting)
                 for j in inf]
    accepting.append(frozenset(range(dead)))
    return tuple(rows), tuple(accepting)


def general_product(doors: tuple[str, ...], conjuncts: tuple[Formula, ...], commit: int,
                    max_transitions: int, name: str, region: Any
                    ) -> tuple[tuple[tuple[int, ...], ...], tuple[frozenset[int], ...],
                               frozenset[int]]:
    """``(trans, accepting, winning)`` of a component with conjuncts beyond DBA, for the
    first disjunct that can be met from the start (``region``: the driver's generalised
    Büchi region function).

    Raises
    ------
    HrspecError
        When no disjunct can be met (no infinite door behaviour satisfies the conjuncts).
    """
    if commit < 0:
        raise HrspecError(f"commit must be at least 0, not {commit}")
    letters = [frozenset(open_atom(d) for j, d in enumerate(doors) if i >> j & 1)
               for i in range(1 << len(doors))]
    automata, cond = general_automata(conjuncts)
    states, trans = product_states(automata, letters, max_transitions, name)
    if len(trans) * len(letters) * (commit + 1) > max_transitions:
        raise LimitExceededError(f"the environment's assumption component {name} needs "
                                 f"more than {max_transitions} product transitions")
    for disjunct in dnf(cond):
        rows, accepting = _extended(states, trans, automata, disjunct, commit)
        winning = region(rows, accepting)
        if 0 in winning:
            return rows, accepting, winning
    raise HrspecError(f"the environment cannot satisfy the assumption component {name}: "
                      f"no infinite door behaviour satisfies it")
