"""Flat (monolithic) baselines for generated buildings — benchmark code, not hrspec's API.

(a) ``aa``: the whole layer-0 game of the world (:func:`hrspec.world.flat_game`: every door
    configuration × every pose) as one explicit arena, the mission as one LTLf formula over
    layer-0 labels, one DBA per door assumption ``G F open(d)``, solved with hrspec's explicit
    assume-admissible solver (:func:`hrspec.solver.assume_admissible.solve_assume_admissible`).
(b) ``gr1``: a GR(1) game solved symbolically with ``omega`` over ``dd.cudd`` (optional bench
    dependency: ``pip install omega`` — dd.cudd must be the Cython build). Environment: one
    Boolean per door, liveness ``G F open(d)``; system: the robot cell, an integer variable
    ``pos`` (omega encodes it in binary), moves to a 4-neighbour of its room, through a door open
    in the *new* env state, along a stair, or stays. Reach: ``G F (pos = target cell)``;
    patrol: one ``G F`` goal per floor (its patrol room) plus ``G F`` the start cell;
    patrol-forever: the same with the start room ``f1.r1`` instead of the start cell.

Run one baseline as a child process with a timeout and peak memory (VmHWM of the child):

    python benchmarks/hierarchy/flat.py aa --floors 1 --rooms 2 --cells 2 --mission reach
    python benchmarks/hierarchy/flat.py gr1 --floors 6 --rooms 8 --cells 5 --mission reach

:func:`run_baseline` does that from Python and returns a dict (``status`` ``ok`` | ``timeout``
| ``limit`` | ``error`` | ``missing``, ``seconds``, ``peak_mb``, sizes).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402

TIMEOUT = 120.0
OR = " \\/ "
AA_MAX_STATES = 2_000_000      # |X|·|Y| of the flat game before building it
AA_MAX_PRODUCT = 1_000_000     # product vertices (solver limit; larger ones do not finish in 120 s)


# --------------------------------------------------------------------------- mission formulas


def patrol_rooms(p: BuildingParams) -> list[str]:
    """Qualified patrol room of every floor (as in :mod:`hrspec.world.generate`)."""
    return [f"f{f}.r{p.rooms // 2 + 1}" for f in range(1, p.floors + 1)]


def flat_task_ltlf(p: BuildingParams) -> str:
    """The mission as one LTLf formula over layer-0 labels (mangled atoms).

    reach: ``F holding_target``; patrol: ``F (at_f1_rP & F (at_f2_rP & … F at_f1_r1))``.
    """
    if p.mission == "reach":
        return "F holding_target"
    def at(q: str) -> str:
        return "at_" + q.replace(".", "_")

    inner = at("f1.r1")
    for q in reversed(patrol_rooms(p)):
        inner = f"{at(q)} & F ({inner})"
    return f"F ({inner})"


# --------------------------------------------------------------------------- (a) explicit AA


def solve_flat_aa(p: BuildingParams, max_states: int = AA_MAX_STATES) -> dict:
    """Build and solve the flat layer-0 AA game; sizes and seconds per stage."""
    from hrspec.games.arena import arena_from_game_graph
    from hrspec.grammar.formula import parse_formula
    from hrspec.logic.ast import atoms_of
    from hrspec.solver.assume_admissible import solve_assume_admissible as solve
    from hrspec.translators.ltl2dba import ltl_to_dba
    from hrspec.translators.ltlf2dfa import ltlf_to_dfa
    from hrspec.world import flat_game

    out: dict = {"doors": 0}
    t0 = time.perf_counter()
    spec = building_spec(p)
    out["doors"] = len(spec.world.doors)
    out["stage"] = "flat_game"
    g = flat_game(spec.world, max_states=max_states)
    out["flat_states"] = len(g.env_states) * len(g.sys_states)
    out["stage"] = "arena"
    x0 = frozenset(g.env_atoms)
    arena, ids = arena_from_game_graph([(x0, g.initial)], g.env_moves, g.sys_moves, g.label,
                                       dead_ends="loop", max_vertices=4 * max_states)
    out["arena_vertices"] = arena.num_vertices
    out["arena_edges"] = arena.num_edges
    t1 = time.perf_counter()
    out["stage"] = "automata"
    dfa = ltlf_to_dfa(parse_formula(flat_task_ltlf(p), logic="ltlf"))
    env = set(g.env_atoms)
    dbas = [ltl_to_dba(c) for c in spec.assumption_conjuncts if atoms_of(c) <= env]
    out["stage"] = "solve"
    sol = solve(arena, dfa, dbas or None, concept="aa" if dbas else "winning",
                initial={ids[("env", x0, g.initial)]}, max_vertices=AA_MAX_PRODUCT)
    t2 = time.perf_counter()
    out.update(stage="done", realizable=bool(getattr(sol, "realizable", True)),
               build_seconds=t1 - t0, solve_seconds=t2 - t1, seconds=t2 - t0)
    stats = getattr(sol, "stats", None) or {}
    for k in ("product_vertices", "parity_vertices"):
        if k in stats:
            out[k] = stats[k]
    return out


# --------------------------------------------------------------------------- (b) GR(1) omega


def gr1_available() -> bool:
    """Whether omega and dd.cudd import."""
    try:
        import dd.cudd  # noqa: F401
        import omega.games.gr1  # noqa: F401
    except ImportError:
        return False
    return True


def solve_flat_gr1(p: BuildingParams) -> dict:
    """The flat GR(1) game with omega over dd.cudd; realizability from the start cell."""
    import dd.cudd
    from omega.games import gr1
    from omega.symbolic import temporal as trl

    from hrspec.world import pose_moves
    from hrspec.world.model import Pose

    t0 = time.perf_counter()
    spec = building_spec(p)
    w = spec.world
    cells = sorted(w.cell_room)
    index = {c: i for i, c in enumerate(cells)}
    doors = sorted(w.doors)
    dvar = {d: f"o{i}" for i, d in enumerate(doors)}
    aut = trl.Automaton()
    assert isinstance(aut.bdd, dd.cudd.BDD), "omega is not using dd.cudd"
    aut.declare_variables(pos=(0, len(cells) - 1), **{v: "bool" for v in dvar.values()})
    aut.varlist["env"] = list(dvar.values())
    aut.varlist["sys"] = ["pos"]
    aut.prime_varlists()
    bdd = aut.bdd
    # system action: per cell, the moves that need no door, and per door the move it allows
    action = bdd.true
    for c in cells:
        y = Pose(c)
        free = {index[m.cell] for m in pose_moves(w, frozenset(), y)}
        terms = [f"pos' = {j}" for j in sorted(free)]
        for d in w.doors_at(c):
            j = index[w.doors[d].other(c)]
            terms.append(f"({dvar[d]}' /\\ pos' = {j})")
        action &= aut.add_expr(f"(pos = {index[c]}) => ({OR.join(terms)})")
    action &= aut.add_expr(f"pos' <= {len(cells) - 1}")
    aut.init["env"] = "TRUE"
    aut.init["sys"] = f"pos = {index[w.start]}"
    aut.action["env"] = bdd.true
    aut.action["sys"] = action
    aut.win["<>[]"] = aut.bdds_from(*[f"~ {v}" for v in dvar.values()]) if dvar else [bdd.false]
    if p.mission == "reach":
        tcell = w.items["target"].cell
        goals = [f"pos = {index[tcell]}"]
    else:
        goals = [OR.join(f"pos = {index[c]}" for c in sorted(w.rooms[q].cells))
                 for q in patrol_rooms(p)]
        if p.mission == "patrol-forever":  # the hierarchy's goal is the start room
            goals.append(OR.join(f"pos = {index[c]}" for c in sorted(w.rooms["f1.r1"].cells)))
        else:
            goals.append(f"pos = {index[w.start]}")
    aut.win["[]<>"] = aut.bdds_from(*goals)
    aut.qinit = r"\A \A"
    aut.plus_one = True
    aut.moore = False      # the system sees the new door state (Mealy), as in hrspec's arena
    out = {"doors": len(doors), "cells": len(cells), "bits": len(aut.vars["pos"]["bitnames"])
           if "bitnames" in aut.vars["pos"] else None}
    t1 = time.perf_counter()
    z, yij, xijk = gr1.solve_streett_game(aut)
    t2 = time.perf_counter()
    init = aut.add_expr(f"pos = {index[w.start]}")
    out.update(realizable=bool((init & ~z) == bdd.false), build_seconds=t1 - t0,
               solve_seconds=t2 - t1, seconds=t2 - t0, bdd_nodes=len(bdd), stage="done")
    return out


# --------------------------------------------------------------------------- child process


def _peak_kb(pid: int) -> int:
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return 0


def run_baseline(which: str, p: BuildingParams, timeout: float = TIMEOUT) -> dict:
    """Run baseline ``which`` (``aa`` | ``gr1``) on ``p`` in a child process."""
    if which == "gr1" and not gr1_available():
        return {"status": "missing", "seconds": None, "peak_mb": None}
    cmd = [sys.executable, str(Path(__file__).resolve()), which, "--floors", str(p.floors),
           "--rooms", str(p.rooms), "--cells", str(p.cells), "--doors-per-wall",
           str(p.doors_per_wall), "--seed", str(p.seed), "--mission", p.mission, "--doors", p.doors]
    result = run_child(cmd, timeout)
    result.setdefault("seconds", None)
    return result


def run_child(cmd: list[str], timeout: float) -> dict:
    """Run a child that prints one JSON line; kill it after ``timeout`` seconds. The result
    has ``status`` (the child's, ``timeout`` or ``error``), ``wall`` and ``peak_mb``."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONHASHSEED": "0"})
    peak = 0
    while True:
        try:
            stdout, stderr = proc.communicate(timeout=0.25)
            break
        except subprocess.TimeoutExpired:
            peak = max(peak, _peak_kb(proc.pid))
            if time.perf_counter() - start > timeout:
                proc.kill()
                proc.communicate()
                return {"status": "timeout", "wall": time.perf_counter() - start,
                        "peak_mb": peak / 1024}
    lines = [ln for ln in stdout.splitlines() if ln.startswith("{")]
    if lines:
        result = json.loads(lines[-1])
    else:
        tail = stderr.strip().splitlines()[-1:] or ["no output"]
        result = {"status": "error", "error": tail[0]}
    result["wall"] = time.perf_counter() - start
    if result.get("peak_mb") is None:
        result["peak_mb"] = peak / 1024
    return result


def _child(args: argparse.Namespace) -> int:
    from hrspec.errors import LimitExceededError

    p = BuildingParams(args.floors, args.rooms, args.cells, args.doors_per_wall, args.seed,
                       args.mission, args.doors)
    fn = solve_flat_aa if args.which == "aa" else solve_flat_gr1
    try:
        out = fn(p)
        out["status"] = "ok"
    except LimitExceededError as exc:
        out = {"status": "limit", "error": str(exc), "seconds": None}
    except MemoryError:
        out = {"status": "limit", "error": "MemoryError", "seconds": None}
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps(out), flush=True)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("which", choices=("aa", "gr1"))
    ap.add_argument("--floors", type=int, required=True)
    ap.add_argument("--rooms", type=int, required=True)
    ap.add_argument("--cells", type=int, required=True)
    ap.add_argument("--doors-per-wall", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--mission", default="reach", choices=("reach", "patrol", "patrol-forever"))
    ap.add_argument("--doors", default="adjacent", choices=("adjacent", "serpentine"))
    ap.add_argument("--in-process", action="store_true", help="no child process (debugging)")
    args = ap.parse_args(argv)
    return _child(args)


if __name__ == "__main__":
    sys.exit(main())
