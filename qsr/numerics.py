"""CPU-independent sector decisions: the vectorised calculi agree with plain libm.

numpy's SIMD ``arctan2`` and ``sin`` (the AVX-512 paths of numpy >= 2) may differ from the
C library's in the last bit. A qualitative relation is a *decision* on such a value (which
sector an angle falls in, whether ``|sin alpha|`` passes a threshold), and a decision on a
value that sits on the edge -- which integer coordinates make common: a 45-degree diagonal,
two bearings whose difference is exactly 45 degrees -- then depends on the CPU.

The fix: the vectorised path computes everything with numpy, then re-decides, with the
scalar ``math`` functions (libm, the arithmetic QSRlib itself uses), every element whose
value lies within :data:`EDGE_TOL` of a decision edge. Far from an edge, a few ulps cannot
change the decision; near one, the result is the scalar path's, on every CPU.

>>> import numpy as np
>>> near_edge(np.array([2.0, 2.0 + 1e-13, 2.4]))
array([ True,  True, False])
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["EDGE_TOL", "near_edge", "near_value", "redecide", "bearing_deg_libm"]

EDGE_TOL = 1e-9
"""Half-width of the band around a decision edge (in the decision's own units: sector
widths, or the threshold's scale) re-decided with libm; SIMD and libm differ by ~1e-15."""


def near_edge(q: np.ndarray, tol: float = EDGE_TOL) -> np.ndarray:
    """Where ``q`` (a value in units of the sector width, edges at the integers) lies
    within ``tol`` of an edge."""
    q = np.asarray(q, dtype=float)
    return np.abs(q - np.rint(q)) <= tol


def near_value(x: np.ndarray, value: float, tol: float = EDGE_TOL) -> np.ndarray:
    """Where ``x`` lies within ``tol`` (relative to ``max(1, |value|)``) of a threshold."""
    return np.abs(np.asarray(x, dtype=float) - value) <= tol * max(1.0, abs(value))


def redecide(
    out: np.ndarray,
    mask: np.ndarray,
    scalar: Callable[..., object],
    points: tuple[np.ndarray, ...],
    values: tuple[np.ndarray | float, ...] = (),
) -> np.ndarray:
    """``out`` with every element under ``mask`` replaced by ``scalar(*pts, *vals)``: the
    ``points`` (``(..., 2)`` arrays) as ``(x, y)`` tuples and the ``values`` as floats at
    that element, each broadcast to ``out``'s shape. Modifies ``out`` in place."""
    if not mask.any():
        return out
    shape = out.shape
    pts = [np.broadcast_to(np.asarray(p, dtype=float), shape + (2,)) for p in points]
    vals = [np.broadcast_to(np.asarray(v, dtype=float), shape) for v in values]
    where = [()] if mask.ndim == 0 else zip(*np.nonzero(mask))
    for idx in where:
        args = [tuple(p[idx].tolist()) for p in pts] + [float(v[idx]) for v in vals]
        out[idx] = scalar(*args)
    return out


def bearing_deg_libm(dy: float, dx: float) -> float:
    """``degrees(atan2(dy, dx))`` with libm, as :func:`numpy.degrees` of
    :func:`numpy.arctan2` computes it (``x * (180 / pi)``)."""
    return math.atan2(dy, dx) * (180.0 / math.pi)
