"""The scenario file format (docs/scenario.md): validation and error locations."""

from pathlib import Path

import pytest

from kbengine.errors import ScenarioError
from kbengine.scenario.format import load_scenario, loads_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"

MINIMAL = """\
name = "minimal"
seed = 3

[world]
size = [4.0, 3.0]

[[world.entities]]
name = "table"
class = "table"
center = [1.0, 1.0]
size = [1.0, 0.5]

[[world.people]]
name = "ada"
pose = [3.0, 1.0, 180]

[knowledge]
classes = [["table", "object"]]
known = ["table"]

[[steps]]
say = "go to the table"

[steps.expect]
status = "done"
"""


def problems_of(text: str) -> list[str]:
    with pytest.raises(ScenarioError) as info:
        loads_scenario(text, "bad.toml")
    return info.value.problems


def test_every_bundled_scenario_is_valid() -> None:
    files = sorted(SCENARIOS.glob("*.toml"))
    assert files, "no bundled scenarios"
    for path in files:
        scenario = load_scenario(path)
        assert scenario.steps, path


def test_minimal_scenario_loads_with_defaults() -> None:
    scenario = loads_scenario(MINIMAL, "m.toml")
    assert scenario.seed == 3
    assert scenario.first_person == "ada"
    assert scenario.steps[0].kind == "say" and scenario.steps[0].expect == {"status": "done"}
    assert scenario.entity_names() == ["table", "ada"]


def test_a_bad_status_names_file_line_and_field() -> None:
    text = MINIMAL.replace('status = "done"', 'status = "finished"')
    (problem,) = problems_of(text)
    line = text.splitlines().index('status = "finished"') + 1
    assert problem.startswith(f"bad.toml:{line}: steps[0].expect.status: ")
    assert "done" in problem  # says what was expected


def test_every_problem_is_reported_not_only_the_first() -> None:
    text = MINIMAL.replace("size = [4.0, 3.0]", 'size = "big"').replace('class = "table"', 'class = "Table!"')
    problems = problems_of(text)
    assert any("world.size" in p for p in problems)
    assert any("world.entities[0].class" in p for p in problems)


def test_a_step_with_two_actions_is_refused() -> None:
    text = MINIMAL.replace('say = "go to the table"', 'say = "go to the table"\nwait = 2.0')
    (problem,) = problems_of(text)
    assert "steps[0]" in problem and "exactly one of" in problem


def test_references_to_missing_things_are_refused() -> None:
    text = MINIMAL + '\n[[steps]]\nchange = { move = "mug", to = "table" }\n'
    assert any("steps[1].change.move" in p and "'mug'" in p for p in problems_of(text))
    text = MINIMAL.replace('known = ["table"]', 'known = ["sofa"]')
    assert any("knowledge.known" in p for p in problems_of(text))


def test_invalid_toml_reports_its_line() -> None:
    text = MINIMAL.replace("seed = 3", "seed = = 3")
    (problem,) = problems_of(text)
    assert problem.startswith("bad.toml:2: ") and "invalid TOML" in problem


def test_unknown_keys_are_named_but_entity_keys_are_properties() -> None:
    text = MINIMAL.replace("[[world.people]]", "[world.robot]\npose = [2.0, 2.0, 0]\nspeed = 3\n\n[[world.people]]")
    (problem,) = problems_of(text)
    line = text.splitlines().index("speed = 3") + 1
    assert problem.startswith(f"bad.toml:{line}: world.robot.speed: unknown key")
    # on an entity any further key is a property (spec: color = "yellow")
    scenario = loads_scenario(MINIMAL.replace('size = [1.0, 0.5]', 'size = [1.0, 0.5]\ncolor = "red"'))
    assert scenario.world["entities"][0]["color"] == "red"
