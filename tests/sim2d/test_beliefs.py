"""Perception without truth, and actions that go where the robot believes (thesis 6.2.2).

Detections report a class with a confidence, visible properties and a noisy segment, never
the world's name; the world keeps which entity each came from in its evaluation record.
Situated actions take every target from the beliefs the caller passes; the world only
decides what really happens.
"""

from __future__ import annotations

import ast
import dataclasses
import math
from pathlib import Path

import pytest
from shapely.affinity import translate

from sim2d import ActionStatus, FailureKind, World, make_action, run_action
from sim2d.actions import StaticBeliefs

from .worlds import SANDY_WORLD, sandy_world

OK = ActionStatus.SUCCEEDED
FAILED = ActionStatus.FAILED
WORLD_NAMES = {e["name"] for e in SANDY_WORLD["entities"]} | {"daniele", "outer_wall"}


def _strings(value) -> set[str]:
    if isinstance(value, str):
        return {value}
    if isinstance(value, (tuple, list)):
        return set().union(*(_strings(v) for v in value)) if value else set()
    return set()


def _facing(world: World, name: str) -> None:
    x, y, _ = world.robot_pose()
    tx, ty = world.position(name)
    world.set_robot_pose((x, y, math.degrees(math.atan2(ty - y, tx - x))))


def test_a_detection_names_nothing_and_the_record_resolves_it():
    world = World.from_dict(sandy_world(sensors={"size_error": 0.25, "position_error": 0.05}),
                            seed=0)
    world.set_robot_pose((2.0, 3.0, 90))
    dets = world.camera(1) + [world.segment_at(world.pointer_spot("sd1"))]
    assert dets
    for d in dets:
        fields = {f.name: getattr(d, f.name) for f in dataclasses.fields(d)}
        assert not any(_strings(v) & WORLD_NAMES for v in fields.values()), fields
        assert 0.0 < d.confidence <= 1.0
        assert d.polygon.area == pytest.approx(d.size[0] * d.size[1], rel=1e-6)
    seg = dets[-1]
    assert world.truth_of(seg) == "sd1" and seg.cls == "slotted_screwdriver"
    by_truth = {world.truth_of(d): d for d in dets[:-1]}
    assert "platform_a" in by_truth
    assert by_truth["platform_a"].prop("color") == "yellow"  # a visible property
    ids = [d.id for d in dets]
    assert len(set(ids)) == len(ids)
    with pytest.raises(KeyError):
        world.truth_of(max(ids) + 1)


def test_invisible_properties_are_not_reported():
    w = sandy_world()
    w["entities"][0]["owner"] = "daniele"
    world = World.from_dict(w, seed=0)
    _facing(world, "platform_a")
    (det,) = [d for d in world.camera() if world.truth_of(d) == "platform_a"]
    assert dict(det.properties) == {"color": "yellow"}


def test_the_sensors_do_not_import_the_world():
    src = Path(__file__).resolve().parents[2] / "sim2d" / "sensors.py"
    imported = set()
    for node in ast.walk(ast.parse(src.read_text())):
        if isinstance(node, ast.ImportFrom):
            imported.add(node.module or "")
        elif isinstance(node, ast.Import):
            imported.update(a.name for a in node.names)
    assert not {m for m in imported if m.split(".")[-1] == "world"}, imported


def _shifted(world: World, name: str, dx: float, dy: float) -> StaticBeliefs:
    """The world's state as beliefs, with one entity believed (dx, dy) off."""
    entities = dict(world.entities)
    e = entities[name]
    entities[name] = dataclasses.replace(
        e, center=(e.center[0] + dx, e.center[1] + dy),
        footprint=translate(e.footprint, dx, dy))
    return StaticBeliefs(entities, world.people)


def test_goto_goes_where_the_table_is_believed_not_where_it_is():
    world = World.from_dict(SANDY_WORLD, seed=0)
    beliefs = _shifted(world, "platform_c", 0.0, -2.0)  # believed 2 m off, at (7.2, 1.0)
    action = make_action(world, "goto", ("platform_c",), beliefs=beliefs)
    status, _ = run_action(world, action, 60)
    assert status is OK
    x, y, h = world.robot_pose()
    believed = beliefs.entities["platform_c"]
    assert believed.footprint.distance(world.footprint("robot")) < 0.75
    assert not world.holds("in_front_of(robot, platform_c)")  # the world says: not there
    assert abs(y - 1.0) < abs(y - 3.0)
    # With the right belief it ends in front of the real platform.
    status, _ = run_action(world, make_action(world, "goto", ("platform_c",)), 60)
    assert status is OK and world.holds("in_front_of(robot, platform_c)")


def test_a_20cm_error_still_picks_and_a_1m_error_reports_only_what_was_seen():
    world = World.from_dict(SANDY_WORLD, seed=0)
    assert run_action(world, make_action(world, "goto", ("platform_b",)), 60)[0] is OK
    beliefs = _shifted(world, "sd1", 0.2, 0.0)
    action = make_action(world, "pick", ("sd1", "platform_b"), beliefs=beliefs)
    assert run_action(world, action, 10)[0] is OK and world.holds("holding(robot, sd1)")
    assert [world.truth_of(d) for d in action.observed] == ["sd1"]
    world.move("sd1", on="platform_b")
    beliefs = _shifted(world, "sd1", 0.8, 0.0)
    action = make_action(world, "pick", ("sd1", "platform_b"), beliefs=beliefs)
    status, _ = run_action(world, action, 10)
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING
    assert action.failure_reason == ("no slotted_screwdriver within reach where sd1 was "
                                     "believed to be")
    assert world.holds("hand_empty()")


def test_a_grasp_closes_on_the_believed_class_only():
    world = World.from_dict(SANDY_WORLD, seed=0)
    assert run_action(world, make_action(world, "goto", ("platform_b",)), 60)[0] is OK
    entities = dict(world.entities)
    entities["sd1"] = dataclasses.replace(entities["sd1"], cls="mug")  # a wrong belief
    action = make_action(world, "pick", ("sd1", "platform_b"),
                         beliefs=StaticBeliefs(entities, world.people))
    status, _ = run_action(world, action, 10)
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING
    assert "no mug within reach" in action.failure_reason


def test_an_object_unknown_to_the_beliefs_fails_cleanly():
    world = World.from_dict(SANDY_WORLD, seed=0)
    beliefs = StaticBeliefs({k: v for k, v in world.entities.items() if k != "platform_b"},
                            world.people)
    action = make_action(world, "goto", ("platform_b",), beliefs=beliefs)
    status, _ = run_action(world, action, 10)
    assert status is FAILED and action.failure is FailureKind.UNKNOWN_TARGET
    assert action.failure_reason == "the robot knows nothing called platform_b"


def test_place_puts_the_object_on_the_real_surface_under_the_believed_support():
    world = World.from_dict(SANDY_WORLD, seed=0)
    assert run_action(world, make_action(world, "goto", ("platform_b",)), 60)[0] is OK
    assert run_action(world, make_action(world, "pick", ("sd1", "platform_b")), 10)[0] is OK
    beliefs = _shifted(world, "platform_b", 0.3, 0.0)
    action = make_action(world, "place", ("sd1", "platform_b"), beliefs=beliefs)
    assert run_action(world, action, 10)[0] is OK
    assert world.holds("on(sd1, platform_b)")
    assert run_action(world, make_action(world, "pick", ("sd1", "platform_b")), 10)[0] is OK
    far = _shifted(world, "platform_b", 0.0, -1.8)  # believed in the middle of the room
    action = make_action(world, "place", ("sd1", "platform_b"), beliefs=far)
    status, _ = run_action(world, action, 10)
    assert status is FAILED and action.failure in (FailureKind.NOT_NEAR,
                                                   FailureKind.OBJECT_MISSING)
    assert world.holds("holding(robot, sd1)")
