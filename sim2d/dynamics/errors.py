"""Errors of the learned-dynamics package (thesis ch. 8); one base, :class:`DynamicsError`.

Expected outcomes -- a controller that diverges, a model whose roll-out blows up -- are
values (``stable=False``, a large cost), never exceptions; these are for misuse.
"""

from __future__ import annotations

from ..errors import SimError

__all__ = ["DynamicsError", "DynamicsOptionError", "DynamicsStateError"]


class DynamicsError(SimError):
    """Base of every error raised by :mod:`sim2d.dynamics`."""


class DynamicsOptionError(DynamicsError, ValueError):
    """An option outside its range (an unknown system, a negative noise level, ...)."""


class DynamicsStateError(DynamicsError, ValueError):
    """A state or control vector of the wrong shape, or not finite."""
