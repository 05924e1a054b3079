"""The world: time, snapshots, facts, changes, occupancy grid (thesis 1.1, 6.3.2)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from shapely.geometry import Point

import sim2d
from sim2d import FREE, OCCUPIED, UNKNOWN, OccupancyGrid, World
from sim2d.errors import FactError, SimStateError, UnknownNameError

from .worlds import SANDY_WORLD, pile_world, sandy_world


@pytest.fixture
def world() -> World:
    return World.from_dict(SANDY_WORLD, seed=3)


def _body_states(world: World) -> list[tuple[float, ...]]:
    return [(b.position.x, b.position.y, b.angle, b.velocity.x, b.velocity.y)
            for b in world.space_query().bodies]


def _push(world: World, steps: int) -> list[list[tuple[float, ...]]]:
    trace = []
    for _ in range(steps):
        world.command_robot(-0.6, 0.05, 0.0)
        world.step(world.time_step)
        trace.append(_body_states(world))
    return trace


def test_items_follow_their_support_and_holder(world):
    sd1 = world.entity("sd1")
    assert world.entity("platform_b").footprint.contains(Point(sd1.center))
    assert world.entity("hammer1").center == world.entity("box_1").center
    world.move("box_1", held_by="robot")
    x, y, h = world.robot_pose()
    box = world.entity("box_1")
    assert box.center[0] > x + world.robot_radius  # in front of the robot (heading 0)
    assert world.entity("hammer1").center == box.center
    assert world.holds("holding(robot, box_1)") and world.holds("in(hammer1, box_1)")


def test_step_runs_whole_fixed_substeps_and_carries_the_rest(world):
    assert world.step(0.1) == 6
    assert world.step(0.01) == 0
    assert world.step(0.01) == 1  # 0.02 accumulated
    assert world.time == pytest.approx(7 / 60)
    with pytest.raises(ValueError):
        world.step(-1.0)


def test_command_moves_the_holonomic_base(world):
    world.command_robot(0.0, 0.5, 0.0)
    world.step(1.0)
    x, y, h = world.robot_pose()
    assert (x, y) == pytest.approx((4.0, 3.5), abs=1e-6)
    world.command_robot(0.5, 0.0, 0.0, frame="robot")  # forward = +x at heading 0
    world.step(1.0)
    assert world.robot_pose()[0] == pytest.approx(4.5, abs=1e-6)
    assert len(world.robot.path) > 10


def test_snapshot_restore_is_bit_exact_with_ongoing_contacts():
    world = World.from_dict(pile_world(30), seed=1)
    _push(world, 240)  # the robot is now shoving the pile against the wall
    contacts: list = []
    for body in world.space_query().bodies:
        body.each_arbiter(lambda arb: contacts.append(arb))
    assert len(contacts) > 20, "expected ongoing contacts"
    state = world.snapshot()
    original = _push(world, 1000)
    world.restore(state)
    again = _push(world, 1000)
    assert again == original
    world.restore(state)
    assert _push(world, 1000) == original  # a snapshot can be restored many times


def test_restore_undoes_changes(world):
    state = world.snapshot()
    world.move("sd1", on="platform_a")
    world.remove("platform_c")
    world.set_attention("daniele", True)
    world.restore(state)
    assert world.holds("on(sd1, platform_b)")
    assert world.has("platform_c") and world.holds("in(hammer1, box_1)")
    assert not world.holds("attention(daniele)")
    assert world.occupancy_grid().occupied[world.occupancy_grid().world_to_cell(7.2, 3.0)]


def test_dynamic_restore_restores_poses_exactly():
    world = World.from_dict(pile_world(10), seed=1)
    _push(world, 120)
    light = world.snapshot_dynamic()
    before = _body_states(world)
    t = world.time
    _push(world, 200)
    world.restore_dynamic(light)
    assert _body_states(world) == before
    assert world.time == t
    world.move("cube_0", held_by="robot")
    with pytest.raises(SimStateError):
        world.restore_dynamic(light)


def test_same_seed_same_trajectory_and_observations():
    def run(seed: int) -> tuple:
        w = World.from_dict(sandy_world(sensors={"detection_rate": 0.8,
                                                 "false_alarm_rate": 0.13,
                                                 "size_error": 0.25}), seed=seed)
        dets = []
        for i in range(60):
            w.command_robot(0.3 * math.cos(i / 10), 0.3 * math.sin(i / 10), 0.5)
            w.step(0.1)
            dets.append(tuple(w.camera()))
        return w.robot.path, dets
    assert run(5) == run(5)
    assert run(5)[1] != run(6)[1]


def test_reset_returns_to_the_initial_state(world):
    world.move("sd1", held_by="robot")
    world.command_robot(0.5, 0, 0)
    world.step(1.0)
    world.reset()
    assert world.time == 0 and world.holds("on(sd1, platform_b)")
    assert world.robot_pose() == pytest.approx((4.0, 3.0, 0.0))


def test_facts_on_in_held_holding_at(world):
    assert world.holds("on(sd1, platform_b)") and not world.holds("on(sd1, platform_a)")
    assert world.holds("in(hammer1, box_1)") and world.holds("on(box_1, platform_c)")
    assert world.holds("hand_empty()") and not world.holds("holding(robot, sd1)")
    world.move("sd1", held_by="daniele")
    assert world.holds("held_by(sd1, daniele)") and not world.holds("on(sd1, platform_b)")
    world.set_robot_pose((5.0, 3.0, 0.0))
    assert world.holds("at(robot, lab)") and not world.holds("at(robot, kitchen)")
    assert world.holds("at(daniele, lab)")
    assert not world.holds("on(ghost, platform_b)")  # unknown names: false
    for bad in ["on(sd1)", "flies(robot)", "on sd1 platform_b", "on(SD1, x)"]:
        with pytest.raises(FactError):
            world.holds(bad)


def test_near_is_within_075_m_of_the_footprint(world):
    # platform_b's front edge is at y = 4.9.
    world.set_robot_pose((4.0, 4.9 - 0.74, 90))
    assert world.holds("near(robot, platform_b)")
    world.set_robot_pose((4.0, 4.9 - 0.76, 90))
    assert not world.holds("near(robot, platform_b)")


def test_in_front_of_uses_a_45_degree_half_sector(world):
    cx, cy = 4.0, 5.2  # platform_b, front normal -90
    for angle, expected in [(0, True), (40, True), (50, False), (180, False)]:
        a = math.radians(-90 + angle)
        # 0.9 m from the centre: within 0.75 m of the footprint in each direction tested
        x, y = cx + 0.9 * math.cos(a), cy + 0.9 * math.sin(a)
        world.set_robot_pose((x, y, 90))
        near = world.holds("near(robot, platform_b)")
        assert world.holds("in_front_of(robot, platform_b)") == (expected and near), angle
    world.set_robot_pose((4.0, 1.9, 0))  # in front of daniele (heading 90), 0.9 m away
    assert world.holds("in_front_of(robot, daniele)")


def test_move_remove_and_errors(world):
    world.move("sd1", on="platform_a")
    assert world.holds("on(sd1, platform_a)")
    world.move("sd1", center=(2.0, 2.0))
    assert world.entity("sd1").on is None and world.entity("sd1").center == pytest.approx(
        (2.0, 2.0))
    world.move("sd1", held_by="robot")
    with pytest.raises(SimStateError):
        world.move("box_1", held_by="robot")
    with pytest.raises(SimStateError):
        world.move("platform_a", on="platform_b")
    with pytest.raises(SimStateError):
        world.move("box_1", in_="hammer1")  # a cycle
    with pytest.raises(UnknownNameError):
        world.move("sd9", on="platform_a")
    world.remove("box_1")
    assert not world.has("hammer1") and not world.has("box_1")
    with pytest.raises(ValueError):
        world.move("sd1", on="platform_a", in_="box_1")


def test_attention_changes_after_a_delay(world):
    world.set_attention("daniele", True, after=2.0)
    world.step(1.9)
    assert not world.people["daniele"].attention
    world.step(0.2)
    assert world.people["daniele"].attention


def test_people_walk_through_waypoints(world):
    world.walk_person("daniele", [(4.0, 2.0), (2.0, 2.0)], speed=0.5)
    world.step(2.0)
    p = world.people["daniele"].pose
    assert p[:2] == pytest.approx((4.0, 2.0), abs=0.02)
    world.step(10.0)
    p = world.people["daniele"].pose
    assert p[:2] == pytest.approx((2.0, 2.0), abs=1e-6) and p[2] == pytest.approx(180.0)


def test_occupancy_grid_is_ros_trinary():
    w = sandy_world(size=[9.0, 6.0])  # the outer wall closes [0, 8]: x > 8 is unknown
    world = World.from_dict(w, seed=0)
    g = world.occupancy_grid(0.05)
    assert set(np.unique(g.data)) <= {FREE, OCCUPIED, UNKNOWN}
    assert g.data[g.world_to_cell(4.0, 5.2)] == OCCUPIED  # platform_b
    assert g.data[g.world_to_cell(2.0, 2.0)] == FREE
    assert g.data[g.world_to_cell(8.6, 3.0)] == UNKNOWN
    assert g.data[g.world_to_cell(0.02, 3.0)] == OCCUPIED  # the wall


def test_ros_map_files_round_trip(tmp_path, world):
    g = world.occupancy_grid(0.1)
    yml, pgm = g.write_ros_map(tmp_path, "sandy")
    meta = yml.read_text()
    assert "image: sandy.pgm" in meta and "resolution: 0.1" in meta
    assert "origin: [0, 0, 0.0]" in meta and "mode: trinary" in meta
    raw = pgm.read_bytes()
    assert raw.startswith(b"P5\n")
    rows, cols = g.shape
    pixels = np.frombuffer(raw[-rows * cols:], dtype=np.uint8).reshape(rows, cols)
    assert (pixels[0] == g.data[-1]).all()  # first image row = top of the map
    back = OccupancyGrid.read_ros_map(yml)
    assert (back.data == g.data).all() and back.resolution == pytest.approx(0.1)


def test_reachable_pose_is_in_front_and_free(world):
    for name in ["platform_a", "platform_b", "platform_c", "sd1", "box_1", "daniele"]:
        pose = world.reachable_pose_near(name)
        assert pose is not None, name
        world_copy = World.from_dict(SANDY_WORLD, seed=3)
        world_copy.set_robot_pose(pose)
        assert world_copy.holds(f"near(robot, {name})"), name
        if name != "box_1":
            assert world_copy.holds(f"in_front_of(robot, {name})"), name
    pose = world.reachable_pose_near("kitchen")
    assert pose is not None and world.entity("kitchen").footprint.contains(Point(pose[:2]))
    assert world.reachable_pose_near("ghost") is None


def test_public_api_names():
    for name in sim2d.__all__:
        assert hasattr(sim2d, name), name


def test_move_to_chooses_the_relation(world):
    world.move_to("sd1", "box_1")
    assert world.holds("in(sd1, box_1)")
    world.move_to("sd1", "platform_a")
    assert world.holds("on(sd1, platform_a)")
    world.move_to("sd1", "daniele")
    assert world.holds("held_by(sd1, daniele)")
    world.move_to("sd1", [2.0, 2.0])
    assert world.entity("sd1").center == pytest.approx((2.0, 2.0))
    with pytest.raises(UnknownNameError):
        world.move_to("sd1", "nowhere")
