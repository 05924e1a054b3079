"""The agent's goal facts from grounded commands (thesis 6.2.2): one grounded frame, one goal."""

from __future__ import annotations

import pytest

from kbengine.agent.goals import frame_goals
from planner import solve
from tests.planner.examples import EXAMPLES, office


def _goals(frame: str, roles: dict[str, str], speaker: str | None, snapshot=None) -> list:
    snap = snapshot or office()
    return frame_goals(frame, roles, speaker, is_area=lambda n: False,
                       is_container=lambda n: n in snap.objects and snap.is_a(n, "container"),
                       is_person=lambda n: n in snap.objects and snap.is_a(n, "person"))


@pytest.mark.parametrize(
    ("frame", "roles", "speaker", "goals"),
    [
        ("Bringing", {"Theme": "sd1", "Beneficiary": "daniele"}, None,
         [("held_by", "sd1", "daniele")]),
        ("Bringing", {"Theme": "sd1"}, "daniele", [("held_by", "sd1", "daniele")]),
        ("Bringing", {"Theme": "sd1", "Goal": "platform_b"}, "daniele",
         [("on", "sd1", "platform_b")]),
        ("Motion", {"Goal": "platform_a"}, None, [("robot_at", "platform_a")]),
        ("Taking", {"Theme": "cup_2", "Source": "platform_a"}, None, [("holding", "cup_2")]),
        ("Placing", {"Theme": "sd1", "Goal": "box_1"}, None, [("in", "sd1", "box_1")]),
        ("Placing", {"Theme": "sd1", "Goal": "platform_c"}, None, [("on", "sd1", "platform_c")]),
        ("Cotheme", {}, "daniele", [("followed", "daniele")]),
        ("Locating", {"Sought_entity": "sd1", "Ground": "platform_a"}, None,
         [("robot_at", "platform_a")]),
        ("Locating", {"Sought_entity": "sd1"}, None, [("holding", "sd1")]),
    ],
)
def test_frames_become_goal_facts(frame: str, roles: dict[str, str], speaker: str | None,
                                  goals: list[tuple[str, ...]]) -> None:
    assert _goals(frame, roles, speaker) == goals


def test_a_bringing_command_plans_the_thesis_fetch() -> None:
    example = EXAMPLES["fetch_unseen_screwdriver"]
    goals = _goals("Bringing", {"Theme": "sd1"}, "daniele", example.snapshot)
    assert tuple(solve(example.snapshot, goals, engine="pyperplan").steps) == example.natural


@pytest.mark.parametrize(("frame", "roles"), [("Dancing", {}), ("Motion", {}),
                                              ("Bringing", {"Theme": "sd1"}),
                                              ("Placing", {"Theme": "sd1"})])
def test_unknown_frames_and_missing_roles_have_no_goal(frame: str, roles: dict[str, str]) -> None:
    assert _goals(frame, roles, None) == []
