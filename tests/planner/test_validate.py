"""planner.validate: the in-process plan validator gives unified-planning's verdicts."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

import planner
from planner.domain import ACTIONS
from planner.validate import validate_steps
from tests.planner.examples import SOLVABLE, office
from tests.planner.test_solve import random_tasks


@st.composite
def tasks_with_steps(draw: st.DrawFn) -> tuple[planner.PlanningTask, list]:
    """A random office task and 0-5 random, well-typed PDDL steps over its objects."""
    snapshot, goals = draw(random_tasks())
    task = planner.build_task(snapshot, goals)
    steps = []
    for _ in range(draw(st.integers(0, 5))):
        spec = ACTIONS[draw(st.sampled_from(sorted(ACTIONS)))]
        args = []
        for _, expected in spec.parameters:
            fitting = sorted(o for o in task.objects if snapshot.is_a(o, expected))
            args.append(draw(st.sampled_from(fitting)))
        steps.append((spec.name, tuple(args)))
    return task, steps


@settings(max_examples=150, derandomize=True, deadline=None)
@given(tasks_with_steps())
def test_verdicts_agree_with_unified_planning_on_random_plans(
    case: tuple[planner.PlanningTask, list],
) -> None:
    task, steps = case
    ours = validate_steps(task, steps)
    theirs = planner.validate_plan(task, task.up_plan(steps))
    assert (ours is None) == (theirs is None), (steps, ours, theirs)


def test_the_known_plans_of_the_examples_are_valid_and_their_prefixes_are_not() -> None:
    for example in SOLVABLE:
        task = planner.build_task(example.snapshot, example.goals)
        steps = planner.pddl_steps(task, example.valid_plan)
        assert validate_steps(task, steps) is None, example.name
        if steps:  # an empty plan has no shorter prefix
            assert validate_steps(task, steps[:-1]) is not None, example.name


def test_the_reason_names_the_failing_step_and_fact() -> None:
    task = planner.build_task(office(("on", "sd1", "platform_a")), [("holding", "sd1")])
    reason = validate_steps(task, [("pick", ("sd1", "platform_a"))])
    assert reason == "step 1, pick(sd1, platform_a): robot_at(platform_a) does not hold"
    unreached = validate_steps(task, [("goto", ("start", "platform_a"))])
    assert unreached == "the goal holding(sd1) does not hold at the end"


def test_ill_typed_and_unknown_arguments_are_invalid() -> None:
    task = planner.build_task(office(("on", "sd1", "platform_a")), [("holding", "sd1")])
    wrong = validate_steps(task, [("pick", ("sd1", "sd1"))])  # sd1 is no support
    assert wrong is not None and "sd1 has class slotted_screwdriver, expected type place" in wrong
    assert "unknown object 'mars'" in (validate_steps(task, [("goto", ("start", "mars"))]) or "")
    assert "is not an action" in (validate_steps(task, [("teleport", ("mars",))]) or "")
