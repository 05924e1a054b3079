"""Rectangle Algebra (RA): Allen's interval relations on both axes (thesis 3.1.2, Balbiani
et al.'s rectangle algebra used to approximate spatial regions).

The RA relation of box *a* with respect to box *b* is the pair ``"X,Y"`` of the Allen
relations of a's x-extent to b's x-extent and of a's y-extent to b's y-extent (QSRlib's
``ra``, qfactor 0). Allen relations of interval ``[s1, e1]`` to ``[s2, e2]``:

====  ==========================  ====  ==========================
``<`` before: e1 < s2             ``>`` after: s1 > e2
``m`` meets: e1 = s2              ``mi`` met by: s1 = e2
``o`` overlaps: s1<s2<e1<e2       ``oi`` overlapped by: s2<s1<e2<e1
``s`` starts: s1 = s2, e1 < e2    ``si`` started by: s1 = s2, e1 > e2
``d`` during: s2<s1, e1<e2        ``di`` contains: s1<s2, e2<e1
``f`` finishes: e1 = e2, s1 > s2  ``fi`` finished by: e1 = e2, s1 < s2
``=`` equal
====  ==========================  ====  ==========================
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

__all__ = ["ALLEN", "ALLEN_CONVERSE", "allen", "ra_boxes", "ra_names"]

ALLEN: tuple[str, ...] = ("<", "m", "o", "s", "d", "f", "=", ">", "mi", "oi", "si", "di", "fi")
"""The 13 Allen relations; :func:`allen` returns indices into this tuple."""

ALLEN_CONVERSE: Mapping[str, str] = MappingProxyType({
    "<": ">", "m": "mi", "o": "oi", "s": "si", "d": "di", "f": "fi", "=": "=",
    ">": "<", "mi": "m", "oi": "o", "si": "s", "di": "d", "fi": "f",
})  # fmt: skip
"""rel(i1, i2) -> rel(i2, i1)."""


def allen(s1: np.ndarray, e1: np.ndarray, s2: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """Allen relation codes (indices into :data:`ALLEN`) of ``[s1, e1]`` to ``[s2, e2]``,
    vectorised over broadcastable arrays (intervals of positive length).

    >>> [ALLEN[c] for c in allen(np.array([0., 0., 1.]), np.array([1., 2., 2.]), 1., 2.)]
    ['m', 'fi', '=']
    """
    s1, e1, s2, e2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (s1, e1, s2, e2)))
    conditions = [
        e1 < s2,
        e1 == s2,
        (s1 == s2) & (e1 == e2),
        s1 > e2,
        s1 == e2,
        (s1 == s2) & (e1 < e2),
        (s1 == s2) & (e1 > e2),
        (e1 == e2) & (s1 > s2),
        (e1 == e2) & (s1 < s2),
        (s1 > s2) & (e1 < e2),
        (s1 < s2) & (e1 > e2),
        (s1 < s2) & (e1 < e2),  # remaining: overlaps
    ]
    codes = [0, 1, 6, 7, 8, 3, 10, 5, 12, 4, 11, 2]
    return np.select(conditions, codes, default=9).astype(np.int8)  # default: oi


def ra_boxes(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Allen codes on x and on y of boxes ``a`` w.r.t. boxes ``b`` (``(..., 4)`` arrays of
    ``(minx, miny, maxx, maxy)``)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    return (
        allen(a[..., 0], a[..., 2], b[..., 0], b[..., 2]),
        allen(a[..., 1], a[..., 3], b[..., 1], b[..., 3]),
    )


def ra_names() -> tuple[str, ...]:
    """The 169 RA relation names ``"X,Y"``, indexed by ``13 * x_code + y_code``."""
    return tuple(f"{x},{y}" for x in ALLEN for y in ALLEN)
