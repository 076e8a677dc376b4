"""The flat GR(1) game of a generated building for slugs — benchmark code, not hrspec's API.

The same game as the omega baseline of :mod:`flat` (``solve_flat_gr1``): one Boolean input per
door with the liveness ``G F open(d)``, one integer output ``pos`` (the robot's cell), which
moves to a 4-neighbour of its room, through a door open in the *new* input, along a stair, or
stays (the system reads the new inputs: slugs' default, omega's ``moore = False``); the start
cell initially; reach: ``G F (pos = target cell)``, patrol: one ``G F`` goal per floor (its
patrol room) plus ``G F`` the start cell (patrol-forever: the start room). Realizable from the start cell for every initial input.

The game is written in slugs' structured format, compiled to ``slugsin`` with slugs' own
``tools/StructuredSlugsParser/compiler.py`` and solved with ``slugs`` (no strategy option:
realizability only). slugs is not a dependency of hrspec: build it from
github.com/VerifiableRobotics/slugs (``cd src; make``; it bundles CUDD) and pass its checkout
with ``--slugs DIR`` or ``$SLUGS_DIR`` (without either, the result is ``missing``)::

    SLUGS_DIR=~/src/slugs python benchmarks/hierarchy/flat_slugs.py --floors 6 --rooms 8 --cells 5

prints one JSON line: ``status`` (``ok`` | ``timeout`` | ``missing`` | ``error``),
``realizable``, ``cpu`` (CPU seconds of the slugs process), ``compile_cpu`` (of slugs' compiler)
and sizes.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from flat import patrol_rooms  # noqa: E402

from hrspec.world.generate import BuildingParams, building_spec  # noqa: E402

__all__ = ["structured_spec", "slugs_dir", "solve_flat_slugs"]

TIMEOUT = 300.0


def slugs_dir() -> Path | None:
    """The slugs checkout (``$SLUGS_DIR``), or None."""
    home = os.environ.get("SLUGS_DIR")
    return Path(home) if home else None


def structured_spec(p: BuildingParams) -> tuple[str, dict]:
    """``(text, sizes)``: the flat GR(1) game of building ``p`` in slugs' structured format."""
    from hrspec.world import pose_moves
    from hrspec.world.model import Pose

    w = building_spec(p).world
    cells = sorted(w.cell_room)
    index = {c: i for i, c in enumerate(cells)}
    doors = sorted(w.doors)
    dvar = {d: f"o{i}" for i, d in enumerate(doors)}
    lines = ["[INPUT]", *dvar.values(), "", "[OUTPUT]", f"pos:0...{len(cells) - 1}", "",
             "[SYS_INIT]", f"pos = {index[w.start]}", "", "[SYS_TRANS]"]
    for c in cells:
        free = sorted({index[m.cell] for m in pose_moves(w, frozenset(), Pose(c))})
        terms = [f"pos' = {j}" for j in free]
        terms += [f"({dvar[d]}' & pos' = {index[w.doors[d].other(c)]})" for d in w.doors_at(c)]
        lines.append(f"pos = {index[c]} -> ({' | '.join(terms)})")
    lines += ["", "[ENV_LIVENESS]", *dvar.values(), "", "[SYS_LIVENESS]"]
    if p.mission == "reach":
        lines.append(f"pos = {index[w.items['target'].cell]}")
    else:
        rooms = patrol_rooms(p) + (["f1.r1"] if p.mission == "patrol-forever" else [])
        for q in rooms:
            lines.append(" | ".join(f"pos = {index[c]}" for c in sorted(w.rooms[q].cells)))
        if p.mission == "patrol":
            lines.append(f"pos = {index[w.start]}")
    return "\n".join(lines) + "\n", {"doors": len(doors), "cells": len(cells)}


def _child_cpu(cmd: list[str], timeout: float, stdout) -> tuple[str, float, str]:
    """``(status, CPU seconds, stderr)`` of one child process (killed after ``timeout`` s)."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=stdout, stderr=subprocess.PIPE, text=True)
    while True:
        try:
            _, err = proc.communicate(timeout=0.25)
            break
        except subprocess.TimeoutExpired:
            if time.perf_counter() - start > timeout:
                proc.kill()
                proc.communicate()
                return "timeout", time.perf_counter() - start, ""
    # the child has been reaped by communicate(): its rusage is in RUSAGE_CHILDREN
    return ("ok" if proc.returncode == 0 else "error"), -1.0, err


def _run_timed(cmd: list[str], timeout: float, stdout=subprocess.DEVNULL) -> tuple[str, float, str]:
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    status, wall, err = _child_cpu(cmd, timeout, stdout)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return status, (wall if status == "timeout" else cpu), err


def solve_flat_slugs(p: BuildingParams, timeout: float = TIMEOUT, slugs: Path | None = None
                     ) -> dict:
    """Translate, compile and solve building ``p`` with slugs; CPU seconds of each stage."""
    home = slugs or slugs_dir()
    if home is None:
        return {"status": "missing", "cpu": None}
    binary = home / "src" / "slugs"
    compiler = home / "tools" / "StructuredSlugsParser" / "compiler.py"
    if not binary.is_file() or not compiler.is_file():
        return {"status": "missing", "cpu": None}
    text, out = structured_spec(p)
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp) / "flat.structuredslugs"
        src.write_text(text)
        target = Path(tmp) / "flat.slugsin"
        with open(target, "w") as fh:
            status, cpu, err = _run_timed([sys.executable, str(compiler), str(src)], timeout, fh)
        out["compile_cpu"] = cpu
        if status != "ok":
            return {**out, "status": status, "cpu": None, "error": err.strip()[-300:]}
        status, cpu, err = _run_timed([str(binary), str(target)], timeout)
    out.update(status=status, cpu=cpu if status != "timeout" else None)
    if status == "timeout":
        out["wall"] = cpu
    elif "RESULT: Specification is realizable." in err:
        out["realizable"] = True
    elif "RESULT: Specification is unrealizable." in err:
        out["realizable"] = False
    else:
        out.update(status="error", error=err.strip()[-300:])
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--floors", type=int, required=True)
    ap.add_argument("--rooms", type=int, required=True)
    ap.add_argument("--cells", type=int, required=True)
    ap.add_argument("--doors-per-wall", type=int, default=1)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--mission", default="reach", choices=("reach", "patrol", "patrol-forever"))
    ap.add_argument("--doors", default="adjacent", choices=("adjacent", "serpentine"))
    ap.add_argument("--timeout", type=float, default=TIMEOUT)
    ap.add_argument("--slugs", type=Path, default=None, help="slugs checkout (built)")
    ap.add_argument("--print-spec", action="store_true", help="print the structured spec only")
    args = ap.parse_args(argv)
    p = BuildingParams(args.floors, args.rooms, args.cells, args.doors_per_wall, args.seed,
                       args.mission, args.doors)
    if args.print_spec:
        sys.stdout.write(structured_spec(p)[0])
        return 0
    print(json.dumps(solve_flat_slugs(p, args.timeout, args.slugs)), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
