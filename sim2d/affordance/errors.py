"""Errors of the affordance module (thesis chapter 5).

Expected outcomes (no free pose, unknown action) are values (:class:`~sim2d.affordance.policy.
ChoiceStatus`), not exceptions; these exceptions mark invalid input only.
"""

from __future__ import annotations

from sim2d.errors import SimError

__all__ = [
    "AffordanceError",
    "AffordanceValueError",
    "AffordanceFormatError",
    "AffordanceKeyError",
]


class AffordanceError(SimError):
    """Base of every error raised by :mod:`sim2d.affordance` (a :class:`sim2d.errors.SimError`)."""


class AffordanceValueError(AffordanceError, ValueError):
    """Invalid data: an empty dataset, malformed exported parameters, a bad array shape."""


class AffordanceFormatError(AffordanceValueError):
    """Exported affordance parameters (``from_dict``) that cannot be read back."""


class AffordanceKeyError(AffordanceError, KeyError):
    """An unknown task, model or entity name."""
