"""Approximation functions: geometry M_s to spatial predicates P_s (thesis 4.1.3, 6.1.2).

An approximation function discretises the metric map so that semantically relevant
geometry can be stated as logical predicates "without loss of spatial reference" (6.1.2).
Each one is registered by name and builds an :class:`Abstraction` of a metric map:

``bbox``
    the axis-aligned bounding box in R; P_s is ``bbox(E, Xmin, Ymin, Xmax, Ymax)``; the map
    itself is abstracted as the bounding boxes of its connected occupied components.
``grid``
    a fixed grid of square cells (``cell_size`` metres) anchored at the map origin;
    P_s is ``in_cell(E, I, J)`` for every cell the geometry overlaps.
``agrid``
    the **A-Grid** of Capobianco et al. (thesis [20], Fig. 6.3): a non-uniform grid, still a
    matrix indexed by ``(I, J)``, whose lines follow the occupied structure of the map. The
    construction follows Fig. 6.3 -- metric map, wall lines, grid: (1) the lines of the map
    are found as the columns (rows) that hold a vertical (horizontal) run of occupied cells
    at least ``min_wall`` metres long (an axis-aligned Hough transform); (2) both faces of
    every band of such lines become grid lines, so walls get thin cells of their own and
    room cells stop exactly at the walls; (3) lines closer than ``min_cell`` merge; (4) an
    interval longer than ``max_cell`` is split evenly. P_s is ``in_cell(E, I, J)``.

The **structural bias** (Def. 4.4) is measured as 6.1.2 prescribes: insert ground-truth
entities, back-project their P_s to the metric space (the union of their cells, or the
box) and compare its size with the true size: ``bias = area(back-projection) / area - 1``
(the thesis reports 57% ± 18.5 for the A-Grid). The **compression rate** is
``1 - cells / (width * height)`` against the metric map (thesis: about 98.5%).
:func:`measure` returns both; :func:`generate_floor_plan` makes seeded test worlds.

>>> import numpy as np
>>> from kbengine.semantic_map.metric_map import MetricMap
>>> m = MetricMap(np.zeros((40, 40), dtype=np.int16), 0.05)
>>> a = build("grid", m, cell_size=0.5)
>>> a.cells, sorted(a.cover(box(0.1, 0.1, 0.6, 0.3)))
(16, [(0, 0), (1, 0)])
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import shapely
from shapely.geometry import Point, box
from shapely.ops import unary_union

from kbengine.errors import KBInputError, KBValueError
from kbengine.semantic_map.frames import Transform2D
from kbengine.semantic_map.metric_map import OCCUPIED, MetricMap

__all__ = [
    "APPROXIMATIONS",
    "Abstraction",
    "ApproximationInfo",
    "BoundingBoxes",
    "FloorPlan",
    "Measurement",
    "RectilinearGrid",
    "agrid_edges",
    "build",
    "generate_floor_plan",
    "measure",
    "render_png",
    "structural_bias",
]

Fact = tuple[Any, ...]


class Abstraction:
    """The discretisation of one metric map by one approximation function (thesis 6.1.2).

    ``cover(geometry)`` gives the keys that stand for a geometry; ``facts`` the P_s
    predicates of an entity; ``back_project`` turns keys back into a geometry of R.
    """

    method: str = ""

    @property
    def cells(self) -> int:
        """Number of elements the abstraction of the whole metric map has."""
        raise NotImplementedError

    def compression(self, metric: MetricMap | None) -> float | None:
        """``1 - cells / (width * height)``, or None without a metric map."""
        if metric is None or metric.data.size == 0:
            return None
        return 1.0 - self.cells / float(metric.data.size)

    def cover(self, geometry: shapely.Geometry) -> list[tuple[Any, ...]]:
        """The keys (cells or boxes) representing ``geometry``."""
        raise NotImplementedError

    def facts(self, entity: str, geometry: shapely.Geometry) -> list[Fact]:
        """The P_s predicates of ``entity`` with geometry ``geometry``."""
        raise NotImplementedError

    def back_project(self, keys: Iterable[tuple[Any, ...]]) -> shapely.Geometry:
        """The region of R that the keys stand for."""
        raise NotImplementedError

    def keys_of_facts(self, facts: Iterable[Fact]) -> list[tuple[Any, ...]]:
        """The keys encoded in P_s facts (inverse of :meth:`facts`)."""
        raise NotImplementedError

    def outlines(self) -> list[shapely.Geometry]:
        """Polygons of the abstraction of the map, for drawing."""
        raise NotImplementedError

    def describe(self) -> dict[str, Any]:
        """Parameters, for files and ``--json``."""
        return {"method": self.method}


# --------------------------------------------------------------------------- grids


@dataclass
class RectilinearGrid(Abstraction):
    """A matrix of cells with column edges ``xs`` and row edges ``ys`` (grid metres).

    Used by ``grid`` (regular edges, unbounded: cells outside the map keep counting) and
    ``agrid`` (edges from the map's structure, bounded by the map). ``to_map`` places the
    grid in R (the metric map's origin).
    """

    xs: np.ndarray
    ys: np.ndarray
    to_map: Transform2D = field(default_factory=Transform2D.identity)
    method: str = "agrid"
    regular: float | None = None  # cell size of an unbounded regular grid
    params: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.xs = np.asarray(self.xs, dtype=float)
        self.ys = np.asarray(self.ys, dtype=float)
        self._from_map = self.to_map.inverse()

    @property
    def cells(self) -> int:
        return (len(self.xs) - 1) * (len(self.ys) - 1)

    def _local(self, geometry: shapely.Geometry) -> shapely.Geometry:
        return geometry if self.to_map.is_identity() else self._from_map.apply_geometry(geometry)

    def _index_range(self, lo: float, hi: float, edges: np.ndarray) -> tuple[int, int]:
        if self.regular is not None:
            s = self.regular
            return math.floor(lo / s), math.floor(hi / s) + 1
        n = len(edges) - 1
        a = int(np.searchsorted(edges, lo, side="right")) - 1
        b = int(np.searchsorted(edges, hi, side="left"))
        return max(a, 0), min(max(b, a + 1), n)

    def _edge(self, k: int, edges: np.ndarray) -> float:
        return k * self.regular if self.regular is not None else float(edges[k])

    def cell_box(self, i: int, j: int) -> shapely.Geometry:
        """Grid-frame box of cell ``(i, j)``."""
        return box(
            self._edge(i, self.xs), self._edge(j, self.ys), self._edge(i + 1, self.xs), self._edge(j + 1, self.ys)
        )

    def cover(self, geometry: shapely.Geometry) -> list[tuple[Any, ...]]:
        g = self._local(geometry)
        if g.is_empty:
            return []
        x0, y0, x1, y1 = g.bounds
        i0, i1 = self._index_range(x0, x1, self.xs)
        j0, j1 = self._index_range(y0, y1, self.ys)
        if i1 <= i0 or j1 <= j0:
            return []
        if isinstance(g, Point):
            i, j = i0, j0
            if self.regular is None and not (
                self.xs[0] <= g.x <= self.xs[-1] and self.ys[0] <= g.y <= self.ys[-1]
            ):
                return []
            return [(i, j)]
        ii, jj = np.meshgrid(np.arange(i0, i1), np.arange(j0, j1), indexing="ij")
        ii, jj = ii.ravel(), jj.ravel()
        if self.regular is not None:
            s = self.regular
            boxes = shapely.box(ii * s, jj * s, (ii + 1) * s, (jj + 1) * s)
        else:
            boxes = shapely.box(self.xs[ii], self.ys[jj], self.xs[ii + 1], self.ys[jj + 1])
        if g.area > 0:
            keep = shapely.area(shapely.intersection(boxes, g)) > 1e-12
        else:
            hit = shapely.intersection(boxes, g)
            keep = shapely.length(hit) > 1e-12
            if not keep.any():
                keep = shapely.intersects(boxes, g)
        return [(int(i), int(j)) for i, j in zip(ii[keep], jj[keep])]

    def facts(self, entity: str, geometry: shapely.Geometry) -> list[Fact]:
        return [("in_cell", entity, i, j) for i, j in self.cover(geometry)]

    def keys_of_facts(self, facts: Iterable[Fact]) -> list[tuple[Any, ...]]:
        return [(int(f[2]), int(f[3])) for f in facts if f[0] == "in_cell"]

    def back_project(self, keys: Iterable[tuple[Any, ...]]) -> shapely.Geometry:
        boxes = [self.cell_box(i, j) for i, j in keys]
        if not boxes:
            return shapely.GeometryCollection()
        merged = unary_union(boxes)
        return merged if self.to_map.is_identity() else self.to_map.apply_geometry(merged)

    def outlines(self) -> list[shapely.Geometry]:
        return [self.back_project([(i, j)]) for i in range(len(self.xs) - 1) for j in range(len(self.ys) - 1)]

    def describe(self) -> dict[str, Any]:
        return {"method": self.method, "columns": len(self.xs) - 1, "rows": len(self.ys) - 1, **self.params}


# --------------------------------------------------------------------------- bounding boxes


@dataclass
class BoundingBoxes(Abstraction):
    """Axis-aligned bounding boxes in R; the map is abstracted as its occupied components' boxes."""

    components: list[tuple[float, float, float, float]] = field(default_factory=list)
    method: str = "bbox"

    @property
    def cells(self) -> int:
        return len(self.components)

    def cover(self, geometry: shapely.Geometry) -> list[tuple[Any, ...]]:
        if geometry.is_empty:
            return []
        return [tuple(float(v) for v in geometry.bounds)]

    def facts(self, entity: str, geometry: shapely.Geometry) -> list[Fact]:
        return [("bbox", entity, *key) for key in self.cover(geometry)]

    def keys_of_facts(self, facts: Iterable[Fact]) -> list[tuple[Any, ...]]:
        return [tuple(float(v) for v in f[2:6]) for f in facts if f[0] == "bbox"]

    def back_project(self, keys: Iterable[tuple[Any, ...]]) -> shapely.Geometry:
        boxes = [box(*k) for k in keys]
        return unary_union(boxes) if boxes else shapely.GeometryCollection()

    def outlines(self) -> list[shapely.Geometry]:
        return [box(*c) for c in self.components]


# --------------------------------------------------------------------------- builders


def _positive(params: Mapping[str, Any], key: str, default: float) -> float:
    value = params.get(key, default)
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise KBValueError(f"approximation parameter {key!r} must be a number, got {value!r}") from None
    if not (math.isfinite(number) and number > 0):
        raise KBValueError(f"approximation parameter {key!r} must be positive, got {value!r}")
    return number


def _longest_runs(mask: np.ndarray) -> np.ndarray:
    """Longest run of True along axis 0, for every column."""
    h, w = mask.shape
    padded = np.zeros((h + 2, w), dtype=np.int8)
    padded[1:-1] = mask
    d = np.diff(padded, axis=0)
    sr, sc = np.nonzero(d == 1)
    er, ec = np.nonzero(d == -1)
    so, eo = np.lexsort((sr, sc)), np.lexsort((er, ec))
    lengths = er[eo] - sr[so]
    best = np.zeros(w, dtype=np.int64)
    np.maximum.at(best, sc[so], lengths)
    return best


def _axis_edges(wall: np.ndarray, n: int, min_px: int, max_px: int) -> np.ndarray:
    """Grid lines (pixel indices) along one axis from the wall-line mask of that axis."""
    cuts = {0, n}
    padded = np.concatenate([[0], wall.astype(np.int8), [0]])
    d = np.diff(padded)
    cuts.update(np.nonzero(d != 0)[0].tolist())  # both faces of every band of wall lines
    kept: list[int] = []
    for c in sorted(cuts):
        if not kept or c - kept[-1] >= min_px:
            kept.append(c)
        elif c == n:
            kept[-1] = n
    if kept[0] != 0:
        kept.insert(0, 0)
    if kept[-1] != n:
        kept.append(n)
    edges: list[int] = [kept[0]]
    for a, b in zip(kept, kept[1:]):
        parts = max(1, math.ceil((b - a) / max_px))
        edges.extend(round(a + (b - a) * k / parts) for k in range(1, parts + 1))
    return np.unique(np.asarray(edges, dtype=np.int64))


def agrid_edges(
    metric: MetricMap, *, max_cell: float = 0.5, min_cell: float = 0.1, min_wall: float = 0.5
) -> tuple[np.ndarray, np.ndarray]:
    """Column and row edges (pixel indices) of the A-Grid of a metric map (thesis Fig. 6.3)."""
    r = metric.resolution
    occ = metric.occupied_mask()
    min_wall_px = max(1, round(min_wall / r))
    max_px = max(1, round(max_cell / r))
    min_px = max(1, round(min_cell / r))
    vertical = _longest_runs(occ) >= min_wall_px  # columns holding a vertical wall line
    horizontal = _longest_runs(occ.T) >= min_wall_px  # rows holding a horizontal one
    return (
        _axis_edges(vertical, metric.width, min_px, max_px),
        _axis_edges(horizontal, metric.height, min_px, max_px),
    )


def _build_agrid(metric: MetricMap | None, params: Mapping[str, Any]) -> Abstraction:
    if metric is None:
        raise KBValueError("the A-Grid needs a metric map to follow (agrid)")
    p = {
        "max_cell": _positive(params, "max_cell", 0.5),
        "min_cell": _positive(params, "min_cell", 0.1),
        "min_wall": _positive(params, "min_wall", 0.5),
    }
    xs, ys = agrid_edges(metric, **p)
    r = metric.resolution
    return RectilinearGrid(xs * r, ys * r, metric.grid_to_map, "agrid", None, p)


def _build_grid(metric: MetricMap | None, params: Mapping[str, Any]) -> Abstraction:
    size = _positive(params, "cell_size", 0.5)
    if metric is None:
        return RectilinearGrid(np.array([0.0, size]), np.array([0.0, size]), Transform2D(), "grid", size, {"cell_size": size})
    w, h = metric.width * metric.resolution, metric.height * metric.resolution
    nx, ny = max(1, math.ceil(w / size - 1e-9)), max(1, math.ceil(h / size - 1e-9))
    return RectilinearGrid(
        np.arange(nx + 1) * size, np.arange(ny + 1) * size, metric.grid_to_map, "grid", size, {"cell_size": size}
    )


def _build_bbox(metric: MetricMap | None, params: Mapping[str, Any]) -> Abstraction:
    comps: list[tuple[float, float, float, float]] = []
    if metric is not None:
        from scipy import ndimage

        labels, _ = ndimage.label(metric.occupied_mask())
        for sl in ndimage.find_objects(labels):
            if sl is None:
                continue
            rows, cols = sl
            poly = metric.block_polygon(cols.start, rows.start, cols.stop, rows.stop)
            comps.append(tuple(float(v) for v in poly.bounds))  # type: ignore[arg-type]
    return BoundingBoxes(comps)


@dataclass(frozen=True)
class ApproximationInfo:
    """A registered approximation function: its name, what it needs, and its builder."""

    name: str
    description: str
    needs_metric_map: bool
    builder: Callable[[MetricMap | None, Mapping[str, Any]], Abstraction]
    parameters: tuple[str, ...]


#: The approximation functions by name (read-only).
APPROXIMATIONS: Mapping[str, ApproximationInfo] = MappingProxyType(
    {
        "bbox": ApproximationInfo("bbox", "axis-aligned bounding box", False, _build_bbox, ()),
        "grid": ApproximationInfo("grid", "fixed grid of square cells", False, _build_grid, ("cell_size",)),
        "agrid": ApproximationInfo(
            "agrid", "A-Grid: non-uniform grid following the occupied structure (thesis [20])", True,
            _build_agrid, ("max_cell", "min_cell", "min_wall"),
        ),
    }
)


def build(method: str, metric: MetricMap | None, **params: Any) -> Abstraction:
    """The abstraction of ``metric`` by the approximation registered as ``method``."""
    info = APPROXIMATIONS.get(method)
    if info is None:
        raise KBInputError(f"unknown approximation {method!r} (known: {', '.join(APPROXIMATIONS)})")
    unknown = sorted(set(params) - set(info.parameters))
    if unknown:
        raise KBInputError(f"approximation {method!r} has no parameter {unknown[0]!r}")
    return info.builder(metric, params)


# --------------------------------------------------------------------------- measuring


@dataclass
class Measurement:
    """Compression and structural bias of one approximation on one map (thesis 4.1.3, 6.1.2)."""

    method: str
    cells: int
    compression: float | None
    bias_mean: float
    bias_std: float
    biases: dict[str, float]
    seconds: float
    extent_bias_mean: float = 0.0
    extent_bias_std: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready figures (fractions, not percent)."""
        return {
            "method": self.method,
            "cells": self.cells,
            "compression": self.compression,
            "bias_mean": self.bias_mean,
            "bias_std": self.bias_std,
            "extent_bias_mean": self.extent_bias_mean,
            "extent_bias_std": self.extent_bias_std,
            "entities": len(self.biases),
            "seconds": self.seconds,
        }


def structural_bias(abstraction: Abstraction, geometry: shapely.Geometry) -> float | None:
    """``area(back-projection of P_s) / area(geometry) - 1`` (Def. 4.4, 6.1.2); None for points."""
    if geometry.is_empty or geometry.area <= 0:
        return None
    back = abstraction.back_project(abstraction.cover(geometry))
    return back.area / geometry.area - 1.0


def extent_bias(abstraction: Abstraction, geometry: shapely.Geometry) -> float | None:
    """The bias of the linear size: mean over x and y of ``extent(back-projection) / extent - 1``."""
    if geometry.is_empty or geometry.area <= 0:
        return None
    back = abstraction.back_project(abstraction.cover(geometry))
    if back.is_empty:
        return -1.0
    gx0, gy0, gx1, gy1 = geometry.bounds
    bx0, by0, bx1, by1 = back.bounds
    return ((bx1 - bx0) / (gx1 - gx0) + (by1 - by0) / (gy1 - gy0)) / 2.0 - 1.0


def measure(
    method: str,
    metric: MetricMap,
    entities: Mapping[str, shapely.Geometry] | Sequence[tuple[str, shapely.Geometry]],
    **params: Any,
) -> Measurement:
    """Build ``method`` on ``metric``, insert the ground-truth ``entities`` and measure.

    Returns the compression rate against the metric map and the structural bias (mean and
    standard deviation over the entities with an area), as 6.1.2 describes.
    """
    items = list(entities.items()) if isinstance(entities, Mapping) else list(entities)
    start = time.perf_counter()
    abstraction = build(method, metric, **params)
    seconds = time.perf_counter() - start
    biases: dict[str, float] = {}
    extents: list[float] = []
    for name, geom in items:
        b = structural_bias(abstraction, geom)
        if b is not None:
            biases[name] = b
            extents.append(extent_bias(abstraction, geom) or 0.0)
    values = np.array(list(biases.values()), dtype=float)
    ext = np.array(extents, dtype=float)
    return Measurement(
        method,
        abstraction.cells,
        abstraction.compression(metric),
        float(values.mean()) if values.size else 0.0,
        float(values.std()) if values.size else 0.0,
        biases,
        seconds,
        float(ext.mean()) if ext.size else 0.0,
        float(ext.std()) if ext.size else 0.0,
    )


# --------------------------------------------------------------------------- generated worlds


@dataclass
class FloorPlan:
    """A generated floor plan: its metric map and ground-truth entities (name -> (class, polygon))."""

    metric: MetricMap
    entities: dict[str, tuple[str, shapely.Geometry]]

    def geometries(self) -> dict[str, shapely.Geometry]:
        """Name -> polygon."""
        return {k: g for k, (_, g) in self.entities.items()}


def _raster(metric_data: np.ndarray, geom: shapely.Geometry, resolution: float) -> None:
    x0, y0, x1, y1 = geom.bounds
    i0, j0 = max(0, math.floor(x0 / resolution)), max(0, math.floor(y0 / resolution))
    i1 = min(metric_data.shape[1], math.ceil(x1 / resolution))
    j1 = min(metric_data.shape[0], math.ceil(y1 / resolution))
    if i1 <= i0 or j1 <= j0:
        return
    xs = (np.arange(i0, i1) + 0.5) * resolution
    ys = (np.arange(j0, j1) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    inside = shapely.contains_xy(geom, gx, gy)
    metric_data[j0:j1, i0:i1][inside] = OCCUPIED


def generate_floor_plan(
    seed: int,
    *,
    size: tuple[float, float] = (16.0, 12.0),
    resolution: float = 0.05,
    rooms: tuple[int, int] = (3, 2),
    furniture_per_room: int = 3,
    objects_per_room: int = 2,
    wall: float = 0.1,
) -> FloorPlan:
    """A seeded floor plan: outer walls, a grid of rooms with doors, furniture against walls
    and small objects; the walls (and furniture) are occupied in the metric map, the
    furniture and objects are the ground-truth entities."""
    rng = np.random.default_rng(seed)
    w, h = size
    data = np.zeros((math.ceil(h / resolution), math.ceil(w / resolution)), dtype=np.int16)
    walls: list[shapely.Geometry] = [
        box(0, 0, w, wall), box(0, h - wall, w, h), box(0, 0, wall, h), box(w - wall, 0, w, h)
    ]
    nx, ny = rooms
    # room boundaries: evenly spaced, each jittered by up to 0.8 m
    xs = np.sort(np.concatenate([[0.0, w], np.linspace(0, w, nx + 1)[1:-1] + rng.uniform(-0.8, 0.8, nx - 1)]))
    ys = np.sort(np.concatenate([[0.0, h], np.linspace(0, h, ny + 1)[1:-1] + rng.uniform(-0.8, 0.8, ny - 1)]))
    door = 0.9
    for x in xs[1:-1]:
        for a, b in zip(ys, ys[1:]):
            d = rng.uniform(a + 0.3, b - 0.3 - door)
            walls += [box(x - wall / 2, a, x + wall / 2, d), box(x - wall / 2, d + door, x + wall / 2, b)]
    for y in ys[1:-1]:
        for a, b in zip(xs, xs[1:]):
            d = rng.uniform(a + 0.3, b - 0.3 - door)
            walls += [box(a, y - wall / 2, d, y + wall / 2), box(d + door, y - wall / 2, b, y + wall / 2)]
    for g in walls:
        _raster(data, g, resolution)
    entities: dict[str, tuple[str, shapely.Geometry]] = {}
    furniture = (("table", (1.2, 0.8)), ("platform", (1.2, 0.6)), ("shelf", (1.0, 0.4)), ("cabinet", (0.8, 0.5)))
    items = (("box", (0.3, 0.3)), ("bottle", (0.1, 0.1)), ("screwdriver", (0.25, 0.05)), ("book", (0.3, 0.2)))
    count: dict[str, int] = {}

    def name_of(cls: str) -> str:
        count[cls] = count.get(cls, 0) + 1
        return f"{cls}_{count[cls]}"

    for a, b in zip(xs, xs[1:]):
        for c, d in zip(ys, ys[1:]):
            room = box(a + wall, c + wall, b - wall, d - wall)
            placed: list[shapely.Geometry] = []
            for _ in range(furniture_per_room):
                cls, (fw, fd) = furniture[int(rng.integers(len(furniture)))]
                for _try in range(20):
                    side = int(rng.integers(4))
                    if side in (0, 1):  # against the bottom or top wall
                        x0 = rng.uniform(room.bounds[0], room.bounds[2] - fw)
                        y0 = room.bounds[1] if side == 0 else room.bounds[3] - fd
                        g = box(x0, y0, x0 + fw, y0 + fd)
                    else:  # against the left or right wall
                        y0 = rng.uniform(room.bounds[1], room.bounds[3] - fw)
                        x0 = room.bounds[0] if side == 2 else room.bounds[2] - fd
                        g = box(x0, y0, x0 + fd, y0 + fw)
                    if room.contains(g) and not any(g.intersects(p.buffer(0.2)) for p in placed):
                        placed.append(g)
                        entities[name_of(cls)] = (cls, g)
                        _raster(data, g, resolution)
                        break
            for _ in range(objects_per_room):
                cls, (ow, od) = items[int(rng.integers(len(items)))]
                for _try in range(20):
                    x0 = rng.uniform(room.bounds[0] + 0.3, room.bounds[2] - 0.3 - ow)
                    y0 = rng.uniform(room.bounds[1] + 0.3, room.bounds[3] - 0.3 - od)
                    g = box(x0, y0, x0 + ow, y0 + od)
                    if not any(g.intersects(p.buffer(0.1)) for p in placed):
                        placed.append(g)
                        entities[name_of(cls)] = (cls, g)
                        break
    return FloorPlan(MetricMap(data, resolution, (0.0, 0.0, 0.0)), entities)


def render_png(abstraction: Abstraction, metric: MetricMap | None, path: str | Path, *, scale: int | None = None) -> Path:
    """Draw the metric map (grey) with the abstraction's cells or boxes (red) to a PNG."""
    from PIL import Image, ImageDraw

    if metric is None:
        raise KBValueError("drawing an abstraction needs a metric map")
    grey = np.full(metric.data.shape, 205, dtype=np.uint8)
    grey[metric.free_mask()] = 254
    grey[metric.occupied_mask()] = 0
    k = scale or max(1, 600 // max(metric.width, metric.height, 1))
    img = Image.fromarray(grey[::-1]).convert("RGB")
    if k > 1:
        img = img.resize((metric.width * k, metric.height * k), Image.Resampling.NEAREST)
    draw = ImageDraw.Draw(img)
    inv = metric.grid_to_map.inverse()
    r = metric.resolution

    def px(x: float, y: float) -> tuple[float, float]:
        gx, gy = inv.apply_point((x, y))
        return gx / r * k, (metric.height - gy / r) * k

    if isinstance(abstraction, RectilinearGrid):
        for gx in abstraction.xs:
            draw.line([(gx / r * k, 0), (gx / r * k, metric.height * k)], fill=(220, 30, 30))
        for gy in abstraction.ys:
            yy = (metric.height - gy / r) * k
            draw.line([(0, yy), (metric.width * k, yy)], fill=(220, 30, 30))
    else:
        for poly in abstraction.outlines():
            if hasattr(poly, "exterior"):
                draw.line([px(x, y) for x, y in poly.exterior.coords], fill=(220, 30, 30))
    out = Path(path)
    img.save(out)
    return out
