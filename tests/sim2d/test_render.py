"""Pictures: the world map and the affordance heat map (thesis Fig. 1.2, Fig. 7.9)."""

from __future__ import annotations

import numpy as np
from PIL import Image

from sim2d import World, make_action, render_heatmap, render_png, run_action

from .worlds import SANDY_WORLD


def test_render_png_draws_the_world_and_path(tmp_path):
    world = World.from_dict(SANDY_WORLD, seed=0)
    run_action(world, make_action(world, "goto", ("platform_a",)), 30)
    out = render_png(world, tmp_path / "world.png")
    img = Image.open(out)
    assert img.format == "PNG" and img.size[0] > 300 and img.size[1] > 200
    no_path = render_png(world, tmp_path / "no_path.png", show_path=False)
    a = np.asarray(Image.open(out).convert("RGB"), dtype=int)
    b = np.asarray(Image.open(no_path).convert("RGB"), dtype=int)
    assert a.shape == b.shape and (a != b).any()  # the path is drawn


def test_heatmap_is_red_where_values_are_high(tmp_path):
    world = World.from_dict(SANDY_WORLD, seed=0)
    values = np.zeros((60, 80))
    values[:, :40] = 1.0  # high on the left half of the world
    out = render_heatmap(world, values, tmp_path / "heat.png", title="test")
    rgb = np.asarray(Image.open(out).convert("RGB"), dtype=int)
    width = rgb.shape[1]
    red = (rgb[..., 0] > 100) & (rgb[..., 1] < 60) & (rgb[..., 2] < 60)
    blue = (rgb[..., 2] > 100) & (rgb[..., 0] < 60) & (rgb[..., 1] < 60)
    left, right = slice(int(0.1 * width), int(0.4 * width)), slice(int(0.5 * width),
                                                                   int(0.8 * width))
    assert red[:, left].sum() > 10 * max(1, red[:, right].sum())
    assert blue[:, right].sum() > 10 * max(1, blue[:, left].sum())
