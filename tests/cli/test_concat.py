"""``hrspec concat``: φ·ψ (fused and plain) against the set definitions by brute force over
split points, and the SPEC form against the definition of a context's local specification."""

from __future__ import annotations

import itertools
import json
import random

import pytest
from hypothesis import HealthCheck, given, settings

from hrspec.formats.automaton import from_json
from hrspec.automata.words import format_word
from hrspec.cli import main
from hrspec.logic.printer import to_str
from hrspec.world import contexts, load_reference_spec, post
from tests.oracles.semantics import ltlf_holds
from tests.strategies import formulas

SETTINGS = settings(max_examples=30, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow,
                                           HealthCheck.function_scoped_fixture])
SMALL = formulas(("a", "b"), max_depth=2)


def letters(atoms):
    return [frozenset(c) for r in range(len(atoms) + 1) for c in itertools.combinations(atoms, r)]


def words(atoms, max_len):
    ls = letters(atoms)
    for n in range(max_len + 1):
        yield from itertools.product(ls, repeat=n)


def fused(f, g, w) -> bool:
    """w ∈ {ξ·ξ' | ξ ⊨ f, last(ξ)·ξ' ⊨ g}: ξ = w[:k] non-empty, the second part w[k-1:]."""
    return any(ltlf_holds(f, w[:k]) and ltlf_holds(g, w[k - 1:]) for k in range(1, len(w) + 1))


def plain(f, g, w) -> bool:
    return any(ltlf_holds(f, w[:k]) and ltlf_holds(g, w[k:]) for k in range(len(w) + 1))


def concat_json(capsys, *argv):
    assert main(["concat", *argv, "--json"]) == 0
    return from_json(json.loads(capsys.readouterr().out))


@SETTINGS
@given(SMALL, SMALL)
def test_fused_concatenation_matches_the_split_definition(capsys, f, g):
    aut = concat_json(capsys, "-f", to_str(f, "ltlf"), "-g", to_str(g, "ltlf"))
    for w in words(("a", "b"), 4):
        assert aut.accepts(w) == fused(f, g, w), w


@SETTINGS
@given(SMALL, SMALL)
def test_plain_concatenation_matches_the_split_definition(capsys, f, g):
    aut = concat_json(capsys, "-f", to_str(f, "ltlf"), "-g", to_str(g, "ltlf"), "--plain")
    for w in words(("a", "b"), 4):
        assert aut.accepts(w) == plain(f, g, w), w


@SETTINGS
@given(SMALL, SMALL)
def test_word_lines(capsys, f, g):
    ws = list(words(("a", "b"), 2))
    argv = ["concat", "-f", to_str(f, "ltlf"), "-g", to_str(g, "ltlf")]
    for w in ws:
        argv += ["--word", "" if not w else format_word(w)]
    assert main(argv) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == [f"{format_word(w)}: {'accepted' if fused(f, g, w) else 'rejected'}"
                     for w in ws]


def test_examples(capsys):
    assert main(["concat", "-f", "a", "-g", "X[!] b", "--word", "{a} {b}", "--word", "{a,b}",
                 "--word", "{a} {b} {}", "--plain", "--word", "{a} {} {b}"]) == 0
    # plain: ξ ⊨ a, ξ' ⊨ X[!] b needs two more letters
    assert capsys.readouterr().out.splitlines() == [
        "{a} {b}: rejected", "{a,b}: rejected", "{a} {b} {}: rejected", "{a} {} {b}: accepted"]
    assert main(["concat", "-f", "a", "-g", "X[!] b", "--word", "{a} {b}", "--word", ""]) == 0
    assert capsys.readouterr().out.splitlines() == ["{a} {b}: accepted", "ε: rejected"]


# ------------------------------------------------------------------------------ SPEC form

def local_definition(task, ctx: str, target: str, semantics: str, w) -> bool:
    """A local play w of ``ctx`` towards ``target`` meets its specification: every letter but
    an exit letter is inside (``ctx:CTX``); towards another context the play ends with one
    exit letter into it after a non-empty inside part; the inside part (whole) or a non-empty
    prefix of it (prefix) satisfies the task."""
    inside = f"ctx:{ctx}"
    if target == ctx:
        part = w
    else:
        if not w or inside in w[-1] or f"ctx:{target}" not in w[-1]:
            return False
        part = w[:-1]
    if not part or any(inside not in x for x in part):
        return False
    if semantics == "whole":
        return ltlf_holds(task, part)
    return any(ltlf_holds(task, part[:k]) for k in range(1, len(part) + 1))


def _cases():
    spec = load_reference_spec()
    for layer in (0, 1):
        for ctx in contexts(spec.world, layer):
            for target in (*post(spec.world, layer, ctx), ctx):
                yield ctx, target


@pytest.mark.parametrize("semantics", ["whole", "prefix"])
@pytest.mark.parametrize("ctx, target", list(_cases()))
def test_spec_form_matches_the_local_specification(capsys, ctx, target, semantics):
    spec = load_reference_spec()
    task = spec.task(ctx)
    aut = concat_json(capsys, "--context", ctx, "--target", target, "--semantics", semantics)
    from hrspec.logic.ast import atoms_of

    atoms = sorted(set(atoms_of(task)) | {f"ctx:{ctx}", f"ctx:{target}"})
    assert set(aut.atoms) <= set(atoms)
    rng = random.Random(f"{ctx}{target}{semantics}")
    ls = letters(atoms)
    sample = list(words(atoms, 2)) + [tuple(rng.choice(ls) for _ in range(rng.randint(3, 6)))
                                      for _ in range(300)]
    inside = frozenset({f"ctx:{ctx}"})
    # plays that stay inside and then exit, with the task's atoms at random
    sample += [tuple(rng.choice(ls) | inside for _ in range(rng.randint(1, 5)))
               + ((rng.choice(ls) - inside) | {f"ctx:{target}"},) for _ in range(300)]
    verdicts = [local_definition(task, ctx, target, semantics, w) for w in sample]
    assert any(verdicts) and not all(verdicts)
    for w, verdict in zip(sample, verdicts):
        assert aut.accepts(w) == verdict, w


def test_spec_form_defaults_and_errors(tmp_path, capsys):
    assert main(["concat", "--context", "f1", "--target", "f2", "--word",
                 "{ctx:f1} {ctx:f2}", "--word", "{ctx:f1,holding_bottle} {ctx:f2}"]) == 0
    # the floor task holding(bottle) -> F at(kitchen): met without the bottle
    assert capsys.readouterr().out.splitlines() == [
        "{ctx:f1} {ctx:f2}: accepted", "{ctx:f1,holding_bottle} {ctx:f2}: rejected"]
    for argv, words in [
        (["--context", "f1", "--target", "f9"], "not a neighbour"),
        (["--context", "nowhere", "--target", "f1"], "no room or floor"),
        (["--context", "building", "--target", "f1"], "top context"),
        (["--context", "f1"], "needs --context C and --target T"),
        (["--context", "f1", "--target", "f2", "-f", "a"], "give one form"),
        (["-f", "a"], "give -f PHI and -g PSI"),
        (["-f", "a", "-g", "b", "--semantics", "prefix"], "--semantics is for --context"),
        (["-f", "a", "-g", "b("], "<-g>:1:"),
        (["--stats", "away.hrs", "--context", "f1", "--target", "f2"], "no %-directive"),
        ([str(tmp_path / "missing.hrs"), "--context", "f1", "--target", "f2"], "missing.hrs"),
    ]:
        assert main(["concat", *argv]) == 2, argv
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err, (argv, err)


@pytest.mark.parametrize("command", ["concat", "ltlf2dfa", "ltl2dba", "equiv"])
def test_help_lists_the_stats_directives(command, capsys):
    with pytest.raises(SystemExit) as exc:
        main([command, "--help"])
    assert exc.value.code == 0
    out = " ".join(capsys.readouterr().out.split())
    if command != "equiv":
        assert "%s states" in out and "%% a single %" in out and "--word W" in out
