"""Comparing semantic maps: delta(SM_1, SM_GT) of thesis 4.3 (Eq. 4.1-4.3, Table 4.1).

``delta(SM_1, SM_GT) = f(|M_1 (-) M_GT|, |P_1 [-] P_GT|)`` has two parts:

geometric part (Table 4.1)
    given a correspondence oracle (registered by name in :data:`ORACLES`), the sum over
    corresponding elements of a distance that depends on the kinds of the two elements --
    points, lines, planes (2D polygons):

    ============  ============================  ===========================================
    kinds         distance                      in words
    ============  ============================  ===========================================
    point, point  ``|p1 - p2|``                 Euclidean distance
    same kind     Hausdorff distance            lines with lines, polygons with polygons
    lower, higher directed Hausdorff            the farthest a vertex of the lower-dimensional
                                                element lies from the higher one (a point
                                                inside a polygon is at 0)
    ============  ============================  ===========================================

predicate part (Eq. 4.2, 4.3)
    two sets of facts, Delta and Gamma, with ``((P_1 \\ P_1s) \\ Gamma) u Delta |= P_GT \\ P_GTs``:
    Delta holds the ground-truth facts the reasoner cannot derive from P_1 (asked with
    ``kb.holds``, so inferred types and relations count), Gamma the facts of P_1 that must be
    withdrawn for P_1 plus Delta to be consistent (found with the KB's own consistency check
    in transactions that are always undone). The spatial predicates P_s are compared apart,
    by distance: ``d(P_1s, P_GTs)`` sums the distances between the positions the two KBs
    state for the same entity (Eq. 4.3).

Both sets being small means a good map (4.3): a missing table gives ``|Delta| = 1``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np
import shapely

from kbengine.errors import KBInputError

if TYPE_CHECKING:
    from kbengine.semantic_map.model import SemanticMap

__all__ = [
    "GeometricDelta",
    "ORACLES",
    "PredicateDelta",
    "SemanticMapDelta",
    "compare",
    "element_distance",
    "element_kind",
    "geometric_delta",
    "predicate_delta",
]

KINDS = ("point", "line", "plane")


def element_kind(geometry: shapely.Geometry) -> str:
    """``point``, ``line`` or ``plane`` (Table 4.1) of a shapely geometry."""
    dim = shapely.get_dimensions(geometry)
    if geometry.is_empty:
        return "point"
    return KINDS[min(int(dim), 2)]


def _directed(lower: shapely.Geometry, higher: shapely.Geometry) -> float:
    coords = shapely.get_coordinates(lower)
    if len(coords) == 0:
        return 0.0
    return float(shapely.distance(shapely.points(coords), higher).max())


def element_distance(a: shapely.Geometry, b: shapely.Geometry) -> float:
    """The distance of Table 4.1 between two geometrical elements (metres).

    >>> from shapely.geometry import Point, box
    >>> element_distance(Point(0, 0), Point(3, 4))
    5.0
    >>> element_distance(Point(0.5, 0.5), box(0, 0, 1, 1))
    0.0
    """
    ka, kb = element_kind(a), element_kind(b)
    if ka == kb == "point":
        if isinstance(a, shapely.Point) and isinstance(b, shapely.Point):
            return float(a.distance(b))
        return float(shapely.hausdorff_distance(a, b))
    if ka == kb:
        if ka == "plane":
            return float(shapely.hausdorff_distance(a.boundary, b.boundary, densify=0.25))
        return float(shapely.hausdorff_distance(a, b, densify=0.25))
    if KINDS.index(ka) < KINDS.index(kb):
        return _directed(a, b)
    return _directed(b, a)


# --------------------------------------------------------------------------- oracles

Elements = Mapping[str, tuple[str | None, shapely.Geometry]]  # name -> (class, geometry)
Oracle = Callable[[Elements, Elements, float], list[tuple[str, str]]]


def _by_name(a: Elements, gt: Elements, max_distance: float) -> list[tuple[str, str]]:
    return [(n, n) for n in sorted(a) if n in gt]


def _assign(a: Elements, gt: Elements, max_distance: float, same_class: bool) -> list[tuple[str, str]]:
    from scipy.optimize import linear_sum_assignment

    na, ng = sorted(a), sorted(gt)
    if not na or not ng:
        return []
    ca = np.array([a[n][1].centroid.coords[0] if not a[n][1].is_empty else (math.nan, math.nan) for n in na])
    cg = np.array([gt[n][1].centroid.coords[0] if not gt[n][1].is_empty else (math.nan, math.nan) for n in ng])
    cost = np.hypot(ca[:, None, 0] - cg[None, :, 0], ca[:, None, 1] - cg[None, :, 1])
    big = 1e9
    cost = np.where(np.isnan(cost), big, cost)
    if same_class:
        clash = np.array([[a[x][0] != gt[y][0] for y in ng] for x in na])
        cost = np.where(clash, big, cost)
    cost = np.where(cost > max_distance, big, cost)
    rows, cols = linear_sum_assignment(cost)
    return [(na[r], ng[c]) for r, c in zip(rows, cols) if cost[r, c] < big]


#: Correspondence oracles by name (4.3 assumes "a perfect correspondence finder").
ORACLES: Mapping[str, Oracle] = MappingProxyType(
    {
        "name": _by_name,
        "nearest": lambda a, gt, d: _assign(a, gt, d, False),
        "class": lambda a, gt, d: _assign(a, gt, d, True),
    }
)


@dataclass
class GeometricDelta:
    """The geometric part |M_1 (-) M_GT| (Table 4.1) under one correspondence oracle."""

    oracle: str
    pairs: list[tuple[str, str, str, str, float]]  # name_1, name_gt, kind_1, kind_gt, distance
    unmatched: list[str]
    missing: list[str]
    total: float
    table: dict[str, dict[str, float]]  # kind in M_1 -> kind in M_GT -> sum of distances

    @property
    def mean(self) -> float:
        """Mean distance over corresponding pairs (0 with no pairs)."""
        return self.total / len(self.pairs) if self.pairs else 0.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "oracle": self.oracle,
            "total": self.total,
            "mean": self.mean,
            "pairs": [
                {"entity": a, "ground_truth": g, "kind": ka, "ground_truth_kind": kg, "distance": d}
                for a, g, ka, kg, d in self.pairs
            ],
            "unmatched": self.unmatched,
            "missing": self.missing,
            "table": self.table,
        }


def geometric_delta(
    elements: Elements, ground_truth: Elements, *, oracle: str = "name", max_distance: float = math.inf
) -> GeometricDelta:
    """Sum of Table 4.1 distances between corresponding elements found by ``oracle``."""
    try:
        finder = ORACLES[oracle]
    except KeyError:
        raise KBInputError(f"unknown correspondence oracle {oracle!r} (known: {', '.join(ORACLES)})") from None
    matches = finder(elements, ground_truth, max_distance)
    table = {k: dict.fromkeys(KINDS, 0.0) for k in KINDS}
    pairs = []
    for a, g in matches:
        ga, gg = elements[a][1], ground_truth[g][1]
        ka, kg = element_kind(ga), element_kind(gg)
        d = element_distance(ga, gg)
        table[ka][kg] += d
        pairs.append((a, g, ka, kg, d))
    used_a = {a for a, _ in matches}
    used_g = {g for _, g in matches}
    return GeometricDelta(
        oracle,
        pairs,
        sorted(set(elements) - used_a),
        sorted(set(ground_truth) - used_g),
        float(sum(p[4] for p in pairs)),
        table,
    )


# --------------------------------------------------------------------------- predicates


@dataclass
class PredicateDelta:
    """The predicate part |P_1 [-] P_GT| (Eq. 4.2/4.3): Delta, Gamma and d(P_1s, P_GTs)."""

    delta: list[tuple[Any, ...]]
    gamma: list[tuple[Any, ...]]
    entailed: bool
    spatial_distance: float
    spatial_pairs: dict[str, float] = field(default_factory=dict)
    spatial_missing: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (facts written in Prolog syntax)."""
        from kbengine.semantic_map.model import fact_text

        return {
            "delta": [fact_text(f) for f in self.delta],
            "gamma": [fact_text(f) for f in self.gamma],
            "entailed": self.entailed,
            "spatial_distance": self.spatial_distance,
            "spatial_pairs": self.spatial_pairs,
            "spatial_missing": self.spatial_missing,
        }


def _violation_count(sm: SemanticMap, retract: Sequence[tuple], tell: Sequence[tuple]) -> int:
    return len(sm.trial(retract, tell))


def predicate_delta(sm: SemanticMap, gt: SemanticMap) -> PredicateDelta:
    """Delta and Gamma of Eq. 4.3 computed with the reasoner, and the spatial distance apart."""
    spatial = set(sm.spatial_predicates())
    gt_facts = [f for f in gt.facts() if f[0] not in spatial]
    own = [f for f in sm.facts() if f[0] not in spatial]
    delta = [f for f in gt_facts if not sm.entails(f)]
    candidates = [f for f in own if not gt.entails(f)]
    gamma: list[tuple] = []
    count = _violation_count(sm, gamma, delta) if delta else 0
    while count > 0 and candidates:
        scored = [(_violation_count(sm, [*gamma, c], delta), k) for k, c in enumerate(candidates)]
        best, k = min(scored)
        if best >= count:
            break
        gamma.append(candidates.pop(k))
        count = best
    entailed = sm.entails_after(gamma, delta, gt_facts)
    pairs: dict[str, float] = {}
    missing: list[str] = []
    pos_a, pos_g = sm.positions(), gt.positions()
    for name in sorted(set(pos_g) | set(pos_a)):
        if name in pos_a and name in pos_g:
            (xa, ya), (xg, yg) = pos_a[name], pos_g[name]
            pairs[name] = math.hypot(xa - xg, ya - yg)
        else:
            missing.append(name)
    return PredicateDelta(delta, gamma, entailed, float(sum(pairs.values())), pairs, missing)


@dataclass
class SemanticMapDelta:
    """delta(SM_1, SM_GT) (Eq. 4.1): both parts, and their linear combination."""

    geometric: GeometricDelta
    predicates: PredicateDelta
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0)

    @property
    def value(self) -> float:
        """``w_g * sum of distances + w_p * (|Delta| + |Gamma|) + w_s * d(P_1s, P_GTs)``."""
        wg, wp, ws = self.weights
        p = self.predicates
        return wg * self.geometric.total + wp * (len(p.delta) + len(p.gamma)) + ws * p.spatial_distance

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {
            "delta": self.value,
            "weights": list(self.weights),
            "geometric": self.geometric.to_dict(),
            "predicates": self.predicates.to_dict(),
        }


def compare(
    sm: SemanticMap,
    gt: SemanticMap,
    *,
    oracle: str = "name",
    max_distance: float = math.inf,
    weights: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> SemanticMapDelta:
    """delta(SM_1, SM_GT) of Eq. 4.1; SM_1 is first aligned into R_GT when its frame differs."""
    elements = sm.elements(frame_of=gt)
    return SemanticMapDelta(
        geometric_delta(elements, gt.elements(), oracle=oracle, max_distance=max_distance),
        predicate_delta(sm, gt),
        weights,
    )
