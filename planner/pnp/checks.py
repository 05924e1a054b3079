"""Static checks of a Petri Net Plan before it runs (thesis 2.3; Def. 2.13 restrictions).

:func:`check` builds the reachability graph (a :mod:`networkx` digraph of markings) with
every guard and action outcome treated as possible -- an over-approximation, since any
condition may become true at run time -- and reports:

* ``safe`` -- 1-safe: no reachable marking puts two tokens in one place;
* ``goal_reachable`` -- a goal marking is reachable from the initial marking, and from every
  reachable marking a goal or a fail marking is still reachable: the plan has no trap or
  deadlock outside its ends (fail places are the ends where the agent takes over and
  replans -- with them, "goal reachable from every marking" cannot hold literally);
* ``dead_transitions`` -- transitions enabled in no reachable marking;
* sensing branches -- the guarded branches leaving a place (or an execution place's
  guarded ``end`` transitions) must be complete (some branch always holds) and mutually
  exclusive (at most one holds); an action's own condition ``A.done`` on the end of A is
  taken as true (the branch is chosen once A is over);
* tracing -- in a compiled net every execution place is traced to a plan step;
* structure -- an init place, a goal place, ``A.start`` into each ``A.exec``, known calls.

Every problem is a sentence in ``CheckReport.problems``; :attr:`CheckReport.ok` is true
when there is none.
"""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING

from planner.pnp.labels import CallKind, Const, Guard, PlaceKind, truth_assignments
from planner.pnp.model import PetriNetPlan

if TYPE_CHECKING:  # networkx is imported by the checks themselves: it takes a while to load
    import networkx as nx

__all__ = ["CheckReport", "check", "reachability_graph", "MAX_MARKINGS", "MAX_BRANCH_ATOMS"]

#: Exploration stops after this many markings (the report says so).
MAX_MARKINGS = 50_000
#: Sensing branches over more atoms than this are not checked by truth table.
MAX_BRANCH_ATOMS = 14

_Key = tuple[tuple[str, int], ...]


@dataclass
class CheckReport:
    """The result of :func:`check` (the fields of ``sandy pnp check --json``)."""

    places: int
    transitions: int
    actions: list[str]
    conditions: list[str]
    safe: bool
    goal_reachable: bool
    dead_transitions: list[str]
    problems: list[str] = field(default_factory=list)
    markings: int = 0
    """Reachable markings explored."""
    complete: bool = True
    """False when exploration stopped at :data:`MAX_MARKINGS`."""

    @property
    def ok(self) -> bool:
        """True when the net passed every check."""
        return not self.problems

    def to_dict(self) -> dict:
        """A JSON-ready dict."""
        return asdict(self)


def _key(marking: dict[str, int]) -> _Key:
    return tuple(sorted(marking.items()))


def reachability_graph(net: PetriNetPlan, *, max_markings: int = MAX_MARKINGS,
                       ) -> tuple[nx.DiGraph, _Key, bool]:
    """The reachability graph: nodes are markings (sorted ``(place, tokens)`` tuples), edges
    carry the transition id. Markings with two tokens in a place are not expanded (the net
    is already unsafe there), which keeps unbounded nets finite. Returns the graph, the
    initial node and whether exploration finished."""
    import networkx as nx

    graph = nx.DiGraph()
    start = _key(net.initial_marking())
    graph.add_node(start)
    queue: deque[_Key] = deque([start])
    transitions = list(net.transitions)
    candidates: dict[str, list[str]] = {p: net.outputs_of(p) for p in net.places}
    no_input = [t for t in transitions if not net.pre(t)]
    finished = True
    while queue:
        node = queue.popleft()
        marking = dict(node)
        if any(n > 1 for n in marking.values()):
            continue
        seen: set[str] = set()
        for t in itertools.chain(no_input, *(candidates[p] for p, _ in node)):
            if t in seen:
                continue
            seen.add(t)
            if not net.marking_enabled(marking, t):
                continue
            nxt = _key(net.fire(marking, t))
            if nxt not in graph:
                if graph.number_of_nodes() >= max_markings:
                    finished = False
                    continue
                graph.add_node(nxt)
                queue.append(nxt)
            if graph.has_edge(node, nxt):
                graph.edges[node, nxt]["transitions"].append(t)
            else:
                graph.add_edge(node, nxt, transitions=[t])
    return graph, start, finished


def _branch_groups(net: PetriNetPlan) -> list[tuple[str, list[str], str | None]]:
    """(place, guarded branch transitions, action whose end they are) for every branching."""
    groups = []
    for pid, place in net.places.items():
        branches, plain = [], False
        for t in net.outputs_of(pid):
            tr = net.transitions[t]
            calls = tr.parsed.calls
            if any(c.kind in (CallKind.INTERRUPT, CallKind.FAIL) for c in calls):
                continue  # monitors, not branches
            if set(net.pre(t)) != {pid}:
                plain = True  # a join: not a sensing branch of this place
                continue
            if tr.parsed.guard is None or (
                not calls and tr.parsed.guard == Const(True)
            ):
                plain = True
            else:
                branches.append(t)
        if len(branches) > 1 and not plain:
            action = place.action if place.kind is PlaceKind.EXEC else None
            groups.append((pid, branches, action))
    return groups


def _check_branches(net: PetriNetPlan, problems: list[str]) -> None:
    for pid, branches, action in _branch_groups(net):
        guards: list[Guard] = [net.transitions[t].parsed.guard for t in branches]  # type: ignore[misc]
        atoms = list(dict.fromkeys(a for g in guards for a in g.atoms()))
        fixed = {f"{action}.done": True} if action else {}
        free = [a for a in atoms if a not in fixed]
        where = f"place {pid!r} ({net.places[pid].label or 'unnamed'})"
        if len(free) > MAX_BRANCH_ATOMS:
            problems.append(f"{where}: sensing branches over {len(free)} conditions not checked")
            continue
        uncovered: dict[str, bool] | None = None
        overlap: tuple[str, str, dict[str, bool]] | None = None
        for assignment in truth_assignments(free):
            values = {**assignment, **fixed}
            holding = [t for t, g in zip(branches, guards) if g.evaluate(values.__getitem__)]
            if not holding and uncovered is None:
                uncovered = assignment
            if len(holding) > 1 and overlap is None:
                overlap = (holding[0], holding[1], assignment)
        if uncovered is not None:
            problems.append(
                f"{where}: sensing branches are not complete: none holds when "
                f"{_assignment_text(uncovered)}"
            )
        if overlap is not None:
            a, b, assignment = overlap
            problems.append(
                f"{where}: sensing branches {net.transitions[a].label!r} and "
                f"{net.transitions[b].label!r} both hold when {_assignment_text(assignment)}"
            )


def _assignment_text(assignment: dict[str, bool]) -> str:
    if not assignment:
        return "always"
    return ", ".join(f"{a}={'true' if v else 'false'}" for a, v in assignment.items())


def _check_structure(net: PetriNetPlan, problems: list[str]) -> None:
    if not net.places_of_kind(PlaceKind.INIT) and not net.initial_marking():
        problems.append("no init place and no initial marking")
    if not net.initial_marking():
        problems.append("the initial marking is empty: nothing can run")
    if not net.places_of_kind(PlaceKind.GOAL):
        problems.append("no goal place")
    for t in net.transitions.values():
        if t.parsed.unknown:
            problems.append(
                f"transition {t.id!r} ({t.label!r}): unknown words {list(t.parsed.unknown)} "
                "(calls are A.start, A.end, A.interrupt, A.fail, A.resume)"
            )
    for pid, action in net.exec_places().items():
        starts = [
            t for t in net.inputs_of(pid)
            if any(c.action == action and c.kind in (CallKind.START, CallKind.RESUME)
                   for c in net.transitions[t].parsed.calls)
        ]
        if not starts:
            problems.append(f"execution place {pid!r} of {action!r} has no {action}.start into it")
    if net.steps:
        for pid, action in net.exec_places().items():
            step = net.steps.get(pid)
            if step is None:
                problems.append(f"execution place {pid!r} of {action!r} is not traced to a plan step")
            elif step.action != action:
                problems.append(
                    f"execution place {pid!r} of {action!r} is traced to step {step.index} "
                    f"of another action ({step.action!r})"
                )


def check(net: PetriNetPlan, *, max_markings: int = MAX_MARKINGS) -> CheckReport:
    """Run every static check on ``net`` (see the module doc); never raises on a bad net."""
    problems: list[str] = []
    _check_structure(net, problems)
    graph, start, finished = reachability_graph(net, max_markings=max_markings)
    goal_places = set(net.places_of_kind(PlaceKind.GOAL))
    fail_places = set(net.places_of_kind(PlaceKind.FAIL))
    safe = True
    unsafe_example: tuple[str, int] | None = None
    goals, fails = [], set()
    for node in graph.nodes:
        for p, n in node:
            if n > 1:
                safe = False
                unsafe_example = unsafe_example or (p, n)
        places = {p for p, _ in node}
        if places & goal_places:
            goals.append(node)
        if places & fail_places:
            fails.add(node)
    if not safe and unsafe_example:
        p, n = unsafe_example
        problems.append(f"not 1-safe: a reachable marking puts {n} tokens in place {p!r} "
                        f"({net.places[p].label or 'unnamed'})")
    if not finished:
        problems.append(f"reachability graph exceeds {max_markings} markings; checks are partial")
    can_end: set[_Key] = set(goals) | fails
    frontier = deque(can_end)
    while frontier:  # one backward search from every end marking at once
        node = frontier.popleft()
        for before in graph.predecessors(node):
            if before not in can_end:
                can_end.add(before)
                frontier.append(before)
    stranded = [n for n in graph.nodes if n not in can_end]
    goal_reachable = bool(goals) and not stranded
    if not goals:
        problems.append("no goal marking is reachable from the initial marking")
    elif stranded:
        example = dict(stranded[0])
        problems.append(
            f"{len(stranded)} reachable marking(s) can reach neither a goal nor a fail place, "
            f"e.g. {net.marking_labels(example)}"
        )
    fired: set[str] = set()
    for _, _, data in graph.edges(data=True):
        fired.update(data["transitions"])
    dead = [t for t in net.transitions if t not in fired]
    if dead:
        shown = ", ".join(f"{t} ({net.transitions[t].label!r})" for t in dead[:5])
        more = f" and {len(dead) - 5} more" if len(dead) > 5 else ""
        problems.append(f"dead transitions (never enabled): {shown}{more}")
    _check_branches(net, problems)
    return CheckReport(
        places=len(net.places),
        transitions=len(net.transitions),
        actions=net.actions(),
        conditions=net.conditions(),
        safe=safe,
        goal_reachable=goal_reachable,
        dead_transitions=dead,
        problems=problems,
        markings=graph.number_of_nodes(),
        complete=finished,
    )
