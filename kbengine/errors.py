"""Errors of kbengine: one base, subclasses that also inherit the fitting built-in.

Expected outcomes (an ambiguous reference, no plan) are values, not exceptions; these are
for misuse and bad input.
"""

from __future__ import annotations


class KBError(Exception):
    """Base class of every error raised by kbengine."""


class KBValueError(KBError, ValueError):
    """A value given to the knowledge engine is malformed (a bad name, a non-ground fact)."""


class KBQueryError(KBError, RuntimeError):
    """SWI-Prolog raised an error while running a query; carries the Prolog message."""


class KBInputError(KBError, ValueError):
    """A user-facing input (file, command line) is invalid; the message names where and why."""


class ScenarioError(KBInputError):
    """A scenario or world file is invalid. ``problems`` lists ``FILE:LINE: field: message``."""

    def __init__(self, problems: list[str]) -> None:
        super().__init__("\n".join(problems))
        self.problems = problems


class KBSyntaxError(KBQueryError):
    """A goal text given to the KB cannot be read as Prolog; carries Prolog's message."""


class KBConsistencyError(KBValueError):
    """A change was rolled back because it would make the KB inconsistent.

    ``violations`` lists the :class:`kbengine.kb.Violation` objects, each in words.
    """

    def __init__(self, violations: list) -> None:
        super().__init__("; ".join(str(v) for v in violations) or "inconsistent")
        self.violations = violations


class KBJournalError(KBError, OSError):
    """A journal directory is unreadable or corrupt before its last record."""
