"""The robot end to end: the online semantic mapping loop of thesis Alg. 1.

sense -> events -> phi_ISM -> commands -> grounding (Alg. 5) -> planning -> Petri Net Plan
executed in sim2d -> effects, sensing results and failures back into the KB -> replan.

The :class:`Robot` owns one simulated world (the ground truth) and one knowledge base (the
robot's beliefs); they differ, and the scenario runner checks both. Knowledge revision
(thesis 1.1): when a search finds the sought object missing where it was believed or
usually stored, the negative observation enters the KB (``not_on/2``), the next candidate
place (by typicality and subsumption) is planned for, and when the object turns up
elsewhere the robot records that its owner misplaces such things.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO, Any

import numpy as np

import planner
import planner.pnp as pnp
import qsr
import sim2d
from kbengine import grounding as grounding_mod
from kbengine.errors import KBError
from kbengine.kb import KnowledgeBase
from kbengine.lexicon import Lexicon
from kbengine.parser import parse
from kbengine.scenario import Scenario, Step

__all__ = ["Robot", "StepOutcome", "CommandOutcome"]

#: Seconds of simulated time per control tick.
TICK = 0.1
#: The most plans tried for one command before giving up (the first plan plus replans).
MAX_PLANS = 8
#: Simulated seconds one command may take before the robot gives up.
COMMAND_TIME_LIMIT = 600.0
#: Classes whose instances the planner treats as containers (things hold objects in them).
CONTAINER_CLASSES = ("box", "container", "basket", "bin", "drawer", "crate", "case")
#: Where an action leaves its object: (relation, holder); holder None = the action's second
#: argument (the support, container or person), "robot" = in the robot's gripper.
ACTION_EFFECTS: dict[str, tuple[str, str | None]] = {
    "pick": ("held_by", "robot"),
    "take_out": ("held_by", "robot"),
    "receive": ("held_by", "robot"),
    "place": ("on", None),
    "put_in": ("in", None),
    "handover": ("held_by", None),
}
#: An object whose largest extent is below this many metres is portable (a planner item).
PORTABLE_SIZE = 0.5


@dataclass
class CommandOutcome:
    """What became of one command: the step status plus what the runner reports."""

    status: str
    reply: str
    grounded: dict[str, str] = field(default_factory=dict)
    plan: list[str] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)


@dataclass
class StepOutcome:
    """The result of one scenario step (shared/spec/cli.md, ``sandy run --json``)."""

    index: int
    status: str
    reply: str
    grounded: dict[str, str]
    plan: list[str]
    failures: list[str]
    time: float

    def as_json(self) -> dict[str, Any]:
        """The step as the runner's JSON document shows it."""
        return {
            "index": self.index,
            "status": self.status,
            "reply": self.reply,
            "grounded": dict(self.grounded),
            "plan": list(self.plan),
            "failures": list(self.failures),
            "time": round(self.time, 3),
        }


class _Trace:
    """JSON-lines trace with simulated time only, so same seed gives the same file."""

    def __init__(self, stream: IO[str] | None) -> None:
        self.stream = stream

    def write(self, kind: str, time: float, **data: Any) -> None:
        if self.stream is None:
            return
        record = {"t": round(time, 3), "kind": kind, **data}
        self.stream.write(json.dumps(record, sort_keys=True, default=str) + "\n")


@dataclass
class _Pending:
    """A clarification question waiting for the person's answer."""

    result: Any
    parse: Any
    speaker: str | None
    utterance: str


class Robot:
    """Sandy: the agent of thesis Alg. 1 over a simulated world and a Prolog KB.

    ``narrate`` receives one line per thing the robot believes, decides or does.
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        seed: int | None = None,
        narrate: Callable[[str], None] | None = None,
        trace: IO[str] | None = None,
        use_qsr: bool = True,
        affordances: bool = True,
        kb: KnowledgeBase | None = None,
        skip_knowledge: bool = False,
        event_log: Path | None = None,
    ) -> None:
        self.scenario = scenario
        self.seed = scenario.seed if seed is None else seed
        self.rng = np.random.default_rng(self.seed)
        self.world = sim2d.World.from_dict(dict(scenario.world), seed=self.seed)
        self.narrate = narrate or (lambda line: None)
        self.trace = _Trace(trace)
        self.use_qsr = use_qsr
        self.kb = kb or KnowledgeBase()
        self.affordances = None
        if affordances:
            from sim2d.affordance import AffordanceLibrary

            self.affordances = AffordanceLibrary.default(seed=self.seed)
        self.geometry: dict[str, qsr.Region] = {}
        self.smap: Any = None
        self.event_log = event_log
        self._log: Any = None
        self.pending: _Pending | None = None
        self.alias: dict[str, str] = {}
        self.plans: list[list[str]] = []
        self.last_net: Any = None
        self.last_snapshot: Any = None
        self.last_goals: list[tuple[str, ...]] = []
        self.last_grounding: Any = None
        self._speaker: str | None = None
        self._failure: str | None = None
        self._regions: dict[str, str] = {}
        self._followed: set[str] = set()
        self._load_knowledge(skip_knowledge)
        if self.affordances is not None and not skip_knowledge:
            self._store_affordances()
        self.lexicon = Lexicon.from_kb(self.kb)

    # ------------------------------------------------------------------ knowledge
    def _load_knowledge(self, skip: bool = False) -> None:
        if not skip:  # a KB resumed from its journal already holds this knowledge
            world = self.scenario.world
            entities = [dict(e) for e in world.get("entities", [])]
            walls = [{"name": w["name"], "class": "wall"} for w in world.get("walls", []) if "name" in w]
            knowledge = dict(self.scenario.knowledge)
            known = knowledge.get("known", [])
            if isinstance(known, list):  # named walls are structure: always known
                knowledge["known"] = list(known) + [w["name"] for w in walls if w["name"] not in known]
            self.kb.load_knowledge(knowledge, entities=entities + walls,
                                   people=[dict(p) for p in world.get("people", [])])
        for name in self.kb.instances():
            region = self._true_region(name)
            if region is not None:
                self.geometry[name] = region
        self.geometry["robot"] = self._robot_region()

    def _store_affordances(self) -> None:
        """Store the learned affordance models as Affordance instances of the KB.

        Each model (its signature theta: priors, means, covariances; its descriptors
        lambda when time-dependent) becomes an instance of class ``affordance`` attached
        with ``has_affordance`` to the robot, the thing that can act on them; the
        parameters are plain data, the same as ``AffordanceLibrary.to_dict()``.
        """
        models = self.affordances.to_dict()["models"]
        changes = []
        from kbengine.terms import Change

        for name, model in sorted(models.items()):
            inst = f"{name}_affordance"
            changes.append(Change.tell("instance_of", inst, "affordance"))
            changes.append(Change.tell("has_affordance", "robot", inst))
            sig = model["signature"]
            params = {"task": model["task"], "frame": model["frame"], "priors": sig["priors"],
                      "means": sig["means"], "covariances": sig["covariances"],
                      "time_dependent": "true" if model.get("descriptors") else "false"}
            for key, value in params.items():
                changes.append(Change.tell("prop", inst, key, value))
        result = self.kb.apply(changes)
        if not result.committed:
            self.narrate("Sandy could not store its affordances: "
                         + "; ".join(v.message for v in result.violations))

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
            holder = self.kb.ask_one("held_by", name, _var("S")) if name in self.world.entities else None
            if holder and (holder["S"] == "robot" or holder["S"] in self.world.people):
                self.geometry[name] = self._true_region(name) or region

    def _believed_support(self, name: str) -> str | None:
        for pred in ("on", "in", "held_by"):
            row = self.kb.ask_one(pred, name, _var("S"))
            if row:
                return str(row["S"])
        return None

    # ------------------------------------------------------------------ steps
    def do_step(self, step: Step) -> StepOutcome:
        """Play one scenario step and return what happened."""
        start = self.world.time
        self.trace.write("step", start, index=step.index, step=step.kind, value=step.value)
        if step.kind == "say":
            speaker = step.by or self.scenario.first_person
            if step.point is not None:
                out = self.label(step.value, step.point, speaker=speaker)
            else:
                out = self.hear(step.value, speaker=speaker)
        elif step.kind == "answer":
            out = self.answer(step.value)
        elif step.kind == "observe":
            out = self.observe()
        elif step.kind == "change":
            out = self.change(step.value)
        elif step.kind == "wait":
            self.wait(float(step.value))
            out = CommandOutcome("done", f"waited {float(step.value):g} s")
        else:  # pragma: no cover - the scenario loader rejects other kinds
            raise KBError(f"unknown step kind {step.kind}")
        grounded = {role: self.alias.get(name, name) for role, name in out.grounded.items()}
        self.trace.write("outcome", self.world.time, index=step.index, status=out.status,
                         reply=out.reply, grounded=grounded, plan=out.plan, failures=out.failures)
        return StepOutcome(step.index, out.status, out.reply, grounded, out.plan, out.failures,
                           self.world.time - start)

    def wait(self, seconds: float) -> None:
        """Let simulated time pass (the robot stands still)."""
        end = self.world.time + seconds
        while self.world.time < end - 1e-9:
            self.world.step(min(TICK, end - self.world.time))

    def change(self, change: Mapping[str, Any]) -> CommandOutcome:
        """A change of the world the robot does not see (spec ``change``)."""
        if "move" in change:
            target = change["to"]
            if "relation" in change:
                relation = change["relation"]
                self.world.move(change["move"], **({"in_": target} if relation == "in" else {relation: target}))
            else:  # on a support, in a container, held by a person or on the floor at [x, y]
                self.world.move_to(change["move"], target if isinstance(target, str) else tuple(target))
            text = f"(unseen) {change['move']} is moved to {target}"
        elif "remove" in change:
            self.world.remove(change["remove"])
            text = f"(unseen) {change['remove']} is gone"
        else:
            after = float(change.get("after", 0.0))
            self.world.set_attention(change["person"], bool(change["attention"]), after=after)
            text = (f"(unseen) {change['person']} will {'pay' if change['attention'] else 'stop paying'} "
                    f"attention{f' in {after:g} s' if after else ''}")
        self.narrate(text)
        return CommandOutcome("done", text)

    # ------------------------------------------------------------------ perception (Alg. 2, 3)
    def _semantic_map(self) -> Any:
        """The semantic map SM = (R, M, P) over the robot's KB, made on first use (thesis 4.2)."""
        if self.smap is None:
            import tempfile

            from kbengine.metric_map import load_map
            from kbengine.semantic_map import EntityGeometry, SemanticMap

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
        from kbengine.mapping import MappingConfig, Recovery

        return MappingConfig(recovery=Recovery.DISCARD, container_classes=CONTAINER_CLASSES)

    def _map_events(self, events: Sequence[Any]) -> list[Any]:
        """phi_ISM (Alg. 4) over the events; the grounder's geometry follows the map."""
        from kbengine.mapping import phi_ism

        sm = self._semantic_map()
        config = self.mapping_config()
        if self.event_log is not None and self._log is None:
            from kbengine.events import EventLog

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
        from kbengine.events import footprint, speech_pointing_event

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

        from kbengine.events import Recognition, footprint, recognition_events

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
                facts = ", ".join(_fmt_fact(f) for f in r.facts if f[0] not in ("pose", "extent", "cell", "cells", "in_cell"))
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

    # ------------------------------------------------------------------ language
    def hear(self, text: str, *, speaker: str | None) -> CommandOutcome:
        """An utterance: a command is grounded, planned and executed; a statement is learned."""
        heard = self.world.speech(text, self.rng)
        if heard != text:
            self.narrate(f"{speaker or 'someone'} says {text!r}; the robot hears {heard!r}")
        else:
            self.narrate(f"{speaker or 'someone'} says: {text!r}")
        self.lexicon = Lexicon.from_kb(self.kb)
        parsed = parse(heard, self.lexicon)
        if getattr(parsed.status, "value", "") == "not_understood" and heard != text:
            spotted = self._spot_motion(heard)
            if spotted is not None:
                parsed = spotted
        return self._understand(parsed, speaker=speaker, utterance=heard)

    #: Words that tell a garbled utterance is about going somewhere.
    MOTION_CUES = ("go", "move", "drive", "come", "front", "to")

    def _spot_motion(self, heard: str) -> Any:
        """Keyword spotting for a garbled utterance (speech noise, thesis 6.3.2).

        When the grammar cannot read what was heard but it has a motion cue and names
        exactly one known thing (a name, or a class with one known instance), the robot
        takes it as "go in front of <that>" and says so; anything less sure stays not
        understood, so the person repeats.
        """
        from kbengine.parser import Frame, ParseResult, ParseStatus, RefExpr

        words = [w for w in heard.lower().replace(",", " ").split() if w]
        if not any(w in self.MOTION_CUES for w in words):
            return None
        found: set[tuple[str, str]] = set()
        for n in range(3, 0, -1):
            for i in range(len(words) - n + 1):
                entry = self.lexicon.lookup(tuple(words[i:i + n]))
                if entry is not None and entry.kind in ("name", "class"):
                    found.add((entry.kind, entry.target))
        targets = set()
        for kind, target in found:
            if kind == "name":
                targets.add(target)
            else:
                instances = [e for e in self.kb.instances(target) if e != "robot"]
                if len(instances) == 1:
                    targets.add(instances[0])
                elif instances:
                    return None  # "the table" among several: not sure enough
        if len(targets) != 1:
            return None
        (target,) = targets
        self.narrate(f"Sandy caught only part of it; it understands: go in front of {target}")
        goal = RefExpr(text=target.replace("_", " "), name=target, determiner="the")
        frame = Frame("Motion", "go", {"Goal": goal})
        return ParseResult(heard, ParseStatus.PARSED, frames=[frame], readings=[[frame]])

    def answer(self, text: str) -> CommandOutcome:
        """The person's reply to the pending clarification question."""
        from kbengine import dialogue

        if self.pending is None:  # nothing asked: the person simply says it (again)
            return self.hear(text, speaker=self.scenario.first_person)
        pending, self.pending = self.pending, None
        self.narrate(f"{pending.speaker or 'someone'} answers: {text!r}")
        self._refresh_dynamic_geometry()
        result = dialogue.resolve_answer(pending.result, text, self.kb, self.geometry,
                                         lexicon=self.lexicon, use_qsr=self.use_qsr)
        return self._after_grounding(result, pending.parse, pending.speaker, pending.utterance)

    def _understand(self, parsed: Any, *, speaker: str | None, utterance: str) -> CommandOutcome:
        self._refresh_dynamic_geometry()
        result = grounding_mod.ground(parsed, self.kb, self.geometry, speaker=speaker,
                                      use_qsr=self.use_qsr, robot="robot")
        return self._after_grounding(result, parsed, speaker, utterance)

    def _after_grounding(self, result: Any, parsed: Any, speaker: str | None, utterance: str) -> CommandOutcome:
        self.last_grounding = result
        status = result.status.value if hasattr(result.status, "value") else str(result.status)
        status = status.lower()
        roles = dict(result.roles)
        for line in _explanation_lines(result):
            self.narrate("  " + line)
        if status == "ambiguous":
            self.pending = _Pending(result, parsed, speaker, utterance)
            question = result.question or "Which one do you mean?"
            self.narrate(f"Sandy asks: {question}")
            return CommandOutcome("asked", question, grounded=roles)
        if status == "unknown" and getattr(parsed, "unknown_words", None) and not result.learned:
            status = "not_understood"  # a word nobody knows: say which, do nothing
        if status == "not_understood":
            reply = getattr(result, "message", None) or "Sorry, I did not understand."
            self.narrate(f"Sandy: {reply}")
            return CommandOutcome("not_understood", reply)
        if status in ("inconsistent", "unsupported"):
            reply = getattr(result, "message", None) or (
                "I cannot do that." if status == "unsupported" else "That contradicts what I know.")
            self.narrate(f"Sandy: {reply}")
            return CommandOutcome("rejected", reply, grounded=roles)
        if result.learned:
            self.narrate("Sandy learns: " + ", ".join(_fmt_fact(f) for f in result.learned))
        frames = list(getattr(parsed, "frames", []) or [])
        is_statement = getattr(result, "is_statement", None)
        if is_statement is None:
            is_statement = bool(frames) and all(
                getattr(f, "frame", getattr(f, "name", "")) == "Being_located" for f in frames)
        if is_statement or (status == "unknown" and result.learned and not roles):
            reply = "I see. " + ("I learned: " + ", ".join(_fmt_fact(f) for f in result.learned)
                                 if result.learned else "I knew that already.")
            self.narrate(f"Sandy: {reply}")
            return CommandOutcome("learned", reply, grounded=roles)
        if status == "unknown" and not roles:
            reply = getattr(result, "message", None) or "I do not know what you mean."
            self.narrate(f"Sandy: {reply}")
            return CommandOutcome("failed", reply)
        return self.execute(result, frames, speaker)

    # ------------------------------------------------------------------ acting
    def execute(self, result: Any, frames: Sequence[Any], speaker: str | None) -> CommandOutcome:
        """Plan the grounded command and run its Petri Net Plan in the world, replanning on failure."""
        roles = dict(result.roles)
        hypothetical = dict(getattr(result, "hypothetical", {}) or {})
        self._introduce_hypotheticals(hypothetical)
        # "move to the left of the table": the goal is a region around a ground entity
        self._regions = {ground: relation for relation, ground in (getattr(result, "regions", {}) or {}).values()}
        self._followed = set()
        goals_by_frame = _drop_implied(self._goals_of_result(result, frames, speaker))
        if not goals_by_frame:
            reply = "I understood, but I do not know how to do that."
            return CommandOutcome("failed", reply, grounded=roles, failures=["no goal for this command"])
        first_plan: list[str] = []
        failures: list[str] = []
        deadline = self.world.time + COMMAND_TIME_LIMIT
        for goals in goals_by_frame:
            status, plan_strings, fails = self._achieve(goals, hypothetical, speaker, deadline)
            first_plan = first_plan or plan_strings
            failures += fails
            if status != "done":
                grounded = {r: self.alias.get(n, n) for r, n in roles.items()}
                reply = "I could not do it: " + (fails[-1] if fails else "no plan")
                self.narrate(f"Sandy: {reply}")
                return CommandOutcome("failed", reply, grounded=grounded, plan=first_plan, failures=failures)
        grounded = {r: self.alias.get(n, n) for r, n in roles.items()}
        reply = "Done."
        self.narrate("Sandy: done.")
        return CommandOutcome("done", reply, grounded=grounded, plan=first_plan, failures=failures)

    def plan_only(self, text: str, *, speaker: str | None) -> dict[str, Any]:
        """Parse, ground and plan ``text`` without executing anything (``sandy plan``).

        Returns the grounding result, the goals, the planner's result and the compiled
        Petri Net Plan (``None`` where a stage did not get that far).
        """
        self.lexicon = Lexicon.from_kb(self.kb)
        parsed = parse(text, self.lexicon)
        self._refresh_dynamic_geometry()
        result = grounding_mod.ground(parsed, self.kb, self.geometry, speaker=speaker,
                                      use_qsr=self.use_qsr, robot="robot")
        out: dict[str, Any] = {"parse": parsed, "grounding": result, "goals": [], "plan": None, "net": None}
        status = getattr(result.status, "value", str(result.status)).lower()
        if status not in ("grounded", "unknown") or not result.roles:
            return out
        self._introduce_hypotheticals(dict(getattr(result, "hypothetical", {}) or {}))
        goals = [g for gs in self._goals_of_result(result, list(parsed.frames), speaker) for g in gs]
        out["goals"] = goals
        if not goals:
            return out
        snapshot = self.snapshot()
        self.last_snapshot, self.last_goals = snapshot, goals
        plan = planner.solve(snapshot, goals, timeout=20.0)
        out["plan"] = plan
        if plan.status.name == "SOLVED":
            net = pnp.compile_plan([planner.format_action(a) for a in plan.actions], pnp.default_rules())
            self.last_net = net
            out["net"] = net
        return out

    def _goals_of_result(self, result: Any, frames: Sequence[Any], speaker: str | None) -> list[list[tuple[str, ...]]]:
        """One goal list per grounded frame (a coordinated command has several)."""
        grounded_frames = list(getattr(result, "frames", []) or [])
        goals = []
        for frame in grounded_frames or frames:
            roles = dict(frame.roles) if grounded_frames else dict(result.roles)
            groups = dict(getattr(frame, "groups", {}) or {}) if grounded_frames else {}
            members = groups.get("Theme") or []
            if len(members) > 1:  # "the bottles": the same goal for each of them
                frame_goals = []
                for member in members:
                    frame_goals += self.goals_for(frame, {**roles, "Theme": member}, speaker)
                goals.append(frame_goals)
            else:
                goals.append(self.goals_for(frame, roles, speaker))
        return [g for g in goals if g]

    def _introduce_hypotheticals(self, hypothetical: Mapping[str, str]) -> None:
        """An object of a known class the robot has not seen yet enters the KB as a placeholder."""
        for name, cls in hypothetical.items():
            if not self.kb.holds("instance_of", name, _var("C")):
                with self.kb.transaction() as tx:
                    tx.tell("instance_of", name, cls)
                self.narrate(f"Sandy believes there is a {cls.replace('_', ' ')} ({name}) somewhere")

    def goals_for(self, frame: Any, roles: Mapping[str, str], speaker: str | None) -> list[tuple[str, ...]]:
        """The planning goal of one grounded frame (the frame's name decides the goal's shape)."""
        name = getattr(frame, "frame", None) or getattr(frame, "name", None) if frame is not None else None
        frame_roles = dict(roles)
        if frame is not None and hasattr(frame, "elements"):
            # a coordinated command grounds each frame's roles under "Frame.Role" or plain "Role"
            for role in frame.elements:
                key = f"{name}.{role}"
                if key in roles:
                    frame_roles[role] = roles[key]
        theme = frame_roles.get("Theme")
        goal = frame_roles.get("Goal")
        person = frame_roles.get("Beneficiary") or frame_roles.get("Recipient")
        if name in ("Bringing", "Giving"):
            if goal and self._is_area(goal):  # "take it to the bathroom": carry it there
                return [("holding", theme), ("robot_at", goal)] if theme else []
            if goal and goal not in self.world.people and goal != speaker:
                return [self._placement_goal(theme, goal)] if theme else []
            target = person or goal or speaker
            return [("held_by", theme, target)] if theme and target else []
        if name == "Placing":
            if not (theme and goal):
                return []
            if self._is_area(goal):
                return [("holding", theme), ("robot_at", goal)]
            return [self._placement_goal(theme, goal)]
        if name == "Taking":
            return [("holding", theme)] if theme else []
        if name == "Motion":
            target = goal or frame_roles.get("Ground")
            return [("robot_at", target)] if target else []
        if name == "Cotheme":
            target = frame_roles.get("Cotheme") or speaker
            return [("followed", target)] if target else []
        if name in ("Locating", "Inspecting"):
            sought = frame_roles.get("Sought_entity") or theme
            if not sought:
                return []
            where = frame_roles.get("Location") or frame_roles.get("Ground")
            return [("robot_at", where)] if where else [("holding", sought)]
        if name is None and theme:
            return [("holding", theme)]
        return []

    def _placement_goal(self, theme: str, goal: str) -> tuple[str, ...]:
        if self._is_container(goal):
            return ("in", theme, goal)
        return ("on", theme, goal)

    def _is_area(self, name: str) -> bool:
        """A room or area (a location): things are brought *into* it, not put on it."""
        types = set(self.kb.type_of(name))
        return bool(types & {"location", "room", "area"}) and "object" not in types

    def _achieve(self, goals: list[tuple[str, ...]], hypothetical: Mapping[str, str],
                 speaker: str | None, deadline: float) -> tuple[str, list[str], list[str]]:
        first: list[str] = []
        failures: list[str] = []
        for attempt in range(MAX_PLANS):
            goals = [tuple(self.alias.get(a, a) for a in g) for g in goals]
            if all(self._goal_believed(g) for g in goals):
                return "done", first, failures
            snapshot = self.snapshot()
            self.last_snapshot, self.last_goals = snapshot, list(goals)
            result = planner.solve(snapshot, goals, timeout=20.0)
            status = result.status.name.lower() if hasattr(result.status, "name") else str(result.status)
            if status != "solved":
                failures.append(f"no plan for {', '.join(_fmt_fact(g) for g in goals)}: "
                                f"{status}{' (' + result.reason + ')' if result.reason else ''}")
                self.narrate(f"Sandy finds no plan: {failures[-1]}")
                return "failed", first, failures
            plan_strings = [planner.format_action(a) for a in result.actions]
            self.plans.append(plan_strings)
            first = first or plan_strings
            self.narrate(f"Sandy plans ({result.planner}, {result.time_s * 1000:.0f} ms): "
                         + "; ".join(plan_strings))
            self.trace.write("plan", self.world.time, attempt=attempt, actions=plan_strings,
                             planner=result.planner)
            net = pnp.compile_plan(plan_strings, pnp.default_rules())
            self.last_net = net
            outcome, failure = self._run_net(net, speaker, deadline)
            if outcome == "goal":
                current = [tuple(self.alias.get(a, a) for a in g) for g in goals]
                missing = [g for g in current if not self._goal_believed(g)]
                if not missing:
                    return "done", first, failures
                if plan_strings in self.plans[:-1]:  # the same plan again would end the same way
                    failures.append("the plan ran to its end but "
                                    + ", ".join(self._describe_goal(g) for g in missing) + " does not hold")
                    return "failed", first, failures
                continue
            failures.append(failure or outcome)
            if self.world.time >= deadline:
                return "failed", first, failures
            self.narrate(f"Sandy replans from what it knows now ({failure})")
        return "failed", first, failures + ["too many replans"]

    def _run_net(self, net: Any, speaker: str | None, deadline: float) -> tuple[str, str | None]:
        self._failure: str | None = None
        self._speaker = speaker
        executor = pnp.Executor(net, self._make_action, self._condition,
                                precondition=self._precondition, effect=self._effect)
        try:
            while True:
                status = executor.tick(TICK)
                name = status.name.lower() if hasattr(status, "name") else str(status)
                if name in ("goal", "fail", "stuck", "timeout", "interrupted"):
                    self.trace.write("net", self.world.time, status=name)
                    return name, self._failure
                self.world.step(TICK)
                if self.world.time >= deadline:
                    executor.interrupt()
                    return "timeout", "the command took too long"
        except KeyboardInterrupt:  # Ctrl-C in the console: stop the plan, keep the beliefs
            executor.interrupt()
            self.world.stop_robot()
            self.trace.write("net", self.world.time, status="interrupted")
            self.narrate("Sandy stops: the plan was interrupted")
            raise

    def _call(self, call: str) -> tuple[str, tuple[str, ...]]:
        name, args = planner.parse_action(call)
        return name, tuple(self.alias.get(a, a) for a in args)

    def _precondition(self, call: str) -> bool:
        """Monitoring (thesis 2.3, Alg. 1): does the KB still support starting ``call``?

        A belief the plan relied on that no longer holds (the object is no longer believed
        on its support, the hand is not holding what is to be placed) stops the net with a
        precondition failure, and the robot replans from what it believes now.
        """
        name, args = self._call(call)
        kb = self.kb
        ok = True
        if name == "pick":
            ok = kb.holds("on", *args) or kb.holds("maybe_on", *args) or not self.world.has(args[0])
        elif name == "take_out":
            ok = kb.holds("in", *args) or kb.holds("maybe_in", *args) or not self.world.has(args[0])
        elif name in ("place", "put_in", "handover"):
            ok = kb.holds("held_by", args[0], "robot")
        elif name == "receive":
            ok = kb.holds("held_by", *args)
        if not ok:
            self._failure = f"{call}: the KB no longer supports it"
            self.narrate(f"Sandy notices that {call} is no longer supported by what it believes")
        return ok

    def _effect(self, call: str) -> bool:
        """Monitoring: after ``call`` ended, do its effects show (gripper, position)?"""
        name, args = self._call(call)
        world = self.world
        if name == "goto":
            ok = world.holds(f"near(robot, {args[0]})") if world.has(args[0]) else True
        elif name in ("pick", "take_out", "receive"):
            ok = world.holds(f"holding(robot, {args[0]})")
        elif name in ("place", "put_in", "handover"):
            ok = not world.holds(f"holding(robot, {args[0]})")
        else:
            ok = True
        if not ok:
            self._failure = f"{call}: its effects do not show"
            self.narrate(f"Sandy notices that {call} did not have its effect")
        return ok

    def _condition(self, atom: str) -> bool:
        try:
            return bool(self.kb.ask_text(atom))
        except KBError:
            return False

    # ------------------------------------------------------------------ actions and their effects
    def _make_action(self, name: str, args: tuple[str, ...]) -> Any:
        return _KBAction(self, name, tuple(args))

    def on_action_start(self, name: str, args: tuple[str, ...]) -> None:
        detail = ""
        if self.affordances is not None and name in ("goto", "handover", "receive", "follow"):
            try:
                pose = self.affordances.best_pose(self.world, name, args)
            except Exception:  # an affordance that cannot be evaluated: the action's default pose
                pose = None
            if pose is not None:
                detail = f" -- the afforded pose is ({pose[0]:.2f}, {pose[1]:.2f}, {pose[2]:.0f}°)"
        self.narrate(f"Sandy starts {name}({', '.join(args)}){detail}")
        self.trace.write("action", self.world.time, event="start", action=name, args=list(args))

    def on_action_running(self, name: str, args: tuple[str, ...], notes: set[str]) -> None:
        """Narrate what a running action waits for (once per action)."""
        if name in ("handover", "receive") and len(args) == 2:
            person = args[1]
            if person in self.world.people and not self.world.people[person].attention \
                    and self.world.holds(f"near(robot, {person})") and "attention" not in notes:
                notes.add("attention")
                front = "in front of" if self.world.in_front_of("robot", person) else "beside"
                self.narrate(f"Sandy stands {front} {person} and waits until {person} pays attention")

    def on_action_success(self, name: str, args: tuple[str, ...], action: Any) -> None:
        """Effects of a finished action enter the KB in one transaction."""
        kb = self.kb
        self.trace.write("action", self.world.time, event="end", action=name, args=list(args))
        if name == "search":
            obj, place = args
            found = getattr(action, "found", None) or obj
            self._identify(obj, found, place)
            return
        if name == "follow":
            self._followed.add(args[0])
        effect = ACTION_EFFECTS.get(name)
        if effect is not None:
            obj, other = args
            relation, holder = effect
            changes = [("retract", pred, (obj, row["S"]))
                       for pred in ("on", "in", "held_by", "maybe_on", "maybe_in")
                       for row in kb.ask(pred, obj, _var("S"))]
            changes.append(("tell", relation, (obj, other if holder is None else holder)))
            self._commit(changes, f"record the effect of {name}({', '.join(args)})")
        self.narrate(f"Sandy finished {name}({', '.join(args)})")

    #: Failures that mean the object is not where it was believed (others -- blocked, not
    #: near, hand full -- say nothing about where it is).
    ABSENCE_FAILURES = (None, "object_missing", "not_found")

    def on_action_failure(self, name: str, args: tuple[str, ...], reason: str, *,
                          kind: str | None = None) -> None:
        """A failed action teaches the robot something: absent objects are recorded."""
        self._failure = f"{name}({', '.join(args)}) failed: {reason}"
        self.narrate(f"Sandy: {self._failure}")
        self.trace.write("action", self.world.time, event="fail", action=name, args=list(args), reason=reason)
        if name in ("search", "pick", "take_out") and kind in self.ABSENCE_FAILURES:
            obj, place = args
            relation = "not_in" if (name == "take_out" or self._is_container(place)) else "not_on"
            with self.kb.transaction() as tx:
                for pred in ("on", "in", "maybe_on", "maybe_in"):
                    if self.kb.holds(pred, obj, place):
                        tx.retract(pred, obj, place)
                tx.tell(relation, obj, place)
            self.narrate(f"Sandy revises its beliefs: {relation}({obj}, {place})")

    def _identify(self, placeholder: str, found: str, place: str) -> None:
        """A searched-for object was seen: bind the placeholder to the recognised entity.

        Every fact about the placeholder (what a command taught about it, where the robot
        already looked) is carried over to the entity, in one transaction.
        """
        kb = self.kb
        relation = "in" if self._is_container(place) else "on"
        changes: list[tuple[str, str, tuple[Any, ...]]] = []
        if found != placeholder:
            truth_cls = self.world.entities[found].cls if found in self.world.entities else None
            known_already = kb.holds("instance_of", found, _var("C"))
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
            for row in kb.ask(pred, found, _var("S")):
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
        row = kb.ask_one("instance_of", obj, _var("C"))
        if not row:
            return
        cls = str(row["C"])
        usual = [str(r["P"]) for r in kb.ask("usually_stores", _var("P"), cls)]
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

        row = self.kb.ask_one("instance_of", obj, _var("C"))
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
                if det.truth and det.truth != obj and self.kb.holds("instance_of", det.truth, _var("C")) \
                        and det.truth not in self.alias.values():
                    continue  # already known as another entity: not the one sought
                return det.truth or obj
        return None

    # ------------------------------------------------------------------ planning snapshot
    def _is_container(self, name: str) -> bool:
        classes = set(self.kb.type_of(name))
        if name in self.world.entities:
            classes.add(self.world.entities[name].cls)
        return any(c in CONTAINER_CLASSES for c in classes)

    def _is_person(self, name: str) -> bool:
        return "person" in self.kb.type_of(name)

    def _is_portable(self, name: str) -> bool:
        if self._is_person(name) or self._is_container(name):
            return False
        types = set(self.kb.type_of(name))
        if types & {"location", "connecting_architecture", "furniture", "wall", "room", "door"}:
            return False
        if self._believed_support(name) or self.kb.holds("maybe_on", name, _var("P")):
            return True
        region = self.geometry.get(name)
        if region is not None:
            minx, miny, maxx, maxy = region.geometry.bounds
            return max(maxx - minx, maxy - miny) < PORTABLE_SIZE
        # unseen objects of a known class (placeholders) are portable things to look for
        return True

    def snapshot(self) -> planner.Snapshot:
        """A plain picture of the KB for the planner (thesis 6.2.2: domain knowledge from P)."""
        from kbengine import planning_snapshot

        return planning_snapshot.build(self)

    def _describe_goal(self, goal: tuple[str, ...]) -> str:
        if goal[0] == "robot_at" and goal[1] in self._regions:
            return f"robot {self._regions[goal[1]]}({goal[1]})"
        return _fmt_fact(goal)

    def _goal_believed(self, goal: tuple[str, ...]) -> bool:
        pred, *args = goal
        if pred == "holding":
            return self.kb.holds("held_by", args[0], "robot")
        if pred == "robot_at":
            if self._regions.get(args[0]) == "in_front_of":  # the spec's in_front_of fact
                return self.world.holds(f"in_front_of(robot, {args[0]})")
            if args[0] in self._regions:
                ground = self._true_region(args[0])
                return ground is not None and qsr.evaluate(
                    self._regions[args[0]], self._robot_region(), [ground]).holds
            if self._is_area(args[0]):
                return self.world.holds(f"at(robot, {args[0]})")
            return self.world.holds(f"near(robot, {args[0]})")
        if pred == "followed":
            return args[0] in self._followed
        return self.kb.holds(pred, *args)

    # ------------------------------------------------------------------ artifacts
    def believed_positions(self) -> dict[str, tuple[float, float]]:
        """Where the robot believes each thing of its map is (its geometry's centre)."""
        return {name: region.centre for name, region in self.geometry.items()}

    def write_artifacts(self, out: Path) -> list[Path]:
        """world.png, the PDDL files, the last Petri Net Plan (PNML, DOT, PNG)."""
        out.mkdir(parents=True, exist_ok=True)
        written = []
        sim2d.render_png(self.world, out / "world.png", beliefs=self.believed_positions())
        written.append(out / "world.png")
        if self.last_snapshot is not None:
            written += list(planner.write_pddl(self.last_snapshot, self.last_goals, out))
        if self.last_net is not None:
            pnp.write_pnml(self.last_net, out / "plan.pnml")
            pnp.write_dot(self.last_net, out / "plan.dot")
            written += [out / "plan.pnml", out / "plan.dot"]
            try:
                pnp.render_png(self.last_net, out / "plan.png")
                written.append(out / "plan.png")
            except Exception as exc:  # graphviz missing: the DOT file is still there
                self.narrate(f"(could not render plan.png: {exc})")
        return written


class _KBAction:
    """A situated sim2d action whose effects and failures flow back into the KB.

    The sim2d action is made lazily at ``start`` so that a placeholder identified by an
    earlier search is already bound to the entity it turned out to be. A placeholder the
    action needs but nobody has seen yet (the box a command said stands on platform A) is
    resolved first: the robot goes to where it is believed to be and looks for it.
    """

    def __init__(self, robot: Robot, name: str, args: tuple[str, ...]) -> None:
        self.robot = robot
        self.name = f"{name}({', '.join(args)})"
        self.action_name = name
        self.args = args
        self.inner: Any = None
        self.resolving: str | None = None
        self.failure_reason: str | None = None
        self.found: str | None = None
        self.started = False
        self.approached = False
        self.notes: set[str] = set()

    def _resolved(self) -> tuple[str, ...]:
        return tuple(self.robot.alias.get(a, a) for a in self.args)

    def _unseen(self) -> str | None:
        """The first argument that must be seen before acting and has not been."""
        args = self._resolved()
        needed = args[1:] if self.action_name == "search" else args
        for arg in needed:
            if not self.robot.world.has(arg) and arg != "robot_start":
                return arg
        return None

    def start(self) -> None:
        self._next()

    def _next(self) -> Any:
        """Start the resolution of the next unseen placeholder, or the action itself."""
        unseen = self._unseen()
        if unseen is not None:
            support = self.robot._believed_support(unseen)
            if support is None or not self.robot.world.has(support):
                self.inner = None
                self.failure_reason = f"I do not know where {unseen} is"
                return sim2d.ActionStatus.FAILED
            self.resolving = unseen
            self.robot.narrate(f"Sandy goes to {support} to find {unseen}")
            self.inner = sim2d.make_action(self.robot.world, "goto", (support,),
                                           affordances=self.robot.affordances)
            self.inner.start()
            return sim2d.ActionStatus.RUNNING
        self.resolving = None
        args = self._resolved()
        world = self.robot.world
        if self.action_name in ("pick", "take_out") and not self.approached \
                and world.has(args[0]) and world.has(args[1]) \
                and world.holds(f"{'on' if self.action_name == 'pick' else 'in'}({args[0]}, {args[1]})") \
                and world.holds(f"near(robot, {args[1]})") \
                and not world.holds(f"near(robot, {args[0]})"):
            # (only when the object is there, in sight on the support the robot stands at;
            # elsewhere the manipulation fails honestly and the robot revises its beliefs)
            # the support is big (a table): step up to the object itself, at its afforded pose
            self.approached = True
            self.resolving = ""
            self.inner = sim2d.make_action(self.robot.world, "goto", (args[0],),
                                           affordances=self.robot.affordances)
            self.inner.start()
            return sim2d.ActionStatus.RUNNING
        self.robot.on_action_start(self.action_name, args)
        if self.action_name == "search":
            self.inner = _SearchAction(self.robot, *args)
        else:
            affordances = self.robot.affordances
            if self.action_name == "goto" and args[0] in self.robot._regions:
                affordances = _RegionPose(self.robot._regions[args[0]], affordances)
            self.inner = sim2d.make_action(self.robot.world, self.action_name, args,
                                           affordances=affordances)
        self.inner.start()
        self.started = True
        return sim2d.ActionStatus.RUNNING

    def step(self, dt: float) -> Any:
        if self.inner is None:
            self.robot.on_action_failure(self.action_name, self._resolved(), self.failure_reason or "failed")
            return sim2d.ActionStatus.FAILED
        status = self.inner.step(dt)
        name = status.name if hasattr(status, "name") else str(status).upper()
        if self.resolving is not None:
            if name == "FAILED":
                self.failure_reason = getattr(self.inner, "failure_reason", None) or "failed"
                self.robot.on_action_failure(self.action_name, self._resolved(), self.failure_reason)
                return status
            if name == "SUCCEEDED" and self.resolving == "":  # stood up to the object
                return self._next()
            if name == "SUCCEEDED":
                placeholder = self.resolving
                support = self.robot._believed_support(placeholder) or ""
                found = self.robot._look_for(placeholder, support)
                if found is None:
                    self.failure_reason = f"no {placeholder} seen at {support}"
                    self.robot.on_action_failure("search", (placeholder, support), self.failure_reason)
                    return sim2d.ActionStatus.FAILED
                self.robot._identify(placeholder, found, support)
                return self._next()
            return status
        if name == "RUNNING":
            self.robot.on_action_running(self.action_name, self._resolved(), self.notes)
        elif name == "SUCCEEDED":
            self.found = getattr(self.inner, "found", None)
            self.robot.on_action_success(self.action_name, self._resolved(), self)
        elif name == "FAILED":
            self.failure_reason = getattr(self.inner, "failure_reason", None) or "failed"
            kind = getattr(getattr(self.inner, "failure", None), "value", None)
            self.robot.on_action_failure(self.action_name, self._resolved(), self.failure_reason,
                                         kind=kind)
        return status

    def interrupt(self) -> None:
        if self.inner is not None:
            self.inner.interrupt()

    def resume(self) -> None:
        if self.inner is not None:
            self.inner.resume()


class _RegionPose:
    """Goal poses for "go to the left of the table": a pose in the region the relation names.

    Directions are intrinsic (thesis Fig. 6.4): against the ground's front normal, left
    being the ground's own left. The pose stands clear of the footprint and faces the
    ground; other actions keep the learned affordances (``fallback``).
    """

    OFFSETS = {"left_of": 90.0, "right_of": -90.0, "behind": 180.0, "in_front_of": 0.0}
    CLEARANCE = 0.55

    def __init__(self, relation: str, fallback: Any) -> None:
        self.relation = relation
        self.fallback = fallback

    def best_pose(self, world: Any, action: str, args: tuple[str, ...]) -> tuple[float, float, float] | None:
        import math

        if action != "goto" or self.relation not in self.OFFSETS or not world.has(args[0]):
            return self.fallback.best_pose(world, action, args) if self.fallback else None
        footprint = world.footprint(args[0])
        heading = world.front_heading(args[0]) or 0.0
        bearing = math.radians(heading + self.OFFSETS[self.relation])
        cx, cy = footprint.centroid.x, footprint.centroid.y
        ux, uy = math.cos(bearing), math.sin(bearing)
        # the footprint's half extent along the bearing, then the clearance
        half = max((px - cx) * ux + (py - cy) * uy for px, py in footprint.exterior.coords)
        x, y = cx + (half + self.CLEARANCE) * ux, cy + (half + self.CLEARANCE) * uy
        facing = math.degrees(math.atan2(cy - y, cx - x))
        return (x, y, facing)


class _SearchAction:
    """search(Object, Place): look at the place for the object or for any of its class.

    A placeholder (an object of a known class not yet seen) is matched by class with
    subsumption against the camera's recognitions on or in the place; a known object by
    its identity. Fails honestly when nothing fitting is seen.
    """

    LOOK_TIME = 2.0

    def __init__(self, robot: Robot, obj: str, place: str) -> None:
        self.robot = robot
        self.obj = obj
        self.place = place
        self.elapsed = 0.0
        self.found: str | None = None
        self.failure_reason: str | None = None
        self.interrupted = False

    def start(self) -> None:
        self.elapsed = 0.0

    def step(self, dt: float) -> Any:
        if self.interrupted:
            return sim2d.ActionStatus.RUNNING
        self.elapsed += dt
        if self.elapsed < self.LOOK_TIME:
            return sim2d.ActionStatus.RUNNING
        self.found = self.robot._look_for(self.obj, self.place)
        if self.found is not None:
            return sim2d.ActionStatus.SUCCEEDED
        row = self.robot.kb.ask_one("instance_of", self.obj, _var("C"))
        what = str(row["C"]) if row else self.obj
        self.failure_reason = f"no {what.replace('_', ' ')} seen at {self.place}"
        return sim2d.ActionStatus.FAILED

    def interrupt(self) -> None:
        self.interrupted = True

    def resume(self) -> None:
        self.interrupted = False


def _drop_implied(goals_by_frame: list[list[tuple[str, ...]]]) -> list[list[tuple[str, ...]]]:
    """Coordinated commands: "take the bottles and bring them to the side table" -- taking
    each bottle is a step of bringing it, so a ``holding(X)`` goal is dropped when a later
    frame has a goal about X (one gripper cannot hold both bottles at once anyway)."""
    out = []
    for i, goals in enumerate(goals_by_frame):
        later = {a for gs in goals_by_frame[i + 1:] for g in gs for a in g[1:]}
        kept = [g for g in goals if not (g[0] == "holding" and g[1] in later)]
        if kept:
            out.append(kept)
    return out


def _var(name: str) -> Any:
    from kbengine.kb import Var

    return Var(name)


def _fmt_fact(fact: Iterable[Any]) -> str:
    pred, *args = tuple(fact)
    return f"{pred}({', '.join(str(a) for a in args)})"


def _explanation_lines(result: Any) -> list[str]:
    lines = []
    for role, items in (getattr(result, "explanations", {}) or {}).items():
        for item in items:
            lines.append(f"{role}: {item}")
    return lines


