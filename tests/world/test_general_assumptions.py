"""Assumptions beyond DBA in specs: persistence ``F G open(d)`` and Boolean combinations.

* spec side: what :func:`hrspec.solver.aa_general.assumption_from_ltl` takes loads, the rest is
  a positioned error naming the class (the message texts are also in ``tests/cli/test_messages.py``);
* solving: an assumption whose conjuncts all have DBAs keeps today's path (one DBA, the
  4-priority reduction); otherwise the local game is solved by the Emerson–Lei reduction, and
  on every local game both reductions give the same realizability where they can be compared
  (``G F`` assumptions read as Emerson–Lei ``Inf`` conditions); reduced games fall back to
  explicit ones;
* runs: against every environment kind the plays meet their tasks by the independent checker of
  ``tests/worlds.py``, and the environments keep the assumptions;
* the assumption monitor: a finite prefix never proves ``F G p`` broken; a lasso decides it.
"""

from __future__ import annotations

import random
import re

import pytest

from hrspec.controller.assumptions import check_assumptions
from hrspec.controller.environments import AdmissibleEnv, RandomEnv, ScriptEnv, ScriptEvent
from hrspec.controller.run import run_mission
from hrspec.errors import SpecError
from hrspec.logic.evaluate import holds_lasso
from hrspec.solver.aa_general import Assumption, assumption_from_ltl
from hrspec.solver.assume_admissible import AASolution
from hrspec.solver.emerson_lei import Inf, and_
from hrspec.world import load_reference_spec, load_spec
from hrspec.world.arenas import local_assumptions
from hrspec.world.compiled import CompiledSpec
from hrspec.world.general_aa import GeneralSolution, local_assumption
from hrspec.world.layering import contexts
from hrspec.world.problem import WorldProblem
from tests.worlds import ENV_KINDS, check_tasks, random_world, run_env

REFERENCE = load_reference_spec()
GF_LINE = "assume forall d in doors: G F open(d)"


def _text() -> str:
    from importlib.resources import files

    return files("hrspec.data").joinpath("robot_building.hrs").read_text()


SPECS = {
    "persistence": "forall d in doors: F G open(d)",
    "mixed": "G F open(d1) & G F open(d2) & F G open(d3)",
    "disjunction": "forall d in doors: G F open(d) | F G open(d)",
    "safety or persistence": "G F open(d1) & G F open(d2) & (G open(d3) | F G open(d3))",
}


def _games(problem: WorldProblem):
    """Every (layer, context, target) of the spec's world."""
    from hrspec.world import post

    world = problem.world
    for layer in (0, 1, 2):
        for ctx in contexts(world, layer):
            targets = (ctx,) if layer == 2 else (*post(world, layer, ctx), ctx)
            for target in targets:
                yield layer, str(ctx), target


# --------------------------------------------------------------------------- the spec side


@pytest.mark.parametrize("name", sorted(SPECS))
def test_boolean_combinations_load_with_their_conjuncts(name):
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS[name]}"), "s.hrs")
    assert len(spec.assumptions) == 1 and spec.assumptions[0].conjuncts


@pytest.mark.parametrize("assume, bad", [
    ("G (!open(d1) -> F G open(d2))", "G (open(d1) | F G open(d2))"),
    ("G F open(d1) & G (open(d2) -> F G open(d3))", "G (!open(d2) | F G open(d3))"),
])
def test_what_stays_out_is_a_positioned_error_naming_the_class(assume, bad):
    text = _text().replace(GF_LINE, f"assume {assume}")
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if ln.startswith("assume"))
    with pytest.raises(SpecError) as info:
        load_spec(text, "s.hrs")
    message = str(info.value)
    assert message.startswith(f"s.hrs:{line}:1: assumption `{assume}` is not supported: {bad}: "
                              "neither it nor its negation has a deterministic Büchi automaton")
    assert "Boolean combinations of safety, recurrence (G F) and persistence (F G)" in message


# --------------------------------------------------------------------------- solving


@pytest.mark.parametrize("seed", [None, 0, 1, 2])
def test_dba_assumptions_keep_todays_path(seed):
    spec = REFERENCE if seed is None else load_spec(random_world(random.Random(seed)).text,
                                                    "random.hrs")
    problem = WorldProblem(spec)
    for layer, ctx, target in _games(problem):
        assert not isinstance(problem._assumption(layer, ctx), Assumption)
        assert isinstance(problem.strategy(layer, ctx, target).solution, AASolution)


@pytest.mark.parametrize("name", sorted(SPECS))
def test_non_dba_assumptions_take_the_general_path(name):
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS[name]}"), "s.hrs")
    problem = WorldProblem(spec, share=False)
    general = 0
    for layer, ctx, target in _games(problem):
        kind = type(problem.strategy(layer, ctx, target).solution)
        conjuncts = local_assumptions(spec, layer, ctx)
        expected = isinstance(local_assumption(tuple(conjuncts)), Assumption)
        assert (kind is GeneralSolution) == expected
        general += expected
    assert general > 0


def _gf_as_emerson_lei(conjuncts):
    """The same ``G F`` conjuncts as an Emerson–Lei assumption: one ``Inf`` per conjunct."""
    automata = tuple(a for c in conjuncts for a in assumption_from_ltl(c).automata)
    return Assumption(automata, and_(*(Inf(i) for i in range(len(automata)))))


class _EmersonLeiSpec(CompiledSpec):
    """The compile stage with every local assumption given as an Emerson–Lei assumption."""

    __slots__ = ()

    def local_assumption(self, layer, context):
        conjuncts = self.local_assumptions(layer, context)
        return _gf_as_emerson_lei(conjuncts) if conjuncts else None


def _compare_reductions(spec) -> int:
    """Both reductions on every local game of ``spec`` (explicit arenas): equal realizability
    from every start. Returns how many games had an assumption."""
    old = WorldProblem(spec, share=False, games="explicit")
    new = WorldProblem(spec, share=False, games="explicit", compiled=_EmersonLeiSpec(spec))
    compared = 0
    for layer, ctx, target in _games(old):
        conjuncts = local_assumptions(spec, layer, ctx)
        if not conjuncts:
            continue
        a, b = old.strategy(layer, ctx, target), new.strategy(layer, ctx, target)
        assert isinstance(b.solution, GeneralSolution)
        assert a.solution.realizable == b.solution.realizable, (layer, ctx, target)
        sa, sb = a.solution.strategy, b.solution.strategy
        arena_starts = sorted(b.solution.general.entry)
        for v in arena_starts:  # winning from the same starts
            ma, mb = sa.start([v]), sb.start([v])
            assert (ma in a.solution.env_region) == (mb in b.solution.env_region), (ctx, v)
        compared += 1
    return compared


def test_both_reductions_agree_on_the_reference_spec():
    assert _compare_reductions(REFERENCE) > 0


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_both_reductions_agree_on_random_worlds(seed):
    plan = random_world(random.Random(seed))
    spec = load_spec(plan.text, "random.hrs")
    _compare_reductions(spec)


def test_reduced_games_fall_back_to_explicit_ones():
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS['mixed']}"), "s.hrs")
    reduced = WorldProblem(spec, games="reduced", share=False)
    explicit = WorldProblem(spec, games="explicit", share=False)
    for layer, ctx, target in _games(reduced):
        if isinstance(reduced._assumption(layer, ctx), Assumption):
            assert not reduced._reduces(layer, ctx)
        assert (reduced.strategy(layer, ctx, target).solution.realizable
                == explicit.strategy(layer, ctx, target).solution.realizable)


# --------------------------------------------------------------------------- runs


def _persistent(plan_text: str, rng: random.Random) -> str:
    """The plan's ``G F open(d)`` lines turned into persistence or a disjunction."""
    def repl(m: re.Match) -> str:
        d = m.group(1)
        return rng.choice([f"assume F G open({d})", f"assume G F open({d}) | F G open({d})",
                           f"assume G F open({d})"])

    return re.sub(r"^assume G F open\((\w+)\)$", repl, plan_text, flags=re.M)


@pytest.mark.parametrize("name", sorted(SPECS))
@pytest.mark.parametrize("env", ["random", "admissible"])
def test_reference_runs_end_done_with_monitors_ok(name, env):
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS[name]}"), "s.hrs")
    result = run_mission(spec, env=env, seed=3, steps=400)
    assert result.verdict_line == "verdict: DONE"
    assert result.monitors.ok and result.assumptions.ok
    play = result.controller.play
    assert not check_tasks(spec, play, result.verdict_line)


def test_spiteful_breaks_a_persistence_assumption():
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS['persistence']}"), "s.hrs")
    result = run_mission(spec, env="spiteful", seed=0, steps=60)
    assert result.verdict_line.startswith("verdict: ASSUMPTION BROKEN (assume forall d in doors: "
                                          "F G open(d) (s.hrs:")
    assert "stayed closed" in result.verdict_line


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(8))
def test_random_worlds_with_persistence_against_every_env_kind(seed):
    rng = random.Random(seed)
    plan = random_world(rng)
    text = _persistent(plan.text, rng)
    spec = load_spec(text, "random.hrs")
    for env in ENV_KINDS:  # the scripted kinds open every door for good after the run
        result = run_env(spec, plan, env, seed=seed, steps=300)
        assert result.monitors.ok, (env, result.monitors)
        assert result.assumptions.ok
        play = result.controller.play
        assert not check_tasks(spec, play, result.verdict_line), env


# --------------------------------------------------------------------------- environments


def _atoms(x):
    return frozenset(f"open_{d}" for d in x)


@pytest.mark.parametrize("kind", [RandomEnv, AdmissibleEnv])
@pytest.mark.parametrize("name", sorted(SPECS))
def test_driven_environments_keep_persistence(kind, name):
    spec = load_spec(_text().replace(GF_LINE, f"assume {SPECS[name]}"), "s.hrs")
    doors = tuple(spec.world.doors)
    env = kind(doors, seed=5, bound=4, assumptions=spec.assumptions)
    xs = [env.initial()] + [env.next(k) for k in range(80)]
    formula = spec.assumptions[0].formula
    # from step bound on, a committed component stays inside its disjunct: judged on the tail
    tail = [_atoms(x) for x in xs[10:]]
    if "F G" in SPECS[name] and "|" not in SPECS[name]:
        assert holds_lasso(formula, tail[:-1], tail[-1:]) or all(
            "open_d3" in x for x in tail)
    cont = env.continuation(80)
    if cont is not None:
        word = [_atoms(x) for x in xs] + [_atoms(x) for x in cont[0]]
        assert holds_lasso(formula, word, [_atoms(x) for x in cont[1]])


# --------------------------------------------------------------------------- the monitor


def test_a_finite_prefix_never_proves_persistence_broken():
    spec = load_spec(_text().replace(GF_LINE, "assume F G open(d3)"), "s.hrs")
    closed = [frozenset()] * 30
    unknown = RandomEnv(tuple(spec.world.doors), seed=0, assumptions=spec.assumptions)
    unknown.continuation = lambda n: None  # the future is not known
    report = check_assumptions(spec, closed, unknown)
    assert report.ok and not report.decided


def test_a_lasso_decides_persistence():
    spec = load_spec(_text().replace(GF_LINE, "assume F G open(d3)"), "s.hrs")
    doors = tuple(spec.world.doors)
    shut = ScriptEnv(doors, [ScriptEvent("d3", False, 0, 10 ** 9)])
    xs = [shut.initial()] + [shut.next(k) for k in range(20)]
    report = check_assumptions(spec, [_atoms(x) for x in xs], shut)
    assert not report.ok and "d3" in report.detail
    later = ScriptEnv(doors, [ScriptEvent("d3", False, 0, 12)])  # open for good from 13
    xs = [later.initial()] + [later.next(k) for k in range(20)]
    assert check_assumptions(spec, [_atoms(x) for x in xs], later).ok


# --------------------------------------------------------------------------- the oracle on tiny worlds

TINY = '''spec t
world w {
  floor f1 {
    map """
      ######
      #a@1b#
      ######
    """
    legend {
      a = room alpha
      b = room beta
      1 = door d1
      @ = start in alpha
    }
  }
}
assume ASSUME
task f1: F at(beta)
'''


def _oracle_condition(cond):
    """An Emerson–Lei condition in the oracle's nested-tuple form."""
    from hrspec.solver import emerson_lei as EL

    if isinstance(cond, EL.Inf):
        return ("inf", cond.index)
    if isinstance(cond, EL.Fin):
        return ("fin", cond.index)
    if isinstance(cond, EL.Const):
        return ("true",) if cond.value else ("false",)
    tag = "and" if isinstance(cond, EL.And) else "or"
    return (tag, [_oracle_condition(p) for p in cond.parts])


class _OnProduct:
    """The solver's AA strategy on the assumption product's vertices, as the oracle calls it."""

    def __init__(self, result, n):
        self.s, self.n, self.dom = result.strategy, n, result.env_adm.dominated
        self.owner = result.game.owner

    def start(self, v):
        return self.s.start(v)

    def advance(self, m, w):
        copy, v = divmod(self.s.base[m], self.n)
        if self.owner[v] == 1 and (v, w) in self.dom:
            copy = 1
        return self.s.advance(m, copy * self.n + w)

    def choose(self, m):
        c = self.s.choose(m)
        return None if c is None else c % self.n


@pytest.mark.parametrize("assume", [
    "F G open(d1)", "G F open(d1) | F G open(d1)", "G open(d1) | F G open(d1)",
    pytest.param("F G !open(d1)", marks=pytest.mark.slow),  # unrealizable: the brute force runs
    pytest.param("F G open(d1) & G F !open(d1)", marks=pytest.mark.slow)])
def test_tiny_world_strategies_are_aa_winning_for_the_oracle(assume):
    """Every room game of a tiny world (the oracle's Muller regions over vertex sets are
    exponential: products of at most 16 vertices): from every start the solver wins, its
    strategy on the product is AA-winning by the brute-force oracle's definitions; from every
    other start the oracle finds no positional AA-winning strategy (when the class is small
    enough)."""
    from hrspec.solver.aa_general import _objectives
    from tests.oracles import aa_general as OR

    spec = load_spec(TINY.replace("ASSUME", assume), "t.hrs")
    problem = WorldProblem(spec, share=False)
    checked = 0
    for layer, ctx, target in _games(problem):
        sol = problem.strategy(layer, ctx, target).solution
        if not isinstance(sol, GeneralSolution):
            continue
        g = sol.general
        ap = g.assumption_product.arena
        n = ap.num_vertices
        if n > 16:
            continue
        phi1, phi2 = _objectives(g.product, g.assumption_product,
                                 problem._assumption(layer, ctx))
        win1 = lambda inf, s=phi1: OR.holds(_oracle_condition(s.condition), s.sets, inf)  # noqa: E731
        win2 = lambda inf, s=phi2: OR.holds(_oracle_condition(s.condition), s.sets, inf)  # noqa: E731
        owner = list(ap.owner)
        succ = [list(ap.successors(v)) for v in range(n)]
        adm1, adm2 = OR.Adm(owner, succ, OR.SYS, win1), OR.Adm(owner, succ, OR.ENV, win2)
        for v, b in sorted(g.entry.items()):
            if v in g.winning:
                ok, why = OR.check_aa(owner, succ, win1, win2, _OnProduct(g.result, n), b,
                                      adm1, adm2)
                assert ok, (layer, ctx, target, v, why)
            else:
                assert OR.brute_force_aa(owner, succ, win1, win2, b) in (None, "too many")
            checked += 1
    assert checked > 0


def test_compile_writes_the_automata_of_a_persistence_conjunct(tmp_path):
    import json

    from hrspec.cli import main

    src = tmp_path / "s.hrs"
    src.write_text(_text().replace(GF_LINE, f"assume {SPECS['mixed']}"))
    assert main(["compile", str(src), "-O", str(tmp_path / "out")]) == 0
    first = json.loads((tmp_path / "out" / "assumptions" / "0.json").read_text())
    assert first["formula"] == "G F open_d1" and "condition" not in first
    fg = json.loads((tmp_path / "out" / "assumptions" / "2.0.json").read_text())
    assert fg["formula"] == "F G open_d3" and fg["condition"] == "Fin(0)"
    assert not (tmp_path / "out" / "assumptions" / "2.json").exists()
