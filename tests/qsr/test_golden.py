"""Conformance with QSRlib's own golden files (issue 4): every line of every file."""

from __future__ import annotations

import json
import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from qsr.calculi import tuples_for
from qsr.directions import cardir_box_scalar
from qsr.doublecross import tpcc_point_scalar
from qsr.qsrlib import QSRlibTrace, golden_lines, golden_text, read_qsrlib_csv
from qsr.topology import rcc8_box_scalar
from tests.qsr.conftest import GOLDEN

CASES = [
    ("data1", c) for c in ("rcc2", "rcc4", "rcc5", "rcc8", "cardir", "ra")
] + [(d, c) for d in ("data2", "data4") for c in ("rcc8", "cardir", "ra", "argd", "tpcc")]


@cache
def _trace(name: str) -> QSRlibTrace:
    return read_qsrlib_csv(GOLDEN / f"{name}.csv")


def _expected(data: str, calc: str) -> list[str]:
    return json.loads((GOLDEN / f"{data}_{calc}_defaults.txt").read_text())


def test_every_listed_golden_file_is_present():
    names = {p.name for p in GOLDEN.glob("*_defaults.txt")}
    assert {f"{d}_{c}_defaults.txt" for d, c in CASES} <= names
    assert (GOLDEN / "LICENSE").exists() and (GOLDEN / "README.md").exists()


@pytest.mark.parametrize(("data", "calc"), CASES, ids=[f"{d}-{c}" for d, c in CASES])
def test_agrees_with_every_golden_line(data, calc):
    expected = _expected(data, calc)
    ours = golden_lines(_trace(data), [calc])
    assert len(ours) == len(expected)
    mismatches = [(i, a, b) for i, (a, b) in enumerate(zip(ours, expected)) if a != b]
    assert mismatches == []


@pytest.mark.parametrize("calc", ["rcc8", "tpcc"])
def test_golden_text_is_byte_identical(calc):
    assert golden_text(_trace("data2"), [calc]) == (GOLDEN / f"data2_{calc}_defaults.txt").read_text()


def _relations(lines: list[str]) -> list[str]:
    return [re.search(r": '([^']*)'\}$", line).group(1) for line in lines]


@pytest.mark.parametrize(("data", "rows"), [("data1", 49), ("data2", 2000), ("data4", 2000)])
def test_scalar_reference_agrees_with_golden_rcc8_and_cardir(data, rows):
    # the plain-Python per-pair reference (the benchmark's baseline) on the first rows
    trace = _trace(data)
    boxes = trace.objects().boxes[:rows].tolist()
    pairs = tuples_for(len(trace.names), 2).tolist()
    for calc, fn in (("rcc8", rcc8_box_scalar), ("cardir", cardir_box_scalar)):
        ours = [fn(step[i], step[j]) for step in boxes for i, j in pairs]
        assert ours == _relations(_expected(data, calc)[: rows * len(pairs)])


def test_scalar_reference_agrees_with_golden_tpcc():
    pts = _trace("data4").objects().points[:2000].tolist()
    triples = tuples_for(3, 3).tolist()
    ours = [tpcc_point_scalar(step[a], step[b], step[c]) for step in pts for a, b, c in triples]
    assert ours == _relations(_expected("data4", "tpcc")[: 2000 * len(triples)])


def test_several_calculi_share_one_dict_per_line():
    lines = golden_lines(_trace("data1"), ["rcc8", "cardir"])
    assert lines[0] == "1.0,o1,o2,{'rcc8': 'dc', 'cardir': 'ne'}"
    rcc8 = _relations(_expected("data1", "rcc8"))
    cardir = _relations(_expected("data1", "cardir"))
    assert lines == [
        f"{line.split(',{')[0]},{{'rcc8': '{r}', 'cardir': '{c}'}}"
        for line, r, c in zip(_expected("data1", "rcc8"), rcc8, cardir)
    ]


def test_argd_bands_change_with_parameters():
    lines = golden_lines(_trace("data2"), ["argd"], {"argd": {"argd": "touch=5,apart=1000"}})
    d = np.hypot(*(_trace("data2").xywl[0, 0, :2] - _trace("data2").xywl[0, 1, :2]))
    assert lines[0] == f"1.0,o1,o2,{{'argd': '{'touch' if d <= 5 else 'apart'}'}}"
    assert set(_relations(lines)) == {"touch", "apart"}


def test_golden_readme_says_where_the_copy_came_from():
    text = Path(GOLDEN / "README.md").read_text()
    assert "strands_qsr_lib" in text and "qsr_lib/tests/data/" in text
    assert "/work/" not in text and "../" + "shared" not in text
