"""Planning for Sandy: PDDL problems from a KB snapshot, solved with unified-planning.

Thesis 6.2.2 (online use of semantic knowledge in robot behaviour): the semantic map's
classes and instances become a PDDL problem over the robot's repertoire (goto, search, pick,
place, take_out, put_in, handover, receive, follow), solved by Fast Downward (or pyperplan),
validated, and handed on as ``(name, args)`` steps to the Petri Net Plans of
:mod:`planner.pnp` (thesis 2.3).

>>> format_action(("goto", ("platform_a",)))
'goto(platform_a)'
"""

from planner.domain import ACTIONS, PREDICATES, ActionSpec, PlanningTask, PredicateSpec, build_task
from planner.errors import (
    ActionSyntaxError,
    GoalError,
    PlanningError,
    PlanningValueError,
    SnapshotError,
    UnknownEngineError,
)
from planner.notation import format_action, format_fact, parse_action, parse_fact
from planner.pddl_io import parse_plan, pddl_texts, read_pddl, read_plan, write_pddl
from planner.snapshot import PLANNER_ROOTS, ROOT_TYPES, Snapshot
from planner.solve import (
    DEFAULT_ENGINE,
    ENGINES,
    EngineSpec,
    PlanResult,
    PlanStatus,
    available_engines,
    check_actions,
    pddl_steps,
    plan_from_actions,
    solve,
    validate_plan,
)
from planner.validate import validate_steps

__all__ = [
    "ACTIONS",
    "DEFAULT_ENGINE",
    "ENGINES",
    "PLANNER_ROOTS",
    "PREDICATES",
    "ROOT_TYPES",
    "ActionSpec",
    "ActionSyntaxError",
    "EngineSpec",
    "GoalError",
    "PlanResult",
    "PlanStatus",
    "PlanningError",
    "PlanningTask",
    "PlanningValueError",
    "PredicateSpec",
    "Snapshot",
    "SnapshotError",
    "UnknownEngineError",
    "available_engines",
    "build_task",
    "check_actions",
    "format_action",
    "format_fact",
    "parse_action",
    "parse_fact",
    "parse_plan",
    "pddl_steps",
    "pddl_texts",
    "plan_from_actions",
    "read_pddl",
    "read_plan",
    "solve",
    "validate_plan",
    "validate_steps",
    "write_pddl",
]
