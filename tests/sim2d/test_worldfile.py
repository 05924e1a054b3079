"""The [world] table: validation with clear errors naming the field (scenario spec)."""

from __future__ import annotations

import pytest

import sim2d
from sim2d.errors import WorldFileError
from sim2d.worldfile import EntityKind, locate_field, parse_world

from .worlds import SANDY_TOML, SANDY_WORLD, sandy_world


def _fields(section: dict) -> list[str]:
    with pytest.raises(WorldFileError) as exc:
        parse_world(section)
    return [p.field for p in exc.value.problems]


def test_example_world_kinds_and_containers():
    spec = parse_world(SANDY_WORLD)
    kinds = {e.name: e.kind for e in spec.entities}
    assert kinds["platform_a"] == EntityKind.FURNITURE
    assert kinds["sd1"] == EntityKind.ITEM
    assert kinds["kitchen"] == EntityKind.AREA
    containers = {e.name for e in spec.entities if e.is_container}
    assert containers == {"box_1"}
    props = {e.name: dict(e.properties) for e in spec.entities}
    assert props["platform_a"] == {"color": "yellow"}


def test_every_problem_is_reported_with_its_field():
    bad = sandy_world(size=[-1, 6], sensors={"detection_rate": 1.5, "colour": 1})
    bad["entities"] = [
        {"name": "Platform", "class": "platform", "center": [1, 1], "size": [1, 1]},
        {"name": "x1", "center": [1, 1]},
        {"name": "x2", "class": "cup", "on": "nowhere"},
        {"name": "x3", "class": "cup", "center": [1, 1], "on": "x2"},
        {"name": "x4", "class": "cup", "held_by": "nobody"},
        {"name": "x5", "class": "cup", "center": [1, "a"]},
        {"name": "x6", "class": "cup"},
    ]
    fields = _fields(bad)
    for f in ["world.size", "world.sensors.detection_rate", "world.sensors.colour",
              "world.entities[0].name", "world.entities[1].class", "world.entities[2].on",
              "world.entities[3].on", "world.entities[4].held_by", "world.entities[5].center",
              "world.entities[6]"]:
        assert f in fields, f


def test_duplicate_names_and_cycles_and_two_held_objects():
    w = sandy_world()
    w["entities"] = [
        {"name": "a", "class": "cup", "on": "b"},
        {"name": "b", "class": "cup", "on": "a"},
        {"name": "c", "class": "cup", "held_by": "robot"},
        {"name": "d", "class": "cup", "held_by": "robot"},
        {"name": "daniele", "class": "cup", "center": [1, 1]},
    ]
    with pytest.raises(WorldFileError) as exc:
        parse_world(w)
    text = str(exc.value)
    assert "cycle" in text
    assert "already holds 'c'" in text
    assert "duplicate name 'daniele'" in text


def test_unknown_world_key_and_bad_polygon():
    w = sandy_world(colour="red")
    w["entities"] = [{"name": "r", "class": "room", "polygon": [[0, 0], [1, 1], [0, 1], [1, 0]]},
                     {"name": "hall", "class": "room", "center": [1, 1]}]
    fields = _fields(w)
    assert "world.colour" in fields
    assert "world.entities[0].polygon" in fields
    assert "world.entities[1].polygon" in fields  # a room needs an extent


def test_low_cost_sensor_figures_are_expressible():
    spec = parse_world(sandy_world(sensors={"detection_rate": 0.8, "false_alarm_rate": 0.13,
                                            "size_error": 0.25, "word_error_rate": 0.26}))
    s = spec.sensors
    assert (s.detection_rate, s.false_alarm_rate, s.size_error, s.word_error_rate) == (
        0.8, 0.13, 0.25, 0.26)


def test_load_world_reports_file_line_and_field(tmp_path):
    bad = SANDY_TOML.replace('on = "platform_a"', 'on = "platform_z"')
    path = tmp_path / "w.toml"
    path.write_text(bad)
    with pytest.raises(WorldFileError) as exc:
        sim2d.load_world(path)
    line = bad.splitlines().index('on = "platform_z"') + 1
    assert f"{path}:{line}: world.entities[1].on: unknown entity 'platform_z'" in str(exc.value)


def test_load_world_uses_the_file_seed_and_rejects_bad_toml(tmp_path):
    path = tmp_path / "w.toml"
    path.write_text(SANDY_TOML)
    world = sim2d.load_world(path)
    assert world.seed == 11
    assert world.holds("on(sd1, platform_a)")
    (tmp_path / "bad.toml").write_text("[world\nsize = 1")
    with pytest.raises(WorldFileError) as exc:
        sim2d.load_world(tmp_path / "bad.toml")
    assert str(tmp_path / "bad.toml") in str(exc.value)


def test_locate_field_finds_nested_keys():
    assert locate_field(SANDY_TOML, "world.robot.pose") == SANDY_TOML.splitlines().index(
        "pose = [4.0, 3.0, 0]") + 1
    lines = SANDY_TOML.splitlines()
    assert lines[locate_field(SANDY_TOML, "world.people[0]") - 1] == "[[world.people]]"
