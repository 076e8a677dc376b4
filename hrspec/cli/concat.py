"""``hrspec concat``: the paper's fused concatenation φ·ψ of two LTLf formulas, or the local
specification a context's game is solved for; DOT, HOA, JSON, stats, and ``--word`` tests."""

from __future__ import annotations

import argparse

from hrspec.cli import add_semantics_option
from hrspec.cli._translate import add_output_arguments, add_syntax_option

__all__ = ["register", "run"]


def register(subparsers) -> None:
    """Add the ``concat`` subcommand."""
    p = subparsers.add_parser(
        "concat", help="the fused concatenation φ·ψ as a minimal DFA",
        description="With -f PHI -g PSI: the minimal DFA of the paper's fused concatenation "
                    "φ·ψ = {ξ·ξ' | ξ ∈ φ, last(ξ)·ξ' ∈ ψ} (the last letter of ξ is also the "
                    "first letter of ψ's part; ξ is not empty), or with --plain the ordinary "
                    "concatenation {ξ·ξ' | ξ ∈ φ, ξ' ∈ ψ}. With --context C --target T: the "
                    "local specification the game of context C towards T is solved for (its "
                    "task followed by ψ_C(T), under --semantics whole or prefix; "
                    "docs/semantics.md), from SPEC or the bundled robot_building.hrs.")
    p.add_argument("spec", nargs="?", default=None, metavar="SPEC",
                   help="the .hrs file of --context (default: the bundled robot_building.hrs)")
    p.add_argument("-f", "--formula", metavar="PHI", help="the first LTLf formula, φ")
    p.add_argument("-g", "--then", metavar="PSI", help="the second LTLf formula, ψ")
    p.add_argument("--plain", action="store_true",
                   help="ordinary concatenation instead of the fused one")
    p.add_argument("--context", metavar="C",
                   help="a room or floor of SPEC (layer 0 or 1), e.g. f1.kitchen or f1")
    p.add_argument("--target", metavar="T",
                   help="where the play of C goes: a neighbour of C (leave into T) or C "
                        "itself (stay)")
    add_semantics_option(p)
    p.add_argument("--next", choices=["strong", "weak"], dest="next_mode",
                   help="read a bare X as strong (X[!]) or weak (WX) next")
    add_syntax_option(p)
    add_output_arguments(p, "finite words via an 'alive' atom", "atoms, states, edges, seconds")
    p.add_argument("--max-states", type=int, default=10 ** 6, metavar="N",
                   help="give up beyond N states (default 1000000)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec concat``; returns the exit status."""
    import time

    from hrspec.cli._translate import emit, output_plan, render
    from hrspec.errors import HrspecError

    if args.max_states < 1:
        raise HrspecError("--max-states must be at least 1")
    plan = output_plan(args, "concat")
    start, cpu = time.perf_counter(), time.process_time()
    if args.context is not None or args.target is not None or args.spec is not None:
        aut, text = _local(args)
    else:
        aut, text = _formulas(args)
    seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
    emit(plan, iter([render(plan, aut, _stats, formula=text, seconds=seconds, cpu=cpu)]))
    return 0


def _stats(aut) -> str:
    return f"atoms={len(aut.atoms)} states={aut.num_states} edges={aut.num_edges}"


def _formulas(args: argparse.Namespace):
    """The automaton and label of ``-f PHI -g PSI``."""
    from hrspec.automata.ops import concatenate, concatenate_plain
    from hrspec.cli._translate import parse
    from hrspec.errors import HrspecError
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    if args.formula is None or args.then is None:
        raise HrspecError("hrspec concat: give -f PHI and -g PSI, or SPEC --context C "
                          "--target T")
    if args.semantics is not None:
        raise HrspecError("hrspec concat: --semantics is for --context (the task semantics of "
                          "a spec); -f/-g concatenate with --plain or without it")
    dfas = []
    for text, source in ((args.formula, "<-f>"), (args.then, "<-g>")):
        f = parse(text, syntax=args.syntax, logic="ltlf", next_mode=args.next_mode,
                  source=source)
        dfas.append(ltlf_to_dfa(f, max_states=args.max_states, label=text.strip()))
    build = concatenate_plain if args.plain else concatenate
    aut = build(dfas[0], dfas[1], max_states=args.max_states)
    return aut, aut.label


def _local(args: argparse.Namespace):
    """The automaton and label of ``SPEC --context C --target T``."""
    from hrspec.errors import HrspecError
    from hrspec.world import contexts, load_reference_spec, load_spec_file, post
    from hrspec.world.compiled import compile_spec

    if args.formula is not None or args.then is not None or args.plain:
        raise HrspecError("hrspec concat: -f/-g/--plain concatenate formulas; SPEC --context C "
                          "--target T takes the task from the spec (give one form)")
    if args.context is None or args.target is None:
        raise HrspecError("hrspec concat: SPEC needs --context C and --target T")
    loaded = load_reference_spec() if args.spec is None else load_spec_file(args.spec)
    loaded = loaded.with_semantics(args.semantics)
    world, ctx, target = loaded.world, args.context, args.target
    layer = next((n for n in (0, 1) if ctx in contexts(world, n)), None)
    if layer is None:
        known = ", ".join((*contexts(world, 0), *contexts(world, 1)))
        top = " (the top context has no exits)" if ctx in contexts(world, 2) else ""
        raise HrspecError(f"hrspec concat: no room or floor {ctx!r} in {loaded.name}{top}; "
                          f"contexts: {known}")
    targets = (*post(world, layer, ctx), ctx)
    if target not in targets:
        raise HrspecError(f"hrspec concat: {target!r} is not a neighbour of {ctx!r}; targets: "
                          f"{', '.join(targets)} ({ctx} = stay)")
    aut = compile_spec(loaded, max_states=args.max_states).local_spec(layer, ctx, target)
    return aut, aut.label
