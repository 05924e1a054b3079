"""A learned dynamics model as the roll-out simulator of chapter 7 (thesis 8, 8.4).

The chapter's purpose: "by using these improved models we can forward-simulate the
dynamics of a system. Hence, we can directly use the learned models for generating
situated behaviors within algorithms like MCSDA and pi-STAM." :class:`LearnedModelMDP`
is the MDP protocol of :mod:`sim2d.policy.mdp` (``actions``, ``initial_state(rng)``, a
pure ``step(state, action)``, ``reward(state)`` in [0, 1]) over a
:class:`~sim2d.dynamics.models.DeltaModel`: a discretised action set (one control vector
per action), the model's one-step prediction (Eq. 8.2) as the transition, and the
reward ``exp(-(s - s*)' W (s - s*))`` of the quadratic cost's state term.

The protocol is matched structurally, so this module does not import :mod:`sim2d.policy`.

>>> import numpy as np
>>> from sim2d.dynamics.models import fit_model
>>> x = np.random.default_rng(0).normal(size=(50, 2))
>>> model = fit_model(x, 0.1 * x[:, 1:], learner="ridge", state_dim=1, alpha=1e-9)
>>> mdp = LearnedModelMDP(model, controls=((-1.0,), (1.0,)), action_names=("left", "right"),
...                       goal=np.zeros(1), weights=np.ones(1), starts=np.array([[2.0]]))
>>> s = mdp.initial_state(np.random.default_rng(0))
>>> mdp.step(s, 0), round(mdp.reward(mdp.step(s, 0)), 4)
(array([1.9]), 0.0271)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import DynamicsOptionError
from .models import ROLLOUT_BOUND, DeltaModel

__all__ = ["LearnedModelMDP"]


@dataclass(frozen=True)
class LearnedModelMDP:
    """The MDP of chapter 7 whose transitions are a learned model's predictions.

    ``controls[a]`` is the control of action ``a`` (named ``action_names[a]``); ``goal``
    and ``weights`` (the diagonal of the reward's quadratic form) define ``R(s)``;
    ``starts`` are the initial states ``initial_state`` draws from; a state beyond
    ``bound`` in some component is terminal (the model has left the data far behind).
    """

    model: DeltaModel
    controls: tuple[tuple[float, ...], ...]
    action_names: tuple[str, ...]
    goal: np.ndarray
    weights: np.ndarray
    starts: np.ndarray
    bound: float = 1e3

    def __post_init__(self) -> None:
        if len(self.controls) != len(self.action_names) or not self.controls:
            raise DynamicsOptionError("one name per discretised control, at least one")
        m = self.model.input_dim - self.model.state_dim - 2 * len(self.model.angles)
        if any(len(c) != m for c in self.controls):
            raise DynamicsOptionError(f"every control needs {m} components")
        if np.ndim(self.starts) != 2 or np.shape(self.starts)[1] != self.model.state_dim:
            raise DynamicsOptionError(f"starts must be (K, {self.model.state_dim})")

    @property
    def actions(self) -> tuple[str, ...]:
        """The names of the discrete actions."""
        return self.action_names

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """One of ``starts``, drawn uniformly."""
        return np.array(self.starts[int(rng.integers(0, len(self.starts)))], dtype=float)

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """``s + T(s, u_a)`` (Eq. 8.2); the argument is not modified."""
        u = np.asarray(self.controls[int(action)], dtype=float)
        nxt = self.model.next_state(np.array(state, dtype=float), u)
        return np.clip(np.nan_to_num(nxt, nan=ROLLOUT_BOUND), -ROLLOUT_BOUND, ROLLOUT_BOUND)

    def reward(self, state: np.ndarray) -> float:
        """``exp(-(s - s*)' W (s - s*))`` in [0, 1]."""
        d = np.asarray(state, dtype=float) - self.goal
        return float(np.exp(-min(float(d @ (self.weights * d)), 700.0)))

    def terminal(self, state: np.ndarray) -> bool:
        """True once the state left ``[-bound, bound]`` in some component."""
        return bool(np.max(np.abs(state)) > self.bound)
