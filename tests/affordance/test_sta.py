"""The STA function f(s, θ): fitting (Eq. 5.3/5.4), evaluation, export, φ (thesis 5.1)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.stats import multivariate_normal

from sim2d.affordance.demonstrations import (
    APPROACH_EXPERT,
    HANDOVER_EXPERT,
    dataset,
    record_demonstrations,
)
from sim2d.affordance.errors import AffordanceFormatError, AffordanceValueError
from sim2d.affordance.library import learn_pose_affordance
from sim2d.affordance.sta import (
    AffordanceState,
    Combination,
    CombinedAffordance,
    Grid,
    Pose,
    Signature,
    SpatioTemporalAffordance,
    TargetFrame,
    aggregate,
    align_signature,
    combine,
    fit_signature,
    local_features,
    safe_component_count,
)


def _peak_local(model: SpatioTemporalAffordance, target: Pose) -> np.ndarray:
    state = AffordanceState(target=target)
    grid = Grid.around((target.x, target.y), half_size=2.0, resolution=0.02)
    x, y, _ = model.peak(state, grid)
    return target.to_local(np.array([[x, y]]))[0]


def test_fitted_model_peaks_where_the_demonstrations_went() -> None:
    demos = record_demonstrations(APPROACH_EXPERT, 5, seed=3)
    model = learn_pose_affordance("approach", TargetFrame.FRONT, demos)
    went = np.array([d.final_local()[:2] for d in demos]).mean(axis=0)
    for target in (Pose(2.0, 1.0, 30.0), Pose(-1.0, 4.0, -120.0)):
        peak = _peak_local(model, target)
        assert np.linalg.norm(peak - went) < 0.03, (peak, went)


def test_peak_heading_faces_the_object_as_demonstrated() -> None:
    demos = record_demonstrations(APPROACH_EXPERT, 3, seed=1)
    model = learn_pose_affordance("approach", TargetFrame.FRONT, demos)
    target = Pose(0.0, 0.0, 45.0)
    grid = Grid.around((0.0, 0.0), half_size=1.5, resolution=0.05)
    _, _, heading = model.peak(AffordanceState(target), grid)
    demo_rel = np.mean([d.final_local()[2] % 360.0 for d in demos])
    expected = (45.0 + demo_rel + 180.0) % 360.0 - 180.0
    assert abs((heading - expected + 180.0) % 360.0 - 180.0) < 3.0


def test_handover_peak_is_in_front_of_the_person_at_arms_length() -> None:
    model = learn_pose_affordance(
        "handover", TargetFrame.POSE, record_demonstrations(HANDOVER_EXPERT, 3, seed=0)
    )
    x, y = _peak_local(model, Pose(1.0, 1.0, 90.0))
    assert 0.65 < x < 0.95 and abs(y) < 0.1


def test_same_seed_same_fit_and_different_data_different_fit() -> None:
    a = fit_signature(dataset(record_demonstrations(APPROACH_EXPERT, 4, seed=7)), 2, random_state=0)
    b = fit_signature(dataset(record_demonstrations(APPROACH_EXPERT, 4, seed=7)), 2, random_state=0)
    c = fit_signature(dataset(record_demonstrations(APPROACH_EXPERT, 4, seed=8)), 2, random_state=0)
    assert np.array_equal(a.means, b.means) and np.array_equal(a.covariances, b.covariances)
    assert not np.allclose(a.means, c.means)


def test_density_matches_scipy_and_marginal_integrates_to_one() -> None:
    rng = np.random.default_rng(0)
    samples = np.vstack([rng.normal([0, 0, 1, 0], 0.1, (30, 4)), rng.normal([1, 1, 0, 1], 0.2, (30, 4))])
    theta = fit_signature(samples, 2, random_state=0)
    pts = rng.normal(0.5, 0.5, (20, 4))
    expected = sum(
        theta.priors[k] * multivariate_normal(theta.means[k], theta.covariances[k]).pdf(pts)
        for k in range(2)
    )
    assert np.allclose(theta.density(pts), expected, rtol=1e-9)
    grid = Grid.around((0.5, 0.5), half_size=3.0, resolution=0.02)
    mass = theta.marginal((0, 1)).density(grid.points()).sum() * grid.resolution**2
    assert abs(mass - 1.0) < 1e-3


@pytest.mark.parametrize("n_samples", [1, 2, 3])
@pytest.mark.parametrize("n_components", [1, 2, 3, 5])
def test_few_sample_fits_do_not_crash_and_peak_at_the_data(n_samples: int, n_components: int) -> None:
    rng = np.random.default_rng(n_samples * 10 + n_components)
    samples = local_features(Pose(0, 0, 0), np.column_stack([
        rng.normal(0.5, 0.05, n_samples), rng.normal(0.0, 0.05, n_samples), np.full(n_samples, 180.0)
    ]))
    theta = fit_signature(samples, n_components, random_state=0)
    assert theta.n_components <= min(n_components, n_samples)
    model = SpatioTemporalAffordance("approach", TargetFrame.FRONT, theta)
    peak = _peak_local(model, Pose(0, 0, 0))
    assert np.all(np.isfinite(theta.density(samples)))
    lo, hi = samples[:, :2].min(axis=0) - 0.02, samples[:, :2].max(axis=0) + 0.02
    assert np.all(peak >= lo) and np.all(peak <= hi)  # among the data, not off to the side
    if theta.n_components == 1:  # one Gaussian's peak is the sample mean
        assert np.linalg.norm(samples[:, :2].mean(axis=0) - peak) < 0.02


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    st.lists(
        st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-180, 180)), min_size=1, max_size=5
    ),
    st.integers(1, 4),
)
def test_any_small_dataset_fits_to_a_valid_signature(poses: list, n_components: int) -> None:
    samples = local_features(Pose(0, 0, 0), np.array(poses, dtype=float))
    theta = fit_signature(samples, n_components, random_state=0)
    assert 1 <= theta.n_components <= safe_component_count(samples, n_components)
    assert np.all(np.isfinite(theta.log_density(samples)))
    assert abs(theta.priors.sum() - 1.0) < 1e-9


def test_duplicate_samples_use_the_fallback_gaussian() -> None:
    samples = np.tile([[0.4, 0.1, -1.0, 0.0]], (3, 1))
    theta = fit_signature(samples, 2, fallback_std=(0.05, 0.05, 0.1, 0.1))
    assert theta.n_components == 1
    assert np.allclose(theta.means[0], samples[0])
    assert np.allclose(np.sqrt(np.diag(theta.covariances[0])), [0.05, 0.05, 0.1, 0.1])


def test_fit_rejects_empty_or_non_finite_data() -> None:
    with pytest.raises(AffordanceValueError):
        fit_signature(np.empty((0, 4)))
    with pytest.raises(ValueError):
        fit_signature(np.array([[np.nan, 0.0, 1.0, 0.0]]))


def test_to_dict_from_dict_round_trip_gives_identical_evaluations() -> None:
    model = learn_pose_affordance(
        "approach", TargetFrame.FRONT, record_demonstrations(APPROACH_EXPERT, 3, seed=2)
    )
    text = json.dumps(model.to_dict())
    back = SpatioTemporalAffordance.from_dict(json.loads(text))
    state = AffordanceState(Pose(1.0, -2.0, 33.0))
    grid = Grid.around((1.0, -2.0), half_size=2.5, resolution=0.05)
    assert back.frame is TargetFrame.FRONT and back.task == "approach"
    assert np.array_equal(model.map(state, grid), back.map(state, grid))
    assert np.array_equal(model.heading_at(state, grid.points()), back.heading_at(state, grid.points()))


@pytest.mark.parametrize(
    "mutate",
    [
        lambda d: d.pop("signature"),
        lambda d: d.update(frame="sideways"),
        lambda d: d.update(kind="something"),
        lambda d: d["signature"].update(priors=[1.0, 2.0]),
        lambda d: d["signature"].update(covariances=[[[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]]),
    ],
)
def test_malformed_exports_are_rejected_clearly(mutate) -> None:
    theta = fit_signature(np.array([[0.5, 0.0, -1.0, 0.0]]))
    data = json.loads(json.dumps(SpatioTemporalAffordance("t", TargetFrame.POSE, theta).to_dict()))
    mutate(data)
    with pytest.raises(AffordanceValueError):
        SpatioTemporalAffordance.from_dict(data)


def test_from_dict_rejects_non_objects() -> None:
    with pytest.raises(AffordanceFormatError):
        SpatioTemporalAffordance.from_dict([1, 2])  # type: ignore[arg-type]


def test_prior_knowledge_is_aggregated_into_the_dataset() -> None:
    demos = record_demonstrations(APPROACH_EXPERT, 3, seed=4)
    prior = local_features(Pose(0, 0, 0), np.array([[1.2, 0.0, 180.0]] * 10))
    plain = fit_signature(dataset(demos), 1)
    informed = fit_signature(aggregate(dataset(demos), prior), 1)
    where = prior[:1]
    assert informed.density(where)[0] > 100 * plain.density(where)[0]
    assert aggregate(dataset(demos), None).shape == dataset(demos).shape


def test_align_signature_orders_components_like_the_reference() -> None:
    ref = Signature(np.array([0.5, 0.5]), np.array([[0.0, 0.0], [5.0, 5.0]]), np.stack([np.eye(2)] * 2))
    swapped = Signature(np.array([0.3, 0.7]), np.array([[5.1, 4.9], [0.1, 0.0]]), np.stack([np.eye(2)] * 2))
    aligned = align_signature(swapped, ref)
    assert np.allclose(aligned.means, [[0.1, 0.0], [5.1, 4.9]]) and np.allclose(aligned.priors, [0.7, 0.3])


def test_mode_near_finds_the_component_mean_of_a_single_gaussian() -> None:
    theta = Signature(np.ones(1), np.array([[0.3, -0.2]]), np.array([[[0.02, 0.005], [0.005, 0.01]]]))
    assert np.allclose(theta.mode_near([1.0, 1.0]), [0.3, -0.2], atol=1e-6)


def test_combination_phi_product_min_and_weighted_sum() -> None:
    a = np.array([[1.0, 2.0, 4.0]])
    b = np.array([[4.0, 2.0, 1.0]])
    assert np.allclose(combine([a, b], Combination.PRODUCT), a * b)
    mn = combine([a, b], Combination.MIN)
    assert np.all(mn <= a / a.max()) and np.all(mn <= b / b.max())
    assert int(np.argmax(combine([a, b], Combination.WEIGHTED_SUM, [3.0, 1.0]))) == 2
    assert int(np.argmax(combine([a, b], Combination.WEIGHTED_SUM, [1.0, 3.0]))) == 0
    with pytest.raises(AffordanceValueError):
        combine([a, np.ones((2, 2))])


def test_combined_affordance_peaks_where_both_tasks_are_afforded() -> None:
    near = SpatioTemporalAffordance(
        "near_a", TargetFrame.POSE, Signature(np.ones(1), np.zeros((1, 4)), np.diag([0.5, 0.5, 1, 1])[None])
    )
    grid = Grid.around((1.0, 0.0), half_size=2.0, resolution=0.05)
    phi = CombinedAffordance((near, near), Combination.PRODUCT)
    values = phi.map([AffordanceState(Pose(0, 0, 0)), AffordanceState(Pose(2, 0, 0))], grid)
    x, y = grid.points()[int(np.argmax(values))]
    assert math.hypot(x - 1.0, y) < 0.06


def test_prior_descriptors_start_every_state_at_the_prior_signature() -> None:
    from sim2d.affordance.sta import prior_descriptors

    poses = local_features(Pose(0, 0, 0), np.array([[-1.0, 0.2, 0.0], [-1.1, -0.2, 0.0], [-0.9, 0.0, 5.0]]))
    feats = np.array([[0.2], [0.5], [0.8]])
    lam = prior_descriptors(poses, feats, feature_names=("speed",))
    theta_i = fit_signature(poses, 1)
    for speed in (0.0, 0.5, 1.5):
        theta = lam.signature([speed])
        assert np.allclose(theta.means, theta_i.means, atol=1e-9)
        assert np.allclose(theta.covariances, theta_i.covariances, atol=1e-9)


def test_non_expert_demonstrations_spread_as_documented_and_more_than_the_expert() -> None:
    from itertools import combinations

    from sim2d.affordance.demonstrations import NON_EXPERT_APPROACH

    def spread(expert) -> tuple[float, float]:
        finals = [d.final_local() for d in record_demonstrations(expert, 12, seed=5)]
        pos = [math.hypot(a[0] - b[0], a[1] - b[1]) for a, b in combinations(finals, 2)]
        ang = [abs((a[2] - b[2] + 180.0) % 360.0 - 180.0) for a, b in combinations(finals, 2)]
        return float(np.mean(pos)), float(np.mean(ang))

    expert_pos, expert_ang = spread(APPROACH_EXPERT)
    pos, ang = spread(NON_EXPERT_APPROACH)
    assert pos > 1.5 * expert_pos and ang > 1.5 * expert_ang
    assert 0.07 < pos < 0.18 and 10.0 < ang < 25.0  # about 12 cm / 16 degrees apart
