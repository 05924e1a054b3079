"""Bounds on what the parser is asked to read (docs/scenario.md "Limits", docs/cli.md).

The chart parser's work grows quickly with the length of a prepositional or relative-clause
chain ("the box on the box on the box ..."): an utterance longer than these bounds is
refused with a message instead of being left to run. Ordinary commands have well under
twenty words.

>>> utterance_problem("go to the yellow platform") is None
True
>>> utterance_problem("go " * 50)
'an utterance of 50 words (at most 40 words and 300 characters)'
"""

from __future__ import annotations

__all__ = ["MAX_UTTERANCE_CHARS", "MAX_UTTERANCE_WORDS", "utterance_problem"]

MAX_UTTERANCE_CHARS = 300
MAX_UTTERANCE_WORDS = 40


def utterance_problem(text: str) -> str | None:
    """What is wrong with the length of ``text``, or None when the parser may read it."""
    words = len(text.split())
    if len(text) > MAX_UTTERANCE_CHARS or words > MAX_UTTERANCE_WORDS:
        size = f"{words} words" if words > MAX_UTTERANCE_WORDS else f"{len(text)} characters"
        return (f"an utterance of {size} (at most {MAX_UTTERANCE_WORDS} words and "
                f"{MAX_UTTERANCE_CHARS} characters)")
    return None
