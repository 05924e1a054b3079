"""Grounding and knowledge acquisition (thesis 6.2.1, Alg. 5): which entity each frame
element of a parsed command refers to, what the command teaches the KB, and the question
to ask when a reference is ambiguous.

Split along its seams: :mod:`~.result` (status, grounded frames, results), :mod:`~.view`
(the KB read view and cache, typicality of places), :mod:`~.candidates` (candidates and
their filters), :mod:`~.acquisition` (one reading grounded, P_NG learned), :mod:`~.questions`
(clarification questions) and :mod:`~.readings` (:func:`ground`: every reading, the best kept).
"""

from kbengine.language.grounding.questions import make_question
from kbengine.language.grounding.readings import ground
from kbengine.language.grounding.result import (
    GroundedFrame,
    GroundingResult,
    GroundingStatus,
    format_fact,
)
from kbengine.language.grounding.view import KBView, candidate_places

__all__ = [
    "GroundedFrame", "GroundingResult", "GroundingStatus", "KBView", "candidate_places",
    "format_fact", "ground", "make_question",
]
