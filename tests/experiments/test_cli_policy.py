"""``sandy experiment handover|defender`` (docs/cli.md "Experiments", thesis 7.3)."""

from __future__ import annotations

import json

import pytest

from kbengine.app.cli import main

HANDOVER = ["experiment", "handover", "--iterations", "1", "--trials", "2", "--horizon", "1",
            "--workers", "1", "--seed", "5"]
DEFENDER = ["experiment", "defender", "--iterations", "1,2", "--games", "1", "--workers", "1",
            "--seed", "5"]


@pytest.mark.slow
def test_handover_json_summary_and_files(tmp_path, capsys):
    out = tmp_path / "ho"
    assert main([*HANDOVER, "--epsilon", "0.5", "--out", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    for key in ("expansions_ratio", "reward_ratio", "time_ratio", "series", "affordance_random"):
        assert key in doc
    p = doc["parameters"]
    assert (p["iterations"], p["trials"], p["epsilon"], p["horizon"], p["workers"]) == (
        1, 2, 0.5, 1, 1)
    assert doc["seed"] == 5 and "seed 5" in captured.err
    assert {"handover.csv", "handover.png", "summary.json"} <= {f.name for f in out.iterdir()}


def test_defender_text_output_names_the_checkpoints_and_files(tmp_path, capsys):
    assert main([*DEFENDER, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "checkpoints [1, 2]" in out and "defender.png" in out and "summary.json" in out
    doc = json.loads((tmp_path / "summary.json").read_text())
    assert len(doc["learner_reward"]) == len(doc["baseline_goals"]) == 2


@pytest.mark.parametrize("args, word", [
    (["experiment", "handover", "--epsilon", "2"], "--epsilon"),
    (["experiment", "handover", "--iterations", "1,2"], "--iterations"),
    (["experiment", "defender", "--iterations", "300,200"], "--iterations"),
    (["experiment", "defender", "--iterations", "a,b"], "--iterations"),
    (["experiment", "defender", "--games", "0"], "--games"),
    (["experiment", "handover", "--workers", "0"], "--workers"),
])
def test_bad_values_give_one_message_and_exit_2(args, word, tmp_path, capsys):
    assert main([*args, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0] and "Traceback" not in err[0]
