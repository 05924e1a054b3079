"""planner.pddl_io: golden files, re-parsing with UP's PDDLReader, names mapped back."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest

import planner
from planner import PlanStatus, Snapshot, read_pddl, solve, write_pddl
from planner.domain import ACTIONS, PREDICATES
from tests.planner.examples import EXAMPLES, SOLVABLE

GOLDEN = Path(__file__).parent / "golden"
golden_script = importlib.import_module("tests.planner.golden.regenerate")


def _reread(snapshot: Snapshot, goals: list[tuple[str, ...]], folder: Path) -> object:
    domain, problem = write_pddl(snapshot, goals, folder)
    return read_pddl(domain, problem)


def _true_facts(problem: object) -> set[tuple[str, ...]]:
    facts = set()
    for fluent, value in problem.initial_values.items():  # type: ignore[attr-defined]
        if value.bool_constant_value():
            facts.add((fluent.fluent().name, *(str(a.object().name) for a in fluent.args)))
    return facts


def _goal_facts(problem: object) -> set[tuple[str, ...]]:
    facts = set()
    for goal in problem.goals:  # type: ignore[attr-defined]
        for atom in goal.args if goal.is_and() else [goal]:
            facts.add((atom.fluent().name, *(str(a.object().name) for a in atom.args)))
    return facts


def test_written_files_equal_the_golden_files(tmp_path: Path) -> None:
    example = EXAMPLES[golden_script.GOLDEN_EXAMPLE]
    domain, problem = write_pddl(example.snapshot, example.goals, tmp_path)
    assert (domain.name, problem.name) == ("domain.pddl", "problem.pddl")
    assert domain.read_text() == (GOLDEN / "domain.pddl").read_text()
    assert problem.read_text() == (GOLDEN / "problem.pddl").read_text()


def test_golden_files_parse_back_to_the_snapshot() -> None:
    example = EXAMPLES[golden_script.GOLDEN_EXAMPLE]
    problem = read_pddl(GOLDEN / "domain.pddl", GOLDEN / "problem.pddl")
    objects = {o.name: o.type.name for o in problem.all_objects}
    assert objects == example.snapshot.objects
    assert {a.name for a in problem.actions} == set(ACTIONS)
    assert {f.name for f in problem.fluents} == set(PREDICATES)
    expected = {f for f in example.snapshot.facts if f[0] in PREDICATES} | {("hand_empty",)}
    snap = example.snapshot  # capabilities derived from the root types
    expected |= {("portable", o) for o in snap.objects if snap.root_of(o) == "item"}
    expected |= {("can_contain", o) for o in snap.objects if snap.root_of(o) == "container"}
    assert ("portable", "sd1") in expected and ("can_contain", "box_1") in expected
    assert _true_facts(problem) == expected
    assert _goal_facts(problem) == set(example.goals)
    hierarchy = {t.name: t.father.name for t in problem.user_types if t.father is not None}
    for cls, parent in example.snapshot.types.items():
        assert hierarchy[cls] == parent


def test_the_natural_plan_validates_on_the_reparsed_problem() -> None:
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator

    problem = read_pddl(GOLDEN / "domain.pddl", GOLDEN / "problem.pddl")
    steps = [("goto", "start", "platform_a"), ("search", "sd1", "platform_a"),
             ("pick", "sd1", "platform_a"), ("goto", "platform_a", "daniele"),
             ("handover", "sd1", "daniele")]
    plan = SequentialPlan([
        ActionInstance(problem.action(name), tuple(problem.object(a) for a in args))
        for name, *args in steps
    ])
    with PlanValidator(name="sequential_plan_validator") as validator:
        assert validator.validate(problem, plan).status == ValidationResultStatus.VALID
    broken = SequentialPlan(plan.actions[:2] + plan.actions[3:])
    with PlanValidator(name="sequential_plan_validator") as validator:
        assert validator.validate(problem, broken).status == ValidationResultStatus.INVALID


@pytest.mark.parametrize("example", SOLVABLE, ids=lambda e: e.name)
def test_every_example_round_trips_through_pddl(example: object, tmp_path: Path) -> None:
    snapshot, goals = example.snapshot, list(example.goals)  # type: ignore[attr-defined]
    problem = _reread(snapshot, goals, tmp_path)
    objects = {o.name: o.type.name for o in problem.all_objects}  # type: ignore[attr-defined]
    assert objects == snapshot.objects
    task = planner.build_task(snapshot, goals)
    assert _true_facts(problem) == set(task.initial_facts)
    assert _goal_facts(problem) == set(goals)


def test_names_with_digits_underscores_and_shared_with_types_round_trip(tmp_path: Path) -> None:
    types = {"platform": "place", "object": "item", "goto_bot": "item", "box": "container"}
    objects = {
        "start": "place", "platform_2b": "platform", "place": "platform", "goto": "object",
        "item_10_x": "goto_bot", "box": "box", "person": "person", "on": "object",
    }
    facts = {("robot_at", "start"), ("on", "goto", "place"), ("on", "item_10_x", "platform_2b"),
             ("on", "on", "box")}
    goals = [("in", "goto", "box"), ("held_by", "item_10_x", "person"), ("on", "on", "place")]
    snapshot = Snapshot(types, objects, facts)
    problem = _reread(snapshot, goals, tmp_path)
    objects_read = {o.name: o.type.name for o in problem.all_objects}  # type: ignore[attr-defined]
    objects_read["on"] = objects_read.pop("on_1")
    assert objects_read == {**objects, "goto": "object_1", "on": "object_1"}
    text = (tmp_path / "problem.pddl").read_text()
    assert "object_1 is object" in text and "on_1 is on" in text
    for engine in planner.available_engines():
        result = solve(snapshot, goals, engine=engine)
        assert result.status is PlanStatus.SOLVED, (engine, result.reason)
        assert ("put_in", ("goto", "box")) in result.actions
        assert ("handover", ("item_10_x", "person")) in result.actions
        assert ("place", ("on", "place")) in result.actions
        assert planner.check_actions(snapshot, goals, result.actions) is None


def test_unsupported_goal_cannot_be_written(tmp_path: Path) -> None:
    with pytest.raises(planner.GoalError, match="not expressible"):
        write_pddl(EXAMPLES["go_to_platform"].snapshot, [("near", "start")], tmp_path)


def test_irrelevant_facts_are_listed_as_comments(tmp_path: Path) -> None:
    example = EXAMPLES["fetch_after_failed_search"]
    _, problem = write_pddl(example.snapshot, example.goals, tmp_path)
    text = problem.read_text()
    assert ";   usually_stores(platform_a, tool)" in text
    assert "(usually_stores" not in text


def test_read_plan_maps_names_back_and_rejects_foreign_steps() -> None:
    example = EXAMPLES["fetch_known_screwdriver"]
    task = planner.build_task(example.snapshot, example.goals)
    plan = planner.read_plan("(goto start platform_b) ; comment\n(PICK SD1 PLATFORM_B)\n", task)
    assert [a.action.name for a in plan.actions] == ["goto", "pick"]
    for bad, message in [("(fly start)", "not an action"), ("(goto start mars)", "unknown object"),
                         ("goto start platform_b", "not a step")]:
        with pytest.raises(planner.PlanningError, match=message):
            planner.read_plan(bad, task)
