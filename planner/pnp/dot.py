"""DOT export and PNG rendering of Petri Net Plans with graphviz (thesis 2.3, Fig. 2.4-2.5).

Places are circles (init bold, goal double, fail red, execution places shaded, a token
drawn as a dot), transitions are bars labelled with their calls and guard, arcs carry
their weight when it is more than one.
"""

from __future__ import annotations

import shutil
import subprocess
from collections.abc import Mapping
from pathlib import Path

from planner.pnp.errors import PNPRenderError
from planner.pnp.labels import PlaceKind
from planner.pnp.model import PetriNetPlan

__all__ = ["dot_string", "write_dot", "render_png"]

_STYLE = {
    PlaceKind.INIT: 'shape=circle, penwidth=2.5',
    PlaceKind.GOAL: 'shape=doublecircle, color="darkgreen"',
    PlaceKind.FAIL: 'shape=doublecircle, color="red3"',
    PlaceKind.EXEC: 'shape=circle, style=filled, fillcolor="lightsteelblue1"',
    PlaceKind.PLAIN: "shape=circle",
}


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def dot_string(net: PetriNetPlan, marking: Mapping[str, int] | None = None) -> str:
    """The net in graphviz DOT (left to right), with ``marking`` (default: initial) drawn."""
    tokens = net.initial_marking() if marking is None else dict(marking)
    lines = [f"digraph {_quote(net.name)} {{", "  rankdir=LR;",
             '  node [fontname="Helvetica", fontsize=10];', '  edge [arrowsize=0.7];']
    for p in net.places.values():
        n = tokens.get(p.id, 0)
        mark = "" if n == 0 else ("\u25cf" if n == 1 else f"{n}\u25cf")
        label = p.label if not mark else f"{p.label}\\n{mark}" if p.label else mark
        lines.append(f"  {_quote(p.id)} [{_STYLE[p.kind]}, label={_quote(label)}, "
                     f"xlabel={_quote(p.id)}];")
    for t in net.transitions.values():
        lines.append(f"  {_quote(t.id)} [shape=box, style=filled, fillcolor=gray25, "
                     f"fontcolor=white, height=0.15, label={_quote(t.label or ' ')}];")
    for a in net.arcs:
        weight = f" [label={_quote(str(a.weight))}]" if a.weight != 1 else ""
        lines.append(f"  {_quote(a.source)} -> {_quote(a.target)}{weight};")
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_dot(net: PetriNetPlan, path: str | Path) -> Path:
    """Write the net as a DOT file."""
    target = Path(path)
    target.write_text(dot_string(net), encoding="utf-8")
    return target


def render_png(net: PetriNetPlan, path: str | Path, *, timeout: float = 60.0) -> Path:
    """Render the net to PNG with graphviz ``dot -Tpng`` (raises :class:`PNPRenderError`)."""
    exe = shutil.which("dot")
    if exe is None:
        raise PNPRenderError("graphviz 'dot' is not installed (needed to render PNG)")
    target = Path(path)
    try:
        done = subprocess.run([exe, "-Tpng", "-o", str(target)], input=dot_string(net),
                              text=True, capture_output=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        raise PNPRenderError(f"graphviz 'dot' took longer than {timeout:g} s") from None
    if done.returncode != 0:
        raise PNPRenderError(f"graphviz 'dot' failed: {done.stderr.strip()}")
    return target
