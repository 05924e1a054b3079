"""planner.simplify: greedy action elimination."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from planner.simplify import eliminate_redundant_steps, simulate

START = {("robot_at", "start"), ("on", "sd1", "a"), ("portable", "sd1"), ("hand_empty",)}


def test_detours_are_removed_and_goto_rebound() -> None:
    plan = [("goto", ("start", "b")), ("goto", ("b", "a")), ("pick", ("sd1", "a")),
            ("goto", ("a", "c")), ("goto", ("c", "d"))]
    assert eliminate_redundant_steps(START, [("holding", "sd1")], plan) == [
        ("goto", ("start", "a")), ("pick", ("sd1", "a"))]


def test_a_pick_and_place_back_pair_is_removed() -> None:
    plan = [("goto", ("start", "a")), ("pick", ("sd1", "a")), ("place", ("sd1", "a"))]
    assert eliminate_redundant_steps(START, [("robot_at", "a")], plan) == [
        ("goto", ("start", "a"))]


def test_needed_steps_are_kept() -> None:
    plan = [("goto", ("start", "a")), ("pick", ("sd1", "a")), ("goto", ("a", "b")),
            ("place", ("sd1", "b"))]
    assert eliminate_redundant_steps(START, [("on", "sd1", "b")], plan) == plan


def test_a_plan_that_fails_is_returned_unchanged() -> None:
    plan = [("pick", ("sd1", "a"))]
    assert eliminate_redundant_steps(START, [("holding", "sd1")], plan) == plan
    assert simulate(START, plan) is None


@settings(max_examples=40, derandomize=True)
@given(st.lists(st.sampled_from(["a", "b", "c", "start"]), min_size=1, max_size=8))
def test_random_tours_shrink_to_one_goto(tour: list[str]) -> None:
    plan, here = [], "start"
    for place in tour:
        plan.append(("goto", (here, place)))
        here = place
    goal = [("robot_at", tour[-1])]
    shorter = eliminate_redundant_steps(START, goal, plan)
    expected = [] if tour[-1] == "start" else [("goto", ("start", tour[-1]))]
    assert shorter == expected
