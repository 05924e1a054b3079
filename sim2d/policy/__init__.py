"""Policy learning with spatio-temporal affordances (thesis chapter 7).

* :mod:`~sim2d.policy.mdp` -- the MDP protocol every learner uses (state arrays, discrete
  actions, pure ``step``, ``reward`` in [0, 1], ``initial_state(rng)``), adapters for
  stateful simulators and for learned dynamics models, a contract checker.
* :mod:`~sim2d.policy.classifier` -- per-action Gaussian mixtures: the GMM classifier
  policy and the STA function of each action (Eq. 7.4).
* :mod:`~sim2d.policy.uct` -- UCT (Eq. 7.1-7.2) and Alg. 6's flat roll-outs, instrumented.
* :mod:`~sim2d.policy.mcsda` -- MCSDA (Alg. 6).
* :mod:`~sim2d.policy.stam` -- π-STAM, time-invariant (Alg. 7) and time-dependent (Alg. 8).
* :mod:`~sim2d.policy.parallel` -- the searches of an iteration on a process pool.
* :mod:`~sim2d.policy.gridworld` -- a toy MDP with a known optimal policy.
"""

from sim2d.policy.classifier import ActionMixtures
from sim2d.policy.errors import MDPError, PolicyError, PolicyValueError
from sim2d.policy.learning import LearningConfig, LearningResult, evaluate_policy
from sim2d.policy.mcsda import mcsda
from sim2d.policy.mdp import (
    MDP,
    Demonstrations,
    FunctionalMDP,
    Simulator,
    SnapshotMDP,
    check_mdp,
)
from sim2d.policy.parallel import SearchPool, default_workers
from sim2d.policy.stam import LegalActions, pi_stam, pi_stam_time_dependent
from sim2d.policy.uct import SearchStats, uct_search

__all__ = [
    "MDP",
    "Simulator",
    "FunctionalMDP",
    "SnapshotMDP",
    "Demonstrations",
    "check_mdp",
    "ActionMixtures",
    "LearningConfig",
    "LearningResult",
    "evaluate_policy",
    "mcsda",
    "pi_stam",
    "pi_stam_time_dependent",
    "LegalActions",
    "SearchPool",
    "default_workers",
    "SearchStats",
    "uct_search",
    "PolicyError",
    "MDPError",
    "PolicyValueError",
]
