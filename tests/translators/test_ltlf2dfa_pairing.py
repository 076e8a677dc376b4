"""LTLf → DFA: the order in which a Boolean combination's parts are combined, against a
direct reading of the rule (every pair scored as a tuple)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.automata.diagram import Diagram
from hrspec.translators import ltlf2dfa as L


def _part(atoms: frozenset[str], states: int):
    return Diagram.unchecked(tuple(sorted(atoms)), (), tuple(~q for q in range(states))), \
        frozenset()


def reference_pair(parts) -> tuple[int, int]:
    """The least ``(size product, i, j)`` among pairs sharing an atom, unless the least
    among pairs sharing none is ``_UNRELATED_GAIN`` times smaller."""
    sizes = [len(d.roots) for d, _ in parts]
    keys = [(sizes[i] * sizes[j], i, j, set(parts[i][0].atoms).isdisjoint(parts[j][0].atoms))
            for i in range(len(parts)) for j in range(i + 1, len(parts))]
    near = min((k for k in keys if not k[3]), default=None)
    far = min((k for k in keys if k[3]), default=None)
    if far is not None and (near is None or L._UNRELATED_GAIN * far[0] <= near[0]):
        return far[1], far[2]
    return near[1], near[2]


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.frozensets(st.sampled_from("abcdefg"), max_size=3),
                          st.integers(1, 40)), min_size=2, max_size=12))
def test_next_pair_follows_the_rule(spec):
    parts = [_part(atoms, n) for atoms, n in spec]
    assert L._next_pair(parts) == reference_pair(parts)
