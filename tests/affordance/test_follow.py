"""The follow task of thesis 5.3: N = 2 components, time-dependent signatures (Fig. 5.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d.affordance.demonstrations import FOLLOW_EXPERT, record_demonstrations, time_datasets
from sim2d.affordance.library import follow_prior, learn_follow_affordance
from sim2d.affordance.sta import AffordanceState, Grid, Pose, TargetFrame


@pytest.fixture(scope="module")
def follow_model():
    demos = record_demonstrations(FOLLOW_EXPERT, 5, seed=11)
    return learn_follow_affordance(demos, random_state=0, prior=follow_prior())


def test_follow_model_has_two_components_both_behind(follow_model) -> None:
    assert follow_model.frame is TargetFrame.POSE
    assert follow_model.signature.n_components == 2
    assert np.all(follow_model.signature.means[:, 0] < -0.5)
    # the two modes of the demonstrations: one on each side of the person
    assert np.sign(follow_model.signature.means[:, 1]).tolist() in ([1.0, -1.0], [-1.0, 1.0])


@pytest.mark.parametrize("person", [Pose(0, 0, 0), Pose(2.0, -1.0, 135.0), Pose(-3, 2, -60)])
@pytest.mark.parametrize("speed", [None, 0.3, 0.8])
def test_follow_peak_is_behind_the_person(follow_model, person: Pose, speed) -> None:
    feats = () if speed is None else (speed,)
    state = AffordanceState(person, features=feats)
    grid = Grid.around((person.x, person.y), half_size=2.5, resolution=0.05)
    x, y, heading = follow_model.peak(state, grid)
    lx, ly = person.to_local(np.array([[x, y]]))[0]
    assert lx < -0.6 and abs(ly) < abs(lx)  # behind, not beside or ahead
    assert abs((heading - person.heading_deg + 180.0) % 360.0 - 180.0) < 30.0  # same way


def test_descriptors_learn_that_faster_people_are_followed_farther(follow_model) -> None:
    assert follow_model.descriptors is not None
    assert follow_model.descriptors.feature_names == ("speed",)

    def mean_distance(speed: float) -> float:
        theta = follow_model.descriptors.signature([speed])
        return float(np.dot(theta.priors, -theta.means[:, 0]))

    assert mean_distance(0.9) > mean_distance(0.2) + 0.1


def test_time_signatures_differ_along_the_speed_profile(follow_model) -> None:
    thetas = follow_model.signatures_t
    assert len(thetas) >= 5 and all(t.n_components == 2 for t in thetas)
    distances = [float(np.dot(t.priors, -t.means[:, 0])) for t in thetas]
    assert max(distances) - min(distances) > 0.1  # θ_t is not time-invariant (Remark 5.2)


def test_time_datasets_hold_every_demonstration_at_each_step() -> None:
    demos = record_demonstrations(FOLLOW_EXPERT, 3, seed=2)
    poses, feats = time_datasets(demos, stride=20, window=2)
    assert all(p.shape[1] == 4 and f.shape == (p.shape[0], 1) for p, f in zip(poses, feats))
    # t = 0 has no afforded state (warm-up of 20 steps); t = 20 only t..t+2; later t±2
    assert [p.shape[0] for p in poses] == [3 * 3] + [3 * 5] * 6


def test_prior_pulls_the_follow_model_towards_its_poses() -> None:
    demos = record_demonstrations(FOLLOW_EXPERT, 2, seed=5)
    prior = follow_prior(distance=2.0, n=40)
    without = learn_follow_affordance(demos)
    with_prior = learn_follow_affordance(demos, prior=prior)
    at = np.array([[-2.0, 0.0]])
    state = AffordanceState(Pose(0, 0, 0))
    assert with_prior.evaluate(state, at)[0] > 10 * without.evaluate(state, at)[0]
    assert math.isfinite(float(with_prior.evaluate(state, at)[0]))
