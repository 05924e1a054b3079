"""The registry of qualitative calculi, keyed by id, with a vectorised batch path.

Every calculus declares its arity, its relation set and its conventions (see the module
each one comes from) and computes relations for many tuples of objects at once on
:class:`ObjectArrays` -- box corners, reference points and headings as numpy arrays,
optionally with a leading time axis (a QSRlib world trace). This is the QSRlib-style path
("all pairs at once"); :func:`qsr.evaluate` is the per-relation path on exact geometry.

=============  =====  ============================================================
id             arity  relations (module with the conventions)
=============  =====  ============================================================
``rcc2``       2      dc c (:mod:`qsr.topology`)
``rcc4``       2      dc po pp ppi (QSRlib's RCC4)
``rcc5``       2      dr po pp ppi eq
``rcc8``       2      dc ec po eq tpp ntpp tppi ntppi
``cardir``     2      n ne e se s sw w nw eq -- QSRlib cones (:mod:`qsr.directions`)
``cone4``      2      n w s e eq
``cone8``      2      n nw w sw s se e ne eq
``projection`` 2      n ne e se s sw w nw eq, neutral zone ``neutral`` (m)
``intrinsic4`` 2      front left back right same -- ground's heading (Fig. 6.4)
``intrinsic8`` 2      front front_left left back_left back back_right right front_right same
``ra``         2      "X,Y" Allen pairs (:mod:`qsr.rectangle`)
``argd``       2      bands of ``argd`` (:mod:`qsr.distance`), default close near far veryfar
``reld``       2      touching close near medium far (relative to size, ``model``)
``support``    2      on supports none (:mod:`qsr.support`)
``tpcc``       3      25 TPCC relations, (origin, relatum, referent) (:mod:`qsr.doublecross`)
``deictic``    3      back left front right same, (observer, relatum, referent)
``between``    3      between outside, (ground1, ground2, target) (:mod:`qsr.between`)
=============  =====  ============================================================

Binary relations are of the first object with respect to the second (QSRlib's ``o1,o2``);
a relation that is undefined (an intrinsic direction of a ground without heading, a
deictic direction with the observer on the relatum) is ``None``.

QSRlib compatibility. The calculi marked ``qsrlib=True`` (rcc2/4/5/8, cardir, ra, argd,
tpcc) reproduce QSRlib's output line for line on its golden files, conventions included:
boxes from centre and extents, closed intervals with exact float comparisons, RCC4's
grouping of ec with po and eq with pp, cardir's sector edges, argd's closed upper
thresholds, TPCC's sector names (``b`` beyond the relatum, ``f`` towards the origin).
Where our own convention differs, it is a separate calculus or path:

- exact RCC on arbitrary polygons: :func:`relate` / :func:`qsr.topology.rcc8_exact`
  (identical to the box path on boxes);
- ``cone8`` on centroids of any region (edge bearings counter-clockwise) next to
  ``cardir``; ``cone4`` and ``projection`` are not in QSRlib;
- ``deictic`` (front/back/left/right in words) next to ``tpcc``;
- ``reld`` (bands relative to size, on footprint gaps) next to ``argd`` (absolute, on
  centre distances).
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Any

import numpy as np

from qsr.base import Region, regions_to_boxes, regions_to_centres
from qsr.between import BETWEEN, CORRIDOR, between_margin
from qsr.directions import (
    CARDIR,
    CONE4,
    CONE8,
    INTRINSIC4,
    INTRINSIC8,
    cardir_boxes,
    projection_codes,
    relative_bearing,
    sector_codes,
)
from qsr.distance import (
    ARGD_DEFAULT,
    RELD,
    ArgdBands,
    DistanceModel,
    argd_codes,
    box_gaps,
    box_sizes,
    centre_distances,
    reld_codes,
)
from qsr.doublecross import DEICTIC, TPCC, deictic_bearing, tpcc_points
from qsr.errors import QSRValueError, UnknownCalculusError
from qsr.rectangle import ALLEN, ALLEN_CONVERSE, ra_boxes, ra_names
from qsr.support import SUPPORT, support_boxes
from qsr.topology import RCC2, RCC4, RCC5, RCC8, RCC8_CONVERSE, project_rcc8, rcc8_boxes

__all__ = [
    "CALCULI",
    "Calculus",
    "ObjectArrays",
    "calculus",
    "compute",
    "relate",
    "tuples_for",
]


@dataclass(frozen=True)
class ObjectArrays:
    """Objects as arrays for the batch path: ``boxes (..., n, 4)`` as
    ``(minx, miny, maxx, maxy)``, reference ``points (..., n, 2)`` and ``headings (..., n)``
    in degrees (NaN = no front). A leading axis, if any, is time."""

    names: tuple[str, ...]
    boxes: np.ndarray
    points: np.ndarray
    headings: np.ndarray

    @classmethod
    def from_xywl(
        cls,
        names: Sequence[str],
        xywl: np.ndarray,
        headings: np.ndarray | None = None,
    ) -> ObjectArrays:
        """From QSRlib-style rows ``(x, y, w, l)`` (``(..., n, 4)``): centre, extent along x,
        extent along y. Boxes are ``x -/+ w/2, y -/+ l/2``; points are ``(x, y)``."""
        v = np.asarray(xywl, dtype=float)
        x, y, w, l = v[..., 0], v[..., 1], v[..., 2], v[..., 3]  # noqa: E741
        boxes = np.stack([x - w / 2, y - l / 2, x + w / 2, y + l / 2], axis=-1)
        if headings is None:
            headings = np.full(v.shape[:-1], np.nan)
        return cls(tuple(names), boxes, v[..., :2].copy(), np.asarray(headings, dtype=float))

    @classmethod
    def from_regions(cls, regions: Sequence[Region]) -> ObjectArrays:
        """From regions: bounding boxes, centroids and headings."""
        headings = np.array([np.nan if r.heading is None else r.heading for r in regions])
        return cls(
            tuple(r.name for r in regions),
            regions_to_boxes(regions).reshape(-1, 4),
            regions_to_centres(regions).reshape(-1, 2),
            headings,
        )


Compute = Callable[[ObjectArrays, tuple[np.ndarray, ...], Mapping[str, Any]], tuple[np.ndarray, tuple[str, ...]]]


@dataclass(frozen=True)
class Calculus:
    """One registered calculus (thesis 3.1.2): id, arity (2 or 3), default relation set, a one-line
    summary, the parameters it accepts, whether it reproduces a QSRlib calculus of the
    same id, the converse table (binary calculi whose converse is a fixed map), and the
    batch function."""

    id: str
    arity: int
    relations: tuple[str, ...]
    summary: str
    params: tuple[str, ...]
    qsrlib: bool
    converse: Mapping[str, str] | None
    compute: Compute
    documented_in: str = ""


def _b(objs: ObjectArrays, i: np.ndarray) -> np.ndarray:
    return objs.boxes[..., i, :]


def _p(objs: ObjectArrays, i: np.ndarray) -> np.ndarray:
    return objs.points[..., i, :]


def _rcc(name: str) -> Compute:
    def run(objs: ObjectArrays, idx: tuple[np.ndarray, ...], params: Mapping[str, Any]):
        return project_rcc8(rcc8_boxes(_b(objs, idx[0]), _b(objs, idx[1])), name)

    return run


def _cardir(objs, idx, params):
    return cardir_boxes(_b(objs, idx[0]), _b(objs, idx[1])), CARDIR


def _cone(sectors: int, names: tuple[str, ...]) -> Compute:
    def run(objs: ObjectArrays, idx: tuple[np.ndarray, ...], params: Mapping[str, Any]):
        target, ground = _p(objs, idx[0]), _p(objs, idx[1])
        codes = sector_codes(relative_bearing(ground, target, 90.0), sectors)
        same = np.all(target == ground, axis=-1)
        return np.where(same, np.int8(sectors), codes).astype(np.int8), names

    return run


def _projection(objs, idx, params):
    neutral = float(params.get("neutral", 0.0))
    if not neutral >= 0:
        raise QSRValueError("projection: neutral must be a number >= 0")
    return projection_codes(_p(objs, idx[0]), _b(objs, idx[1]), neutral), CARDIR


def _intrinsic(sectors: int, names: tuple[str, ...]) -> Compute:
    def run(objs: ObjectArrays, idx: tuple[np.ndarray, ...], params: Mapping[str, Any]):
        target, ground = _p(objs, idx[0]), _p(objs, idx[1])
        heading = objs.headings[..., idx[1]]
        codes = sector_codes(relative_bearing(ground, target, np.nan_to_num(heading)), sectors)
        codes = np.where(np.all(target == ground, axis=-1), np.int8(sectors), codes)
        return np.where(np.isnan(heading), np.int8(-1), codes).astype(np.int8), names

    return run


def _ra(objs, idx, params):
    x, y = ra_boxes(_b(objs, idx[0]), _b(objs, idx[1]))
    return (x.astype(np.int16) * 13 + y).astype(np.int16), ra_names()


def _bands(params: Mapping[str, Any]) -> ArgdBands:
    bands = params.get("argd", ARGD_DEFAULT)
    if isinstance(bands, str):
        return ArgdBands.parse(bands)
    if isinstance(bands, Mapping):
        return ArgdBands.from_mapping(dict(bands))
    if isinstance(bands, ArgdBands):
        return bands
    raise QSRValueError("argd: bands must be 'name=value,...', a mapping or ArgdBands")


def _argd(objs, idx, params):
    bands = _bands(params)
    return argd_codes(centre_distances(_p(objs, idx[0]), _p(objs, idx[1])), bands), bands.names


def _model(params: Mapping[str, Any]) -> DistanceModel:
    model = params.get("model", DistanceModel())
    if isinstance(model, Mapping):
        try:
            return DistanceModel(**{k: float(v) for k, v in model.items()})
        except (TypeError, ValueError) as exc:
            raise QSRValueError(f"distance model: {exc}") from None
    if not isinstance(model, DistanceModel):
        raise QSRValueError("model must be a DistanceModel or a mapping of its fields")
    return model


def _reld(objs, idx, params):
    a, b = _b(objs, idx[0]), _b(objs, idx[1])
    return reld_codes(box_gaps(a, b), box_sizes(a), box_sizes(b), _model(params)), RELD


def _support(objs, idx, params):
    return support_boxes(_b(objs, idx[0]), _b(objs, idx[1])), SUPPORT


def _tpcc(objs, idx, params):
    return tpcc_points(_p(objs, idx[0]), _p(objs, idx[1]), _p(objs, idx[2])), TPCC


def _deictic(objs, idx, params):
    o, r, c = _p(objs, idx[0]), _p(objs, idx[1]), _p(objs, idx[2])
    codes = sector_codes(deictic_bearing(o, r, c), 4)
    codes = np.where(np.all(c == r, axis=-1), np.int8(4), codes)
    return np.where(np.all(o == r, axis=-1), np.int8(-1), codes).astype(np.int8), DEICTIC


def _inside_box(p: np.ndarray, b: np.ndarray) -> np.ndarray:
    return (
        (p[..., 0] >= b[..., 0]) & (p[..., 0] <= b[..., 2])
        & (p[..., 1] >= b[..., 1]) & (p[..., 1] <= b[..., 3])
    )  # fmt: skip


def _between(objs, idx, params):
    corridor = float(params.get("corridor", CORRIDOR))
    b1, b2 = _b(objs, idx[0]), _b(objs, idx[1])
    p = _p(objs, idx[2])
    margin = between_margin(p, _p(objs, idx[0]), _p(objs, idx[1]), box_sizes(b1), box_sizes(b2), corridor)
    holds = (margin > 0) & ~_inside_box(p, b1) & ~_inside_box(p, b2)
    return np.where(holds, 0, 1).astype(np.int8), BETWEEN


def _registry() -> Mapping[str, Calculus]:
    rcc_doc = "RCC{}: region connection calculus on boxes (QSRlib-compatible)"
    ra_conv = {f"{x},{y}": f"{ALLEN_CONVERSE[x]},{ALLEN_CONVERSE[y]}" for x in ALLEN for y in ALLEN}
    cardir_conv = dict(zip(CARDIR, ("s", "sw", "w", "nw", "n", "ne", "e", "se", "eq")))
    cone4_conv = dict(zip(CONE4, ("s", "e", "n", "w", "eq")))
    cone8_conv = dict(zip(CONE8, ("s", "se", "e", "ne", "n", "nw", "w", "sw", "eq")))
    rcc_conv = {
        "rcc2": {r: r for r in RCC2},
        "rcc4": None,  # eq counts as pp, so pp's converse is not a single relation
        "rcc5": {"dr": "dr", "po": "po", "pp": "ppi", "ppi": "pp", "eq": "eq"},
        "rcc8": dict(RCC8_CONVERSE),
    }
    items = [
        Calculus("rcc2", 2, RCC2, rcc_doc.format(2), (), True, rcc_conv["rcc2"], _rcc("rcc2")),
        Calculus("rcc4", 2, RCC4, rcc_doc.format(4), (), True, rcc_conv["rcc4"], _rcc("rcc4")),
        Calculus("rcc5", 2, RCC5, rcc_doc.format(5), (), True, rcc_conv["rcc5"], _rcc("rcc5")),
        Calculus("rcc8", 2, RCC8, rcc_doc.format(8), (), True, rcc_conv["rcc8"], _rcc("rcc8")),
        Calculus("cardir", 2, CARDIR, "cone-based cardinal directions, 8 cones (QSRlib)", (), True,
                 cardir_conv, _cardir),
        Calculus("cone4", 2, CONE4, "cone-based cardinal directions, 4 cones of 90 degrees", (),
                 False, cone4_conv, _cone(4, CONE4)),
        Calculus("cone8", 2, CONE8, "cone-based cardinal directions, 8 cones of 45 degrees", (),
                 False, cone8_conv, _cone(8, CONE8)),
        Calculus("projection", 2, CARDIR, "projection-based cardinal directions, neutral zone",
                 ("neutral",), False, None, _projection),
        Calculus("intrinsic4", 2, INTRINSIC4, "intrinsic front/left/back/right of the ground",
                 (), False, None, _intrinsic(4, INTRINSIC4)),
        Calculus("intrinsic8", 2, INTRINSIC8, "intrinsic 8 sectors of the ground", (), False,
                 None, _intrinsic(8, INTRINSIC8)),
        Calculus("ra", 2, ra_names(), "rectangle algebra: Allen relations on x and y", (), True,
                 ra_conv, _ra),
        Calculus("argd", 2, ARGD_DEFAULT.names, "absolute distance bands between centres",
                 ("argd",), True, None, _argd),
        Calculus("reld", 2, RELD, "distance bands on the gap, relative to the objects' size",
                 ("model",), False, {r: r for r in RELD}, _reld),
        Calculus("support", 2, SUPPORT, "2D support/containment: footprint inside", (), False,
                 {"on": "supports", "supports": "on", "none": "none"}, _support),
        Calculus("tpcc", 3, TPCC, "ternary point configuration calculus (double cross, QSRlib)",
                 (), True, None, _tpcc),
        Calculus("deictic", 3, DEICTIC, "deictic directions seen by an observer", (), False,
                 None, _deictic),
        Calculus("between", 3, BETWEEN, "target between two grounds", ("corridor",), False,
                 None, _between),
    ]  # fmt: skip
    modules = {
        "rcc2": "qsr.topology", "rcc4": "qsr.topology", "rcc5": "qsr.topology",
        "rcc8": "qsr.topology", "cardir": "qsr.directions", "cone4": "qsr.directions",
        "cone8": "qsr.directions", "projection": "qsr.directions",
        "intrinsic4": "qsr.directions", "intrinsic8": "qsr.directions",
        "ra": "qsr.rectangle", "argd": "qsr.distance", "reld": "qsr.distance",
        "support": "qsr.support", "tpcc": "qsr.doublecross", "deictic": "qsr.doublecross",
        "between": "qsr.between",
    }  # fmt: skip
    return MappingProxyType({c.id: replace(c, documented_in=modules[c.id]) for c in items})


CALCULI: Mapping[str, Calculus] = _registry()
"""Every calculus by id (read-only)."""


def calculus(calculus_id: str) -> Calculus:
    """The registered calculus ``calculus_id`` or :class:`UnknownCalculusError`.

    >>> calculus("rcc8").relations[:3]
    ('dc', 'ec', 'po')
    """
    try:
        return CALCULI[calculus_id]
    except KeyError:
        known = ", ".join(CALCULI)
        raise UnknownCalculusError(f"unknown calculus {calculus_id!r} (known: {known})") from None


def tuples_for(n: int, arity: int) -> np.ndarray:
    """Every ordered tuple of distinct indices among ``n`` objects, in lexicographic order
    (QSRlib's order of pairs and triples): an ``(m, arity)`` array."""
    return np.array(list(itertools.permutations(range(n), arity)), dtype=np.intp).reshape(-1, arity)


def compute(
    calculus_id: str,
    objs: ObjectArrays,
    tuples: np.ndarray | None = None,
    **params: Any,
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]]:
    """Relations of ``calculus_id`` for many tuples at once (the batch path of the
    calculi of thesis 3.1.2).

    Returns ``(tuples, codes, names)``: the ``(m, arity)`` index tuples (every ordered tuple
    of distinct objects by default), codes ``(..., m)`` indexing ``names`` (-1 = undefined).

    >>> objs = ObjectArrays.from_xywl(["a", "b"], np.array([[5, 5, 2, 2], [2, 2, 2, 2.]]))
    >>> t, codes, names = compute("cardir", objs)
    >>> [names[c] for c in codes]
    ['ne', 'sw']
    """
    calc = calculus(calculus_id)
    unknown = set(params) - set(calc.params)
    if unknown:
        raise QSRValueError(f"{calculus_id}: unknown parameter(s) {', '.join(sorted(unknown))}")
    n = len(objs.names)
    if tuples is None:
        tuples = tuples_for(n, calc.arity)
    tuples = np.asarray(tuples, dtype=np.intp).reshape(-1, calc.arity)
    if tuples.size and (tuples.min() < 0 or tuples.max() >= n):
        raise QSRValueError(f"{calculus_id}: object index out of range")
    codes, names = calc.compute(objs, tuple(tuples[:, k] for k in range(calc.arity)), params)
    return tuples, codes, names


def relate(calculus_id: str, *regions: Region, **params: Any) -> str | None:
    """The relation of ``calculus_id`` between concrete regions (first w.r.t. second; for
    ternary calculi in the calculus's own order). RCC calculi are exact on the geometries
    (DE-9IM); the others use centroids, bounding boxes and headings as in the batch path.

    >>> from qsr.base import box_region
    >>> relate("rcc8", box_region("a", 0, 0, 1, 1), box_region("b", 0, 0, 4, 4))
    'ntpp'
    """
    calc = calculus(calculus_id)
    if len(regions) != calc.arity:
        raise QSRValueError(f"{calculus_id} relates {calc.arity} regions, got {len(regions)}")
    if calculus_id.startswith("rcc"):
        from qsr.topology import RCC_PROJECTIONS, rcc8_exact

        if params:
            raise QSRValueError(f"{calculus_id}: unknown parameter(s) {', '.join(sorted(params))}")
        return RCC_PROJECTIONS[calculus_id][rcc8_exact(regions[0].geometry, regions[1].geometry)]
    objs = ObjectArrays.from_regions(regions)
    _, codes, names = compute(calculus_id, objs, np.arange(calc.arity)[None, :], **params)
    code = int(codes[0])
    return None if code < 0 else names[code]
