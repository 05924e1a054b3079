"""Errors of the simulated world (one base, :class:`SimError`).

Expected outcomes -- an action that fails, a fact that does not hold -- are values
(:class:`sim2d.actions.ActionStatus`, ``False``), never exceptions. These exceptions
are for misuse: a malformed world file, an unknown name passed to a world method, a
malformed fact string (thesis 6.3.2: the simulated world stands in for the robot's
environment and must refuse nonsense loudly).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "SimError",
    "WorldFileError",
    "WorldProblem",
    "UnknownNameError",
    "FactError",
    "SimStateError",
    "UnknownActionError",
]


class SimError(Exception):
    """Base of every error raised by :mod:`sim2d`."""


@dataclass(frozen=True)
class WorldProblem:
    """One problem found in a ``[world]`` table.

    ``field`` is a dotted path such as ``world.entities[2].center``; ``line`` is the
    1-based line in the TOML file when known.

    >>> str(WorldProblem("world.size", "must be two positive numbers", "[width, height]"))
    'world.size: must be two positive numbers (expected [width, height])'
    """

    field: str
    message: str
    expected: str = ""
    line: int | None = None

    def __str__(self) -> str:
        text = f"{self.field}: {self.message}"
        if self.expected:
            text += f" (expected {self.expected})"
        return text


class WorldFileError(SimError, ValueError):
    """A ``[world]`` table (or a world TOML file) is invalid; ``problems`` lists all found."""

    def __init__(self, problems: list[WorldProblem], path: str | None = None) -> None:
        self.problems = list(problems)
        self.path = path
        super().__init__(self.format())

    def format(self) -> str:
        """All problems, one per line, as ``FILE:LINE: field: what (expected)``."""
        lines = []
        for p in self.problems:
            prefix = ""
            if self.path is not None:
                prefix = f"{self.path}:{p.line}: " if p.line else f"{self.path}: "
            lines.append(prefix + str(p))
        return "\n".join(lines)


class UnknownNameError(SimError, KeyError):
    """A name that is not an entity, a person or the robot of the world."""

    def __str__(self) -> str:  # KeyError quotes its argument; keep the message readable
        return str(self.args[0]) if self.args else "unknown name"


class FactError(SimError, ValueError):
    """A world fact string that cannot be parsed or uses an unknown predicate/arity."""


class SimStateError(SimError, RuntimeError):
    """An operation that the current world state does not allow (e.g. a full gripper)."""


class UnknownActionError(SimError, ValueError):
    """``make_action`` was asked for an action name or arity outside the plan vocabulary."""
