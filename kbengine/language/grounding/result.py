"""Grounding results: the status of a command's grounding, its grounded frames, what it learns
and the (deferred) clarification question (thesis 6.2.1).
"""

from __future__ import annotations

import enum
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from kbengine.language.parser import ParseResult

__all__ = [
    "GroundedFrame",
    "GroundingResult",
    "GroundingStatus",
    "defer_question",
    "facts_of",
    "format_fact",
    "rank",
    "status_of",
    "worse",
]


class GroundingStatus(enum.StrEnum):
    """The outcome of grounding a command (Alg. 5)."""

    GROUNDED = "grounded"
    """Every role has one referent (or a hypothetical one to search for)."""
    AMBIGUOUS = "ambiguous"
    """A definite reference has several candidates; ``question`` asks which."""
    UNKNOWN = "unknown"
    """Nothing matches a reference and nothing consistent can be learned; ``message``."""
    INCONSISTENT = "inconsistent"
    """What the command says contradicts the KB; ``message`` names the constraint."""
    UNSUPPORTED = "unsupported"
    """The request is outside the robot's repertoire ("turn on the light")."""
    NOT_UNDERSTOOD = "not_understood"
    """The parser could not read the utterance; ``message`` names the unknown words."""
    ANSWERED = "answered"
    """A question about the map, answered in words (``message``); nothing to plan."""


@dataclass
class GroundedFrame:
    """One frame of the chosen reading with its referents."""

    frame: str
    lexical_unit: str
    roles: dict[str, str] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """``{"frame", "lexical_unit", "roles", "groups"}``."""
        return {"frame": self.frame, "lexical_unit": self.lexical_unit,
                "roles": dict(self.roles), "groups": {k: list(v) for k, v in self.groups.items()}}


@dataclass
class GroundingResult:
    """What :func:`ground` returns (docs/contracts.md "kbengine language").

    ``roles``: frame element -> entity (for a coordinated command, the first frame's
    roles plus ``"Frame.Role"`` keys for every frame); ``candidates``: role -> every
    candidate still possible; ``explanations``: role -> one line per candidate considered
    (why kept or dropped); ``learned``/``retracted``: the facts the command taught, as
    tuples ``("on", "box_1", "platform_a")``; ``hypothetical``: placeholder entity ->
    class; ``search_places``: placeholder -> places to look, best first; ``regions``: role
    -> ``(relation, ground)`` when the role is a region ("to the left of the table");
    ``groups``: role -> every referent of a plural; ``pending_role``: the role the
    question is about.
    """

    status: GroundingStatus
    roles: dict[str, str] = field(default_factory=dict)
    candidates: dict[str, list[str]] = field(default_factory=dict)
    explanations: dict[str, list[str]] = field(default_factory=dict)
    question: str | None = None
    learned: list[tuple[str, ...]] = field(default_factory=list)
    retracted: list[tuple[str, ...]] = field(default_factory=list)
    hypothetical: dict[str, str] = field(default_factory=dict)
    search_places: dict[str, list[str]] = field(default_factory=dict)
    regions: dict[str, tuple[str, str]] = field(default_factory=dict)
    groups: dict[str, list[str]] = field(default_factory=dict)
    frames: list[GroundedFrame] = field(default_factory=list)
    message: str | None = None
    violations: list[str] = field(default_factory=list)
    pending_role: str | None = None
    is_statement: bool = False
    reading: int = 0
    parse: ParseResult | None = field(default=None, repr=False)
    speaker: str | None = None
    robot: str = "robot"
    use_qsr: bool = True
    fixed: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """The fields ``sandy ground --json`` adds to the parse (docs/cli.md)."""
        out: dict[str, Any] = {
            "status": self.status.value,
            "grounding": dict(self.roles),
            "candidates": {k: list(v) for k, v in self.candidates.items()},
            "question": self.question,
            "learned": [format_fact(f) for f in self.learned],
            "explanations": {k: list(v) for k, v in self.explanations.items()},
        }
        if self.retracted:
            out["retracted"] = [format_fact(f) for f in self.retracted]
        if self.hypothetical:
            out["hypothetical"] = dict(self.hypothetical)
            out["search_places"] = {k: list(v) for k, v in self.search_places.items()}
        if self.regions:
            out["regions"] = {k: {"relation": r, "ground": g} for k, (r, g) in self.regions.items()}
        if self.groups:
            out["groups"] = {k: list(v) for k, v in self.groups.items()}
        if len(self.frames) > 1:
            out["frames"] = [f.to_json() for f in self.frames]
        if self.message:
            out["message"] = self.message
        if self.violations:
            out["violations"] = list(self.violations)
        return out


def _get_question(self: GroundingResult) -> str | None:
    state = self.__dict__
    make = state.pop("_make_question", None)
    if make is not None:
        state["_question"] = make()
    return state.get("_question")


def _set_question(self: GroundingResult, value: str | None) -> None:
    self.__dict__.pop("_make_question", None)
    self.__dict__["_question"] = value


def defer_question(result: GroundingResult, make: Callable[[], str | None]) -> None:
    """Let ``result.question`` be built by ``make`` when first read (it describes the
    candidates with several KB queries; the thought experiment of 6.3.1 never reads it)."""
    result.__dict__.pop("_question", None)
    result.__dict__["_make_question"] = make


if not TYPE_CHECKING:
    # ``question`` stays a dataclass field (constructor, replace, fields); reading it
    # builds a deferred question once, from the KB and map as they are then -- ground()
    # leaves the KB unchanged when it defers one (an AMBIGUOUS result learns nothing).
    GroundingResult.question = property(_get_question, _set_question,
                                        doc="The clarification question, or None.")


def format_fact(fact: Sequence[Any]) -> str:
    """``("on", "box_1", "platform_a")`` -> ``"on(box_1, platform_a)"``."""
    pred, *args = tuple(fact)
    return f"{pred}({', '.join(str(a) for a in args)})"


def facts_of(result: GroundingResult) -> Iterable[str]:
    """The learned facts of a result in Prolog syntax."""
    return [format_fact(f) for f in result.learned]


_STATUS_RANK = {
    GroundingStatus.GROUNDED: 0, GroundingStatus.AMBIGUOUS: 1, GroundingStatus.UNKNOWN: 2,
    GroundingStatus.INCONSISTENT: 3, GroundingStatus.UNSUPPORTED: 4,
    GroundingStatus.NOT_UNDERSTOOD: 5,
}  # fmt: skip


def status_of(s: str) -> GroundingStatus:
    return {"ok": GroundingStatus.GROUNDED, "ambiguous": GroundingStatus.AMBIGUOUS,
            "unknown": GroundingStatus.UNKNOWN,
            "inconsistent": GroundingStatus.INCONSISTENT}[s]


def rank(s: GroundingStatus) -> int:
    return _STATUS_RANK[s]


def worse(s: str, status: GroundingStatus) -> bool:
    return rank(status_of(s)) > rank(status)
