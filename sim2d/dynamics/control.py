"""Control from a (learned) dynamics model: quadratic cost, LQR and iLQR (thesis 2.4.3, 8.3).

**Sign convention (fixed here for the whole package).** Every gain ``K`` acts as

    u = u_ref - K (s - s_ref),

so that ``A - B K`` is the closed loop. With it the discrete Riccati recursion of thesis
Eq. 2.10-2.11 reads ``K_t = (R + B' P B)^{-1} B' P A`` and
``P_t = Q + K_t' R K_t + (A - B K_t)' P (A - B K_t)`` (the thesis writes Eq. 2.10 with a
minus sign *and* the policy as ``-K s``, which together would give positive feedback; it
is the same controller with the sign of ``K`` flipped). ``P`` is the cost-to-go matrix:
the optimal cost from ``s`` is ``s' P s``.

The stage cost is Eq. 8.4 in deviations from the task's goal:
``c(s, u) = (s - s*)' Q (s - s*) + (u - u*)' R (u - u*)``, with ``u*`` the control that
holds the goal (zero force, hover thrust).

>>> a = np.array([[1.0]]); b = np.array([[1.0]])
>>> k, p = lqr_steady_state(a, b, np.eye(1), np.eye(1))
>>> round(float(p[0, 0]), 4), round(float(k[0, 0]), 4)  # P = (1 + sqrt 5) / 2
(1.618, 0.618)
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from .errors import DynamicsStateError

__all__ = [
    "QuadraticCost",
    "lqr_finite_horizon",
    "lqr_steady_state",
    "ILQRResult",
    "ilqr",
    "LinearFeedbackPolicy",
    "TrackingPolicy",
]


@dataclass(frozen=True)
class QuadraticCost:
    """The sum-of-quadratics cost of Eq. 8.4, about a goal ``(s*, u*)``.

    ``terminal`` weighs the last state (iLQR's final cost); it defaults to ``Q``.

    >>> c = QuadraticCost(np.eye(2), np.eye(1), np.zeros(2), np.zeros(1))
    >>> c.stage(np.array([1.0, 2.0]), np.array([3.0]))
    14.0
    """

    q: np.ndarray
    r: np.ndarray
    goal_state: np.ndarray
    goal_control: np.ndarray
    terminal: np.ndarray | None = None

    @property
    def qf(self) -> np.ndarray:
        """The terminal weight."""
        return self.q if self.terminal is None else self.terminal

    def stage(self, s: np.ndarray, u: np.ndarray) -> float:
        """``c(s, u)`` for one state and control."""
        ds = np.asarray(s) - self.goal_state
        du = np.asarray(u) - self.goal_control
        return float(ds @ self.q @ ds + du @ self.r @ du)

    def trajectory(self, states: np.ndarray, controls: np.ndarray) -> float:
        """Cumulative cost ``sum_t c(s_t, u_t)`` over a trajectory (Eq. 8.4).

        The last state (which follows the last control) is weighed by ``Q``.
        """
        ds = np.asarray(states) - self.goal_state
        du = np.asarray(controls) - self.goal_control
        total = np.einsum("ti,ij,tj->", ds, self.q, ds) + np.einsum("ti,ij,tj->", du, self.r, du)
        return float(total)


def lqr_finite_horizon(a: np.ndarray | Sequence[np.ndarray], b: np.ndarray | Sequence[np.ndarray],
                       q: np.ndarray, r: np.ndarray, horizon: int,
                       qf: np.ndarray | None = None) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Finite-horizon LQR by the Riccati difference equation (Eq. 2.10-2.11).

    ``a``, ``b`` are one matrix each or one per step (time-varying). Returns the gains
    ``K_0 .. K_{T-1}`` (``u_t = -K_t s_t``) and the cost-to-go matrices
    ``P_0 .. P_T`` (``P_T = qf``, default ``q``).
    """
    a_seq = _per_step(a, horizon)
    b_seq = _per_step(b, horizon)
    p = np.array(q if qf is None else qf, dtype=float)
    gains: list[np.ndarray] = [np.empty(0)] * horizon
    costs: list[np.ndarray] = [np.empty(0)] * (horizon + 1)
    costs[horizon] = p
    for t in range(horizon - 1, -1, -1):
        at, bt = a_seq[t], b_seq[t]
        k = np.linalg.solve(r + bt.T @ p @ bt, bt.T @ p @ at)
        closed = at - bt @ k
        p = q + k.T @ r @ k + closed.T @ p @ closed
        p = (p + p.T) / 2
        gains[t] = k
        costs[t] = p
    return gains, costs


def _per_step(m: np.ndarray | Sequence[np.ndarray], horizon: int) -> list[np.ndarray]:
    arr = np.asarray(m, dtype=float)
    if arr.ndim == 2:
        return [arr] * horizon
    if arr.ndim == 3 and len(arr) >= horizon:
        return list(arr)
    raise DynamicsStateError(f"need one matrix or {horizon} matrices, got shape {arr.shape}")


def lqr_steady_state(a: np.ndarray, b: np.ndarray, q: np.ndarray, r: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Steady-state (infinite-horizon) LQR: ``P`` from scipy's discrete algebraic Riccati
    solver, ``K = (R + B' P B)^{-1} B' P A`` (``u = -K s``)."""
    p = scipy.linalg.solve_discrete_are(a, b, q, r)
    k = np.linalg.solve(r + b.T @ p @ b, b.T @ p @ a)
    return k, p


@dataclass
class ILQRResult:
    """The outcome of :func:`ilqr`.

    ``states`` ``(T + 1, n)`` and ``controls`` ``(T, m)`` are the nominal trajectory under
    the model; ``gains`` ``(T, m, n)`` its feedback (``u_t = controls_t - K_t (s -
    states_t)``); ``cost`` the model's cumulative cost of the nominal trajectory;
    ``converged`` whether the relative improvement fell below the tolerance.
    """

    states: np.ndarray
    controls: np.ndarray
    gains: np.ndarray
    cost: float
    iterations: int
    converged: bool
    costs: list[float] = field(default_factory=list)


Dynamics = Callable[[np.ndarray, np.ndarray], np.ndarray]
Jacobian = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def _forward(f: Dynamics, s0: np.ndarray, controls: np.ndarray, cost: QuadraticCost,
             ref_states: np.ndarray | None = None, ff: np.ndarray | None = None,
             gains: np.ndarray | None = None, alpha: float = 0.0
             ) -> tuple[np.ndarray, np.ndarray, float]:
    steps = len(controls)
    xs = np.empty((steps + 1, len(s0)))
    us = np.empty_like(controls)
    xs[0] = s0
    for t in range(steps):
        u = controls[t].copy()
        if gains is not None and ff is not None and ref_states is not None:
            u = u + alpha * ff[t] - gains[t] @ (xs[t] - ref_states[t])
        us[t] = u
        xs[t + 1] = f(xs[t], u)
        if not np.all(np.isfinite(xs[t + 1])) or np.abs(xs[t + 1]).max() > 1e8:
            return xs, us, float("inf")
    return xs, us, _total(cost, xs, us)


def _total(cost: QuadraticCost, xs: np.ndarray, us: np.ndarray) -> float:
    ds = xs[-1] - cost.goal_state
    return cost.trajectory(xs[:-1], us) + float(ds @ cost.qf @ ds)


def ilqr(f: Dynamics, jacobian: Jacobian, cost: QuadraticCost, s0: np.ndarray,
         controls: np.ndarray, *, iterations: int = 50, tolerance: float = 1e-4,
         regularization: float = 1e-6) -> ILQRResult:
    """Iterative LQR (Li and Todorov) about a nominal trajectory, from ``controls``.

    ``f(s, u)`` is the next state, ``jacobian(s, u)`` its ``(A, B)``; the backward pass is
    the Riccati recursion of Eq. 2.10-2.11 on the local linear-quadratic model, with
    Levenberg-Marquardt regularisation of ``V_xx`` and a backtracking line search on the
    feed-forward term. Thesis 8.3.1 starts the swing-up from zero controls.
    """
    s0 = np.asarray(s0, dtype=float)
    us = np.array(controls, dtype=float)
    steps, m = us.shape
    n = len(s0)
    xs, us, total = _forward(f, s0, us, cost)
    if not np.isfinite(total):
        raise DynamicsStateError("iLQR: the initial controls make the model diverge")
    mu = regularization
    gains = np.zeros((steps, m, n))
    history = [total]
    converged = False
    q2, r2, qf2 = 2 * cost.q, 2 * cost.r, 2 * cost.qf
    it = 0
    for it in range(1, iterations + 1):  # noqa: B007 -- `it` is reported
        jac = [jacobian(xs[t], us[t]) for t in range(steps)]
        accepted = False
        while not accepted and mu < 1e10:
            ff = np.zeros((steps, m))
            kk = np.zeros((steps, m, n))
            vx = qf2 @ (xs[-1] - cost.goal_state)
            vxx = qf2.copy()
            ok = True
            for t in range(steps - 1, -1, -1):
                a, b = jac[t]
                lx = q2 @ (xs[t] - cost.goal_state)
                lu = r2 @ (us[t] - cost.goal_control)
                qx = lx + a.T @ vx
                qu = lu + b.T @ vx
                vreg = vxx + mu * np.eye(n)
                qxx = q2 + a.T @ vxx @ a
                quu = r2 + b.T @ vreg @ b
                qux = b.T @ vreg @ a
                try:
                    chol = np.linalg.cholesky((quu + quu.T) / 2)
                except np.linalg.LinAlgError:
                    ok = False
                    break
                sol = scipy.linalg.cho_solve((chol, True), np.column_stack([qu, qux]))
                k_ff, k_fb = -sol[:, 0], sol[:, 1:]  # u = u_bar + k_ff - K (x - x_bar)
                ff[t], kk[t] = k_ff, k_fb
                vx = qx - k_fb.T @ quu @ k_ff - k_fb.T @ qu + qux.T @ k_ff
                vxx = qxx + k_fb.T @ quu @ k_fb - k_fb.T @ qux - qux.T @ k_fb
                vxx = (vxx + vxx.T) / 2
            if not ok:
                mu *= 10
                continue
            for alpha in (1.0, 0.5, 0.25, 0.1, 0.03, 0.01):
                nxs, nus, ntotal = _forward(f, s0, us, cost, xs, ff, kk, alpha)
                if ntotal < total:
                    accepted = True
                    break
            if not accepted:
                mu *= 10
        if not accepted:
            break
        improvement = (total - ntotal) / max(abs(total), 1e-12)
        xs, us, total, gains = nxs, nus, ntotal, kk
        history.append(total)
        mu = max(regularization, mu / 10)
        if improvement < tolerance:
            converged = True
            break
    return ILQRResult(states=xs, controls=us, gains=gains, cost=total, iterations=it,
                      converged=converged, costs=history)


@dataclass(frozen=True)
class LinearFeedbackPolicy:
    """``u = u_ref - K (s - s_ref)``: a steady-state LQR policy about an operating point.

    >>> p = LinearFeedbackPolicy(np.array([[2.0]]), np.array([1.0]), np.array([0.5]))
    >>> p(0, np.array([3.0]))
    array([-3.5])
    """

    gain: np.ndarray
    state_ref: np.ndarray
    control_ref: np.ndarray

    def __call__(self, t: int, s: np.ndarray) -> np.ndarray:
        return self.control_ref - self.gain @ (np.asarray(s) - self.state_ref)


@dataclass(frozen=True)
class TrackingPolicy:
    """Time-varying ``u_t = u_bar_t - K_t (s - s_bar_t)`` about a nominal trajectory (iLQR).

    After the nominal's last step the last control and gain are held.
    """

    states: np.ndarray
    controls: np.ndarray
    gains: np.ndarray

    def __call__(self, t: int, s: np.ndarray) -> np.ndarray:
        i = min(t, len(self.controls) - 1)
        return self.controls[i] - self.gains[i] @ (np.asarray(s) - self.states[i])

    @classmethod
    def from_ilqr(cls, result: ILQRResult) -> TrackingPolicy:
        """The closed-loop policy of an iLQR solution."""
        return cls(result.states, result.controls, result.gains)
