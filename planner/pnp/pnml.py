"""PNML import and export compatible with the Petri Net Plans project's files (thesis 2.3).

Two flavours are read and written:

* ``jarp`` -- files saved by the PNP editor (Jarp): markings and arc inscriptions written
  ``Default,N`` (plain ``N`` also accepted), graphics and Jarp colours;
* ``pnpgen`` -- files written by the generator PNPgen: plain integer markings (absent for
  empty places), arcs with or without an inscription.

Reading also accepts standard PNML 2009 files (``<text>`` instead of ``<value>``, a
namespace, ``<page>`` elements). Sandy's own data -- plan-step tracing, action timeouts,
sensing queries -- goes in a ``<toolspecific tool="sandy">`` element that other tools
ignore. A sub-plan called at the execution place of action ``A`` is the file ``A.pnml``
next to the main plan, as in PNP.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections import deque
from pathlib import Path

from planner.pnp.errors import PNPFormatError, PNPLabelError, PNPNetError
from planner.pnp.model import PetriNetPlan, PlanStep

__all__ = ["write_pnml", "read_pnml", "pnml_string", "parse_pnml_string", "FLAVOURS"]

FLAVOURS = ("pnpgen", "jarp")

_PLACE_COLOURS = ("java.awt.Color[r=0,g=0,b=0]", "java.awt.Color[r=255,g=255,b=255]")
_TRANSITION_COLOURS = ("java.awt.Color[r=0,g=0,b=0]", "java.awt.Color[r=200,g=200,b=220]")


def _layout(net: PetriNetPlan) -> dict[str, tuple[int, int]]:
    """Positions by breadth-first depth from the marked places (deterministic)."""
    depth: dict[str, int] = {}
    queue: deque[str] = deque()
    for p in net.places.values():
        if p.tokens > 0:
            depth[p.id] = 0
            queue.append(p.id)
    succ: dict[str, list[str]] = {}
    for arc in net.arcs:
        succ.setdefault(arc.source, []).append(arc.target)
    while queue:
        node = queue.popleft()
        for nxt in succ.get(node, []):
            if nxt not in depth:
                depth[nxt] = depth[node] + 1
                queue.append(nxt)
    level = max(depth.values(), default=0) + 1
    for node in [*net.places, *net.transitions]:
        if node not in depth:
            depth[node] = level
            level += 1
    rows: dict[int, int] = {}
    positions: dict[str, tuple[int, int]] = {}
    for node in [*net.places, *net.transitions]:
        d = depth[node]
        row = rows.get(d, 0)
        rows[d] = row + 1
        positions[node] = (40 + 60 * d, 100 + 80 * row)
    return positions


def _value(parent: ET.Element, tag: str, text: str) -> ET.Element:
    el = ET.SubElement(parent, tag)
    ET.SubElement(el, "value").text = text
    return el


def _colours(parent: ET.Element, frame: str, fill: str) -> None:
    tool = ET.SubElement(parent, "toolspecific", tool="JARP", version="1.2")
    ET.SubElement(ET.SubElement(tool, "FrameColor"), "value").text = frame
    ET.SubElement(ET.SubElement(tool, "FillColor"), "value").text = fill


def _net_element(net: PetriNetPlan, flavour: str) -> ET.Element:
    if flavour not in FLAVOURS:
        raise PNPFormatError(f"unknown PNML flavour {flavour!r}; expected one of {FLAVOURS}")
    jarp = flavour == "jarp"
    root = ET.Element("pnml")
    generator = "JARP 1.2 http://jarp.sourceforge.net/" if jarp else "Sandy planner.pnp"
    root.append(ET.Comment(f"generator: {generator}"))
    el_net = ET.SubElement(root, "net", id="n1", type="PTNet")
    _value(el_net, "name", net.name)
    pos = _layout(net)
    for p in net.places.values():
        el = ET.SubElement(el_net, "place", id=p.id)
        g = ET.SubElement(el, "graphics")
        x, y = pos[p.id]
        ET.SubElement(g, "position", x=str(x), y=str(y))
        ET.SubElement(g, "size", width="32", height="32")
        name = _value(el, "name", p.label)
        ET.SubElement(ET.SubElement(name, "graphics"), "offset", x="0", y="40")
        if jarp:
            _value(el, "initialMarking", f"Default,{p.tokens}")
        elif p.tokens:
            _value(el, "initialMarking", str(p.tokens))
        _colours(el, *_PLACE_COLOURS)
    for t in net.transitions.values():
        el = ET.SubElement(el_net, "transition", id=t.id)
        g = ET.SubElement(el, "graphics")
        x, y = pos[t.id]
        ET.SubElement(g, "position", x=str(x), y=str(y))
        ET.SubElement(g, "size", width="8", height="32")
        name = _value(el, "name", t.label)
        ET.SubElement(ET.SubElement(name, "graphics"), "offset", x="0", y="-20")
        _colours(el, *_TRANSITION_COLOURS)
    for k, arc in enumerate(net.arcs):
        el = ET.SubElement(el_net, "arc", id=f"a{k}", source=arc.source, target=arc.target)
        _value(el, "inscription", f"Default,{arc.weight}" if jarp else str(arc.weight))
        tool = ET.SubElement(el, "toolspecific", tool="JARP", version="1.2")
        ET.SubElement(ET.SubElement(tool, "FrameColor"), "value").text = (
            "java.awt.Color[r=128,g=128,b=128]"
        )
        ET.SubElement(ET.SubElement(tool, "ArrowMode"), "value").text = "2"
    if net.steps or net.timeouts or net.sensing:
        sandy = ET.SubElement(el_net, "toolspecific", tool="sandy", version="1")
        for place, step in net.steps.items():
            ET.SubElement(sandy, "step", place=place, index=str(step.index), action=step.action,
                          origin=step.origin)
        for action, seconds in net.timeouts.items():
            ET.SubElement(sandy, "timeout", action=action, seconds=repr(float(seconds)))
        for action, query in net.sensing.items():
            ET.SubElement(sandy, "sensing", action=action, query=query)
    ET.indent(root, space="  ")
    return root


def pnml_string(net: PetriNetPlan, *, flavour: str = "pnpgen") -> str:
    """The net as PNML text (deterministic: same net, same text)."""
    root = _net_element(net, flavour)
    body = ET.tostring(root, encoding="unicode")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + body + "\n"


def write_pnml(net: PetriNetPlan, path: str | Path, *, flavour: str = "pnpgen",
               subplans: bool = True) -> Path:
    """Write the net as PNML; sub-plans go to ``ACTION.pnml`` next to it (PNP's convention)."""
    target = Path(path)
    target.write_text(pnml_string(net, flavour=flavour), encoding="utf-8")
    if subplans:
        for action, sub in net.subplans.items():
            write_pnml(sub, target.parent / f"{action}.pnml", flavour=flavour)
    return target


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _child(el: ET.Element, name: str) -> ET.Element | None:
    for c in el:
        if isinstance(c.tag, str) and _local(c.tag) == name:
            return c
    return None


def _text_of(el: ET.Element | None) -> str | None:
    """The text of ``<value>`` or ``<text>`` under ``el`` (Jarp/PNPgen or PNML 2009)."""
    if el is None:
        return None
    for name in ("value", "text"):
        c = _child(el, name)
        if c is not None:
            return c.text or ""
    return (el.text or "").strip() or None


def _count(text: str | None, what: str, default: int, source: str) -> int:
    if text is None or not text.strip():
        return default
    raw = text.strip()
    if "," in raw:  # Jarp's "Default,1"
        raw = raw.rsplit(",", 1)[1].strip()
    try:
        value = int(raw)
    except ValueError:
        raise PNPFormatError(f"{source}: {what}: expected a number, got {text.strip()!r}") from None
    if value < 0:
        raise PNPFormatError(f"{source}: {what}: must not be negative, got {value}")
    return value


def parse_pnml_string(text: str | bytes, *, source: str = "<pnml>") -> PetriNetPlan:
    """Parse PNML text of either flavour into a :class:`PetriNetPlan`."""
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line, column = exc.position
        raise PNPFormatError(f"{source}:{line}:{column}: malformed XML: {exc}") from None
    nets = [el for el in root.iter() if isinstance(el.tag, str) and _local(el.tag) == "net"]
    if _local(root.tag) != "pnml" or not nets:
        raise PNPFormatError(f"{source}: not a PNML file (expected <pnml><net>...)")
    el_net = nets[0]
    net = PetriNetPlan(_text_of(_child(el_net, "name")) or el_net.get("id") or "plan")
    arcs: list[ET.Element] = []
    for el in el_net.iter():
        if not isinstance(el.tag, str):
            continue
        tag = _local(el.tag)
        if tag not in ("place", "transition", "arc"):
            continue
        ident = el.get("id")
        if not ident:
            raise PNPFormatError(f"{source}: a <{tag}> has no id")
        where = f"{source}: {tag} {ident!r}"
        label = _text_of(_child(el, "name")) or ""
        try:
            if tag == "place":
                tokens = _count(_text_of(_child(el, "initialMarking")), "initial marking", 0,
                                where)
                net.add_place(ident, label.strip(), tokens=tokens)
            elif tag == "transition":
                net.add_transition(ident, label.strip())
            else:
                arcs.append(el)
        except PNPNetError as exc:
            raise PNPFormatError(f"{where}: {exc}") from None
    for el in arcs:
        ident = el.get("id") or "?"
        where = f"{source}: arc {ident!r}"
        src, dst = el.get("source"), el.get("target")
        if not src or not dst:
            raise PNPFormatError(f"{where}: needs a source and a target")
        for end in (src, dst):
            if end not in net.places and end not in net.transitions:
                raise PNPFormatError(f"{where}: unknown place or transition id {end!r}")
        weight = _count(_text_of(_child(el, "inscription")), "inscription", 1, where)
        if weight == 0:
            raise PNPFormatError(f"{where}: inscription must be at least 1")
        try:
            net.add_arc(src, dst, weight)
        except PNPNetError as exc:
            raise PNPFormatError(f"{where}: {exc}") from None
    for t in net.transitions.values():
        try:
            t.parsed  # noqa: B018 - parse now so a bad label is a format error
        except PNPLabelError as exc:
            raise PNPFormatError(f"{source}: transition {t.id!r}: {exc}") from None
    _read_sandy(el_net, net, source)
    return net


def _read_sandy(el_net: ET.Element, net: PetriNetPlan, source: str) -> None:
    for tool in el_net:
        if not (isinstance(tool.tag, str) and _local(tool.tag) == "toolspecific"
                and tool.get("tool") == "sandy"):
            continue
        for el in tool:
            if not isinstance(el.tag, str):
                continue
            kind = _local(el.tag)
            try:
                if kind == "step":
                    place = el.get("place", "")
                    if place not in net.places:
                        raise PNPFormatError(f"{source}: step names unknown place {place!r}")
                    net.steps[place] = PlanStep(int(el.get("index", "-1")),
                                                el.get("action", ""), el.get("origin", "plan"))
                elif kind == "timeout":
                    net.timeouts[el.get("action", "")] = float(el.get("seconds", ""))
                elif kind == "sensing":
                    net.sensing[el.get("action", "")] = el.get("query", "")
            except ValueError as exc:
                if isinstance(exc, PNPFormatError):
                    raise
                raise PNPFormatError(f"{source}: sandy {kind}: {exc}") from None


def read_pnml(path: str | Path, *, subplans: bool = True) -> PetriNetPlan:
    """Read a PNML file of either flavour; ``A.pnml`` next to it becomes A's sub-plan.

    Raises :class:`PNPFormatError` naming the file (and the line for malformed XML).
    """
    return _read(Path(path), subplans, set())


def _read(path: Path, subplans: bool, seen: set[Path]) -> PetriNetPlan:
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise PNPFormatError(f"{path}: cannot read: {exc.strerror or exc}") from None
    net = parse_pnml_string(data, source=str(path))
    if subplans:
        seen = seen | {path.resolve()}
        for action in sorted(set(net.exec_places().values())):
            if "/" in action or "\\" in action or action.startswith("."):
                continue  # not a file name next to the plan
            candidate = path.parent / f"{action}.pnml"
            if candidate.is_file() and candidate.resolve() not in seen:
                net.subplans[action] = _read(candidate, subplans, seen)
    return net
