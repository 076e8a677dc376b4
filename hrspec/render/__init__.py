"""hrspec.render: pictures and pages. DOT text of every graph hrspec draws (:mod:`.dot`), the
one Graphviz runner (:mod:`.graphviz`), the picture of a run (:mod:`.picture`) and the page
of ``hrspec compile`` (:mod:`.compile_page`).

``hrspec.render.to_dot`` is :func:`hrspec.render.dot.to_dot` and ``hrspec.render.to_svg`` is
:func:`hrspec.render.graphviz.to_svg`; they are imported on first use, so that importing a
constant of :mod:`.graphviz` (as the command-line parser does) loads no automata.
"""

from __future__ import annotations

from typing import Any

__all__ = ["to_dot", "to_svg"]


def __getattr__(name: str) -> Any:
    if name == "to_dot":
        from hrspec.render.dot import to_dot

        return to_dot
    if name == "to_svg":
        from hrspec.render.graphviz import to_svg

        return to_svg
    raise AttributeError(f"module 'hrspec.render' has no attribute {name!r}")
