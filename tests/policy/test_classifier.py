"""The per-action Gaussian mixtures: GMM classification and the STA values (Eq. 7.4)."""

from __future__ import annotations

import numpy as np
import pytest

from sim2d.affordance.sta import fit_signature
from sim2d.policy import ActionMixtures, PolicyValueError
from sim2d.policy.classifier import _single_gaussian


def test_a_single_gaussian_is_the_estimate_em_reaches() -> None:
    x = np.random.default_rng(0).normal(size=(40, 5))
    closed, em = _single_gaussian(x, 0.05), fit_signature(x, 1, reg_covar=0.05)
    assert np.allclose(closed.means, em.means) and np.allclose(closed.covariances,
                                                                em.covariances)


def test_classification_is_the_argmax_of_the_posterior() -> None:
    rng = np.random.default_rng(1)
    x = np.vstack([rng.normal(0, 0.3, size=(30, 2)), rng.normal(3, 0.3, size=(30, 2))])
    pi = ActionMixtures.fit(x, np.array([2] * 30 + [0] * 30), n_actions=4)
    assert pi.predict(np.array([[0.1, -0.1], [2.9, 3.1]])).tolist() == [2, 0]
    post = np.exp(pi.log_posterior(np.array([[0.0, 0.0]])))[0]
    assert post.sum() == pytest.approx(1.0) and post[1] == post[3] == 0.0
    f = pi.affordances(np.array([[0.0, 0.0]]))[0]
    assert f.max() == 1.0 and f[2] == 1.0 and f[1] == 0.0  # unlabelled actions afford nothing


def test_evaluation_matches_the_signatures_densities() -> None:
    rng = np.random.default_rng(2)
    x = rng.normal(size=(80, 3))
    labels = rng.integers(0, 3, size=80)
    pi = ActionMixtures.fit(x, labels, n_actions=3, n_components=2)
    z = (x[:5] - pi.mean) / pi.scale
    for j, sig in enumerate(pi.signatures):
        assert np.allclose(pi.log_affordances(x[:5])[:, j], sig.log_density(z))


def test_sampling_follows_the_posterior() -> None:
    x = np.array([[0.0], [0.05], [0.1], [0.0], [0.05], [0.1]])
    pi = ActionMixtures.fit(x, np.array([0, 0, 0, 1, 1, 1]), n_actions=2)
    rng = np.random.default_rng(0)
    draws = [pi.sample(np.array([0.05]), rng) for _ in range(400)]
    assert 150 < draws.count(0) < 250  # the two classes are equally likely there


def test_round_trip_and_bad_input() -> None:
    x = np.random.default_rng(3).normal(size=(20, 2))
    pi = ActionMixtures.fit(x, np.arange(20) % 2, n_actions=3)
    back = ActionMixtures.from_dict(pi.to_dict())
    assert np.array_equal(back.log_affordances(x), pi.log_affordances(x))
    with pytest.raises(PolicyValueError):
        ActionMixtures.fit(x, np.full(20, 5), n_actions=3)
