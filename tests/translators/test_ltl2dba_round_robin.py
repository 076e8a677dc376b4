"""LTL → DBA fast path for ``G F g1 & … & G F gk`` (propositional g_i): the directly built
round-robin counter is the DBA the general construction builds, and both accept exactly
the lasso words the reference semantics accepts."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.grammar.formula import parse_formula
from hrspec.logic import ast as A
from hrspec.logic.printer import to_str
from hrspec.translators import ltl2dba as M
from hrspec.translators._ltl2dba_classify import prepare
from hrspec.translators.ltl2dba import ltl_to_dba
from tests.oracles.semantics import ltl_holds_lasso
from tests.strategies import lassos


def P(text: str) -> A.Formula:
    return parse_formula(text, logic="ltl")


def _general(f: A.Formula, alphabet: tuple[str, ...], label: str = ""):
    """The DBA of the general construction, exactly as ``_translate`` built it before the
    fast path."""
    for a in alphabet:
        M.var(a)
    prep = prepare(f)
    states, edges = M._explore(prep, alphabet, M.DEFAULT_MAX_STATES)
    accepting = [s != M._SINK and s[3] for s in states]
    return M._reduce(len(states), accepting, edges, alphabet, label)


def _fast(f: A.Formula, alphabet: tuple[str, ...], label: str = ""):
    """The fast path, read off the functions (and asserted to be taken)."""
    for a in alphabet:
        M.var(a)
    goals = M._recurrence_goals(prepare(f).formula)
    assert goals is not None, to_str(f, "ltl")
    accepting, edges = M._round_robin(goals)
    return M._reduce(len(edges), accepting, edges, alphabet, label)


# ----------------------------------------------------------------- formula strategies

def _props(atoms: tuple[str, ...], depth: int = 2) -> st.SearchStrategy[str]:
    """Propositional formulas as text (atoms, constants, ! & | -> <->)."""
    leaves = st.sampled_from(list(atoms) + [f"!{a}" for a in atoms] + ["true", "false"])
    level = leaves
    for _ in range(depth):
        sub = level
        level = st.one_of(
            leaves,
            sub.map(lambda s: f"!({s})"),
            st.tuples(st.sampled_from(["&", "|", "->", "<->"]), sub, sub)
            .map(lambda t: f"({t[1]} {t[0]} {t[2]})"),
        )
    return level


def _gf(atoms: tuple[str, ...]) -> st.SearchStrategy[str]:
    """One ``G F g`` conjunct, in a few spellings of the same shape."""
    return st.tuples(st.sampled_from(["G F ({})", "G (F ({}))", "!(F G !({}))"]),
                     _props(atoms)).map(lambda t: t[0].format(t[1]))


@st.composite
def gf_conjunctions(draw):
    atoms = draw(st.sampled_from([("a", "b", "c"), ("a", "b", "c", "d")]))
    parts = draw(st.lists(_gf(atoms), min_size=1, max_size=5))
    text = " & ".join(f"({p})" for p in parts)
    return atoms, text, P(text)


_SETTINGS = settings(max_examples=150, deadline=None,
                     suppress_health_check=[HealthCheck.too_slow])


def _fast_path_applies(f: A.Formula) -> bool:
    return M._recurrence_goals(prepare(f).formula) is not None


@pytest.mark.slow
@_SETTINGS
@given(gf_conjunctions(), st.data())
def test_fast_path_equals_general_construction(case, data):
    _, text, f = case
    prep = prepare(f)
    if not _fast_path_applies(f):
        # simplification may make the formula true / false / not a conjunction of G F
        # (e.g. G F true); then there is no fast path to compare
        assert prep.formula.op in (A.Op.TRUE, A.Op.FALSE) or any(
            not M.is_gf(c) for c in M._conjuncts(prep.formula)), text
        return
    # the formula's own atoms, possibly with extra alphabet atoms
    extra = data.draw(st.sets(st.sampled_from(["a", "b", "c", "d", "e"])))
    alphabet = tuple(sorted(A.atoms_of(f) | extra))
    assert _fast(f, alphabet) == _general(f, alphabet), text
    # and through the public entry point (canonical atom renaming, cached translation)
    label = to_str(f, logic="ltl")
    assert ltl_to_dba(f, atoms=extra) == _general(f, alphabet, label), text


@pytest.mark.slow
@_SETTINGS
@given(gf_conjunctions(), st.lists(lassos(("a", "b", "c", "d"), 3, 4), min_size=1, max_size=10))
def test_gf_conjunctions_match_lasso_oracle(case, words):
    _, text, f = case
    dba = ltl_to_dba(f)
    for prefix, loop in words:
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            text, prefix, loop)


def test_generated_formulas_mostly_take_the_fast_path():
    """The property tests are not vacuous: most generated conjunctions hit the fast path."""
    hits = []

    @settings(max_examples=100, deadline=None, database=None, derandomize=True,
              suppress_health_check=[HealthCheck.too_slow])
    @given(gf_conjunctions())
    def probe(case):
        hits.append(_fast_path_applies(case[2]))

    probe()
    assert sum(hits) >= 0.6 * len(hits), (sum(hits), len(hits))


# ----------------------------------------------------------------- hand-picked cases

_W = frozenset


def _lasso_words(atoms):
    """All lassos with prefix ≤ 1 and loop ≤ 2 over ``atoms`` (exhaustive, small)."""
    letters = [_W(x for i, x in enumerate(atoms) if m >> i & 1) for m in range(1 << len(atoms))]
    prefixes = [()] + [(a,) for a in letters]
    loops = [(a,) for a in letters] + [(a, b) for a in letters for b in letters]
    return [(p, v) for p in prefixes for v in loops]


@pytest.mark.parametrize("text, k", [
    ("G F a", 1),
    ("G F a & G F b", 2),
    ("G F a & G F !a", 2),
    ("G F (a & b) & G F (!a | c) & G F (b <-> c)", 3),
    ("G F a & G F b & G F c & G F !a & G F (a -> b)", 5),
    ("G F open_d1 & G F open_d2 & G F open_d3", 3),
])
def test_known_recurrences_take_fast_path_and_are_exact(text, k):
    f = P(text)
    goals = M._recurrence_goals(prepare(f).formula)
    assert goals is not None and len(goals) == k
    alphabet = tuple(sorted(A.atoms_of(f)))
    dba = ltl_to_dba(f)
    assert _fast(f, alphabet, to_str(f, "ltl")) == _general(f, alphabet, to_str(f, "ltl")) == dba
    # a round-robin counter over k satisfiable, pairwise independent-enough goals needs
    # k + 1 states at most (the accepting "all done" state plus one per pending goal)
    assert len(dba.edges) <= k + 1
    for prefix, loop in _lasso_words(alphabet[:3]):
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            text, prefix, loop)


def test_many_doors_round_robin_size():
    """``G F open_d1 & … & G F open_d10``: k + 1 states, one accepting."""
    f = A.and_(*(A.always(A.eventually(A.atom(f"open_d{i}"))) for i in range(1, 11)))
    dba = ltl_to_dba(f)
    assert len(dba.edges) == 11 and len(dba.accepting) == 1
    alphabet = tuple(sorted(A.atoms_of(f)))
    assert _fast(f, alphabet, dba.label) == dba
    everything = _W(alphabet)
    assert dba.accepts_lasso((), (everything,))
    assert not dba.accepts_lasso((), (everything - {"open_d7"},))
    # each door opened once per loop, one at a time
    assert dba.accepts_lasso((), tuple(_W({a}) for a in alphabet))
    assert ltl_holds_lasso(f, (), tuple(_W({a}) for a in alphabet))


@pytest.mark.parametrize("text", [
    "G F a & G b",
    "G F a & F b",
    "G F a & G (b -> F c)",
    "G F a & X b",
    "G F (a & X b)",
    "G F (F a & b)",
    "G F a & (b U c)",
    "G F a | G F b",
    "G a",
    "F a",
])
def test_other_shapes_do_not_take_the_fast_path(text):
    f = P(text)
    assert M._recurrence_goals(prepare(f).formula) is None
    dba = ltl_to_dba(f)
    alphabet = tuple(sorted(A.atoms_of(f)))
    assert dba == _general(f, alphabet, to_str(f, "ltl"))
    for prefix, loop in _lasso_words(alphabet):
        assert dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop), (
            text, prefix, loop)
