"""Solving a spec's local games under G F and under F G assumptions, CPU time, interleaved.

The bundled reference spec with its ``assume forall d in doors: G F open(d)`` (today's path:
one DBA, the 4-priority reduction with pruning, merging and reduced games) against the same
spec with ``F G open(d)`` (persistence: the Emerson–Lei reduction on explicit games), with
``G F open(d) | F G open(d)`` (two automata per door: rooms with many doors exceed the
Emerson–Lei solver's limit of 8 acceptance sets) and with the G F line's DBA read as the
Emerson–Lei condition ``Inf(0)`` (the general path on a G F assumption). Each variant solves every local game of the spec (every
layer, context and target, from every start, congruent contexts shared) in a fresh
``WorldProblem``; rows are the median of ``REPS`` interleaved runs after one warm-up round
(translations are cached). ``ratio`` is the row's time over the G F row's.

    python benchmarks/aa_general/bench_world.py
"""

from __future__ import annotations

import statistics
import time

from hrspec.controller.run import run_mission
from hrspec.errors import LimitExceededError
from hrspec.world import load_spec, post
from hrspec.world.compiled import CompiledSpec
from hrspec.world.layering import contexts
from hrspec.world.problem import WorldProblem

REPS = 7
GF_LINE = "assume forall d in doors: G F open(d)"


def _text() -> str:
    from importlib.resources import files

    return files("hrspec.data").joinpath("robot_building.hrs").read_text()


VARIANTS = {
    "G F open(d)": GF_LINE,
    "F G open(d)": "assume forall d in doors: F G open(d)",
    "G F open(d) | F G open(d)": "assume forall d in doors: G F open(d) | F G open(d)",
}


class _EmersonLeiSpec(CompiledSpec):
    """The compile stage with one DBA of the G F conjuncts as Emerson-Lei Inf(0) (the general
    path)."""

    __slots__ = ()

    def local_assumption(self, layer, context):
        from hrspec.solver.aa_general import Assumption
        from hrspec.solver.emerson_lei import Inf

        dba = self.assumption_dba(layer, context)
        return None if dba is None else Assumption((dba,), Inf(0))


def _solve_all(spec, general: bool = False) -> tuple[float, int, int]:
    """CPU seconds to solve every local game; solves and the largest product."""
    problem = WorldProblem(spec, compiled=_EmersonLeiSpec(spec) if general else None)
    biggest = 0
    t0 = time.process_time()
    for layer in (0, 1, 2):
        for ctx in contexts(spec.world, layer):
            targets = (ctx,) if layer == 2 else (*post(spec.world, layer, ctx), ctx)
            for target in targets:
                sol = problem.strategy(layer, ctx, target).solution
                biggest = max(biggest, sol.stats.get("product_vertices", 0))
    return time.process_time() - t0, problem.solves, biggest


def _generated(floors: int, rooms: int, cells: int) -> str:
    from hrspec.world.generate import BuildingParams, generate_building

    return generate_building(BuildingParams(floors=floors, rooms=rooms, cells=cells))


def _table(title: str, text: str) -> None:
    specs = {name: load_spec(text.replace(GF_LINE, line), "s.hrs")
             for name, line in VARIANTS.items()}
    rows = [(name, spec, False) for name, spec in specs.items()]
    rows.append(("G F open(d), general path", specs["G F open(d)"], True))
    times: dict[str, list[float]] = {name: [] for name, _, _ in rows}
    info: dict[str, tuple[int, int]] = {}
    for rep in range(REPS + 1):
        for name, spec, general in rows:
            try:
                seconds, solves, biggest = _solve_all(spec, general)
            except LimitExceededError as exc:
                info[name] = (0, 0)
                print(f"{name}: {exc}")
                rows = [r for r in rows if r[0] != name]
                del times[name]
                continue
            if rep:
                times[name].append(seconds)
            info[name] = (solves, biggest)
    base = statistics.median(times["G F open(d)"])
    print(title)
    print(f"{'assumption':30} {'solves':>6} {'max product':>11} {'CPU s':>8} {'ratio':>6}")
    for name, _, _ in rows:
        med = statistics.median(times[name])
        solves, biggest = info[name]
        print(f"{name:30} {solves:6d} {biggest:11d} {med:8.3f} {med / base:6.2f}")
    print(f"{'run (admissible, seed 1)':30} {'steps':>6} {'verdict':>11} {'CPU s':>8}")
    for name, spec in specs.items():
        if name not in times:
            continue
        t0 = time.process_time()
        result = run_mission(spec, env="admissible", seed=1, steps=800)
        print(f"{name:30} {len(result.records):6d} {result.verdict.name:>11} "
              f"{time.process_time() - t0:8.3f}")
    print()


def main() -> None:
    _table("reference spec (robot_building.hrs)", _text())
    _table("generated building 2 floors x 4 rooms x 3x3 cells", _generated(2, 4, 3))


if __name__ == "__main__":
    main()
