"""Fast paths of the AA pipeline give exactly what the step-by-step constructions give."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import GameError, LimitExceededError
from hrspec.games.arena import Arena, csr_from_lists
from hrspec.games.product import build_product_game
from hrspec.solver.admissibility import values
from hrspec.solver import assume_admissible as aa
from tests.solver import automata as AU
from tests.solver.reference_product import build_product_game_reference
from tests.solver.strategies import arenas, game_fields, tasks

SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


@st.composite
def assumption_lists(draw):
    kind = draw(st.sampled_from(["none", "one", "two", "three"]))
    return {"none": None, "one": [AU.dba_gf("e")], "two": [AU.dba_gf("e1"), AU.dba_gf("e2")],
            "three": [AU.dba_gf("e"), AU.dba_gf("e1"), AU.dba_gf2()]}[kind]




@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumption_lists(), st.sampled_from(["all", "env", "sys"]),
       st.booleans())
def test_fused_product_game_equals_the_reference_construction(game, dfa, dbas, read, two_inits):
    arena, exits = game
    inits = [0, arena.num_vertices - 1] if two_inits else [0]
    fast = build_product_game(arena, dfa, dbas, initial=inits, exits=exits, read=read)
    ref = build_product_game_reference(arena, dfa, dbas, initial=inits, exits=exits, read=read)
    assert game_fields(fast) == game_fields(ref)
    assert fast.arena == ref.arena
    # The cached augmented arena gives the same game a second time.
    again = build_product_game(arena, dfa, dbas, initial=inits, exits=exits, read=read)
    assert game_fields(again) == game_fields(ref)


def test_fused_product_game_errors_match():
    a = Arena.from_csr([0, 1, 0], [0, 1, 2, 3], [1, 2, 0], ["a", "b", "c"],
                       [{"g"}, {"e"}, set()])
    dfa = AU.dfa_eventually("g")
    for build in (aa.build_product_game, build_product_game_reference):
        with pytest.raises(GameError, match="initial vertex 7"):
            build(a, dfa, None, initial=[7])
        with pytest.raises(GameError, match="no initial vertex"):
            build(a, dfa, None, initial=[])
        with pytest.raises(GameError, match="exit 9"):
            build(a, dfa, None, initial=[0], exits=[9])
        with pytest.raises(LimitExceededError):
            build(a, dfa, [AU.dba_gf("e")], initial=[0], read="all", max_vertices=2)


def _reference_aa_parity_game(game, sys_adm, env_adm):
    """The AA reduction written out directly from its docstring."""
    pa = game.arena
    n = pa.num_vertices
    v1, v2 = sys_adm.value, env_adm.value
    succs0, succs1, prio0, prio1 = [], [], [], []
    for s in range(n):
        out = list(pa.successors(s))
        if pa.owner[s] == 0:
            keep = [t for t in out if v1[t] >= v1[s]]
            succs0.append(keep)
            succs1.append([n + t for t in keep])
        else:
            succs0.append([n + t if v2[t] < v2[s] else t for t in out])
            succs1.append([n + t for t in out])
        b1 = game.done[s]
        a = game.goal[s] or s in env_adm.losing or s in env_adm.help
        m = s in sys_adm.losing or s in sys_adm.help
        prio0.append(4 if b1 else 3 if a else 2 if m else 1)
        prio1.append(2 if (b1 or m) else 1)
    off, tgt = csr_from_lists(succs0 + succs1)
    names = [f"{nm}/0" for nm in pa.names] + [f"{nm}/1" for nm in pa.names]
    return Arena.from_csr(bytes(pa.owner) * 2, off, tgt, names, list(pa.labels) * 2), prio0 + prio1


@pytest.mark.slow
@SETTINGS
@given(arenas(), tasks(), assumption_lists(), st.sampled_from(["all", "env"]))
def test_aa_parity_game_matches_its_definition(game, dfa, dbas, read):
    arena, exits = game
    g = build_product_game(arena, dfa, dbas, initial=[0], exits=exits, read=read)
    s1, s2 = aa.system_admissibility(g), aa.environment_admissibility(g)
    got_arena, got_prio = aa.aa_parity_game(g, s1, s2)
    exp_arena, exp_prio = _reference_aa_parity_game(g, s1, s2)
    assert got_arena == exp_arena and got_prio == exp_prio
    assert got_arena.names == exp_arena.names and got_arena.labels == exp_arena.labels


@SETTINGS
@given(arenas(exits=False), st.data(), st.sampled_from(["reach", "buchi"]), st.integers(0, 1))
def test_values_equal_solver_and_cooperative_regions(game, data, kind, player):
    from hrspec.solver.objectives import Buchi, Reach, solve_cooperative, solve_zero_sum

    arena, _ = game
    n = arena.num_vertices
    target = frozenset(data.draw(st.sets(st.integers(0, n - 1))))
    obj = (Reach if kind == "reach" else Buchi)(target, player)
    win = solve_zero_sum(arena, obj).winner
    coop = solve_cooperative(arena, obj).winner
    expected = [1 if win[v] == player else 0 if coop[v] == player else -1 for v in range(n)]
    assert list(values(arena, obj)) == expected
