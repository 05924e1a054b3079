"""``sandy experiment grounding`` (docs/cli.md "Experiments")."""

from __future__ import annotations

import json

import pytest

from kbengine.app.cli import main

SMALL = ["--instances", "12", "--commands", "10", "--runs", "2", "--seed", "3"]


def test_json_prints_one_document_and_writes_the_three_files(tmp_path, capsys):
    out = tmp_path / "exp"
    assert main(["experiment", "grounding", *SMALL, "--out", str(out), "--json"]) == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["parameters"]["instances"] == 12 and doc["parameters"]["runs"] == 2
    assert doc["seed"] == 3 and "rows" not in doc
    assert sorted(p.name for p in out.iterdir()) == ["grounding.csv", "grounding.png",
                                                     "grounding_readings.png", "summary.json"]
    on_disk = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert on_disk["curve"] == doc["curve"]
    assert "seed 3" in captured.err  # the seed is printed


def test_every_parameter_is_an_option(tmp_path, capsys):
    args = ["experiment", "grounding", "--instances", "8", "--left-out", "1", "--commands",
            "4", "--ambiguity", "0.5", "--runs", "1", "--seed", "9", "--mode", "parser",
            "--strict-relations", "--out", str(tmp_path), "--json"]
    assert main(args) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["parameters"] == {"instances": 8, "left_out": 1, "commands": 4,
                                 "ambiguity": 0.5, "runs": 1, "seed": 9, "mode": "parser",
                                 "landmarks_known": False, "strict_relations": True}
    assert doc["commands"]["ambiguous"] == 2
    assert doc["curve"][-1]["known"] == 7


def test_text_output_names_the_final_rates_and_the_files(tmp_path, capsys):
    assert main(["experiment", "grounding", *SMALL, "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "with QSR" in out and "without QSR" in out and "summary.json" in out


@pytest.mark.parametrize("bad", [
    ["--runs", "0"], ["--instances", "1"], ["--left-out", "12"], ["--ambiguity", "2"],
    ["--commands", "-3"], ["--seed", "-2"],
])
def test_bad_values_give_one_message_and_exit_2(bad, tmp_path, capsys):
    assert main(["experiment", "grounding", *SMALL, *bad, "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and bad[0] in err[0]


@pytest.mark.parametrize("bad", [["--runs", "x"], ["--mode", "dream"], ["--ambiguity", "lots"]])
def test_malformed_options_exit_2(bad, tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["experiment", "grounding", *bad, "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "Traceback" not in capsys.readouterr().err


def test_unknown_experiment_and_a_file_as_out_exit_2(tmp_path, capsys):
    assert main(["experiment", "nope", "--out", str(tmp_path)]) == 2
    assert "unknown experiment" in capsys.readouterr().err
    a_file = tmp_path / "f"
    a_file.write_text("x", encoding="utf-8")
    assert main(["experiment", "grounding", *SMALL, "--out", str(a_file)]) == 2
    assert "not a folder" in capsys.readouterr().err
