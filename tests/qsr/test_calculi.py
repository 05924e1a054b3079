"""Concrete cases of each registered calculus, and the registry itself (thesis 3.1.2)."""

from __future__ import annotations

import numpy as np
import pytest
from shapely import Polygon

import qsr
from qsr import ObjectArrays, box_region, compute, relate
from qsr.calculi import calculus


def _pairwise(cid: str, rows, headings=None, **params) -> dict[tuple[str, str], str | None]:
    names = [f"o{i}" for i in range(len(rows))]
    objs = ObjectArrays.from_xywl(names, np.array(rows, dtype=float), headings)
    tuples, codes, rel = compute(cid, objs, **params)
    return {
        tuple(names[i] for i in t): (None if c < 0 else rel[c])
        for t, c in zip(tuples.tolist(), codes.tolist())
    }


def test_unknown_calculus_and_parameter():
    with pytest.raises(qsr.UnknownCalculusError) as info:
        calculus("rcc9")
    assert isinstance(info.value, KeyError) and "rcc8" in str(info.value)
    objs = ObjectArrays.from_xywl(["a", "b"], np.array([[0, 0, 1, 1], [3, 0, 1, 1.0]]))
    with pytest.raises(qsr.QSRValueError):
        compute("rcc8", objs, neutral=1.0)
    with pytest.raises(qsr.QSRValueError):
        compute("rcc8", objs, np.array([[0, 5]]))


def test_registry_is_read_only():
    with pytest.raises(TypeError):
        qsr.CALCULI["mine"] = calculus("rcc8")  # type: ignore[index]


def test_rcc_calculi_group_rcc8_as_qsrlib_does():
    rows = [(0, 0, 2, 2), (0, 0, 2, 2), (2, 0, 2, 2), (0.5, 0, 1, 1), (9, 9, 1, 1)]
    expect = {
        "rcc8": ["eq", "ec", "tppi", "dc"],
        "rcc5": ["eq", "dr", "ppi", "dr"],
        "rcc4": ["pp", "po", "ppi", "dc"],
        "rcc2": ["c", "c", "c", "dc"],
    }
    for cid, values in expect.items():
        rel = _pairwise(cid, rows)
        assert [rel[("o0", f"o{k}")] for k in range(1, 5)] == values, cid


def test_exact_rcc_on_polygons_differs_from_the_bounding_box():
    ell = qsr.Region("ell", Polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 4), (0, 4)]))
    in_the_notch = box_region("box", 3, 3, 1, 1)
    assert relate("rcc8", in_the_notch, ell) == "dc"  # exact
    boxes = ObjectArrays.from_regions([in_the_notch, ell])
    _, codes, names = compute("rcc8", boxes, np.array([[0, 1]]))
    assert names[codes[0]] == "ntpp"  # QSRlib-style, on the bounding box


def test_cone_calculi():
    rows = [(0, 0, 1, 1), (0, 5, 1, 1), (5, 5, 1, 1), (5, 1, 1, 1), (0, 0, 2, 2)]
    c4 = _pairwise("cone4", rows)
    c8 = _pairwise("cone8", rows)
    cd = _pairwise("cardir", rows)
    assert [c4[(f"o{k}", "o0")] for k in (1, 2, 3, 4)] == ["n", "n", "e", "eq"]
    assert [c8[(f"o{k}", "o0")] for k in (1, 2, 3, 4)] == ["n", "ne", "e", "eq"]
    assert [cd[(f"o{k}", "o0")] for k in (1, 2, 3, 4)] == ["n", "ne", "e", "eq"]


def test_projection_with_neutral_zone():
    rows = [(0, 0, 4, 2), (1.5, 3, 1, 1), (3, 3, 1, 1), (2.2, 0.5, 1, 1), (-4, -4, 1, 1)]
    plain = _pairwise("projection", rows)
    assert [plain[(f"o{k}", "o0")] for k in (1, 2, 3, 4)] == ["n", "ne", "e", "sw"]
    wide = _pairwise("projection", rows, neutral=1.0)
    assert [wide[(f"o{k}", "o0")] for k in (1, 2, 3, 4)] == ["n", "n", "eq", "sw"]


def test_intrinsic_sectors_follow_the_front_normal():
    # ground o0 faces east (heading 0): its front is east, its own left north
    rows = [(0, 0, 1, 1), (3, 0, 1, 1), (0, 3, 1, 1), (-3, 0, 1, 1), (0, -3, 1, 1),
            (3, 3, 1, 1), (-3, -2, 1, 1), (0, 0, 3, 3)]  # fmt: skip
    headings = np.array([0.0] + [np.nan] * 7)
    i4 = _pairwise("intrinsic4", rows, headings)
    i8 = _pairwise("intrinsic8", rows, headings)
    others = [f"o{k}" for k in range(1, 8)]
    assert [i4[(o, "o0")] for o in others] == [
        "front", "left", "back", "right", "left", "back", "same"]  # fmt: skip
    assert [i8[(o, "o0")] for o in others] == [
        "front", "left", "back", "right", "front_left", "back_right", "same"]  # fmt: skip
    assert i4[("o0", "o1")] is None  # o1 has no heading


def test_reld_bands_relative_to_size():
    # two unit boxes: near limit 0.8 m, far beyond 2.4 m (DistanceModel defaults)
    rows = [(0, 0, 1, 1), (1.01, 0, 1, 1), (1.3, 0, 1, 1), (1.7, 0, 1, 1), (3.0, 0, 1, 1), (5, 0, 1, 1)]
    rel = _pairwise("reld", rows)
    assert [rel[("o0", f"o{k}")] for k in range(1, 6)] == ["touching", "close", "near", "medium", "far"]
    tight = _pairwise("reld", rows, model=qsr.DistanceModel(near_min=0.1, near_factor=0.0))
    assert (tight[("o0", "o1")], tight[("o0", "o3")]) == ("touching", "far")


def test_argd_custom_bands_and_beyond_the_last():
    rows = [(0, 0, 1, 1), (1, 0, 1, 1), (3, 0, 1, 1), (100, 0, 1, 1)]
    rel = _pairwise("argd", rows, argd="touch=1,apart=5")
    assert [rel[("o0", f"o{k}")] for k in (1, 2, 3)] == ["touch", "apart", "apart"]
    with pytest.raises(qsr.QSRValueError):
        _pairwise("argd", rows, argd="a=5,b=5")


def test_support_and_between_and_deictic_calculi():
    rows = [(0, 0, 4, 2), (0.5, 0.2, 0.5, 0.5), (10, 0, 2, 2), (5, 0.3, 0.5, 0.5), (5, 9, 1, 1)]
    sup = _pairwise("support", rows)
    assert (sup[("o1", "o0")], sup[("o0", "o1")], sup[("o2", "o0")]) == ("on", "supports", "none")
    names = [f"o{k}" for k in range(5)]
    objs = ObjectArrays.from_xywl(names, np.array(rows, dtype=float))
    _, codes, rel = compute("between", objs, np.array([[0, 2, 3], [0, 2, 4], [0, 2, 1]]))
    assert [rel[c] for c in codes] == ["between", "outside", "outside"]
    # observer o4 (north, looking south at o3): o0 (west) is on its right, o2 on its left
    _, codes, rel = compute("deictic", objs, np.array([[4, 3, 0], [4, 3, 2], [4, 3, 3], [3, 3, 0]]))
    assert [rel[c] if c >= 0 else None for c in codes] == ["right", "left", "same", None]


def test_ra_pairs_allen_relations_per_axis():
    rel = _pairwise("ra", [(0, 0, 2, 2), (2, 0, 2, 4), (0.2, 0, 1, 1), (0.5, 0, 1, 1)])
    assert rel[("o0", "o1")] == "m,d"
    assert rel[("o1", "o0")] == "mi,di"
    assert rel[("o2", "o0")] == "d,d"
    assert rel[("o3", "o0")] == "f,d" and rel[("o0", "o3")] == "fi,di"
