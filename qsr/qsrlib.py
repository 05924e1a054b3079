"""QSRlib compatibility: its CSV world traces and its golden-file output format
(thesis 3.1.2; conformance with QSRlib, strands-project/strands_qsr_lib).

Input: a CSV file whose header names groups of five columns ``oK,xK,yK,wK,lK``; each row
is one time step (row k, 1-based, is timestamp ``k.0``) giving per object its name, box
centre ``x, y`` and full extents ``w`` (along x) and ``l`` (along y).

Output: :func:`golden_lines` -- one string per ordered pair (or triple, for ternary
calculi) and time step, in QSRlib's format
``"<t>,<o1>,<o2>,{'<calculus>': '<relation>'}"`` (several calculi:
``{'rcc8': 'dc', 'cardir': 'ne'}``), time steps in order and, within one, every ordered
tuple of distinct objects in lexicographic order of their column position.
:func:`golden_text` is the whole file: ``json.dumps`` of that list, no trailing newline,
byte-identical to QSRlib's ``dataN_<calculus>_defaults.txt``.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from qsr.calculi import ObjectArrays, calculus, compute, tuples_for
from qsr.errors import QSRInputError, QSRValueError

__all__ = ["QSRlibTrace", "read_qsrlib_csv", "parse_qsrlib_csv", "golden_lines", "golden_text"]


@dataclass(frozen=True)
class QSRlibTrace:
    """A QSRlib world trace read from CSV: object names, ``xywl (T, n, 4)`` and the
    timestamps ``1.0 .. T``."""

    names: tuple[str, ...]
    xywl: np.ndarray

    @property
    def timestamps(self) -> list[str]:
        """QSRlib's timestamp strings ``"1.0", "2.0", ...``."""
        return [repr(float(k)) for k in range(1, len(self.xywl) + 1)]

    def objects(self) -> ObjectArrays:
        """The trace as :class:`~qsr.calculi.ObjectArrays` with a leading time axis."""
        return ObjectArrays.from_xywl(self.names, self.xywl)


def parse_qsrlib_csv(text: str, source: str = "<csv>") -> QSRlibTrace:
    """Parse QSRlib CSV text; errors name ``source``, the line and the field."""
    rows = list(csv.reader(text.splitlines()))
    if not rows or not any(rows[0]):
        raise QSRInputError(f"{source}:1: empty file (expected a header o1,x1,y1,w1,l1,...)")
    header = [h.strip() for h in rows[0]]
    if len(header) % 5 or not header:
        raise QSRInputError(
            f"{source}:1: header: {len(header)} columns (expected groups of 5: oK,xK,yK,wK,lK)"
        )
    n = len(header) // 5
    for k in range(n):
        expected = [f"{c}{k + 1}" for c in "oxywl"]
        if header[5 * k : 5 * k + 5] != expected:
            raise QSRInputError(
                f"{source}:1: header: {','.join(header[5 * k : 5 * k + 5])} "
                f"(expected {','.join(expected)})"
            )
    names: list[str] | None = None
    data_rows: list[tuple[int, list[str]]] = []
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not c.strip() for c in row):
            continue
        if len(row) != len(header):
            raise QSRInputError(f"{source}:{line}: {len(row)} fields (expected {len(header)})")
        row_names = [row[5 * k].strip() for k in range(n)]
        if names is None:
            names = row_names
            if len(set(names)) != n:
                raise QSRInputError(f"{source}:{line}: object names must be distinct")
        elif row_names != names:
            raise QSRInputError(
                f"{source}:{line}: objects {','.join(row_names)} "
                f"(expected the same objects as line 2: {','.join(names)})"
            )
        data_rows.append((line, row))
    if names is None:
        raise QSRInputError(f"{source}: no data rows after the header")
    columns = [5 * k + j for k in range(n) for j in range(1, 5)]
    try:
        values = np.array([[row[c] for c in columns] for _, row in data_rows], dtype=float)
    except ValueError:
        values = np.full((len(data_rows), len(columns)), np.nan)
    sizes = np.array([j >= 3 for _ in range(n) for j in range(1, 5)])
    bad = ~np.isfinite(values) | (sizes & (values < 0))
    if bad.any():
        _raise_first_bad_cell(source, header, data_rows, columns, sizes)
    return QSRlibTrace(tuple(names), values.reshape(len(data_rows), n, 4))


def _raise_first_bad_cell(
    source: str,
    header: list[str],
    data_rows: list[tuple[int, list[str]]],
    columns: list[int],
    sizes: np.ndarray,
) -> None:
    for line, row in data_rows:
        for c, is_size in zip(columns, sizes):
            cell = row[c].strip()
            try:
                v = float(cell)
            except ValueError:
                v = float("nan")
            if not np.isfinite(v) or (is_size and v < 0):
                what = "a non-negative number" if is_size else "a number"
                raise QSRInputError(f"{source}:{line}: {header[c]}: {cell!r} (expected {what})")


def read_qsrlib_csv(path: str | Path) -> QSRlibTrace:
    """Read a QSRlib CSV world trace (see :func:`parse_qsrlib_csv`)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise QSRInputError(f"{p}: cannot read ({exc})") from None
    return parse_qsrlib_csv(text, str(p))


def golden_lines(
    trace: QSRlibTrace, calculi: Sequence[str], params: dict[str, dict[str, Any]] | None = None
) -> list[str]:
    """The QSRlib golden-file lines of ``trace`` for ``calculi`` (all binary or all
    ternary); ``params`` maps a calculus id to its parameters (e.g. ``{"argd": {"argd":
    "close=1,far=5"}}``)."""
    if not calculi:
        raise QSRValueError("give at least one calculus")
    if len(set(calculi)) != len(calculi):
        raise QSRValueError("each calculus may be given once")
    arities = {calculus(c).arity for c in calculi}
    if len(arities) != 1:
        raise QSRValueError("binary and ternary calculi cannot share one QSRlib output")
    arity = arities.pop()
    params = params or {}
    objs = trace.objects()
    tuples = tuples_for(len(trace.names), arity)
    labels = []
    for c in calculi:
        _, codes, names = compute(c, objs, tuples, **params.get(c, {}))
        table = np.array([repr(n) for n in names] + ["None"], dtype=object)
        labels.append((c, table[codes]))  # code -1 picks "None"
    prefixes = [",".join(trace.names[i] for i in t) for t in tuples]
    out = []
    for ti, stamp in enumerate(trace.timestamps):
        for pi, prefix in enumerate(prefixes):
            body = ", ".join(f"'{c}': {values[ti, pi]}" for c, values in labels)
            out.append(f"{stamp},{prefix},{{{body}}}")
    return out


def golden_text(
    trace: QSRlibTrace, calculi: Sequence[str], params: dict[str, dict[str, Any]] | None = None
) -> str:
    """The whole golden file: a JSON list of :func:`golden_lines`, no trailing newline."""
    return json.dumps(golden_lines(trace, calculi, params))
