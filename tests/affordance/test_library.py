"""The affordance library: default models, determinism, plain-data export (5.2, Remark 5.7)."""

from __future__ import annotations

import doctest
import json

import numpy as np
import pytest

import sim2d.affordance.demonstrations
import sim2d.affordance.library
import sim2d.affordance.sta
from sim2d.affordance.errors import AffordanceFormatError, AffordanceKeyError, AffordanceValueError
from sim2d.affordance.library import MAX_DEMONSTRATIONS, AffordanceLibrary
from sim2d.affordance.sta import AffordanceState, Grid, Pose
from tests.affordance.fakeworld import open_room

ACTIONS = [
    ("goto", ("platform_a",)),
    ("pick", ("sd1", "platform_b")),
    ("handover", ("sd1", "daniele")),
    ("follow", ("daniele",)),
]


def test_same_seed_same_library_and_other_seed_other_library() -> None:
    a, b, c = AffordanceLibrary.default(3), AffordanceLibrary.default(3), AffordanceLibrary.default(4)
    assert json.dumps(a.to_dict()) == json.dumps(b.to_dict())
    assert json.dumps(a.to_dict()) != json.dumps(c.to_dict())


def test_library_round_trips_through_json_with_identical_choices() -> None:
    lib = AffordanceLibrary.default(1)
    back = AffordanceLibrary.from_dict(json.loads(json.dumps(lib.to_dict())))
    world = open_room()
    for action, args in ACTIONS:
        assert back.best_pose(world, action, args) == lib.best_pose(world, action, args)
    grid = Grid.around((0, 0), half_size=2.5, resolution=0.05)
    for speed in ((), (0.4,)):
        state = AffordanceState(Pose(0, 0, 30), features=speed)
        assert np.array_equal(lib.model("follow").map(state, grid), back.model("follow").map(state, grid))


def test_export_names_the_frame_and_the_signature_parameters() -> None:
    data = AffordanceLibrary.default(0).to_dict()
    approach = data["models"]["approach"]
    assert approach["frame"] == "front" and data["models"]["handover"]["frame"] == "pose"
    assert set(approach["signature"]) == {"priors", "means", "covariances"}
    assert approach["descriptors"] is None
    follow = data["models"]["follow"]
    assert len(follow["signature"]["priors"]) == 2 and follow["descriptors"]["feature_names"] == ["speed"]


@pytest.mark.parametrize("n", range(1, MAX_DEMONSTRATIONS + 1))
def test_every_demonstration_count_up_to_five_learns_usable_models(n: int) -> None:
    lib = AffordanceLibrary.default(seed=2, n_demonstrations=n)
    world = open_room()
    for action, args in ACTIONS:
        assert lib.best_pose(world, action, args) is not None, action


@pytest.mark.parametrize("n", [0, MAX_DEMONSTRATIONS + 1])
def test_demonstration_count_outside_the_limit_is_refused(n: int) -> None:
    with pytest.raises(AffordanceValueError):
        AffordanceLibrary.default(0, n_demonstrations=n)


def test_unknown_model_and_malformed_library() -> None:
    with pytest.raises(AffordanceKeyError):
        AffordanceLibrary.default(0).model("juggle")
    with pytest.raises(AffordanceFormatError):
        AffordanceLibrary.from_dict({"kind": "affordance_library", "models": []})
    with pytest.raises(ValueError):
        AffordanceLibrary.from_dict({"kind": "affordance_library", "models": {"a": {"kind": "x"}}})


@pytest.mark.parametrize(
    "module", [sim2d.affordance.sta, sim2d.affordance.demonstrations, sim2d.affordance.library]
)
def test_docstring_examples_run(module) -> None:
    result = doctest.testmod(module)
    assert result.attempted > 0 and result.failed == 0
