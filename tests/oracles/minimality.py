"""Explicit Moore refinement over every letter: which states of a small automaton have the
same language (test-only, small alphabets; shares no code with :mod:`hrspec`)."""

from __future__ import annotations

import itertools
from collections.abc import Callable, Hashable, Sequence

__all__ = ["all_letters", "moore_classes"]


def all_letters(atoms: Sequence[str]) -> list[frozenset[str]]:
    """Every letter over ``atoms``: each subset, smallest first."""
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def moore_classes(n: int, step: Callable[[int, frozenset[str]], int],
                  accepting: Callable[[int], bool], letters: Sequence[Hashable]) -> list[int]:
    """The class of each of the ``n`` states (``0..n-1``) under language equivalence: two
    states get the same number exactly when no word tells them apart."""
    delta = [[step(q, a) for a in letters] for q in range(n)]
    cls = [int(accepting(q)) for q in range(n)]
    while True:
        sigs = [(cls[q], tuple(cls[t] for t in delta[q])) for q in range(n)]
        ids = {s: i for i, s in enumerate(sorted(set(sigs)))}
        new = [ids[s] for s in sigs]
        if len(set(new)) == len(set(cls)):
            return new
        cls = new
