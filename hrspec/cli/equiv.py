"""``hrspec equiv``: are two LTLf (or, with ``--ltl``, LTL) formulas equivalent? If not, a
shortest word on which they differ."""

from __future__ import annotations

import argparse

from hrspec.cli._translate import add_syntax_option

__all__ = ["register", "run"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``equiv`` subcommand."""
    p = subparsers.add_parser(
        "equiv", help="check two formulas for equivalence, with a shortest difference",
        description="Print 'equivalent' (exit status 0) when the two formulas have the same "
                    "models, else 'not equivalent:' and a shortest word on which they differ, "
                    "saying which formula accepts it (exit status 1); errors give 2. LTLf "
                    "(default): finite words, the empty one included, compared as minimal DFAs. "
                    "--ltl: infinite words as lassos u (v), the fewest letters in u and v, "
                    "compared as deterministic Büchi automata (both formulas must have one, "
                    "as for hrspec ltl2dba). Words are written as in --word (docs/syntax.md).")
    p.add_argument("-f", "--formula", required=True, metavar="A", help="the first formula")
    p.add_argument("-g", "--other", required=True, metavar="B", help="the second formula")
    p.add_argument("--ltl", action="store_true",
                   help="LTL on infinite words instead of LTLf on finite ones")
    p.add_argument("--next", choices=["strong", "weak"], dest="next_mode",
                   help="LTLf: read a bare X as strong (X[!]) or weak (WX) next")
    add_syntax_option(p)
    p.add_argument("--max-states", type=int, default=100_000, metavar="N",
                   help="give up beyond N states in a translation or the product "
                        "(default 100000)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec equiv``; returns the exit status."""
    from hrspec.automata.words import accepts, format_lasso, format_word
    from hrspec.cli._translate import parse
    from hrspec.errors import HrspecError

    if args.max_states < 1:
        raise HrspecError("--max-states must be at least 1")
    logic = "ltl" if args.ltl else "ltlf"
    if args.ltl and args.next_mode is not None:
        raise HrspecError("hrspec equiv: --next is for LTLf (in LTL, X is plain next)")
    texts = (args.formula.strip(), args.other.strip())
    formulas = [parse(t, syntax=args.syntax, logic=logic, next_mode=args.next_mode,
                      source=src) for t, src in zip(texts, ("<-f>", "<-g>"))]
    if args.ltl:
        from hrspec.automata.ops import omega_equivalent
        from hrspec.translators.ltl2dba import ltl_to_dba

        dbas = [ltl_to_dba(f, max_states=args.max_states) for f in formulas]
        same, lasso = omega_equivalent(dbas[0], dbas[1], max_states=args.max_states)
        shown = None if lasso is None else format_lasso(*lasso)
        f_accepts = lasso is not None and accepts(dbas[0], lasso)
    else:
        from hrspec.automata.ops import equivalent
        from hrspec.translators.ltlf2dfa import ltlf_to_dfa

        dfas = [ltlf_to_dfa(f, max_states=args.max_states) for f in formulas]
        same, word = equivalent(dfas[0], dfas[1])
        shown = None if word is None else format_word(word)
        f_accepts = word is not None and accepts(dfas[0], word)
    if same:
        print("equivalent")
        return 0
    yes, no = (("-f", texts[0]), ("-g", texts[1]))
    if not f_accepts:
        yes, no = no, yes
    print(f"not equivalent: {shown} is accepted by {yes[0]} ({yes[1]}) and rejected by "
          f"{no[0]} ({no[1]})")
    return 1
