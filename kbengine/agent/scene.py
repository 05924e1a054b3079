"""The robot's beliefs in the form its situated actions read (thesis 6.2.2, Remark 5.7).

sim2d's actions take every target pose, search area and manipulation target from a
:class:`sim2d.actions.Beliefs`; :class:`BelievedScene` is the robot's: one believed
:class:`sim2d.EntityState` per entity of its semantic map (M_s, the class and colour in
the KB, the believed support, what it may do with the thing) and the people tracker's
estimates. Nothing here reads the simulator's truth.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import sim2d
from kbengine.kb.terms import Var

__all__ = ["BelievedScene", "believed_state", "oriented_size"]


def oriented_size(geometry: Any, heading: float | None) -> tuple[float, float]:
    """(width along the front face, depth along the front normal) of a footprint."""
    h = math.radians(heading if heading is not None else 90.0)
    fx, fy = math.cos(h), math.sin(h)
    ring = getattr(geometry, "exterior", None)
    coords = list(ring.coords) if ring is not None else []
    if not coords:
        minx, miny, maxx, maxy = geometry.bounds
        return (max(0.01, maxx - minx), max(0.01, maxy - miny))
    across = [x * -fy + y * fx for x, y in coords]
    along = [x * fx + y * fy for x, y in coords]
    return (max(0.01, max(across) - min(across)), max(0.01, max(along) - min(along)))


def believed_state(robot: Any, name: str, region: Any) -> sim2d.EntityState | None:
    """The believed state of one entity (None for people and empty geometry)."""
    kb = robot.kb
    geometry = region.geometry
    if geometry is None or geometry.is_empty:
        return None
    caps = robot.beliefs.capabilities(name)
    if "person" in caps:
        return None
    types = set(kb.type_of(name))
    if "location" in caps:
        kind = sim2d.EntityKind.AREA
    elif "wall" in types:
        kind = sim2d.EntityKind.WALL
    elif "door" in types:
        kind = sim2d.EntityKind.DOOR
    elif "portable" in caps:
        kind = sim2d.EntityKind.ITEM
    else:
        kind = sim2d.EntityKind.FURNITURE
    if geometry.geom_type != "Polygon":
        geometry = geometry.buffer(0.05)
        if geometry.geom_type != "Polygon":
            geometry = geometry.convex_hull
    c = geometry.centroid
    support: dict[str, str] = {}
    for pred in ("on", "in", "held_by"):
        row = kb.ask_one(pred, name, Var("S"))
        if row:
            support[pred] = str(row["S"])
    props = {}
    row = kb.ask_one("color", name, Var("V"))
    if row:
        props["color"] = str(row["V"])
    return sim2d.EntityState(
        name, kb.class_of(name) or "thing", kind, geometry, (float(c.x), float(c.y)),
        oriented_size(geometry, region.heading), region.heading, props,
        on=support.get("on"), in_=support.get("in"), held_by=support.get("held_by"),
        is_container="container" in caps)


class BelievedScene:
    """:class:`sim2d.actions.Beliefs` over the robot's semantic map, rebuilt when the
    robot's beliefs change (``robot.belief_epoch``)."""

    def __init__(self, robot: Any) -> None:
        self.robot = robot
        self._key: Any = None
        self._entities: dict[str, sim2d.EntityState] = {}

    @property
    def entities(self) -> Mapping[str, sim2d.EntityState]:
        """The believed entities by the robot's names."""
        key = (self.robot.belief_epoch, len(self.robot.geometry))
        if key != self._key:
            people = self.robot.tracked_people()
            out = {}
            for name, region in self.robot.geometry.items():
                if name == "robot" or name in people:
                    continue
                state = believed_state(self.robot, name, region)
                if state is not None:
                    out[name] = state
            self._entities, self._key = out, key
        return self._entities

    @property
    def people(self) -> Mapping[str, sim2d.PersonState]:
        """The people tracker's estimates."""
        return self.robot.tracked_people()

    def changed(self) -> None:
        """Forget the cached states (the KB changed)."""
        self._key = None
