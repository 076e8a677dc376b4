"""``hrspec ltl2dba``: compile LTL assumptions into deterministic Büchi automata, and test
lasso words on them."""

from __future__ import annotations

import argparse

from hrspec.cli._translate import add_io_arguments, translate_formulas

#: hrspec.translators.ltl2dba.DEFAULT_MAX_STATES, without importing the translator (and the
#: BDD package) while the parser is built; a test keeps the two equal.
DEFAULT_MAX_STATES = 100_000

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``ltl2dba`` subcommand."""
    p = subparsers.add_parser(
        "ltl2dba", help="compile LTL formulas (recurrence class) into deterministic Büchi automata",
        description="Compile LTL formulas of the syntactic recurrence class (G F p, G (p -> F q), "
                    "safety, co-safety, and their combinations with & | X G R W) into complete "
                    "deterministic Büchi automata with state-based acceptance. F G p and other "
                    "persistence formulas have no deterministic Büchi automaton and are rejected.")
    add_io_arguments(p, "Acceptance: 1 Inf(0)",
                     "atoms, states, accepting states, edges, seconds", lasso=True)
    p.add_argument("--max-states", type=int, default=DEFAULT_MAX_STATES, metavar="N",
                   help=f"give up beyond N states (default {DEFAULT_MAX_STATES})")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec ltl2dba``; returns the exit status."""
    from hrspec.translators.ltl2dba import ltl_to_dba

    return translate_formulas(
        args, "ltl", ltl_to_dba, command="ltl2dba", lasso=True,
        stats=lambda a: f"atoms={len(a.atoms)} states={a.num_states} "
                        f"accepting={len(a.accepting)} edges={a.num_edges}")
