"""The MDP of chapter 7: a discrete action set over a simulator reached only through samples.

Thesis ch. 7, "Assumptions and Problem Formulation": the state space ``S``, a *discrete*
set of actions ``A``, a transition function known only through samples (a simulator, the
real robot, or -- chapter 8 -- a learned dynamics model), an immediate reward ``R(s)``
bounded in ``[0, 1]``, an initial-state distribution ``Δ`` and, sometimes, demonstrations
``D_0`` of a sub-optimal policy as state-action pairs.

Every learner of :mod:`sim2d.policy` (UCT, MCSDA, π-STAM) talks to an environment only
through the :class:`MDP` protocol below. The protocol is **functional**: a state is a flat
numpy array that holds everything the simulator needs to continue, and :meth:`MDP.step`
returns a new array without touching its argument, so a Monte Carlo roll-out "restores a
snapshot" simply by starting again from the array it kept. Simulators with internal state
(a pymunk world, an external physics engine) are wrapped with :class:`SnapshotMDP`, which
turns ``restore(state); apply(action); state()`` into the same pure step.

Any callable dynamics, including a learned model ``s' = g(s, a)``, becomes an MDP with
:class:`FunctionalMDP`:

>>> import numpy as np
>>> chain = FunctionalMDP(
...     actions=("left", "right"),
...     dynamics=lambda s, a: np.clip(s + (1.0 if a == 1 else -1.0), 0.0, 4.0),
...     reward_fn=lambda s: float(s[0]) / 4.0,
...     initial=lambda rng: np.array([float(rng.integers(0, 5))]),
... )
>>> s = np.array([2.0])
>>> chain.step(s, 1), chain.reward(chain.step(s, 1)), s
(array([3.]), 0.75, array([2.]))
>>> check_mdp(chain, seed=0)  # raises MDPError when the contract is broken
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from .errors import MDPError

__all__ = [
    "MDP",
    "Simulator",
    "FunctionalMDP",
    "SnapshotMDP",
    "Demonstrations",
    "all_actions",
    "features_of",
    "feasible_actions",
    "is_terminal",
    "check_mdp",
    "rollout",
]


@runtime_checkable
class MDP(Protocol):
    """What the learners of chapter 7 need from an environment.

    Required:

    - ``actions``: the names of the discrete actions; an action is its index in this tuple.
    - ``initial_state(rng)``: a state drawn from the initial distribution ``Δ`` with the
      given ``numpy.random.Generator`` (the only source of randomness).
    - ``step(state, action)``: the next state ``s'`` after action index ``action``. Must
      not modify ``state`` and must be deterministic for a given ``(state, action)``:
      same seed, same result whatever process runs it.
    - ``reward(state)``: the immediate reward ``R(s)`` in ``[0, 1]``.

    Optional (the helpers :func:`features_of`, :func:`feasible_actions`,
    :func:`is_terminal` supply the defaults):

    - ``features(state)``: the vector the classifier policy and the affordance models see
      (default: the state itself). A simulator may keep hidden bookkeeping in the state
      that a policy must not read (e.g. scripted players' plans).
    - ``feasible(state)``: the indices of the actions that can be executed in ``state``
      (Alg. 6 "select or sub-sample feasible actions"; default: all).
    - ``terminal(state)``: True when the episode is over (default: never).
    """

    actions: tuple[str, ...]

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """A state drawn from the initial distribution Δ."""
        ...

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """The state after executing action index ``action`` in ``state`` (pure)."""
        ...

    def reward(self, state: np.ndarray) -> float:
        """The immediate reward R(s) in [0, 1]."""
        ...


class Simulator(Protocol):
    """A stateful simulator that :class:`SnapshotMDP` turns into an :class:`MDP`.

    ``state()`` returns the full state as a flat array (a snapshot), ``restore(state)``
    puts the simulator back into it exactly, ``apply(action)`` executes one action.
    """

    actions: tuple[str, ...]

    def state(self) -> np.ndarray:
        """The current full state as a flat array (a snapshot)."""
        ...

    def restore(self, state: np.ndarray) -> None:
        """Return exactly to a state from :meth:`state`."""
        ...

    def apply(self, action: int) -> None:
        """Execute one action (the index into ``actions``)."""
        ...


def all_actions(mdp: Any) -> list[int]:
    """Every action index of ``mdp``."""
    return list(range(len(mdp.actions)))


def features_of(mdp: Any, state: np.ndarray) -> np.ndarray:
    """``mdp.features(state)`` when the MDP defines it, else the state (as floats)."""
    fn = getattr(mdp, "features", None)
    out = fn(state) if fn is not None else state
    return np.asarray(out, dtype=float).reshape(-1)


def feasible_actions(mdp: Any, state: np.ndarray) -> list[int]:
    """``mdp.feasible(state)`` when the MDP defines it, else every action."""
    fn = getattr(mdp, "feasible", None)
    if fn is None:
        return all_actions(mdp)
    acts = [int(a) for a in fn(state)]
    return acts if acts else all_actions(mdp)


def is_terminal(mdp: Any, state: np.ndarray) -> bool:
    """``mdp.terminal(state)`` when the MDP defines it, else False."""
    fn = getattr(mdp, "terminal", None)
    return bool(fn(state)) if fn is not None else False


@dataclass(frozen=True)
class FunctionalMDP:
    """An :class:`MDP` from plain callables: the way to plug in a learned dynamics model.

    ``dynamics(state, action_index) -> next_state`` (e.g. a model of chapter 8),
    ``reward_fn(state) -> float`` in [0, 1], ``initial(rng) -> state``; the optional
    ``features_fn``, ``feasible_fn`` and ``terminal_fn`` fill the optional members.
    ``step`` copies the state before calling ``dynamics`` so that a model that works in
    place cannot corrupt the searches' stored states. The callables must be picklable
    (module-level functions or objects) for the process pool of :mod:`sim2d.policy.parallel`.
    """

    actions: tuple[str, ...]
    dynamics: Callable[[np.ndarray, int], np.ndarray]
    reward_fn: Callable[[np.ndarray], float]
    initial: Callable[[np.random.Generator], np.ndarray]
    features_fn: Callable[[np.ndarray], np.ndarray] | None = None
    feasible_fn: Callable[[np.ndarray], Sequence[int]] | None = None
    terminal_fn: Callable[[np.ndarray], bool] | None = None

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """A state from the initial distribution."""
        return np.asarray(self.initial(rng), dtype=float).reshape(-1)

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """``dynamics`` on a copy of ``state``."""
        return np.asarray(self.dynamics(np.array(state, dtype=float), int(action)),
                          dtype=float).reshape(-1)

    def reward(self, state: np.ndarray) -> float:
        """``reward_fn(state)``."""
        return float(self.reward_fn(state))

    def features(self, state: np.ndarray) -> np.ndarray:
        """``features_fn(state)`` or the state."""
        return np.asarray(state if self.features_fn is None else self.features_fn(state),
                          dtype=float).reshape(-1)

    def feasible(self, state: np.ndarray) -> list[int]:
        """``feasible_fn(state)`` or every action."""
        if self.feasible_fn is None:
            return list(range(len(self.actions)))
        return [int(a) for a in self.feasible_fn(state)]

    def terminal(self, state: np.ndarray) -> bool:
        """``terminal_fn(state)`` or False."""
        return False if self.terminal_fn is None else bool(self.terminal_fn(state))


@dataclass
class SnapshotMDP:
    """An :class:`MDP` over a stateful :class:`Simulator` through snapshot/restore.

    ``step(s, a)`` restores ``s``, applies ``a`` and reads the new snapshot, so the
    simulator's own state between calls does not matter. ``reward_fn`` and ``initial`` are
    as in :class:`FunctionalMDP`; ``initial`` may use the simulator (it receives the rng).
    """

    simulator: Simulator
    reward_fn: Callable[[np.ndarray], float]
    initial: Callable[[np.random.Generator], np.ndarray]
    actions: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        self.actions = tuple(self.simulator.actions)

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """A state from the initial distribution."""
        return np.asarray(self.initial(rng), dtype=float).reshape(-1)

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """Restore ``state``, apply ``action``, return the new snapshot."""
        self.simulator.restore(np.array(state, dtype=float))
        self.simulator.apply(int(action))
        return np.asarray(self.simulator.state(), dtype=float).reshape(-1)

    def reward(self, state: np.ndarray) -> float:
        """``reward_fn(state)``."""
        return float(self.reward_fn(state))


@dataclass(frozen=True)
class Demonstrations:
    """A dataset D of state-action pairs: ``features`` ``(M, F)`` and ``actions`` ``(M,)``.

    The states are stored as the MDP's :func:`features_of` vectors (what a policy sees).
    """

    features: np.ndarray
    actions: np.ndarray

    def __post_init__(self) -> None:
        f = np.asarray(self.features, dtype=float)
        a = np.asarray(self.actions, dtype=int).reshape(-1)
        if f.ndim != 2 or f.shape[0] != a.shape[0]:
            raise MDPError(f"demonstrations need (M, F) features and M actions, got "
                           f"{f.shape} and {a.shape}")
        object.__setattr__(self, "features", f)
        object.__setattr__(self, "actions", a)

    def __len__(self) -> int:
        return int(self.actions.shape[0])

    @classmethod
    def empty(cls, dim: int) -> Demonstrations:
        """No pairs, features of dimension ``dim``."""
        return cls(np.zeros((0, dim)), np.zeros(0, dtype=int))

    def extend(self, features: np.ndarray, actions: Sequence[int]) -> Demonstrations:
        """D ∪ D_new (plain aggregation, Alg. 6)."""
        f = np.asarray(features, dtype=float).reshape(-1, self.features.shape[1])
        return Demonstrations(np.vstack([self.features, f]),
                              np.concatenate([self.actions, np.asarray(actions, dtype=int)]))

    def relabel(self, features: np.ndarray, actions: Sequence[int],
                decimals: int = 9) -> Demonstrations:
        """D ∪ D_new where earlier pairs of the same states are removed (Alg. 7, step 3).

        "Previously seen states are removed from the original dataset to avoid duplicates
        with different action labels and to allow information revision." States are the
        same when their features agree to ``decimals`` places (robust to last-bit noise).
        """
        f = np.asarray(features, dtype=float).reshape(-1, self.features.shape[1])
        new_keys = {tuple(row) for row in np.round(f, decimals)}
        keep = [tuple(row) not in new_keys for row in np.round(self.features, decimals)]
        mask = np.asarray(keep, dtype=bool)
        base = Demonstrations(self.features[mask] if len(self) else self.features,
                              self.actions[mask] if len(self) else self.actions)
        # within D_new the last label of a state wins too
        order: dict[tuple[float, ...], tuple[np.ndarray, int]] = {}
        for row, key, a in zip(f, np.round(f, decimals), actions, strict=True):
            order[tuple(key)] = (row, int(a))
        rows = [v[0] for v in order.values()]
        acts = [v[1] for v in order.values()]
        if not rows:
            return base
        return base.extend(np.array(rows), acts)


def rollout(mdp: Any, state: np.ndarray, policy: Callable[[np.ndarray], int],
            steps: int) -> tuple[list[np.ndarray], list[int], list[float]]:
    """Run ``policy`` for ``steps`` steps from ``state`` (stopping at a terminal state).

    Returns the visited states (``s_0`` first), the actions and the rewards ``R(s_1..)``.
    """
    states, actions, rewards = [np.asarray(state, dtype=float)], [], []
    s = states[0]
    for _ in range(steps):
        if is_terminal(mdp, s):
            break
        a = int(policy(s))
        s = mdp.step(s, a)
        states.append(s)
        actions.append(a)
        rewards.append(float(mdp.reward(s)))
    return states, actions, rewards


def check_mdp(mdp: Any, *, seed: int = 0, samples: int = 5, steps: int = 5) -> None:
    """Check the :class:`MDP` contract on a few random transitions; raise :class:`MDPError`.

    Checks: actions are named; ``initial_state`` gives finite flat arrays and is
    reproducible for a seed; ``step`` is pure (does not modify its argument) and
    deterministic; rewards lie in [0, 1]; feasible actions are valid indices.
    """
    if not getattr(mdp, "actions", None):
        raise MDPError("an MDP needs a non-empty tuple of action names")
    n = len(mdp.actions)
    a_state = mdp.initial_state(np.random.default_rng(seed))
    b_state = mdp.initial_state(np.random.default_rng(seed))
    if not np.array_equal(a_state, b_state):
        raise MDPError("initial_state is not reproducible for a seed")
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        s = np.asarray(mdp.initial_state(rng))
        if s.ndim != 1 or not np.all(np.isfinite(s)):
            raise MDPError(f"states must be finite flat arrays, got shape {s.shape}")
        for _ in range(steps):
            acts = feasible_actions(mdp, s)
            if any(a < 0 or a >= n for a in acts):
                raise MDPError(f"feasible actions out of range: {acts}")
            a = int(acts[int(rng.integers(0, len(acts)))])
            before = s.copy()
            s1 = mdp.step(s, a)
            s2 = mdp.step(s, a)
            if not np.array_equal(s, before):
                raise MDPError("step modified the state it was given")
            if not np.array_equal(s1, s2):
                raise MDPError(f"step is not deterministic for action {mdp.actions[a]!r}")
            r = float(mdp.reward(s1))
            if not 0.0 <= r <= 1.0:
                raise MDPError(f"reward {r} outside [0, 1]")
            features_of(mdp, s1)
            s = s1
            if is_terminal(mdp, s):
                break
