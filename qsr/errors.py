"""The exceptions of :mod:`qsr` (one base, :class:`QSRError`).

Expected outcomes (a relation that does not hold, a reference frame that is missing) are
values in :class:`qsr.RelationResult`; these exceptions are for calls that cannot be
answered at all: an unknown relation or calculus, malformed input data.
"""

from __future__ import annotations

__all__ = ["QSRError", "QSRValueError", "UnknownCalculusError", "UnknownRelationError", "QSRInputError"]


class QSRError(Exception):
    """Base class of every error raised by :mod:`qsr`."""


class QSRValueError(QSRError, ValueError):
    """An argument has the right type but an unusable value (e.g. ``between`` with one ground)."""


class UnknownCalculusError(QSRError, KeyError):
    """A calculus id that is not in :data:`qsr.CALCULI`."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else "unknown calculus"


class UnknownRelationError(QSRError, KeyError):
    """A relation name that is not in :data:`qsr.RELATIONS` (or a superlative name)."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else "unknown relation"


class QSRInputError(QSRError, ValueError):
    """A malformed input file (QSRlib CSV, scene JSON): the message names file, line and field."""
