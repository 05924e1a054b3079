"""LQR (Eq. 2.10-2.11, steady state) and iLQR (thesis 8.3.1), with analytic cases."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim2d.dynamics import (
    CartPole,
    QuadraticCost,
    TrackingPolicy,
    ilqr,
    lqr_finite_horizon,
    lqr_steady_state,
)
from sim2d.dynamics.dagger import task_for


def _double_integrator(h):
    return np.array([[1.0, h], [0.0, 1.0]]), np.array([[h * h / 2], [h]])


def test_steady_state_lqr_of_a_double_integrator_approaches_the_analytic_gain():
    # Continuous double integrator, Q = diag(1, 0), R = 1: K = [1, sqrt(2)] exactly; a
    # discretisation with step h and cost weights scaled by h converges to it.
    h = 1e-3
    a, b = _double_integrator(h)
    k, p = lqr_steady_state(a, b, np.diag([1.0, 0.0]) * h, np.eye(1) * h)
    assert k[0] == pytest.approx([1.0, math.sqrt(2.0)], rel=5e-3)
    # and P solves the continuous Riccati equation's limit: P = [[sqrt2, 1], [1, sqrt2]]
    assert p / h ** 0 == pytest.approx(np.array([[math.sqrt(2), 1.0], [1.0, math.sqrt(2)]]),
                                       rel=5e-3)
    assert np.all(np.abs(np.linalg.eigvals(a - b @ k)) < 1.0)  # u = -K s stabilises


def test_scalar_riccati_has_the_golden_ratio_solution():
    k, p = lqr_steady_state(np.eye(1), np.eye(1), np.eye(1), np.eye(1))
    phi = (1 + math.sqrt(5)) / 2
    assert p[0, 0] == pytest.approx(phi) and k[0, 0] == pytest.approx(phi / (1 + phi))


def test_finite_horizon_lqr_one_step_and_its_limit_and_its_cost_to_go():
    a, b = _double_integrator(0.1)
    q, r = np.eye(2), np.eye(1) * 0.5
    gains, costs = lqr_finite_horizon(a, b, q, r, 1)
    expected = np.linalg.solve(r + b.T @ q @ b, b.T @ q @ a)  # T = 1, P_1 = Q
    assert np.allclose(gains[0], expected)
    gains, costs = lqr_finite_horizon(a, b, q, r, 400)
    k_inf, p_inf = lqr_steady_state(a, b, q, r)
    assert np.allclose(gains[0], k_inf, atol=1e-8) and np.allclose(costs[0], p_inf, atol=1e-6)
    # cost-to-go: s0' P_0 s0 equals the simulated sum of s'Qs + u'Ru plus s_T' Q s_T
    gains, costs = lqr_finite_horizon(a, b, q, r, 20)
    s = np.array([1.0, -0.5])
    total = 0.0
    s0 = s.copy()
    for t in range(20):
        u = -gains[t] @ s
        total += s @ q @ s + u @ r @ u
        s = a @ s + b @ u
    total += s @ q @ s
    assert total == pytest.approx(s0 @ costs[0] @ s0)


def test_ilqr_on_a_linear_system_finds_the_lqr_solution():
    a, b = _double_integrator(0.1)
    q, r = np.eye(2), np.eye(1) * 0.5
    cost = QuadraticCost(q, r, np.zeros(2), np.zeros(1))
    s0 = np.array([1.0, 0.0])
    res = ilqr(lambda s, u: a @ s + b @ u, lambda s, u: (a, b), cost, s0, np.zeros((30, 1)))
    gains, _ = lqr_finite_horizon(a, b, q, r, 30)
    s = s0.copy()
    for t in range(30):
        u = -gains[t] @ s
        assert res.controls[t] == pytest.approx(u, abs=1e-6)
        assert np.allclose(res.gains[t], gains[t], atol=1e-6)  # same sign convention
        s = a @ s + b @ u


@pytest.mark.slow
def test_ilqr_swings_up_the_cartpole_on_the_true_model():
    cp = CartPole()
    task = task_for(cp)
    res = ilqr(cp.transition, lambda s, u: cp.linearize(s, u, 1e-5), task.cost, task.start,
               np.zeros((task.horizon, 1)), iterations=100)
    assert abs(math.remainder(res.states[-1, 2], 2 * math.pi)) < 0.2  # the plan ends upright
    tr = cp.run(TrackingPolicy.from_ilqr(res), task.horizon, seed=1, state=task.start)
    assert task.success(tr)  # and the closed loop on the noisy simulator is up too
    assert np.abs(tr.states[-1, [1, 3]]).max() < 1.5
