"""Errors of policy learning (thesis ch. 7), under sim2d's one base :class:`SimError`.

Expected outcomes (a search that found nothing better, a policy that failed a trial) are
values; these exceptions are for broken contracts and bad parameters.
"""

from __future__ import annotations

from sim2d.errors import SimError

__all__ = ["PolicyError", "MDPError", "PolicyValueError"]


class PolicyError(SimError):
    """Base of the policy-learning errors."""


class MDPError(PolicyError, TypeError):
    """An environment breaks the :class:`~sim2d.policy.mdp.MDP` contract."""


class PolicyValueError(PolicyError, ValueError):
    """A bad parameter (horizon, iterations, epsilon, workers, ...)."""
