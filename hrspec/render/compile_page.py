"""Compile a loaded spec into every automaton and local game the controller can build.

:func:`write_compile_output` writes, under an output directory,

* ``tasks/<context>.dot|json`` — the minimal DFA of each context's task φ^l_ν (``true`` for a
  context without one), for every context of every layer;
* ``assumptions/<n>.dot|json`` — the DBA of the n-th assumption conjunct (0-based, in the
  order of :attr:`LoadedSpec.assumption_conjuncts`);
* ``games/l<layer>_<context>.dot|json`` — the local game G^l_ν as the turn-based arena the
  controller solves (:mod:`hrspec.world.problem`): env vertices are the play's
  letters ``(x, y)``, sys vertices ``(x', y)``; exits are absorbing sinks; above layer 0 the
  system may also stay; letters carry the context atom ``ctx:NAME``; ``assumptions`` lists
  the conjuncts the game uses and ``assumptions_solved`` the formulas it is solved under (a
  floor reads them on observed doors, :func:`hrspec.world.observed_assumption`);
* ``concat/l<layer>_<context>__<target>.dot|json`` — φ·ψ^l_ν(ν') for every ν' ∈ Post(ν)
  and for ν' = ν (stay), at layers 0 and 1 (the top layer only ever plays its task);
* ``index.html`` listing all of them per layer and context, with inline SVG drawn by
  Graphviz's ``dot`` when it is on ``PATH`` (everything else works without it);
* ``.hrspec-manifest.json`` listing the files above (see :class:`hrspec.output.OutputTree`).

What is drawn is decided by size alone (:data:`MAX_RENDERED_VERTICES`,
:data:`MAX_RENDERED_EDGES`), never by a timer: a larger local game is drawn as its summary
(one node per system state, an edge where some move leads from one to the other), and a
graph whose summary is still too large gets a note instead of a picture; the DOT and JSON
files are always complete. Output depends only on the spec (and, for the SVG, on the
installed Graphviz): two runs write byte-identical trees, whatever ``PYTHONHASHSEED`` and
the machine's load. Context names are mangled into file names injectively (letters, digits
and ``_`` are kept, ``.`` becomes ``-``, any other character ``~xx`` in hex).

The tree is built beside the output directory and swapped in at the end, so an interrupted
or failed compile leaves the previous tree as it was; files hrspec did not write are kept.
"""

from __future__ import annotations

import html
import json
import os
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from hrspec.automata.dfa import SymbolicAutomaton
from hrspec.formats.automaton import to_json_dict
from hrspec.errors import HrspecError, LimitExceededError
from hrspec.world.arenas import local_arena, local_assumptions
from hrspec.hierarchy.specs import check_semantics, psi_formula
from hrspec.logic.ast import atoms_of
from hrspec.logic.printer import to_str
from hrspec.output import OutputTree
from hrspec.render.dot import automaton_dot, game_summary_dot, local_game_dot
from hrspec.render.graphviz import DOT_MAX_EDGES, DOT_MAX_VERTICES, find_dot, render_svgs
from hrspec.world import LAYERS, TOP_LAYER, LoadedSpec, contexts, local_game, post
from hrspec.world.compiled import CompiledSpec, compile_spec

__all__ = ["write_compile_output", "safe_name", "game_arena", "MAX_DRAWN_VERTICES",
           "MAX_GAME_VERTICES", "MAX_RENDERED_VERTICES", "MAX_RENDERED_EDGES", "CompiledItem",
           "game_summary_dot"]

#: Games with more vertices get a placeholder DOT (JSON is still complete) and no SVG.
MAX_DRAWN_VERTICES = 2000
#: Games with more vertices are not built; their JSON holds the limit and no vertices.
MAX_GAME_VERTICES = 200_000
#: Graphs (automata, games, game summaries) with more vertices are not given to Graphviz
#: (:data:`hrspec.render.graphviz.DOT_MAX_VERTICES`).
MAX_RENDERED_VERTICES = DOT_MAX_VERTICES
#: Graphs with more edges are not given to Graphviz either.
MAX_RENDERED_EDGES = DOT_MAX_EDGES

_LAYER_TITLES = {0: "Layer 0 — cells (context: a room)", 1: "Layer 1 — rooms (context: a floor)",
                 2: "Layer 2 — floors (context: the building)"}


def safe_name(name: str) -> str:
    """An injective, file-system-safe rendering of a context name (``f1.hall`` → ``f1-hall``)."""
    out = []
    for ch in name:
        if ch.isascii() and (ch.isalnum() or ch == "_"):
            out.append(ch)
        elif ch == ".":
            out.append("-")
        else:
            out.append("".join(f"~{b:02x}" for b in ch.encode("utf-8")))
    return "".join(out) or "~"


@dataclass(slots=True)
class CompiledItem:
    """One written artefact: its files, a title, a size line and DOT text (for the SVG)."""

    kind: str
    stem: str  # path relative to the output directory, without extension
    title: str
    size: str
    dot: str | None = None  # None: not drawn
    note: str = ""
    svg: str = field(default="", repr=False)
    vertices: int = 0  # of the graph ``dot`` draws (for the size rule)
    edges: int = 0


# --------------------------------------------------------------------------- games


def game_arena(spec: LoadedSpec, layer: int, ctx: str, max_vertices: int = MAX_GAME_VERTICES):
    """The arena of G^layer_ctx exactly as the controller solves it (see
    :func:`hrspec.world.arenas.local_arena`), its vertex map and the local game graph."""
    return local_arena(spec.world, layer, ctx, max_vertices)


def _game_json(spec: LoadedSpec, layer: int, ctx: str, used: list[int],
               max_vertices: int) -> tuple[dict, object | None]:
    world = spec.world
    g = local_game(world, layer, ctx)
    head = {
        "kind": "local_game", "layer": layer, "context": ctx,
        "env_atoms": list(g.env_atoms),
        "post": list(post(world, layer, ctx)) if layer < TOP_LAYER else [],
        "inside": [g.name(y) for y in g.inside],
        "exits": [{"state": g.name(y), "context": g.exit_context(y)} for y in g.exits],
        "assumptions": used,
        "assumptions_solved": [to_str(c, "ltl") for c in local_assumptions(spec, layer, ctx)],
        "stay_moves": layer > 0,
    }
    try:
        arena, ids, _ = game_arena(spec, layer, ctx, max_vertices)
    except LimitExceededError as exc:
        head.update({"truncated": True, "reason": str(exc), "vertices": [], "edges": []})
        return head, None
    keys = sorted(ids.items(), key=lambda kv: kv[1])
    n = len(keys)
    initial = {(x, y) for y in g.inside for x in g.env_states_at(y)}
    vertices = []
    for (kind, x, y), v in keys:
        vertices.append({
            "id": v, "owner": kind, "env": sorted(x), "sys": g.name(y),
            "label": sorted(arena.labels[v]),
            "initial": kind == "env" and (x, y) in initial,
            "exit": g.is_exit(y),
        })
    off, tgt = arena.succ_offsets, arena.succ_targets
    edges = [{"from": v, "to": tgt[k]} for v in range(n) for k in range(off[v], off[v + 1])]
    head.update({"truncated": False, "num_vertices": n, "num_edges": len(edges),
                 "vertices": vertices, "edges": edges})
    return head, arena


# --------------------------------------------------------------------------- output


def _dump_json(obj: dict) -> str:
    return json.dumps(obj, indent=2, ensure_ascii=False) + "\n"


def _game_json_text(data: dict) -> str:
    """Game JSON: header keys indented, then one vertex and one edge per line (games get big)."""
    lines = ["{"]
    keys = list(data)
    for i, k in enumerate(keys):
        comma = "," if i < len(keys) - 1 else ""
        v = data[k]
        if k in ("vertices", "edges") and v:
            lines.append(f"  {json.dumps(k)}: [")
            lines += [f"    {json.dumps(x, ensure_ascii=False)}" + ("," if j < len(v) - 1 else "")
                      for j, x in enumerate(v)]
            lines.append(f"  ]{comma}")
        else:
            lines.append(f"  {json.dumps(k)}: {json.dumps(v, ensure_ascii=False)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"


def _aut_json(aut: SymbolicAutomaton, extra: dict) -> str:
    d = dict(extra)
    d["label"] = aut.label
    d.update(to_json_dict(aut))
    return _dump_json(d)


def _n(k: int, word: str) -> str:
    return f"{k} {word}" + ("" if k == 1 else "s")


def _size(aut: SymbolicAutomaton) -> str:
    return f"{_n(aut.num_states, 'state')}, {_n(aut.num_edges, 'edge')}"


def _fits(vertices: int, edges: int) -> bool:
    return vertices <= MAX_RENDERED_VERTICES and edges <= MAX_RENDERED_EDGES


def _too_large(what: str, vertices: int, edges: int) -> str:
    return (f"{what} not drawn: {vertices} vertices, {edges} edges (Graphviz draws at most "
            f"{MAX_RENDERED_VERTICES} vertices and {MAX_RENDERED_EDGES} edges); see the DOT "
            "and JSON")


def _workers() -> int:
    return max(1, min(8, os.cpu_count() or 1))


def _render_all(items: list[CompiledItem], dot_exe: str,
                progress: Callable[[str], None] | None) -> None:
    """Fill in ``svg``/``note`` of every item with a DOT text (the result does not depend
    on how many ``dot`` run at a time)."""
    todo = [it for it in items if it.dot is not None]
    say = None if progress is None else (lambda k: progress(f"drawing: {k}/{len(todo)} graphs"))
    texts = [it.dot for it in items if it.dot is not None]
    results = render_svgs(texts, dot_exe, workers=_workers(), progress=say)
    for it, (svg, why) in zip(todo, results):
        it.svg = svg
        if why:
            it.note = (it.note + "; " if it.note else "") + why


def _aut_item(kind: str, stem: str, title: str, aut: SymbolicAutomaton, dot: str,
              what: str) -> CompiledItem:
    if _fits(aut.num_states, aut.num_edges):
        return CompiledItem(kind, stem, title, _size(aut), dot, vertices=aut.num_states,
                            edges=aut.num_edges)
    return CompiledItem(kind, stem, title, _size(aut), None,
                        _too_large(what, aut.num_states, aut.num_edges))


def write_compile_output(spec: LoadedSpec, out_dir: Path | str, *,
                         max_game_vertices: int = MAX_GAME_VERTICES,
                         semantics: str | None = None, force: bool = False,
                         progress: Callable[[str], None] | None = None,
                         compiled: CompiledSpec | None = None) -> list[Path]:
    """Write every task DFA, assumption DBA, local game and φ·ψ automaton of ``spec`` under
    ``out_dir`` (see the module docstring), plus ``index.html``; return the written paths
    in a fixed order (``index.html`` last; the manifest is not listed). ``semantics`` is the
    task reading of the local specifications (:func:`hrspec.hierarchy.specs.local_spec`;
    default the spec's own). ``progress`` receives a short line per step of the work. The
    automata come from ``compiled`` (default: :func:`hrspec.world.compiled.compile_spec` of
    ``spec``).

    The files an earlier compile wrote there and this one does not are removed; every other
    file is kept. A non-empty ``out_dir`` without the manifest is refused unless ``force``.

    Raises
    ------
    HrspecError
        If ``out_dir`` exists and is not a directory, holds a symbolic link, is not empty and
        was not written by hrspec (without ``force``), cannot be written, or two contexts
        mangle to one file name.
    """
    semantics = check_semantics(semantics or spec.semantics)
    if compiled is None:
        compiled = compile_spec(spec)
    elif not compiled.matches(spec):
        raise ValueError("compiled is the CompiledSpec of another spec")
    all_ctx = [(layer, c) for layer in LAYERS for c in contexts(spec.world, layer)]
    _check_file_names(c for _, c in all_ctx)
    dot_exe = find_dot()
    say = progress or (lambda text: None)
    with OutputTree(out_dir, force=force) as tree:
        written: list[Path] = []

        def write(rel: str, text: str) -> None:
            written.append(tree.write(rel, text))

        assumption_items = _write_assumptions(compiled, all_ctx, write, say)
        per_ctx: list[dict] = []
        counts = {"tasks": 0, "games": 0, "concat": 0}
        for number, (layer, ctx) in enumerate(all_ctx, start=1):
            say(f"context {number}/{len(all_ctx)}: layer {layer} {ctx}")
            per_ctx.append(_write_context(compiled, layer, ctx, write, semantics,
                                          max_game_vertices))
            counts["tasks"] += 1
            counts["games"] += 1
            counts["concat"] += len(per_ctx[-1]["concat"])
        if dot_exe is not None:
            items = [a[0] for a in assumption_items]
            for c in per_ctx:
                items += [c["task"], c["game"], *c["concat"]]
            _render_all(items, dot_exe, progress)
        write("index.html", _index_html(spec, assumption_items, per_ctx, counts,
                                        dot_exe is not None))
        say("writing the output directory")
        tree.commit()
    return written


def _check_file_names(names: Iterable[str]) -> None:
    seen: dict[str, str] = {}
    for c in names:
        s = safe_name(c)
        if s in seen and seen[s] != c:
            raise HrspecError(f"contexts {seen[s]!r} and {c!r} map to the same file name {s!r}")
        seen[s] = c


def _write_assumptions(compiled: CompiledSpec, all_ctx: list[tuple[int, str]],
                       write: Callable[[str, str], None], say: Callable[[str], None]
                       ) -> list[tuple[CompiledItem, str, list[str]]]:
    """Write the DBA of every assumption conjunct; its index entry, text and users."""
    spec = compiled.spec
    conjuncts = spec.assumption_conjuncts
    items: list[tuple[CompiledItem, str, list[str]]] = []
    for n, c in enumerate(conjuncts):
        say(f"assumption {n + 1}/{len(conjuncts)}")
        text = to_str(c, "ltl")
        users = [f"l{layer}:{ctx}" for layer, ctx in all_ctx
                 if atoms_of(c) <= set(local_game(spec.world, layer, ctx).env_atoms)]
        for stem, aut, meta, label in _conjunct_automata(compiled, n, c, text):
            write(f"{stem}.json", _aut_json(aut, meta))
            dot = automaton_dot(aut, label=label)
            write(f"{stem}.dot", dot)
            items.append((_aut_item("assumption", stem, label, aut, dot, "automaton"), label,
                          users))
    return items


def _conjunct_automata(compiled: CompiledSpec, n: int, c, text: str) -> list[tuple]:
    """``(stem, automaton, JSON fields, title)`` of conjunct ``n``: its DBA, or for a conjunct
    beyond DBA (persistence) the automata of its Emerson–Lei condition
    (:func:`hrspec.solver.aa_general.assumption_from_ltl`), ``assumptions/N.I``."""
    dba = compiled.conjunct_dba(n)
    if dba is not None:
        return [(f"assumptions/{n}", dba, {"assumption": n, "formula": text}, text)]
    from hrspec.solver.aa_general import assumption_from_ltl

    general = assumption_from_ltl(c)
    cond = str(general.condition)
    return [(f"assumptions/{n}.{i}", aut,
             {"assumption": n, "formula": text, "condition": cond, "automaton": i},
             f"{text} [automaton {i} of {cond}]") for i, aut in enumerate(general.automata)]


def _write_context(compiled: CompiledSpec, layer: int, ctx: str,
                   write: Callable[[str, str], None], semantics: str,
                   max_game_vertices: int) -> dict:
    """Write the task DFA, the local game and the φ·ψ automata of one context; its index
    entries."""
    spec = compiled.spec
    world = spec.world
    g = local_game(world, layer, ctx)
    ftext = to_str(compiled.task_formula(layer, ctx),
                   "ltl" if compiled.infinite(layer, ctx) else "ltlf")
    task = compiled.task_automaton(layer, ctx)
    has_task = any(t.context == ctx for t in spec.tasks)
    stem = f"tasks/{safe_name(ctx)}"
    write(f"{stem}.json", _aut_json(task, {"context": ctx, "layer": layer, "formula": ftext}))
    tdot = automaton_dot(task, label=f"φ {ctx}: {ftext}")
    write(f"{stem}.dot", tdot)
    task_item = _aut_item("task", stem, ftext + ("" if has_task else " (no task)"), task, tdot,
                          "automaton")
    used = [n for n, c in enumerate(spec.assumption_conjuncts)
            if atoms_of(c) <= set(g.env_atoms)]
    data, _ = _game_json(spec, layer, ctx, used, max_game_vertices)
    gstem = f"games/l{layer}_{safe_name(ctx)}"
    write(f"{gstem}.json", _game_json_text(data))
    gdot = local_game_dot(data, MAX_DRAWN_VERTICES)
    write(f"{gstem}.dot", gdot)
    concat_items: list[CompiledItem] = []
    if layer < TOP_LAYER:
        for target in (*post(world, layer, ctx), ctx):
            concat_items.append(_write_concat(compiled, layer, ctx, target, ftext, semantics,
                                              write))
    return {"layer": layer, "context": ctx, "env": list(g.env_atoms),
            "post": list(post(world, layer, ctx)) if layer < TOP_LAYER else [],
            "task": task_item, "game": _game_item(data, gstem, layer, ctx, gdot),
            "concat": concat_items, "assumptions": used}


def _write_concat(compiled: CompiledSpec, layer: int, ctx: str, target: str, ftext: str,
                  semantics: str, write: Callable[[str, str], None]) -> CompiledItem:
    """Write φ·ψ^layer_ctx(target); its index entry."""
    aut = compiled.local_spec(layer, ctx, target, semantics)
    cstem = f"concat/l{layer}_{safe_name(ctx)}__{safe_name(target)}"
    psi = to_str(psi_formula(ctx, target), "ltlf")
    write(f"{cstem}.json", _aut_json(aut, {"layer": layer, "context": ctx, "target": target,
                                           "psi": psi, "task": ftext}))
    cdot = automaton_dot(aut, label=f"φ·ψ {ctx} → {target}: ({ftext}) · {psi}")
    write(f"{cstem}.dot", cdot)
    title = f"stay in {ctx}" if target == ctx else f"exit into {target}"
    return _aut_item("concat", cstem, title, aut, cdot, "automaton")


def _game_item(data: dict, gstem: str, layer: int, ctx: str, gdot: str) -> CompiledItem:
    """The index entry of a local game: drawn whole if small enough, else as its summary by
    system state if that is small enough, else a note (see the module docstring)."""
    title = f"G^{layer}_{ctx}"
    if data.get("truncated"):
        return CompiledItem("game", gstem, title, "not built", None, data.get("reason", ""))
    n, m = data["num_vertices"], data["num_edges"]
    gsize = f"{_n(n, 'vertex').replace('vertexs', 'vertices')}, {_n(m, 'edge')}"
    if n > MAX_DRAWN_VERTICES:
        return CompiledItem("game", gstem, title, gsize, None,
                            f"too large to draw (more than {MAX_DRAWN_VERTICES} vertices); "
                            "the JSON is complete")
    if _fits(n, m):
        return CompiledItem("game", gstem, title, gsize, gdot, vertices=n, edges=m)
    sdot, sn, sm = game_summary_dot(data)
    if _fits(sn, sm):
        return CompiledItem("game", gstem, title, gsize, sdot,
                            f"drawn by system state ({sn} states, {sm} moves): the whole game "
                            f"has more than {MAX_RENDERED_VERTICES} vertices or "
                            f"{MAX_RENDERED_EDGES} edges; see the DOT and JSON",
                            vertices=sn, edges=sm)
    return CompiledItem("game", gstem, title, gsize, None,
                        _too_large("game and its summary", n, m))


# --------------------------------------------------------------------------- HTML


def _links(it: CompiledItem) -> str:
    base = html.escape(it.stem)
    return (f'<a href="{base}.dot">DOT</a> · <a href="{base}.json">JSON</a>')


def _cell(it: CompiledItem, with_svg: bool) -> str:
    parts = [f"<td>{html.escape(it.title)}</td>", f"<td>{html.escape(it.size)}</td>",
             f"<td>{_links(it)}</td>"]
    pic = ""
    if it.svg:
        pic = f'<details><summary>graph</summary><div class="svg">{it.svg}</div></details>'
    elif with_svg and it.dot is None:
        pic = "<em>not drawn</em>"
    if it.note:
        pic += f' <span class="note">{html.escape(it.note)}</span>'
    parts.append(f"<td>{pic}</td>")
    return "<tr>" + "".join(parts) + "</tr>"


def _index_html(spec: LoadedSpec, assumption_items, per_ctx, counts, with_svg: bool) -> str:
    e = html.escape
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           f"<title>hrspec compile: {e(spec.name)}</title>",
           "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse;"
           "margin-bottom:1em}td,th{border:1px solid #ccc;padding:.2em .5em;vertical-align:top;"
           "text-align:left}.note{color:#a00}.svg svg{max-width:100%;height:auto}"
           "code{background:#f4f4f4}</style>",
           "</head>", "<body>", f"<h1>{e(spec.name)}</h1>", f"<p>{e(spec.summary())}</p>",
           f"<p>{counts['tasks']} task DFAs, {len(assumption_items)} assumption DBAs, "
           f"{counts['games']} local games, {counts['concat']} φ·ψ automata.</p>"]
    if not with_svg:
        out.append("<p><em>Graphviz <code>dot</code> was not found: no pictures. Install it "
                   "(Debian: <code>apt-get install -y graphviz</code>) and compile again, or "
                   "render the DOT files yourself.</em></p>")
    out.append("<h2>Assumptions</h2>")
    if assumption_items:
        out.append("<table><tr><th>#</th><th>conjunct (LTL)</th><th>DBA</th><th>files</th>"
                   "<th>picture</th><th>used by</th></tr>")
        for n, (it, _text, users) in enumerate(assumption_items):
            row = _cell(it, with_svg)
            row = row.replace("<tr>", f"<tr><td>{n}</td>", 1)
            row = row[: -len("</tr>")] + f"<td>{e(', '.join(users) or '(no context)')}</td></tr>"
            out.append(row)
        out.append("</table>")
    else:
        out.append("<p>No assumptions.</p>")
    current = None
    for c in per_ctx:
        if c["layer"] != current:
            current = c["layer"]
            out.append(f"<h2>{e(_LAYER_TITLES[current])}</h2>")
        out.append(f'<h3 id="l{c["layer"]}_{e(safe_name(c["context"]))}">context '
                   f"<code>{e(c['context'])}</code></h3>")
        info = [f"env: {e(', '.join(c['env']) or '(none)')}"]
        if c["layer"] < TOP_LAYER:
            info.append(f"post: {e(', '.join(c['post']) or '(none)')}")
        info.append("assumptions: " + (", ".join(str(n) for n in c["assumptions"]) or "(none)"))
        out.append("<p>" + "; ".join(info) + "</p>")
        out.append("<table><tr><th>what</th><th>spec</th><th>size</th><th>files</th>"
                   "<th>picture</th></tr>")
        for what, it in [("task DFA φ", c["task"]), ("local game", c["game"])] + \
                [("φ·ψ", it) for it in c["concat"]]:
            out.append(_cell(it, with_svg).replace("<tr>", f"<tr><td>{e(what)}</td>", 1))
        out.append("</table>")
    out += ["</body>", "</html>"]
    return "\n".join(out) + "\n"
