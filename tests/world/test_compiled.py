"""The compile stage (``hrspec.world.compiled``): every automaton of a spec against the
reference trace semantics of ``tests/oracles/semantics.py`` on every short word over its atoms
(and on random longer ones), each formula translated once, the same automata whatever the
order they are asked for in."""

from __future__ import annotations

import dataclasses
import itertools
from collections import Counter

import pytest
from hypothesis import given, settings, strategies as st

import hrspec.world.compiled as compiled_module
from hrspec.errors import LimitExceededError
from hrspec.logic.ast import and_, atoms_of
from hrspec.world import (contexts, load_reference_spec, load_spec, local_game,
                          observed_assumption, post)
from hrspec.world.compiled import CompiledSpec, compile_spec, expectation_formula
from tests.oracles.semantics import ltl_holds_lasso, ltlf_holds

SMALL = '''spec small
world w {
  floor f1 {
    map """
      ########
      #aa@1bb#
      #aa#bbb#
      ##2#####
      #cc^c###
      ########
    """
    legend {
      a = room a
      b = room b
      c = room c
      1 = door d1
      2 = door d2
      ^ = stair st in c
      @ = start in a
    }
  }
  floor f2 {
    map """
      ######
      #^eKe#
      ######
    """
    legend {
      e = room e
      ^ = stair st in e
      K = item key in e
    }
  }
}
assume forall d in doors: G F open(d)
assume G (!open(d1) -> X open(d1))
task w: F (at(f2) & holding(key)) | G at(f1)
task f1: F at(c)
task f2: F holding(key)
task a: F open(d1)
task b: F open(d1)
task e: F holding(key)
scenario s {
  expect eventually at(c)
  expect never at(b)
  expect always !holding(key) | at(f2)
}
'''

STAY = "#stay"
#: Most words of one length enumerated per automaton (all words up to the longest length whose
#: count stays within it; never fewer than lengths 0..2).
WORDS = 5000


@pytest.fixture(scope="module", params=["small", "reference"])
def spec(request):
    return load_spec(SMALL, "small.hrs") if request.param == "small" else load_reference_spec()


def every_context(spec):
    return [(layer, ctx) for layer in (0, 1, 2) for ctx in contexts(spec.world, layer)]


def letters(atoms) -> list[frozenset[str]]:
    atoms = sorted(atoms)
    return [frozenset(c) for n in range(len(atoms) + 1) for c in itertools.combinations(atoms, n)]


def words(atoms, longest: int = 4):
    """Every word over the letters of ``atoms`` up to the longest length that keeps the count
    of that length within :data:`WORDS` (at least 2, at most ``longest``)."""
    alphabet = letters(atoms)
    n = 2
    while n < longest and len(alphabet) ** (n + 1) <= WORDS:
        n += 1
    for k in range(n + 1):
        yield from (list(w) for w in itertools.product(alphabet, repeat=k))


# ---------------------------------------------------------------------------- the set definitions


def ctx(name: str) -> str:
    return f"ctx:{name}"


def local_spec_holds(task, context, target, semantics, stays, word) -> bool:
    """φ·ψ by its definition (docs/semantics.md, "Task semantics"): letters carrying the stay
    atom are no letters; towards ν' ≠ ν a non-empty inside part then one exit letter (outside ν,
    inside ν'), stay and h^l every letter inside; the task on the inside part (whole) or on a
    non-empty prefix of it (prefix)."""
    if stays:
        word = [a for a in word if STAY not in a]
    if target in (None, context):
        part = word
    else:
        if not word or ctx(context) in word[-1] or ctx(target) not in word[-1]:
            return False
        part = word[:-1]
    if not part or not all(ctx(context) in a for a in part):
        return False
    if semantics == "whole":
        return ltlf_holds(task, part)
    return any(ltlf_holds(task, part[:i]) for i in range(1, len(part) + 1))


def local_atoms(task, context, target, stays) -> set[str]:
    """The atoms a local specification may read: the task's, the context atoms of the context
    and the target, and the stay atom."""
    stay = {STAY} if stays else set()
    return set(atoms_of(task)) | {ctx(context), ctx(target or context)} | stay


def expected_local_assumptions(spec, layer, context):
    """The conjuncts over the context's own variables, read on observed doors on a floor."""
    own = set(local_game(spec.world, layer, context).env_atoms)
    picked = [c for c in spec.assumption_conjuncts if atoms_of(c) <= own]
    return tuple(observed_assumption(c) if layer == 1 else c for c in picked)


def lassos(atoms):
    alphabet = letters(atoms)
    for n in range(3):
        for m in range(1, 3):
            for p in itertools.product(alphabet, repeat=n):
                for loop in itertools.product(alphabet, repeat=m):
                    yield list(p), list(loop)


# ---------------------------------------------------------------------------- automata vs oracle


def test_task_dfas_agree_with_the_trace_semantics(spec):
    c = compile_spec(spec)
    for layer, context in every_context(spec):
        dfa, formula = c.task_dfa(layer, context), spec.task(context)
        assert set(dfa.atoms) == set(atoms_of(formula))
        for w in words(dfa.atoms):
            assert dfa.accepts(w) == ltlf_holds(formula, w), (context, w)


def test_assumption_dbas_agree_with_the_lasso_semantics(spec):
    c = compile_spec(spec)
    dbas = c.conjunct_dbas()
    assert len(dbas) == len(spec.assumption_conjuncts)
    for dba, formula in zip(dbas, spec.assumption_conjuncts):
        for p, loop in lassos(dba.atoms):
            want = ltl_holds_lasso(formula, p, loop)
            assert dba.accepts_lasso(p, loop) == want, (formula, p, loop)
    for layer, context in every_context(spec):
        conjuncts = expected_local_assumptions(spec, layer, context)
        assert c.local_assumptions(layer, context) == conjuncts
        dba = c.assumption_dba(layer, context)
        if not conjuncts:
            assert dba is None
            continue
        for p, loop in lassos(dba.atoms):
            want = all(ltl_holds_lasso(f, p, loop) for f in conjuncts)
            assert dba.accepts_lasso(p, loop) == want, (context, p, loop)


@pytest.mark.parametrize("semantics", ["whole", "prefix"])
def test_local_specs_agree_with_the_set_definition(spec, semantics):
    c = compile_spec(spec)
    for layer, context in every_context(spec):
        task = spec.task(context)
        targets = (*post(spec.world, layer, context), context) if layer < 2 else (context,)
        assert c.targets(layer, context) == targets
        for target, stays in itertools.product((*targets, None), (False, True)):
            aut = c.local_spec(layer, context, target, semantics, stays=stays)
            alphabet = local_atoms(task, context, target, stays)
            assert set(aut.atoms) <= alphabet
            for w in words(alphabet, longest=3):
                want = local_spec_holds(task, context, target, semantics, stays, w)
                assert aut.accepts(w) == want, (context, target, stays, w)


def test_expectation_dfas_agree_with_the_trace_semantics():
    spec = load_spec(SMALL, "small.hrs")
    c = compile_spec(spec)
    kinds = set()
    for e in spec.scenarios[0].expectations:
        kinds.add(e.kind)
        dfa = c.expectation_dfa(e)
        for w in words(dfa.atoms):
            holds = [ltlf_holds(e.formula, w, i) for i in range(len(w))]
            want = {"eventually": any(holds), "always": all(holds),
                    "never": not any(holds)}[e.kind]
            assert dfa.accepts(w) == want, (e, w)
    assert kinds == {"eventually", "always", "never"}


_SMALL_COMPILED = compile_spec(load_spec(SMALL, "small.hrs"))


@settings(max_examples=200, deadline=None)
@given(st.data())
def test_automata_agree_with_the_oracles_on_longer_random_words(data):
    spec = load_spec(SMALL, "small.hrs")
    c = _SMALL_COMPILED
    layer, context = data.draw(st.sampled_from(every_context(spec)))
    target = data.draw(st.sampled_from((*c.targets(layer, context), None)))
    semantics = data.draw(st.sampled_from(["whole", "prefix"]))
    stays = data.draw(st.booleans())
    aut = c.local_spec(layer, context, target, semantics, stays=stays)
    alphabet = letters(local_atoms(spec.task(context), context, target, stays) | {ctx("f2.e")})
    word = data.draw(st.lists(st.sampled_from(alphabet), max_size=8))
    assert aut.accepts(word) == local_spec_holds(spec.task(context), context, target,
                                                 semantics, stays, word)
    task = c.task_dfa(layer, context)
    assert task.accepts([a & set(task.atoms) for a in word]) == ltlf_holds(
        spec.task(context), [a & set(task.atoms) for a in word])



# ---------------------------------------------------------------------------- one translation each


def _counting(monkeypatch):
    calls: dict[str, Counter] = {"ltlf": Counter(), "ltl": Counter()}
    real_dfa, real_dba = compiled_module.ltlf_to_dfa, compiled_module.ltl_to_dba

    def dfa(formula, **kw):
        calls["ltlf"][formula] += 1
        return real_dfa(formula, **kw)

    def dba(formula, **kw):
        calls["ltl"][formula] += 1
        return real_dba(formula, **kw)

    monkeypatch.setattr(compiled_module, "ltlf_to_dfa", dfa)
    monkeypatch.setattr(compiled_module, "ltl_to_dba", dba)
    return calls


def test_each_distinct_formula_is_translated_once(spec, monkeypatch):
    calls = _counting(monkeypatch)
    c = compile_spec(spec, eager=True)
    tasks = {spec.task(context) for _, context in every_context(spec)}
    expectations = {expectation_formula(e) for s in spec.scenarios for e in s.expectations}
    assert set(calls["ltlf"]) == tasks | expectations
    local = {and_(*fs) for fs in (expected_local_assumptions(spec, layer, context)
                                  for layer, context in every_context(spec)) if fs}
    assert set(calls["ltl"]) == set(spec.assumption_conjuncts) | local
    assert set(calls["ltlf"].values()) == {1} and set(calls["ltl"].values()) == {1}
    assert c.translations == len(calls["ltlf"]) + len(calls["ltl"])
    c.build_all("prefix")
    for layer, context in every_context(spec):
        c.local_spec(layer, context, None, "prefix", stays=True)
    assert set(calls["ltlf"].values()) == {1} and set(calls["ltl"].values()) == {1}


def test_contexts_with_the_same_task_share_one_automaton():
    c = compile_spec(load_spec(SMALL, "small.hrs"))
    assert c.task_dfa(0, "f1.a") is c.task_dfa(0, "f1.b")              # F open(d1) twice
    assert c.task_dfa(1, "f2") is c.task_dfa(0, "f2.e")                # F holding(key) twice
    assert c.local_spec(0, "f1.a", "f1.b") is c.local_spec(0, "f1.a", "f1.b")
    assert c.local_spec(0, "f1.a", None) is c.local_spec(0, "f1.a", "f1.a")  # h^l = stay


def test_lazy_entries_are_built_on_request_only(monkeypatch):
    calls = _counting(monkeypatch)
    spec = load_spec(SMALL, "small.hrs")
    c = compile_spec(spec)
    assert c.translations == 0 and not calls["ltlf"] and not calls["ltl"]
    c.local_spec(1, "f1", "f2", stays=True)
    assert set(calls["ltlf"]) == {spec.task("f1")} and not calls["ltl"]


def test_two_compilations_are_independent_and_equal(spec):
    a = compile_spec(spec)
    pairs = list(reversed(every_context(spec)))
    for layer, context in pairs:  # another order than build_all's
        for target in reversed(a.targets(layer, context)):
            a.local_spec(layer, context, target, stays=layer > 0)
        a.assumption_dba(layer, context)
    b = compile_spec(spec, eager=True)
    assert a._built is not b._built
    for layer, context in every_context(spec):
        assert a.task_dfa(layer, context) == b.task_dfa(layer, context)
        assert a.assumption_dba(layer, context) == b.assumption_dba(layer, context)
        for target in a.targets(layer, context):
            for stays in (False, True):
                x = a.local_spec(layer, context, target, stays=stays)
                y = b.local_spec(layer, context, target, stays=stays)
                assert (x.atoms, x.initial, x.accepting, x.edges, x.label) == \
                       (y.atoms, y.initial, y.accepting, y.edges, y.label)
    assert a.conjunct_dbas() == b.conjunct_dbas()
    assert a == b


# ---------------------------------------------------------------------------- bad use


def test_bad_arguments_are_refused():
    spec = load_spec(SMALL, "small.hrs")
    c = compile_spec(spec)
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.spec = spec  # type: ignore[misc]
    with pytest.raises(ValueError, match="not a context of layer 0"):
        c.task_dfa(0, "f1")
    with pytest.raises(ValueError, match="layer"):
        c.task_dfa(3, "w")
    with pytest.raises(ValueError, match="not a target"):
        c.local_spec(0, "f1.b", "f1.c")
    with pytest.raises(ValueError, match="semantics"):
        c.local_spec(0, "f1.b", "f1.a", "both")
    with pytest.raises(TypeError):
        CompiledSpec("spec")  # type: ignore[arg-type]
    for bad in (0, -3, True, 2.5):
        with pytest.raises(ValueError, match="max_states"):
            CompiledSpec(spec, bad)  # type: ignore[arg-type]


def test_the_translators_limits_apply():
    c = compile_spec(load_spec(SMALL, "small.hrs"), max_states=1)
    with pytest.raises(LimitExceededError):
        c.task_dfa(0, "f1.a")
    assert c.translations == 0


def test_matches_ignores_the_task_semantics_only():
    spec = load_spec(SMALL, "small.hrs")
    c = compile_spec(spec)
    assert c.matches(spec) and c.matches(spec.with_semantics("prefix"))
    assert not c.matches(load_reference_spec())


# ---------------------------------------------------------------------------- an (ltl) top task

LTL_TOP = SMALL.replace("task w: F (at(f2) & holding(key)) | G at(f1)",
                        "task w (ltl): G F at(f2) & G F at(f1)")


def test_an_ltl_top_task_is_a_dba_and_has_no_local_spec(monkeypatch):
    calls = _counting(monkeypatch)
    spec = load_spec(LTL_TOP, "ltl_top.hrs")
    c = compile_spec(spec, eager=True)
    formula = spec.task("w")
    assert c.infinite(2, "w") and not c.infinite(1, "f1")
    dba = c.task_automaton(2, "w")
    for p, loop in lassos(dba.atoms):
        assert dba.accepts_lasso(p, loop) == ltl_holds_lasso(formula, p, loop), (p, loop)
    assert calls["ltl"][formula] == 1 and formula not in calls["ltlf"]
    assert c.task_automaton(1, "f1") is c.task_dfa(1, "f1")
    with pytest.raises(ValueError, match="ltl"):
        c.task_dfa(2, "w")
    with pytest.raises(ValueError, match="ltl"):
        c.local_spec(2, "w", None)


# ---------------------------------------------------------------------------- beyond DBA

PERSISTENT = SMALL.replace("assume G (!open(d1) -> X open(d1))", "assume F G open(d2)")


def test_assumptions_beyond_dba_are_general_assumptions():
    from hrspec.errors import UnsupportedFormulaError
    from hrspec.solver.aa_general import Assumption
    from hrspec.world.general_aa import local_assumption

    spec = load_spec(PERSISTENT, "persistent.hrs")
    c = compile_spec(spec, eager=True)
    fg = spec.assumption_conjuncts.index(next(f for f in spec.assumption_conjuncts
                                              if "F G" in str(f)))
    assert c.conjunct_dba(fg) is None
    with pytest.raises(UnsupportedFormulaError):
        c.conjunct_dbas()
    general = c.local_assumption(0, "f1.c")                  # G F open(d2) & F G open(d2)
    assert isinstance(general, Assumption) and general is c.local_assumption(0, "f1.c")
    assert general == local_assumption(c.local_assumptions(0, "f1.c"))
    with pytest.raises(UnsupportedFormulaError):
        c.assumption_dba(0, "f1.c")
    assert c.local_assumption(0, "f1.b") is c.assumption_dba(0, "f1.b")   # G F open(d1) only
    assert c.local_assumption(2, "w") is None


# ---------------------------------------------------------------------------- consumers


def test_runs_read_their_automata_from_one_compile_stage(monkeypatch):
    from hrspec.controller.run import run_mission
    from hrspec.controller.scenarios import run_scenario
    from hrspec.world.problem import WorldProblem, WorldStrategy

    spec = load_spec(SMALL, "small.hrs")
    alone = run_mission(spec, env="random", seed=3)      # compiles for itself
    calls = _counting(monkeypatch)
    c = compile_spec(spec)
    runs = [run_mission(spec, env="random", seed=seed, compiled=c) for seed in (3, 4)]
    result = run_scenario(spec, spec.scenarios[0], compiled=c)
    assert runs[0].controller.play == alone.controller.play
    assert runs[0].verdict_line == alone.verdict_line
    assert result.run is not None and result.run.problem.compiled is c
    assert all(r.problem.compiled is c for r in runs)
    assert calls["ltlf"] and set(calls["ltlf"].values()) == {1}
    assert calls["ltl"] and set(calls["ltl"].values()) == {1}
    for (layer, ctx, _, _), strategy in runs[0].problem.cache.items():
        if isinstance(strategy, WorldStrategy):
            assert strategy.task is c.task_dfa(layer, ctx)
    with pytest.raises(ValueError, match="compiled"):
        WorldProblem(load_reference_spec(), compiled=c)
