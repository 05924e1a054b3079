"""Regenerate floor.pgm, floor.yaml and floor_entities.json (run from the repository root).

A small realistic apartment (12 m x 9 m at 0.05 m): the outside unknown, walls 0.15 m
thick with doors, furniture seen by the laser on its outline only, sensor speckle and
jagged wall faces; seeded, so the files are reproducible.
"""

import json
from pathlib import Path

import numpy as np

OUT = Path("tests/semantic_map/data")
RES = 0.05
W, H = 12.0, 9.0
THICK = 0.15
WALLS = [
    (0.5, 0.5, 11.5, 0.5 + THICK), (0.5, 8.5 - THICK, 11.5, 8.5),
    (0.5, 0.5, 0.5 + THICK, 8.5), (11.5 - THICK, 0.5, 11.5, 8.5),
    (5.0, 0.5, 5.0 + THICK, 2.0), (5.0, 2.9, 5.0 + THICK, 8.5),  # door 2.0 .. 2.9
    (8.5, 0.5, 8.5 + THICK, 6.0), (8.5, 6.9, 8.5 + THICK, 8.5),  # door 6.0 .. 6.9
    (0.5, 4.5, 2.0, 4.5 + THICK), (2.9, 4.5, 5.0, 4.5 + THICK),  # door 2.0 .. 2.9
]
FURNITURE = {
    "table_1": ("table", (1.5, 1.2, 2.7, 2.0)), "sofa_1": ("sofa", (0.65, 5.5, 1.45, 7.5)),
    "shelf_1": ("shelf", (3.0, 8.0, 4.6, 8.35)), "platform_a": ("platform", (5.8, 8.0, 7.0, 8.35)),
    "platform_b": ("platform", (11.0, 2.0, 11.35, 3.2)), "cabinet_1": ("cabinet", (9.0, 0.65, 9.8, 1.15)),
    "bed_1": ("bed", (9.2, 6.4, 11.3, 8.3)),
}


def main() -> None:
    rng = np.random.default_rng(20)
    w, h = int(W / RES), int(H / RES)
    img = np.full((h, w), 205, np.uint8)  # unknown

    def fill(x0: float, y0: float, x1: float, y1: float, value: int) -> None:
        i0, i1 = round(x0 / RES), round(x1 / RES)
        j0, j1 = round(y0 / RES), round(y1 / RES)
        img[h - j1 : h - j0, i0:i1] = value

    fill(0.5, 0.5, 11.5, 8.5, 254)  # the scanned inside is free
    for wall in WALLS:
        fill(*wall, 0)
    for _cls, (x0, y0, x1, y1) in FURNITURE.values():
        fill(x0, y0, x1, y1, 0)
        fill(x0 + 0.1, y0 + 0.1, x1 - 0.1, y1 - 0.1, 205)
    for _ in range(120):  # speckle
        i, j = rng.integers(12, w - 12), rng.integers(12, h - 12)
        if img[j, i] == 254:
            img[j, i] = 0 if rng.random() < 0.5 else 205
    for _ in range(300):  # jagged wall faces
        i, j = rng.integers(0, w), rng.integers(0, h)
        if img[j, i] == 254 and (img[max(j - 1, 0) : j + 2, max(i - 1, 0) : i + 2] == 0).any():
            img[j, i] = 0
    header = b"P5\n# CREATOR: map_saver.cpp 0.050 m/pix\n# a small apartment (generated, seed 20)\n"
    (OUT / "floor.pgm").write_bytes(header + f"{w} {h}\n255\n".encode() + img.tobytes())
    (OUT / "floor.yaml").write_text(
        "# ROS map_server map of a small apartment\nimage: floor.pgm\nresolution: 0.050000\n"
        "origin: [-0.5, -0.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    truth = {  # in the map frame: the origin shifts everything by -0.5 m
        name: {"class": cls, "polygon": [[x0 - 0.5, y0 - 0.5], [x1 - 0.5, y0 - 0.5], [x1 - 0.5, y1 - 0.5], [x0 - 0.5, y1 - 0.5]]}
        for name, (cls, (x0, y0, x1, y1)) in FURNITURE.items()
    }
    (OUT / "floor_entities.json").write_text(json.dumps(truth, indent=1))


if __name__ == "__main__":
    main()
