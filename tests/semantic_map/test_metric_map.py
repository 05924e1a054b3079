"""ROS map_server import/export (thesis 6.1.2 footnote: the metric map M)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from kbengine.errors import KBInputError
from kbengine.semantic_map.metric_map import (
    FREE,
    OCCUPIED,
    UNKNOWN,
    MapMode,
    MetricMap,
    load_map,
    pixels_to_cells,
    save_map,
)

DATA = Path(__file__).parent / "data"

YAML = """image: {image}
resolution: {resolution}
origin: [{origin}]
negate: {negate}
occupied_thresh: {occ}
free_thresh: {free}
"""


def write_map(tmp: Path, pixels: np.ndarray, *, fmt: str = "pgm", negate: int | str = 0, occ: str = "0.65",
              free: str = "0.196", resolution: str = "0.05", origin: str = "0.0, 0.0, 0.0", mode: str | None = None,
              image: str | None = None, comments: bool = True) -> Path:
    name = f"map.{fmt}"
    if fmt == "pgm":
        h, w = pixels.shape
        header = b"P5\n" + (b"# CREATOR: test\n" if comments else b"") + f"{w} {h}\n".encode()
        header += b"# a comment between the size and maxval\n" if comments else b""
        (tmp / name).write_bytes(header + b"255\n" + pixels.astype(np.uint8).tobytes())
    else:
        Image.fromarray(pixels.astype(np.uint8)).save(tmp / name)
    text = YAML.format(image=image or name, resolution=resolution, origin=origin, negate=negate, occ=occ, free=free)
    if mode is not None:
        text += f"mode: {mode}\n"
    (tmp / "map.yaml").write_text(text)
    return tmp / "map.yaml"


# rows of an image: row 0 is the top of the map
PIXELS = np.array([[0, 254, 205], [254, 254, 0]], dtype=np.uint8)
EXPECTED = np.array([[FREE, FREE, OCCUPIED], [OCCUPIED, FREE, UNKNOWN]])  # bottom row first


def test_pgm_with_comments_is_read_with_rows_flipped(tmp_path):
    m = load_map(write_map(tmp_path, PIXELS))
    assert m.width == 3 and m.height == 2
    np.testing.assert_array_equal(m.data, EXPECTED)
    assert m.counts() == {"free": 3, "occupied": 2, "unknown": 1}


def test_ascii_pgm_p2_with_comments_matches_binary(tmp_path):
    (tmp_path / "map.pgm").write_text("P2\n# comment\n3 2\n# another\n255\n0 254 205 # trailing\n254 254 0\n")
    (tmp_path / "map.yaml").write_text(YAML.format(image="map.pgm", resolution=0.05, origin="0, 0, 0", negate=0,
                                                   occ=0.65, free=0.196))
    np.testing.assert_array_equal(load_map(tmp_path / "map.yaml").data, EXPECTED)


def test_pgm_with_small_maxval_is_rescaled_like_sdl(tmp_path):
    (tmp_path / "map.pgm").write_bytes(b"P5 2 1 15\n" + bytes([0, 15]))
    (tmp_path / "map.yaml").write_text(YAML.format(image="map.pgm", resolution=1, origin="0,0,0", negate=0,
                                                   occ=0.65, free=0.196))
    np.testing.assert_array_equal(load_map(tmp_path / "map.yaml").data, [[OCCUPIED, FREE]])


def test_negate_swaps_free_and_occupied(tmp_path):
    m = load_map(write_map(tmp_path, PIXELS, negate=1))
    # 205 -> 50 after negation: p = 205/255 = 0.80 > 0.65, occupied
    np.testing.assert_array_equal(m.data, [[OCCUPIED, OCCUPIED, FREE], [FREE, OCCUPIED, OCCUPIED]])


def test_negate_accepts_booleans(tmp_path):
    a = load_map(write_map(tmp_path, PIXELS, negate="true"))
    b = load_map(write_map(tmp_path, PIXELS, negate=1))
    np.testing.assert_array_equal(a.data, b.data)


def test_absolute_image_path(tmp_path):
    other = tmp_path / "elsewhere"
    other.mkdir()
    write_map(other, PIXELS)
    sub = tmp_path / "yaml_only"
    sub.mkdir()
    (sub / "map.yaml").write_text(
        YAML.format(image=str(other / "map.pgm"), resolution=0.05, origin="0, 0, 0", negate=0, occ=0.65, free=0.196)
    )
    np.testing.assert_array_equal(load_map(sub / "map.yaml").data, EXPECTED)


def test_relative_image_path_is_relative_to_the_yaml_folder(tmp_path, monkeypatch):
    write_map(tmp_path, PIXELS)
    monkeypatch.chdir("/")
    assert load_map(tmp_path / "map.yaml").width == 3


@pytest.mark.parametrize("resolution, origin", [("1.0", "-1.0, 2.0, 0.0"), (".5", "-.5, 2., 0"), ("5e-2", "1e1, 0, 0")])
def test_number_spellings(tmp_path, resolution, origin):
    m = load_map(write_map(tmp_path, PIXELS, resolution=resolution, origin=origin))
    assert m.resolution == float(resolution)
    assert m.origin == tuple(float(v) for v in origin.split(","))


@pytest.mark.parametrize("field", ["image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh"])
def test_a_missing_field_is_one_clear_error(tmp_path, field):
    path = write_map(tmp_path, PIXELS)
    text = "\n".join(line for line in path.read_text().splitlines() if not line.startswith(field))
    path.write_text(text)
    with pytest.raises(KBInputError, match=f"{path}.*missing field '{field}'"):
        load_map(path)


@pytest.mark.parametrize(
    "kwargs, field",
    [({"resolution": "fine"}, "resolution"), ({"resolution": "-0.05"}, "resolution"), ({"occ": "1.5"}, "occupied_thresh"),
     ({"origin": "0, 0"}, "origin"), ({"negate": "2"}, "negate"), ({"mode": "fancy"}, "mode"),
     ({"origin": "0, x, 0"}, "origin")],
)
def test_a_bad_value_names_the_field(tmp_path, kwargs, field):
    path = write_map(tmp_path, PIXELS, **kwargs)
    with pytest.raises(KBInputError, match=f"field '{field}'"):
        load_map(path)


def test_unreadable_or_missing_image_is_one_clear_error(tmp_path):
    path = write_map(tmp_path, PIXELS)
    (tmp_path / "map.pgm").write_bytes(b"not an image at all")
    with pytest.raises(KBInputError, match="field 'image'.*map.pgm"):
        load_map(path)
    (tmp_path / "map.pgm").unlink()
    with pytest.raises(KBInputError, match="field 'image'.*cannot read"):
        load_map(path)
    (tmp_path / "map.pgm").write_bytes(b"P5\n3 2\n255\n\x00\x01")
    with pytest.raises(KBInputError, match="truncated"):
        load_map(path)


def test_yaml_that_is_not_a_mapping(tmp_path):
    (tmp_path / "m.yaml").write_text("- just\n- a list\n")
    with pytest.raises(KBInputError, match="YAML mapping"):
        load_map(tmp_path / "m.yaml")
    (tmp_path / "m.yaml").write_text("image: [unclosed\n")
    with pytest.raises(KBInputError, match="not valid YAML"):
        load_map(tmp_path / "m.yaml")


def test_png_grey_and_rgb_read_like_pgm(tmp_path):
    grey = load_map(write_map(tmp_path, PIXELS, fmt="png"))
    np.testing.assert_array_equal(grey.data, EXPECTED)
    rgb = np.repeat(PIXELS[..., None], 3, axis=2)
    rgb[0, 0] = (0, 0, 30)  # mean 10: still occupied
    colour = load_map(write_map(tmp_path, rgb, fmt="png"))
    np.testing.assert_array_equal(colour.data, EXPECTED)


def test_rgba_alpha_is_averaged_in_trinary_mode_only(tmp_path):
    rgba = np.zeros((1, 1, 4), dtype=np.uint8)
    rgba[0, 0] = (254, 254, 254, 0)  # white but transparent
    # trinary: mean of 4 channels = 190.5 -> p = 0.253: unknown
    assert load_map(write_map(tmp_path, rgba, fmt="png")).data[0, 0] == UNKNOWN
    # scale: alpha not averaged, p = 0.004 < free: free (alpha matters only between thresholds)
    assert load_map(write_map(tmp_path, rgba, fmt="png", mode="scale")).data[0, 0] == FREE
    rgba[0, 0] = (128, 128, 128, 0)
    assert load_map(write_map(tmp_path, rgba, fmt="png", mode="scale")).data[0, 0] == UNKNOWN
    rgba[0, 0] = (128, 128, 128, 255)
    # p = 127/255 = 0.498; 1 + 98 * (0.498 - 0.196) / (0.65 - 0.196) = 66.2 -> 66
    assert load_map(write_map(tmp_path, rgba, fmt="png", mode="scale")).data[0, 0] == 66


def test_ppm_colour_image(tmp_path):
    (tmp_path / "map.ppm").write_bytes(b"P6\n# c\n2 1\n255\n" + bytes([0, 0, 0, 254, 254, 254]))
    (tmp_path / "map.yaml").write_text(YAML.format(image="map.ppm", resolution=0.1, origin="0,0,0", negate=0,
                                                   occ=0.65, free=0.196))
    np.testing.assert_array_equal(load_map(tmp_path / "map.yaml").data, [[OCCUPIED, FREE]])


def test_raw_mode_keeps_the_value(tmp_path):
    m = load_map(write_map(tmp_path, PIXELS, mode="raw"))
    assert m.mode is MapMode.RAW
    np.testing.assert_array_equal(m.data, [[254, 254, 0], [0, 254, 205]])


def test_strict_versus_inclusive_threshold_comparison():
    # a pixel exactly on the threshold: p == occupied_thresh and p == free_thresh
    occ_pixel = np.array([[255 - 0.65 * 255]])  # 89.25 -> p = 0.65
    kw = {"negate": False, "occupied_thresh": 0.65, "free_thresh": 0.196}
    assert pixels_to_cells(occ_pixel, False, **kw)[0, 0] == UNKNOWN
    assert pixels_to_cells(occ_pixel, False, comparison="inclusive", **kw)[0, 0] == OCCUPIED
    free_pixel = np.array([[255 - 0.5 * 255]])
    kw2 = {"negate": False, "occupied_thresh": 0.9, "free_thresh": 0.5}
    assert pixels_to_cells(free_pixel, False, **kw2)[0, 0] == UNKNOWN
    assert pixels_to_cells(free_pixel, False, comparison="inclusive", **kw2)[0, 0] == FREE
    with pytest.raises(KBInputError):
        pixels_to_cells(free_pixel, False, comparison="sloppy", **kw2)


def test_export_is_read_back_identically(tmp_path):
    rng = np.random.default_rng(3)
    data = rng.choice([FREE, OCCUPIED, UNKNOWN], size=(37, 53)).astype(np.int16)
    m = MetricMap(data, 0.05, (-1.5, 2.25, 0.1))
    yml = save_map(m, tmp_path / "out")
    back = load_map(yml)
    np.testing.assert_array_equal(back.data, m.data)
    assert back.resolution == m.resolution and back.origin == m.origin
    assert (tmp_path / "out" / "map.pgm").read_bytes().startswith(b"P5\n")


def test_realistic_floor_plan_loads():
    m = load_map(DATA / "floor.yaml")
    c = m.counts()
    assert m.width == 240 and m.height == 180 and m.origin == (-0.5, -0.5, 0.0)
    assert c["occupied"] > 0 and c["free"] > c["occupied"] and c["unknown"] > 0
    # the outside of the apartment is unknown, its inside free
    assert m.data[0, 0] == UNKNOWN
    i, j = m.world_to_cell(3.0, 3.0)
    assert m.data[j, i] == FREE


def test_cell_geometry_with_origin_and_yaw():
    m = MetricMap(np.zeros((4, 4), dtype=np.int16), 0.5, (1.0, 1.0, np.pi / 2))
    x, y = m.cell_center(0, 0)
    assert (round(x, 9), round(y, 9)) == (0.75, 1.25)
    assert m.world_to_cell(x, y) == (0, 0)


def test_from_occupancy_reads_uint8_bytes_as_int8():
    m = MetricMap.from_occupancy(np.array([[0, 100, 255]], dtype=np.uint8), 0.05, (0.0, 0.0))
    np.testing.assert_array_equal(m.data, [[FREE, OCCUPIED, UNKNOWN]])
