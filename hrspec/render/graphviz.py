"""The one place hrspec runs Graphviz's ``dot``: finding it, running it with a time limit,
the size rule of what is given to it, and drawing many graphs at once (:func:`render_svgs`).

:func:`to_svg` is the picture of one object for a notebook: a run is drawn by
:mod:`hrspec.render.picture` (no Graphviz needed), anything :func:`hrspec.render.dot.to_dot`
draws goes through ``dot``.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import threading
from typing import Any

from hrspec.errors import HrspecError

__all__ = ["GraphvizError", "GraphvizStuck", "find_dot", "run_dot", "render_svgs", "fits",
           "to_svg", "DOT_SAFETY_SECONDS", "DOT_MAX_VERTICES", "DOT_MAX_EDGES"]

#: The size rule for pictures: graphs with more vertices are not given to Graphviz (its
#: layout time grows quickly beyond this; a 144-vertex, 504-edge game takes ~5 s).
DOT_MAX_VERTICES = 100
#: Graphs with more edges are not given to Graphviz either.
DOT_MAX_EDGES = 300

#: ``dot`` runs longer than this are treated as a failure of the whole command (never as a
#: silently missing picture): what is drawn is chosen by size, so a healthy ``dot`` never
#: comes near it.
DOT_SAFETY_SECONDS = 600.0


class GraphvizError(HrspecError):
    """Graphviz's ``dot`` failed or could not be run."""


class GraphvizStuck(GraphvizError):
    """``dot`` ran past :data:`DOT_SAFETY_SECONDS`."""


def find_dot() -> str | None:
    """The path of Graphviz's ``dot`` on ``PATH``, or None."""
    return shutil.which("dot")


def run_dot(dot_text: str, dot_exe: str, fmt: str = "svg") -> str:
    """``dot -T<fmt>`` of ``dot_text``: the output as text.

    Raises
    ------
    GraphvizError
        If ``dot`` cannot be started or exits with an error; :class:`GraphvizStuck` if it
        runs past :data:`DOT_SAFETY_SECONDS` (a fault, not a size decision).
    """
    try:
        res = subprocess.run([dot_exe, f"-T{fmt}"], input=dot_text.encode("utf-8"),
                             capture_output=True, timeout=DOT_SAFETY_SECONDS, check=False)
    except subprocess.TimeoutExpired:
        raise GraphvizStuck(f"{dot_exe}: still running after {DOT_SAFETY_SECONDS:g} s "
                            "(limit DOT_SAFETY_SECONDS); Graphviz looks stuck") from None
    except OSError as exc:
        raise GraphvizError(f"{dot_exe}: cannot run: {exc.strerror or str(exc)}") from None
    if res.returncode != 0:
        err = res.stderr.decode("utf-8", "replace").strip().splitlines()
        raise GraphvizError(f"{dot_exe} -T{fmt} failed (exit {res.returncode})"
                            + (f": {err[0]}" if err else ""))
    return res.stdout.decode("utf-8", "replace")


_SVG = re.compile(r"<svg\b.*?</svg>", re.DOTALL)
_PAGE_ID = re.compile(r'<g id="page\d+,\d+_graph0"')
#: Graphs per ``dot`` process (fixed, so that the output does not depend on the CPU count).
_SHARE = 12


def render_svgs(dot_texts: list[str], dot_exe: str, *, workers: int = 1,
                progress=None) -> list[tuple[str, str]]:
    """``(svg element, note)`` for every graph of ``dot_texts``, in order: the ``<svg>``
    element (no XML prologue) and ``""``, or ``""`` and why ``dot`` failed on that graph.

    Graphs are laid out a dozen per ``dot`` process (starting a process per graph costs more
    than drawing a small one), ``workers`` processes at a time; a dozen that fails is drawn
    graph by graph so that the failure is pinned on its graph. The SVG of a graph is the
    same as ``dot`` alone would draw it, whatever ``workers``. ``progress`` (if given) is
    called with the number of graphs drawn so far.

    Raises
    ------
    GraphvizStuck
        If a ``dot`` process runs past :data:`DOT_SAFETY_SECONDS`.
    """
    n = len(dot_texts)
    if n == 0:
        return []
    shares = [list(range(a, min(a + _SHARE, n))) for a in range(0, n, _SHARE)]
    workers = max(1, min(workers, len(shares)))
    results: list[tuple[str, str] | None] = [None] * n
    stop = threading.Event()  # set when the caller is interrupted: start no more dot

    def draw(share: list[int]) -> None:
        if stop.is_set():
            return
        try:
            text = run_dot("".join(dot_texts[i] for i in share), dot_exe)
            svgs = _SVG.findall(text)
        except GraphvizStuck:
            raise
        except GraphvizError:
            svgs = []
        if len(svgs) == len(share):
            for i, svg in zip(share, svgs):
                # dot names the root group of the 2nd, 3rd... graph of an input "page0,1_graph0"
                results[i] = (_PAGE_ID.sub('<g id="graph0"', svg.strip(), count=1), "")
            return
        for i in share:  # one at a time, to name the graph dot refuses
            if stop.is_set():
                return
            try:
                found = _SVG.findall(run_dot(dot_texts[i], dot_exe))
                results[i] = (found[0].strip(), "") if found else ("", "dot wrote no SVG")
            except GraphvizStuck:
                raise
            except GraphvizError as exc:
                results[i] = ("", f"dot failed: {exc}")

    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(max_workers=workers) as pool:
        try:
            for fut in [pool.submit(draw, share) for share in shares]:
                fut.result()
                if progress is not None:
                    progress(sum(r is not None for r in results))
        except BaseException:
            stop.set()
            pool.shutdown(wait=True, cancel_futures=True)
            raise
    return [r if r is not None else ("", "dot wrote no SVG") for r in results]


def fits(vertices: int, edges: int) -> bool:
    """Whether a graph of this size is given to Graphviz (:data:`DOT_MAX_VERTICES`,
    :data:`DOT_MAX_EDGES`)."""
    return vertices <= DOT_MAX_VERTICES and edges <= DOT_MAX_EDGES


def _graph_size(obj: Any) -> tuple[int, int]:
    from hrspec.automata.dfa import SymbolicAutomaton
    from hrspec.games.arena import Arena

    if isinstance(obj, SymbolicAutomaton):
        return obj.num_states, obj.num_edges
    if isinstance(obj, Arena):
        return obj.num_vertices, obj.num_edges
    return obj.game.num_vertices, obj.game.arena.num_edges  # a Sol result


def to_svg(obj: Any) -> str | None:
    """The picture of ``obj`` as an SVG document.

    A run (:class:`hrspec.controller.run.RunResult`) is drawn by
    :func:`hrspec.render.picture.render_svg`. An automaton, an arena or a ``Sol`` result is
    drawn by ``dot`` from :func:`hrspec.render.dot.to_dot`; the result is None without
    ``dot`` on ``PATH``, for a graph beyond the size rule (:func:`fits`) or when ``dot``
    fails.

    Raises
    ------
    TypeError
        For an object hrspec does not draw.
    """
    from hrspec.controller.run import RunResult, trace_of
    from hrspec.render.dot import to_dot

    if isinstance(obj, RunResult):
        from hrspec.render.picture import render_svg

        return render_svg(obj.spec.world, trace_of(obj))
    dot_text = to_dot(obj)
    dot_exe = find_dot()
    if dot_exe is None or not fits(*_graph_size(obj)):
        return None
    try:
        return run_dot(dot_text, dot_exe)
    except GraphvizError:
        return None
