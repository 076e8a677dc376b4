"""Automata renamed along an order-preserving map of their atoms.

The constructions that build a spec's automata (:func:`hrspec.hierarchy.specs.local_spec`,
:func:`hrspec.automata.ops.ignoring`, :func:`hrspec.translators.ltl2dba.ltl_to_dba`) read
atom names only through their sorted order: two inputs that differ by a renaming of atoms
that keeps their order give automata that differ by that renaming.  Many contexts of a
building have the same local specification over other context atoms, so
:class:`~hrspec.world.compiled.CompiledSpec` builds one of them and renames it for the
others (:func:`renamed_automaton`); :func:`order_preserving` checks that a map qualifies.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TypeVar

from hrspec.automata.bdd import manager, var
from hrspec.automata.diagram import Diagram, DiagramEdges
from hrspec.automata.dfa import SymbolicAutomaton

__all__ = ["order_preserving", "renamed_automaton"]

_Aut = TypeVar("_Aut", bound=SymbolicAutomaton)


def order_preserving(atoms: tuple[str, ...], names: Mapping[str, str]) -> bool:
    """Whether renaming the sorted ``atoms`` by ``names`` (atoms it lacks keep their names)
    keeps them sorted and distinct."""
    new = [names.get(a, a) for a in atoms]
    return all(a < b for a, b in zip(new, new[1:]))


def renamed_automaton(aut: _Aut, names: Mapping[str, str], label: str) -> _Aut:
    """``aut`` with every atom ``a`` renamed ``names.get(a, a)`` and the label ``label``: the
    same states, initial and accepting states, and edges (a diagram keeps its nodes and
    roots; per-pair rows get their guards renamed).

    Raises
    ------
    ValueError
        When the renaming does not keep the atoms sorted and distinct
        (:func:`order_preserving`): the renamed diagram's levels would be out of order.
    """
    if not order_preserving(aut.atoms, names):
        raise ValueError("the renaming must keep the atoms sorted and distinct")
    atoms = tuple(names.get(a, a) for a in aut.atoms)
    edges = aut.edges
    if isinstance(edges, DiagramEdges):
        d = edges.diagram
        levels = tuple(names.get(a, a) for a in d.atoms)  # the diagram's own level order
        arrays = getattr(d, "arrays", None)  # a diagram the compiled kernels made
        if arrays is not None:
            diagram = type(d).of(levels, arrays)  # type: ignore[attr-defined]
        else:
            diagram = Diagram.unchecked(levels, d.nodes, d.roots)
        new_edges: object = DiagramEdges(diagram)
    else:
        moved = {a: var(names[a]) for a in aut.atoms if names.get(a, a) != a}
        bdd = manager()
        new_edges = tuple(tuple((t, bdd.let(moved, g) if moved else g) for t, g in row)
                          for row in edges)
    return type(aut).unchecked(atoms, aut.initial, aut.accepting, new_edges,  # type: ignore[arg-type]
                               label)
