"""Spatio-temporal affordances (thesis chapter 5): STA functions, demonstrations, policies.

* :mod:`~sim2d.affordance.sta` -- the STA function f(s, θ) as a Gaussian mixture, signatures
  θ, descriptors λ, prior knowledge, the combination φ (Def. 5.1-5.2, Eq. 5.3-5.4, Fig. 5.1).
* :mod:`~sim2d.affordance.demonstrations` -- scripted experts and datasets D, D_t (5.1.2, 5.3).
* :mod:`~sim2d.affordance.policy` -- the greedy affordance-guided policy (5.3, 6.3.2).
* :mod:`~sim2d.affordance.library` -- :class:`AffordanceLibrary`, one model per action, the
  object ``sim2d.make_action(..., affordances=...)`` uses.
* :mod:`~sim2d.affordance.heatmap` -- heat maps as in Fig. 7.9.
"""

from sim2d.affordance.errors import (
    AffordanceError,
    AffordanceFormatError,
    AffordanceKeyError,
    AffordanceValueError,
)
from sim2d.affordance.library import AffordanceLibrary
from sim2d.affordance.policy import ChoiceStatus, PoseChoice
from sim2d.affordance.sta import (
    AffordanceState,
    Combination,
    CombinedAffordance,
    Descriptors,
    Grid,
    Pose,
    Signature,
    SpatioTemporalAffordance,
    TargetFrame,
    combine,
    fit_signature,
    fit_time_dependent,
)

__all__ = [
    "AffordanceError",
    "AffordanceFormatError",
    "AffordanceKeyError",
    "AffordanceValueError",
    "AffordanceLibrary",
    "AffordanceState",
    "ChoiceStatus",
    "Combination",
    "CombinedAffordance",
    "Descriptors",
    "Grid",
    "Pose",
    "PoseChoice",
    "Signature",
    "SpatioTemporalAffordance",
    "TargetFrame",
    "combine",
    "fit_signature",
    "fit_time_dependent",
]
