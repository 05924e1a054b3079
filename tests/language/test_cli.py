"""``sandy parse`` and ``sandy ground`` (docs/cli.md "Understanding")."""

from __future__ import annotations

import json

from kbengine.app.cli import main
from tests.examples.commands import SCENARIOS

SANDY = str(SCENARIOS["sandy"])


def _json(capsys, argv):
    code = main(argv)
    out = capsys.readouterr().out
    return code, json.loads(out)


def test_parse_json_document(capsys):
    code, doc = _json(capsys, ["parse", "go to the yellow platform next to the wall", "--json"])
    assert code == 0
    assert doc["utterance"] == "go to the yellow platform next to the wall"
    frame = doc["frames"][0]
    assert frame["frame"] == "Motion" and frame["lexical_unit"] == "go"
    assert frame["elements"]["Goal"]["relations"][0]["relation"] == "next_to"


def test_parse_with_scenario_vocabulary(capsys):
    code, doc = _json(capsys, ["parse", "go to platform A", "--scenario", SANDY, "--json"])
    assert code == 0 and doc["frames"][0]["elements"]["Goal"]["name"] == "platform_a"


def test_ground_json_document(capsys):
    code, doc = _json(capsys, ["ground", SANDY, "go to the yellow platform next to the wall",
                               "--json"])
    assert code == 0
    assert doc["status"] == "grounded"
    assert doc["grounding"] == {"Goal": "platform_a"}
    assert doc["learned"] == ["color(platform_a, yellow)"]
    assert doc["question"] is None and "Goal" in doc["candidates"]
    assert doc["frames"][0]["frame"] == "Motion"


def test_ground_no_qsr_is_ambiguous_with_a_question(capsys):
    code, doc = _json(capsys, ["ground", SANDY, "go to the yellow platform next to the wall",
                               "--no-qsr", "--json"])
    assert code == 0 and doc["status"] == "ambiguous"
    assert doc["question"].startswith("Which platform")
    assert sorted(doc["candidates"]["Goal"]) == ["platform_a", "platform_b", "platform_c"]


def test_ground_unsupported_and_speaker(capsys):
    code, doc = _json(capsys, ["ground", SANDY, "open the door", "--json"])
    assert doc["status"] == "unsupported"
    code, doc = _json(capsys, ["ground", SANDY, "follow me", "--by", "daniele", "--json"])
    assert doc["grounding"] == {"Cotheme": "daniele"}


def test_bad_input_exits_2_with_one_message(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("name = [\n")
    assert main(["ground", str(bad), "follow me"]) == 2
    err = capsys.readouterr().err
    assert "bad.toml" in err and "Traceback" not in err
    assert main(["ground", str(tmp_path / "missing.toml"), "follow me"]) == 2
    assert main(["ground", SANDY, "follow me", "--by", "nobody"]) == 2
    assert main(["plan", str(tmp_path / "missing.toml"), "follow me"]) == 2


def test_an_utterance_past_the_parser_bounds_is_refused_not_left_running(capsys) -> None:
    from kbengine.app.cli import main
    from kbengine.language.limits import MAX_UTTERANCE_WORDS

    chain = "bring me the box" + " on the box" * 19  # 61 words: minutes of chart parsing
    assert len(chain.split()) > MAX_UTTERANCE_WORDS
    for command in (["parse", chain], ["ground", "scenarios/spatial.toml", chain],
                    ["plan", "scenarios/spatial.toml", chain]):
        assert main(command) == 2
        assert "UTTERANCE: an utterance of 61 words" in capsys.readouterr().err
