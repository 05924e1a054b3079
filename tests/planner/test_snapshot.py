"""planner.Snapshot: the class hierarchy, name checks, plain-data round trip."""

from __future__ import annotations

import pytest

from planner import Snapshot, SnapshotError
from tests.planner.examples import EXAMPLES


def test_every_class_reaches_its_planner_root() -> None:
    snapshot = EXAMPLES["fetch_unseen_screwdriver"].snapshot
    assert snapshot.ancestry("slotted_screwdriver") == (
        "slotted_screwdriver", "screwdriver", "tool", "item", "thing")
    assert snapshot.root_of("sd1") == "item"
    assert snapshot.root_of("box_1") == "container"
    assert snapshot.root_of("daniele") == "person"
    assert snapshot.root_of("platform_a") == "place"
    assert snapshot.is_a("daniele", "place") and snapshot.is_a("box_1", "place")
    assert not snapshot.is_a("sd1", "place")


@pytest.mark.parametrize(
    ("types", "objects", "message"),
    [
        ({"a": "b", "b": "a"}, {}, "cycle: a -> b -> a"),
        ({"tool": "gadget"}, {}, "'gadget' is not in snapshot.types"),
        ({}, {"sd1": "screwdriver"}, "sd1: class 'screwdriver' is not in snapshot.types"),
        ({"thing": "place"}, {}, "reserved"),
        ({"container": "item"}, {}, "contradicts the planner root type container"),
        ({"Tool": "item"}, {}, "'Tool' is not a class name"),
        ({}, {"Sd 1": "item"}, "'Sd 1' is not a name"),
        ({}, {"x": "thing"}, "reserved class"),
    ],
)
def test_bad_hierarchies_and_names_are_rejected(types: dict[str, str], objects: dict[str, str],
                                                message: str) -> None:
    with pytest.raises(SnapshotError, match=message) as info:
        Snapshot(types, objects, set()).check()
    assert isinstance(info.value, ValueError)


def test_roots_may_be_declared_with_their_own_parents() -> None:
    Snapshot({"container": "place", "person": "place", "place": "thing"}, {}, set()).check()


def test_malformed_facts_are_rejected() -> None:
    with pytest.raises(SnapshotError, match="not a tuple of names"):
        Snapshot({}, {"a": "place"}, {("robot_at", "A")}).check()


def test_plain_data_round_trip() -> None:
    snapshot = EXAMPLES["fetch_unseen_screwdriver"].snapshot
    data = snapshot.to_dict()
    assert "maybe_on(sd1, platform_a)" in data["facts"]
    assert Snapshot.from_dict(data) == snapshot
    listed = dict(data, facts=[["robot_at", "start"]])
    assert Snapshot.from_dict(listed).facts == {("robot_at", "start")}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ([], "must be a mapping"),
        ({"types": {}, "things": {}}, "unknown field"),
        ({"types": {"a": 1}}, "snapshot.types must map names to names"),
        ({"facts": "on(a, b)"}, "snapshot.facts must be a list"),
        ({"facts": ["on(a b)"]}, "snapshot.facts"),
        ({"facts": [42]}, "neither"),
    ],
)
def test_from_dict_names_the_bad_field(data: object, message: str) -> None:
    with pytest.raises(SnapshotError, match=message):
        Snapshot.from_dict(data)  # type: ignore[arg-type]
