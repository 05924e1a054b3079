"""The greedy affordance-guided policy (thesis 5.3, 6.3.2) on a contract-shaped world."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d.affordance.library import AffordanceLibrary
from sim2d.affordance.policy import (
    PERSON_CLEARANCE,
    ChoiceStatus,
    choose_pose,
    free_mask,
)
from sim2d.affordance.sta import AffordanceState, Grid, Pose
from tests.affordance.fakeworld import FakeWorld, Person, Robot, open_room


@pytest.fixture(scope="module")
def library() -> AffordanceLibrary:
    return AffordanceLibrary.default(seed=0)


def _local(pose: tuple[float, float, float], frame: Pose) -> tuple[float, float, float]:
    x, y = frame.to_local(np.array([pose[:2]]))[0]
    return float(x), float(y), (pose[2] - frame.heading_deg + 180.0) % 360.0 - 180.0


def test_approach_pose_is_free_in_front_and_facing_the_platform(library) -> None:
    world = open_room()
    choice = library.choose(world, "goto", ("platform_a",))
    assert choice.status is ChoiceStatus.FOUND and choice.pose is not None
    x, y, h = choice.pose
    assert not world.is_occupied(x, y, world.robot.radius)
    front = Pose(1.0, 5.15, -90.0)  # middle of platform_a's front face
    lx, ly, lh = _local(choice.pose, front)
    assert 0.35 < lx < 0.55 and abs(ly) < 0.1 and abs(abs(lh) - 180.0) < 15.0
    assert library.best_pose(world, "goto", ("platform_a",)) == choice.pose


def test_partly_blocked_front_moves_the_pose_aside_to_a_free_cell(library) -> None:
    world = open_room()
    world.furniture("crate", (0.55, 4.75), (0.7, 0.3), -90.0, cls="box")  # x 0.2 .. 0.9
    choice = library.choose(world, "goto", ("platform_a",))
    assert choice.status is ChoiceStatus.FOUND
    x, y, _ = choice.pose
    assert not world.is_occupied(x, y, world.robot.radius)
    assert x > 0.9 + world.robot.radius and abs(y - 4.7) < 0.1  # beside the crate, same depth


def test_fully_blocked_front_affords_no_pose(library) -> None:
    world = open_room()
    world.furniture("crate", (1.0, 4.75), (1.6, 0.3), -90.0, cls="box")  # the whole front
    choice = library.choose(world, "goto", ("platform_a",))
    assert choice.status is ChoiceStatus.NO_FREE_POSE and choice.pose is None
    assert choice.peak > 0


def test_unreachable_target_gives_no_free_pose(library) -> None:
    world = open_room()
    # close platform_a's corner off with a wall: its front is free but cannot be reached
    world.wall((0.0, 4.0), (2.6, 4.0))
    world.wall((2.6, 4.0), (2.6, 6.0))
    choice = library.choose(world, "goto", ("platform_a",))
    assert choice.status is ChoiceStatus.NO_FREE_POSE and choice.pose is None
    assert library.best_pose(world, "goto", ("platform_a",)) is None
    # a robot inside the corner reaches it
    world.robot = Robot((1.5, 4.3, 0.0))
    assert library.choose(world, "goto", ("platform_a",)).status is ChoiceStatus.FOUND


def test_handover_pose_faces_the_person_at_arms_length(library) -> None:
    world = open_room()
    choice = library.choose(world, "handover", ("sd1", "daniele"))
    assert choice.status is ChoiceStatus.FOUND
    lx, ly, lh = _local(choice.pose, Pose(4.0, 1.2, 90.0))
    assert PERSON_CLEARANCE <= math.hypot(lx, ly) < 1.0 and lx > 0.7 and abs(ly) < 0.15
    assert abs(abs(lh) - 180.0) < 15.0


def test_pick_pose_lines_up_with_the_item_on_its_support(library) -> None:
    world = open_room()  # sd1 lies 0.3 m to the left of platform_b's middle (seen from front)
    choice = library.choose(world, "pick", ("sd1", "platform_b"))
    assert choice.status is ChoiceStatus.FOUND
    lx, ly, _ = _local(choice.pose, Pose(7.15, 3.0, 180.0))
    assert 0.3 < lx < 0.5 and abs(ly - 0.3) < 0.08


def test_follow_pose_is_behind_a_walking_person(library) -> None:
    world = open_room()
    world.people["daniele"] = Person("daniele", (4.0, 3.0, 0.0), velocity=(0.0, 0.6))
    choice = library.choose(world, "follow", ("daniele",))
    assert choice.status is ChoiceStatus.FOUND
    lx, ly, _ = _local(choice.pose, Pose(4.0, 3.0, 90.0))  # frame: the walking direction
    assert lx < -0.6 and abs(ly) < abs(lx)


@pytest.mark.parametrize(
    ("action", "args", "status"),
    [
        ("goto", ("kitchen",), ChoiceStatus.UNSUPPORTED),
        ("goto", ("nowhere",), ChoiceStatus.UNKNOWN_TARGET),
        ("dance", ("daniele",), ChoiceStatus.UNSUPPORTED),
        ("follow", ("platform_a",), ChoiceStatus.UNSUPPORTED),
        ("handover", ("sd1",), ChoiceStatus.UNKNOWN_TARGET),
    ],
)
def test_unsupported_or_unknown_targets_are_statuses(library, action, args, status) -> None:
    choice = library.choose(open_room(), action, args)
    assert choice.status is status and choice.pose is None and choice.reason


def test_choose_pose_never_returns_a_masked_cell(library) -> None:
    model = library.model("approach")
    state = AffordanceState(Pose(0.0, 0.0, 0.0))
    grid = Grid.around((0.0, 0.0), half_size=1.0, resolution=0.05)
    free = grid.points()[:, 0] < 0.40  # everything from the peak outwards is taken
    choice = choose_pose(model, state, grid, free.reshape(grid.shape))
    assert choice.status is ChoiceStatus.FOUND and choice.pose[0] < 0.40
    none = choose_pose(model, state, grid, np.zeros(grid.shape, dtype=bool))
    assert none.status is ChoiceStatus.NO_FREE_POSE


def test_free_mask_excludes_walls_furniture_and_people() -> None:
    world = FakeWorld()
    world.furniture("table", (4.0, 3.0), (1.0, 1.0), 0.0)
    world.people["p"] = Person("p", (2.0, 2.0, 0.0))
    world.robot = Robot((6.0, 1.0, 0.0))
    grid = Grid(0.0, 0.0, 0.1, 80, 60)
    mask = free_mask(world, grid)
    pts = grid.points().reshape(60, 80, 2)
    for (r, c) in [(30, 40), (0, 5), (59, 79), (20, 20)]:  # table, walls, person
        assert not mask[r, c], pts[r, c]
    assert mask[10, 60] and mask[50, 10]
