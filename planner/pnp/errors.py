"""Errors of :mod:`planner.pnp`: one base, subclasses that also inherit the fitting built-in.

Expected outcomes of running a plan (goal, fail, stuck, timeout) are values of
:class:`planner.pnp.executor.ExecutionStatus`, never exceptions; these classes are for bad
input (a malformed PNML file, plan text or rule) and misuse.
"""

from __future__ import annotations

from planner.errors import PlanningError


class PNPError(PlanningError):
    """Base class of every error raised by :mod:`planner.pnp` (thesis 2.3); a
    :class:`planner.PlanningError`, so one ``except`` covers the whole planner."""


class PNPFormatError(PNPError, ValueError):
    """A PNML file is malformed: bad XML, an unknown id in an arc, a bad marking or weight."""


class PNPLabelError(PNPError, ValueError):
    """A place or transition label (call list or guard) cannot be parsed."""


class PNPPlanSyntaxError(PNPError, ValueError):
    """A linear or inline plan text is malformed; the message names the position."""


class PNPRuleError(PNPError, ValueError):
    """An execution rule (PNPgen's ``*if* C *during* A *do* ...``) is malformed."""


class PNPNetError(PNPError, ValueError):
    """A net is used inconsistently (an arc to a missing node, a duplicate id)."""


class PNPRenderError(PNPError, RuntimeError):
    """Graphviz ``dot`` is missing or failed while rendering a net."""


class PNPExecutionError(PNPError, RuntimeError):
    """The executor was misused (for example resumed with an invalid marking)."""
