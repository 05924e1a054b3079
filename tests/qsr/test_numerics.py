"""Sector decisions do not depend on the CPU: the vectorised calculi agree with the scalar
libm path even when numpy's ``arctan2``/``sin`` are off by an ulp (as its AVX-512 paths are)."""

from __future__ import annotations

import itertools
import math
import os

import numpy as np
import pytest

from qsr.directions import (
    CARDIR,
    cardir_box_scalar,
    cardir_boxes,
    relative_bearing,
    sector_codes,
    sector_of,
)
from qsr.doublecross import TPCC, deictic_bearing, tpcc_point_scalar, tpcc_points

_REAL_ARCTAN2, _REAL_SIN = np.arctan2, np.sin
GRID = [(float(x), float(y)) for x in range(-2, 3) for y in range(-2, 3)]


def _ulp_off(direction: float):
    def arctan2(y, x, *args, **kwargs):
        a = _REAL_ARCTAN2(y, x, *args, **kwargs)
        return np.nextafter(a, direction * np.inf)

    def sin(x, *args, **kwargs):
        return np.nextafter(_REAL_SIN(x, *args, **kwargs), direction * np.inf)

    return arctan2, sin


@pytest.fixture(params=[0.0, 1.0, -1.0], ids=["numpy", "ulp-up", "ulp-down"])
def simd(request, monkeypatch):
    """numpy as it is, or with arctan2 and sin one ulp up or down (a different CPU)."""
    if request.param:
        arctan2, sin = _ulp_off(request.param)
        monkeypatch.setattr(np, "arctan2", arctan2)
        monkeypatch.setattr(np, "sin", sin)
    return request.param


def _triples() -> np.ndarray:
    return np.array(list(itertools.product(GRID, repeat=3)))


def test_tpcc_on_integer_points_agrees_with_libm_on_any_cpu(simd):
    t = _triples()
    codes = tpcc_points(t[:, 0], t[:, 1], t[:, 2])
    ours = [TPCC[int(k)] for k in codes]
    expected = [tpcc_point_scalar(tuple(o), tuple(r), tuple(c)) for o, r, c in t.tolist()]
    assert ours == expected


def test_cardir_on_integer_boxes_agrees_with_libm_on_any_cpu(simd):
    pairs = np.array(list(itertools.product(GRID, repeat=2)))
    a = np.concatenate([pairs[:, 0] - 1, pairs[:, 0] + 1], axis=1)
    b = np.concatenate([pairs[:, 1] - 0.5, pairs[:, 1] + 0.5], axis=1)
    ours = [CARDIR[int(k)] for k in cardir_boxes(a, b)]
    assert ours == [cardir_box_scalar(tuple(x), tuple(y)) for x, y in zip(a.tolist(), b.tolist())]


@pytest.mark.parametrize("sectors", [4, 8])
@pytest.mark.parametrize("heading", [0.0, 45.0, 90.0, 22.5, -135.0])
def test_relative_bearing_sectors_agree_with_libm_on_any_cpu(simd, sectors, heading):
    pairs = np.array([(g, t) for g, t in itertools.product(GRID, repeat=2) if g != t])
    codes = sector_codes(relative_bearing(pairs[:, 0], pairs[:, 1], heading), sectors)
    expected = [
        sector_of((math.degrees(math.atan2(t[1] - g[1], t[0] - g[0])) - heading) % 360.0, sectors)
        for g, t in pairs.tolist()
    ]
    assert codes.tolist() == expected


def test_deictic_sectors_agree_with_libm_on_any_cpu(simd):
    t = np.array([x for x in _triples().tolist() if x[0] != x[1] and x[1] != x[2]])
    codes = sector_codes(deictic_bearing(t[:, 0], t[:, 1], t[:, 2]), 4)
    expected = []
    for o, r, c in t.tolist():
        sight = math.degrees(math.atan2(r[1] - o[1], r[0] - o[0]))
        to_ref = math.degrees(math.atan2(c[1] - r[1], c[0] - r[0]))
        expected.append(sector_of((to_ref - sight) % 360.0, 4))
    assert codes.tolist() == expected


def test_the_perturbation_really_changes_undefended_decisions(monkeypatch):
    # the fixture is not vacuous: an ulp moves a raw 45-degree decision across the edge
    arctan2, _ = _ulp_off(-1.0)
    raw = np.floor(np.degrees(arctan2(1.0, 1.0)) / 45.0)
    assert raw == 0.0 and math.floor(math.degrees(math.atan2(1.0, 1.0)) / 45.0) == 1


def test_a_simd_restricted_run_really_runs_without_those_paths():
    # make test reruns the pinned tests with NPY_DISABLE_CPU_FEATURES; check it took effect
    disabled = os.environ.get("NPY_DISABLE_CPU_FEATURES", "").split()
    if not disabled:
        pytest.skip("not the SIMD-restricted run")
    from numpy._core._multiarray_umath import __cpu_features__

    assert [f for f in disabled if __cpu_features__.get(f)] == []
