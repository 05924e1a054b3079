"""WordNet 3.0 read offline from Debian's wordnet-base (installed by `make system`)."""

from __future__ import annotations

from kbengine.language import wordnet


def test_wordnet_files_are_installed() -> None:
    assert wordnet.available(), "make system installs wordnet-base"


def test_lemmas_of_inflected_words() -> None:
    assert wordnet.lemma("fetching", "v") == "fetch"
    assert wordnet.lemma("knives", "n") == "knife"
    assert wordnet.lemma("xqzt", "n") is None


def test_synonyms_and_hypernyms() -> None:
    assert "fridge" in wordnet.synonyms("refrigerator", senses=3) or \
        "refrigerator" in wordnet.hypernym_words("fridge")
    assert "telephone" in wordnet.hypernym_words("cellphone")
    assert "table" in wordnet.hypernym_words("desk") or "furniture" in wordnet.hypernym_words("desk")


def test_verb_senses_group_verbs_of_one_meaning() -> None:
    assert set(wordnet.verb_senses("grab")) & set(wordnet.verb_senses("seize"))
