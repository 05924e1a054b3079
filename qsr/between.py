"""``between``: a target between two grounds (thesis 6.2.1, a ternary spatial relation).

The target's centroid ``p`` is projected on the axis from the first ground's centroid
``c1`` to the second's ``c2``: ``s`` is the position along the axis (0 at c1, 1 at c2)
and ``e`` the lateral offset. With the corridor half-width
``w = max(max(size(g1), size(g2)) / 2, corridor * |c2 - c1|)`` (``size`` = sqrt(area),
``corridor`` = 0.15 by default), between holds when ``0 < s < 1``, ``|e| < w`` and ``p``
lies inside neither ground. Margin: ``min(1 - |2s - 1|, 1 - |e| / w)`` (1 at the midpoint
of the axis), negative outside. ``between(t, g1, g2)`` equals ``between(t, g2, g1)``.

The ``between`` calculus reads triples ``(g1, g2, target)`` like TPCC's
``(origin, relatum, referent)`` and gives ``between`` or ``outside``.
"""

from __future__ import annotations

import numpy as np

__all__ = ["BETWEEN", "CORRIDOR", "between_margin"]

BETWEEN: tuple[str, ...] = ("between", "outside")
"""Relations of the ``between`` calculus."""

CORRIDOR = 0.15
"""Default corridor half-width as a fraction of the distance between the grounds."""


def between_margin(
    p: np.ndarray,
    c1: np.ndarray,
    c2: np.ndarray,
    size1: np.ndarray,
    size2: np.ndarray,
    corridor: float = CORRIDOR,
) -> np.ndarray:
    """The between margin of points ``p`` w.r.t. grounds at ``c1``, ``c2`` (vectorised over
    ``(..., 2)`` points and ``(...)`` sizes); ``-1`` where the grounds' centroids coincide.
    Whether ``p`` lies inside a ground is checked by the caller."""
    p, c1, c2 = (np.asarray(v, dtype=float) for v in (p, c1, c2))
    u = c2 - c1
    length2 = u[..., 0] ** 2 + u[..., 1] ** 2
    length = np.sqrt(length2)
    safe = np.where(length2 > 0, length2, 1.0)
    d = p - c1
    s = (d[..., 0] * u[..., 0] + d[..., 1] * u[..., 1]) / safe
    e = np.abs(u[..., 0] * d[..., 1] - u[..., 1] * d[..., 0]) / np.sqrt(safe)
    w = np.maximum(np.maximum(size1, size2) / 2.0, corridor * length)
    w = np.where(w > 0, w, 1.0)
    margin = np.minimum(1.0 - np.abs(2.0 * s - 1.0), 1.0 - e / w)
    return np.where(length2 > 0, margin, -1.0)
