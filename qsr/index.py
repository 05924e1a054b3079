"""A spatial index over the regions of a semantic map (thesis 6.2.1: "which X are near Y"
without comparing every pair).

:class:`SpatialIndex` keeps the regions in a shapely STRtree. A query first asks the tree
for the candidates that can possibly satisfy the relation -- those within the largest near
limit of the distance model for ``near``/``by``/``close_to``/``next_to``, those
intersecting the ground for ``on``/``in``/``under`` -- and evaluates the exact relation
only on them; other relations (directions, ``far_from``, ``between``) are evaluated on
every region. The answer is the same as evaluating every region, only faster. A
superlative (``nearest`` ...) compares each region with all the others (its context), so
at most one region -- the best -- is returned.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from shapely import STRtree

from qsr.base import Region, RelationResult
from qsr.distance import DistanceModel
from qsr.errors import QSRValueError
from qsr.relations import ALIASES, evaluate
from qsr.superlatives import SUPERLATIVES

__all__ = ["SpatialIndex"]

_WITHIN_NEAR = ("near", "next_to")
_INTERSECTING = ("on", "in", "under")


class SpatialIndex:
    """An STRtree over regions with relation queries (thesis 6.2.1: spatial relations
    over the semantic map's P_s without comparing every pair).

    >>> from qsr.base import box_region
    >>> index = SpatialIndex([box_region(f"b{i}", 2.0 * i, 0, 1, 1) for i in range(100)])
    >>> [r.name for r, _ in index.query("near", box_region("me", 4.0, 1.2, 1, 1))]
    ['b2']
    """

    def __init__(self, regions: Sequence[Region]) -> None:
        self._regions = tuple(regions)
        names = [r.name for r in self._regions]
        if len(set(names)) != len(names):
            raise QSRValueError("SpatialIndex: region names must be unique")
        self._tree = STRtree([r.geometry for r in self._regions])

    @property
    def regions(self) -> tuple[Region, ...]:
        """The indexed regions, in the order given."""
        return self._regions

    def __len__(self) -> int:
        return len(self._regions)

    def candidates(self, relation: str, ground: Region, model: DistanceModel | None = None) -> list[Region]:
        """The regions that may satisfy ``relation`` w.r.t. ``ground`` (a superset)."""
        model = model or DistanceModel()
        relation = ALIASES.get(relation, relation)
        if relation in _WITHIN_NEAR:
            hits = self._tree.query(
                ground.geometry, predicate="dwithin", distance=model.max_near_limit()
            )
        elif relation in _INTERSECTING:
            hits = self._tree.query(ground.geometry, predicate="intersects")
        else:
            hits = np.arange(len(self._regions))
        return [self._regions[i] for i in sorted(int(h) for h in hits)]

    def query(
        self,
        relation: str,
        ground: Region | Sequence[Region],
        **kw: Any,
    ) -> list[tuple[Region, RelationResult]]:
        """The indexed regions for which ``relation(region, ground)`` holds, best first
        (largest margin; ties by name). ``ground`` may be a sequence for ``between``;
        ``**kw`` goes to :func:`qsr.evaluate` (``observer``, ``model``, ``corridor``,
        ``context``). The grounds themselves are never in the answer."""
        grounds = [ground] if isinstance(ground, Region) else list(ground)
        if not grounds:
            raise QSRValueError("query needs a ground region")
        model = kw.get("model")
        pool = self.candidates(relation, grounds[0], model) if len(grounds) == 1 else list(self._regions)
        exclude = {g.name for g in grounds}
        if relation in SUPERLATIVES and "context" not in kw:
            kw = {**kw, "context": [r for r in self._regions if r.name not in exclude]}
        out = []
        for region in pool:
            if region.name in exclude:
                continue
            result = evaluate(relation, region, grounds, **kw)
            if result.holds:
                out.append((region, result))
        out.sort(key=lambda item: (-item[1].margin, item[0].name))
        return out

    def query_all(
        self, relation: str, ground: Region | Sequence[Region], **kw: Any
    ) -> list[tuple[Region, RelationResult]]:
        """Like :meth:`query` without the index: every region evaluated (the reference for
        tests and the benchmark's baseline)."""
        grounds = [ground] if isinstance(ground, Region) else list(ground)
        exclude = {g.name for g in grounds}
        if relation in SUPERLATIVES and "context" not in kw:
            kw = {**kw, "context": [r for r in self._regions if r.name not in exclude]}
        out = [
            (r, res)
            for r in self._regions
            if r.name not in exclude and (res := evaluate(relation, r, grounds, **kw)).holds
        ]
        out.sort(key=lambda item: (-item[1].margin, item[0].name))
        return out
