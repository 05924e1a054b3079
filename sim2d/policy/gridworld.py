"""A small grid world with a known optimal policy: the toy MDP of the policy tests.

An ``n × n`` grid, the goal in the top-right corner ``(n-1, n-1)``, actions stay / up /
down / left / right (one cell, clipped at the walls), reward
``R(s) = 1 - manhattan(s, goal) / (2 (n - 1))`` in [0, 1]. Every optimal action moves
toward the goal (up or right while not there, stay at the goal), so tests know the answer.

>>> g = GridWorld(5)
>>> s = g.step(g.step(np.array([0.0, 0.0]), 1), 4)
>>> s.tolist(), g.reward(s), g.optimal_actions(s)
([1.0, 1.0], 0.25, [1, 4])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["GridWorld"]

_MOVES = np.array([[0, 0], [0, 1], [0, -1], [-1, 0], [1, 0]], dtype=float)


@dataclass(frozen=True)
class GridWorld:
    """The toy grid MDP (see the module docstring); a state is ``(x, y)`` as floats."""

    size: int = 5
    actions: tuple[str, ...] = ("stay", "up", "down", "left", "right")

    @property
    def goal(self) -> np.ndarray:
        """The goal cell (top right)."""
        return np.array([self.size - 1, self.size - 1], dtype=float)

    def initial_state(self, rng: np.random.Generator) -> np.ndarray:
        """A uniformly random cell in the left half of the grid (far from the goal)."""
        return np.array([float(rng.integers(0, max(1, self.size // 2))),
                         float(rng.integers(0, self.size))])

    def step(self, state: np.ndarray, action: int) -> np.ndarray:
        """Move one cell (clipped at the walls)."""
        return np.clip(np.asarray(state, dtype=float) + _MOVES[int(action)], 0, self.size - 1)

    def reward(self, state: np.ndarray) -> float:
        """``1 - manhattan distance to the goal / its maximum``."""
        d = float(np.abs(self.goal - np.asarray(state, dtype=float)).sum())
        return 1.0 - d / (2.0 * (self.size - 1))

    def optimal_actions(self, state: np.ndarray) -> list[int]:
        """The actions of an optimal policy in ``state``."""
        x, y = (int(v) for v in state)
        acts = []
        if y < self.size - 1:
            acts.append(1)
        if x < self.size - 1:
            acts.append(4)
        return acts or [0]
