"""Directions: cardinal (cone- and projection-based) and intrinsic (thesis 3.1.2, Fig. 6.4).

All directions are of a *target* with respect to a *ground* (``dir(target, ground)``),
measured between centroids (box centres for the box calculi). Angles are degrees
counter-clockwise from +x in the world frame (x east, y north).

Cardinal directions (Frank's cone- and projection-based models):

- ``cardir`` -- QSRlib-compatible 8 cones of 45 degrees centred on the compass
  directions, relations ``n ne e se s sw w nw`` and ``eq`` (coincident centres). A
  bearing exactly on a sector edge falls in the sector clockwise of it (QSRlib floors the
  compass angle of the vector from target to ground plus 22.5 degrees).
- ``cone4`` / ``cone8`` -- the same cone model on any region's centroid with 4 cones of
  90 degrees (``n w s e``) or 8 of 45 degrees; an edge bearing falls in the sector
  counter-clockwise of it. ``cone8`` agrees with ``cardir`` everywhere but on edges.
- ``projection`` -- projection-based with a neutral zone: the target's centroid is
  compared with the ground's bounding box grown by ``neutral`` metres on every side
  (the neutral zone): west of it / inside its x-range / east of it, and likewise south /
  north, giving ``n ne e se s sw w nw`` and ``eq`` (inside the neutral zone on both axes).

Intrinsic directions (Fig. 6.4: "relative directions are computed against the intrinsic
normal vector of an object"): the relative bearing beta of the target, seen from the
ground's centroid, against the ground's heading (its front normal):

- ``intrinsic4`` -- ``front`` (|beta| < 45), ``left`` (45 <= beta < 135), ``back``,
  ``right`` (-135 <= beta < -45); ``left`` is the ground's *own* left when it faces along its
  heading (counter-clockwise from the front normal).
- ``intrinsic8`` -- 45-degree sectors ``front front_left left back_left back back_right
  right front_right``.
- Both give ``same`` when the centroids coincide and are undefined (``None``) for a
  ground without heading. They are invariant under rotating and translating the whole
  scene (headings included).

Margins: ``(half_width - |beta - sector_centre|) / half_width`` -- 1 on the sector's axis,
0 on its edge, negative outside.
"""

from __future__ import annotations

import math

import numpy as np

from qsr.numerics import bearing_deg_libm, near_edge, redecide

__all__ = [
    "CARDIR",
    "CONE4",
    "CONE8",
    "INTRINSIC4",
    "INTRINSIC8",
    "cardir_boxes",
    "cardir_box_scalar",
    "sector_codes",
    "sector_of",
    "sector_margin",
    "projection_codes",
    "relative_bearing",
]

CARDIR: tuple[str, ...] = ("n", "ne", "e", "se", "s", "sw", "w", "nw", "eq")
"""Cardinal relations of ``cardir`` and ``projection`` (QSRlib order); ``eq`` last."""

CONE4: tuple[str, ...] = ("n", "w", "s", "e", "eq")
"""Cone relations with 4 sectors, counter-clockwise from north; ``eq`` last."""

CONE8: tuple[str, ...] = ("n", "nw", "w", "sw", "s", "se", "e", "ne", "eq")
"""Cone relations with 8 sectors, counter-clockwise from north; ``eq`` last."""

INTRINSIC4: tuple[str, ...] = ("front", "left", "back", "right", "same")
"""Intrinsic relations with 4 sectors, counter-clockwise from the front; ``same`` last."""

INTRINSIC8: tuple[str, ...] = (
    "front", "front_left", "left", "back_left", "back", "back_right", "right", "front_right",
    "same",
)  # fmt: skip
"""Intrinsic relations with 8 sectors, counter-clockwise from the front; ``same`` last."""

_QSRLIB_COMPASS = ("s", "sw", "w", "nw", "n", "ne", "e", "se")
_RAD_TO_DEG = 180 / math.pi
_COMPASS_TO_CARDIR = np.array([CARDIR.index(r) for r in _QSRLIB_COMPASS], dtype=np.int8)
_COMPASS_TO_CARDIR.setflags(write=False)


def cardir_boxes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """QSRlib ``cardir`` of boxes ``a`` w.r.t. boxes ``b`` (``(..., 4)`` arrays of
    ``(minx, miny, maxx, maxy)``), as indices into :data:`CARDIR`.

    >>> boxes = np.array([[4, 4, 6, 6], [1, 1, 3, 3]], dtype=float)
    >>> CARDIR[int(cardir_boxes(boxes[0], boxes[1]))]
    'ne'
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    dx = (b[..., 0] + b[..., 2]) / 2.0 - (a[..., 0] + a[..., 2]) / 2.0
    dy = (b[..., 1] + b[..., 3]) / 2.0 - (a[..., 1] + a[..., 3]) / 2.0
    # compass angle (clockwise from north) of the vector target -> ground, QSRlib's arithmetic
    angle = np.arctan2(dx, dy) * _RAD_TO_DEG + 22.5
    angle = np.where(angle < 0.0, 360.0 + angle, angle)
    sector = np.floor(angle / 45.0).astype(np.int64) % 8
    out = _COMPASS_TO_CARDIR[sector]
    out = np.where((dx == 0) & (dy == 0), np.int8(8), out).astype(np.int8)
    # a bearing on a sector edge is decided with libm, as QSRlib does
    edge = near_edge(angle / 45.0) & ((dx != 0) | (dy != 0))
    return redecide(out, edge, _cardir_index, (), (dx, dy))


def cardir_box_scalar(a: tuple[float, ...], b: tuple[float, ...]) -> str:
    """One pair of :func:`cardir_boxes` in plain Python (the per-pair benchmark baseline)."""
    dx = (b[0] + b[2]) / 2.0 - (a[0] + a[2]) / 2.0
    dy = (b[1] + b[3]) / 2.0 - (a[1] + a[3]) / 2.0
    return _cardir_of_delta(dx, dy)


def _cardir_index(dx: float, dy: float) -> int:
    return CARDIR.index(_cardir_of_delta(dx, dy))


def _cardir_of_delta(dx: float, dy: float) -> str:
    if dx == 0 and dy == 0:
        return "eq"
    angle = math.atan2(dx, dy) * _RAD_TO_DEG + 22.5
    if angle < 0.0:
        angle += 360.0
    return _QSRLIB_COMPASS[math.floor(angle / 45.0) % 8]


def relative_bearing(
    ground_xy: np.ndarray, target_xy: np.ndarray, heading_deg: np.ndarray | float
) -> np.ndarray:
    """Bearing of the target seen from the ground, relative to ``heading_deg``, in degrees
    in ``[0, 360)`` counter-clockwise (0 = straight along the heading)."""
    g = np.asarray(ground_xy, dtype=float)
    t = np.asarray(target_xy, dtype=float)
    heading = np.asarray(heading_deg, dtype=float)
    absolute = np.degrees(np.arctan2(t[..., 1] - g[..., 1], t[..., 0] - g[..., 0]))
    beta = np.array(np.mod(absolute - heading, 360.0), dtype=float)
    # sector edges (4 or 8 sectors) are multiples of 22.5 degrees: decide those with libm
    return redecide(beta, near_edge(beta / 22.5), _relative_libm, (g, t), (heading,))


def _relative_libm(ground, target, heading) -> float:
    return (bearing_deg_libm(target[1] - ground[1], target[0] - ground[0]) - heading) % 360.0


def sector_codes(beta: np.ndarray, sectors: int) -> np.ndarray:
    """Sector index of relative bearings ``beta`` (degrees ccw, 0 = sector 0's axis) for
    ``sectors`` equal sectors; an edge bearing belongs to the counter-clockwise sector."""
    width = 360.0 / sectors
    return (np.floor((np.asarray(beta) + width / 2.0) / width).astype(np.int64) % sectors).astype(
        np.int8
    )


def sector_of(beta: float, sectors: int) -> int:
    """The scalar twin of :func:`sector_codes` for one bearing."""
    width = 360.0 / sectors
    return int(math.floor((beta + width / 2.0) / width)) % sectors


def sector_margin(beta: float, sector: int, sectors: int) -> float:
    """How deep the relative bearing ``beta`` (degrees) lies inside ``sector`` of
    ``sectors``: 1 on the sector's axis, 0 on its edges, negative outside (down to
    ``1 - sectors`` for the opposite direction).

    >>> sector_margin(90.0, 1, 4), sector_margin(45.0, 1, 4), sector_margin(270.0, 1, 4)
    (1.0, 0.0, -3.0)
    """
    half = 180.0 / sectors
    centre = sector * 2 * half
    off = abs((beta - centre + 180.0) % 360.0 - 180.0)
    return (half - off) / half


def projection_codes(
    target_xy: np.ndarray, ground_boxes: np.ndarray, neutral: float = 0.0
) -> np.ndarray:
    """Projection-based cardinal direction with a neutral zone, as indices into
    :data:`CARDIR` (see the module docstring)."""
    t = np.asarray(target_xy, dtype=float)
    g = np.asarray(ground_boxes, dtype=float)
    x, y = t[..., 0], t[..., 1]
    col = np.where(x < g[..., 0] - neutral, 0, np.where(x > g[..., 2] + neutral, 2, 1))
    row = np.where(y < g[..., 1] - neutral, 0, np.where(y > g[..., 3] + neutral, 2, 1))
    # rows: south, middle, north; columns: west, middle, east
    table = np.array(
        [
            [CARDIR.index("sw"), CARDIR.index("s"), CARDIR.index("se")],
            [CARDIR.index("w"), CARDIR.index("eq"), CARDIR.index("e")],
            [CARDIR.index("nw"), CARDIR.index("n"), CARDIR.index("ne")],
        ],
        dtype=np.int8,
    )
    return table[row, col]
