"""A learned model as the roll-out simulator of chapter 7's MCSDA / UCT (thesis 8, 8.4)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d.dynamics import CartPole, fit_model, stack_data
from sim2d.dynamics.simulator import LearnedModelMDP
from sim2d.policy import FunctionalMDP, LearningConfig, check_mdp, mcsda
from sim2d.policy.mdp import Demonstrations
from sim2d.policy.uct import RolloutPolicy, every_action, rollout_estimate, uct_search

FORCES = ((-10.0,), (0.0,), (10.0,))
NAMES = ("push_left", "none", "push_right")
WEIGHTS = np.array([0.05, 0.01, 4.0, 0.05])


def _balance_data():
    """Random pushes from near-upright starts on the true cartpole."""
    cp = CartPole()
    rng = np.random.default_rng(0)
    trs = []
    for i in range(30):
        start = np.array([0.0, 0.0, 0.0, 0.0]) + rng.normal(0.0, [0.1, 0.2, 0.15, 0.3])
        trs.append(cp.run(lambda t, s: np.array(FORCES[int(rng.integers(3))]), 15, seed=i,
                          state=start))
    return cp, trs


@pytest.fixture(scope="module")
def learned():
    cp, trs = _balance_data()
    model = fit_model(*stack_data(trs), learner="rff", state_dim=4, angles=cp.angles, seed=0)
    starts = np.array([[0.0, 0.0, th, 0.0] for th in (-0.15, -0.08, 0.08, 0.15)])
    mdp = LearnedModelMDP(model, FORCES, NAMES, np.zeros(4), WEIGHTS, starts)
    return cp, mdp


def test_the_learned_model_satisfies_the_chapter_7_mdp_contract(learned):
    _, mdp = learned
    check_mdp(mdp, seed=3)


def test_uct_on_the_learned_model_pushes_the_cart_under_the_falling_pole(learned):
    # theta > 0 leans the pole to -x (counter-clockwise): the cart must go left
    _, mdp = learned
    for theta, expected in ((0.2, "push_left"), (-0.2, "push_right")):
        res = uct_search(mdp, np.array([0.0, 0.0, theta, 0.0]), horizon=4,
                         candidates=every_action(mdp), rollout=RolloutPolicy(mdp, None),
                         rng=np.random.default_rng(0), simulations_per_action=6)
        assert NAMES[res.pairs[0][1]] == expected


def _true_mdp(cp, mdp):
    return FunctionalMDP(actions=NAMES, dynamics=lambda s, a: cp.transition(s, FORCES[a]),
                         reward_fn=mdp.reward, initial=mdp.initial_state)


def test_monte_carlo_decisions_on_the_learned_model_agree_with_the_true_simulator(learned):
    # Alg. 6's estimate of Q(s, a) by roll-outs, once through the learned model and once
    # through the pymunk cartpole, with the same random roll-outs: the same best action.
    cp, mdp = learned
    true_mdp = _true_mdp(cp, mdp)
    states = np.random.default_rng(5).normal(0.0, [0.1, 0.2, 0.15, 0.3], size=(30, 4))
    agree = []
    for i, s in enumerate(states):
        best = [rollout_estimate(m, s, horizon=4, rollout=RolloutPolicy(m, None),
                                 rng=np.random.default_rng(i), simulations_per_action=4
                                 ).pairs[0][1] for m in (mdp, true_mdp)]
        agree.append(best[0] == best[1])
    assert np.mean(agree) >= 0.8


def test_mcsda_runs_with_the_learned_model_as_its_simulator(learned):
    _, mdp = learned
    rng = np.random.default_rng(10)
    states = rng.normal(0.0, [0.1, 0.2, 0.15, 0.3], size=(30, 4))
    labels = np.where(states[:, 2] + 0.3 * states[:, 3] > 0, 0, 2)  # push against the lean
    result = mcsda(mdp, Demonstrations(states, labels),
                   LearningConfig(iterations=2, steps=10, horizon=4, episodes=2,
                                  simulations_per_action=2, n_components=1, seed=0))
    assert [r.iteration for r in result.history] == [1, 2]
    assert len(result.dataset) == 30 + 2 * 2 * 10
    assert result.policy.act(np.array([0.0, 0.0, 0.1, 0.0])) in (0, 1, 2)


def test_the_learned_model_predicts_the_true_cartpole_near_upright(learned):
    cp, mdp = learned
    true_mdp = _true_mdp(cp, mdp)
    s_model = s_true = np.array([0.0, 0.0, 0.1, 0.0])
    for a in (0, 0, 1, 2, 2, 1):
        s_model, s_true = mdp.step(s_model, a), true_mdp.step(s_true, a)
    assert abs(s_model[2] - s_true[2]) < 0.02
    assert math.isclose(mdp.reward(s_model), mdp.reward(s_true), abs_tol=0.05)
