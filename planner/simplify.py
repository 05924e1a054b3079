"""Greedy action elimination: drop plan steps that the goal does not need.

Satisficing planners (Fast Downward's lama-first, pyperplan's greedy search) may return
plans with detours, e.g. ``goto(daniele), goto(platform_a), ...``. A step is redundant when
the plan without it -- and without the later steps that then lose their preconditions --
still reaches the goal (Nakhost & Mueller 2010, "Action elimination and plan
neighborhood graph search"). Removing redundant steps keeps the plans the robot executes
natural (thesis 6.2.2: the plan is compiled to a Petri Net Plan and executed step by step).

``goto`` leaves from wherever the robot is, so its hidden ``from`` argument is re-bound
while simulating. The result is validated again by the caller with UP's validator.

>>> facts = {("robot_at", "start"), ("on", "sd1", "a"), ("portable", "sd1"), ("hand_empty",)}
>>> plan = [("goto", ("start", "b")), ("goto", ("b", "a")), ("pick", ("sd1", "a"))]
>>> eliminate_redundant_steps(facts, [("holding", "sd1")], plan)
[('goto', ('start', 'a')), ('pick', ('sd1', 'a'))]
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from planner.domain import ACTIONS

__all__ = ["eliminate_redundant_steps", "simulate"]

Step = tuple[str, tuple[str, ...]]
"""A PDDL-level step: operator name and its arguments (``goto`` with ``from`` and ``to``)."""


def _bind(step: Step, state: set[tuple[str, ...]]) -> Step:
    name, args = step
    if name == "goto":
        here = next((fact[1] for fact in state if fact[0] == "robot_at"), args[0])
        return name, (here, args[1])
    return step


def _apply(step: Step, state: set[tuple[str, ...]]) -> bool:
    """Apply ``step`` to ``state`` in place if its preconditions hold; report whether."""
    spec = ACTIONS[step[0]]
    binding = dict(zip((name for name, _ in spec.parameters), step[1]))

    def ground(literal: tuple[str, ...]) -> tuple[str, ...]:
        return (literal[0], *(binding[name] for name in literal[1:]))

    if not all(ground(lit) in state for lit in spec.preconditions):
        return False
    state.difference_update(ground(lit) for lit in spec.delete)
    state.update(ground(lit) for lit in spec.add)
    return True


def simulate(
    facts: Iterable[tuple[str, ...]], steps: Sequence[Step], *, skip_inapplicable: bool = False
) -> tuple[set[tuple[str, ...]], list[Step]] | None:
    """Run ``steps`` from ``facts`` (STRIPS semantics, ``goto`` re-bound to the robot's
    place). Returns the final state and the steps that ran, or ``None`` when a step is not
    applicable (unless ``skip_inapplicable``, which leaves such steps out)."""
    state = set(facts)
    ran: list[Step] = []
    for step in steps:
        bound = _bind(step, state)
        if _apply(bound, state):
            ran.append(bound)
        elif not skip_inapplicable:
            return None
    return state, ran


def eliminate_redundant_steps(
    facts: Iterable[tuple[str, ...]], goals: Sequence[tuple[str, ...]], steps: Sequence[Step]
) -> list[Step]:
    """The plan with redundant steps removed (greedy action elimination).

    If the input does not itself reach the goals, it is returned unchanged.
    """
    initial = frozenset(facts)
    current = list(steps)
    outcome = simulate(initial, current)
    if outcome is None or not all(goal in outcome[0] for goal in goals):
        return current
    current = outcome[1]
    index = 0
    while index < len(current):
        candidate = current[:index] + current[index + 1 :]
        state, ran = simulate(initial, candidate, skip_inapplicable=True)  # type: ignore[misc]
        if all(goal in state for goal in goals):
            current = ran
        else:
            index += 1
    return current
