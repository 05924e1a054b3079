"""The textual notation of plan actions and ground facts: ``name(arg, ...)``.

This is the vocabulary shared by the planner, the Petri Net Plans (whose transitions are
labelled ``goto(platform_a).start``) and the scenario files (``plan = ["goto(platform_a)"]``,
``world = ["held_by(sd1, daniele)"]``); see thesis 6.2.2 and Fig. 6.5.

>>> format_action(("pick", ("sd1", "platform_a")))
'pick(sd1, platform_a)'
>>> parse_action("pick(sd1,platform_a)")
('pick', ('sd1', 'platform_a'))
>>> parse_fact("hand_empty()")
('hand_empty',)
>>> format_fact(("on", "sd1", "platform_b"))
'on(sd1, platform_b)'
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from planner.errors import ActionSyntaxError

__all__ = ["NAME_PATTERN", "format_action", "format_fact", "is_name", "parse_action", "parse_fact"]

NAME_PATTERN = r"[a-z][a-z0-9_]*"
"""Entity, class, predicate and action names: atom-like strings (docs/contracts.md)."""

_NAME = re.compile(NAME_PATTERN + r"\Z")
_CALL = re.compile(r"\s*(" + NAME_PATTERN + r")\s*(?:\((.*)\))?\s*\Z", re.DOTALL)


def is_name(text: object) -> bool:
    """True when ``text`` is an atom-like name ``[a-z][a-z0-9_]*``.

    >>> is_name("box_1"), is_name("Box"), is_name("1box")
    (True, False, False)
    """
    return isinstance(text, str) and _NAME.match(text) is not None


def format_action(action: tuple[str, Sequence[str]]) -> str:
    """Write a plan step ``(name, args)`` as ``name(arg1, arg2)`` (thesis 6.2.2).

    >>> format_action(("goto", ("platform_a",)))
    'goto(platform_a)'
    """
    name, args = action
    return f"{name}({', '.join(args)})"


def format_fact(fact: Sequence[str]) -> str:
    """Write a ground fact tuple ``(predicate, arg, ...)`` as ``predicate(arg, ...)``.

    >>> format_fact(("robot_at", "start"))
    'robot_at(start)'
    """
    if not fact:
        raise ActionSyntaxError("an empty tuple is not a fact (expected (predicate, arg, ...))")
    return f"{fact[0]}({', '.join(fact[1:])})"


def _split_call(text: str, what: str) -> tuple[str, tuple[str, ...]]:
    if not isinstance(text, str):
        raise ActionSyntaxError(f"{what} must be text like 'goto(platform_a)', got {text!r}")
    match = _CALL.match(text)
    if match is None:
        raise ActionSyntaxError(
            f"{what} {text!r} is not of the form name(arg, ...) with names [a-z][a-z0-9_]*"
        )
    name, inner = match.group(1), match.group(2)
    if inner is None or not inner.strip():
        return name, ()
    args = tuple(part.strip() for part in inner.split(","))
    for arg in args:
        if not is_name(arg):
            raise ActionSyntaxError(
                f"{what} {text!r}: argument {arg!r} is not a name [a-z][a-z0-9_]*"
            )
    return name, args


def parse_action(text: str) -> tuple[str, tuple[str, ...]]:
    """Read ``name(arg, ...)`` back into ``(name, args)``; the inverse of :func:`format_action`.

    Raises :class:`planner.ActionSyntaxError` for anything else.

    >>> parse_action("goto(platform_a)")
    ('goto', ('platform_a',))
    """
    return _split_call(text, "action")


def parse_fact(text: str) -> tuple[str, ...]:
    """Read ``predicate(arg, ...)`` (or a bare ``predicate``) into a fact tuple.

    >>> parse_fact("held_by(sd1, daniele)")
    ('held_by', 'sd1', 'daniele')
    """
    name, args = _split_call(text, "fact")
    return (name, *args)
