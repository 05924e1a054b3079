"""Per-action Gaussian mixtures: the classifier policy and the STA of each action (ch. 7).

Thesis 7.3.2: "the affordance function is implemented through Gaussian Mixture Models
(GMMs) and the policy is learned through GMM classification". Both are the same object
here, :class:`ActionMixtures`: one mixture θ_j per action ``a_j`` fitted by maximum
likelihood on the states where ``a_j`` was chosen (Eq. 7.4 = Eq. 5.4, fitted with
:func:`sim2d.affordance.sta.fit_signature`, i.e. scikit-learn's ``GaussianMixture``).

- as the **STA function** ``f_{E,a_j}(s, θ_j)`` (:meth:`ActionMixtures.affordances`): the
  mixture density of action ``a_j`` at ``s``;
- as the **classifier policy** π (:meth:`ActionMixtures.predict`): the argmax of the class
  posterior ``p(a_j | s) ∝ p(a_j) f_{E,a_j}(s)`` with ``p(a_j)`` the label frequency in D.

Features are standardised with the mean and standard deviation of the training set first,
so one covariance regularisation ``reg_covar`` suits every dimension (binary bits included).
The standardisation is shared by all actions, so ratios of densities -- what the legality
rule of Eq. 7.3 compares -- do not depend on it.

>>> import numpy as np
>>> x = np.array([[0.0], [0.1], [0.2], [1.0], [1.1], [0.9]])
>>> pi = ActionMixtures.fit(x, np.array([0, 0, 0, 1, 1, 1]), n_actions=3)
>>> pi.predict(np.array([[0.05], [1.05]])).tolist(), pi.fitted_actions
([0, 1], (0, 1))
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from sim2d.affordance.sta import Signature, fit_signature, single_threaded

from .errors import PolicyValueError

__all__ = ["ActionMixtures", "DEFAULT_COMPONENTS", "DEFAULT_POLICY_REG_COVAR",
           "SAMPLES_PER_COMPONENT"]

DEFAULT_COMPONENTS = 2
"""Gaussians per action (fewer when an action has few distinct samples)."""
DEFAULT_POLICY_REG_COVAR = 0.05
"""Added to every covariance diagonal, in standardised units (keeps binary bits well posed)."""
SAMPLES_PER_COMPONENT = 10
"""At least this many distinct samples per Gaussian: no component sits on a single point."""


def _component_count(samples: np.ndarray, requested: int) -> int:
    distinct = np.unique(np.round(samples, 9), axis=0).shape[0]
    return max(1, min(int(requested), distinct // SAMPLES_PER_COMPONENT))


def _single_gaussian(samples: np.ndarray, reg_covar: float) -> Signature:
    """The maximum-likelihood Gaussian (closed form: what EM reaches for one component,
    with ``reg_covar`` on the diagonal as in scikit-learn)."""
    mu = samples.mean(axis=0)
    diff = samples - mu
    cov = diff.T @ diff / samples.shape[0] + reg_covar * np.eye(samples.shape[1])
    return Signature(np.ones(1), mu[None], cov[None])


@dataclass(frozen=True, eq=False)
class ActionMixtures:
    """One Gaussian mixture θ_j per action over standardised features.

    ``signatures[j]`` is θ_j (None for an action never labelled in the training set: its
    affordance is 0 everywhere and the classifier never predicts it), ``log_priors[j]`` the
    log label frequency, ``mean``/``scale`` the standardisation.
    """

    signatures: tuple[Signature | None, ...]
    log_priors: np.ndarray
    mean: np.ndarray
    scale: np.ndarray

    def __post_init__(self) -> None:
        # Stack every component of every action once, grouped by action: evaluation is then
        # one matrix product and two segment reductions, whatever the number of actions.
        owners, rows, offsets, consts = [], [], [], []
        for j, sig in enumerate(self.signatures):
            if sig is None:
                continue
            chol = np.linalg.cholesky(sig.covariances)
            for k in range(sig.n_components):
                inv = np.linalg.inv(chol[k])  # |inv (z - mu)|^2 is the Mahalanobis distance
                owners.append(j)
                rows.append(inv)
                offsets.append(inv @ sig.means[k])
                log_det = 2.0 * float(np.log(np.diag(chol[k])).sum())
                prior = float(sig.priors[k])
                consts.append((math.log(prior) if prior > 0 else -np.inf)
                              - 0.5 * (sig.dim * math.log(2 * math.pi) + log_det))
        owner_arr = np.asarray(owners, dtype=int)
        starts = np.flatnonzero(np.r_[True, owner_arr[1:] != owner_arr[:-1]]) if owners else (
            np.zeros(0, dtype=int))
        dim = self.mean.shape[0]
        object.__setattr__(self, "_owners", owner_arr)
        object.__setattr__(self, "_starts", starts)
        object.__setattr__(self, "_groups", owner_arr[starts] if owners else owner_arr)
        object.__setattr__(self, "_stack", np.vstack(rows) if rows else np.zeros((0, dim)))
        object.__setattr__(self, "_offsets", np.asarray(offsets, dtype=float).reshape(-1, dim))
        object.__setattr__(self, "_consts", np.asarray(consts, dtype=float))

    # ------------------------------------------------------------------ fitting
    @classmethod
    def fit(cls, features: np.ndarray, actions: np.ndarray, *, n_actions: int,
            n_components: int = DEFAULT_COMPONENTS, random_state: int = 0,
            reg_covar: float = DEFAULT_POLICY_REG_COVAR,
            standardise_with: tuple[np.ndarray, np.ndarray] | None = None) -> ActionMixtures:
        """Fit θ_j on ``{s : (s, a_j) ∈ D}`` for every action j (Eq. 7.4).

        ``standardise_with`` fixes the ``(mean, scale)`` instead of taking the data's.
        """
        x = np.asarray(features, dtype=float)
        a = np.asarray(actions, dtype=int).reshape(-1)
        if x.ndim != 2 or x.shape[0] != a.shape[0] or x.shape[0] == 0:
            raise PolicyValueError(f"need a non-empty (M, F) feature array and M labels, got "
                                   f"{x.shape} and {a.shape}")
        if np.any(a < 0) or np.any(a >= n_actions):
            raise PolicyValueError(f"action labels must lie in [0, {n_actions})")
        if standardise_with is None:
            mean = x.mean(axis=0)
            scale = x.std(axis=0)
            scale = np.where(scale > 1e-9, scale, 1.0)
        else:
            mean, scale = (np.asarray(v, dtype=float) for v in standardise_with)
        z = (x - mean) / scale
        counts = np.bincount(a, minlength=n_actions).astype(float)
        sigs: list[Signature | None] = []
        with single_threaded():
            for j in range(n_actions):
                pts = z[a == j]
                if pts.shape[0] == 0:
                    sigs.append(None)
                    continue
                count = _component_count(pts, n_components)
                if count == 1 and pts.shape[0] > 1:
                    sigs.append(_single_gaussian(pts, reg_covar))
                    continue
                sigs.append(fit_signature(
                    pts, count, random_state=random_state, reg_covar=reg_covar,
                    fallback_std=[1.0] * z.shape[1], single_thread=False))
        with np.errstate(divide="ignore"):
            log_priors = np.log(counts / counts.sum())
        return cls(tuple(sigs), log_priors, mean, scale)

    # ------------------------------------------------------------------ evaluation
    @property
    def n_actions(self) -> int:
        """|A|."""
        return len(self.signatures)

    @property
    def fitted_actions(self) -> tuple[int, ...]:
        """The actions that have a mixture (were labelled at least once)."""
        return tuple(j for j, s in enumerate(self.signatures) if s is not None)

    def log_affordances(self, features: np.ndarray) -> np.ndarray:
        """``log f_{E,a_j}(s)`` for states ``(M, F)``: an ``(M, |A|)`` array (-inf unfitted)."""
        x = np.asarray(features, dtype=float)
        x = x.reshape(-1, self.mean.shape[0])
        z = (x - self.mean) / self.scale
        out = np.full((x.shape[0], self.n_actions), -np.inf)
        owners: np.ndarray = self._owners  # type: ignore[attr-defined]
        if owners.size == 0:
            return out
        dim = self.mean.shape[0]
        w = (z @ self._stack.T).reshape(x.shape[0], owners.size, dim)  # type: ignore[attr-defined]
        w -= self._offsets[None]  # type: ignore[attr-defined]
        comp = self._consts[None, :] - 0.5 * np.einsum("mki,mki->mk", w, w)  # type: ignore[attr-defined]
        starts: np.ndarray = self._starts  # type: ignore[attr-defined]
        top = np.maximum.reduceat(comp, starts, axis=1)
        safe = np.where(np.isfinite(top), top, 0.0)
        spread = np.repeat(safe, np.diff(np.r_[starts, owners.size]), axis=1)
        with np.errstate(divide="ignore"):
            out[:, self._groups] = safe + np.log(np.add.reduceat(np.exp(comp - spread), starts,  # type: ignore[attr-defined]
                                                                  axis=1))
        return out

    def affordances(self, features: np.ndarray) -> np.ndarray:
        """``f_{E,a_j}(s)`` for states ``(M, F)``, relative to the largest per state.

        The densities are divided by ``max_j f_{E,a_j}(s)`` (in log space, so no underflow):
        the legality rule of Eq. 7.3 and the bar charts of Fig. 7.10 only need ratios.
        """
        log_f = self.log_affordances(features)
        top = log_f.max(axis=1, keepdims=True)
        top = np.where(np.isfinite(top), top, 0.0)
        return np.exp(log_f - top)

    def log_posterior(self, features: np.ndarray) -> np.ndarray:
        """``log p(a_j | s)``: the class posterior of GMM classification, ``(M, |A|)``."""
        joint = self.log_affordances(features) + self.log_priors[None, :]
        top = joint.max(axis=1, keepdims=True)
        top = np.where(np.isfinite(top), top, 0.0)
        with np.errstate(divide="ignore"):
            norm = top + np.log(np.exp(joint - top).sum(axis=1, keepdims=True))
        return joint - norm

    def predict(self, features: np.ndarray) -> np.ndarray:
        """π(s) = argmax_j p(a_j | s) for states ``(M, F)`` (ties: the lowest index)."""
        return np.argmax(self.log_posterior(features), axis=1)

    def _joint(self, features: np.ndarray, allowed: Sequence[int] | None) -> np.ndarray:
        joint = self.log_affordances(np.asarray(features, dtype=float)[None])[0] + self.log_priors
        if allowed is not None:
            mask = np.full(self.n_actions, -np.inf)
            mask[np.asarray(list(allowed), dtype=int)] = 0.0
            joint = joint + mask
        return joint

    def act(self, features: np.ndarray, allowed: Sequence[int] | None = None) -> int:
        """π(s) for one state: the argmax of the class posterior among ``allowed`` (the
        state's feasible actions; default every action). An allowed set the classifier
        gives no mass (only unlabelled actions) yields its lowest action.

        >>> import numpy as np
        >>> pi = ActionMixtures.fit(np.array([[0.0], [0.1], [1.0], [1.1]]),
        ...                         np.array([0, 0, 1, 1]), n_actions=3)
        >>> pi.act(np.array([0.05])), pi.act(np.array([0.05]), allowed=[1, 2])
        (0, 1)
        """
        if allowed is None:
            return int(self.predict(np.asarray(features, dtype=float)[None])[0])
        joint = self._joint(features, allowed)
        if not np.isfinite(joint.max()):
            return int(min(allowed))
        return int(np.argmax(joint))

    def sample(self, features: np.ndarray, rng: np.random.Generator,
               allowed: Sequence[int] | None = None) -> int:
        """An action drawn from the class posterior at one state (stochastic roll-outs),
        among ``allowed`` when given (uniformly when the classifier gives them no mass)."""
        joint = self._joint(features, allowed)
        top = float(joint.max())
        if allowed is not None and not math.isfinite(top):
            options = sorted(int(a) for a in allowed)
            return options[int(rng.integers(0, len(options)))]
        cdf = np.cumsum(np.exp(joint - (top if math.isfinite(top) else 0.0)))
        return min(int(np.searchsorted(cdf, rng.random() * cdf[-1], side="right")),
                   self.n_actions - 1)

    # ------------------------------------------------------------------ plain data
    def to_dict(self) -> dict[str, Any]:
        """The mixtures as JSON-safe plain data."""
        return {
            "signatures": [None if s is None else s.to_dict() for s in self.signatures],
            "log_priors": [float(v) if np.isfinite(v) else None for v in self.log_priors],
            "mean": self.mean.tolist(),
            "scale": self.scale.tolist(),
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ActionMixtures:
        """Read back :meth:`to_dict`."""
        sigs = tuple(None if s is None else Signature.from_dict(s) for s in data["signatures"])
        priors = np.array([-np.inf if v is None else float(v) for v in data["log_priors"]])
        return cls(sigs, priors, np.array(data["mean"], dtype=float),
                   np.array(data["scale"], dtype=float))
