"""Sensors and their noise models (thesis 6.3.2; Alg. 2 pointing and segmentation)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d import World

from .worlds import LOW_COST_SENSORS, SANDY_WORLD, sandy_world


def _facing(world: World, name: str) -> None:
    x, y, _ = world.robot_pose()
    tx, ty = world.position(name)
    world.set_robot_pose((x, y, math.degrees(math.atan2(ty - y, tx - x))))


def test_perfect_camera_sees_what_is_in_view_exactly():
    world = World.from_dict(SANDY_WORLD, seed=0)
    _facing(world, "platform_c")
    dets = {world.truth_of(d): d for d in world.camera()}
    assert set(dets) == {"platform_c", "box_1"}  # hammer1 is inside the closed box
    assert dets["box_1"].cls == "box" and dets["box_1"].size == (0.3, 0.2)
    assert dets["box_1"].center == world.entity("box_1").center
    world.set_robot_pose((4.0, 3.0, 180.0))  # platform_c is behind the robot now
    assert "platform_c" not in {world.truth_of(d) for d in world.camera()}


def test_camera_range_and_occlusion():
    w = sandy_world()
    w["entities"] = [
        {"name": "wall_block", "class": "cabinet", "center": [5.5, 3.0], "size": [1.0, 0.4],
         "heading": 180},
        {"name": "cup", "class": "cup", "center": [6.5, 3.0]},
        {"name": "far_cup", "class": "cup", "center": [3.0, 0.3]},
    ]
    world = World.from_dict(w, seed=0)
    seen = {world.truth_of(d) for d in world.camera()}
    assert "wall_block" in seen and "cup" not in seen  # occluded by the cabinet
    world.set_robot_pose((4.0, 3.0, -90))
    assert "far_cup" in {world.truth_of(d) for d in world.camera()}
    world = World.from_dict(sandy_world(sensors={"camera_range": 2.0}), seed=0)
    world.set_robot_pose((4.0, 3.0, -90))
    assert "daniele" in {world.truth_of(d) for d in world.camera()}
    world.set_robot_pose((4.0, 4.4, -90))  # daniele is 3.4 m away now
    assert "daniele" not in {world.truth_of(d) for d in world.camera()}


def test_low_cost_camera_statistics_match_the_model():
    world = World.from_dict(sandy_world(sensors=LOW_COST_SENSORS), seed=0)
    _facing(world, "platform_c")
    rng = np.random.default_rng(42)
    frames = 600
    true_hits, false_alarms, rel_errors = 0, 0, []
    for _ in range(frames):
        for d in world.camera(rng):
            if world.truth_of(d) is None:
                false_alarms += 1
            else:
                true_hits += 1
                real = world.entity(world.truth_of(d)).size
                rel_errors.extend(abs(d.size[i] - real[i]) / real[i] for i in range(2))
    visible = 2 * frames  # platform_c and box_1
    assert true_hits / visible == pytest.approx(0.8, abs=0.03)
    assert false_alarms / visible == pytest.approx(0.13, abs=0.025)
    assert float(np.mean(rel_errors)) == pytest.approx(0.25, abs=0.03)


def _edit_distance(a: list[str], b: list[str]) -> int:
    d = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        prev, d[0] = d[0], i
        for j, y in enumerate(b, 1):
            prev, d[j] = d[j], min(d[j] + 1, d[j - 1] + 1, prev + (x != y))
    return d[len(b)]


def test_speech_word_error_rate():
    world = World.from_dict(sandy_world(sensors={"word_error_rate": 0.26}), seed=0)
    rng = np.random.default_rng(1)
    text = "bring me the slotted screwdriver on the platform"
    errors = words = 0
    for _ in range(800):
        heard = world.speech(text, rng)
        errors += _edit_distance(text.split(), heard.split())
        words += len(text.split())
    assert errors / words == pytest.approx(0.26, abs=0.03)
    perfect = World.from_dict(SANDY_WORLD, seed=0)
    assert perfect.speech(text, rng) == text
    a = world.speech(text, np.random.default_rng(9))
    assert a == world.speech(text, np.random.default_rng(9))


def test_pointer_spot_noise_and_segmentation():
    world = World.from_dict(sandy_world(sensors={"pointing_error": 0.05}), seed=0)
    rng = np.random.default_rng(3)
    spots = np.array([world.pointer_spot("sd1", rng) for _ in range(500)])
    cx, cy = world.entity("sd1").center
    assert spots.mean(axis=0) == pytest.approx((cx, cy), abs=0.01)
    assert spots.std(axis=0) == pytest.approx((0.05, 0.05), abs=0.01)
    exact = World.from_dict(SANDY_WORLD, seed=0)
    seg = exact.segment_at(exact.pointer_spot("sd1"))
    assert seg is not None and exact.truth_of(seg) == "sd1" and seg.cls == "slotted_screwdriver"
    seg = exact.segment_at((1.3, 5.3))  # on platform_a, away from any item
    assert seg is not None and exact.truth_of(seg) == "platform_a"
    assert exact.segment_at((2.0, 2.0)) is None
    assert exact.pointer_spot([2.5, 1.0]) == (2.5, 1.0)


def test_laser_scan_measures_the_walls():
    world = World.from_dict(SANDY_WORLD, seed=0)
    scan = world.laser_scan()
    ahead = int(np.argmin(np.abs(scan.angles)))  # beam along +x from (4, 3)
    # platform_c's front face (heading 180, depth 0.6 along x) is at x = 6.9
    assert scan.ranges[ahead] == pytest.approx(2.9, abs=0.01)
    behind = int(np.argmin(np.abs(scan.angles - math.radians(-90))))
    assert scan.ranges[behind] == pytest.approx(1.75, abs=0.01)  # daniele's disc at (4, 1)
    left = int(np.argmin(np.abs(scan.angles - math.radians(90))))
    assert scan.ranges[left] == pytest.approx(1.9, abs=0.01)  # platform_b's front, y = 4.9
    pts = scan.points()
    assert len(pts) == len(scan.ranges)
