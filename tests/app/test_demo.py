"""``sandy demo`` writes its pictures: the world with beliefs, and every plan of the run."""

from __future__ import annotations

from pathlib import Path

import pytest
from PIL import Image

from kbengine.app.cli import main


@pytest.mark.slow
def test_the_demo_draws_the_world_and_every_plan_the_replans_too(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    assert main(["demo", "--out", str(out)]) == 0
    for name in ("world.png", "plan.png", "plan.pnml", "plan.dot", "domain.pddl", "problem.pddl"):
        assert (out / name).exists(), name
    plans = sorted(out.glob("plan-*.png"))
    assert len(plans) >= 2  # the screwdriver is not on platform A: the robot replans
    assert Image.open(plans[-1]).size == Image.open(out / "plan.png").size
    width, height = Image.open(out / "plan.png").size
    assert width < 1600 and height < 2000
