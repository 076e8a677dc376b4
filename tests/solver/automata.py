"""Hand-built automata for the solver tests (independent of the translators).

Each automaton is given by an explicit transition function over letters (sets of atoms);
guards are assembled from minterms, which is fine at this size.
"""

from __future__ import annotations

from itertools import combinations

from hrspec.automata.bdd import letter_to_guard, manager
from hrspec.automata.dfa import DBA, DFA


def all_letters(atoms):
    atoms = sorted(atoms)
    return [frozenset(c) for r in range(len(atoms) + 1) for c in combinations(atoms, r)]


def from_function(cls, atoms, n, initial, accepting, delta, label=""):
    """Automaton with states 0..n-1 and ``delta(q, letter) -> q'``."""
    atoms = tuple(sorted(atoms))
    bdd = manager()
    edges = []
    for q in range(n):
        guards: dict[int, object] = {}
        for a in all_letters(atoms):
            t = delta(q, a)
            guards[t] = guards.get(t, bdd.false) | letter_to_guard(a, atoms)
        edges.append(tuple(sorted(guards.items())))
    return cls(atoms, initial, frozenset(accepting), tuple(edges), label=label)


def dfa_eventually(atom="g"):
    """``F g``."""
    return from_function(DFA, [atom], 2, 0, {1}, lambda q, a: 1 if q == 1 or atom in a else 0,
                         label=f"F {atom}")


def dfa_sequence(first="a", second="b"):
    """``F (a & X[!] F b)``: an ``a`` and a strictly later ``b``."""
    def delta(q, a):
        if q == 0:
            return 1 if first in a else 0
        if q == 1:
            return 2 if second in a else 1
        return 2
    return from_function(DFA, [first, second], 3, 0, {2}, delta, label=f"F ({first} & X[!] F {second})")


def dba_gf(atom="e"):
    """``G F e``."""
    return from_function(DBA, [atom], 2, 0, {1}, lambda q, a: 1 if atom in a else 0, label=f"G F {atom}")


def dba_gf2(e1="e1", e2="e2"):
    """``G F e1 & G F e2`` as one DBA (state 2 accepting: both seen since the last visit)."""
    def delta(q, a):
        if q == 1:
            return 2 if e2 in a else 1
        if e1 in a and e2 in a:
            return 2
        return 1 if e1 in a else 0
    return from_function(DBA, [e1, e2], 3, 0, {2}, delta, label=f"G F {e1} & G F {e2}")


def dba_true():
    """``true`` as a one-state DBA."""
    return from_function(DBA, [], 1, 0, {0}, lambda q, a: 0, label="true")


def random_automaton(cls, atoms, n, table, accepting, label="random"):
    """Automaton from a table ``table[q][letter index]``."""
    letters = all_letters(atoms)
    index = {a: i for i, a in enumerate(letters)}
    return from_function(cls, atoms, n, 0, accepting, lambda q, a: table[q][index[a]], label=label)


def dba_response(req="a", grant="b"):
    """``G (req -> F grant)``: state 1 while a request is pending, state 0 accepting."""
    def delta(q, a):
        if grant in a:
            return 0
        return 1 if q == 1 or req in a else 0
    return from_function(DBA, [req, grant], 2, 0, {0}, delta, label=f"G ({req} -> F {grant})")


def dba_safe_gf(bad="b", goal="g"):
    """``G !bad & G F goal``: state 1 just saw ``goal``, state 2 the rejecting sink."""
    def delta(q, a):
        if q == 2 or bad in a:
            return 2
        return 1 if goal in a else 0
    return from_function(DBA, [bad, goal], 3, 0, {1}, delta, label=f"G !{bad} & G F {goal}")
