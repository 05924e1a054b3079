"""The RoboCup defender domain of thesis 7.3.1: one defender against scripted attacks.

A simplified Standard Platform League field (9 × 6 m, our goal at ``x = -4.5``, 1.5 m wide).
The learner is the defender; the state it sees is ``(p_r, p_b, v_b)`` -- its position, the
ball's position and velocity (:meth:`Defender.features`) -- and its actions are stand,
move_up (forward, towards the opponents), move_down, move_left, move_right. The ball rolls
with friction; the other players are scripted: an attacker dribbles the ball towards our
goal and shoots from close, aiming at a point of the goal drawn with the attack (the other
players of the 5-vs-5 game only start attacks and are not simulated). An attack ends with
an interception (the defender reaches the ball), a goal, or the ball leaving the field.
The simulator's full state adds the attacker's position, its aim and the outcome to the
features, so a state array is a complete snapshot.

The reward is Eq. 7.7: ``(MAX_FIELD_DISTANCE - |p_r - p_b|) / MAX_FIELD_DISTANCE`` with
the field diagonal as the maximum distance.

>>> d = Defender()
>>> s = d.initial_state(np.random.default_rng(0))
>>> d.features(s).shape, round(d.reward(s), 3) == round(1 - d.distance(s) / DIAGONAL, 3)
((6,), True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = [
    "ACTIONS",
    "STATE_NAMES",
    "FIELD",
    "DIAGONAL",
    "Outcome",
    "Defender",
    "fixed_defender",
    "FixedDefender",
]

ACTIONS: tuple[str, ...] = ("stand", "move_up", "move_down", "move_left", "move_right")
"""The defender's actions (7.3.1); up is towards the opponents' goal (+x)."""

STATE_NAMES: tuple[str, ...] = ("robot_x", "robot_y", "ball_x", "ball_y", "ball_vx", "ball_vy",
                                "attacker_x", "attacker_y", "aim_y", "outcome")
"""The simulator's state; the first six are the learner's features (p_r, p_b, v_b)."""

FIELD = (9.0, 6.0)
"""Field length and width (m)."""
GOAL_HALF_WIDTH = 0.75
DIAGONAL = math.hypot(*FIELD)
"""MAX_FIELD_DISTANCE of Eq. 7.7."""
DT = 0.5
"""Seconds per step."""
ROBOT_SPEED = 0.25
"""The defender's walking speed (m/s)."""
ATTACKER_SPEED = 0.2
FRICTION = 0.75
"""Ball velocity factor per step."""
DRIBBLE_SPEED, SHOT_SPEED, SHOT_RANGE = 0.5, 1.8, 2.5
"""Kick speeds (m/s) and the distance to the goal from which the attacker shoots (m)."""
REACH = 0.25
"""A player within this of the ball reaches it (m)."""

RX, RY, BX, BY, VX, VY, AX, AY, AIM, OUTCOME = range(10)
_MOVES = ((0.0, 0.0), (1.0, 0.0), (-1.0, 0.0), (0.0, 1.0), (0.0, -1.0))


class Outcome:
    """Values of the outcome entry of a state."""

    RUNNING = 0.0
    """The attack goes on."""
    INTERCEPTED = 1.0
    """The defender reached the ball."""
    GOAL = 2.0
    """The ball entered our goal."""
    OUT = 3.0
    """The ball left the field elsewhere."""


@dataclass(frozen=True)
class Defender:
    """The defender MDP (see the module docstring)."""

    actions: tuple[str, ...] = ACTIONS

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """An attack starts: the ball in midfield with the attacker behind it."""
        s = np.zeros(len(STATE_NAMES))
        s[BX], s[BY] = rng.uniform(-1.0, 1.5), rng.uniform(-2.0, 2.0)
        s[AX], s[AY] = s[BX] + 0.3, s[BY]
        s[AIM] = rng.uniform(-0.6, 0.6)
        s[RX], s[RY] = rng.uniform(-4.0, -3.0), rng.uniform(-1.0, 1.0)
        return s

    def features(self, state: np.ndarray) -> np.ndarray:
        """(p_r, p_b, v_b): what the learner sees."""
        return np.asarray(state[:6], dtype=float)

    def terminal(self, state: np.ndarray) -> bool:
        """The attack is over."""
        return bool(state[OUTCOME] != Outcome.RUNNING)

    def distance(self, state: np.ndarray) -> float:
        """|p_r - p_b| (m)."""
        return float(math.hypot(state[RX] - state[BX], state[RY] - state[BY]))

    def reward(self, state: np.ndarray) -> float:
        """Eq. 7.7."""
        return float((DIAGONAL - self.distance(state)) / DIAGONAL)

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """Half a second of play: the defender moves, the attacker acts, the ball rolls."""
        s = np.array(state, dtype=float)
        if s[OUTCOME] != Outcome.RUNNING:
            return s
        mx, my = _MOVES[int(action)]
        half_x, half_y = FIELD[0] / 2, FIELD[1] / 2
        s[RX] = min(max(s[RX] + mx * ROBOT_SPEED * DT, -half_x), half_x)
        s[RY] = min(max(s[RY] + my * ROBOT_SPEED * DT, -half_y), half_y)
        if self.distance(s) <= REACH:
            s[VX] = s[VY] = 0.0
            s[OUTCOME] = Outcome.INTERCEPTED
            return s
        # the attacker: kick when at the ball, else run to it
        dax, day = s[BX] - s[AX], s[BY] - s[AY]
        if math.hypot(dax, day) <= REACH:
            gx, gy = -half_x - s[BX], s[AIM] - s[BY]
            to_goal = math.hypot(gx, gy)
            speed = SHOT_SPEED if to_goal <= SHOT_RANGE else DRIBBLE_SPEED
            s[VX], s[VY] = speed * gx / to_goal, speed * gy / to_goal
        else:
            d = math.hypot(dax, day)
            step = min(d, ATTACKER_SPEED * DT)
            s[AX] += step * dax / d
            s[AY] += step * day / d
        # the ball rolls; crossing the goal line decides the attack
        s[BX] += s[VX] * DT
        s[BY] += s[VY] * DT
        s[VX] *= FRICTION
        s[VY] *= FRICTION
        if self.distance(s) <= REACH:
            s[VX] = s[VY] = 0.0
            s[OUTCOME] = Outcome.INTERCEPTED
        elif s[BX] <= -half_x:
            s[OUTCOME] = Outcome.GOAL if abs(s[BY]) <= GOAL_HALF_WIDTH else Outcome.OUT
        elif abs(s[BY]) >= half_y or s[BX] >= half_x:
            s[OUTCOME] = Outcome.OUT
        return s


def fixed_defender(state: np.ndarray) -> int:
    """The fixed-policy defender (the opponents' one, source of D_0 and the baseline).

    It guards the goal: stands 0.6 m in front of the goal line, level with half the ball's
    lateral offset (within the goal), moving along the larger error first.
    """
    tx = -FIELD[0] / 2 + 0.6
    ty = min(max(0.5 * state[BY], -GOAL_HALF_WIDTH), GOAL_HALF_WIDTH)
    ex, ey = tx - state[RX], ty - state[RY]
    if max(abs(ex), abs(ey)) < 0.5 * ROBOT_SPEED * DT:
        return 0
    if abs(ex) >= abs(ey):
        return 1 if ex > 0 else 2
    return 3 if ey > 0 else 4


class FixedDefender:
    """:func:`fixed_defender` as a picklable policy object."""

    def __call__(self, state: np.ndarray) -> int:
        """The fixed policy's action."""
        return fixed_defender(state)
