"""Heat maps of affordance distributions (thesis Fig. 7.9, Fig. 5.4)."""

from __future__ import annotations

import numpy as np
from PIL import Image

from sim2d.affordance.heatmap import render_affordance, render_heatmap
from sim2d.affordance.library import AffordanceLibrary
from sim2d.affordance.policy import candidate_grid, free_mask, target_state
from sim2d.affordance.sta import AffordanceState, Grid, Pose
from tests.affordance.fakeworld import open_room


def test_heat_map_png_is_red_at_the_peak_and_blue_far_away(tmp_path) -> None:
    grid = Grid(0.0, 0.0, 0.05, 100, 100)
    values = np.zeros(grid.shape)
    values[80:90, 10:20] = 1.0  # hot block top-left (rows are y, origin lower)
    out = render_heatmap(values, grid, tmp_path / "h.png", dpi=60)
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    img = img[:, : int(img.shape[1] * 0.75)]  # the map, without the colour bar on the right
    red = (img[:, :, 0] > 100) & (img[:, :, 1] < 50) & (img[:, :, 2] < 50)  # jet: dark red
    blue = (img[:, :, 2] > 100) & (img[:, :, 0] < 60)
    rows, cols = np.nonzero(red)
    assert red.sum() > 20 and blue.sum() > red.sum()
    # the red block is drawn in the upper-left part of the picture, as y grows upwards
    assert rows.mean() < img.shape[0] / 2 and cols.mean() < img.shape[1] / 2


def test_render_affordance_of_a_world_action(tmp_path) -> None:
    lib = AffordanceLibrary.default(0)
    world = open_room()
    _, state, _, _ = target_state(world, "goto", ("platform_a",))
    grid = candidate_grid(state.target)
    mask = free_mask(world, grid)
    pose = lib.best_pose(world, "goto", ("platform_a",))
    out = render_affordance(
        lib.model("approach"), state, tmp_path / "a.png", grid=grid, world=world, mask=mask, pose=pose
    )
    assert Image.open(out).size[0] > 100
    out2 = render_affordance(lib.model("follow"), AffordanceState(Pose(0, 0, 0)), tmp_path / "f.png")
    assert out2.exists()
