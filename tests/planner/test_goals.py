"""planner.goals_for: goal facts from grounded commands."""

from __future__ import annotations

import pytest

from planner import GoalError, PlanStatus, goals_for, solve
from tests.planner.examples import EXAMPLES, office


@pytest.mark.parametrize(
    ("frame", "roles", "speaker", "goals"),
    [
        ("Bringing", {"Theme": "sd1", "Beneficiary": "daniele"}, None,
         [("held_by", "sd1", "daniele")]),
        ("bringing", {"Theme": "sd1"}, "daniele", [("held_by", "sd1", "daniele")]),
        ("Bringing", {"Theme": "sd1", "Goal": "platform_b"}, "daniele",
         [("on", "sd1", "platform_b")]),
        ("Motion", {"Goal": "platform_a"}, None, [("robot_at", "platform_a")]),
        ("Taking", {"Theme": "cup_2", "Source": "platform_a"}, None, [("holding", "cup_2")]),
        ("Placing", {"Theme": "sd1", "Goal": "box_1"}, None, [("in", "sd1", "box_1")]),
        ("Placing", {"Theme": "sd1", "Goal": "platform_c"}, None, [("on", "sd1", "platform_c")]),
        ("Locating/Searching", {"Theme": "sd1", "Ground": "platform_a"}, None,
         [("on", "sd1", "platform_a")]),
        ("Following", {}, "daniele", [("followed", "daniele")]),
    ],
)
def test_frames_become_goal_facts(frame: str, roles: dict[str, str], speaker: str | None,
                                  goals: list[tuple[str, ...]]) -> None:
    assert goals_for(frame, roles, office(), speaker=speaker) == goals


def test_a_bringing_command_plans_the_thesis_fetch() -> None:
    example = EXAMPLES["fetch_unseen_screwdriver"]
    goals = goals_for("Bringing", {"Theme": "sd1"}, example.snapshot, speaker="daniele")
    assert tuple(solve(example.snapshot, goals, engine="pyperplan").steps) == example.natural


def test_searching_without_a_place_is_unsupported_by_the_planner() -> None:
    goals = goals_for("Searching", {"Theme": "sd1"}, office())
    assert solve(office(), goals, engine="pyperplan").status is PlanStatus.UNSUPPORTED


@pytest.mark.parametrize(("frame", "roles"), [("Dancing", {}), ("Motion", {}),
                                              ("Bringing", {"Theme": "sd1"}),
                                              ("Placing", {"Theme": "sd1"})])
def test_unknown_frames_and_missing_roles_are_goal_errors(frame: str,
                                                          roles: dict[str, str]) -> None:
    with pytest.raises(GoalError):
        goals_for(frame, roles, office())
