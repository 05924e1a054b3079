"""The affordance module with the real :class:`sim2d.World` (thesis 5.3, 6.3.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d.affordance.demonstrations import APPROACH_EXPERT, WorldScene
from sim2d.affordance.library import AffordanceLibrary, learn_pose_affordance
from sim2d.affordance.policy import ChoiceStatus, target_frame
from sim2d.affordance.sta import TargetFrame
from sim2d.navigation import plan_path
from sim2d.world import World

WORLD = {
    "size": [8.0, 6.0],
    "walls": [{"points": [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]], "name": "outer_wall"}],
    "entities": [
        {"name": "platform_a", "class": "platform", "center": [1.2, 5.3], "size": [1.2, 0.6], "heading": -90},
        {"name": "platform_b", "class": "platform", "center": [5.0, 3.6], "size": [1.2, 0.6], "heading": -90},
        {"name": "platform_c", "class": "platform", "center": [2.0, 2.0], "size": [1.2, 0.6], "heading": 90},
        {"name": "sd1", "class": "slotted_screwdriver", "on": "platform_b"},
        {"name": "kitchen", "class": "room", "polygon": [[0, 0], [4, 0], [4, 6], [0, 6]]},
    ],
    "people": [{"name": "daniele", "pose": [6.8, 1.2, 135], "attention": False}],
    "robot": {"pose": [4.0, 1.0, 90]},
}


@pytest.fixture(scope="module")
def library() -> AffordanceLibrary:
    return AffordanceLibrary.default(seed=0)


@pytest.fixture
def world() -> World:
    return World.from_dict(WORLD, seed=0)


@pytest.mark.parametrize(
    ("action", "args", "facts"),
    [
        ("goto", ("platform_a",), ["near(robot, platform_a)", "in_front_of(robot, platform_a)"]),
        ("goto", ("platform_c",), ["near(robot, platform_c)", "in_front_of(robot, platform_c)"]),
        ("pick", ("sd1", "platform_b"), ["near(robot, platform_b)", "in_front_of(robot, platform_b)"]),
        ("handover", ("sd1", "daniele"), ["near(robot, daniele)", "in_front_of(robot, daniele)"]),
    ],
)
def test_chosen_pose_is_reachable_and_affords_the_action(library, world, action, args, facts) -> None:
    choice = library.choose(world, action, args)
    assert choice.status is ChoiceStatus.FOUND
    grid, blocked = world.navigation_mask()
    start = world.robot.pose
    assert plan_path(blocked, grid, start[:2], choice.pose[:2]) is not None
    world.set_robot_pose(choice.pose)
    for fact in facts:
        assert world.holds(fact), fact


def test_follow_pose_in_the_world_is_behind_the_person(library, world) -> None:
    choice = library.choose(world, "follow", ("daniele",))
    assert choice.status is ChoiceStatus.FOUND
    _, frame, _, _, _ = target_frame(world, "follow", ("daniele",))
    lx, ly = frame.to_local(np.array([choice.pose[:2]]))[0]
    assert lx < -0.6 and abs(ly) < abs(lx)


def test_a_room_is_left_to_plain_navigation(library, world) -> None:
    assert library.choose(world, "goto", ("kitchen",)).status is ChoiceStatus.UNSUPPORTED


def test_expert_demonstration_in_the_simulator_reaches_its_goal(world) -> None:
    rng = np.random.default_rng(4)

    def frame(w: World):
        return target_frame(w, "goto", ("platform_c",))[1]

    scene = WorldScene(world, frame, dt=0.1)
    demo = APPROACH_EXPERT.run(scene, rng)
    x, y, h = demo.final_local()
    gx, gy, gh = demo.goal
    assert math.hypot(x - gx, y - gy) < 0.05 and abs((h - gh + 180) % 360 - 180) < 5.0
    assert world.holds("in_front_of(robot, platform_c)")
    model = learn_pose_affordance("approach", TargetFrame.FRONT, [demo])
    assert model.signature.n_components == 1  # one demonstration: a single Gaussian


def test_follow_demonstrations_in_the_simulator_learn_two_modes_behind() -> None:
    from sim2d.affordance.demonstrations import FOLLOW_EXPERT
    from sim2d.affordance.library import learn_follow_affordance

    demos = []
    for side in (1.0, -1.0):
        w = World.from_dict(WORLD, seed=0)
        w.set_person_pose("daniele", (7.0, 1.0, 180.0))
        w.set_robot_pose((7.6, 1.5, 180.0))
        w.walk_person("daniele", [(3.5, 1.0), (3.5, 3.0)], speed=0.5)
        scene = WorldScene.for_action(w, "follow", ("daniele",))
        demos.append(FOLLOW_EXPERT.run(scene, np.random.default_rng(0), side=side))
        assert 0.2 < demos[-1].feature_matrix().mean() < 0.6  # the person's recorded speed
    model = learn_follow_affordance(demos)
    means = model.signature.means
    assert model.signature.n_components == 2 and np.all(means[:, 0] < -0.6)
    assert sorted(np.sign(means[:, 1]).tolist()) == [-1.0, 1.0]
