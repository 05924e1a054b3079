"""Broken scenario files are refused at load -- exit 2, one located message per problem,
no traceback, nothing run -- whatever the damage: wrong types, unbounded sizes and times,
deep nesting, unknown predicates in expectations, people without a heading, classes not
declared, contradictions (issue 18's corpus of hostile inputs)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

from kbengine.app.cli import main
from kbengine.errors import ScenarioError
from kbengine.scenario.format import load_scenario

HEAD = '''name = "base"
seed = 1
'''
WORLD = '''
[world]
size = [6.0, 4.0]

[[world.entities]]
name = "platform_a"
class = "platform"
center = [1.5, 3.0]
size = [1.2, 0.6]
heading = -90

[[world.entities]]
name = "mug_1"
class = "mug"
on = "platform_a"

[[world.people]]
name = "ada"
pose = [3.0, 1.0, 90]

[world.robot]
pose = [3.0, 2.0, 0]
'''
KNOW = '''
[knowledge]
classes = [["platform", "furniture"], ["furniture", "object"], ["mug", "object"]]
known = "all"
'''
STEP = '''
[[steps]]
say = "go to the platform"
'''
def base(**kw):
    return kw.get("head", HEAD) + kw.get("world", WORLD) + kw.get("know", KNOW) + kw.get("steps", STEP)
deep = "f(" * 5000 + "a" + ")" * 5000
CASES: dict[str, str] = {
 "by_list": base(steps='\n[[steps]]\nsay = "go to the platform"\nby = ["x"]\n'),
 "move_list": base(steps='\n[[steps]]\nchange = { move = ["x"], to = "platform_a" }\n'),
 "move_to_table": base(steps='\n[[steps]]\nchange = { move = "mug_1", to = { a = 1 } }\n'),
 "remove_table": base(steps='\n[[steps]]\nchange = { remove = { a = 1 } }\n'),
 "person_list": base(steps='\n[[steps]]\nchange = { person = ["ada"], attention = true }\n'),
 "known_nested": base(know='\n[knowledge]\nclasses = [["platform", "furniture"], ["furniture", "object"], ["mug", "object"]]\nknown = [["a"]]\n'),
 "classes_5": base(know='\n[knowledge]\nclasses = 5\nknown = "all"\n'),
 "facts_5": base(know=KNOW + 'facts = 5\n'),
 "words_bad": base(know=KNOW + 'words = { mug_1 = [5] }\n'),
 "people_5": base(world=WORLD.replace('[[world.people]]\nname = "ada"\npose = [3.0, 1.0, 90]\n', '').replace('[world]\nsize = [6.0, 4.0]\n', '[world]\nsize = [6.0, 4.0]\npeople = 5\n')),
 "entities_5": HEAD + '\n[world]\nsize = [6.0, 4.0]\nentities = 5\n' + KNOW.replace('known = "all"', 'known = []'),
 "person_name_list": base(world=WORLD.replace('name = "ada"', 'name = ["ada"]')),
 "seed_neg": base(head='name = "b"\nseed = -1\n'),
 "seed_max": base(head='name = "b"\nseed = 9223372036854775807\n'),
 "size_huge": base(world=WORLD.replace('size = [6.0, 4.0]', 'size = [1e300, 1e300]')),
 "size_1e5": base(world=WORLD.replace('size = [6.0, 4.0]', 'size = [1e5, 1e5]')),
 "wait_inf": base(steps='\n[[steps]]\nwait = inf\n'),
 "wait_1e12": base(steps='\n[[steps]]\nwait = 1e12\n'),
 "wait_nan": base(steps='\n[[steps]]\nwait = nan\n'),
 "say_long": base(steps='\n[[steps]]\nsay = "' + "go to the platform and " * 5000 + 'stop"\n'),
 "expect_world_unknown_pred": base(steps=STEP + '[steps.expect]\nworld = ["given_to(cup_1, marta)"]\n'),
 "expect_kb_syntax": base(steps=STEP + '[steps.expect]\nkb = ["foo(("]\n'),
 "expect_kbnot_syntax": base(steps=STEP + '[steps.expect]\nkb_not = ["foo(("]\n'),
 "expect_kbnot_typo": base(steps=STEP + '[steps.expect]\nkb_not = ["instnce_of(mug_1, mug)"]\n'),
 "expect_kbnot_forbidden": base(steps=STEP + '[steps.expect]\nkb_not = ["halt"]\n'),
 "expect_kb_deep": base(steps=STEP + '[steps.expect]\nkb = ["' + deep + '"]\n'),
 "facts_deep": base(know=KNOW + 'facts = ["' + deep + '"]\n'),
 "pose_no_heading": base(world=WORLD.replace('pose = [3.0, 1.0, 90]', 'pose = [3.0, 1.0]')),
 "class_missing": base(know='\n[knowledge]\nclasses = [["platform", "furniture"], ["furniture", "object"]]\nknown = "all"\n'),
 "point_nan": base(steps='\n[[steps]]\nsay = "this is a mug"\npoint = [nan, 1.0]\n'),
 "heading_huge": base(world=WORLD.replace('heading = -90', 'heading = 1e308')),
 "max_time_inf": base(steps=STEP + '[steps.expect]\nmax_time = inf\n'),
 "grounded_nonname": base(steps=STEP + '[steps.expect]\ngrounded = { Goal = 5 }\n'),
}

EXPECTED = {
    "by_list": "steps[0].by", "move_list": "steps[0].change.move",
    "move_to_table": "steps[0].change.to", "remove_table": "steps[0].change.remove",
    "person_list": "steps[0].change.person", "known_nested": "knowledge.known",
    "classes_5": "knowledge.classes", "facts_5": "knowledge.facts",
    "words_bad": "knowledge.words", "people_5": "world.people", "entities_5": "world.entities",
    "person_name_list": "world.people[0].name", "seed_neg": "seed", "seed_max": "seed",
    "size_huge": "world.size", "size_1e5": "world.size", "wait_inf": "steps[0].wait",
    "wait_1e12": "steps[0].wait", "wait_nan": "steps[0].wait", "say_long": "steps[0].say",
    "expect_world_unknown_pred": "unknown world predicate 'given_to'",
    "expect_kb_syntax": "does not read", "expect_kbnot_syntax": "does not read",
    "expect_kbnot_forbidden": "No permission", "expect_kb_deep": "brackets deep",
    "facts_deep": "brackets deep", "pose_no_heading": "world.people[0].pose",
    "class_missing": 'declare it in [knowledge].classes, e.g. ["mug", "object"]',
    "point_nan": "steps[0].point", "heading_huge": "world.entities[0].heading",
    "max_time_inf": "steps[0].expect.max_time", "grounded_nonname": "steps[0].expect.grounded",
    "contradiction": "ada cannot be both",
    "status_list_bogus": "'bogus' is not a status",
}
CASES["status_list_bogus"] = base(steps=STEP + '[steps.expect]\nstatus = ["done", "bogus"]\n')
CASES["contradiction"] = base(know=KNOW + 'facts = ["instance_of(ada, mug)"]\n')
CASES.pop("expect_kbnot_typo")  # reads and is allowed: the runner evaluates kb_not strictly


@pytest.mark.parametrize("case", sorted(EXPECTED))
def test_a_broken_file_is_refused_at_load_with_located_messages(case: str, tmp_path: Path) -> None:
    path = tmp_path / f"{case}.toml"
    path.write_text(CASES[case])
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    problems = info.value.problems
    assert problems and all(re.match(rf"{re.escape(str(path))}:\d+: \S", p) for p in problems)
    assert any(EXPECTED[case] in p for p in problems), problems


@pytest.mark.parametrize("case", ["wait_inf", "size_huge", "expect_world_unknown_pred", "contradiction"])
def test_sandy_run_exits_2_before_playing_anything(case: str, tmp_path: Path, capsys) -> None:
    good = tmp_path / "good.toml"
    good.write_text(base())
    bad = tmp_path / f"{case}.toml"
    bad.write_text(CASES[case])
    assert main(["run", str(good), str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and f"{bad}:" in err
    assert "== " not in err and not (tmp_path / "out").exists()  # the good file did not run


def test_run_json_prints_a_json_document_for_invalid_input(tmp_path: Path, capsys) -> None:
    import json

    bad = tmp_path / "bad.toml"
    bad.write_text(CASES["wait_nan"])
    assert main(["run", "--json", str(bad)]) == 2
    doc = json.loads(capsys.readouterr().out)
    assert doc["error"] == "invalid input" and str(bad) in doc["problems"][0]


def test_run_seed_replaces_the_files_seed_and_is_checked(tmp_path: Path, capsys) -> None:
    good = tmp_path / "good.toml"
    good.write_text(base(steps="\n[[steps]]\nwait = 0.5\n"))
    assert main(["run", "--seed", "7", str(good)]) == 0
    assert main(["run", "--seed", "-1", str(good)]) == 2
    assert "--seed" in capsys.readouterr().err


def test_kb_not_with_a_typo_fails_instead_of_holding(tmp_path: Path) -> None:
    from kbengine.scenario.runner import run_scenario

    path = tmp_path / "typo.toml"
    path.write_text(base(steps="\n[[steps]]\nwait = 0.5\n[steps.expect]\n"
                         'kb_not = ["instnce_of(mug_1, mug)"]\n'))
    report = run_scenario(load_scenario(path))
    assert not report.passed
    assert "cannot be evaluated" in report.steps[0].unmet[0]


@pytest.mark.parametrize("special", ["/dev/zero", "/dev/null"])
def test_a_device_is_not_read_as_a_scenario(special: str) -> None:
    with pytest.raises(ScenarioError, match="not a regular file"):
        load_scenario(special)


@pytest.mark.slow
def test_in_a_subprocess_no_traceback_and_no_crash(tmp_path: Path) -> None:
    for case in ("facts_deep", "expect_kb_deep", "size_1e5"):
        bad = tmp_path / f"{case}.toml"
        bad.write_text(CASES[case])
        done = subprocess.run([sys.executable, "-m", "kbengine", "run", str(bad)],
                              capture_output=True, text=True, timeout=120, check=False)
        assert done.returncode == 2 and "Traceback" not in done.stderr, (case, done.stderr[-500:])


def test_a_status_list_holds_when_any_of_its_statuses_does(tmp_path: Path) -> None:
    from kbengine.scenario.runner import run_scenario

    path = tmp_path / "s.toml"
    path.write_text(base(steps='\n[[steps]]\nwait = 0.5\n[steps.expect]\nstatus = ["failed", "done"]\n'
                          '\n[[steps]]\nwait = 0.5\n[steps.expect]\nstatus = ["failed", "asked"]\n'))
    report = run_scenario(load_scenario(path))
    assert [bool(s.unmet) for s in report.steps] == [False, True]
    assert "expected 'failed' or 'asked'" in report.steps[1].unmet[0]
