"""hrspec.render: pictures and pages. DOT text of every graph hrspec draws (:mod:`.dot`), the
one Graphviz runner (:mod:`.graphviz`), the picture of a run (:mod:`.picture`) and the page
of ``hrspec compile`` (:mod:`.compile_page`)."""

from hrspec.render.dot import to_dot
from hrspec.render.graphviz import to_svg

__all__ = ["to_dot", "to_svg"]
