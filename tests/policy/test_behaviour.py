"""A learned handover policy inside sim2d's handover and receive actions (thesis 7.3.2)."""

from __future__ import annotations

import numpy as np
import pytest

from sim2d import ActionStatus, FailureKind, World, make_action, run_action
from sim2d.policy import ActionMixtures, LearningConfig, pi_stam
from sim2d.policy.behaviour import LearnedHandover
from sim2d.policy.experiments import handover_demonstrations
from sim2d.policy.handover import ACTIONS, Handover, reaching_expert

from ..sim2d.worlds import SANDY_WORLD


class ExpertPolicy:
    """A test double with the policy interface (``act(features, allowed)``) that always reaches:
    the integration tests need a policy known to succeed (the GMM classifiers learned
    here do not always; docs/policy-learning.md)."""

    def __init__(self) -> None:
        self.mdp = Handover()

    def act(self, features: np.ndarray, allowed: object = None) -> int:
        return reaching_expert(self.mdp, np.asarray(features, dtype=float))


@pytest.fixture(scope="module")
def good_policy() -> LearnedHandover:
    return LearnedHandover(ExpertPolicy())  # type: ignore[arg-type]


@pytest.fixture(scope="module")
def idle_policy() -> LearnedHandover:
    h = Handover()
    states = np.array([h.initial_state(np.random.default_rng(k)) for k in range(30)])
    return LearnedHandover(ActionMixtures.fit(states, np.full(len(states), ACTIONS.index("B-N")),
                                              n_actions=len(ACTIONS)))


def test_a_reaching_policy_takes_the_ball_in_the_kinematic_model(good_policy) -> None:
    out = good_policy.transfer(0.5, 0.0)
    assert out.success and out.reason is None
    assert out.actions[0] == "B-F" and out.actions[-1] == "RH-C"
    assert out.seconds == pytest.approx(out.steps * good_policy.step_seconds)


def test_a_policy_learned_by_pi_stam_plugs_in() -> None:
    h = Handover()
    d0 = handover_demonstrations(h, 2, 10, seed=0)
    config = LearningConfig(iterations=1, steps=5, horizon=2, simulations_per_action=1)
    learned = LearnedHandover(pi_stam(h, d0, config).policy)
    out = learned.transfer(0.5, 5.0)
    assert 0 < out.steps <= learned.max_steps and set(out.actions) <= set(ACTIONS)
    assert out.success == (out.reason is None)


def test_receive_runs_the_learned_policy_once_the_person_attends(good_policy) -> None:
    world = World.from_dict(SANDY_WORLD, seed=3)
    world.move("sd1", held_by="daniele")
    world.set_attention("daniele", True)
    action = make_action(world, "receive", ("sd1", "daniele"), handover_policy=good_policy)
    status, t = run_action(world, action, 120.0)
    assert status is ActionStatus.SUCCEEDED, action.failure_reason
    assert world.holds("holding(robot, sd1)")


def test_a_policy_that_never_reaches_fails_the_action_cleanly(idle_policy) -> None:
    world = World.from_dict(SANDY_WORLD, seed=3)
    world.move("sd1", held_by="daniele")
    world.set_attention("daniele", True)
    action = make_action(world, "receive", ("sd1", "daniele"), handover_policy=idle_policy)
    status, _ = run_action(world, action, 120.0)
    assert status is ActionStatus.FAILED and action.failure is FailureKind.TRANSFER_FAILED
    assert "did not take the object" in action.failure_reason
    assert world.holds("held_by(sd1, daniele)")  # nothing changed hands


def test_without_the_option_the_geometric_behaviour_is_kept() -> None:
    world = World.from_dict(SANDY_WORLD, seed=3)
    world.move("sd1", held_by="daniele")
    world.set_attention("daniele", True)
    action = make_action(world, "receive", ("sd1", "daniele"))
    status, _ = run_action(world, action, 120.0)
    assert status is ActionStatus.SUCCEEDED and world.holds("holding(robot, sd1)")


def test_a_saved_policy_loads_and_behaves_the_same(tmp_path) -> None:
    h = Handover()
    d0 = handover_demonstrations(h, 3, 25, seed=1)
    policy = LearnedHandover(ActionMixtures.fit(d0.features, d0.actions, n_actions=len(ACTIONS)))
    path = policy.save(tmp_path / "handover_policy.json")
    loaded = LearnedHandover.load(path)
    assert loaded.transfer(0.55, 10.0) == policy.transfer(0.55, 10.0)
    (tmp_path / "bad.json").write_text("{\"kind\": \"other\"}")
    with pytest.raises(ValueError, match="not a Sandy handover policy"):
        LearnedHandover.load(tmp_path / "bad.json")
