"""The door example of docs/design.md (check (c)), from the JSON fixtures.

Expected values are the ones worked out by hand in the notes, not solver output.
"""

from __future__ import annotations

import dataclasses

import pytest

from hrspec.errors import GameError
from hrspec.solver.assume_admissible import Memory, solve_assume_admissible
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import F_G, GF_SO, door

def sys_moves(game, sol, strategy=None):
    """{vertex name: successor name} over the decisions met from the initial state."""
    st = strategy or sol.strategy
    out = {}
    for m, w in st.decisions(sol.initial):
        out.setdefault(game.arena.names[sol.game.base[m.vertex]], set()).add(game.arena.names[w])
    return out


def test_fixture_is_the_door_of_the_notes():
    g = door()
    a = g.arena
    edges = {(a.names[v], a.names[w]) for v in range(a.num_vertices) for w in a.successors(v)}
    assert edges == {("s0", "e"), ("s0", "lk"), ("e", "so"), ("e", "s0"), ("so", "g"), ("so", "e"),
                     ("g", "g"), ("lk", "lk")}
    assert str(g.task) == "F g" and str(g.assumption) == "G F so"


def test_aa_with_gf_open_waits_and_never_locks():
    g = door()
    sol = solve_assume_admissible(g.arena, F_G, GF_SO, concept="aa", initial=g.initial, read="all")
    assert sol.realizable and sol.reason == ""
    assert sys_moves(g, sol) == {"s0": {"e"}, "so": {"g"}}
    # the value of s0 is 0 (no plain winning strategy) and locking is dominated
    a = g.arena
    s0 = sol.initial[0].vertex
    assert sol.sys_adm.value[s0] == 0
    lk = sol.game.moves[s0][a.index("lk")]
    assert sol.sys_adm.value[lk] == -1 and (s0, lk) in sol.sys_adm.dominated
    rep = CK.check_aa(a, F_G, GF_SO, dataclasses.replace(sol.strategy, blocking=False), list(g.initial))
    assert rep.ok, rep.reason


def test_aa_with_translated_formulas_matches_hand_built_automata():
    g = door()
    sol = solve_assume_admissible(g.arena, ltlf_to_dfa(g.task), ltl_to_dba(g.assumption), concept="aa",
                                  initial=g.initial, read="all")
    assert sol.realizable
    assert sys_moves(g, sol) == {"s0": {"e"}, "so": {"g"}}


def test_a_formula_instead_of_an_automaton_is_refused():
    g = door()
    with pytest.raises(GameError, match="task: expected a DFA or DBA, not the formula 'F g'"):
        solve_assume_admissible(g.arena, g.task, None, initial=g.initial, read="all")
    with pytest.raises(GameError, match="assumption: expected a DFA or DBA, not the formula"):
        solve_assume_admissible(g.arena, F_G, g.assumption, initial=g.initial, read="all")
    with pytest.raises(GameError, match="translate it first"):
        solve_assume_admissible(g.arena, "F g", None, initial=g.initial, read="all")


@pytest.mark.parametrize("concept", ["aa", "winning", "naive"])
def test_assumption_true_is_unrealizable(concept):
    g = door("door_true")
    sol = solve_assume_admissible(g.arena, F_G, None, concept=concept, initial=g.initial, read="all")
    assert not sol.realizable
    assert "s0" in sol.reason and "e" in sol.reason and "forbids" in sol.reason
    # the environment keeps the door closed: e -> s0 is its counter-strategy
    assert {g.arena.names[w] for m, w in sol.env_strategy.items()
            if g.arena.names[sol.game.base[m.vertex]] == "e" and m in sol.env_region} == {"s0"}
    assert {g.arena.index("s0"), g.arena.index("e")} <= sol.env_vertices


def test_winning_ignores_the_assumption():
    g = door()
    sol = solve_assume_admissible(g.arena, F_G, GF_SO, concept="winning", initial=g.initial, read="all")
    assert not sol.realizable and "ignores the assumption" in sol.reason


def test_cooperative_is_realizable():
    for name, ass in (("door_gf", GF_SO), ("door_true", None)):
        g = door(name)
        sol = solve_assume_admissible(g.arena, F_G, ass, concept="cooperative", initial=g.initial, read="all")
        assert sol.realizable
        assert sys_moves(g, sol)["s0"] == {"e"}


def test_naive_is_won_by_locking():
    g = door()
    a = g.arena
    sol = solve_assume_admissible(g.arena, F_G, GF_SO, concept="naive", initial=g.initial, read="all")
    assert sol.realizable
    # locking wins the naive implication (it falsifies the assumption) ...
    lk = sol.game.moves[sol.initial[0].vertex][a.index("lk")]
    assert Memory(lk, 0) not in sol.env_region
    lock = _fixed(sol, {"s0": "lk", "lk": "lk", "so": "g", "g": "g"})
    assert CK.check_implication(a, F_G, GF_SO, lock, list(g.initial)).ok
    # ... but it is not admissible: the checker rejects it as an AA strategy
    assert not CK.check_aa(a, F_G, GF_SO, lock, list(g.initial)).ok
    # where waiting does not win the implication, the naive strategy locks
    g2 = door("door_env_pass")
    sol2 = solve_assume_admissible(g2.arena, F_G, GF_SO, concept="naive", initial=g2.initial, read="all")
    raw = dataclasses.replace(sol2.strategy, blocking=False)
    assert sol2.realizable and sys_moves(g2, sol2, raw)["s0"] == {"lk"}
    # Sol blocks the locking move: lk has system value -1
    assert sol2.move(list(g2.initial)) is None
    aa2 = solve_assume_admissible(g2.arena, F_G, GF_SO, concept="aa", initial=g2.initial, read="all")
    assert not aa2.realizable and "admissible environment" in aa2.reason


def _fixed(sol, table):
    """A memoryless strategy given by vertex names (for the checker)."""
    st = dataclasses.replace(sol.strategy, blocking=False)
    a = sol.game.source

    class Fixed:
        start = staticmethod(st.start)
        advance = staticmethod(st.advance)

        @staticmethod
        def choose(mem):
            return a.index(table[a.names[sol.game.base[mem.vertex]]])

    return Fixed()


def test_move_api_histories_and_done():
    g = door()
    a = g.arena
    sol = solve_assume_admissible(a, F_G, GF_SO, initial="s0", read="all")
    assert sol.concept == "aa"
    assert sol.move(["s0"]) == a.index("e")
    assert sol.move(["s0", "e"], "so") == a.index("g")          # env opened: pass
    assert sol.move(["s0", "e"], "s0") == a.index("e")          # env kept it closed: wait
    assert sol.move(["s0", "e", "so", "g"]) is None             # task done: no move
    assert sol.won(["s0", "e", "so", "g"]) and not sol.won(["s0", "e", "so"])
    m = sol.strategy.start(["s0"])
    m = sol.strategy.advance(m, "e")
    assert sol.move(m, "so") == a.index("g")
    assert sol.move(["s0", "e"]) is None                        # e is the environment's
    with pytest.raises(GameError):
        sol.move(["s0", "g"])                                   # not an edge
    # several initial histories: realizable iff every one is
    sol2 = solve_assume_admissible(a, F_G, GF_SO, initial={"s0", ("s0", "lk")}, read="all")
    assert not sol2.realizable
    assert "no play" in sol2.reason


def test_exits_end_the_play():
    g = door()
    a = g.arena
    # exits at g: the task holds there (g is read), so AA still wins and stops at g
    sol = solve_assume_admissible(a, F_G, GF_SO, initial="s0", exits={"g"}, read="all")
    assert sol.realizable and sol.move(["s0", "e", "so", "g"]) is None
    # an exit without the task is a loss for the system and satisfies the assumption
    sol2 = solve_assume_admissible(a, AU.dfa_eventually("zz"), GF_SO, initial="s0", exits={"g"}, read="all")
    assert not sol2.realizable
