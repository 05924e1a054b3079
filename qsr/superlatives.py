"""Superlatives: nearest, farthest, leftmost, rightmost, closest_to (thesis 6.2.1: ranking
candidates of an ambiguous reference, "the nearest box", "the leftmost platform").

:func:`superlative` orders candidates best first and pairs each with its measure:

- ``nearest`` / ``closest_to``: the gap (m) between the candidate's footprint and the
  reference (``closest_to`` needs ``reference``; ``nearest`` uses the reference, else the
  observer), ascending;
- ``farthest``: the same gap, descending;
- ``leftmost`` / ``rightmost``: the lateral offset (m) of the candidate's centroid to the
  left (resp. right) of the viewer's line of sight, descending. The viewer is the
  observer looking along its heading, or -- without heading -- towards the centroid of the
  candidates (or of the reference, if given). Without observer the viewer looks north, so
  leftmost = smallest x.

Ties keep the candidates' names in alphabetical order, so the result is deterministic.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from qsr.base import Region
from qsr.errors import QSRValueError, UnknownRelationError

__all__ = ["SUPERLATIVES", "superlative", "superlative_score"]

SUPERLATIVES: tuple[str, ...] = ("nearest", "farthest", "leftmost", "rightmost", "closest_to")
"""The superlative names shared with the parser and grounder."""


def _view(
    candidates: Sequence[Region], reference: Region | None, observer: Region | None
) -> tuple[tuple[float, float], tuple[float, float]]:
    if observer is None:
        return (0.0, 0.0), (0.0, 1.0)
    ox, oy = observer.centre
    if observer.heading is not None:
        h = math.radians(observer.heading)
        return (ox, oy), (math.cos(h), math.sin(h))
    focus = [reference] if reference is not None else list(candidates)
    fx = sum(r.centre[0] for r in focus) / len(focus)
    fy = sum(r.centre[1] for r in focus) / len(focus)
    dx, dy = fx - ox, fy - oy
    norm = math.hypot(dx, dy)
    if norm == 0:
        return (ox, oy), (0.0, 1.0)
    return (ox, oy), (dx / norm, dy / norm)


def superlative_score(
    name: str,
    candidates: Sequence[Region],
    reference: Region | None = None,
    observer: Region | None = None,
) -> list[tuple[Region, float, float]]:
    """``(region, measure, goodness)`` per candidate, in input order; larger goodness =
    better (``-gap`` for nearest, ``gap`` for farthest, the offset for leftmost/rightmost)."""
    if name not in SUPERLATIVES:
        raise UnknownRelationError(
            f"unknown superlative {name!r} (known: {', '.join(SUPERLATIVES)})"
        )
    if name in ("nearest", "farthest", "closest_to"):
        ref = reference
        if ref is None and name != "closest_to":
            ref = observer
        if ref is None:
            raise QSRValueError(f"{name} needs a reference region (or an observer)")
        out = []
        for c in candidates:
            gap = float(c.geometry.distance(ref.geometry))
            out.append((c, gap, gap if name == "farthest" else -gap))
        return out
    origin, (vx, vy) = _view(candidates, reference, observer)
    out = []
    for c in candidates:
        cx, cy = c.centre
        left = vx * (cy - origin[1]) - vy * (cx - origin[0])
        offset = left if name == "leftmost" else -left
        out.append((c, offset, offset))
    return out


def superlative(
    name: str,
    candidates: Sequence[Region],
    reference: Region | None = None,
    observer: Region | None = None,
) -> list[tuple[Region, float]]:
    """Candidates ordered best first for the superlative ``name``, each with its measure
    (see the module docstring; thesis 6.2.1, disambiguating among instances of a class).

    >>> from qsr.base import box_region
    >>> boxes = [box_region(n, x, 0, 1, 1) for n, x in (("a", 5), ("b", 2), ("c", 9))]
    >>> [(r.name, d) for r, d in superlative("nearest", boxes, box_region("me", 0, 0, 1, 1))]
    [('b', 1.0), ('a', 4.0), ('c', 8.0)]
    """
    scored = superlative_score(name, candidates, reference, observer)
    scored.sort(key=lambda item: (-item[2], item[0].name))
    return [(region, measure) for region, measure, _ in scored]
