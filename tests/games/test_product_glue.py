"""The compiled product's glue (:mod:`hrspec.games.product_jit`): the entered-vertex kernel
against a plain loop, and the letter tables memoised per automaton and label classes
against the independent reference product when one automaton is read over several arenas
in a row."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.games import product_jit
from hrspec.games.product import build_product_game
from tests.solver import automata as AU
from tests.solver.reference_product import build_product_game_reference
from tests.solver.strategies import arenas, game_fields, tasks

FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@st.composite
def _products(draw):
    """An augmented CSR, its base vertices, and product vertices over it: ``(asoff, astgt,
    abase, kv, fo, loops)``; a loop vertex has any number of edges."""
    n = draw(st.integers(1, 6))
    succs = [draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=3)) for _ in range(n)]
    abase = draw(st.lists(st.integers(0, 50), min_size=n, max_size=n))
    m = draw(st.integers(1, 8))
    kv = draw(st.lists(st.integers(0, n - 1), min_size=m, max_size=m))
    loops = draw(st.lists(st.booleans(), min_size=m, max_size=m))
    degs = [draw(st.integers(1, 3)) if lp else len(succs[a]) for a, lp in zip(kv, loops)]
    asoff = [0]
    for s in succs:
        asoff.append(asoff[-1] + len(s))
    fo = [0]
    for d in degs:
        fo.append(fo[-1] + d)
    return asoff, [w for s in succs for w in s], abase, kv, fo, loops


@FAST
@given(_products())
def test_entered_kernel_equals_a_loop(data):
    import numpy as np

    asoff, astgt, abase, kv, fo, loops = data
    expect = []
    for p, a in enumerate(kv):
        for i in range(fo[p + 1] - fo[p]):
            expect.append(abase[a] if loops[p] else abase[astgt[asoff[a] + i]])
    i32 = np.int32
    out = product_jit._entered(np.array(asoff, i32), np.array(astgt, i32), np.array(abase, i32),
                               np.array(kv, i32), np.array(fo, i32), None,
                               np.array(loops, np.bool_))
    assert out.dtype == np.int32
    assert out.tolist() == expect


@FAST
@given(st.lists(arenas(), min_size=2, max_size=3), tasks(), st.booleans())
def test_one_automaton_over_several_arenas_equals_the_reference(games, dfa, assumed):
    product_jit.warm_up()
    assert product_jit.loaded()
    dbas = [AU.dba_gf("e")] if assumed else None  # one object read over every arena
    for arena, exits in games + games[:1]:
        fast = build_product_game(arena, dfa, dbas, initial=[0], exits=exits, read="all")
        ref = build_product_game_reference(arena, dfa, dbas, initial=[0], exits=exits,
                                           read="all")
        assert game_fields(fast) == game_fields(ref)
