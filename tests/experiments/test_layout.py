"""The generated layouts and commands of the thought experiment (thesis 6.3.1)."""

from __future__ import annotations

import doctest
import itertools

import pytest

import qsr
from kbengine.errors import KBInputError
from kbengine.experiments import grounding as experiment
from kbengine.experiments import layout as layout_module
from kbengine.experiments.layout import (
    COMMAND_RELATIONS,
    DEFAULT_COUNTS,
    MAX_INSTANCES,
    MIN_INSTANCES,
    class_counts_for,
    generate_commands,
    generate_layout,
    satisfying,
)
from kbengine.language.grounding import GroundingStatus, ground


@pytest.mark.parametrize("module", [layout_module, experiment])
def test_docstring_examples_run(module):
    failures, _ = doctest.testmod(module)
    assert failures == 0


def test_default_layout_has_the_thesis_25_instances_under_the_three_basic_classes(layout):
    assert len(layout.instances) == 25
    assert dict(layout.class_counts()) == DEFAULT_COUNTS
    assert {i.basic for i in layout.instances} == {"location", "object",
                                                   "connecting_architecture"}
    assert len({i.name for i in layout.instances}) == 25


def test_instances_do_not_overlap_and_stay_inside_the_area(layout):
    w, h = layout.size
    for a, b in itertools.combinations(layout.instances, 2):
        assert a.region.geometry.distance(b.region.geometry) >= 0.35 - 1e-9, (a.name, b.name)
    for i in layout.instances:
        minx, miny, maxx, maxy = i.region.geometry.bounds
        assert 0 <= minx and maxx <= w and 0 <= miny and maxy <= h
        assert i.region.heading is not None and i.region.heading % 45 == 0


def test_every_command_relation_holds_for_some_pairs_and_not_for_others(layout):
    for relation in COMMAND_RELATIONS:
        outcomes = {qsr.evaluate(relation, a.region, [b.region]).holds
                    for a, b in itertools.permutations(layout.instances, 2)}
        assert outcomes == {True, False}, relation


def test_same_seed_same_layout_and_commands_other_seed_other_layout():
    a, b, c = generate_layout(seed=7), generate_layout(seed=7), generate_layout(seed=8)
    assert [i.region.geometry.wkt for i in a.instances] == [i.region.geometry.wkt for i in b.instances]
    assert [i.region.geometry.wkt for i in a.instances] != [i.region.geometry.wkt for i in c.instances]
    assert generate_commands(a, seed=3) == generate_commands(b, seed=3)


def test_the_split_between_ambiguous_and_unambiguous_commands(commands):
    assert len(commands) == 50
    assert sum(c.ambiguous for c in commands) == round(50 * 0.95)
    assert len({c.text for c in commands}) == 50  # the default layout supplies 50 distinct


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_ambiguous_commands_have_one_referent_with_qsr_and_several_without(seed):
    layout = generate_layout(seed=seed)
    counts = layout.class_counts()
    commands = generate_commands(layout, seed=seed)
    for c in commands:
        # with the real qsr relations, over the whole layout: exactly the intended one
        assert satisfying(layout, c) == [c.target], c.text
        if c.ambiguous:
            assert counts[c.cls] >= 2, c.text  # the class alone names several instances
            assert counts[c.landmark_cls] == 1
            siblings = layout.siblings(c.target)
            by_name = layout.by_name()
            assert not any(qsr.evaluate(c.relation, by_name[s].region,
                                        [by_name[c.landmark].region]).holds for s in siblings)
        else:
            assert counts[c.cls] == 1


def test_the_real_grounder_on_the_full_map_agrees(full_kb, commands, layout):
    counts = layout.class_counts()
    for c in commands:
        parsed = experiment.oracle_parse(c)
        with_qsr = ground(parsed, full_kb.kb, full_kb.geometry, speaker=None, use_qsr=True,
                          learn=False)
        assert with_qsr.status is GroundingStatus.GROUNDED, c.text
        assert with_qsr.roles["Goal"] == c.target
        without = ground(parsed, full_kb.kb, full_kb.geometry, speaker=None, use_qsr=False,
                         learn=False)
        if c.ambiguous:
            assert without.status is GroundingStatus.AMBIGUOUS, c.text
            assert sorted(without.candidates["Goal"]) == sorted(
                [c.target, *layout.siblings(c.target)])
            assert len(without.candidates["Goal"]) == counts[c.cls]
        else:
            assert without.status is GroundingStatus.GROUNDED
            assert without.roles["Goal"] == c.target


def test_the_parser_reads_every_generated_sentence_as_the_oracle_frame(full_kb, commands):
    from kbengine.language.lexicon import Lexicon
    from kbengine.language.parser import ParseStatus, parse

    lexicon = Lexicon.from_kb(full_kb.kb)
    for c in commands:
        parsed = parse(c.text, lexicon)
        assert parsed.status is ParseStatus.PARSED, c.text
        oracle = experiment.oracle_parse(c)
        assert [f.to_json() for f in parsed.frames] == [f.to_json() for f in oracle.frames]


@pytest.mark.parametrize("n", range(MIN_INSTANCES, MAX_INSTANCES + 1))
def test_class_counts_sum_to_n_with_landmarks_and_ambiguous_classes(n):
    counts = class_counts_for(n)
    assert sum(counts.values()) == n
    assert any(k == 1 for k in counts.values())  # landmarks / unambiguous targets
    assert any(k >= 2 for k in counts.values())  # ambiguous targets
    assert all(k >= 1 for k in counts.values())


@pytest.mark.parametrize("n", [MIN_INSTANCES - 1, MAX_INSTANCES + 1, 0])
def test_class_counts_out_of_range_is_a_clear_value_error(n):
    with pytest.raises(KBInputError, match="instances"):
        class_counts_for(n)
    assert issubclass(KBInputError, ValueError)


@pytest.mark.parametrize("n", [3, 12, 40, 60])
def test_layouts_of_other_sizes_place_every_instance(n):
    layout = generate_layout(seed=1, counts=class_counts_for(n))
    assert len(layout.instances) == n
    commands = generate_commands(layout, n_commands=20, seed=1)
    assert all(satisfying(layout, c) == [c.target] for c in commands)


def test_an_impossible_layout_is_a_clear_error():
    with pytest.raises(KBInputError, match="could not place"):
        generate_layout(seed=1, counts={"sofa": 1, "bed": 1}, size=(2.5, 2.5))
