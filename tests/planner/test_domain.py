"""planner.domain: the vocabulary and problems built from snapshots."""

from __future__ import annotations

import pytest

import planner
from planner import GoalError, SnapshotError, build_task
from planner.domain import ACTIONS, PREDICATES, relevant_objects
from tests.planner.examples import EXAMPLES, office


def test_the_vocabulary_is_the_scenario_spec_repertoire() -> None:
    shown = {spec.plan_name for spec in ACTIONS.values()}
    assert shown == {"goto", "search", "pick", "place", "take_out", "put_in", "handover",
                     "receive", "follow"}
    assert set(PREDICATES) == {"robot_at", "on", "in", "holding", "hand_empty", "held_by",
                               "maybe_on", "maybe_in", "person_at", "followed", "portable",
                               "can_contain"}
    for spec in ACTIONS.values():
        names = {name for name, _ in spec.parameters}
        for literal in (*spec.preconditions, *spec.add, *spec.delete):
            assert literal[0] in PREDICATES
            assert set(literal[1:]) <= names
            assert len(literal) - 1 == PREDICATES[literal[0]].arity


def test_objects_keep_their_real_class() -> None:
    task = build_task(EXAMPLES["fetch_unseen_screwdriver"].snapshot, [("holding", "sd1")])
    assert task.problem.object("sd1").type.name == "slotted_screwdriver"
    assert task.problem.object("sd1").type.father.name == "screwdriver"
    assert task.problem.object("daniele").type.name == "researcher"


def test_hand_empty_is_derived_unless_the_robot_holds_something() -> None:
    assert ("hand_empty",) in build_task(office(), [("robot_at", "start")]).initial_facts
    holding = build_task(office(("holding", "sd1")), [("robot_at", "start")])
    assert ("hand_empty",) not in holding.initial_facts


@pytest.mark.parametrize(
    ("facts", "message"),
    [
        ({("robot_at", "platform_a")}, "the robot is at 2 places"),
        ({("holding", "sd1"), ("holding", "cup_2")}, "one hand"),
        ({("holding", "sd1"), ("hand_empty",)}, "hand_empty contradicts holding"),
        ({("on", "sd1", "mars")}, "unknown object 'mars'"),
        ({("on", "cup_2", "sd1")}, "sd1 has class slotted_screwdriver, expected type place"),
        ({("on", "sd1")}, "on takes 2 argument"),
    ],
)
def test_bad_snapshot_facts_are_rejected(facts: set[tuple[str, ...]], message: str) -> None:
    with pytest.raises(SnapshotError, match=message):
        build_task(office(*facts), [("robot_at", "start")])


def test_facts_outside_the_domain_are_ignored_and_reported() -> None:
    task = build_task(office(("color", "platform_a", "yellow")), [("robot_at", "start")])
    assert task.ignored_facts == (("color", "platform_a", "yellow"),)
    result = planner.solve(office(("color", "platform_a", "yellow")), [("robot_at", "start")],
                           engine="pyperplan")
    assert any("ignored 1 fact(s)" in note and "color" in note for note in result.notes)


@pytest.mark.parametrize(
    ("goals", "message"),
    [
        ([], "no goal given"),
        (("held_by", "sd1", "daniele"), "a list of facts"),
        ([("held_by", "sd1")], "held_by takes 2 argument"),
        ([("held_by", "sd1", "nobody")], "unknown object 'nobody'"),
        (["held_by(sd1 daniele)"], "goal"),
        ([("on",)], "on takes 2"),
        ([42], "is not a fact"),
    ],
)
def test_bad_goals_are_goal_errors(goals: object, message: str) -> None:
    with pytest.raises(GoalError, match=message):
        build_task(office(), goals)  # type: ignore[arg-type]


def test_unsupported_goal_predicates_are_kept_apart() -> None:
    task = build_task(office(), [("robot_at", "platform_a"), ("near", "x")])
    assert task.unsupported_goals == (("near", "x"),)
    assert task.supported_goals == (("robot_at", "platform_a"),)


def test_relevance_keeps_goal_objects_their_places_and_the_robot() -> None:
    facts = [("robot_at", "start"), ("maybe_on", "sd1", "platform_a"),
             ("on", "cup_2", "platform_b"), ("on", "box_1", "platform_c")]
    assert relevant_objects(facts, [("held_by", "sd1", "daniele")]) == {
        "sd1", "daniele", "platform_a", "start"}
    assert relevant_objects(facts, [("in", "cup_2", "box_1")]) == {
        "cup_2", "box_1", "platform_b", "platform_c", "start"}
    assert "cup_2" in relevant_objects([*facts, ("holding", "cup_2")], [("robot_at", "start")])


def test_pruned_task_leaves_out_irrelevant_objects_and_facts() -> None:
    snapshot = EXAMPLES["fetch_unseen_screwdriver"].snapshot
    task = build_task(snapshot, [("held_by", "sd1", "daniele")], prune=True)
    assert set(task.objects) == {"sd1", "daniele", "platform_a", "start"}
    assert set(task.left_out) == set(snapshot.objects) - set(task.objects)
    assert all(set(f[1:]) <= set(task.objects) for f in task.initial_facts)
    with pytest.raises(SnapshotError):  # the whole snapshot is checked even when pruned
        build_task(office(("on", "cup_2", "mars")), [("robot_at", "start")], prune=True)


def test_pruning_keeps_the_shortest_plan_length() -> None:
    for example in EXAMPLES.values():
        if example.natural is None and example.length is None:
            continue
        whole = planner.solve(example.snapshot, example.goals, engine="pyperplan", prune=False)
        pruned = planner.solve(example.snapshot, example.goals, engine="pyperplan")
        assert len(whole.actions) == len(pruned.actions) == example.optimal_length, example.name
