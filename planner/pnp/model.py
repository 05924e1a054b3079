"""The Petri Net Plan model: places, transitions, weighted arcs, markings (thesis 2.3).

A Petri net (Def. 2.12) is a bipartite directed graph of places and transitions; a Petri
Net Plan (Def. 2.13) restricts it: places are input (``init``), execution (``A.exec``),
output/goal/fail or plain places, and transitions carry action calls and a guard
(:mod:`planner.pnp.labels`). A marking maps places to token counts; a transition is enabled
by a marking when each input place holds at least the weight of its arc, and firing moves
the tokens.

>>> net = PetriNetPlan("tiny")
>>> net.add_place("p0", "init", tokens=1).kind.value
'init'
>>> _ = net.add_place("p1", "goal"); _ = net.add_transition("t0", "")
>>> net.add_arc("p0", "t0"); net.add_arc("t0", "p1")
>>> net.fire(net.initial_marking(), "t0")
{'p1': 1}
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from functools import cached_property

from planner.pnp.errors import PNPNetError
from planner.pnp.labels import (
    OWN_CONDITIONS,
    Call,
    CallKind,
    PlaceKind,
    PlaceLabel,
    TransitionLabel,
    parse_place_label,
    parse_transition_label,
)

__all__ = ["Place", "Transition", "Arc", "Marking", "PlanStep", "PetriNetPlan"]

#: A marking: place id -> tokens (places with no token are left out).
Marking = dict[str, int]


@dataclass
class Place:
    """A place (a condition, drawn as a circle); its label gives its role (Def. 2.13)."""

    id: str
    label: str = ""
    tokens: int = 0
    """Tokens in the initial marking."""

    @property
    def parsed(self) -> PlaceLabel:
        """The parsed label (kind, action of an execution place, goal/fail index)."""
        return parse_place_label(self.label)

    @property
    def kind(self) -> PlaceKind:
        """init, exec, goal, fail or plain."""
        return self.parsed.kind

    @property
    def action(self) -> str | None:
        """The action executed while this (execution) place is marked."""
        return self.parsed.action


@dataclass
class Transition:
    """A transition (an event, drawn as a bar) with action calls and an optional guard."""

    id: str
    label: str = ""

    @cached_property
    def parsed(self) -> TransitionLabel:
        """The parsed label (raises :class:`PNPLabelError` if it is malformed)."""
        return parse_transition_label(self.label)

    def calls(self, kind: CallKind | None = None) -> list[Call]:
        """The action calls of this transition (of one kind if given)."""
        calls = self.parsed.calls
        return [c for c in calls if kind is None or c.kind is kind]


@dataclass(frozen=True)
class Arc:
    """A directed arc place -> transition or transition -> place, with a weight (tokens moved)."""

    source: str
    target: str
    weight: int = 1


@dataclass(frozen=True)
class PlanStep:
    """The plan step an execution place comes from: its index in the plan and its text."""

    index: int
    action: str
    origin: str = "plan"
    """``plan`` for a step of the given plan, ``rule`` for a recovery step of an execution rule."""


@dataclass
class PetriNetPlan:
    """A Petri Net Plan (Def. 2.13): places, transitions, weighted arcs, initial marking.

    ``steps`` traces execution places to plan steps (filled by the compiler), ``timeouts``
    gives per-action time limits in simulated seconds, ``sensing`` the KB query of each
    sensing action, and ``subplans`` the sub-plan called at an action's execution place.
    Place and transition order is kept: it is the PNML order and the executor's tie-break.
    """

    name: str = "plan"
    places: dict[str, Place] = field(default_factory=dict)
    transitions: dict[str, Transition] = field(default_factory=dict)
    arcs: list[Arc] = field(default_factory=list)
    steps: dict[str, PlanStep] = field(default_factory=dict)
    timeouts: dict[str, float] = field(default_factory=dict)
    sensing: dict[str, str] = field(default_factory=dict)
    subplans: dict[str, PetriNetPlan] = field(default_factory=dict)

    # ------------------------------------------------------------------ building
    def add_place(self, id: str, label: str = "", *, tokens: int = 0) -> Place:
        """Add a place; ids are unique across places and transitions."""
        self._check_new(id)
        if tokens < 0:
            raise PNPNetError(f"place {id!r}: negative initial marking {tokens}")
        place = Place(id, label, tokens)
        self.places[id] = place
        self._invalidate()
        return place

    def add_transition(self, id: str, label: str = "") -> Transition:
        """Add a transition with its label (calls and guard)."""
        self._check_new(id)
        transition = Transition(id, label)
        self.transitions[id] = transition
        self._invalidate()
        return transition

    def add_arc(self, source: str, target: str, weight: int = 1) -> None:
        """Add an arc between a place and a transition (either direction)."""
        if weight < 1:
            raise PNPNetError(f"arc {source!r} -> {target!r}: weight must be >= 1, got {weight}")
        ok = (source in self.places and target in self.transitions) or (
            source in self.transitions and target in self.places
        )
        if not ok:
            for node in (source, target):
                if node not in self.places and node not in self.transitions:
                    raise PNPNetError(f"arc {source!r} -> {target!r}: unknown node {node!r}")
            raise PNPNetError(
                f"arc {source!r} -> {target!r} must join a place and a transition"
            )
        self.arcs.append(Arc(source, target, weight))
        self._invalidate()

    def _check_new(self, id: str) -> None:
        if not id:
            raise PNPNetError("empty node id")
        if id in self.places or id in self.transitions:
            raise PNPNetError(f"duplicate node id {id!r}")

    def _invalidate(self) -> None:
        self.__dict__.pop("_index", None)

    # --------------------------------------------------------------- structure
    @cached_property
    def _index(self) -> tuple[dict[str, dict[str, int]], dict[str, dict[str, int]],
                              dict[str, list[str]], dict[str, list[str]]]:
        pre: dict[str, dict[str, int]] = {t: {} for t in self.transitions}
        post: dict[str, dict[str, int]] = {t: {} for t in self.transitions}
        out_of: dict[str, list[str]] = {p: [] for p in self.places}
        into: dict[str, list[str]] = {p: [] for p in self.places}
        for arc in self.arcs:
            if arc.source in self.places:
                pre[arc.target][arc.source] = pre[arc.target].get(arc.source, 0) + arc.weight
                if arc.target not in out_of[arc.source]:
                    out_of[arc.source].append(arc.target)
            else:
                post[arc.source][arc.target] = post[arc.source].get(arc.target, 0) + arc.weight
                if arc.source not in into[arc.target]:
                    into[arc.target].append(arc.source)
        order = {t: i for i, t in enumerate(self.transitions)}
        for lst in out_of.values():
            lst.sort(key=order.__getitem__)
        for lst in into.values():
            lst.sort(key=order.__getitem__)
        return pre, post, out_of, into

    def pre(self, transition: str) -> dict[str, int]:
        """Input places of a transition with arc weights."""
        return self._index[0][transition]

    def post(self, transition: str) -> dict[str, int]:
        """Output places of a transition with arc weights."""
        return self._index[1][transition]

    def outputs_of(self, place: str) -> list[str]:
        """Transitions taking tokens from a place, in net order."""
        return self._index[2][place]

    def inputs_of(self, place: str) -> list[str]:
        """Transitions putting tokens into a place, in net order."""
        return self._index[3][place]

    def places_of_kind(self, kind: PlaceKind) -> list[str]:
        """Ids of the places of one kind, in net order."""
        return [p.id for p in self.places.values() if p.kind is kind]

    def exec_places(self) -> dict[str, str]:
        """Execution place id -> action name."""
        return {p.id: p.action for p in self.places.values() if p.kind is PlaceKind.EXEC
                and p.action is not None}

    def actions(self) -> list[str]:
        """Every action the net mentions (execution places and calls), sorted."""
        names = set(self.exec_places().values())
        for t in self.transitions.values():
            names.update(c.action for c in t.calls())
        return sorted(names)

    def conditions(self) -> list[str]:
        """Every condition atom the guards mention, sorted, without the actions' own
        conditions the executor computes (``A.done``, ``A.failed``, ...)."""
        actions = set(self.actions())
        atoms: set[str] = set()
        for t in self.transitions.values():
            if t.parsed.guard is not None:
                atoms.update(t.parsed.guard.atoms())
        own = {a for a in atoms
               if a.rpartition(".")[0] in actions and a.rpartition(".")[2] in OWN_CONDITIONS}
        return sorted(atoms - own)

    # ----------------------------------------------------------------- markings
    def initial_marking(self) -> Marking:
        """The initial marking (place id -> tokens, empty places left out)."""
        return {p.id: p.tokens for p in self.places.values() if p.tokens > 0}

    def marking_enabled(self, marking: Mapping[str, int], transition: str) -> bool:
        """Whether the marking has enough tokens for the transition (guards not considered)."""
        return all(marking.get(p, 0) >= w for p, w in self.pre(transition).items())

    def fire(self, marking: Mapping[str, int], transition: str) -> Marking:
        """The marking after firing a transition (raises if the tokens are not there)."""
        if not self.marking_enabled(marking, transition):
            raise PNPNetError(f"transition {transition!r} is not enabled")
        result = dict(marking)
        for p, w in self.pre(transition).items():
            left = result[p] - w
            if left:
                result[p] = left
            else:
                del result[p]
        for p, w in self.post(transition).items():
            result[p] = result.get(p, 0) + w
        return result

    def marking_labels(self, marking: Mapping[str, int]) -> dict[str, int]:
        """A marking keyed by ``id`` with labels for humans: ``{"p3 goto(a).exec": 1}``."""
        return {f"{p} {self.places[p].label}".strip(): n for p, n in marking.items()}

    def validate_marking(self, marking: Mapping[str, int]) -> Marking:
        """Check that a marking names places of this net with positive counts."""
        result: Marking = {}
        for p, n in marking.items():
            if p not in self.places:
                raise PNPNetError(f"marking names unknown place {p!r}")
            if not isinstance(n, int) or n < 0:
                raise PNPNetError(f"marking of place {p!r} must be a count >= 0, got {n!r}")
            if n:
                result[p] = n
        return result

    def copy_with_marking(self, marking: Iterable[tuple[str, int]]) -> PetriNetPlan:
        """A copy of the net whose initial marking is ``marking``."""
        new = PetriNetPlan(self.name, steps=dict(self.steps), timeouts=dict(self.timeouts),
                           sensing=dict(self.sensing), subplans=dict(self.subplans))
        counts = dict(marking)
        for p in self.places.values():
            new.add_place(p.id, p.label, tokens=counts.get(p.id, 0))
        for t in self.transitions.values():
            new.add_transition(t.id, t.label)
        for a in self.arcs:
            new.add_arc(a.source, a.target, a.weight)
        return new
