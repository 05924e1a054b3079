"""Reference frames R and 2D rigid transforms (thesis Def. 4.2, Alg. 4 align)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import box

from kbengine.errors import KBValueError
from kbengine.semantic_map.frames import FrameTree, Transform2D

finite = st.floats(-100, 100, allow_nan=False)
transforms = st.builds(Transform2D, finite, finite, st.floats(-360, 360, allow_nan=False))


@settings(max_examples=50, derandomize=True)
@given(transforms, transforms, st.lists(st.tuples(finite, finite), min_size=1, max_size=5))
def test_composition_and_inverse(a, b, pts):
    p = np.array(pts)
    np.testing.assert_allclose((a @ b).apply(p), a.apply(b.apply(p)), atol=1e-7)
    np.testing.assert_allclose(a.inverse().apply(a.apply(p)), p, atol=1e-7)


def test_rigid_transform_keeps_areas_and_moves_geometry():
    t = Transform2D(1.0, -2.0, 90.0)
    g = t.apply_geometry(box(0, 0, 2, 1))
    assert g.area == pytest.approx(2.0)
    assert [round(v, 9) for v in g.bounds] == [0.0, -2.0, 1.0, 0.0]


def test_frame_tree_chains_frames():
    tree = FrameTree()
    tree.set("base", Transform2D(2.0, 0.0, 90.0))
    tree.set("camera", Transform2D(0.5, 0.0, 0.0), parent="base")
    x, y = tree.transform("camera", "map").apply_point((1.0, 0.0))
    assert (round(x, 9), round(y, 9)) == (2.0, 1.5)
    x, y = tree.transform("map", "camera").apply_point((2.0, 1.5))
    assert (round(x, 9), round(y, 9)) == (1.0, 0.0)
    assert FrameTree.from_dict(tree.to_dict()).to_dict() == tree.to_dict()
    with pytest.raises(KBValueError, match="unknown reference frame"):
        tree.lookup("lidar")
    with pytest.raises(KBValueError, match="cannot be moved"):
        tree.set("map", Transform2D())
    with pytest.raises(KBValueError):
        Transform2D.from_list([1, "x", 0])
