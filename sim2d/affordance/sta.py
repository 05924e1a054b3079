"""Spatio-temporal affordances: the STA function f(s, θ), signatures θ and descriptors λ.

Thesis chapter 5. A spatio-temporal affordance (Def. 5.1) maps a state of the environment
``s_t`` and a signature ``θ_t`` to a map ``A_E`` over the environment that says how much each
place affords a task. As in the use case of section 5.3 the function is a Gaussian mixture
over robot poses, so the signature is ``θ_t = <π_1, μ_1, Σ_1, ..., π_N, μ_N, Σ_N>``
(:class:`Signature`), fitted by EM initialised with k-means (Eq. 5.3, 5.4,
:func:`fit_signature`). In the time-dependent case the signature is the output of an
affordance description function ``δ_E(s_t, t, λ)`` (Def. 5.2) whose descriptors ``λ`` are
learned by ridge regression from a sequence of signatures ``θ_t`` (:class:`Descriptors`,
:func:`fit_descriptors`). Prior knowledge is injected by aggregating a small dataset
``D_I1`` to every ``D_t`` (section 5.1.3, :func:`aggregate`). Several tasks' maps are
combined by a function ``φ`` (Fig. 5.1, :func:`combine`).

Poses are expressed relative to the target (the frame of the person or of the object's
front face), so one model serves every target: a pose is the feature vector
``(x, y, cos h, sin h)`` of :data:`FEATURES` with ``x`` along the target's heading, ``y`` to
its left and ``h`` the robot heading minus the target heading.

>>> import numpy as np
>>> samples = np.array([[0.5, 0.0, -1.0, 0.0], [0.55, 0.02, -1.0, 0.05], [0.45, -0.03, -1.0, -0.04]])
>>> theta = fit_signature(samples, n_components=1, random_state=0)
>>> model = SpatioTemporalAffordance("approach", TargetFrame.FRONT, theta)
>>> state = AffordanceState(target=Pose(1.0, 2.0, 90.0))
>>> grid = Grid.around((1.0, 2.0), half_size=1.0, resolution=0.05)
>>> iy, ix = np.unravel_index(np.argmax(model.map(state, grid)), grid.shape)
>>> round(float(grid.xs[ix]), 1), round(float(grid.ys[iy]), 1)
(1.0, 2.5)
"""

from __future__ import annotations

import enum
import math
import warnings
from collections.abc import Mapping, Sequence
from contextlib import nullcontext
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.special import logsumexp

from sim2d.affordance.errors import AffordanceFormatError, AffordanceValueError

__all__ = [
    "FEATURES",
    "POSITION_DIMS",
    "HEADING_DIMS",
    "Pose",
    "wrap_degrees",
    "TargetFrame",
    "AffordanceState",
    "Grid",
    "Signature",
    "Descriptors",
    "SpatioTemporalAffordance",
    "Combination",
    "CombinedAffordance",
    "DEFAULT_REG_COVAR",
    "DEFAULT_FALLBACK_STD",
    "local_features",
    "safe_component_count",
    "single_threaded",
    "fit_signature",
    "aggregate",
    "align_signature",
    "fit_descriptors",
    "prior_descriptors",
    "fit_time_dependent",
    "combine",
]

FEATURES: tuple[str, ...] = ("x", "y", "cos_heading", "sin_heading")
"""Names of the pose features in the target frame (the dimensions of every signature)."""

POSITION_DIMS: tuple[int, int] = (0, 1)
"""Indices of the position features: the affordance map A_E is their marginal."""

HEADING_DIMS: tuple[int, int] = (2, 3)
"""Indices of the heading features (cos, sin of the relative heading)."""

DEFAULT_REG_COVAR = 1e-3
"""Added to every covariance diagonal (m² / unit²): keeps fits on 2-5 samples well posed."""

DEFAULT_FALLBACK_STD: tuple[float, ...] = (0.1, 0.1, 0.15, 0.15)
"""Standard deviations of the single Gaussian used when only one distinct sample exists."""

_FORMAT_VERSION = 1


# --------------------------------------------------------------------------- geometry


@dataclass(frozen=True)
class Pose:
    """A planar pose ``(x, y, heading_deg)`` in world coordinates (section 5.3: ``<x, y, α>``).

    >>> Pose(1.0, 0.0, 90.0).to_local(np.array([[1.0, 1.0]])).round(6).tolist()
    [[1.0, 0.0]]
    """

    x: float
    y: float
    heading_deg: float

    @property
    def heading_rad(self) -> float:
        """The heading in radians."""
        return math.radians(self.heading_deg)

    def to_local(self, points: np.ndarray) -> np.ndarray:
        """World points ``(M, 2)`` in this pose's frame (x forward, y left)."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        dx, dy = pts[:, 0] - self.x, pts[:, 1] - self.y
        return np.column_stack([c * dx + s * dy, -s * dx + c * dy])

    def to_world(self, points: np.ndarray) -> np.ndarray:
        """Local points ``(M, 2)`` of this frame in world coordinates."""
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        c, s = math.cos(self.heading_rad), math.sin(self.heading_rad)
        return np.column_stack(
            [self.x + c * pts[:, 0] - s * pts[:, 1], self.y + s * pts[:, 0] + c * pts[:, 1]]
        )

    def as_tuple(self) -> tuple[float, float, float]:
        """``(x, y, heading_deg)``."""
        return (self.x, self.y, self.heading_deg)


def wrap_degrees(angle: Any) -> Any:
    """An angle (or array of angles) in degrees wrapped to ``[-180, 180)``.

    >>> wrap_degrees(270.0)
    -90.0
    """
    wrapped = (np.asarray(angle, dtype=float) + 180.0) % 360.0 - 180.0
    return float(wrapped) if wrapped.ndim == 0 else wrapped


class TargetFrame(enum.Enum):
    """The frame a model's poses are expressed in (relative to the target, section 5.3)."""

    POSE = "pose"
    """The target's own pose: a person's position and the direction they face or walk."""
    FRONT = "front"
    """The midpoint of the front face of a footprint, x along its front normal: one model
    serves furniture of every size."""


def local_features(frame: Pose, robot_poses: np.ndarray) -> np.ndarray:
    """Robot poses ``(M, 3)`` (x, y, heading_deg) as features :data:`FEATURES` in ``frame``."""
    poses = np.asarray(robot_poses, dtype=float).reshape(-1, 3)
    xy = frame.to_local(poses[:, :2])
    rel = np.radians(poses[:, 2] - frame.heading_deg)
    return np.column_stack([xy, np.cos(rel), np.sin(rel)])


@dataclass(frozen=True)
class AffordanceState:
    """The state ``s_t`` an STA is evaluated in (section 5.3).

    ``target`` is the target's frame pose (already the front face for a ``FRONT`` model),
    ``robot`` the robot pose when known, ``features`` the descriptor inputs of a
    time-dependent model (e.g. the person's speed) and ``t`` the time step.
    """

    target: Pose
    robot: Pose | None = None
    features: tuple[float, ...] = ()
    t: int = 0


@dataclass(frozen=True)
class Grid:
    """A regular grid of cell centres over the environment, where a map A_E is evaluated.

    >>> g = Grid.around((0.0, 0.0), half_size=1.0, resolution=0.5)
    >>> g.shape, g.xs.tolist()
    ((4, 4), [-0.75, -0.25, 0.25, 0.75])
    """

    x0: float
    y0: float
    resolution: float
    nx: int
    ny: int

    @classmethod
    def around(cls, center: Sequence[float], *, half_size: float, resolution: float) -> Grid:
        """A square grid of side ``2 * half_size`` centred on ``center``."""
        if resolution <= 0 or half_size <= 0:
            raise AffordanceValueError("grid resolution and half_size must be positive")
        n = max(1, int(round(2 * half_size / resolution)))
        return cls(center[0] - half_size, center[1] - half_size, resolution, n, n)

    @property
    def shape(self) -> tuple[int, int]:
        """``(ny, nx)``: rows are y, columns are x."""
        return (self.ny, self.nx)

    @property
    def xs(self) -> np.ndarray:
        """x of the cell centres (columns)."""
        return self.x0 + (np.arange(self.nx) + 0.5) * self.resolution

    @property
    def ys(self) -> np.ndarray:
        """y of the cell centres (rows)."""
        return self.y0 + (np.arange(self.ny) + 0.5) * self.resolution

    def points(self) -> np.ndarray:
        """All cell centres ``(ny * nx, 2)``, row-major (y outer, x inner)."""
        gx, gy = np.meshgrid(self.xs, self.ys)
        return np.column_stack([gx.ravel(), gy.ravel()])

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(xmin, xmax, ymin, ymax)`` for ``matplotlib.imshow``."""
        return (
            self.x0,
            self.x0 + self.nx * self.resolution,
            self.y0,
            self.y0 + self.ny * self.resolution,
        )


# --------------------------------------------------------------------------- signature θ


def _as_float_list(a: np.ndarray) -> Any:
    return np.asarray(a, dtype=float).tolist()


def _logsumexp_columns(a: np.ndarray) -> np.ndarray:
    """log Σ_k exp(a[k, :]) per column, in plain numpy (scipy's is slow here)."""
    top = a.max(axis=0)
    safe = np.where(np.isfinite(top), top, 0.0)
    with np.errstate(divide="ignore"):
        return safe + np.log(np.exp(a - safe).sum(axis=0))


@dataclass(frozen=True, eq=False)
class Signature:
    """An affordance signature θ: the priors, means and covariances of a Gaussian mixture.

    Section 5.3: ``θ_t = <π_1, μ_1, Σ_1, ..., π_N, μ_N, Σ_N>``. ``priors`` is ``(N,)``,
    ``means`` ``(N, D)`` and ``covariances`` ``(N, D, D)`` over the features of
    :data:`FEATURES` (or any ``D`` for plain numpy use).
    """

    priors: np.ndarray
    means: np.ndarray
    covariances: np.ndarray

    def __post_init__(self) -> None:
        priors = np.asarray(self.priors, dtype=float).reshape(-1)
        means = np.asarray(self.means, dtype=float)
        covs = np.asarray(self.covariances, dtype=float)
        if means.ndim != 2 or covs.shape != (means.shape[0], means.shape[1], means.shape[1]):
            raise AffordanceValueError(
                f"signature shapes do not agree: means {means.shape}, covariances {covs.shape}"
            )
        if priors.shape != (means.shape[0],) or means.shape[0] == 0:
            raise AffordanceValueError(f"signature needs one prior per component, got {priors.shape}")
        if not (np.all(np.isfinite(priors)) and np.all(np.isfinite(means)) and np.all(np.isfinite(covs))):
            raise AffordanceValueError("signature parameters must be finite")
        if np.any(priors < 0) or priors.sum() <= 0:
            raise AffordanceValueError("signature priors must be non-negative with a positive sum")
        try:
            chol = np.linalg.cholesky(covs)
        except np.linalg.LinAlgError as exc:
            raise AffordanceValueError("signature covariances must be positive definite") from exc
        if abs(priors.sum() - 1.0) > 1e-12:  # keep exact values on a round trip
            priors = priors / priors.sum()
        object.__setattr__(self, "priors", priors)
        object.__setattr__(self, "means", means)
        object.__setattr__(self, "covariances", covs)
        object.__setattr__(self, "_chol", chol)

    @property
    def n_components(self) -> int:
        """N, the number of Gaussians."""
        return int(self.means.shape[0])

    @property
    def dim(self) -> int:
        """D, the dimension of the feature space."""
        return int(self.means.shape[1])

    def log_density(self, x: np.ndarray) -> np.ndarray:
        """``log f`` at points ``(M, D)``: the mixture's log probability density."""
        pts = np.asarray(x, dtype=float).reshape(-1, self.dim)
        chol: np.ndarray = self._chol  # type: ignore[attr-defined]
        out = np.empty((self.n_components, pts.shape[0]))  # (K, M): reductions over K rows
        for k in range(self.n_components):
            # einsum, not BLAS: D is tiny and threaded BLAS only adds waiting
            inv = np.linalg.inv(chol[k])
            z = np.einsum("ij,mj->mi", inv, pts - self.means[k])
            maha = np.einsum("mi,mi->m", z, z)
            log_det = 2.0 * np.log(np.diag(chol[k])).sum()
            out[k] = (
                math.log(self.priors[k]) if self.priors[k] > 0 else -np.inf
            ) - 0.5 * (self.dim * math.log(2 * math.pi) + log_det + maha)
        if self.n_components == 1:
            return out[0]
        return _logsumexp_columns(out)

    def density(self, x: np.ndarray) -> np.ndarray:
        """The mixture's probability density at points ``(M, D)``."""
        return np.exp(self.log_density(x))

    def log_likelihood(self, x: np.ndarray) -> float:
        """The summed log density of samples: the objective of Eq. 5.3 / 5.4."""
        return float(self.log_density(x).sum())

    def marginal(self, dims: Sequence[int]) -> Signature:
        """The mixture's marginal over ``dims`` (exact for Gaussians)."""
        idx = np.asarray(dims, dtype=int)
        return Signature(
            self.priors, self.means[:, idx], self.covariances[:, idx][:, :, idx]
        )

    def conditional_mean(
        self, given: np.ndarray, given_dims: Sequence[int], out_dims: Sequence[int]
    ) -> np.ndarray:
        """E[x_out | x_given] for points ``(M, len(given_dims))`` (Gaussian mixture regression)."""
        gi, oi = np.asarray(given_dims, dtype=int), np.asarray(out_dims, dtype=int)
        pts = np.asarray(given, dtype=float).reshape(-1, gi.size)
        resp = np.empty((pts.shape[0], self.n_components))
        cond = np.empty((self.n_components, pts.shape[0], oi.size))
        marg = self.marginal(gi)
        for k in range(self.n_components):
            s_gg = self.covariances[k][np.ix_(gi, gi)]
            s_og = self.covariances[k][np.ix_(oi, gi)]
            diff = pts - self.means[k, gi]
            cond[k] = self.means[k, oi] + np.linalg.solve(s_gg, diff.T).T @ s_og.T
            single = Signature(np.ones(1), marg.means[k : k + 1], marg.covariances[k : k + 1])
            resp[:, k] = math.log(max(self.priors[k], 1e-300)) + single.log_density(pts)
        resp = np.exp(resp - logsumexp(resp, axis=1, keepdims=True))
        return np.einsum("mk,kmo->mo", resp, cond)

    def mode_near(self, start: Sequence[float], *, iterations: int = 50, tol: float = 1e-7) -> np.ndarray:
        """The mode of the mixture reached from ``start`` by mean-shift fixed-point iterations.

        ``x <- (Σ_k r_k Σ_k⁻¹)⁻¹ Σ_k r_k Σ_k⁻¹ μ_k`` with ``r_k`` the responsibilities at ``x``.
        """
        x = np.asarray(start, dtype=float).reshape(self.dim)
        precisions = np.linalg.inv(self.covariances)
        for _ in range(iterations):
            logr = np.array(
                [
                    math.log(max(self.priors[k], 1e-300))
                    + Signature(np.ones(1), self.means[k : k + 1], self.covariances[k : k + 1])
                    .log_density(x[None])[0]
                    for k in range(self.n_components)
                ]
            )
            r = np.exp(logr - logsumexp(logr))
            a = np.einsum("k,kij->ij", r, precisions)
            b = np.einsum("k,kij,kj->i", r, precisions, self.means)
            new = np.linalg.solve(a, b)
            if np.linalg.norm(new - x) < tol:
                return new
            x = new
        return x

    def to_dict(self) -> dict[str, Any]:
        """The parameters as JSON-safe plain data (priors, means, covariances)."""
        return {
            "priors": _as_float_list(self.priors),
            "means": _as_float_list(self.means),
            "covariances": _as_float_list(self.covariances),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Signature:
        """Read back :meth:`to_dict`."""
        try:
            return cls(
                np.array(data["priors"], dtype=float),
                np.array(data["means"], dtype=float),
                np.array(data["covariances"], dtype=float),
            )
        except (KeyError, TypeError, ValueError) as exc:
            if isinstance(exc, AffordanceValueError):
                raise
            raise AffordanceFormatError(f"malformed signature: {exc!r}") from exc


def single_threaded() -> Any:
    """A context that runs the BLAS and OpenMP loops of numpy/scikit-learn on one thread.

    The matrices of these fits are tiny (4 × 4): on a busy 2-core machine threaded BLAS and
    k-means spend ten times longer waiting for each other than computing; the learners below
    run their batches of fits inside this.
    """
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1)


def safe_component_count(samples: np.ndarray, requested: int) -> int:
    """The component count EM can fit: at most ``requested`` and the number of distinct samples.

    >>> safe_component_count(np.zeros((3, 2)), 2)
    1
    """
    pts = np.asarray(samples, dtype=float)
    if pts.shape[0] == 0:
        return 0
    distinct = np.unique(np.round(pts, 9), axis=0).shape[0]
    return max(1, min(int(requested), distinct))


def fit_signature(
    samples: np.ndarray,
    n_components: int = 1,
    *,
    random_state: int = 0,
    reg_covar: float = DEFAULT_REG_COVAR,
    fallback_std: Sequence[float] | None = None,
    max_iter: int = 200,
    single_thread: bool = True,
) -> Signature:
    """Fit θ by maximum likelihood (Eq. 5.3 / 5.4): EM on a Gaussian mixture, k-means init.

    scikit-learn's ``GaussianMixture(init_params="kmeans", random_state=random_state)``
    does the fit (Remark 5.4). It never fails on few samples: the component count is capped by
    :func:`safe_component_count`, ``reg_covar`` regularises every covariance, and a dataset with
    a single distinct sample gives one Gaussian at it with standard deviations
    ``fallback_std`` (default :data:`DEFAULT_FALLBACK_STD`, or 0.1 in every dimension).
    ``single_thread`` runs the fit inside :func:`single_threaded` (pass False when already
    inside one: entering costs about 5 ms).
    """
    from sklearn.exceptions import ConvergenceWarning
    from sklearn.mixture import GaussianMixture

    pts = np.asarray(samples, dtype=float)
    if pts.ndim != 2 or pts.shape[0] == 0:
        raise AffordanceValueError(f"need a non-empty (M, D) sample array, got shape {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise AffordanceValueError("samples must be finite")
    if n_components < 1:
        raise AffordanceValueError("n_components must be at least 1")
    dim = pts.shape[1]
    n = safe_component_count(pts, n_components)
    if n == 1 and np.unique(np.round(pts, 9), axis=0).shape[0] == 1:
        std = np.asarray(
            fallback_std
            if fallback_std is not None
            else (DEFAULT_FALLBACK_STD if dim == len(DEFAULT_FALLBACK_STD) else [0.1] * dim),
            dtype=float,
        )
        if std.shape != (dim,):
            raise AffordanceValueError(f"fallback_std needs {dim} values")
        return Signature(np.ones(1), pts.mean(axis=0, keepdims=True), np.diag(std**2)[None])
    gmm = GaussianMixture(
        n_components=n,
        covariance_type="full",
        init_params="kmeans",
        random_state=random_state,
        reg_covar=reg_covar,
        max_iter=max_iter,
    )
    with warnings.catch_warnings(), single_threaded() if single_thread else nullcontext():
        warnings.simplefilter("ignore", ConvergenceWarning)
        gmm.fit(pts)
    return Signature(gmm.weights_.copy(), gmm.means_.copy(), gmm.covariances_.copy())


def aggregate(dataset: np.ndarray, prior: np.ndarray | None) -> np.ndarray:
    """``D_t ∪ D_I1``: prior knowledge injected at learning time (section 5.1.3)."""
    data = np.asarray(dataset, dtype=float)
    if prior is None or len(prior) == 0:
        return data
    p = np.asarray(prior, dtype=float)
    if data.size == 0:
        return p
    return np.vstack([data, p])


# --------------------------------------------------------------------------- descriptors λ


def align_signature(theta: Signature, reference: Signature) -> Signature:
    """Reorder θ's components to match ``reference`` (same N): Hungarian on mean distances.

    Components of independent EM fits come in arbitrary order; the regression of descriptors
    needs component k of every θ_t to be the same mode.
    """
    if theta.n_components != reference.n_components:
        raise AffordanceValueError("can only align signatures with the same component count")
    cost = np.linalg.norm(reference.means[:, None, :] - theta.means[None, :, :], axis=2)
    _, order = linear_sum_assignment(cost)
    return Signature(theta.priors[order], theta.means[order], theta.covariances[order])


def _vectorise(theta: Signature) -> np.ndarray:
    """θ as an unconstrained vector: centred log priors, means, Cholesky with log diagonal."""
    logp = np.log(np.maximum(theta.priors, 1e-12))
    parts = [logp - logp.mean(), theta.means.ravel()]
    tril = np.tril_indices(theta.dim)
    for cov in theta.covariances:
        chol = np.linalg.cholesky(cov)
        chol[np.diag_indices(theta.dim)] = np.log(np.diag(chol))
        parts.append(chol[tril])
    return np.concatenate(parts)


def _devectorise(vec: np.ndarray, n: int, dim: int) -> Signature:
    vec = np.asarray(vec, dtype=float)
    logits = vec[:n]
    priors = np.exp(logits - logsumexp(logits))
    means = vec[n : n + n * dim].reshape(n, dim)
    tril = np.tril_indices(dim)
    size = len(tril[0])
    covs = np.empty((n, dim, dim))
    base = n + n * dim
    for k in range(n):
        chol = np.zeros((dim, dim))
        chol[tril] = vec[base + k * size : base + (k + 1) * size]
        diag = np.clip(np.diag(chol), -20.0, 5.0)
        chol[np.diag_indices(dim)] = np.exp(diag)
        covs[k] = chol @ chol.T + 1e-9 * np.eye(dim)
    return Signature(priors, means, covs)


@dataclass(frozen=True, eq=False)
class Descriptors:
    """Affordance descriptors λ: the ridge-regression weights of δ_E(s_t, t, λ) (Def. 5.2).

    ``coef`` ``(P, F)`` and ``intercept`` ``(P,)`` map the descriptor features of a state
    (named ``feature_names``) to the vectorised signature of an ``n_components``-component
    mixture over ``dim`` features.
    """

    feature_names: tuple[str, ...]
    coef: np.ndarray
    intercept: np.ndarray
    n_components: int
    dim: int
    alpha: float = 1.0

    def signature(self, features: Sequence[float]) -> Signature:
        """δ_E: the signature θ_t for a state with descriptor features ``features``."""
        x = np.asarray(features, dtype=float).reshape(-1)
        if x.shape != (len(self.feature_names),):
            raise AffordanceValueError(
                f"descriptors expect features {self.feature_names}, got {x.size} values"
            )
        return _devectorise(np.asarray(self.coef) @ x + np.asarray(self.intercept), self.n_components, self.dim)

    def to_dict(self) -> dict[str, Any]:
        """The descriptors as JSON-safe plain data."""
        return {
            "feature_names": list(self.feature_names),
            "coef": _as_float_list(self.coef),
            "intercept": _as_float_list(self.intercept),
            "n_components": self.n_components,
            "dim": self.dim,
            "alpha": float(self.alpha),
            "parametrisation": "centred log priors, means, Cholesky factors with log diagonal",
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Descriptors:
        """Read back :meth:`to_dict`."""
        try:
            d = cls(
                tuple(str(f) for f in data["feature_names"]),
                np.array(data["coef"], dtype=float).reshape(-1, len(data["feature_names"])),
                np.array(data["intercept"], dtype=float),
                int(data["n_components"]),
                int(data["dim"]),
                float(data.get("alpha", 1.0)),
            )
        except (KeyError, TypeError, ValueError) as exc:
            raise AffordanceFormatError(f"malformed descriptors: {exc!r}") from exc
        expected = d.n_components * (1 + d.dim + d.dim * (d.dim + 1) // 2)
        if d.coef.shape[0] != expected or d.intercept.shape != (expected,):
            raise AffordanceFormatError("descriptor weights do not match n_components and dim")
        return d


def fit_descriptors(
    signatures: Sequence[Signature],
    features: Sequence[np.ndarray],
    *,
    feature_names: Sequence[str],
    reference: Signature,
    alpha: float = 1.0,
) -> Descriptors:
    """Learn λ by ridge regression from states to signatures (5.1.2, second step).

    ``signatures[t]`` is θ_t fitted on D_t and ``features[t]`` the ``(M_t, F)`` descriptor
    features of the states in D_t; every state is labelled with its θ_t (aligned to
    ``reference``) and ``sklearn.linear_model.Ridge(alpha)`` fits the map.
    """
    from sklearn.linear_model import Ridge

    if len(signatures) != len(features) or not signatures:
        raise AffordanceValueError("need one feature array per signature, and at least one")
    xs, ys = [], []
    for theta, feats in zip(signatures, features, strict=True):
        f = np.asarray(feats, dtype=float).reshape(-1, len(feature_names))
        vec = _vectorise(align_signature(theta, reference))
        xs.append(f)
        ys.append(np.repeat(vec[None], f.shape[0], axis=0))
    x, y = np.vstack(xs), np.vstack(ys)
    ridge = Ridge(alpha=alpha).fit(x, y)
    return Descriptors(
        tuple(feature_names),
        np.asarray(ridge.coef_, dtype=float).reshape(y.shape[1], x.shape[1]),
        np.asarray(ridge.intercept_, dtype=float).reshape(-1),
        reference.n_components,
        reference.dim,
        float(alpha),
    )


def prior_descriptors(
    prior_poses: np.ndarray,
    prior_features: np.ndarray,
    *,
    feature_names: Sequence[str],
    n_components: int = 1,
    random_state: int = 0,
    alpha: float = 1.0,
) -> Descriptors:
    """Descriptors λ initialised from prior knowledge (5.1.3, first way).

    The small dataset D_I1 (``prior_poses`` with the descriptor features of its states)
    gives a signature θ_I (Eq. 5.4); D_I2, the same states labelled with θ_I, gives λ by
    ridge regression, so δ_E(s, t, λ) starts out as θ_I for every state.
    """
    theta_i = fit_signature(prior_poses, n_components, random_state=random_state)
    return fit_descriptors(
        [theta_i],
        [np.asarray(prior_features, dtype=float).reshape(len(prior_poses), len(feature_names))],
        feature_names=feature_names,
        reference=theta_i,
        alpha=alpha,
    )


# --------------------------------------------------------------------------- the STA function


@dataclass(frozen=True, eq=False)
class SpatioTemporalAffordance:
    """A spatio-temporal affordance f_{E,τ}(s_t, θ_t) for one task τ (Def. 5.1, section 5.3).

    ``signature`` is the time-invariant θ (Eq. 5.4, Remark 5.6); when ``descriptors`` λ are
    present and the state carries descriptor features, θ_t = δ_E(s_t, t, λ) instead
    (Def. 5.2). ``frame`` says which target frame the poses are expressed in;
    ``signatures_t`` keeps the per-step θ_t the descriptors were learned from.
    """

    task: str
    frame: TargetFrame
    signature: Signature
    descriptors: Descriptors | None = None
    signatures_t: tuple[Signature, ...] = field(default=())
    meta: Mapping[str, Any] = field(default_factory=dict)

    def signature_for(self, state: AffordanceState) -> Signature:
        """θ_t for ``state``: δ_E(s_t, t, λ) if the model is time-dependent, else θ."""
        if self.descriptors is not None and len(state.features) == len(
            self.descriptors.feature_names
        ) and state.features:
            return self.descriptors.signature(state.features)
        return self.signature

    def evaluate(self, state: AffordanceState, points: np.ndarray) -> np.ndarray:
        """A_E at world points ``(M, 2)``: the density of affording τ there (any heading)."""
        local = state.target.to_local(points)
        return self.signature_for(state).marginal(POSITION_DIMS).density(local)

    def evaluate_poses(self, state: AffordanceState, poses: np.ndarray) -> np.ndarray:
        """f at full world poses ``(M, 3)`` (x, y, heading_deg)."""
        return self.signature_for(state).density(local_features(state.target, poses))

    def map(self, state: AffordanceState, grid: Grid) -> np.ndarray:
        """The affordance map A_E over ``grid``, shape ``grid.shape`` (rows y, columns x)."""
        return self.evaluate(state, grid.points()).reshape(grid.shape)

    def heading_at(self, state: AffordanceState, points: np.ndarray) -> np.ndarray:
        """The most typical world heading (degrees) at world points: E[heading | position]."""
        local = state.target.to_local(points)
        cs = self.signature_for(state).conditional_mean(local, POSITION_DIMS, HEADING_DIMS)
        rel = np.degrees(np.arctan2(cs[:, 1], cs[:, 0]))
        return wrap_degrees(rel + state.target.heading_deg)

    def peak(self, state: AffordanceState, grid: Grid) -> tuple[float, float, float]:
        """The grid pose that maximises A_E, with its typical heading."""
        values = self.map(state, grid).ravel()
        i = int(np.argmax(values))
        xy = grid.points()[i : i + 1]
        return (float(xy[0, 0]), float(xy[0, 1]), float(self.heading_at(state, xy)[0]))

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-safe data for the KB's Affordance instances (Remark 4.5, 5.7)."""
        return {
            "kind": "spatio_temporal_affordance",
            "version": _FORMAT_VERSION,
            "task": self.task,
            "frame": self.frame.value,
            "features": list(FEATURES) if self.signature.dim == len(FEATURES) else [
                f"f{i}" for i in range(self.signature.dim)
            ],
            "signature": self.signature.to_dict(),
            "descriptors": None if self.descriptors is None else self.descriptors.to_dict(),
            "signatures_t": [s.to_dict() for s in self.signatures_t],
            "meta": _json_safe(dict(self.meta)),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> SpatioTemporalAffordance:
        """Read back :meth:`to_dict`; raises :class:`AffordanceValueError` on malformed data."""
        if not isinstance(data, Mapping):
            raise AffordanceFormatError("an affordance must be a JSON object")
        if data.get("kind") != "spatio_temporal_affordance":
            raise AffordanceFormatError("not a spatio_temporal_affordance (field 'kind')")
        if data.get("version") != _FORMAT_VERSION:
            raise AffordanceFormatError(f"unsupported affordance version {data.get('version')!r}")
        try:
            frame = TargetFrame(data["frame"])
            task = str(data["task"])
        except (KeyError, ValueError) as exc:
            raise AffordanceFormatError(f"malformed affordance: {exc!r}") from exc
        signature = Signature.from_dict(data.get("signature") or {})
        desc = data.get("descriptors")
        return cls(
            task,
            frame,
            signature,
            None if desc is None else Descriptors.from_dict(desc),
            tuple(Signature.from_dict(s) for s in data.get("signatures_t") or ()),
            dict(data.get("meta") or {}),
        )


def _json_safe(value: Any) -> Any:
    if isinstance(value, Mapping):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def fit_time_dependent(
    task: str,
    frame: TargetFrame,
    datasets: Sequence[np.ndarray],
    features: Sequence[np.ndarray],
    *,
    feature_names: Sequence[str],
    n_components: int = 2,
    random_state: int = 0,
    reg_covar: float = DEFAULT_REG_COVAR,
    alpha: float = 1.0,
    prior: np.ndarray | None = None,
) -> SpatioTemporalAffordance:
    """The two-step learning of 5.1.2: θ_t per D_t by Eq. 5.3, then λ by ridge regression.

    ``datasets[t]`` holds the ``(M_t, D)`` pose features of D_t and ``features[t]`` the
    descriptor features of the same states. ``prior`` (D_I1, 5.1.3) is aggregated to every
    D_t and to the union used for the time-invariant θ (Eq. 5.4), which also serves as the
    reference the component order of each θ_t is aligned to.
    """
    if len(datasets) != len(features) or not datasets:
        raise AffordanceValueError("need one feature array per dataset D_t, and at least one")
    with single_threaded():
        return _fit_time_dependent(
            task, frame, datasets, features, feature_names, n_components, random_state,
            reg_covar, alpha, prior,
        )


def _fit_time_dependent(
    task: str,
    frame: TargetFrame,
    datasets: Sequence[np.ndarray],
    features: Sequence[np.ndarray],
    feature_names: Sequence[str],
    n_components: int,
    random_state: int,
    reg_covar: float,
    alpha: float,
    prior: np.ndarray | None,
) -> SpatioTemporalAffordance:
    union = aggregate(np.vstack([np.asarray(d, dtype=float) for d in datasets]), prior)
    reference = fit_signature(
        union, n_components, random_state=random_state, reg_covar=reg_covar, single_thread=False
    )
    thetas: list[Signature] = []
    feats: list[np.ndarray] = []
    for data, feat in zip(datasets, features, strict=True):
        theta = fit_signature(
            aggregate(data, prior),
            n_components,
            random_state=random_state,
            reg_covar=reg_covar,
            single_thread=False,
        )
        if theta.n_components != reference.n_components:
            continue
        thetas.append(align_signature(theta, reference))
        feats.append(np.asarray(feat, dtype=float))
    descriptors = None
    if thetas:
        descriptors = fit_descriptors(
            thetas, feats, feature_names=feature_names, reference=reference, alpha=alpha
        )
    return SpatioTemporalAffordance(task, frame, reference, descriptors, tuple(thetas))


# --------------------------------------------------------------------------- combination φ


class Combination(enum.Enum):
    """The function φ of Fig. 5.1 combining the maps A_E^j of several tasks into A_E."""

    PRODUCT = "product"
    """Every task must be afforded: the product of the densities (joint, independent tasks)."""
    MIN = "min"
    """The least afforded task decides: the minimum of the maps, each scaled to max 1."""
    WEIGHTED_SUM = "weighted_sum"
    """A trade-off: the weighted sum of the maps, each scaled to max 1."""


def combine(
    maps: Sequence[np.ndarray],
    how: Combination = Combination.PRODUCT,
    weights: Sequence[float] | None = None,
) -> np.ndarray:
    """φ(A_E^0, ..., A_E^{α-1}) -> A_E (Fig. 5.1).

    >>> a, b = np.array([1.0, 2.0, 4.0]), np.array([4.0, 2.0, 1.0])
    >>> combine([a, b], Combination.MIN).tolist()
    [0.25, 0.5, 0.25]
    """
    if not maps:
        raise AffordanceValueError("φ needs at least one map")
    arrays = [np.asarray(m, dtype=float) for m in maps]
    if any(a.shape != arrays[0].shape for a in arrays):
        raise AffordanceValueError("all maps must have the same shape")
    if how is Combination.PRODUCT:
        return np.prod(np.stack(arrays), axis=0)
    scaled = np.stack([a / a.max() if a.max() > 0 else a for a in arrays])
    if how is Combination.MIN:
        return scaled.min(axis=0)
    w = np.ones(len(arrays)) if weights is None else np.asarray(weights, dtype=float)
    if w.shape != (len(arrays),):
        raise AffordanceValueError("need one weight per map")
    return np.tensordot(w, scaled, axes=1)


@dataclass(frozen=True)
class CombinedAffordance:
    """f_{E,T} for several tasks: each task's STA evaluated, then combined by φ (Fig. 5.1)."""

    models: tuple[SpatioTemporalAffordance, ...]
    how: Combination = Combination.PRODUCT
    weights: tuple[float, ...] | None = None

    def map(self, states: Sequence[AffordanceState], grid: Grid) -> np.ndarray:
        """A_E over ``grid``; ``states[j]`` is the state for ``models[j]`` (its own target)."""
        if len(states) != len(self.models):
            raise AffordanceValueError("need one state per model")
        return combine(
            [m.map(s, grid) for m, s in zip(self.models, states, strict=True)], self.how, self.weights
        )
