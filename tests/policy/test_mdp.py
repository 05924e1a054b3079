"""The MDP protocol of chapter 7: adapters, the contract checker, datasets."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import numpy as np
import pytest

import sim2d.policy
from sim2d.policy import Demonstrations, FunctionalMDP, MDPError, SnapshotMDP, check_mdp
from sim2d.policy.gridworld import GridWorld
from sim2d.policy.mdp import MDP, rollout

MODULES = sorted(m.name for m in pkgutil.walk_packages(sim2d.policy.__path__, "sim2d.policy."))


@pytest.mark.parametrize("name", ["sim2d.policy", *MODULES])
def test_docstring_examples_run(name: str) -> None:
    result = doctest.testmod(importlib.import_module(name))
    assert result.failed == 0


class Counter:
    """A stateful simulator: a position on a line that actions move."""

    actions = ("back", "forward")

    def __init__(self) -> None:
        self.x = 0.0

    def state(self) -> np.ndarray:
        return np.array([self.x])

    def restore(self, state: np.ndarray) -> None:
        self.x = float(state[0])

    def apply(self, action: int) -> None:
        self.x += 1.0 if action == 1 else -1.0


def test_snapshot_mdp_is_a_pure_step_over_a_stateful_simulator() -> None:
    sim = Counter()
    mdp = SnapshotMDP(sim, reward_fn=lambda s: 1 / (1 + abs(float(s[0]))),
                      initial=lambda rng: np.array([float(rng.integers(0, 3))]))
    assert isinstance(mdp, MDP)
    s = np.array([2.0])
    sim.x = 40.0  # whatever the simulator holds between calls
    assert mdp.step(s, 1).tolist() == [3.0] and mdp.step(s, 0).tolist() == [1.0]
    assert s.tolist() == [2.0]
    check_mdp(mdp)


def test_a_learned_model_plugs_in_as_a_functional_mdp() -> None:
    weights = np.array([[1.0, 0.5]])  # s' = s + 0.5 a - 0.25 (a "learned" linear model)

    def model(s: np.ndarray, a: int) -> np.ndarray:
        return np.clip(weights @ np.array([s[0], a]) - 0.25, 0.0, 10.0)

    mdp = FunctionalMDP(("idle", "push"), model, lambda s: float(s[0]) / 10.0,
                        lambda rng: np.array([rng.uniform(0, 1)]))
    check_mdp(mdp)
    states, actions, rewards = rollout(mdp, np.array([1.0]), lambda s: 1, 4)
    assert [round(float(s[0]), 6) for s in states] == [1.0, 1.25, 1.5, 1.75, 2.0]
    assert actions == [1] * 4 and rewards[-1] == pytest.approx(0.2)


def test_check_mdp_rejects_a_step_that_modifies_its_state() -> None:
    def in_place(s: np.ndarray, a: int) -> np.ndarray:
        s += 1.0
        return s

    class Bad:
        actions = ("a",)

        def initial_state(self, rng):
            return np.zeros(1)

        step = staticmethod(in_place)

        def reward(self, s):
            return 0.5

    with pytest.raises(MDPError, match="modified"):
        check_mdp(Bad())
    # FunctionalMDP copies the state first, so the same model is safe there
    check_mdp(FunctionalMDP(("a",), in_place, lambda s: 0.5, lambda rng: np.zeros(1)))


def test_check_mdp_rejects_rewards_outside_the_unit_interval() -> None:
    mdp = FunctionalMDP(("a",), lambda s, a: s + 1, lambda s: float(s[0]),
                        lambda rng: np.zeros(1))
    with pytest.raises(MDPError, match="outside"):
        check_mdp(mdp)


def test_check_mdp_accepts_the_grid_world() -> None:
    check_mdp(GridWorld(4), samples=10)


def test_relabelling_replaces_the_labels_of_seen_states() -> None:
    d = Demonstrations(np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]), np.array([0, 0, 0]))
    out = d.relabel(np.array([[1.0, 0.0], [3.0, 0.0], [3.0, 0.0]]), [2, 1, 4])
    pairs = sorted(zip(out.features[:, 0].tolist(), out.actions.tolist(), strict=True))
    assert pairs == [(0.0, 0), (1.0, 2), (2.0, 0), (3.0, 4)]
    assert len(d.extend(np.array([[1.0, 0.0]]), [3])) == 4  # plain aggregation keeps both
