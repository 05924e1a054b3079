"""Qualitative distance: absolute bands (QSRlib's ``argd``) and bands relative to the
objects' size (thesis 3.1.2, 6.2.1: "the yellow platform next to the wall"; Fig. 6.4,
"distances are highlighted with circles of different colors").

``argd`` -- absolute bands on the Euclidean distance between centres. Bands are ordered
``(name, upper threshold)`` pairs; the relation is the first band whose threshold is
``>= d`` (closed upper bounds, as QSRlib), and the last band beyond every threshold.
QSRlib's defaults for the golden files: ``close=10, near=20, far=30, veryfar=40``.

``reld`` -- bands relative to the objects' size, on the *gap* between footprints (0 when
they touch or overlap). With ``N`` the near limit of the pair (:meth:`DistanceModel.near_limit`):

=============  ==========================================
``touching``   gap <= ``contact`` (default 0.02 m)
``close``      gap <= N / 2
``near``       gap <= N
``medium``     gap <= ``far_factor`` * N (default 3 N)
``far``        beyond
=============  ==========================================

``N = near_min + near_factor * min(max(size(a), size(b)), scale_cap)`` with ``size`` =
``sqrt(area)`` (0 for points and lines): two cups must be closer than a cup and a table to
count as near; a room or a ring of walls does not inflate the band beyond ``scale_cap``.

Relations built on it: ``near`` (= ``by``, ``close_to``): gap <= N, margin ``(N - gap) / N``;
``far_from``: gap > far limit, margin ``(gap - F) / F``; ``next_to``: near and neither
on nor in (either way round) -- see :mod:`qsr.support`.
Distances are symmetric, so every band relation is its own converse.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from shapely.geometry.base import BaseGeometry

from qsr.base import region_size
from qsr.errors import QSRValueError

__all__ = [
    "ARGD_DEFAULT",
    "RELD",
    "ArgdBands",
    "DistanceModel",
    "argd_codes",
    "box_gaps",
    "box_sizes",
    "centre_distances",
    "reld_codes",
]


@dataclass(frozen=True)
class ArgdBands:
    """Absolute distance bands for ``argd``: names and increasing upper thresholds.

    >>> bands = ArgdBands.parse("close=10,near=20,far=30,veryfar=40")
    >>> bands.relation(20.0), bands.relation(20.5), bands.relation(99.0)
    ('near', 'far', 'veryfar')
    """

    names: tuple[str, ...]
    thresholds: tuple[float, ...]

    def __post_init__(self) -> None:
        if not self.names or len(self.names) != len(self.thresholds):
            raise QSRValueError("argd: give at least one band, each as name=threshold")
        if len(set(self.names)) != len(self.names):
            raise QSRValueError("argd: band names must be distinct")
        if any(b <= a for a, b in zip(self.thresholds, self.thresholds[1:])):
            raise QSRValueError("argd: thresholds must increase strictly")

    @classmethod
    def parse(cls, text: str) -> ArgdBands:
        """Bands from ``"name=threshold,..."`` (any order; sorted by threshold)."""
        pairs: list[tuple[float, str]] = []
        for item in text.split(","):
            name, sep, value = item.strip().partition("=")
            try:
                threshold = float(value)
            except ValueError:
                threshold = float("nan")
            if not sep or not name.strip() or not np.isfinite(threshold):
                raise QSRValueError(
                    f"argd: {item.strip()!r} is not name=number (e.g. close=10,near=20)"
                )
            pairs.append((threshold, name.strip()))
        pairs.sort()
        return cls(tuple(n for _, n in pairs), tuple(t for t, _ in pairs))

    @classmethod
    def from_mapping(cls, mapping: dict[str, float]) -> ArgdBands:
        """Bands from ``{"close": 10.0, ...}`` (QSRlib's ``qsr_relations_and_values``)."""
        try:
            items = sorted((float(v), str(k)) for k, v in mapping.items())
        except (TypeError, ValueError) as exc:
            raise QSRValueError(f"argd: thresholds must be numbers ({exc})") from None
        return cls(tuple(n for _, n in items), tuple(t for t, _ in items))

    def relation(self, distance: float) -> str:
        """The band of one distance."""
        return self.names[int(argd_codes(np.asarray(distance), self))]


ARGD_DEFAULT = ArgdBands(("close", "near", "far", "veryfar"), (10.0, 20.0, 30.0, 40.0))
"""The thresholds QSRlib used for its golden ``argd`` files."""

RELD: tuple[str, ...] = ("touching", "close", "near", "medium", "far")
"""The relative distance bands of ``reld``, nearest first."""


def argd_codes(distance: np.ndarray, bands: ArgdBands = ARGD_DEFAULT) -> np.ndarray:
    """Band indices (into ``bands.names``) of distances, vectorised."""
    idx = np.searchsorted(np.asarray(bands.thresholds), np.asarray(distance), side="left")
    return np.minimum(idx, len(bands.names) - 1).astype(np.int8)


@dataclass(frozen=True)
class DistanceModel:
    """Parameters of the relative distance bands (metres and factors of the pair's size).

    >>> m = DistanceModel()
    >>> round(m.near_limit(1.0, 0.0), 3), round(m.far_limit(1.0, 0.0), 3)
    (0.8, 2.4)
    """

    contact: float = 0.02
    near_min: float = 0.3
    near_factor: float = 0.5
    scale_cap: float = 1.5
    far_factor: float = 3.0

    def __post_init__(self) -> None:
        values = (self.contact, self.near_min, self.near_factor, self.scale_cap)
        if min(values) < 0 or self.near_min <= 0 or self.far_factor <= 1:
            raise QSRValueError(
                "distance model: contact, near_factor, scale_cap >= 0, near_min > 0, far_factor > 1"
            )

    def near_limit(self, size_a: float, size_b: float) -> float:
        """The near limit N of a pair with these sizes (``sqrt(area)``)."""
        return self.near_min + self.near_factor * min(max(size_a, size_b), self.scale_cap)

    def far_limit(self, size_a: float, size_b: float) -> float:
        """The far limit F = ``far_factor`` * N."""
        return self.far_factor * self.near_limit(size_a, size_b)

    def max_near_limit(self) -> float:
        """The largest near limit any pair can have (for index pre-filtering)."""
        return self.near_min + self.near_factor * self.scale_cap

    def band(self, gap: float, size_a: float, size_b: float) -> str:
        """The ``reld`` band of a gap (the scalar twin of :func:`reld_codes`)."""
        near = self.near_limit(size_a, size_b)
        if gap <= self.contact:
            return RELD[0]
        if gap <= near / 2:
            return RELD[1]
        if gap <= near:
            return RELD[2]
        return RELD[3] if gap <= self.far_factor * near else RELD[4]

    def gap_and_sizes(self, a: BaseGeometry, b: BaseGeometry) -> tuple[float, float, float]:
        """Gap (shapely distance) and sizes of two geometries."""
        return float(a.distance(b)), region_size(a), region_size(b)


def reld_codes(
    gap: np.ndarray, size_a: np.ndarray, size_b: np.ndarray, model: DistanceModel = DistanceModel()
) -> np.ndarray:
    """``reld`` band indices (into :data:`RELD`) of gaps, vectorised."""
    scale = np.minimum(np.maximum(size_a, size_b), model.scale_cap)
    near = model.near_min + model.near_factor * scale
    gap = np.asarray(gap, dtype=float)
    conditions = [gap <= model.contact, gap <= near / 2, gap <= near, gap <= model.far_factor * near]
    return np.select(conditions, [0, 1, 2, 3], default=4).astype(np.int8)


def box_gaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Euclidean gaps between axis-aligned boxes ``(..., 4)``, 0 when they touch or overlap."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    gx = np.maximum(0.0, np.maximum(b[..., 0] - a[..., 2], a[..., 0] - b[..., 2]))
    gy = np.maximum(0.0, np.maximum(b[..., 1] - a[..., 3], a[..., 1] - b[..., 3]))
    return np.hypot(gx, gy)


def box_sizes(boxes: np.ndarray) -> np.ndarray:
    """``sqrt(area)`` of boxes ``(..., 4)``."""
    b = np.asarray(boxes, dtype=float)
    return np.sqrt((b[..., 2] - b[..., 0]) * (b[..., 3] - b[..., 1]))


def centre_distances(a: Sequence[float] | np.ndarray, b: Sequence[float] | np.ndarray) -> np.ndarray:
    """Euclidean distances between points ``(..., 2)`` (QSRlib's ``argd`` measure)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return np.sqrt((a[..., 0] - b[..., 0]) ** 2 + (a[..., 1] - b[..., 1]) ** 2)
