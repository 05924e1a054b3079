"""Petri Net Plans: model, compiler with execution rules, PNML/DOT I/O, checks, executor.

Thesis 2.3 (Def. 2.12-2.13, Fig. 2.4-2.5) and 6.2.2 (Fig. 6.5). The public API is the
``planner.pnp`` section of docs/contracts.md:

>>> from planner.pnp import compile_plan, check, default_rules
>>> net = compile_plan(["goto(platform_a)", "pick(sd1,platform_a)"],
...                    default_rules(["goto", "pick"]))
>>> report = check(net)
>>> report.safe, report.goal_reachable, report.problems
(True, True, [])
"""

from planner.pnp.checks import CheckReport, check, reachability_graph
from planner.pnp.compiler import compile_plan, load_plan, normalize_action, parse_plan
from planner.pnp.dot import dot_string, render_png, write_dot
from planner.pnp.errors import (
    PNPError,
    PNPExecutionError,
    PNPFormatError,
    PNPLabelError,
    PNPNetError,
    PNPPlanSyntaxError,
    PNPRenderError,
    PNPRuleError,
)
from planner.pnp.executor import (
    ActionStatus,
    ExecutionResult,
    ExecutionStatus,
    Executor,
    Failure,
    SubPlanAction,
)
from planner.pnp.labels import (
    Call,
    CallKind,
    PlaceKind,
    parse_guard,
    parse_place_label,
    parse_transition_label,
    split_action,
)
from planner.pnp.model import Arc, Marking, PetriNetPlan, Place, PlanStep, Transition
from planner.pnp.pnml import parse_pnml_string, pnml_string, read_pnml, write_pnml
from planner.pnp.rules import Rule, default_rules, parse_rules
from planner.pnp.trace import ReplayResult, read_trace, replay

__all__ = [
    "ActionStatus",
    "Arc",
    "Call",
    "CallKind",
    "CheckReport",
    "ExecutionResult",
    "ExecutionStatus",
    "Executor",
    "Failure",
    "Marking",
    "PNPError",
    "PNPExecutionError",
    "PNPFormatError",
    "PNPLabelError",
    "PNPNetError",
    "PNPPlanSyntaxError",
    "PNPRenderError",
    "PNPRuleError",
    "PetriNetPlan",
    "Place",
    "PlaceKind",
    "PlanStep",
    "ReplayResult",
    "Rule",
    "SubPlanAction",
    "Transition",
    "check",
    "compile_plan",
    "default_rules",
    "dot_string",
    "load_plan",
    "normalize_action",
    "parse_guard",
    "parse_place_label",
    "parse_plan",
    "parse_pnml_string",
    "parse_rules",
    "parse_transition_label",
    "pnml_string",
    "reachability_graph",
    "read_pnml",
    "read_trace",
    "render_png",
    "replay",
    "split_action",
    "write_dot",
    "write_pnml",
]
