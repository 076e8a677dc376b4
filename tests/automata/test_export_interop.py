"""Guard printing, DOT/HOA/JSON output, JSON reading, automata-lib interop."""

from __future__ import annotations

import functools
import json

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.automata.bdd import manager, var
from hrspec.automata.dfa import DBA
from hrspec.automata.guards import guard_cubes, guard_to_str
from hrspec.formats.automaton import AutomatonFormatError, from_json, to_hoa, to_json, to_json_dict
from hrspec.render import to_dot
from hrspec.automata.interop import from_automata_lib, to_automata_lib
from hrspec.errors import HrspecError
from tests.ltlf_text import ltlf_to_dfa
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def same_automaton(x, y):
    return (x.atoms, x.initial, x.accepting, x.num_states) == \
        (y.atoms, y.initial, y.accepting, y.num_states) and all(
            [t for t, _ in r1] == [t for t, _ in r2] and all(g == h for (_, g), (_, h) in zip(r1, r2))
            for r1, r2 in zip(x.edges, y.edges))


def guard_of_text(text):
    from hrspec.formats.automaton import guard_from_text

    return guard_from_text(text, {"a", "b", "c", "d"}, "$")


@SETTINGS
@given(formulas(("a", "b", "c", "d"), max_depth=3))
def test_guard_text_round_trips_and_is_irredundant(f):
    dfa = ltlf_to_dfa(f)
    bdd = manager()
    for row in dfa.edges:
        for _, g in row:
            text = guard_to_str(g, dfa.atoms)
            assert guard_of_text(text) == g
            cubes = guard_cubes(g, dfa.atoms)
            cube_bdds = []
            for cube in cubes:
                c = bdd.true
                for a, pos in cube:
                    c &= var(a) if pos else ~var(a)
                cube_bdds.append(c)
            for i, c in enumerate(cube_bdds):  # no cube is covered by the others
                rest = bdd.false
                for j, d in enumerate(cube_bdds):
                    if j != i:
                        rest |= d
                assert (c & ~rest) != bdd.false
                for a, _pos in cubes[i]:  # no literal can be dropped
                    bigger = bdd.exist([a], c)
                    assert (bigger & ~g) != bdd.false


def test_guard_text_is_independent_of_construction_order():
    g1 = (var("b") & var("a")) | var("c")
    g2 = var("c") | (var("a") & var("b"))
    assert guard_to_str(g1) == guard_to_str(g2)
    assert sorted(guard_to_str(g1).split(" | ")) == ["a & b", "c"]
    assert guard_to_str(manager().true) == "true" and guard_to_str(manager().false) == "false"


@SETTINGS
@given(formulas(("a", "b", "c"), max_depth=3))
def test_json_round_trip(f):
    dfa = ltlf_to_dfa(f)
    data = to_json_dict(dfa)
    assert set(data) == {"kind", "atoms", "initial", "states", "edges"}
    back = from_json(json.dumps(data))
    assert same_automaton(back, dfa)


def test_json_schema_example_from_design():
    text = """{"kind": "dfa", "atoms": ["a", "b"], "initial": 0,
     "states": [{"id": 0, "accepting": false}, {"id": 1, "accepting": true}],
     "edges": [{"from": 0, "to": 1, "guard": "a & !b"}, {"from": 0, "to": 0, "guard": "!a | b"},
               {"from": 1, "to": 1, "guard": "true"}]}"""
    dfa = from_json(text)
    assert dfa.accepts([{"a"}]) and not dfa.accepts([{"a", "b"}]) and not dfa.accepts([])
    assert from_json(to_json(dfa)).num_states == 2


@pytest.mark.parametrize("mutate, fragment", [
    (lambda d: d.update(kind="nfa"), "$.kind"),
    (lambda d: d.pop("atoms"), "missing key 'atoms'"),
    (lambda d: d["edges"][0].update(guard="a &"), "$.edges[0].guard"),
    (lambda d: d["edges"][0].update(guard="F a"), "propositional"),
    (lambda d: d["edges"][0].update(guard="zz"), "not in $.atoms"),
    (lambda d: d["edges"][0].update(to=7), "$.edges[0].to"),
    (lambda d: d["edges"].pop(), "not complete"),
    (lambda d: d["edges"][1].update(guard="true"), "overlaps"),
    (lambda d: d["states"][0].update(id="0"), "$.states[0].id"),
    (lambda d: d.update(initial=5), "$.initial"),
])
def test_json_reader_errors_name_the_path(mutate, fragment):
    data = to_json_dict(ltlf_to_dfa("a U b"))
    mutate(data)
    with pytest.raises(AutomatonFormatError) as info:
        from_json(json.dumps(data), source="x.json")
    assert fragment in str(info.value) and str(info.value).startswith("x.json")
    assert isinstance(info.value, HrspecError)


def test_json_for_dba():
    dfa = ltlf_to_dfa("G (a -> F b)")
    dba = DBA(dfa.atoms, dfa.initial, dfa.accepting, dfa.edges, "GF-ish")
    data = to_json_dict(dba)
    assert data["kind"] == "dba"
    assert isinstance(from_json(data), DBA)


def test_dot_output():
    dfa = ltlf_to_dfa("a U b")
    dot = to_dot(dfa)
    assert dot.startswith("digraph") and 'label="a U b"' in dot
    assert dot.count("doublecircle") == len(dfa.accepting)
    assert "__start -> 0" in dot
    assert dot.count(" -> ") - 1 == dfa.num_edges  # one edge per (source, target)


def test_hoa_output_dfa_and_dba():
    dfa = ltlf_to_dfa("F alive & G b")  # an atom named alive forces a fresh name
    hoa = to_hoa(dfa)
    assert hoa.startswith("HOA: v1\n") and hoa.rstrip().endswith("--END--")
    assert f"States: {dfa.num_states + 1}" in hoa
    assert '"alive_"' in hoa and "Acceptance: 1 Inf(0)" in hoa
    dba = DBA(dfa.atoms, dfa.initial, dfa.accepting, dfa.edges)
    h2 = to_hoa(dba)
    assert f"States: {dfa.num_states}" in h2 and "alive_" not in h2
    assert h2.count("{0}") == len(dfa.accepting)


def _simulate_hoa_finite(hoa, word, atoms):
    """Run the HOA DFA encoding on word + !alive^omega (test-only mini reader)."""
    lines = hoa.splitlines()
    aps = [a.strip('"') for a in lines[[l.startswith("AP:") for l in lines].index(True)].split()[2:]]
    body = lines[lines.index("--BODY--") + 1: lines.index("--END--")]
    trans, acc, cur = {}, set(), None
    for l in body:
        if l.startswith("State:"):
            parts = l.split()
            cur = int(parts[1])
            trans[cur] = []
            if "{0}" in l:
                acc.add(cur)
        else:
            lab, tgt = l.strip()[1:].split("] ")
            trans[cur].append((lab, int(tgt)))
    start = int(next(l for l in lines if l.startswith("Start:")).split()[1])

    def holds(lab, letter):
        expr = lab.replace("t", "True").replace("f", "False").replace("&", " and ")
        expr = expr.replace("|", " or ").replace("!", " not ")
        for i in sorted(range(len(aps)), reverse=True):
            expr = expr.replace(str(i), str(aps[i] in letter))
        return eval(expr)

    q = start
    for letter in [set(x) | {aps[-1]} for x in word] + [set()] * 2:
        nxt = [t for lab, t in trans[q] if holds(lab, letter)]
        if not nxt:
            return False
        q = nxt[0]
    return q in acc


def test_hoa_finite_word_convention_matches_dfa():
    import itertools

    dfa = ltlf_to_dfa("a U (b & WX a)")
    hoa = to_hoa(dfa)
    letters = [set(), {"a"}, {"b"}, {"a", "b"}]
    for n in range(4):
        for w in itertools.product(letters, repeat=n):
            assert _simulate_hoa_finite(hoa, w, dfa.atoms) == dfa.accepts(w)


@SETTINGS
@given(formulas(("a", "b"), max_depth=3))
def test_automata_lib_agrees_on_minimisation(f):
    dfa = ltlf_to_dfa(f)
    lib = to_automata_lib(dfa)
    lib_min = lib.minify(retain_names=False)
    assert len(lib_min.states) == dfa.num_states
    assert lib_min == lib
    back = from_automata_lib(lib, dfa.atoms, minimal=True)
    assert same_automaton(back, dfa)
    big = ltlf_to_dfa(f, minimal=False)
    assert len(to_automata_lib(big).minify().states) == dfa.num_states
    for w in [(), (frozenset({"a"}),), (frozenset(), frozenset({"b"}))]:
        w = tuple(frozenset(x & set(dfa.atoms)) for x in w)  # automata-lib reads its own letters
        assert lib.accepts_input(list(w)) == ltlf_holds(f, w)


# --- HOA read by an independent parser (hoa-utils) ------------------------------------------

@functools.cache
def _hoa_parser():
    from hoa.parsers import HOAParser

    return HOAParser()


def _hoa_read(text):
    """The automaton of a HOA file as parsed by hoa-utils: (AP names, initial state,
    {state: (state accepting, [(label, target, edge accepting)])}), checked to be
    deterministic Büchi."""
    parsed = _hoa_parser()(text)
    head, body = parsed.header, parsed.body
    cond = head.acceptance.condition
    assert head.acceptance.name == "Buchi"
    assert (cond.atom_type.value, cond.acceptance_set, cond.negated) == ("Inf", 0, False)
    (start,) = head.start_states
    (initial,) = start
    states = {}
    for state, edges in body.state2edges.items():
        states[state.index] = (0 in (state.acc_sig or ()),
                               [(e.label, e.state_conj[0], 0 in (e.acc_sig or ()))
                                for e in edges])
    assert len(states) == head.nb_states
    return list(head.propositions), initial, states


def _label_holds(label, true_aps):
    kind = type(label).__name__
    if kind == "LabelAtom":
        return label.proposition in true_aps
    if kind == "_And":
        return all(_label_holds(x, true_aps) for x in label.operands)
    if kind == "_Or":
        return any(_label_holds(x, true_aps) for x in label.operands)
    if kind == "_Not":
        return not _label_holds(label.argument, true_aps)
    assert kind in ("TrueFormula", "FalseFormula"), kind
    return kind == "TrueFormula"


def _hoa_lasso_accepts(aut, prefix, loop):
    """Whether the deterministic Büchi automaton accepts prefix · loop^ω (letters: sets of AP
    names); a letter without a transition rejects."""
    aps, q, states = aut

    def step(q, letter):
        true_aps = {i for i, name in enumerate(aps) if name in letter}
        hits = [(t, acc) for lab, t, acc in states[q][1] if _label_holds(lab, true_aps)]
        assert len(hits) <= 1, "not deterministic"
        return hits[0] if hits else (None, False)

    for letter in prefix:
        q, _ = step(q, letter)
        if q is None:
            return False
    seen, marks, k = {}, [], 0
    while (q, k) not in seen:
        seen[(q, k)] = len(marks)
        nxt, acc_edge = step(q, loop[k])
        if nxt is None:
            return False
        marks.append(states[q][0] or acc_edge)
        q, k = nxt, (k + 1) % len(loop)
    return any(marks[seen[(q, k)]:])


def _words(atoms, max_len):
    import itertools

    letters = [frozenset(c) for r in range(len(atoms) + 1)
               for c in itertools.combinations(atoms, r)]
    return [w for n in range(max_len + 1) for w in itertools.product(letters, repeat=n)]


@pytest.mark.slow
@SETTINGS
@given(formulas(("a", "b"), max_depth=3))
def test_hoa_of_a_dfa_read_by_hoa_utils_has_the_dfa_language(f):
    dfa = ltlf_to_dfa(f)
    aut = _hoa_read(to_hoa(dfa))
    aps = aut[0]
    assert aps[:-1] == list(dfa.atoms) and aps[-1] == "alive"
    for w in _words(dfa.atoms, 3):
        with_alive = [set(x) | {"alive"} for x in w]
        assert _hoa_lasso_accepts(aut, with_alive, [set()]) == dfa.accepts(w), w
        assert dfa.accepts(w) == ltlf_holds(f, w)


@pytest.mark.parametrize("text", ["a U (b & WX a)", "G !a", "F a & G (a -> WX b)", "last",
                                  "X[!] true", "true", "false"])
def test_hoa_of_fixed_dfas_read_by_hoa_utils(text):
    dfa = ltlf_to_dfa(text)
    aut = _hoa_read(to_hoa(dfa))
    for w in _words(("a", "b"), 3):
        w = tuple(frozenset(x & set(dfa.atoms)) for x in w)
        with_alive = [set(x) | {"alive"} for x in w]
        assert _hoa_lasso_accepts(aut, with_alive, [set()]) == dfa.accepts(w), w


def test_hoa_alive_is_renamed_and_read_back():
    dfa = ltlf_to_dfa("F alive & G (alive_ -> b)")
    aut = _hoa_read(to_hoa(dfa))
    assert aut[0] == ["alive", "alive_", "b", "alive__"]
    for w in _words(dfa.atoms, 2):
        marked = [set(x) | {"alive__"} for x in w]
        assert _hoa_lasso_accepts(aut, marked, [set()]) == dfa.accepts(w)


@pytest.mark.parametrize("text", ["G F a", "G (a -> F b)", "G F a & G F !b", "a U b",
                                  "F G true", "G (a -> X b)", "false"])
def test_hoa_of_a_dba_read_by_hoa_utils_has_the_dba_language(text):
    from hrspec.grammar.formula import parse_formula
    from hrspec.translators.ltl2dba import ltl_to_dba
    from tests.oracles.semantics import ltl_holds_lasso

    f = parse_formula(text, logic="ltl")
    dba = ltl_to_dba(f, atoms=("a", "b"))
    aut = _hoa_read(to_hoa(dba))
    assert aut[0] == list(dba.atoms)
    words = _words(dba.atoms, 2)
    for prefix in words:
        for loop in (w for w in words if w):
            got = _hoa_lasso_accepts(aut, [set(x) for x in prefix], [set(x) for x in loop])
            assert got == dba.accepts_lasso(prefix, loop) == ltl_holds_lasso(f, prefix, loop)


def test_hoa_header_has_only_hoa_v1_items():
    dfa = ltlf_to_dfa('a U "b c"', label='x "quoted" \\ label')
    text = to_hoa(dfa)
    head = text.split("--BODY--")[0]
    names = [line.split(":")[0] for line in head.splitlines()]
    assert set(names) <= {"HOA", "name", "States", "Start", "AP", "acc-name", "Acceptance",
                          "properties"}
    aps, _, _ = _hoa_read(text)
    assert aps == ["a", "b c", "alive"]
