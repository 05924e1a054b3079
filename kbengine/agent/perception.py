"""Perception (thesis Alg. 2, 3): speech with pointing and recognition become events, and
phi_ISM (Alg. 4) maps them into the robot's semantic map; the geometry the grounder uses."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import qsr
from kbengine.agent.base import RobotBase, fmt_fact
from kbengine.agent.beliefs import CONTAINER_CLASSES
from kbengine.agent.outcomes import CommandOutcome
from kbengine.kb.terms import Var
from kbengine.language.lexicon import Lexicon

__all__ = ["Perception"]


class Perception(RobotBase):
    """The robot's perception (a part of :class:`kbengine.agent.Robot`)."""

    def _true_region(self, name: str) -> qsr.Region | None:
        """The ground-truth geometry of a world thing as the robot perceives a mapped one."""
        from shapely.geometry import Point

        if name in self.world.entities:
            ent = self.world.entities[name]
            return qsr.Region(name, ent.footprint, ent.heading)
        if name in self.world.people:
            x, y, h = self.world.people[name].pose
            return qsr.Region(name, Point(x, y).buffer(0.25), h)
        return None

    def _robot_region(self) -> qsr.Region:
        from shapely.geometry import Point

        x, y, h = self.world.robot.pose
        return qsr.Region("robot", Point(x, y).buffer(0.25), h)

    def _refresh_dynamic_geometry(self) -> None:
        """People and the robot move; their regions are re-read before each grounding."""
        self.geometry["robot"] = self._robot_region()
        for name in self.world.people:
            if name in self.geometry:
                self.geometry[name] = self._true_region(name)  # type: ignore[assignment]
        for name, region in list(self.geometry.items()):
            # a thing believed carried moves with its carrier; everything else keeps the
            # geometry it was last perceived with (beliefs, not the world's truth)
            holder = self.kb.ask_one("held_by", name, Var("S")) if name in self.world.entities else None
            if holder and (holder["S"] == "robot" or holder["S"] in self.world.people):
                self.geometry[name] = self._true_region(name) or region

    def _semantic_map(self) -> Any:
        """The semantic map SM = (R, M, P) over the robot's KB, made on first use (thesis 4.2)."""
        if self.smap is None:
            import tempfile

            from kbengine.semantic_map.metric_map import load_map
            from kbengine.semantic_map.model import EntityGeometry, SemanticMap

            # M: the world's occupancy grid, handed over as a ROS map_server map (the
            # metric map a real robot would get from its SLAM), so P_s is the A-Grid's
            with tempfile.TemporaryDirectory() as tmp:
                yaml_path, _ = self.world.occupancy_grid().write_ros_map(tmp, "map")
                metric = load_map(yaml_path)
            self.smap = SemanticMap(self.kb, metric, approximation="agrid")
            for name, region in self.geometry.items():
                if name == "robot":
                    continue
                cls = self.kb.class_of(name) or "thing"
                self.smap.put_geometry(EntityGeometry(name, cls, region.geometry, region.heading,
                                                      source="known", time=self.world.time))
        return self.smap

    @staticmethod
    def mapping_config() -> Any:
        """phi_ISM's settings for this robot: discard what does not fit (a scenario has no
        one to ask mid-step), and the robot's container classes (things are *in* them)."""
        from kbengine.semantic_map.phi_ism import MappingConfig, Recovery

        return MappingConfig(recovery=Recovery.DISCARD, container_classes=CONTAINER_CLASSES)

    def _map_events(self, events: Sequence[Any]) -> list[Any]:
        """phi_ISM (Alg. 4) over the events; the grounder's geometry follows the map."""
        from kbengine.semantic_map.phi_ism import phi_ism

        sm = self._semantic_map()
        config = self.mapping_config()
        if self.event_log is not None and self._log is None:
            from kbengine.semantic_map.events import EventLog

            self._log = EventLog(self.event_log)  # the session replays to the same map
        results = phi_ism(sm, list(events), config=config, log=self._log)
        regions = sm.regions()
        for result in results:
            if result.committed and result.entity in regions:
                self.geometry[result.entity] = regions[result.entity]
        self.lexicon = Lexicon.from_kb(self.kb)
        return results

    def label(self, text: str, point: str | Sequence[float], *, speaker: str | None) -> CommandOutcome:
        """Speech plus laser pointing (Alg. 2): an event labelling the segmented object."""
        from kbengine.semantic_map.events import footprint, speech_pointing_event

        heard = self.world.speech(text, self.rng)
        spot = self.world.pointer_spot(point if isinstance(point, str) else tuple(point), self.rng)
        detection = self.world.segment_at(spot)
        self.narrate(f"{speaker or 'someone'} points at ({spot[0]:.2f}, {spot[1]:.2f}) and says: {heard!r}")
        if detection is None:
            return CommandOutcome("failed", "I see nothing where you point.", failures=["nothing segmented"])
        shape = footprint(detection.center, detection.size, detection.heading)
        event = speech_pointing_event(self._semantic_map(), heard, shape, spot=spot, time=self.world.time,
                                      heading=detection.heading)
        if event is None:
            return CommandOutcome("not_understood", "I did not catch what it is.")
        if detection.truth:  # the simulator's data association: the segment is that entity
            from dataclasses import replace as _replace

            event = _replace(event, entity=detection.truth)
        self.trace.write("event", self.world.time, label=event.label, source=event.source, entity=event.entity)
        (result,) = self._map_events([event])
        return self._mapping_outcome([result])

    def observe(self) -> CommandOutcome:
        """Look around from here (Alg. 3): recognition events for objects of known classes.

        A class is *known* to the recogniser once the robot has at least one instance of
        it (thesis 6.1.1: until an object has been learned the robot cannot categorise it).
        """
        from dataclasses import replace as _replace

        from kbengine.semantic_map.events import Recognition, footprint, recognition_events

        detections = self.look_around()
        known_classes = {self.kb.class_of(n) for n in self.kb.instances()}
        recs, truths = [], []
        for det in detections:
            if det.cls not in known_classes:
                continue
            recs.append(Recognition(det.cls, footprint(det.center, det.size, det.heading), det.heading))
            truths.append(det.truth)
        events = recognition_events(self._semantic_map(), recs, time=self.world.time)
        events = [_replace(e, entity=t) if t else e for e, t in zip(events, truths)]
        self.narrate(f"Sandy looks around: {len(detections)} things in view, "
                     f"{len(events)} of classes it knows")
        if not events:
            return CommandOutcome("done", "I see nothing new that I know.")
        for e in events:
            self.trace.write("event", self.world.time, label=e.label, source=e.source, entity=e.entity)
        return self._mapping_outcome(self._map_events(events))

    def look_around(self, views: int = 8, seconds_per_view: float = 0.75) -> list[Any]:
        """Turn in place through ``views`` headings, taking a camera view at each.

        Detections of the same thing from several views are merged (by identity, or by
        position for false alarms).
        """
        x, y, h0 = self.world.robot.pose
        seen: dict[Any, Any] = {}
        count: dict[Any, int] = {}
        for k in range(views):
            self.world.set_robot_pose((x, y, h0 + k * 360.0 / views))
            self.wait(seconds_per_view)
            for det in self.world.camera(self.rng):
                key = det.truth or (round(det.center[0] * 2) / 2, round(det.center[1] * 2) / 2, det.cls)
                seen.setdefault(key, det)
                count[key] = count.get(key, 0) + 1
        self.world.set_robot_pose((x, y, h0))
        if getattr(self.world.sensors, "false_alarm_rate", 0.0) > 0.0:
            # a detector with false alarms: keep what two views agree on (false alarms
            # rarely repeat at the same place; real objects are seen from neighbouring views)
            return [det for key, det in seen.items() if count[key] >= 2]
        return list(seen.values())

    def _mapping_outcome(self, results: Sequence[Any]) -> CommandOutcome:
        learned, rejected, unmatched = [], [], []
        for r in results:
            status = r.status.value if hasattr(r.status, "value") else str(r.status)
            if r.committed:
                learned.append(r)
                facts = ", ".join(fmt_fact(f) for f in r.facts if f[0] not in ("pose", "extent", "cell", "cells", "in_cell"))
                self.narrate(f"Sandy maps {r.entity} ({r.cls}){': ' + facts if facts else ''}")
            elif status in ("rejected", "asked"):
                rejected.append(r)
                self.narrate(f"Sandy rejects the event {r.event.label!r}: "
                             + "; ".join(getattr(v, "message", str(v)) for v in r.violations))
            else:
                unmatched.append(r)
                self.narrate(f"Sandy does not know what {r.event.label!r} is"
                             + (f" (unknown: {', '.join(r.unknown_words)})" if r.unknown_words else ""))
        if learned:
            names = ", ".join(sorted({str(r.entity) for r in learned}))
            return CommandOutcome("learned", f"I see. Now I know {names}.")
        if rejected:
            why = "; ".join(getattr(v, "message", str(v)) for r in rejected for v in r.violations)
            return CommandOutcome("rejected", f"That contradicts what I know: {why}")
        words = ", ".join(w for r in unmatched for w in r.unknown_words)
        return CommandOutcome("not_understood", f"I do not know what that is{': ' + words if words else '.'}")

