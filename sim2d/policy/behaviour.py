"""A policy learned by π-STAM as a situated behaviour of the robot (thesis 7.2.3, Remark 7.1).

:class:`LearnedHandover` is the transfer phase of sim2d's ``handover``/``receive``
actions when they are given ``handover_policy=`` (``sim2d.make_action(world, "receive",
(obj, person), handover_policy=policy)``): once the robot stands in front of the
attending person, the learned policy drives the arm, head and hands of the kinematic
handover model (:mod:`sim2d.policy.handover`) from the robot's pose relative to the person
until it holds the ball, and the action takes as long as those steps. Without the option
the actions keep their geometric behaviour (a fixed transfer time).

>>> from sim2d.policy.handover import Handover, demonstrator
>>> import numpy as np
>>> from sim2d.policy.experiments import handover_demonstrations
>>> d0 = handover_demonstrations(Handover(), 2, 10, seed=0)
>>> policy = LearnedHandover(ActionMixtures.fit(d0.features, d0.actions, n_actions=27))
>>> out = policy.transfer(0.5, 0.0)
>>> out.steps <= policy.max_steps and out.seconds == out.steps * policy.step_seconds
True
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .classifier import ActionMixtures
from .errors import PolicyValueError
from .handover import ACTIONS, Handover
from .mdp import feasible_actions, features_of, is_terminal

__all__ = ["TransferOutcome", "LearnedHandover"]


@dataclass(frozen=True)
class TransferOutcome:
    """How a learned transfer went."""

    success: bool
    """The hand closed on the ball."""
    steps: int
    seconds: float
    actions: tuple[str, ...]
    reason: str | None = None
    """Why it failed, as a sentence."""


@dataclass(frozen=True)
class LearnedHandover:
    """A handover policy learned by π-STAM (or MCSDA), runnable inside a situated action.

    ``policy`` is an :class:`ActionMixtures` (or any object with ``act(features) -> int``;
    :meth:`save` needs the former).

    ``start_distance`` is the range of distances the policy was trained from (the initial
    distribution of 7.3.2): the kinematic model starts at the robot's distance clipped into
    it, with the person at the robot's bearing. ``step_seconds`` is the duration of one
    action of the model.
    """

    policy: ActionMixtures
    max_steps: int = 40
    step_seconds: float = 0.25
    start_distance: tuple[float, float] = (0.45, 0.60)
    mdp: Handover = field(default_factory=Handover)

    def transfer(self, distance: float, bearing_deg: float, attention: bool = True
                 ) -> TransferOutcome:
        """Run the policy from the robot ``distance`` m from the person, who is at
        ``bearing_deg`` relative to the robot's heading; stop when it holds the ball."""
        d = min(max(float(distance), self.start_distance[0]), self.start_distance[1])
        state = self.mdp.state_at(-d, 0.0, yaw=-math.radians(float(bearing_deg)),
                                  attention=attention)
        names: list[str] = []
        for _ in range(self.max_steps):
            if is_terminal(self.mdp, state):
                break
            a = self.policy.act(features_of(self.mdp, state),
                                allowed=feasible_actions(self.mdp, state))
            names.append(ACTIONS[a])
            state = self.mdp.step(state, a)
        ok = is_terminal(self.mdp, state)
        reason = None if ok else (
            f"the learned handover policy did not take the object in {self.max_steps} steps "
            f"(the nearer hand ended {self.mdp.hand_distance(state):.2f} m from it)")
        return TransferOutcome(ok, len(names), len(names) * self.step_seconds, tuple(names),
                               reason)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (the policy's mixtures and the run parameters)."""
        return {"kind": "sandy-handover-policy", "version": 1,
                "policy": self.policy.to_dict(), "max_steps": self.max_steps,
                "step_seconds": self.step_seconds, "start_distance": list(self.start_distance)}

    def save(self, path: str | Path) -> Path:
        """Write the policy as JSON."""
        p = Path(path)
        p.write_text(json.dumps(self.to_dict()) + "\n")
        return p

    @classmethod
    def load(cls, path: str | Path) -> LearnedHandover:
        """Read a policy written by :meth:`save`; :class:`PolicyValueError` when malformed."""
        try:
            data = json.loads(Path(path).read_text())
            if data.get("kind") != "sandy-handover-policy":
                raise PolicyValueError(f"{path}: not a Sandy handover policy")
            return cls(ActionMixtures.from_dict(data["policy"]), int(data["max_steps"]),
                       float(data["step_seconds"]),
                       (float(data["start_distance"][0]), float(data["start_distance"][1])))
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            if isinstance(exc, PolicyValueError):
                raise
            raise PolicyValueError(f"{path}: malformed handover policy ({exc})") from exc
