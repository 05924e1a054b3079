"""What the robot believes about a thing: its support, whether it is a container, a person
or something portable (the planner's root types, thesis 6.2.2)."""

from __future__ import annotations

from collections.abc import Mapping

import qsr
import sim2d
from kbengine.kb.engine import KnowledgeBase
from kbengine.kb.terms import Var

__all__ = ["CONTAINER_CLASSES", "PORTABLE_SIZE", "Beliefs"]

#: Classes whose instances the planner treats as containers (things hold objects in them).
CONTAINER_CLASSES = ("box", "container", "basket", "bin", "drawer", "crate", "case")
#: An object whose largest extent is below this many metres is portable (a planner item).
PORTABLE_SIZE = 0.5


class Beliefs:
    """Questions about one thing answered from the KB and the believed geometry M_s."""

    def __init__(self, kb: KnowledgeBase, world: sim2d.World, geometry: Mapping[str, qsr.Region]) -> None:
        self.kb = kb
        self.world = world
        self.geometry = geometry

    def support_of(self, name: str) -> str | None:
        """What ``name`` is believed to be on, in or held by."""
        for pred in ("on", "in", "held_by"):
            row = self.kb.ask_one(pred, name, Var("S"))
            if row:
                return str(row["S"])
        return None

    def is_container(self, name: str) -> bool:
        """Whether ``name`` holds things in it (its class is a container class)."""
        classes = set(self.kb.type_of(name))
        if name in self.world.entities:
            classes.add(self.world.entities[name].cls)
        return any(c in CONTAINER_CLASSES for c in classes)

    def is_person(self, name: str) -> bool:
        """Whether ``name`` is a person."""
        return "person" in self.kb.type_of(name)

    def is_portable(self, name: str) -> bool:
        """Whether ``name`` is a thing the robot can carry (a planner item)."""
        if self.is_person(name) or self.is_container(name):
            return False
        types = set(self.kb.type_of(name))
        if types & {"location", "connecting_architecture", "furniture", "wall", "room", "door"}:
            return False
        if self.support_of(name) or self.kb.holds("maybe_on", name, Var("P")):
            return True
        region = self.geometry.get(name)
        if region is not None:
            minx, miny, maxx, maxy = region.geometry.bounds
            return max(maxx - minx, maxy - miny) < PORTABLE_SIZE
        # unseen objects of a known class (placeholders) are portable things to look for
        return True

    def root_of(self, name: str) -> str:
        """The planner root type of ``name``: person, container, item or place."""
        if self.is_person(name):
            return "person"
        if self.is_container(name):
            return "container"
        if self.is_portable(name):
            return "item"
        return "place"
