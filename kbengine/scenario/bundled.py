"""The scenarios shipped with Sandy: ``scenarios/`` in the source tree, package data
(``kbengine.scenarios``) once installed."""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

__all__ = ["bundled_scenario"]


def bundled_scenario(name: str) -> Path:
    """The path of the bundled scenario file ``name`` (e.g. ``"sandy.toml"``)."""
    source_tree = Path(__file__).resolve().parents[2] / "scenarios" / name
    if source_tree.is_file():
        return source_tree
    return Path(str(files("kbengine.scenarios").joinpath(name)))
