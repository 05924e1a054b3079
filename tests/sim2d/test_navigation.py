"""A* on the occupancy grid and the path follower (thesis 6.3.2 navigation stack)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d import World, astar, make_action, run_action
from sim2d.navigation import plan_path

from .worlds import SANDY_WORLD


def test_astar_finds_the_octile_shortest_path():
    blocked = np.zeros((20, 30), dtype=bool)
    cells = astar(blocked, (2, 3), (12, 25))
    length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(cells, cells[1:]))
    assert length == pytest.approx(10 * math.sqrt(2) + 12)


def test_astar_goes_around_a_wall_and_reports_unreachable():
    blocked = np.zeros((10, 10), dtype=bool)
    blocked[5, 0:9] = True
    cells = astar(blocked, (1, 1), (8, 1))
    assert cells is not None and not any(blocked[c] for c in cells)
    assert any(c[1] == 9 for c in cells)  # through the only gap
    blocked[5, 9] = True
    assert astar(blocked, (1, 1), (8, 1)) is None


def test_planned_path_stays_out_of_inflated_obstacles():
    world = World.from_dict(SANDY_WORLD, seed=0)
    grid, blocked = world.navigation_mask(0.05)
    path = plan_path(blocked, grid, (1.0, 1.0), (7.0, 5.0))
    assert path is not None
    for a, b in zip(path, path[1:]):
        for t in np.linspace(0, 1, 20):
            r, c = grid.world_to_cell(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            assert not blocked[r, c]


def test_goto_keeps_clear_of_a_person_in_the_way():
    world = World.from_dict(SANDY_WORLD, seed=0)
    world.set_robot_pose((1.0, 3.0, 0))
    world.set_person_pose("daniele", (3.0, 3.0, 90))  # on the straight line to platform_c
    action = make_action(world, "goto", ("platform_c",))
    action.start()
    closest = math.inf
    for _ in range(400):
        if action.step(0.1).value != "running":
            break
        world.step(0.1)
        x, y, _ = world.robot_pose()
        closest = min(closest, math.hypot(x - 3.0, y - 3.0))
    assert action.status.value == "succeeded"
    assert closest > 0.25 + 0.25 + 0.1  # robot edge stays over 10 cm from the person's


def test_goto_replans_around_a_person_who_steps_into_the_path():
    world = World.from_dict(SANDY_WORLD, seed=0)
    world.set_robot_pose((1.0, 3.0, 0))
    world.set_person_pose("daniele", (3.0, 1.0, 90))
    action = make_action(world, "goto", ("platform_c",))
    action.start()
    closest = math.inf
    for i in range(400):
        if i == 5:
            world.walk_person("daniele", [(3.2, 3.0)], speed=1.0)
        if action.step(0.1).value != "running":
            break
        world.step(0.1)
        x, y, _ = world.robot_pose()
        px, py, _ = world.people["daniele"].pose
        closest = min(closest, math.hypot(x - px, y - py))
    assert action.status.value == "succeeded", action.failure_reason
    assert closest > 0.5
    status, _ = run_action(world, make_action(world, "goto", ("platform_a",)), 60)
    assert status.value == "succeeded"
