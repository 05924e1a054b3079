"""Errors of the planner package (thesis 2.3, 6.2.2).

Expected outcomes of planning -- no plan, timeout, an unsupported goal -- are *values*
(:class:`planner.PlanStatus`), never exceptions. The exceptions below are for bad input:
a snapshot, goal, action text or engine name the caller got wrong. Each subclass also
inherits the fitting built-in, so ``except ValueError`` keeps working for callers that do
not know this package.
"""

from __future__ import annotations

__all__ = [
    "ActionSyntaxError",
    "GoalError",
    "PlanningError",
    "PlanningValueError",
    "SnapshotError",
    "UnknownEngineError",
]


class PlanningError(Exception):
    """Base of every error raised by :mod:`planner` (thesis 6.2.2, planning from the KB)."""


class PlanningValueError(PlanningError, ValueError):
    """Bad input given to the planner: the message says what was wrong and what was expected."""


class SnapshotError(PlanningValueError):
    """A :class:`planner.Snapshot` that cannot become a planning problem (unknown class,
    cyclic hierarchy, fact about an unknown object, ill-typed fact, ...)."""


class GoalError(PlanningValueError):
    """A goal fact that names an unknown object, has the wrong arity or ill-typed arguments."""


class ActionSyntaxError(PlanningValueError):
    """Text that is not an action or fact in the notation ``name(arg, ...)``."""


class UnknownEngineError(PlanningValueError, LookupError):
    """An engine name that is not registered in :data:`planner.ENGINES`."""
