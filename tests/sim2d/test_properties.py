"""Properties over random worlds: goto always ends, succeeds near its target or fails
with a reason (thesis 6.3.2: situated behaviours on top of a navigation stack)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from sim2d import ActionStatus, FailureKind, World, make_action, run_action
from sim2d.errors import WorldFileError

coord = st.floats(0.6, 5.4, allow_nan=False)
furniture = st.tuples(coord, st.floats(0.6, 4.4), st.sampled_from([0, 90, 180, -90, 45]),
                      st.floats(0.4, 1.5), st.floats(0.3, 0.8))


def _world(pieces, robot) -> World | None:
    ents = [{"name": f"f{i}", "class": "table", "center": [x, y], "size": [w, d],
             "heading": h} for i, (x, y, h, w, d) in enumerate(pieces)]
    section = {"size": [6.0, 5.0],
               "walls": [{"points": [[0, 0], [6, 0], [6, 5], [0, 5], [0, 0]]}],
               "entities": ents, "robot": {"pose": [robot[0], robot[1], 0]}}
    try:
        world = World.from_dict(section, seed=0)
    except WorldFileError:
        return None
    grid, blocked = world.navigation_mask()
    if blocked[grid.world_to_cell(robot[0], robot[1])]:
        return None  # the robot would start inside furniture
    return world


@settings(max_examples=30, deadline=None, derandomize=True)
@given(st.lists(furniture, min_size=1, max_size=4), st.tuples(coord, st.floats(0.6, 4.4)))
def test_goto_ends_near_its_target_or_fails_with_a_reason(pieces, robot):
    world = _world(pieces, robot)
    if world is None:
        return
    for name in [e for e in world.entities if e.startswith("f")]:
        action = make_action(world, "goto", (name,))
        status, _ = run_action(world, action, 90.0)
        assert status is not ActionStatus.RUNNING
        if status is ActionStatus.SUCCEEDED:
            assert world.holds(f"near(robot, {name})")
        else:
            assert action.failure in (FailureKind.UNREACHABLE, FailureKind.BLOCKED)
            assert action.failure_reason and name in action.failure_reason
