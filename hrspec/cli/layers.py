"""``hrspec layers FILE.hrs``: layers, contexts, local env variables, inside states and exits."""

from __future__ import annotations

import argparse

__all__ = ["register", "run", "describe_layers"]

_LAYER_NAMES = {0: "cells (context: a room)", 1: "rooms (context: a floor)",
                2: "floors (context: the building)"}


def register(subparsers) -> None:
    """Add the ``layers`` subcommand."""
    p = subparsers.add_parser("layers", help="show the layering and the local game graphs",
                              description="Print each layer, its contexts, and for each context "
                              "the local environment variables, inside states and exits.")
    p.add_argument("file", help="the .hrs file")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="name the environment variables by their atoms in the local games "
                        "(open_d1, closed_d1, holding_bottle)")
    p.set_defaults(func=run)


def _env_words(world, env_atoms) -> str:
    """A local game's environment variables in the DSL's words: the doors it sees (at layer 0
    open or closed; above, seen open, seen closed or not seen) and the observed items."""
    from hrspec.world import closed_atom, holding_atom, open_atom

    atoms = set(env_atoms)
    doors = [d for d in sorted(world.doors) if open_atom(d) in atoms]
    seen = any(closed_atom(d) in atoms for d in doors)
    items = [i for i in sorted(world.items) if holding_atom(i) in atoms]
    parts = []
    if doors:
        parts.append(", ".join(f"open({d})" for d in doors)
                     + (" (each seen open, seen closed or not seen)" if seen else ""))
    if items:
        parts.append(", ".join(f"holding({i})" for i in items) + " (observed)")
    return "; ".join(parts) or "(none)"


def describe_layers(world, verbose: bool = False) -> str:
    """The text ``hrspec layers`` prints for ``world`` (``verbose``: environment variables
    as the local games' atoms)."""
    from hrspec.world import contexts, local_game, post

    lines: list[str] = []
    for layer in (0, 1, 2):
        lines.append(f"layer {layer}: {_LAYER_NAMES[layer]}")
        for ctx in contexts(world, layer):
            g = local_game(world, layer, ctx)
            lines.append(f"  context {ctx}")
            lines.append("    env: " + ((", ".join(g.env_atoms) or "(none)") if verbose
                                      else _env_words(world, g.env_atoms)))
            if layer == 0:
                n_cells = len(g.inside.cells)  # type: ignore[attr-defined]
                lines.append(f"    inside: {n_cells} cells x {1 << len(world.items)} held sets "
                             f"= {len(g.inside)} states")
                exits = sorted({g.name(p).split("+")[0] for p in g.exits})
            else:
                lines.append("    inside: " + ", ".join(g.name(y) for y in g.inside))
                exits = [g.name(y) for y in g.exits]
            lines.append("    exits: " + (", ".join(exits) or "(none)"))
            if layer < 2:
                lines.append("    post: " + (", ".join(post(world, layer, ctx)) or "(none)"))
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run ``hrspec layers``; returns the exit status."""
    from hrspec.world import load_spec_file

    loaded = load_spec_file(args.file)
    print(describe_layers(loaded.world, args.verbose))
    return 0
