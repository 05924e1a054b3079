"""DOT export and PNG rendering of Petri Net Plans with graphviz (thesis 2.3, Fig. 2.4-2.5).

The drawing follows the Petri Net Plans conventions: places are small circles (init bold,
goal a green double circle, fail a red one, execution places shaded), a token is a black
dot inside its place, transitions are thin black bars. Every text sits *beside* its node
(graphviz ``xlabel``): a place's role (``init``, ``goto(a).exec``, ``goal``) with its id in
grey, a transition's calls with its guard on a second line. The plan runs top to bottom;
the ordinary flow (``A.start``, ``A.end``) is kept straight and the side branches (fail,
interrupt, negative sensing outcomes) go beside it, so the picture grows with the plan's
length and its branching, not with the length of its labels.

>>> from planner.pnp import compile_plan
>>> text = dot_string(compile_plan(["goto(a)"], name="p"))
>>> 'xlabel=<init&nbsp;<font color="gray45" point-size="7">p0</font>>' in text
True
>>> "\\\\n" in text  # no escaped newline is left for graphviz to print literally
False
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

_PLACE = {
    PlaceKind.INIT: "shape=circle, penwidth=2.2",
    PlaceKind.GOAL: 'shape=doublecircle, color="darkgreen"',
    PlaceKind.FAIL: 'shape=doublecircle, color="red3"',
    PlaceKind.EXEC: 'shape=circle, style=filled, fillcolor="lightsteelblue1"',
    PlaceKind.PLAIN: "shape=circle",
}
_SIDE_WORDS = (".fail", ".interrupt", "(not ")
"""A transition whose label holds one of these is a side branch, drawn beside the flow."""


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'


def _html(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _transition_lines(label: str) -> list[str]:
    """The calls, then the guard on its own line."""
    calls, sep, guard = label.partition(" [")
    return [calls, f"[{guard}"] if sep else [calls]


def dot_string(net: PetriNetPlan, marking: Mapping[str, int] | None = None) -> str:
    """The net in graphviz DOT, with ``marking`` (default: initial) drawn as tokens."""
    tokens = net.initial_marking() if marking is None else dict(marking)
    texts = [p.label or "" for p in net.places.values()]
    texts += [line for t in net.transitions.values() for line in _transition_lines(t.label or "")]
    # side branches stand one label apart; past 36 characters labels may cross an arc
    nodesep = 0.25 + 0.06 * min(36, max([len(s) for s in texts] + [4]))
    lines = [
        f"digraph {_quote(net.name)} {{",
        f"  rankdir=TB; forcelabels=true; ranksep=0.22; nodesep={nodesep:.2f};",
        '  node [fontname="Helvetica", fontsize=9, width=0.28, height=0.28, fixedsize=true];',
        "  edge [arrowsize=0.6];",
    ]
    for p in net.places.values():
        n = tokens.get(p.id, 0)
        mark = "" if n == 0 else ("\u25cf" if n == 1 else f"{n}\u25cf")
        role = "" if p.kind == PlaceKind.PLAIN else _html(p.label)
        ident = f'<font color="gray45" point-size="7">{_html(p.id)}</font>'
        xlabel = f"<{role}&nbsp;{ident}>" if role else f"<{ident}>"
        lines.append(f"  {_quote(p.id)} [{_PLACE[p.kind]}, label={_quote(mark)}, "
                     f"xlabel={xlabel}];")
    side = set()
    for t in net.transitions.values():
        label = t.label or ""
        xlabel = "<" + "<br/>".join(_html(s) for s in _transition_lines(label)) + ">"
        lines.append(f"  {_quote(t.id)} [shape=box, style=filled, fillcolor=black, "
                     f'width=0.32, height=0.06, label="", xlabel={xlabel}];')
        if any(w in label for w in _SIDE_WORDS):
            side.add(t.id)
    for a in net.arcs:
        attrs = [f"label={_quote(str(a.weight))}"] if a.weight != 1 else []
        attrs.append("weight=1" if a.source in side or a.target in side else "weight=8")
        lines.append(f"  {_quote(a.source)} -> {_quote(a.target)} [{', '.join(attrs)}];")
    lines.append("}")
    return "\n".join(lines) + "\n"


def write_dot(net: PetriNetPlan, path: str | Path) -> Path:
    """Write the net as a DOT file."""
    target = Path(path)
    target.write_text(dot_string(net), encoding="utf-8")
    return target


def render_png(net: PetriNetPlan, path: str | Path, *, timeout: float = 60.0,
               dpi: int = 96) -> Path:
    """Render the net to PNG with graphviz ``dot -Tpng`` (raises :class:`PNPRenderError`)."""
    exe = shutil.which("dot")
    if exe is None:
        raise PNPRenderError("graphviz 'dot' is not installed (needed to render PNG)")
    target = Path(path)
    try:
        done = subprocess.run([exe, "-Tpng", f"-Gdpi={dpi}", "-o", str(target)],
                              input=dot_string(net), text=True, capture_output=True,
                              timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        raise PNPRenderError(f"graphviz 'dot' took longer than {timeout:g} s") from None
    if done.returncode != 0:
        raise PNPRenderError(f"graphviz 'dot' failed: {done.stderr.strip()}")
    return target
