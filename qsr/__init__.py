"""Qualitative spatial reasoning on 2D geometry (thesis 3.1.2, 6.2.1, Fig. 6.4).

Named regions (shapely footprints with an optional front normal) related by registered
calculi -- topology (RCC2/4/5/8), cardinal directions (cones, projections), the rectangle
algebra, intrinsic and deictic directions, TPCC, absolute and relative distance bands,
support/containment, between -- plus the relations and superlatives a grounder uses
("the yellow platform next to the wall", "the box on your left", "the nearest box") and
a spatial index for "which X are near Y".

Two paths:

- :func:`evaluate` / :func:`superlative` / :class:`SpatialIndex`: one relation on exact
  geometry, with a margin for ranking and an explanation in words;
- :func:`compute` over :class:`ObjectArrays`: a calculus for all pairs (or triples) at
  once, vectorised with numpy, QSRlib-compatible where QSRlib has the calculus
  (:mod:`qsr.qsrlib` reads its CSV traces and writes its golden-file format).

>>> import qsr
>>> wall = qsr.Region("outer_wall", qsr.box_region("w", 4, 6, 8, 0.1).geometry)
>>> a = qsr.box_region("platform_a", 1.0, 5.2, 1.2, 0.6, heading=-90)
>>> qsr.evaluate("next_to", a, [wall]).holds
True
"""

from qsr.base import Region, RelationResult, box_region
from qsr.calculi import CALCULI, Calculus, ObjectArrays, calculus, compute, relate, tuples_for
from qsr.distance import ARGD_DEFAULT, ArgdBands, DistanceModel
from qsr.errors import (
    QSRError,
    QSRInputError,
    QSRValueError,
    UnknownCalculusError,
    UnknownRelationError,
)
from qsr.index import SpatialIndex
from qsr.relations import RELATIONS, evaluate
from qsr.superlatives import SUPERLATIVES, superlative

__all__ = [
    "ARGD_DEFAULT",
    "CALCULI",
    "RELATIONS",
    "SUPERLATIVES",
    "ArgdBands",
    "Calculus",
    "DistanceModel",
    "ObjectArrays",
    "QSRError",
    "QSRInputError",
    "QSRValueError",
    "Region",
    "RelationResult",
    "SpatialIndex",
    "UnknownCalculusError",
    "UnknownRelationError",
    "box_region",
    "calculus",
    "compute",
    "evaluate",
    "relate",
    "superlative",
    "tuples_for",
]
