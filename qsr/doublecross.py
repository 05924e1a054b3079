"""Ternary point calculi: the double cross / TPCC and deictic directions (thesis 3.1.2,
Zimmermann and Freksa's "double cross" calculus; 6.2.1 "the box on your left").

Both compare a *referent* point against the oriented line from an *origin* (the observer,
e.g. the robot or the speaker) to a *relatum* (the ground).

``tpcc`` (QSRlib-compatible, on object centres, written ``origin,relatum,referent``):

- ``sam`` when the referent coincides with the relatum;
- otherwise a distance letter -- ``c`` (close: the referent is not farther from the relatum
  than the origin is) or ``d`` (distant) -- followed by one of eight 45-degree sectors of
  the angle alpha of the vector relatum -> referent against the direction origin ->
  relatum (alpha in [0, 2pi), counter-clockwise): ``lb bl fl lf rf fr br rb`` for
  sectors 0..7, as QSRlib names them. So ``b`` (back) is the half-plane *beyond* the
  relatum and ``f`` (front) the half-plane towards the origin -- the English relative
  frame, where "in front of the table" is between the speaker and the table -- and ``l``
  is on the left of the origin's line of sight;
- a straight relation replaces the middle letter by ``s`` when ``|sin alpha|`` is below
  1e-5 or above 0.99999: ``sb`` straight beyond, ``sl`` straight left, ``sf`` straight
  back towards the origin, ``sr`` straight right (``dsb``, ``csl``, ...).

``deictic`` (ours, the English relative frame): ``front`` means between the observer and
the relatum ("in front of the table" as seen from the robot), ``back`` beyond the
relatum, ``left``/``right`` the observer's left and right; four 90-degree sectors around
the relatum with the line of sight as axis, ``same`` on coincidence. It is TPCC without
the distance letter, its eight sectors grouped in pairs (away from sector edges):
``back`` = lb, rb, sb; ``left`` = bl, fl, sl; ``front`` = lf, rf, sf; ``right`` = fr, br, sr.
"""

from __future__ import annotations

import math

import numpy as np

from qsr.numerics import bearing_deg_libm, near_edge, near_value, redecide

__all__ = ["TPCC", "DEICTIC", "tpcc_points", "tpcc_point_scalar", "deictic_bearing"]

TPCC: tuple[str, ...] = (
    "dlf", "dfl", "dsl", "dbl", "dlb", "dsb", "drb", "dbr", "dsr", "dfr", "drf", "dsf",
    "clf", "cfl", "csl", "cbl", "clb", "csb", "crb", "cbr", "csr", "cfr", "crf", "csf",
    "sam",
)  # fmt: skip
"""The 25 TPCC relations (QSRlib order); :func:`tpcc_points` returns indices into it."""

DEICTIC: tuple[str, ...] = ("back", "left", "front", "right", "same")
"""Deictic relations, counter-clockwise from the line of sight beyond the relatum."""

_SECTORS = ("lb", "bl", "fl", "lf", "rf", "fr", "br", "rb")
_TWO_PI = 2 * math.pi
_PARTITION = _TWO_PI / len(_SECTORS)
_STRAIGHT_LOW, _STRAIGHT_HIGH = 0.00001, 0.99999  # QSRlib's |sin alpha| thresholds


def _code_table() -> np.ndarray:
    # [distance letter (0=c, 1=d), sector, straight?] -> index into TPCC
    table = np.zeros((2, 8, 2), dtype=np.int8)
    for d, letter in enumerate("cd"):
        for s, name in enumerate(_SECTORS):
            table[d, s, 0] = TPCC.index(letter + name)
            table[d, s, 1] = TPCC.index(letter + "s" + name[1])
    return table


def _positive_angle(a: np.ndarray) -> np.ndarray:
    return np.where(a < 0, a + _TWO_PI, a)


def tpcc_points(origin: np.ndarray, relatum: np.ndarray, referent: np.ndarray) -> np.ndarray:
    """TPCC codes (indices into :data:`TPCC`) of referents w.r.t. (origin, relatum),
    vectorised over broadcastable ``(..., 2)`` arrays of points.

    >>> o, r = np.array([0.0, 0.0]), np.array([1.0, 0.0])
    >>> [TPCC[int(tpcc_points(o, r, np.array(p)))] for p in ([3.0, 0.0], [1.0, 0.5])]
    ['dsb', 'csl']
    """
    o = np.asarray(origin, dtype=float)
    r = np.asarray(relatum, dtype=float)
    c = np.asarray(referent, dtype=float)
    base = np.sqrt((o[..., 0] - r[..., 0]) ** 2 + (o[..., 1] - r[..., 1]) ** 2)
    dist = np.sqrt((c[..., 0] - r[..., 0]) ** 2 + (c[..., 1] - r[..., 1]) ** 2)
    far = (dist > base).astype(np.int64)
    angle_ba = _positive_angle(np.arctan2(r[..., 1] - o[..., 1], r[..., 0] - o[..., 0]))
    angle_cb = _positive_angle(np.arctan2(c[..., 1] - r[..., 1], c[..., 0] - r[..., 0]))
    alpha = _positive_angle(angle_cb - angle_ba)
    sector = (alpha / _PARTITION).astype(np.int64) % 8
    s = np.abs(np.sin(alpha))
    straight = ((s < _STRAIGHT_LOW) | (s > _STRAIGHT_HIGH)).astype(np.int64)
    out = _code_table()[far, sector, straight]
    out = np.where(dist == 0, np.int8(TPCC.index("sam")), out).astype(np.int8)
    # on a sector edge or a straightness threshold, decide with libm as QSRlib does
    edge = near_edge(alpha / _PARTITION) | near_value(s, _STRAIGHT_LOW) | near_value(s, _STRAIGHT_HIGH)
    return redecide(out, edge & (dist != 0), _tpcc_index, (o, r, c))


def _tpcc_index(origin, relatum, referent) -> int:
    return TPCC.index(tpcc_point_scalar(origin, relatum, referent))


def tpcc_point_scalar(
    origin: tuple[float, float], relatum: tuple[float, float], referent: tuple[float, float]
) -> str:
    """One triple of :func:`tpcc_points` in plain Python."""
    base = math.sqrt((origin[0] - relatum[0]) ** 2 + (origin[1] - relatum[1]) ** 2)
    dist = math.sqrt((referent[0] - relatum[0]) ** 2 + (referent[1] - relatum[1]) ** 2)
    if dist == 0:
        return "sam"
    letter = "d" if dist > base else "c"
    angle_ba = math.atan2(relatum[1] - origin[1], relatum[0] - origin[0]) % _TWO_PI
    angle_cb = math.atan2(referent[1] - relatum[1], referent[0] - relatum[0]) % _TWO_PI
    alpha = (angle_cb - angle_ba) % _TWO_PI
    name = _SECTORS[int(alpha / _PARTITION) % 8]
    s = abs(math.sin(alpha))
    if s < _STRAIGHT_LOW or s > _STRAIGHT_HIGH:
        return letter + "s" + name[1]
    return letter + name


def deictic_bearing(
    observer_xy: np.ndarray, relatum_xy: np.ndarray, referent_xy: np.ndarray
) -> np.ndarray:
    """Bearing (degrees ccw in [0, 360)) of the referent seen from the relatum, against the
    observer's line of sight to the relatum (0 = straight beyond the relatum)."""
    o = np.asarray(observer_xy, dtype=float)
    r = np.asarray(relatum_xy, dtype=float)
    c = np.asarray(referent_xy, dtype=float)
    sight = np.degrees(np.arctan2(r[..., 1] - o[..., 1], r[..., 0] - o[..., 0]))
    to_ref = np.degrees(np.arctan2(c[..., 1] - r[..., 1], c[..., 0] - r[..., 0]))
    beta = np.array(np.mod(to_ref - sight, 360.0), dtype=float)
    # sector edges (4 or 8 sectors) are multiples of 22.5 degrees: decide those with libm
    return redecide(beta, near_edge(beta / 22.5), _deictic_libm, (o, r, c))


def _deictic_libm(origin, relatum, referent) -> float:
    sight = bearing_deg_libm(relatum[1] - origin[1], relatum[0] - origin[0])
    to_ref = bearing_deg_libm(referent[1] - relatum[1], referent[0] - relatum[0])
    return (to_ref - sight) % 360.0
