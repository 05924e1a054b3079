"""Understanding an utterance as people say it: questions, then the grammar, then the
frame model (thesis 6.2.1; issue 14).

1. A question about the map ("where is the book?", "how many mugs are there?") is
   recognised (:mod:`kbengine.language.queries`) and given status QUESTION: it is answered,
   never planned.
2. Otherwise the grammar reads the utterance (exact spans, explanations).
3. What the grammar cannot read at all goes to the frame model trained on HuRIC
   (:mod:`kbengine.language.frame_model`), whose frame elements the grammar then reads as
   referring expressions. The model's reading is taken only when its lexical unit is a
   verb and every element's head is a word the robot knows (or a pronoun); otherwise the
   grammar's message, naming the unknown words, stands.
"""

from __future__ import annotations

from collections.abc import Callable

from kbengine.language.lexicon import Lexicon
from kbengine.language.parser import ParseResult, ParseStatus, normalise
from kbengine.language.queries import query_of
from kbengine.language.repair import repair_words

__all__ = ["understand"]


def understand(utterance: str, lexicon: Lexicon,
               grammar: Callable[[str, Lexicon], ParseResult]) -> ParseResult:
    """The parse of ``utterance``: a question, the grammar's reading, or the model's."""
    words = repair_words(normalise(utterance), lexicon.kind_of)
    query = query_of(words, lexicon) if words else None
    if query is not None:
        return ParseResult(str(utterance), ParseStatus.QUESTION, tokens=list(words),
                           query=query)
    result = grammar(utterance, lexicon)
    if result.status != ParseStatus.NOT_UNDERSTOOD or not words:
        return result
    learned = _model_reading(" ".join(words), lexicon)
    if learned is None:
        return result
    learned.utterance = str(utterance)
    learned.corrections = list(result.corrections)
    return learned


def _model_reading(text: str, lexicon: Lexicon) -> ParseResult | None:
    from kbengine.language.frame_model import default_model
    from kbengine.language.learned_parse import parse_with_model

    model = default_model()
    if model is None:
        return None
    lp = parse_with_model(text, lexicon, model)
    if lp.result.status == ParseStatus.NOT_UNDERSTOOD or not lp.predicted:
        return None
    for pf in lp.predicted:
        first = pf.lexical_unit[0]
        verbs = [lp.words[i] for i in (*pf.lexical_unit, first - 1) if 0 <= i < len(lp.words)]
        if not any(model.evokes(pf.name, v) for v in verbs):
            return None  # no verb of that frame evokes it: a guess
    for frame in lp.result.frames:
        for expr in frame.elements.values():
            if expr.unknown is not None:
                return None
    return lp.result
