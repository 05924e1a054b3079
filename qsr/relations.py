"""The relations the parser and grounder use, evaluated on concrete regions (thesis 6.2.1,
"the yellow platform next to the wall"; Fig. 6.4).

``evaluate(relation, target, grounds, *, observer=None, context=())`` answers "is the
target <relation> the ground(s)?" with a :class:`~qsr.base.RelationResult`.

Distances (:mod:`qsr.distance`): ``near`` = ``by`` = ``close_to`` (gap within the pair's
near limit), ``far_from``, ``next_to`` = ``beside`` (near, and neither on/in the other).

Support (:mod:`qsr.support`): ``on``, ``in`` = ``inside``, ``under`` (2D: the target's
footprint inside the ground's; which word fits is the KB's business).

Directions -- ``in_front_of``, ``behind``, ``left_of``, ``right_of`` in four 90-degree
sectors around the ground's centroid:

- *intrinsic* (no observer): against the ground's heading (front normal). ``left_of`` is
  the ground's own left when it faces along its heading. A ground without heading gives
  ``holds=False, margin=-1`` and says that a front or an observer is missing.
- *deictic* (``observer=`` given, e.g. the robot or the speaker): the observer's line of
  sight to the ground is the axis; ``in_front_of`` = between observer and ground,
  ``behind`` = beyond it, ``left_of``/``right_of`` = the observer's left/right
  (English relative frame, see :mod:`qsr.doublecross`).
- ``front_of`` and ``back_of`` are synonyms of ``in_front_of`` and ``behind``.
- *egocentric*: with ``observer=`` and no grounds (or the observer as the ground), the
  observer's own front: "the box on your left" = ``left_of(box, [], observer=robot)``.

Cardinal: ``north_of`` ``south_of`` ``east_of`` ``west_of`` (cones of 90 degrees) and
``northeast_of`` ``northwest_of`` ``southeast_of`` ``southwest_of`` (cones of 90 degrees
centred on the diagonals, so they overlap the main ones as the words do).

``between`` takes two grounds (:mod:`qsr.between`).

Superlatives (``nearest`` ``farthest`` ``leftmost`` ``rightmost`` ``closest_to``) are
accepted too: the target is compared with the regions in ``context`` (the other
candidates); ``grounds[0]`` is the reference where one is needed. It holds when the
target ranks first; the margin is its lead over the best other candidate (relative).
For every other relation ``context`` is not used.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np

from qsr.base import Region, RelationResult, bearing_deg, normalize_deg
from qsr.between import CORRIDOR, between_margin
from qsr.directions import sector_margin, sector_of
from qsr.distance import DistanceModel
from qsr.errors import QSRValueError, UnknownRelationError
from qsr.superlatives import SUPERLATIVES, superlative_score
from qsr.support import support_margin

__all__ = ["ALIASES", "RELATIONS", "DIRECTIONAL", "CARDINAL", "evaluate"]

CARDINAL: Mapping[str, float] = MappingProxyType({
    "east_of": 0.0,
    "northeast_of": 45.0,
    "north_of": 90.0,
    "northwest_of": 135.0,
    "west_of": 180.0,
    "southwest_of": 225.0,
    "south_of": 270.0,
    "southeast_of": 315.0,
})
"""Cardinal relation -> axis bearing in degrees (ccw from east)."""

DIRECTIONAL: Mapping[str, int] = MappingProxyType(
    {"in_front_of": 0, "left_of": 1, "behind": 2, "right_of": 3}
)
"""Intrinsic relation -> sector (0 = front, counter-clockwise)."""

_DEICTIC_SECTOR = MappingProxyType({"behind": 0, "left_of": 1, "in_front_of": 2, "right_of": 3})

ALIASES: Mapping[str, str] = MappingProxyType({
    "by": "near", "close_to": "near", "beside": "next_to", "inside": "in",
    "front_of": "in_front_of", "back_of": "behind",
})  # fmt: skip
"""Synonyms: evaluated as the relation they name (the explanation keeps the word used)."""

RELATIONS: tuple[str, ...] = (
    "near", "by", "close_to", "next_to", "beside", "far_from",
    "on", "in", "inside", "under",
    "left_of", "right_of", "in_front_of", "behind", "front_of", "back_of",
    "between",
    "north_of", "south_of", "east_of", "west_of",
    "northeast_of", "northwest_of", "southeast_of", "southwest_of",
)  # fmt: skip
"""Every relation name :func:`evaluate` accepts besides the superlatives."""

_SUPPORT = ("on", "in", "under")


def _one_ground(relation: str, grounds: Sequence[Region]) -> Region:
    if len(grounds) != 1:
        raise QSRValueError(f"{relation} takes exactly one ground, got {len(grounds)}")
    return grounds[0]


def _near(relation: str, target: Region, ground: Region, model: DistanceModel) -> RelationResult:
    gap, st, sg = model.gap_and_sizes(target.geometry, ground.geometry)
    limit = model.near_limit(st, sg)
    band = model.band(gap, st, sg)
    if relation == "far_from":
        far = model.far_limit(st, sg)
        holds = gap > far
        return RelationResult(
            holds,
            (gap - far) / far,
            f"{target.name} is {'' if holds else 'not '}far from {ground.name} "
            f"({gap:.2f} m, band {band}, far beyond {far:.2f} m)",
        )
    holds = gap <= limit
    word = relation.replace("_", " ")
    return RelationResult(
        holds,
        (limit - gap) / limit,
        f"{target.name} is {'' if holds else 'not '}{word} {ground.name} "
        f"({gap:.2f} m, band {band}, near up to {limit:.2f} m)",
    )


def _support(relation: str, target: Region, ground: Region) -> RelationResult:
    holds, margin, fraction = support_margin(target.geometry, ground.geometry)
    return RelationResult(
        holds,
        margin,
        f"{target.name} is {'' if holds else 'not '}{relation} {ground.name} "
        f"({fraction:.0%} of its footprint inside)",
    )


def _next_to(target: Region, ground: Region, model: DistanceModel) -> RelationResult:
    near = _near("next_to", target, ground, model)
    on_tg = support_margin(target.geometry, ground.geometry)
    on_gt = support_margin(ground.geometry, target.geometry)
    if on_tg[0] or on_gt[0]:
        upper, lower = (target, ground) if on_tg[0] else (ground, target)
        return RelationResult(
            False,
            -max(on_tg[1] if on_tg[0] else on_gt[1], 1e-6),
            f"{target.name} is not next to {ground.name}: {upper.name} is on/in {lower.name}",
        )
    return near


def _sector_result(
    relation: str, target: Region, ground: Region, beta: float, sector: int, frame: str
) -> RelationResult:
    if target.centre == ground.centre:
        return RelationResult(
            False, 0.0, f"{target.name} and {ground.name} have the same centre: no direction"
        )
    code = sector_of(beta, 4)
    margin = sector_margin(beta, sector, 4)
    holds = code == sector
    word = relation.replace("_", " ")
    return RelationResult(
        holds,
        margin,
        f"{target.name} is {'' if holds else 'not '}{word} {ground.name} "
        f"({frame}, relative bearing {normalize_deg(beta):.0f} deg)",
    )


def _intrinsic(relation: str, target: Region, ground: Region) -> RelationResult:
    if ground.heading is None:
        return RelationResult(
            False,
            -1.0,
            f"{ground.name} has no front (heading) and no observer was given: "
            f"{relation} is undefined",
        )
    beta = (bearing_deg(ground.centre, target.centre) - ground.heading) % 360.0
    return _sector_result(
        relation, target, ground, beta, DIRECTIONAL[relation], f"intrinsic to {ground.name}"
    )


def _directional(
    relation: str, target: Region, grounds: Sequence[Region], observer: Region | None
) -> RelationResult:
    if observer is None:
        return _intrinsic(relation, target, _one_ground(relation, grounds))
    if not grounds:
        return _intrinsic(relation, target, observer)
    ground = _one_ground(relation, grounds)
    if ground.name == observer.name or ground.centre == observer.centre:
        return _intrinsic(relation, target, ground if ground.heading is not None else observer)
    sight = bearing_deg(observer.centre, ground.centre)
    beta = (bearing_deg(ground.centre, target.centre) - sight) % 360.0
    return _sector_result(
        relation,
        target,
        ground,
        beta,
        _DEICTIC_SECTOR[relation],
        f"seen from {observer.name}",
    )


def _cardinal(relation: str, target: Region, ground: Region) -> RelationResult:
    if target.centre == ground.centre:
        return RelationResult(
            False, 0.0, f"{target.name} and {ground.name} have the same centre: no direction"
        )
    bearing = bearing_deg(ground.centre, target.centre)
    axis = CARDINAL[relation]
    off = abs(normalize_deg(bearing - axis))
    margin = (45.0 - off) / 45.0
    if relation in ("north_of", "south_of", "east_of", "west_of"):
        beta = (bearing - axis) % 360.0
        holds = sector_of(beta, 4) == 0
    else:
        holds = margin > 0
    word = relation.replace("_", " ")
    return RelationResult(
        holds,
        margin,
        f"{target.name} is {'' if holds else 'not '}{word} {ground.name} "
        f"(bearing {normalize_deg(bearing):.0f} deg)",
    )


def _between(
    target: Region, grounds: Sequence[Region], corridor: float
) -> RelationResult:
    if len(grounds) != 2:
        raise QSRValueError(f"between takes exactly two grounds, got {len(grounds)}")
    g1, g2 = grounds
    p = np.asarray(target.centre)
    margin = float(
        between_margin(p, np.asarray(g1.centre), np.asarray(g2.centre), g1.size, g2.size, corridor)
    )
    point = target.geometry.centroid
    inside = [g.name for g in (g1, g2) if g.geometry.covers(point)]
    holds = margin > 0 and not inside
    if inside and margin > 0:
        margin = -margin
    why = f"; its centre is inside {inside[0]}" if inside else ""
    return RelationResult(
        holds,
        margin,
        f"{target.name} is {'' if holds else 'not '}between {g1.name} and {g2.name}{why}",
    )


def _superlative(
    relation: str,
    target: Region,
    grounds: Sequence[Region],
    observer: Region | None,
    context: Sequence[Region],
) -> RelationResult:
    reference = grounds[0] if grounds else None
    others = [c for c in context if c.name != target.name]
    scored = superlative_score(relation, [target, *others], reference, observer)
    mine = scored[0][2]
    if not others:
        return RelationResult(True, 1.0, f"{target.name} is {relation}: no other candidate")
    best_other = max(s[2] for s in scored[1:])
    rival, rival_measure, _ = min(
        (s for s in scored[1:] if s[2] == best_other), key=lambda s: s[0].name
    )
    scale = max(abs(mine), abs(best_other), 1e-9)
    margin = (mine - best_other) / scale
    holds = mine > best_other
    return RelationResult(
        holds,
        margin,
        f"{target.name} is {'' if holds else 'not '}{relation.replace('_', ' ')} "
        f"(measure {scored[0][1]:.2f}; best other {rival.name}: {rival_measure:.2f})",
    )


def evaluate(
    relation: str,
    target: Region,
    grounds: Sequence[Region],
    *,
    observer: Region | None = None,
    context: Sequence[Region] = (),
    model: DistanceModel | None = None,
    corridor: float = CORRIDOR,
) -> RelationResult:
    """Evaluate ``relation(target, *grounds)`` on exact geometry -- the qualitative spatial
    reasoner of thesis 6.2.1 / Fig. 6.4 (see the module docstring for every relation's
    convention). ``model`` sets the distance bands, ``corridor`` the
    width of ``between``.

    >>> from qsr.base import box_region
    >>> table = box_region("table", 0, 0, 2, 1, heading=90)
    >>> cup = box_region("cup", 0.3, 0.1, 0.1, 0.1)
    >>> evaluate("on", cup, [table]).holds, evaluate("near", box_region("c", 3, 0, 1, 1), [table]).holds
    (True, False)
    >>> evaluate("left_of", box_region("chair", -2, 0, 0.5, 0.5), [table]).explanation
    'chair is left of table (intrinsic to table, relative bearing 90 deg)'
    """
    if not isinstance(target, Region) or not all(isinstance(g, Region) for g in grounds):
        raise QSRValueError("evaluate takes Region objects as target and grounds")
    if relation in SUPERLATIVES:
        return _superlative(relation, target, grounds, observer, context)
    if relation not in RELATIONS:
        raise UnknownRelationError(
            f"unknown relation {relation!r} (known: {', '.join(RELATIONS + SUPERLATIVES)})"
        )
    model = model or DistanceModel()
    word = relation
    relation = ALIASES.get(relation, relation)
    if relation in ("near", "next_to") or relation in _SUPPORT:
        ground = _one_ground(word, grounds)
        if relation == "near":
            return _near(word, target, ground, model)
        if relation == "next_to":
            return _next_to(target, ground, model)
        return _support(word, target, ground)
    if relation in DIRECTIONAL:
        return _directional(relation, target, grounds, observer)
    if relation == "between":
        return _between(target, grounds, corridor)
    ground = _one_ground(relation, grounds)
    if relation == "far_from":
        return _near(relation, target, ground, model)
    return _cardinal(relation, target, ground)
