"""``pip install .`` ships every package of the source tree (pyproject lists them by hand,
because ``kbengine.scenarios`` is the top-level ``scenarios/`` folder)."""

from __future__ import annotations

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TOP = ("kbengine", "planner", "qsr", "sim2d", "prolog")


def _listed() -> set[str]:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    return set(config["tool"]["setuptools"]["packages"])


def test_every_package_folder_is_listed_in_pyproject() -> None:
    found = {
        ".".join(init.parent.relative_to(ROOT).parts)
        for top in TOP
        for init in (ROOT / top).rglob("__init__.py")
        if "__pycache__" not in init.parts and "tests" not in init.relative_to(ROOT).parts
    }
    missing = sorted(found - _listed())
    assert not missing, f"add to [tool.setuptools] packages in pyproject.toml: {missing}"


def test_the_bundled_scenarios_are_package_data() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    setuptools = config["tool"]["setuptools"]
    assert "kbengine.scenarios" in setuptools["packages"]
    assert setuptools["package-dir"]["kbengine.scenarios"] == "scenarios"
    assert "*.toml" in setuptools["package-data"]["kbengine.scenarios"]
    assert list((ROOT / "scenarios").glob("*.toml"))
