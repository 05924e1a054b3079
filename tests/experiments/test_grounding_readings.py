"""The grounding experiment's two other readings (issue 14): landmarks known from the start,
and relations that must be checked (no QSR: a relational command is not grounded)."""

from __future__ import annotations

import pytest

from kbengine.experiments.grounding import GroundingParameters, run_grounding_experiment

SMALL = GroundingParameters(instances=12, commands=10, runs=2, seed=3)


@pytest.fixture(scope="module")
def default():
    return run_grounding_experiment(SMALL)


@pytest.mark.parametrize(("landmarks", "strict"), [(True, False), (False, True), (True, True)])
def test_each_reading_runs_through_the_real_grounder_as_its_set_model_says(landmarks, strict):
    params = GroundingParameters(instances=12, commands=10, runs=2, seed=3,
                                 landmarks_known=landmarks, strict_relations=strict)
    summary = run_grounding_experiment(params)
    assert summary["model"]["mismatches"] == 0, summary["model"]["mismatch_examples"]
    assert summary["parameters"]["landmarks_known"] is landmarks
    assert summary["parameters"]["strict_relations"] is strict
    name = "+".join(n for n, on in (("landmarks_known", landmarks),
                                    ("strict_relations", strict)) if on)
    reading = summary["readings"][name]
    assert [c["with_qsr_mean"] for c in summary["curve"]] == reading["with_qsr"]
    assert [c["without_qsr_mean"] for c in summary["curve"]] == reading["without_qsr"]


def test_strict_relations_leave_only_the_unambiguous_commands_without_qsr(default):
    strict = default["readings"]["strict_relations"]
    plain = default["commands"]["unambiguous"] / default["commands"]["total"]
    assert max(strict["without_qsr"]) <= plain + 1e-9
    assert strict["with_qsr"] == default["readings"]["default"]["with_qsr"]


def test_known_landmarks_make_the_with_qsr_curve_straighter(default):
    base = default["readings"]["default"]
    known = default["readings"]["landmarks_known"]
    assert known["with_qsr_r2_line"] > base["with_qsr_r2_line"]
    assert len(known["known"]) < len(base["known"])  # the landmarks are not counted


def test_the_readings_are_in_the_notes_with_their_r2(default):
    notes = " ".join(default["notes"])
    for name in ("default", "landmarks_known", "strict_relations"):
        assert f"Reading '{name}'" in notes
    assert "R^2 of a line" in notes and "of a parabola" in notes
