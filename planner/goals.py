"""Goal facts from grounded commands (thesis 6.2.2, Alg. 5: a grounded command becomes a
planning goal).

A command's frame (Motion, Bringing, Taking, Placing, Searching, Following; thesis 6.1)
with its frame elements grounded to entities becomes the ground facts :func:`planner.solve`
plans for:

>>> from planner.snapshot import Snapshot
>>> snap = Snapshot({"platform": "place", "box": "container"},
...                 {"platform_a": "platform", "box_1": "box", "sd1": "item",
...                  "daniele": "person"}, set())
>>> goals_for("Bringing", {"Theme": "sd1"}, snap, speaker="daniele")
[('held_by', 'sd1', 'daniele')]
>>> goals_for("Placing", {"Theme": "sd1", "Goal": "box_1"}, snap)
[('in', 'sd1', 'box_1')]
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from planner.errors import GoalError
from planner.snapshot import Snapshot

__all__ = ["FRAMES", "goals_for"]

Roles = Mapping[str, str]
Goals = list[tuple[str, ...]]


def _role(frame: str, roles: Roles, *names: str) -> str:
    for name in names:
        if roles.get(name):
            return roles[name]
    raise GoalError(f"a {frame} command needs a {' or '.join(names)} (roles: {dict(roles)})")


def _onto(snapshot: Snapshot, theme: str, target: str) -> tuple[str, ...]:
    if target in snapshot.objects and snapshot.is_a(target, "person"):
        return ("held_by", theme, target)
    if target in snapshot.objects and snapshot.is_a(target, "container"):
        return ("in", theme, target)
    return ("on", theme, target)


def _motion(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    return [("robot_at", _role("Motion", roles, "Goal", "Ground"))]


def _bringing(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    theme = _role("Bringing", roles, "Theme")
    target = roles.get("Beneficiary") or roles.get("Goal") or speaker
    if not target:
        raise GoalError("a Bringing command needs a Beneficiary, a Goal or a speaker")
    return [_onto(snapshot, theme, target)]


def _taking(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    return [("holding", _role("Taking", roles, "Theme"))]


def _placing(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    theme = _role("Placing", roles, "Theme")
    return [_onto(snapshot, theme, _role("Placing", roles, "Goal", "Ground"))]


def _searching(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    theme = _role("Searching", roles, "Theme")
    ground = roles.get("Ground") or roles.get("Goal")
    if ground is None:
        return [("located", theme)]  # not a domain predicate: solve says UNSUPPORTED
    return [_onto(snapshot, theme, ground)]


def _following(roles: Roles, snapshot: Snapshot, speaker: str | None) -> Goals:
    person = roles.get("Cotheme") or roles.get("Theme") or roles.get("Goal") or speaker
    if not person:
        raise GoalError("a Following command needs the person to follow (Cotheme) or a speaker")
    return [("followed", person)]


FRAMES: Mapping[str, Callable[[Roles, Snapshot, str | None], Goals]] = {
    "motion": _motion,
    "bringing": _bringing,
    "taking": _taking,
    "placing": _placing,
    "searching": _searching,
    "locating": _searching,
    "following": _following,
}
"""The command frames with a planning goal, by lower-case frame name."""


def goals_for(frame: str, roles: Roles, snapshot: Snapshot, *,
              speaker: str | None = None) -> Goals:
    """The goal facts of a grounded command (thesis 6.2.2).

    ``frame`` is the frame type (``"Bringing"``, case-insensitive), ``roles`` maps frame
    elements to entity names (``{"Theme": "sd1", "Beneficiary": "daniele"}``), ``speaker``
    stands in for a missing Beneficiary ("bring me ..."). Bringing or placing onto a person
    gives ``held_by``, into a container ``in``, otherwise ``on``. Searching without a place
    gives ``located(X)``, which the domain cannot express (``solve`` answers UNSUPPORTED).

    Raises :class:`planner.GoalError` for an unknown frame or a missing frame element.
    """
    handler = FRAMES.get(frame.lower().split("/")[0])
    if handler is None:
        raise GoalError(f"no planning goal for a {frame} command (frames: {', '.join(FRAMES)})")
    return handler(roles, snapshot, speaker)
