"""Reference frames R and 2D rigid transforms (thesis 4.1.1, Def. 4.2; the ``align`` step of Alg. 4).

A semantic map expresses every geometrical element in one reference frame R (Remark 4.2).
Data perceived in another frame (the robot's base, a camera, another map) is aligned
before it is merged: :class:`Transform2D` is a rigid motion of the plane (rotation, then
translation) and :class:`FrameTree` keeps, for each named frame, the transform that maps
its coordinates into R.

Angles are in degrees (files and the public API); radians appear only inside the maths.

>>> t = Transform2D(1.0, 2.0, 90.0)
>>> [round(v, 6) for v in t.apply_point((1.0, 0.0))]
[1.0, 3.0]
>>> [round(v, 6) for v in t.inverse().apply_point((1.0, 3.0))]
[1.0, 0.0]
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import shapely
from shapely import affinity

from kbengine.errors import KBValueError

__all__ = ["FrameTree", "Transform2D", "MAP_FRAME"]

#: The default name of the semantic map's global frame R.
MAP_FRAME = "map"


@dataclass(frozen=True)
class Transform2D:
    """A rigid transform of the plane: ``p' = Rot(yaw) p + (x, y)``, yaw in degrees.

    ``T_ab`` maps coordinates expressed in frame *b* into frame *a*; composition is
    ``T_ac = T_ab @ T_bc`` (thesis 4.3: "applying the transformation offset between the
    original frame R_1 and R_GT").
    """

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0

    @staticmethod
    def identity() -> Transform2D:
        """The transform that changes nothing."""
        return Transform2D()

    @property
    def matrix(self) -> np.ndarray:
        """The 3x3 homogeneous matrix of the transform."""
        c, s = math.cos(math.radians(self.yaw)), math.sin(math.radians(self.yaw))
        return np.array([[c, -s, self.x], [s, c, self.y], [0.0, 0.0, 1.0]])

    @staticmethod
    def from_matrix(m: np.ndarray) -> Transform2D:
        """The transform of a 3x3 homogeneous rigid matrix."""
        return Transform2D(float(m[0, 2]), float(m[1, 2]), math.degrees(math.atan2(m[1, 0], m[0, 0])))

    def __matmul__(self, other: Transform2D) -> Transform2D:
        return Transform2D.from_matrix(self.matrix @ other.matrix)

    def inverse(self) -> Transform2D:
        """The transform that undoes this one."""
        return Transform2D.from_matrix(np.linalg.inv(self.matrix))

    def apply_point(self, p: tuple[float, float]) -> tuple[float, float]:
        """One point ``(x, y)`` in the target frame."""
        q = self.apply(np.asarray([p], dtype=float))[0]
        return float(q[0]), float(q[1])

    def apply(self, points: np.ndarray) -> np.ndarray:
        """An ``(N, 2)`` array of points in the target frame."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        m = self.matrix
        return pts @ m[:2, :2].T + m[:2, 2]

    def apply_geometry(self, geometry: shapely.Geometry) -> shapely.Geometry:
        """A shapely geometry in the target frame."""
        m = self.matrix
        return affinity.affine_transform(
            geometry, [m[0, 0], m[0, 1], m[1, 0], m[1, 1], m[0, 2], m[1, 2]]
        )

    def is_identity(self, tol: float = 1e-12) -> bool:
        """Whether the transform changes nothing (within ``tol``)."""
        return abs(self.x) <= tol and abs(self.y) <= tol and abs(self.yaw) <= tol

    def to_list(self) -> list[float]:
        """``[x, y, yaw_degrees]`` for files."""
        return [self.x, self.y, self.yaw]

    @staticmethod
    def from_list(values: Any) -> Transform2D:
        """The transform of ``[x, y, yaw_degrees]``; a bad value is a :class:`KBValueError`."""
        try:
            x, y, yaw = (float(v) for v in values)
        except (TypeError, ValueError) as exc:
            raise KBValueError(f"a transform is [x, y, yaw_degrees], got {values!r}") from exc
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise KBValueError(f"a transform needs finite numbers, got {values!r}")
        return Transform2D(x, y, yaw)


@dataclass
class FrameTree:
    """Named frames and their transforms into the map frame R (thesis Def. 4.2, Alg. 4 align).

    ``to_root[name]`` is ``T_R,name``: it maps coordinates of frame *name* into R.

    >>> frames = FrameTree()
    >>> frames.set("base", Transform2D(2.0, 0.0, 0.0))
    >>> frames.transform("base", "map").apply_point((1.0, 1.0))
    (3.0, 1.0)
    """

    root: str = MAP_FRAME
    to_root: dict[str, Transform2D] = field(default_factory=dict)

    def set(self, name: str, transform: Transform2D, parent: str | None = None) -> None:
        """Declare (or move) frame ``name`` whose pose in ``parent`` (default R) is ``transform``."""
        if name == self.root:
            raise KBValueError(f"the root frame {self.root!r} cannot be moved")
        parent_tf = self.lookup(parent or self.root)
        self.to_root[name] = parent_tf @ transform

    def lookup(self, name: str) -> Transform2D:
        """``T_R,name``; an unknown frame is a :class:`KBValueError`."""
        if name == self.root:
            return Transform2D.identity()
        try:
            return self.to_root[name]
        except KeyError:
            known = ", ".join(sorted([self.root, *self.to_root]))
            raise KBValueError(f"unknown reference frame {name!r} (known: {known})") from None

    def transform(self, source: str, target: str) -> Transform2D:
        """The transform mapping coordinates of ``source`` into ``target``."""
        return self.lookup(target).inverse() @ self.lookup(source)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description."""
        return {"root": self.root, "frames": {k: v.to_list() for k, v in sorted(self.to_root.items())}}

    @staticmethod
    def from_dict(data: dict[str, Any]) -> FrameTree:
        """The tree described by :meth:`to_dict`."""
        tree = FrameTree(root=str(data.get("root", MAP_FRAME)))
        for name, values in dict(data.get("frames", {})).items():
            tree.to_root[str(name)] = Transform2D.from_list(values)
        return tree
