"""Capabilities, not one PDDL type, decide what the robot may do with a thing (issue 13).

A box is a portable container: it can be carried *and* things can be put into it; furniture
located in a room (``in(shelf_1, lab)``) is a fact the domain understands.
"""

from __future__ import annotations

import planner
from planner import PlanStatus, Snapshot, solve

TYPES = {"table": "place", "room": "place", "shelf": "place", "box": "item",
         "mug": "item", "researcher": "person"}
OBJECTS = {"start": "room", "lab": "room", "desk_1": "table", "shelf_1": "shelf",
           "box_1": "box", "mug_1": "mug", "ada": "researcher"}


def _snapshot(*facts: tuple[str, ...]) -> Snapshot:
    return Snapshot(types=dict(TYPES), objects=dict(OBJECTS),
                    facts={("robot_at", "start"), *facts})


def test_a_box_is_carried_and_filled() -> None:
    snap = _snapshot(("on", "box_1", "desk_1"), ("on", "mug_1", "shelf_1"),
                     ("can_contain", "box_1"))
    carried = solve(snap, [("on", "box_1", "shelf_1")], timeout=20.0)
    assert carried.status is PlanStatus.SOLVED
    assert [planner.format_action(a) for a in carried.actions][:2] == ["goto(desk_1)", "pick(box_1, desk_1)"]
    filled = solve(snap, [("in", "mug_1", "box_1")], timeout=20.0)
    assert filled.status is PlanStatus.SOLVED
    assert "put_in(mug_1, box_1)" in [planner.format_action(a) for a in filled.actions]


def test_without_the_capability_nothing_goes_in_and_furniture_is_not_picked() -> None:
    snap = _snapshot(("on", "box_1", "desk_1"), ("on", "mug_1", "shelf_1"))
    assert solve(snap, [("in", "mug_1", "box_1")], timeout=20.0).status is not PlanStatus.SOLVED
    assert solve(snap, [("holding", "desk_1")], timeout=20.0).status is not PlanStatus.SOLVED


def test_furniture_in_a_room_is_a_location_fact() -> None:
    snap = _snapshot(("in", "shelf_1", "lab"), ("on", "mug_1", "shelf_1"))
    result = solve(snap, [("held_by", "mug_1", "ada")], timeout=20.0)
    assert result.status is PlanStatus.SOLVED
    assert [planner.format_action(a) for a in result.actions] == ["goto(shelf_1)", "pick(mug_1, shelf_1)",
                                                "goto(ada)", "handover(mug_1, ada)"]
