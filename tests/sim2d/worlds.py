"""Example worlds shared by the sim2d tests (the Sandy/Daniele world of thesis Fig. 1.2)."""

from __future__ import annotations

import copy
from typing import Any

SANDY_WORLD: dict[str, Any] = {
    "size": [8.0, 6.0],
    "walls": [{"points": [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]], "name": "outer_wall"}],
    "entities": [
        {"name": "platform_a", "class": "platform", "center": [1.0, 5.2], "size": [1.2, 0.6],
         "heading": -90, "color": "yellow"},
        {"name": "platform_b", "class": "platform", "center": [4.0, 5.2], "size": [1.2, 0.6],
         "heading": -90},
        {"name": "platform_c", "class": "platform", "center": [7.2, 3.0], "size": [1.2, 0.6],
         "heading": 180},
        {"name": "sd1", "class": "slotted_screwdriver", "on": "platform_b", "size": [0.2, 0.05]},
        {"name": "box_1", "class": "box", "on": "platform_c", "size": [0.3, 0.2]},
        {"name": "hammer1", "class": "hammer", "in": "box_1"},
        {"name": "kitchen", "class": "room", "polygon": [[0, 0], [4, 0], [4, 6], [0, 6]]},
        {"name": "lab", "class": "room", "polygon": [[4, 0], [8, 0], [8, 6], [4, 6]]},
    ],
    "people": [{"name": "daniele", "pose": [4.0, 1.0, 90], "attention": False}],
    "robot": {"pose": [4.0, 3.0, 0]},
}

SANDY_TOML = '''name = "Sandy's world"
seed = 11

[world]
size = [8.0, 6.0]

[[world.walls]]
points = [[0, 0], [8, 0], [8, 6], [0, 6], [0, 0]]
name = "outer_wall"

[[world.entities]]
name = "platform_a"
class = "platform"
center = [1.0, 5.2]
size = [1.2, 0.6]
heading = -90

[[world.entities]]
name = "sd1"
class = "slotted_screwdriver"
on = "platform_a"

[[world.people]]
name = "daniele"
pose = [4.0, 1.0, 90]

[world.robot]
pose = [4.0, 3.0, 0]
'''

LOW_COST_SENSORS = {"detection_rate": 0.8, "false_alarm_rate": 0.13, "size_error": 0.25,
                    "word_error_rate": 0.26}
"""The low-cost figures of thesis 6.3.2."""


def sandy_world(**changes: Any) -> dict[str, Any]:
    """A deep copy of :data:`SANDY_WORLD` with top-level keys replaced."""
    w = copy.deepcopy(SANDY_WORLD)
    w.update(copy.deepcopy(changes))
    return w


def pile_world(n_items: int = 30) -> dict[str, Any]:
    """A room with a pile of small boxes on the floor next to the robot (contacts)."""
    ents = []
    for i in range(n_items):
        ents.append({"name": f"cube_{i}", "class": "cube",
                     "center": [1.0 + 0.21 * (i % 10), 1.0 + 0.21 * (i // 10)],
                     "size": [0.2, 0.2], "heading": 0})
    return {
        "size": [5.0, 4.0],
        "walls": [{"points": [[0, 0], [5, 0], [5, 4], [0, 4], [0, 0]]}],
        "entities": ents,
        "robot": {"pose": [3.8, 1.3, 180]},
    }
