"""Scenes for ``sandy qsr INPUT.json``: objects as boxes, every ordered pair (or triple)
related by the chosen calculi (thesis 6.2.1; docs/cli.md).

Input: ``{"objects": [{"name", "x", "y", "w", "l", "heading"?}, ...], "options": {...}}``
-- a box centred at ``(x, y)`` with extent ``w`` along x and ``l`` along y (QSRlib's
axis-aligned convention) and an optional front normal ``heading`` (degrees ccw from +x,
used by the intrinsic calculi). ``options`` may hold ``"calculi"`` (a list of ids) and
per-calculus parameters under the calculus id, e.g. ``{"argd": {"close": 1, "far": 4}}``,
``{"projection": {"neutral": 0.5}}``, ``{"reld": {"near_min": 0.2}}``,
``{"between": {"corridor": 0.2}}``.

Output: ``{"relations": [{"a", "b", CALCULUS: relation, ...}, ...]}`` with one entry per
ordered pair for the binary calculi, then one ``{"a", "b", "c", ...}`` entry per ordered
triple for the ternary ones (``a, b, c`` in the calculus's order: origin, relatum,
referent for ``tpcc``/``deictic``; ground1, ground2, target for ``between``). An undefined
relation (intrinsic direction of an object without heading) is ``null``.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from qsr.calculi import CALCULI, ObjectArrays, calculus, compute, tuples_for
from qsr.errors import QSRError, QSRInputError

__all__ = ["DEFAULT_CALCULI", "load_scene", "parse_scene", "scene_relations"]

DEFAULT_CALCULI: tuple[str, ...] = ("rcc8", "cardir", "ra", "argd", "intrinsic4")
"""Calculi computed when neither ``--calculi`` nor ``options.calculi`` names any."""

_NAME = re.compile(r"[a-z][a-z0-9_]*\Z")


def _number(value: Any, where: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise QSRInputError(f"{where}: {value!r} (expected a number)")
    if positive and value <= 0:
        raise QSRInputError(f"{where}: {value!r} (expected a number > 0)")
    return float(value)


def parse_scene(data: Any, source: str = "<json>") -> tuple[ObjectArrays, dict[str, Any]]:
    """Validate a scene document; returns the objects and the options."""
    if not isinstance(data, Mapping):
        raise QSRInputError(f"{source}: top level must be an object with \"objects\"")
    unknown = set(data) - {"objects", "options"}
    if unknown:
        raise QSRInputError(f"{source}: unknown key(s) {', '.join(sorted(unknown))}")
    objects = data.get("objects")
    if not isinstance(objects, list) or len(objects) < 2:
        raise QSRInputError(f"{source}: objects: expected a list of at least 2 objects")
    options = data.get("options", {})
    if not isinstance(options, Mapping):
        raise QSRInputError(f"{source}: options: expected an object")
    names: list[str] = []
    rows: list[list[float]] = []
    headings: list[float] = []
    for k, obj in enumerate(objects):
        where = f"{source}: objects[{k}]"
        if not isinstance(obj, Mapping):
            raise QSRInputError(f"{where}: expected an object with name, x, y, w, l")
        extra = set(obj) - {"name", "x", "y", "w", "l", "heading"}
        if extra:
            raise QSRInputError(f"{where}: unknown key(s) {', '.join(sorted(extra))}")
        name = obj.get("name")
        if not isinstance(name, str) or not _NAME.match(name):
            raise QSRInputError(f"{where}.name: {name!r} (expected an atom-like [a-z][a-z0-9_]*)")
        if name in names:
            raise QSRInputError(f"{where}.name: {name!r} is used twice")
        names.append(name)
        row = []
        for key in "xywl":
            if key not in obj:
                raise QSRInputError(f"{where}.{key}: missing")
            row.append(_number(obj[key], f"{where}.{key}", positive=key in "wl"))
        rows.append(row)
        h = obj.get("heading")
        headings.append(np.nan if h is None else _number(h, f"{where}.heading"))
    objs = ObjectArrays.from_xywl(names, np.array(rows), np.array(headings))
    return objs, dict(options)


MAX_SCENE_BYTES = 50_000_000
"""The largest scene file :func:`load_scene` reads."""


def load_scene(path: str | Path) -> tuple[ObjectArrays, dict[str, Any]]:
    """Read and validate a scene JSON file."""
    p = Path(path)
    try:
        if p.exists() and not p.is_file():
            raise QSRInputError(f"{p}: not a regular file (a scene JSON file)")
        if p.stat().st_size > MAX_SCENE_BYTES:
            raise QSRInputError(f"{p}: larger than {MAX_SCENE_BYTES} bytes")
        data = json.loads(p.read_text(encoding="utf-8"))
    except RecursionError:
        raise QSRInputError(f"{p}: JSON nested too deeply") from None
    except OSError as exc:
        raise QSRInputError(f"{p}: cannot read ({exc.strerror or exc})") from None
    except json.JSONDecodeError as exc:
        raise QSRInputError(f"{p}:{exc.lineno}: invalid JSON ({exc.msg})") from None
    except UnicodeDecodeError as exc:
        raise QSRInputError(f"{p}: not UTF-8 text ({exc.reason})") from None
    return parse_scene(data, str(p))


def _params(calculus_id: str, options: Mapping[str, Any]) -> dict[str, Any]:
    raw = options.get(calculus_id)
    if raw is None:
        return {}
    if not isinstance(raw, Mapping):
        raise QSRInputError(f"options.{calculus_id}: expected an object of parameters")
    if calculus_id == "argd":
        return {"argd": dict(raw)}
    if calculus_id == "reld":
        return {"model": dict(raw)}
    return dict(raw)


def scene_relations(
    objs: ObjectArrays,
    calculi: Sequence[str] | None = None,
    options: Mapping[str, Any] | None = None,
) -> dict[str, list[dict[str, Any]]]:
    """The ``{"relations": [...]}`` document of a scene (see the module docstring)."""
    options = options or {}
    unknown = set(options) - {"calculi", *CALCULI}
    if unknown:
        raise QSRInputError(
            f"options: unknown key(s) {', '.join(sorted(unknown))} "
            "(expected \"calculi\" or a calculus id with its parameters)"
        )
    if calculi is None:
        listed = options.get("calculi")
        if listed is not None and (
            not isinstance(listed, list) or not all(isinstance(c, str) for c in listed)
        ):
            raise QSRInputError("options.calculi: expected a list of calculus ids")
        calculi = list(listed) if listed else list(DEFAULT_CALCULI)
    for c in calculi:
        calculus(c)  # unknown ids fail early
    if len(set(calculi)) != len(calculi):
        raise QSRInputError("each calculus may be given once")
    relations: list[dict[str, Any]] = []
    for arity, keys in ((2, ("a", "b")), (3, ("a", "b", "c"))):
        chosen = [c for c in calculi if CALCULI[c].arity == arity]
        if not chosen:
            continue
        tuples = tuples_for(len(objs.names), arity)
        entries = [dict(zip(keys, (objs.names[i] for i in t))) for t in tuples]
        for c in chosen:
            try:
                _, codes, names = compute(c, objs, tuples, **_params(c, options))
            except QSRError as exc:
                raise QSRInputError(f"options.{c}: {exc}") from None
            for entry, code in zip(entries, codes.tolist()):
                entry[c] = None if code < 0 else names[code]
        relations.extend(entries)
    return {"relations": relations}
