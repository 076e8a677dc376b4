"""LTLf → DFA: progressions whose states are identified by the suffix vectors
(``hrspec/translators/_suffix_vectors.py``) against the reference trace semantics, and
explicit Moore refinement for "no two explored states are equivalent"."""

from __future__ import annotations

import importlib
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrspec.errors import LimitExceededError
from hrspec.logic import ast as A
from hrspec.translators import ltlf2dfa as L
from tests.ltlf_text import ltlf, ltlf_to_dfa
from tests.oracles.minimality import all_letters, moore_classes
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas, traces

VECTORS = importlib.import_module("hrspec.translators._suffix_vectors")
ATOMS = ("a", "b", "c")
SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
WORDS = st.lists(traces(ATOMS, max_len=6), min_size=1, max_size=6)


_UNARY = (A.not_, A.next_, A.wnext, A.eventually, A.always)
_BINARY = (A.and_, A.or_, A.implies, A.iff, A.until, A.release, A.wuntil, A.srelease)


def _deep(seed: int) -> A.Formula:
    """A random formula over ``ATOMS`` of depth 3-5 that is rarely cut short (operands of
    temporal operators with several non-sink states, unlike most small formulas)."""
    rng = random.Random(seed)

    def build(depth):
        r = rng.random()
        if depth == 0 or r < 0.1:
            return A.atom(rng.choice(ATOMS)) if rng.random() < 0.9 else \
                rng.choice((A.TRUE, A.FALSE, A.LAST))
        if r < 0.4:
            return rng.choice(_UNARY)(build(depth - 1))
        return rng.choice(_BINARY)(build(depth - 1), build(depth - 1))

    return build(rng.randint(3, 5))


DEEP = st.integers(0, 2 ** 32).map(_deep)


def _random_words(f, count=40, max_len=6):
    """Words of uniformly drawn letters (hypothesis's traces favour few atoms)."""
    rng = random.Random(str(f))
    letters = all_letters(ATOMS)
    return [tuple(rng.choice(letters) for _ in range(rng.randint(1, max_len)))
            for _ in range(count)]


def _run(diagram, accepting, word):
    q = 0
    for a in word:
        q = diagram.step(q, a)
    return accepting[q]


def _moore_classes(diagram, accepting):
    """Explicit Moore refinement of the raw automaton over every letter (test-only)."""
    return moore_classes(len(diagram.roots), diagram.step, accepting.__getitem__,
                         all_letters(diagram.atoms))


class _Watch:
    """Records whether the suffix vectors stayed within their limits."""

    def __init__(self, monkeypatch):
        self.systems = []
        real = L.suffix_system

        def wrapped(*args):
            out = real(*args)
            self.systems.append(out)
            return out

        monkeypatch.setattr(L, "suffix_system", wrapped)


def _explore_exact(f):
    order, _, _ = L._scan(f)
    return L._explore(f, 10 ** 6, order, exact=True)


@SETTINGS
@given(st.one_of(formulas(ATOMS, max_depth=4), DEEP), WORDS)
def test_exact_progression_is_the_reference_language_without_equivalent_states(f, words):
    """The whole formula explored with states identified by suffix vectors: the raw
    automaton accepts what the reference semantics accepts, and no two of its states are
    equivalent (it is already minimal)."""
    with pytest.MonkeyPatch.context() as mp:
        watch = _Watch(mp)
        diagram, accepting = _explore_exact(f)
    assert _run(diagram, accepting, ()) == ltlf_holds(f, ())
    for w in words + _random_words(f):
        assert _run(diagram, accepting, w) == ltlf_holds(f, w), (str(f), w)
    if watch.systems[-1] is not None:
        classes = _moore_classes(diagram, accepting)
        assert len(set(classes)) == len(diagram.roots), str(f)


@SETTINGS
@given(st.one_of(formulas(ATOMS, max_depth=4), DEEP), WORDS)
def test_operators_over_operand_automata_give_the_reference_language(f, words):
    """No whole-formula attempt: every temporal operator over the minimal automata of its
    operands, explored by suffix vectors; sets of vectors as bytes and vectors moved one
    by one, then both as numpy arrays."""
    for small in (None, 0):
        with pytest.MonkeyPatch.context() as mp:
            mp.setattr(L, "_TRY_BUDGET", 0)
            if small is not None:
                mp.setattr(L, "_SMALL_SETS", small)
                mp.setattr(VECTORS, "_SMALL_STEPS", small)
            dfa = ltlf_to_dfa(f)
        assert dfa.accepts([]) == ltlf_holds(f, ())
        for w in words + _random_words(f):
            assert dfa.accepts(w) == ltlf_holds(f, w), (str(f), small, w)


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(formulas(ATOMS, max_depth=4), WORDS, st.sampled_from(["vectors", "classes"]))
def test_beyond_the_limits_the_symbolic_progression_is_used(f, words, limit):
    with pytest.MonkeyPatch.context() as mp:
        watch = _Watch(mp)
        mp.setattr(L, "_TRY_BUDGET", 0)
        # one vector (every temporal formula has two: the empty suffix's and another), or
        # no letter class
        mp.setattr(L, "_MAX_VECTORS" if limit == "vectors" else "_MAX_CLASSES",
                   int(limit == "vectors"))
        dfa = ltlf_to_dfa(f)
    assert all(s is None for s in watch.systems)
    for w in words:
        assert dfa.accepts(w) == ltlf_holds(f, w), (str(f), w)


def test_empty_suffix_vector_first():
    with pytest.raises(ValueError):
        L.SuffixSystem([1, 0], [[0, 1]], [], ~0)


def test_max_states_holds_for_the_exact_progression():
    # F a & F b & F c: one state per set of atoms seen so far, 2^3 in all
    f = ltlf("F a & F b & F c")
    order, _, _ = L._scan(f)
    diagram, _ = L._explore(f, 8, order, exact=True)
    assert len(diagram.roots) == 8
    with pytest.raises(LimitExceededError, match="max_states"):
        L._explore(f, 7, order, exact=True)


def test_suffix_vectors_of_until():
    """``a U b`` as one progression: variables "a U b", "non-empty", "a next", "b next";
    the suffixes realise ε (all false) and every non-empty suffix's combination of its
    first letter and "a U b" holding; the reverse automaton has those vectors only."""
    f = ltlf("a U b")
    enc, _, levels = L._encode(f, ["a", "b"], {})
    system = L.suffix_system(enc.bdd, enc.raw, len(levels), enc.mgr.atom_slots, 100, 100)
    assert system is not None
    # non-empty suffixes: letter (4 choices) x "a U b" holds; "a U b" holds iff b, or a
    # and it holds on the rest: letter {} and {a} can go with either value only for {a}
    #   {b}, {a,b}: holds; {}: does not; {a}: either  -> 5 non-empty vectors, plus ε
    assert len(system.vectors) == 6
