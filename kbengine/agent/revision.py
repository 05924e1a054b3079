"""Belief revision (thesis 1.1): a found placeholder is identified with what was seen, a
failed search revises where things usually are, and the robot looks for an object."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import sim2d
from kbengine.agent.base import RobotBase
from kbengine.kb.terms import Var

__all__ = ["Revision"]


class Revision(RobotBase):
    """The robot's revision (a part of :class:`kbengine.agent.Robot`)."""

    def _identify(self, placeholder: str, found: str, place: str) -> None:
        """A searched-for object was seen: bind the placeholder to the recognised entity.

        Every fact about the placeholder (what a command taught about it, where the robot
        already looked) is carried over to the entity, in one transaction.
        """
        kb = self.kb
        relation = "in" if self.beliefs.is_container(place) else "on"
        changes: list[tuple[str, str, tuple[Any, ...]]] = []
        if found != placeholder:
            truth_cls = self.world.entities[found].cls if found in self.world.entities else None
            known_already = kb.holds("instance_of", found, Var("C"))
            for pred, args in kb.facts():
                if placeholder not in args:
                    continue
                changes.append(("retract", pred, tuple(args)))
                if pred == "instance_of" and (known_already or truth_cls):
                    continue
                changes.append(("tell", pred, tuple(found if a == placeholder else a for a in args)))
            if not known_already and truth_cls:
                changes.append(("tell", "instance_of", (found, truth_cls)))
            self.alias[placeholder] = found
        for pred in ("on", "in", "held_by", "maybe_on", "maybe_in"):
            for row in kb.ask(pred, found, Var("S")):
                changes.append(("retract", pred, (found, row["S"])))
        changes.append(("tell", relation, (found, place)))
        self._commit(changes, f"identify {placeholder} as {found}")
        region = self._true_region(found)
        if region is not None:
            self.geometry[found] = region
        self.narrate(f"Sandy sees {found} {relation} {place}"
                     + (f" (the {placeholder} it was looking for)" if found != placeholder else ""))
        self._revise_typicality(found, place)

    def _commit(self, changes: Sequence[tuple[str, str, tuple[Any, ...]]], what: str) -> bool:
        """Apply changes as one checked transaction; narrate the violations of a rollback."""
        with self.kb.transaction() as tx:
            for op, pred, args in changes:
                (tx.tell if op == "tell" else tx.retract)(pred, *args)
        result = tx.result
        if result is not None and not result.committed:
            self.narrate(f"Sandy could not {what}: " + "; ".join(v.message for v in result.violations))
            return False
        return True

    def _revise_typicality(self, obj: str, place: str) -> None:
        """Found elsewhere than usual (thesis 1.1): the owner misplaces such things."""
        kb = self.kb
        row = kb.ask_one("instance_of", obj, Var("C"))
        if not row:
            return
        cls = str(row["C"])
        usual = [str(r["P"]) for r in kb.ask("usually_stores", Var("P"), cls)]
        if not usual or place in usual:
            return
        owner = self._speaker
        with kb.transaction() as tx:
            if owner and not kb.holds("misplaces", owner, cls):
                tx.tell("misplaces", owner, cls)
            if not kb.holds("sometimes_stores", place, cls):
                tx.tell("sometimes_stores", place, cls)
        self.narrate(f"Sandy learns that {owner or 'someone'} misplaces {cls.replace('_', ' ')}s: "
                     f"{place} sometimes holds them")

    def _look_for(self, obj: str, place: str) -> str | None:
        """Look at ``place`` with the camera for ``obj`` (or, for a placeholder, anything
        of its class, with subsumption); return the name of what was recognised."""
        from shapely.geometry import Point

        row = self.kb.ask_one("instance_of", obj, Var("C"))
        sought = str(row["C"]) if row else None
        place_region = self.geometry.get(place) or self._true_region(place)
        detections = list(self.world.camera(self.rng))
        if self.world.has(place) and self.world.entity(place).is_container \
                and self.world.holds(f"near(robot, {place})"):
            # at a container the robot looks inside: what it holds is seen too
            for name in self.world.contents(place):
                ent = self.world.entity(name)
                detections.append(sim2d.Detection(ent.cls, ent.center, ent.size, ent.heading, name))
        for det in detections:
            if place_region is not None and \
                    place_region.geometry.distance(Point(det.center[0], det.center[1])) > 0.3:
                continue
            if det.truth == obj:
                return obj
            if sought and det.cls and (det.cls == sought or self.kb.subclass_of(det.cls, sought)):
                if det.truth and det.truth != obj and self.kb.holds("instance_of", det.truth, Var("C")) \
                        and det.truth not in self.alias.values():
                    continue  # already known as another entity: not the one sought
                return det.truth or obj
        return None

