"""Situated actions: succeed on reachable targets, fail cleanly otherwise (thesis 1.1)."""

from __future__ import annotations

import math

import pytest

from sim2d import ActionStatus, FailureKind, World, make_action, run_action
from sim2d.actions import StaticBeliefs
from sim2d.errors import UnknownActionError

from .worlds import SANDY_WORLD, sandy_world

OK = ActionStatus.SUCCEEDED
FAILED = ActionStatus.FAILED


@pytest.fixture
def world() -> World:
    return World.from_dict(SANDY_WORLD, seed=3)


def run(world: World, name: str, *args: str, max_time: float = 60.0, **options):
    action = make_action(world, name, args, **options)
    status, t = run_action(world, action, max_time)
    return action, status, t


def test_action_protocol_names_and_factory_errors(world):
    a = make_action(world, "goto", ("platform_a",))
    assert a.name == "goto(platform_a)" and a.failure_reason is None
    assert make_action(world, "pick(sd1, platform_b)").args == ("sd1", "platform_b")
    with pytest.raises(UnknownActionError):
        make_action(world, "fly", ("platform_a",))
    with pytest.raises(UnknownActionError):
        make_action(world, "pick", ("sd1",))


@pytest.mark.parametrize("target", ["platform_a", "platform_b", "platform_c", "sd1",
                                    "daniele"])
def test_goto_reaches_the_front_of_its_target(world, target):
    action, status, t = run(world, "goto", target)
    assert status is OK, action.failure_reason
    assert world.holds(f"near(robot, {target})")
    assert world.holds(f"in_front_of(robot, {target})")


def test_goto_a_room(world):
    _, status, _ = run(world, "goto", "kitchen")
    assert status is OK and world.holds("at(robot, kitchen)")


def test_goto_fails_cleanly_for_unknown_and_unreachable_targets():
    w = sandy_world()
    w["walls"] = w["walls"] + [{"points": [[2.5, 6], [2.5, 4.0], [5.5, 4.0], [5.5, 6]]}]
    world = World.from_dict(w, seed=0)  # platform_b is walled in
    action, status, _ = run(world, "goto", "platform_b")
    assert status is FAILED and action.failure is FailureKind.UNREACHABLE
    assert "platform_b" in action.failure_reason
    action, status, _ = run(world, "goto", "platform_x")
    assert status is FAILED and action.failure is FailureKind.UNKNOWN_TARGET


def test_fetch_and_deliver_the_screwdriver(world):
    """The Sandy story of thesis 1.1: goto, pick, handover once Daniele attends."""
    assert run(world, "goto", "platform_b")[1] is OK
    action, status, _ = run(world, "pick", "sd1", "platform_b")
    assert status is OK and world.holds("holding(robot, sd1)")
    world.set_attention("daniele", True, after=12.0)
    start = world.time
    action, status, t = run(world, "handover", "sd1", "daniele", max_time=60)
    assert status is OK, action.failure_reason
    assert world.holds("held_by(sd1, daniele)") and world.holds("hand_empty()")
    assert world.time - start >= 12.0  # it waited for his attention
    assert world.holds("in_front_of(robot, daniele)")
    action, status, _ = run(world, "receive", "sd1", "daniele")
    assert status is OK and world.holds("holding(robot, sd1)")


def test_place_take_out_and_put_in(world):
    assert run(world, "goto", "platform_c")[1] is OK
    action, status, _ = run(world, "take_out", "hammer1", "box_1")
    assert status is OK and world.holds("holding(robot, hammer1)")
    action, status, _ = run(world, "place", "hammer1", "platform_c")
    assert status is OK and world.holds("on(hammer1, platform_c)")
    assert run(world, "pick", "hammer1", "platform_c")[1] is OK
    action, status, _ = run(world, "put_in", "hammer1", "box_1")
    assert status is OK and world.holds("in(hammer1, box_1)")


def test_manipulations_fail_honestly(world):
    action, status, _ = run(world, "pick", "sd1", "platform_b")
    assert status is FAILED and action.failure is FailureKind.NOT_NEAR
    assert run(world, "goto", "platform_b")[1] is OK
    action, status, _ = run(world, "pick", "sd1", "platform_a")
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING
    assert "platform_a" in action.failure_reason and "platform_b" not in action.failure_reason
    action, status, _ = run(world, "place", "sd1", "platform_b")
    assert status is FAILED and action.failure is FailureKind.HAND_EMPTY
    world.move("box_1", held_by="robot")
    action, status, _ = run(world, "pick", "sd1", "platform_b")
    assert status is FAILED and action.failure is FailureKind.HAND_FULL
    action, status, _ = run(world, "put_in", "box_1", "platform_b")
    assert status is FAILED and action.failure is FailureKind.NOT_A_CONTAINER
    action, status, _ = run(world, "take_out", "sd1", "box_1")
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING
    action, status, _ = run(world, "pick", "ghost", "platform_b")
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING


def test_pick_fails_when_the_object_vanishes_while_the_arm_moves(world):
    assert run(world, "goto", "platform_b")[1] is OK
    believed = StaticBeliefs(world.entities, world.people)  # what the robot saw before
    action = make_action(world, "pick", ("sd1", "platform_b"), beliefs=believed)
    action.start()
    assert action.step(0.1) is ActionStatus.RUNNING
    world.move("sd1", on="platform_a")
    status, _ = run_action(world, action, 5.0)
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING


def test_exchanges_fail_cleanly(world):
    action, status, _ = run(world, "handover", "sd1", "daniele")
    assert status is FAILED and action.failure is FailureKind.HAND_EMPTY
    world.move("sd1", held_by="robot")
    action, status, _ = run(world, "handover", "sd1", "daniele", attention_timeout=3.0)
    assert status is FAILED and action.failure is FailureKind.NO_ATTENTION
    assert world.holds("holding(robot, sd1)")
    action, status, _ = run(world, "receive", "hammer1", "daniele")
    assert status is FAILED and action.failure is FailureKind.HAND_FULL
    world.move("sd1", on="platform_b")
    action, status, _ = run(world, "receive", "hammer1", "daniele")  # his hands are empty
    assert status is FAILED and action.failure is FailureKind.OBJECT_MISSING
    assert action.failure_reason == "daniele holds nothing"
    action, status, _ = run(world, "handover", "sd1", "platform_a")
    assert status is FAILED and action.failure is FailureKind.BAD_TARGET


def test_search_sees_the_object_or_fails_honestly(world):
    action, status, _ = run(world, "search", "sd1", "platform_b")
    assert status is OK and action.found is not None and world.truth_of(action.found) == "sd1"
    action, status, _ = run(world, "search", "sd1", "platform_a")
    assert status is FAILED and action.failure is FailureKind.NOT_FOUND
    assert action.failure_reason == "sd1 was not seen at platform_a"
    action, status, _ = run(world, "search", "hammer1", "box_1")  # looks inside the box
    assert status is OK and world.truth_of(action.found) == "hammer1"
    world.move("sd1", on="platform_c")  # in the lab, not in the kitchen
    action, status, _ = run(world, "search", "sd1", "kitchen")
    assert status is FAILED and action.failure is FailureKind.NOT_FOUND
    action, status, _ = run(world, "search", "sd1", "lab")
    assert status is OK and world.truth_of(action.found) == "sd1"


def test_follow_keeps_behind_the_walking_person(world):
    world.set_robot_pose((3.0, 1.0, 0))
    world.set_person_pose("daniele", (4.0, 1.0, 0))
    world.walk_person("daniele", [(6.0, 1.0), (6.0, 4.0), (2.0, 4.0)], speed=0.4)
    action = make_action(world, "follow", ("daniele",), duration=25.0)
    action.start()
    gaps = []
    for _ in range(300):
        if action.step(0.1) is not ActionStatus.RUNNING:
            break
        world.step(0.1)
        x, y, _ = world.robot_pose()
        px, py, _ = world.people["daniele"].pose
        gaps.append(math.hypot(x - px, y - py))
    assert action.status is OK and action.elapsed == pytest.approx(25.0, abs=0.15)
    assert min(gaps) > 0.55  # never bumps into him
    assert sum(gaps[-50:]) / 50 < 1.5  # keeps up with him
    px, py, ph = world.people["daniele"].pose
    x, y, _ = world.robot_pose()
    assert (px - x) * math.cos(math.radians(ph)) + (py - y) * math.sin(math.radians(ph)) > 0.5
    action, status, _ = run(world, "follow", "platform_a")
    assert status is FAILED and action.failure is FailureKind.BAD_TARGET


def test_interrupt_stops_the_robot_and_resume_finishes(world):
    action = make_action(world, "goto", ("platform_a",))
    action.start()
    for _ in range(10):
        action.step(0.1)
        world.step(0.1)
    action.interrupt()
    world.step(0.1)  # the stop command takes effect
    pose = world.robot_pose()
    for _ in range(20):
        assert action.step(0.1) is ActionStatus.RUNNING
        world.step(0.1)
    assert world.robot_pose()[:2] == pytest.approx(pose[:2], abs=1e-3)
    action.resume()
    status, _ = run_action(world, action, 60)
    assert status is OK and world.holds("in_front_of(robot, platform_a)")


class _FixedAffordance:
    def __init__(self, pose):
        self.pose = pose
        self.calls = []

    def best_pose(self, world, action_name, args, beliefs=None):
        self.calls.append((action_name, args))
        return self.pose


def test_goto_uses_the_affordance_model_pose(world):
    model = _FixedAffordance((1.3, 4.4, 80.0))
    action = make_action(world, "goto", ("platform_a",), affordances=model)
    status, _ = run_action(world, action, 60)
    assert status is OK and model.calls[0] == ("goto", ("platform_a",))
    x, y, h = world.robot_pose()
    assert (x, y) == pytest.approx((1.3, 4.4), abs=0.05) and h == pytest.approx(80, abs=5)


def test_same_seed_same_action_trajectory():
    def trajectory(seed):
        w = World.from_dict(sandy_world(sensors={"detection_rate": 0.8}), seed=seed)
        for name, args in [("search", ("sd1", "platform_b")), ("pick", ("sd1", "platform_b")),
                           ("goto", ("platform_c",))]:
            run_action(w, make_action(w, name, args), 60)
        return w.robot.path, w.time
    assert trajectory(4) == trajectory(4)


def test_search_a_room_visits_candidate_spots():
    world = World.from_dict(sandy_world(sensors={"camera_range": 2.0}), seed=0)
    world.move("sd1", on="platform_a")  # 2.3 m from the kitchen's centre: out of range
    action, status, _ = run(world, "search", "sd1", "kitchen", max_time=120)
    assert status is OK and world.truth_of(action.found) == "sd1"
    assert action.visited == ["kitchen", "platform_a"]
    world.move("sd1", on="platform_c")
    action, status, _ = run(world, "search", "sd1", "kitchen", max_time=120)
    assert status is FAILED and action.failure is FailureKind.NOT_FOUND
    assert "platform_a" in action.visited and "platform_b" not in action.visited


def test_search_fails_when_the_place_is_unreachable():
    w = sandy_world()
    w["walls"] = w["walls"] + [{"points": [[2.5, 6], [2.5, 4.0], [5.5, 4.0], [5.5, 6]]}]
    world = World.from_dict(w, seed=0)
    action, status, _ = run(world, "search", "sd1", "platform_b")
    assert status is FAILED and action.failure is FailureKind.UNREACHABLE


def _walled_in_daniele() -> World:
    w = sandy_world()
    w["walls"] = w["walls"] + [{"points": [[3, 0], [3, 2], [5, 2], [5, 0]]}]
    return World.from_dict(w, seed=0)


def test_exchanges_and_follow_fail_for_an_unreachable_person():
    world = _walled_in_daniele()
    world.move("sd1", held_by="robot")
    world.set_attention("daniele", True)
    action, status, _ = run(world, "handover", "sd1", "daniele")
    assert status is FAILED and action.failure is FailureKind.UNREACHABLE
    assert world.holds("holding(robot, sd1)")
    action, status, t = run(world, "follow", "daniele", lost_timeout=3.0)
    assert status is FAILED and action.failure is FailureKind.PERSON_LOST
    assert t < 5.0


def test_place_needs_the_robot_near_the_support(world):
    world.move("sd1", held_by="robot")
    action, status, _ = run(world, "place", "sd1", "platform_a")
    assert status is FAILED and action.failure is FailureKind.NOT_NEAR
    assert world.holds("holding(robot, sd1)")
    action, status, _ = run(world, "place", "sd1", "floor")
    assert status is OK
    assert world.entity("sd1").on is None and world.holds("hand_empty()")
