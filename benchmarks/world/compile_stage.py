"""The compile stage: every automaton of a generated building, per context or once per formula.

For each building, two ways to build every task DFA, local assumption DBA and φ·ψ automaton
(both semantics, with and without stay letters), interleaved ``--rounds`` times in one process:

* ``per context`` — what the consumers did before the compile stage: each context translates
  its own task and the conjunction of its own assumptions (``ltlf_to_dfa`` / ``ltl_to_dba`` with
  no cache), then builds its φ·ψ automata (``local_spec``, whose own cache is cleared first);
* ``compiled`` — ``compile_spec(spec).build_all(...)``: one translation per distinct formula.

Prints the translations each made and the median CPU seconds (``time.process_time``) and their
ratio.

    python benchmarks/world/compile_stage.py [--rounds 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

from hrspec.automata.ops import ignoring
from hrspec.hierarchy.specs import local_spec
from hrspec.logic.ast import and_
from hrspec.translators.ltl2dba import ltl_to_dba
from hrspec.translators.ltlf2dfa import ltlf_to_dfa
from hrspec.world import contexts, load_reference_spec
from hrspec.world.arenas import STAY_ATOM, local_assumptions
from hrspec.world.compiled import compile_spec
from hrspec.world.generate import BuildingParams, building_spec

SEMANTICS = ("whole", "prefix")


def per_context(spec) -> int:
    """Every automaton, translated context by context; the number of translations."""
    local_spec.cache_clear()
    n = 0
    for layer in (0, 1, 2):
        compiled = compile_spec(spec)  # only for the list of targets
        for ctx in contexts(spec.world, layer):
            task = ltlf_to_dfa(spec.task(ctx))
            conjuncts = local_assumptions(spec, layer, ctx)
            n += 1
            if conjuncts:
                ltl_to_dba(and_(*conjuncts))
                n += 1
            for target in compiled.targets(layer, ctx):
                for semantics in SEMANTICS:
                    aut = local_spec(task, ctx, target, semantics)
                    if layer > 0:
                        ignoring(aut, STAY_ATOM)
    return n


def once(spec) -> int:
    """Every automaton from one compile stage; the number of translations."""
    local_spec.cache_clear()
    compiled = compile_spec(spec)
    for semantics in SEMANTICS:
        compiled.build_all(semantics)
    return compiled.translations


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    specs = [("reference", load_reference_spec())]
    for floors, rooms, cells in ((2, 4, 3), (3, 8, 3), (6, 8, 5)):
        for mission in ("reach", "patrol"):
            params = BuildingParams(floors=floors, rooms=rooms, cells=cells, mission=mission)
            specs.append((f"{floors}x{rooms}x{cells} {mission}", building_spec(params)))
    print(f"{'building':<18} {'contexts':>8} {'per-context tr.':>15} {'compiled tr.':>12} "
          f"{'per-context s':>13} {'compiled s':>10} {'ratio':>6}")
    for name, spec in specs:
        times: dict[str, list[float]] = {"per": [], "once": []}
        counts = {}
        for _ in range(args.rounds):
            for key, fn in (("per", per_context), ("once", once)):
                t = time.process_time()
                counts[key] = fn(spec)
                times[key].append(time.process_time() - t)
        per, one = statistics.median(times["per"]), statistics.median(times["once"])
        n_ctx = sum(len(contexts(spec.world, layer)) for layer in (0, 1, 2))
        print(f"{name:<18} {n_ctx:>8} {counts['per']:>15} {counts['once']:>12} "
              f"{per:>13.3f} {one:>10.3f} {per / one if one else float('nan'):>6.2f}")


if __name__ == "__main__":
    main()
