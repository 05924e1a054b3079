"""Plan validation under the domain's STRIPS semantics, without building a UP problem.

Every plan :func:`planner.solve` returns is checked here: each step must be an operator of
:data:`planner.ACTIONS` applied to objects of the task with the parameter types, its
preconditions must hold in the state the earlier steps left, and the goals must hold at the
end (deletes before adds, as in PDDL). The verdicts are those of unified-planning's
sequential plan validator (:func:`planner.validate_plan`), which the tests check on random
plans; this one takes microseconds and needs no unified-planning import.

>>> from planner.domain import build_task
>>> from planner.snapshot import Snapshot
>>> snap = Snapshot({"platform": "place"}, {"start": "place", "a": "platform"},
...                 {("robot_at", "start")})
>>> task = build_task(snap, [("robot_at", "a")])
>>> validate_steps(task, [("goto", ("start", "a"))]) is None
True
>>> validate_steps(task, [("goto", ("a", "start"))])
'step 1, goto(start): robot_at(a) does not hold'
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from planner.domain import ACTIONS
from planner.notation import format_action, format_fact

if TYPE_CHECKING:
    from planner.domain import PlanningTask

__all__ = ["Step", "validate_steps"]

Step = tuple[str, tuple[str, ...]]
"""A PDDL-level step: operator name and arguments (``goto`` with ``from`` and ``to``)."""


def _shown(step: Step) -> str:
    """A step as plans show it: ``goto(to)``, ``search(o, p)`` for ``search_in``."""
    spec = ACTIONS[step[0]]
    bound = dict(zip((name for name, _ in spec.parameters), step[1]))
    return format_action((spec.plan_name, tuple(bound[n] for n in spec.plan_parameters)))


def validate_steps(task: PlanningTask, steps: Sequence[Step]) -> str | None:
    """``None`` when ``steps`` is a valid plan for ``task``, else why it is not (the first
    step that fails, or the goals left unreached)."""
    state = set(task.initial_facts)
    for number, (name, args) in enumerate(steps, start=1):
        spec = ACTIONS.get(name)
        if spec is None or len(args) != len(spec.parameters):
            return f"step {number}: {format_action((name, tuple(args)))} is not an action"
        for arg, (_, expected) in zip(args, spec.parameters):
            if arg not in task.objects:
                return f"step {number}: unknown object {arg!r}"
            if not task.snapshot.is_a(arg, expected):
                return (f"step {number}, {_shown((name, args))}: {arg} has class "
                        f"{task.objects[arg]}, expected type {expected}")
        binding = dict(zip((parameter for parameter, _ in spec.parameters), args))

        def ground(literal: tuple[str, ...], binding: dict[str, str] = binding) -> tuple[str, ...]:
            return (literal[0], *(binding[parameter] for parameter in literal[1:]))

        missing = [ground(lit) for lit in spec.preconditions if ground(lit) not in state]
        if missing:
            return (f"step {number}, {_shown((name, args))}: "
                    f"{', '.join(map(format_fact, missing))} does not hold")
        state.difference_update(ground(lit) for lit in spec.delete)
        state.update(ground(lit) for lit in spec.add)
    unreached = [goal for goal in task.supported_goals if goal not in state]
    if unreached:
        return f"the goal {', '.join(map(format_fact, unreached))} does not hold at the end"
    return None
