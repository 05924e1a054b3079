"""Support and containment in 2D: ``on``, ``in``, ``under`` (thesis 6.2.1; the spatial
predicates P_s approximate objects by their footprints).

In a 2D semantic map an object on a platform, in a box or under a table looks the same:
its footprint lies inside the footprint of the support or container. So:

- ``on(t, g)`` = ``in(t, g)`` = ``under(t, g)``: at least half of the target's footprint
  lies inside the ground's (``fraction >= 0.5``) and the target is not larger than the
  ground. For a point target: the ground covers the point.
- margin: ``2 * fraction - 1`` for areal targets (1 = wholly inside, 0 = half inside);
  for a point, its depth inside the ground divided by half the ground's size (0 on the
  boundary); negative when the target is larger than the ground.

Which of the three words applies is knowledge, not geometry: the grounder tells them
apart with the KB's ``on/2`` and ``in/2`` facts and the ground's class (support,
container, table). The ``support`` calculus gives ``on`` (a on b), ``supports``
(b on a) or ``none``; it is its own converse with ``on`` <-> ``supports``.
"""

from __future__ import annotations

import numpy as np
from shapely.geometry.base import BaseGeometry

from qsr.base import region_size

__all__ = ["SUPPORT", "support_fraction", "support_margin", "support_boxes"]

SUPPORT: tuple[str, ...] = ("on", "supports", "none")
"""Relations of the ``support`` calculus."""


def support_fraction(target: BaseGeometry, ground: BaseGeometry) -> float:
    """Fraction of the target's footprint inside the ground (1 or 0 for points and lines:
    whether the ground covers it)."""
    area = target.area
    if area > 0:
        return float(target.intersection(ground).area / area)
    return 1.0 if ground.covers(target) else 0.0


def support_margin(target: BaseGeometry, ground: BaseGeometry) -> tuple[bool, float, float]:
    """``(holds, margin, fraction)`` of ``on(target, ground)`` as described above."""
    fraction = support_fraction(target, ground)
    t_area, g_area = target.area, ground.area
    if t_area > g_area:
        return False, (g_area - t_area) / t_area, fraction
    if t_area > 0:
        return fraction >= 0.5, 2.0 * fraction - 1.0, fraction
    if fraction == 1.0:
        half = region_size(ground) / 2
        depth = float(ground.boundary.distance(target))
        return True, min(1.0, depth / half) if half > 0 else 0.0, fraction
    half = max(region_size(ground) / 2, 1e-9)
    return False, -float(ground.distance(target)) / half, fraction


def support_boxes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``support`` codes (indices into :data:`SUPPORT`) of boxes a w.r.t. boxes b."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    ix = np.maximum(0.0, np.minimum(a[..., 2], b[..., 2]) - np.maximum(a[..., 0], b[..., 0]))
    iy = np.maximum(0.0, np.minimum(a[..., 3], b[..., 3]) - np.maximum(a[..., 1], b[..., 1]))
    inter = ix * iy
    area_a = (a[..., 2] - a[..., 0]) * (a[..., 3] - a[..., 1])
    area_b = (b[..., 2] - b[..., 0]) * (b[..., 3] - b[..., 1])
    a_on_b = (area_a <= area_b) & (inter >= 0.5 * area_a)
    b_on_a = (area_b <= area_a) & (inter >= 0.5 * area_b)
    # equal boxes: a is on b (and b on a); report "on"
    return np.where(a_on_b, 0, np.where(b_on_a, 1, 2)).astype(np.int8)
