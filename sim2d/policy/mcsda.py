"""Monte Carlo Search with Data Aggregation, MCSDA (thesis 7.1, Alg. 6).

Train a classifier π_0 on D_0; at every iteration execute π_{i-1} for T steps, estimate
Q(s_t, a) for every feasible action with K Monte Carlo roll-outs of horizon H
(:func:`~sim2d.policy.uct.rollout_estimate`: the first action is ``a``, the rest follow
π_{i-1} sampled from its posterior), label ``a_t = argmax_a Q(s_t, a)``, aggregate
``D ← D ∪ {(s_t, a_t)}`` and retrain π_i on D.

>>> from sim2d.policy.gridworld import GridWorld
>>> from sim2d.policy.mdp import Demonstrations
>>> grid = GridWorld(4)
>>> d0 = Demonstrations(np.array([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]]), np.array([0, 0, 0]))
>>> result = mcsda(grid, d0, LearningConfig(iterations=2, steps=4, horizon=2,
...                                          simulations_per_action=1))
>>> [r.iteration for r in result.history], len(result.dataset)
([1, 2], 11)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .classifier import ActionMixtures
from .learning import (
    IterationCallback,
    LearningConfig,
    LearningResult,
    fit_policy,
    run_iterations,
    search_items,
    search_rngs,
)
from .mdp import Demonstrations, features_of
from .parallel import SearchPool
from .uct import RolloutPolicy, SearchResult, SearchStats, rollout_estimate

__all__ = ["mcsda"]


def _search(context: tuple[Any, ActionMixtures, LearningConfig],
            item: tuple[np.ndarray, tuple[int, int, int]]) -> SearchResult:
    mdp, policy, config = context
    state, (i, e, t) = item
    rng, _ = search_rngs(config.seed, i, e, t)
    return rollout_estimate(mdp, state, horizon=config.horizon,
                            rollout=RolloutPolicy(mdp, policy, sample=config.simulations_per_action > 1), rng=rng,
                            simulations_per_action=config.simulations_per_action)


def mcsda(mdp: Any, demonstrations: Demonstrations, config: LearningConfig, *,
          pool: SearchPool | None = None,
          on_iteration: IterationCallback | None = None) -> LearningResult:
    """Run Alg. 6 on ``mdp`` from D_0 = ``demonstrations`` (features as the MDP's).

    ``pool`` runs the searches of an iteration in parallel (default: this process);
    ``on_iteration(i, result)`` is called after every iteration (checkpoints, progress).
    """
    n = len(mdp.actions)
    data = {"D": demonstrations}
    own = pool is None
    pool = pool or SearchPool(1)

    def iteration(i: int, trajs: list[list[np.ndarray]], policy: ActionMixtures,
                  _aff: Any) -> tuple[SearchStats, list[int]]:
        results = pool.map(_search, (mdp, policy, config), search_items(i, trajs))
        stats, labels, feats = SearchStats(), [], []
        for r in results:
            stats.add(r.stats)
            s, a = r.pairs[0]
            feats.append(features_of(mdp, s))
            labels.append(a)
        if feats:
            data["D"] = data["D"].extend(np.array(feats), labels)
        return stats, labels

    def refit() -> tuple[ActionMixtures, Any]:
        return fit_policy(data["D"], n, config), None

    try:
        return run_iterations(mdp, config, fit_policy(demonstrations, n, config), iteration,
                              lambda: data["D"], refit, None, on_iteration)
    finally:
        if own:
            pool.close()
