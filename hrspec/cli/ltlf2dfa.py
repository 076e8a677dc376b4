"""``hrspec ltlf2dfa``: compile LTLf formulas into minimal DFAs (DOT, HOA, JSON, stats), and
test words on them."""

from __future__ import annotations

import argparse

from hrspec.cli._translate import add_io_arguments, translate_formulas

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``ltlf2dfa`` subcommand."""
    p = subparsers.add_parser(
        "ltlf2dfa", help="compile LTLf formulas into minimal DFAs",
        description="Compile LTLf formulas into minimal complete DFAs (the empty trace follows "
                    "docs/syntax.md: the initial state is accepting iff the empty trace satisfies "
                    "the formula).")
    add_io_arguments(p, "finite words via an 'alive' atom", "atoms, states, edges, seconds")
    p.add_argument("--next", choices=["strong", "weak"], dest="next_mode",
                   help="read a bare X as strong (X[!], LTLf2DFA) or weak (WX, Lydia) next")
    p.add_argument("--max-states", type=int, default=10 ** 6, metavar="N",
                   help="give up beyond N explored states (default 1000000)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec ltlf2dfa``; returns the exit status."""
    from hrspec.cli import starting

    with starting():  # the translator's modules
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa

    return translate_formulas(
        args, "ltlf", ltlf_to_dfa, next_mode=args.next_mode, command="ltlf2dfa",
        stats=lambda a: f"atoms={len(a.atoms)} states={a.num_states} edges={a.num_edges}")
