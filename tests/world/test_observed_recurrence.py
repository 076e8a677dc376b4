"""The floor reading of the doors' recurrence assumptions ``G F open_d``
(``observed_assumption``, which writes that common case out): the same hash-consed formula
as the general rewriting gives inside a larger formula, and ``G F !closed_d``."""

from __future__ import annotations

from hypothesis import given, settings, strategies as st

from hrspec.logic import ast as A
from hrspec.world import observed_assumption

names = st.text("abcdz019_", min_size=1, max_size=6)


def gf(atom: str) -> A.Formula:
    return A.always(A.eventually(A.atom(atom)))


@settings(max_examples=60, deadline=None)
@given(door=names, other=names)
def test_g_f_open_reads_g_f_not_closed(door, other):
    got = observed_assumption(gf("open_" + door))
    assert got is A.always(A.eventually(A.not_(A.atom("closed_" + door))))
    # the general rewriting, on a conjunction and under a disjunction, gives the same node
    both = observed_assumption(A.and_(gf("open_" + door), gf("x_" + other)))
    assert got in both.args
    either = observed_assumption(A.or_(gf("open_" + door), A.atom("y_" + other)))
    assert got in either.args


@settings(max_examples=30, deadline=None)
@given(door=names)
def test_other_shapes_keep_the_general_rewriting(door):
    g = gf("holding_" + door)  # not a door: unchanged
    assert observed_assumption(g) is g
    f = A.always(A.until(A.atom("a"), A.atom("open_" + door)))  # G (a U open_d)
    assert observed_assumption(f) is A.always(A.until(A.atom("a"),
                                                      A.not_(A.atom("closed_" + door))))
