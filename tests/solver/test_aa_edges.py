"""The AA parity game built by the compiled edge kernel (``product_jit.aa_edges``, used by
``assume_admissible._aa_parity_arrays``) equals the pure-Python construction of
:func:`hrspec.solver.assume_admissible.aa_parity_game`, with and without copy 1."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.games import product_jit
from hrspec.games.product import build_product_game
from hrspec.solver import assume_admissible as aa
from tests.solver import automata as AU
from tests.solver.strategies import arenas, tasks


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(arenas(), tasks(), st.sampled_from([None, "e", "e2"]), st.sampled_from(["all", "env"]),
       st.booleans())
def test_compiled_aa_parity_game_equals_python(game, dfa, atom, read, full):
    product_jit.warm_up()
    assert product_jit.loaded()
    arena, exits = game
    dbas = None if atom is None else [AU.dba_gf(atom)]
    g = build_product_game(arena, dfa, dbas, initial=[0], exits=exits, read=read)
    s1, s2 = aa.system_admissibility(g), aa.environment_admissibility(g)
    fast_arena, fast_prio = aa._aa_parity_arrays(g, s1, s2, full)
    saved = aa._compiled
    aa._compiled = lambda: None  # type: ignore[assignment]  # the pure-Python path
    try:
        slow_arena, slow_prio = aa.aa_parity_game(g, s1, s2, full=full)
    finally:
        aa._compiled = saved  # type: ignore[assignment]
    assert list(fast_prio) == list(slow_prio)
    assert fast_arena == slow_arena
    assert list(fast_arena.succ_offsets) == list(slow_arena.succ_offsets)
    assert list(fast_arena.succ_targets) == list(slow_arena.succ_targets)
    assert list(fast_arena.pred_offsets) == list(slow_arena.pred_offsets)
    assert list(fast_arena.pred_sources) == list(slow_arena.pred_sources)
    assert list(fast_arena.names) == list(slow_arena.names)
    assert bytes(fast_arena.owner) == bytes(slow_arena.owner)
