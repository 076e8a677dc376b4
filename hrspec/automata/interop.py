"""Conversion between symbolic DFAs and automata-lib's explicit ``automata.fa.dfa.DFA``.

automata-lib needs explicit letters, so this is for small alphabets only: an input symbol is
a ``frozenset`` of the atoms that are true (the letter, as everywhere in hrspec); states are
the integers ``0..n-1``.
"""

from __future__ import annotations

import itertools
from collections.abc import Hashable, Iterable, Mapping
from typing import cast

from automata.fa.dfa import DFA as LibDFA

from hrspec.automata.bdd import Guard, letter_to_guard, manager
from hrspec.automata.dfa import DFA
from hrspec.automata.minimize import minimize
from hrspec.errors import LimitExceededError

__all__ = ["to_automata_lib", "from_automata_lib", "all_letters", "MAX_INTEROP_ATOMS"]

MAX_INTEROP_ATOMS = 16


def all_letters(atoms: Iterable[str]) -> list[frozenset[str]]:
    """Every letter over ``atoms`` (2^n of them), by size then name."""
    atoms = sorted(atoms)
    if len(atoms) > MAX_INTEROP_ATOMS:
        raise LimitExceededError(f"explicit letters: {len(atoms)} atoms exceed the interop "
                                 f"limit of {MAX_INTEROP_ATOMS}")
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def to_automata_lib(dfa: DFA) -> LibDFA:
    """The same automaton as an automata-lib DFA over ``frozenset`` letters.

    Raises
    ------
    LimitExceededError
        With more than ``MAX_INTEROP_ATOMS`` atoms.
    """
    letters = all_letters(dfa.atoms)
    transitions = {q: {a: dfa.step(q, a) for a in letters} for q in range(dfa.num_states)}
    # automata-lib types input symbols as str, but takes any hashable: here, letters
    return LibDFA(states=set(range(dfa.num_states)),
                  input_symbols=set(letters),  # type: ignore[arg-type]
                  transitions=transitions,  # type: ignore[arg-type]
                  initial_state=dfa.initial, final_states=set(dfa.accepting))


def from_automata_lib(lib: LibDFA, atoms: Iterable[str] | None = None, *,
                      minimal: bool = False, label: str = "") -> DFA:
    """A symbolic DFA from an automata-lib DFA whose input symbols are letters
    (``frozenset``/``set``/sorted ``tuple`` of true atoms).

    Parameters
    ----------
    lib : automata.fa.dfa.DFA
        Complete over every letter of ``atoms`` (missing letters raise ValueError).
    atoms : iterable of str, optional
        The atoms (default: the union of the symbols).
    minimal : bool
        Minimise and number canonically; otherwise the initial state is 0 and the others
        follow in ``repr`` order of automata-lib's state names.
    """
    symbols = [frozenset(s) for s in lib.input_symbols]
    atom_t = tuple(sorted(set(atoms) if atoms is not None else set().union(*symbols)))
    for s in symbols:
        if not s <= set(atom_t):
            raise ValueError(f"symbol {sorted(s)} uses atoms outside {list(atom_t)}")
    if len(set(symbols)) != 2 ** len(atom_t):
        raise ValueError("the automata-lib DFA must read every letter over its atoms")
    names: list[Hashable] = sorted(lib.states, key=repr)
    names.remove(lib.initial_state)
    names.insert(0, lib.initial_state)
    index = {s: i for i, s in enumerate(names)}
    bdd = manager()
    rows = []
    # automata-lib's base class types transitions as keyed by str: they are keyed by state,
    # then by symbol (here a letter)
    transitions = cast(Mapping[Hashable, Mapping[Iterable[str], Hashable]], lib.transitions)
    for name in names:
        out: dict[int, Guard] = {}
        for sym, t in transitions[name].items():
            g = letter_to_guard(frozenset(sym), atom_t)
            j = index[t]
            out[j] = out[j] | g if j in out else g
        rows.append(tuple(sorted(out.items())))
    del bdd
    dfa = DFA(atom_t, 0, frozenset(index[s] for s in lib.final_states), tuple(rows), label)
    return minimize(dfa) if minimal else dfa
