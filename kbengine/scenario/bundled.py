"""The scenarios shipped with Sandy: ``scenarios/`` in the source tree, package data
(``kbengine.scenarios``) once installed."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["bundled_names", "bundled_scenario", "resolve_scenario"]


def bundled_scenario(name: str) -> Path:
    """The path of the bundled scenario file ``name`` (e.g. ``"sandy.toml"``)."""
    source_tree = Path(__file__).resolve().parents[2] / "scenarios" / name
    if source_tree.is_file():
        return source_tree
    return Path(str(files("kbengine.scenarios").joinpath(name)))


def _folder() -> Path:
    source_tree = Path(__file__).resolve().parents[2] / "scenarios"
    if source_tree.is_dir():
        return source_tree
    return Path(str(files("kbengine.scenarios")))


def bundled_names() -> list[str]:
    """The names of the bundled scenarios (file stems: ``sandy``, ``home``, ...), sorted."""
    return sorted(p.stem for p in _folder().glob("*.toml"))


def resolve_scenario(target: str) -> str:
    """``target`` itself when it is a file (or looks like a path), else the bundled
    scenario of that name (``sandy`` or ``sandy.toml``) when there is one."""
    path = Path(target)
    if path.exists() or "/" in target:
        return target
    name = path.name.removesuffix(".toml")
    return str(bundled_scenario(f"{name}.toml")) if name in bundled_names() else target
