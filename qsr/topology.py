"""Topology: the Region Connection Calculi RCC2, RCC4, RCC5 and RCC8 (thesis 3.1.2, 6.2.1).

Relations of a target region *a* with respect to a ground region *b*:

=========  ===================================================================
``dc``     disconnected: the closed regions share no point
``ec``     externally connected: they touch along boundaries, interiors apart
``po``     partially overlapping
``eq``     equal
``tpp``    *a* is a tangential proper part of *b* (inside, touching b's boundary)
``ntpp``   *a* is a non-tangential proper part of *b* (strictly inside)
``tppi``   *b* is a tangential proper part of *a* (converse of tpp)
``ntppi``  *b* is a non-tangential proper part of *a*
=========  ===================================================================

The coarser calculi are fixed projections of RCC8, exactly as in QSRlib:

- RCC2: ``dc`` = {dc}; ``c`` (connected) = everything else.
- RCC5: ``dr`` (discrete) = {dc, ec}; ``po``; ``pp`` = {tpp, ntpp}; ``ppi`` = {tppi, ntppi};
  ``eq``.
- RCC4 (QSRlib's definition, which differs from textbook RCC5-like variants):
  ``dc`` = {dc}; ``po`` = {ec, po}; ``pp`` = {tpp, ntpp, eq}; ``ppi`` = {tppi, ntppi}.

Two evaluation modes:

- :func:`rcc8_boxes` -- QSRlib-compatible and vectorised, on axis-aligned boxes
  ``(minx, miny, maxx, maxy)`` with closed intervals and exact float comparisons
  (QSRlib's quantisation factor 0). On boxes it coincides with exact RCC8.
- :func:`rcc8_exact` -- on arbitrary shapely geometries through their DE-9IM matrix.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

__all__ = [
    "RCC8",
    "RCC5",
    "RCC4",
    "RCC2",
    "RCC_PROJECTIONS",
    "RCC8_CONVERSE",
    "rcc8_boxes",
    "rcc8_box_scalar",
    "rcc8_exact",
    "rcc8_exact_many",
    "project_rcc8",
]

RCC8: tuple[str, ...] = ("dc", "ec", "po", "eq", "tpp", "ntpp", "tppi", "ntppi")
"""The eight RCC8 relations; :func:`rcc8_boxes` returns indices into this tuple."""

RCC5: tuple[str, ...] = ("dr", "po", "pp", "ppi", "eq")
"""RCC5 relations (QSRlib order)."""

RCC4: tuple[str, ...] = ("dc", "po", "pp", "ppi")
"""RCC4 relations as QSRlib defines them (ec counts as po, eq as pp)."""

RCC2: tuple[str, ...] = ("dc", "c")
"""RCC2 relations: disconnected or connected."""

RCC8_CONVERSE: Mapping[str, str] = MappingProxyType({
    "dc": "dc",
    "ec": "ec",
    "po": "po",
    "eq": "eq",
    "tpp": "tppi",
    "ntpp": "ntppi",
    "tppi": "tpp",
    "ntppi": "ntpp",
})
"""rel(a, b) -> rel(b, a)."""

RCC_PROJECTIONS: Mapping[str, Mapping[str, str]] = MappingProxyType({
    "rcc8": {r: r for r in RCC8},
    "rcc5": {
        "dc": "dr", "ec": "dr", "po": "po", "eq": "eq",
        "tpp": "pp", "ntpp": "pp", "tppi": "ppi", "ntppi": "ppi",
    },
    "rcc4": {
        "dc": "dc", "ec": "po", "po": "po", "eq": "pp",
        "tpp": "pp", "ntpp": "pp", "tppi": "ppi", "ntppi": "ppi",
    },
    "rcc2": {r: ("dc" if r == "dc" else "c") for r in RCC8},
})  # fmt: skip
"""For each RCC calculus, the RCC8 relation -> its relation."""


def project_rcc8(codes: np.ndarray, calculus: str) -> tuple[np.ndarray, tuple[str, ...]]:
    """Map RCC8 codes (indices into :data:`RCC8`) to codes of ``calculus`` (rcc2/4/5/8).

    Returns the new codes and the relation names they index.
    """
    names = {"rcc8": RCC8, "rcc5": RCC5, "rcc4": RCC4, "rcc2": RCC2}[calculus]
    table = np.array([names.index(RCC_PROJECTIONS[calculus][r]) for r in RCC8], dtype=np.int8)
    return table[codes], names


def rcc8_boxes(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """RCC8 of boxes ``a`` with respect to boxes ``b``, vectorised (QSRlib-compatible).

    ``a`` and ``b`` are broadcastable arrays ``(..., 4)`` of ``(minx, miny, maxx, maxy)``;
    the result holds indices into :data:`RCC8`.

    >>> boxes = np.array([[0, 0, 2, 2], [2, 0, 4, 2], [0.5, 0.5, 1, 1]], dtype=float)
    >>> [RCC8[c] for c in rcc8_boxes(boxes[:, None], boxes[None, 0])[:, 0]]
    ['eq', 'ec', 'ntpp']
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    ax, ay, bx, by = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    cx, cy, dx, dy = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    eq = (ax == cx) & (ay == cy) & (bx == dx) & (by == dy)
    dc = (ax > dx) | (bx < cx) | (ay > dy) | (by < cy)
    a_in_b = (ax >= cx) & (ay >= cy) & (bx <= dx) & (by <= dy)
    b_in_a = (ax <= cx) & (ay <= cy) & (bx >= dx) & (by >= dy)
    # a shared edge coordinate makes containment tangential
    shared = (
        (ax == cx) | (ax == dx) | (bx == cx) | (bx == dx)
        | (ay == cy) | (ay == dy) | (by == cy) | (by == dy)
    )  # fmt: skip
    # not dc, so the boxes meet on both axes; meeting only at an edge is external contact
    ec = (cx == bx) | (dx == ax) | (cy == by) | (dy == ay)
    out = np.full(np.broadcast(ax, cx).shape, 2, dtype=np.int8)  # po
    # assign from the weakest to the strongest condition so the strongest wins
    out[ec] = 1
    out[b_in_a] = 7
    out[a_in_b] = 5
    out[b_in_a & shared] = 6
    out[a_in_b & shared] = 4
    out[dc] = 0
    out[eq] = 3
    return out


def rcc8_box_scalar(a: Sequence[float], b: Sequence[float]) -> str:
    """RCC8 of one box with respect to another, in plain Python (the per-pair reference
    that :func:`rcc8_boxes` vectorises; used as the in-run baseline of the benchmark).

    >>> rcc8_box_scalar((0, 0, 1, 1), (1, 0, 2, 1))
    'ec'
    """
    ax, ay, bx, by = a
    cx, cy, dx, dy = b
    if ax == cx and ay == cy and bx == dx and by == dy:
        return "eq"
    if ax > dx or bx < cx or ay > dy or by < cy:
        return "dc"
    shared = ax in (cx, dx) or bx in (cx, dx) or ay in (cy, dy) or by in (cy, dy)
    if ax >= cx and ay >= cy and bx <= dx and by <= dy:
        return "tpp" if shared else "ntpp"
    if ax <= cx and ay <= cy and bx >= dx and by >= dy:
        return "tppi" if shared else "ntppi"
    if cx == bx or dx == ax or cy == by or dy == ay:
        return "ec"
    return "po"


def _rcc8_from_de9im(matrix: str) -> str:
    # DE-9IM order: II IB IE / BI BB BE / EI EB EE
    ii, ib, ie, bi, bb, be, ei, eb, _ = matrix
    if ii == "F":
        return "ec" if (ib != "F" or bi != "F" or bb != "F") else "dc"
    a_in_b = ie == "F" and be == "F"
    b_in_a = ei == "F" and eb == "F"
    if a_in_b and b_in_a:
        return "eq"
    if a_in_b:
        return "tpp" if (bb != "F" or ib != "F") else "ntpp"
    if b_in_a:
        return "tppi" if (bb != "F" or bi != "F") else "ntppi"
    return "po"


def rcc8_exact(a: BaseGeometry, b: BaseGeometry) -> str:
    """Exact RCC8 of geometry ``a`` with respect to ``b`` from their DE-9IM matrix.

    >>> from shapely import Polygon
    >>> tri = Polygon([(0, 0), (4, 0), (0, 4)])
    >>> rcc8_exact(Polygon([(0, 0), (1, 0), (0, 1)]), tri), rcc8_exact(tri, tri)
    ('tpp', 'eq')
    """
    return _rcc8_from_de9im(a.relate(b))


def rcc8_exact_many(a: Sequence[BaseGeometry], b: Sequence[BaseGeometry]) -> list[str]:
    """:func:`rcc8_exact` over two equally long (or broadcastable) sequences of geometries."""
    matrices = shapely.relate(np.asarray(a, dtype=object), np.asarray(b, dtype=object))
    return [_rcc8_from_de9im(m) for m in np.atleast_1d(matrices)]
