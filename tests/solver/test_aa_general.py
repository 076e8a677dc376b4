"""Assume-admissible synthesis for Emerson–Lei assumptions against the brute-force oracle.

* values of both players equal the oracle's (zero-sum Muller regions over vertex sets,
  cooperative plays as strongly connected sets);
* soundness: from every vertex the solver calls winning, its strategy is AA-winning per
  the oracle (no dominated move; every outcome in ``Φ_1^adm ∧ (Φ_2^adm ⇒ φ1)`` read from
  the definitions);
* completeness: where the brute force finds an AA-winning strategy (positional on vertex ×
  "the environment took a dominated move"), the solver says winning;
* with a conjunction of ``G F`` assumptions the answer equals :func:`hrspec.solver.assume_admissible.solve_assume_admissible`'s.
"""

from __future__ import annotations

import random

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hrspec.automata.dfa import DBA
from hrspec.errors import GameError, UnsupportedFormulaError
from hrspec.games.arena import Arena
from hrspec.logic import ast as A
from hrspec.solver import emerson_lei as EL
from hrspec.solver.aa_general import (Assumption, assumption_from_ltl, el_values, solve_aa_el,
                                      solve_aa_general)
from hrspec.solver.assume_admissible import solve_assume_admissible as solve
from tests.oracles import aa_general as OR
from tests.solver.el_strategies import arena_of, objectives, tiny_games, to_condition
from tests.solver import automata as AU
from tests.solver import checker as CK
from tests.solver.strategies import random_labelled_arena


@st.composite
def aa_cases(draw, max_vertices=6):
    owner, succ = draw(tiny_games(max_vertices=max_vertices))
    n = len(owner)
    s1, c1 = draw(objectives(n, max_sets=2))
    s2, c2 = draw(objectives(n, max_sets=2))
    return owner, succ, (s1, c1), (s2, c2)


def _solve(owner, succ, phi1, phi2):
    arena = arena_of(owner, succ)
    o1 = EL.EmersonLei(tuple(phi1[0]), to_condition(phi1[1]), 0)
    o2 = EL.EmersonLei(tuple(phi2[0]), to_condition(phi2[1]), 1)
    return solve_aa_el(arena, o1, o2)


def _win(phi):
    sets, cond = phi
    return lambda inf: OR.holds(cond, sets, inf)


class _OnArena:
    """The solver's AA strategy, its memory followed on arena vertices."""

    def __init__(self, result, n):
        self.s, self.n, self.dom = result.strategy, n, result.env_adm.dominated
        self.owner = result.game.owner

    def start(self, v):
        return self.s.start(v)

    def advance(self, m, w):
        copy, v = divmod(self.s.base[m], self.n)
        if self.owner[v] == OR.ENV and (v, w) in self.dom:
            copy = 1
        return self.s.advance(m, copy * self.n + w)

    def choose(self, m):
        c = self.s.choose(m)
        return None if c is None else c % self.n


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(aa_cases())
def test_values_match_the_oracle(case):
    owner, succ, phi1, phi2 = case
    arena = arena_of(owner, succ)
    for player, phi in ((0, phi1), (1, phi2)):
        obj = EL.EmersonLei(tuple(phi[0]), to_condition(phi[1]), player)
        assert list(el_values(arena, obj)) == OR.Adm(owner, succ, player, _win(phi)).value


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(aa_cases())
def test_the_strategy_is_aa_winning(case):
    owner, succ, phi1, phi2 = case
    res = _solve(owner, succ, phi1, phi2)
    strat = _OnArena(res, len(owner))
    for v in range(len(owner)):
        if res.winning[v]:
            ok, why = OR.check_aa(owner, succ, _win(phi1), _win(phi2), strat, v)
            assert ok, (v, why)


def _random_case(rng):
    n = rng.randint(1, 5)
    owner = [rng.randint(0, 1) for _ in range(n)]
    succ = [sorted(set(rng.randrange(n) for _ in range(rng.randint(1, 3)))) for _ in range(n)]

    def cond(k, depth=2):
        if depth == 0 or rng.random() < 0.35:
            return (rng.choice(["inf", "fin"]), rng.randrange(k))
        return (rng.choice(["and", "or"]), [cond(k, depth - 1) for _ in range(2)])

    def phi():
        k = rng.randint(1, 2)
        return [frozenset(v for v in range(n) if rng.random() < 0.4) for _ in range(k)], cond(k)

    return owner, succ, phi(), phi()


def test_brute_force_finds_nothing_the_solver_misses():
    rng = random.Random(11)
    checked = found = 0
    for _ in range(250):
        owner, succ, phi1, phi2 = _random_case(rng)
        res = _solve(owner, succ, phi1, phi2)
        for v in range(len(owner)):
            strat = OR.brute_force_aa(owner, succ, _win(phi1), _win(phi2), v, max_strategies=256)
            if strat == "too many":
                continue
            checked += 1
            if strat is not None:
                found += 1
                assert res.winning[v], (owner, succ, phi1, phi2, v)
    assert checked >= 300 and found >= 60, (checked, found)


def test_the_environment_objective_matters_beyond_buchi():
    """Persistence ``F G ¬bad`` as the assumption: the environment at ``x`` meets it only by
    moving to ``win``, so ``x -> bad`` is dominated and AA wins ``G F win``; under the
    recurrence ``G F bad`` (its negation) the environment goes to ``bad`` and AA loses."""
    arena = Arena.from_edges([("x", 1), ("bad", 0), ("win", 0)],
                             [("x", "bad"), ("x", "win"), ("bad", "bad"), ("win", "win")])
    task = EL.EmersonLei(({2},), EL.Inf(0), 0)
    persist = EL.EmersonLei(({1},), EL.Fin(0), 1)
    res = solve_aa_el(arena, task, persist)
    assert res.winning[0] == 1 and (0, 1) in res.env_adm.dominated
    recur = EL.EmersonLei(({1},), EL.Inf(0), 1)
    assert solve_aa_el(arena, task, recur).winning[0] == 0
    assert solve_aa_el(arena, task, None).winning[0] == 0


# --------------------------------------------------------------------------- on products


def test_gf_conjunctions_agree_with_the_buchi_reduction():
    rng = random.Random(3)
    compared = 0
    for _ in range(100):
        arena = random_labelled_arena(rng)
        task = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b"), AU.dba_gf("g")])
        k = rng.randint(0, 2)
        dbas = [AU.dba_gf("e"), AU.dba_gf("f")][:k]
        read = rng.choice(["all", "env"])
        exits = [v for v in range(1, arena.num_vertices) if rng.random() < 0.15]
        ass = Assumption(tuple(dbas), EL.And(tuple(EL.Inf(i) for i in range(k)))) if k else None
        for v in range(arena.num_vertices):
            if v in exits:
                continue
            old = solve(arena, task, dbas or None, concept="aa", initial=v, read=read, exits=exits)
            new = solve_aa_general(arena, task, ass, initial=[v], read=read, exits=exits)
            assert old.realizable == new.realizable, (v, read, exits, task.label, k)
            compared += 1
    assert compared > 200


def test_product_strategies_pass_the_independent_checker():
    """Finite tasks under ``G F`` assumptions: the product-level strategy, judged by
    ``tests/solver/checker.py`` (which builds its own product)."""
    rng = random.Random(9)
    wins = 0
    for _ in range(120):
        arena = random_labelled_arena(rng, 5)
        dfa = rng.choice([AU.dfa_eventually("g"), AU.dfa_sequence("a", "b")])
        dbas = [AU.dba_gf("e")]
        sol = solve_aa_general(arena, dfa, Assumption(tuple(dbas), EL.Inf(0)), initial=[0], read="all")
        if sol.realizable:
            wins += 1
            rep = CK.check_aa(arena, dfa, dbas, sol.strategy, [0])
            assert rep.ok, rep.reason
    assert wins >= 10


def _state_automaton(atom: str) -> DBA:
    """Accepting after a letter with ``atom``: its state is a function of the last letter."""
    return AU.from_function(DBA, [atom], 2, 0, {1}, lambda q, a: 1 if atom in a else 0, label=atom)


@settings(max_examples=150, deadline=None)
@given(st.integers(0, 10 ** 9), st.sampled_from(["inf", "fin"]), st.sampled_from(["inf", "fin"]),
       st.sampled_from(["and", "or"]))
def test_products_reduce_to_the_arena_game(seed, k1, k2, op):
    """With every letter read and automata that remember the last letter only, the product
    is the arena itself: ``solve_aa_general`` must equal ``solve_aa_el`` on vertex sets, and
    its strategy must be AA-winning for the oracle on the arena."""
    rng = random.Random(seed)
    arena = random_labelled_arena(rng)
    n = arena.num_vertices
    cond = (op, [(k1, 0), (k2, 1)])
    ass = Assumption((_state_automaton("e"), _state_automaton("f")), to_condition(cond))
    lab = arena.labels
    sets = [frozenset(v for v in range(n) if "e" in lab[v]), frozenset(v for v in range(n) if "f" in lab[v])]
    task = EL.EmersonLei((frozenset(v for v in range(n) if "g" in lab[v]),), EL.Inf(0), 0)
    flat = solve_aa_el(arena, task, EL.EmersonLei(tuple(sets), to_condition(cond), 1))
    owner = list(arena.owner)
    succ = [list(arena.successors(v)) for v in range(n)]
    win1 = _win(([task.sets[0]], ("inf", 0)))
    win2 = _win((sets, cond))
    for v in range(n):
        sol = solve_aa_general(arena, AU.dba_gf("g"), ass, initial=[v], read="all")
        assert sol.realizable == bool(flat.winning[v]), v
        if sol.realizable:
            ok, why = OR.check_aa(owner, succ, win1, win2, _FromHistory(sol.strategy), v)
            assert ok, (v, why)


class _FromHistory:
    """A product-level strategy started from one vertex, as the oracle calls it."""

    def __init__(self, strategy):
        self.s = strategy

    def start(self, v):
        return self.s.start([v])

    def advance(self, m, w):
        return self.s.advance(m, w)

    def choose(self, m):
        return self.s.choose(m)


# --------------------------------------------------------------------------- assumptions from LTL


def test_assumption_classes_from_ltl():
    p, q = A.atom("p"), A.atom("q")
    gf = assumption_from_ltl(A.always(A.eventually(p)))
    assert gf.condition == EL.Inf(0) and len(gf.automata) == 1
    fg = assumption_from_ltl(A.eventually(A.always(p)))
    assert fg.condition == EL.Fin(0)
    # F G p holds iff the automaton of its negation G F !p accepts finitely often
    assert fg.automata[0].accepts_lasso([], [frozenset()]) and not fg.automata[0].accepts_lasso([], [{"p"}])
    mix = assumption_from_ltl(A.or_(A.always(A.eventually(p)), A.eventually(A.always(q))))
    assert mix.condition == EL.Or((EL.Inf(0), EL.Fin(1)))
    # G q & F G p is a persistence property as a whole: one automaton (for F !q | G F !p)
    safe = assumption_from_ltl(A.and_(A.always(q), A.eventually(A.always(p))))
    assert safe.condition == EL.Fin(0) and len(safe.automata) == 1
    assert safe.automata[0].accepts_lasso([{"p"}], [{"p"}]) and not safe.automata[0].accepts_lasso([], [{"p", "q"}])
    # G F p & F G q is neither: one automaton each
    both = assumption_from_ltl(A.and_(A.always(A.eventually(p)), A.eventually(A.always(q))))
    assert both.condition == EL.And((EL.Inf(0), EL.Fin(1)))


def test_outside_the_boolean_closure_is_an_error_naming_the_class():
    p, q = A.atom("p"), A.atom("q")
    nested = A.always(A.implies(p, A.eventually(A.always(q))))
    with pytest.raises(UnsupportedFormulaError, match="Boolean combinations of safety, recurrence"):
        assumption_from_ltl(nested)


def test_bad_assumptions_are_game_errors():
    with pytest.raises(GameError, match="names automaton 1"):
        Assumption((AU.dba_gf("e"),), EL.Inf(1))
    with pytest.raises(GameError, match="not a deterministic automaton"):
        Assumption(("x",), EL.TRUE)
    arena = Arena.from_edges([("a", 0)], [("a", "a")])
    with pytest.raises(GameError, match="must be an Assumption"):
        solve_aa_general(arena, AU.dfa_eventually("g"), [AU.dba_gf("e")])


def test_merged_products_give_the_same_answers_and_moves():
    """A task product built with ``merge=True`` (equivalent vertices merged) is solved alike,
    and the strategy, judged by the synthesis checker, still names the vertex entered."""
    from hrspec.games.product import build_product_game
    rng = random.Random(21)
    merged_some = wins = 0
    for _ in range(80):
        arena = random_labelled_arena(rng, 6)
        dfa = AU.dfa_eventually("g")
        ass = Assumption((AU.dba_gf("e"),), EL.Inf(0))
        plain = solve_aa_general(arena, dfa, ass, initial=[0], read="all")
        game = build_product_game(arena, dfa, None, initial=[0], read="all", merge=True)
        merged_some += game.merged and game.num_vertices < plain.product.num_vertices
        merged = solve_aa_general(game, None, ass)
        assert plain.realizable == merged.realizable
        if merged.realizable:
            wins += 1
            b, copy = merged.strategy.position(merged.strategy.start([0]))
            assert copy == 0 and merged.result.sys_adm.value[b] >= 0
            rep = CK.check_aa(arena, dfa, [AU.dba_gf("e")], merged.strategy, [0])
            assert rep.ok, rep.reason
    assert merged_some >= 5 and wins >= 10, (merged_some, wins)
