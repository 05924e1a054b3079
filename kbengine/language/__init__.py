"""Language: the lexicon from the KB, the grammar and parser (frames, thesis 5.2), grounding
(:mod:`~kbengine.language.grounding`, 6.2.1) and the dialogue that resolves answers."""

from kbengine.language.dialogue import resolve_answer
from kbengine.language.grounding import GroundingResult, GroundingStatus, ground
from kbengine.language.lexicon import Lexicon
from kbengine.language.parser import Frame, ParseResult, ParseStatus, RefExpr, parse

__all__ = [
    "Frame", "GroundingResult", "GroundingStatus", "Lexicon", "ParseResult", "ParseStatus",
    "RefExpr", "ground", "parse", "resolve_answer",
]
