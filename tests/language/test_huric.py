"""Reading HuRIC and building an example's semantic map."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

from kbengine.language.huric import class_of, fold_of, load_corpus, semantic_map_of

HURIC = Path(__file__).resolve().parents[1] / "data" / "huric" / "en"


def test_corpus_has_the_437_examples_and_their_frames() -> None:
    examples = load_corpus(HURIC)
    assert len(examples) == 437
    frames = Counter(f.name for e in examples for f in e.frames)
    assert frames["Bringing"] == 102 and frames["Manipulation"] == 2
    for e in examples:
        for f in e.frames:
            assert all(0 <= i < len(e.words) for i in f.lexical_unit)
            for el in f.elements:
                assert 0 <= el.head < len(e.words)


def test_folds_are_stable_and_balanced() -> None:
    examples = load_corpus(HURIC)
    sizes = Counter(fold_of(e, 5) for e in examples)
    assert set(sizes) == set(range(5))
    assert min(sizes.values()) > 0.12 * len(examples)
    assert [fold_of(e, 5) for e in examples] == [fold_of(e, 5) for e in load_corpus(HURIC)]


def test_class_names_become_sandy_atoms() -> None:
    assert class_of("LivingRoom") == "living_room"
    assert class_of("Power_socket") == "power_socket"


def test_semantic_map_has_every_entity_with_its_words() -> None:
    ex = next(e for e in load_corpus(HURIC) if any(en.type == "Handle" for en in e.entities))
    smap = semantic_map_of(ex)
    handle = next(en for en in ex.entities if en.type == "Handle")
    name = handle.atom.lower()
    assert name in smap.geometry
    assert smap.kb.ask_text(f"instance_of({name}, handle)")
    for ref in handle.lexical_references:
        entry = smap.lexicon.lookup(tuple(ref.split()))
        assert entry is not None and entry.target == "handle"
