"""What cannot be both is refused, with the reason, on every entry point: the KB API,
scenario facts, RDF import and a pointing gesture (prolog/tbox.pl ``basic_disjoint``,
``default_disjoint``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from kbengine.app.cli import main
from kbengine.errors import KBConsistencyError
from kbengine.kb import KnowledgeBase
from kbengine.scenario.format import load_scenario
from kbengine.scenario.runner import run_scenario

WORLD = """
name = "contradictions"
seed = 1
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
center = [4.5, 3.0]
size = [0.1, 0.1]
[[world.people]]
name = "ada"
pose = [3.0, 1.0, 90]
[world.robot]
pose = [3.0, 2.0, 0]
[knowledge]
classes = [["platform", "furniture"], ["furniture", "object"], ["mug", "object"]]
known = "all"
"""


@pytest.fixture
def kb():
    k = KnowledgeBase()
    k.add_class("mug", "object")
    yield k
    k.close()


@pytest.mark.parametrize(("entity", "first", "second"), [
    ("ada", "person", "mug"), ("platform_a", "object", "person"), ("kitchen", "room", "mug"),
    ("r1", "robot", "person"),
])
def test_the_kb_refuses_an_entity_of_two_disjoint_kinds(kb, entity, first, second):
    kb.add_instance(entity, first)
    with pytest.raises(KBConsistencyError, match="cannot be both"):
        kb.add_instance(entity, second)
    assert second not in kb.type_of(entity)


def test_furniture_is_not_portable_unless_a_class_says_so(kb):
    kb.add_class("furniture", "object")
    kb.add_class("portable_object", "object")
    kb.add_instance("t1", "furniture")
    with pytest.raises(KBConsistencyError, match="unless a class is declared under both"):
        kb.add_instance("t1", "portable_object")
    kb.add_class("folding_chair", "furniture")
    kb.add_class("folding_chair", "portable_object")
    kb.add_instance("c1", "folding_chair")
    assert {"furniture", "portable_object"} <= set(kb.type_of("c1"))
    assert kb.is_consistent()


def test_scenario_facts_that_contradict_are_refused_at_load(tmp_path: Path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(WORLD + 'facts = ["instance_of(ada, mug)"]\n')
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "ada cannot be both" in err and "Traceback" not in err


def test_pointing_at_furniture_and_calling_it_a_person_is_rejected(tmp_path: Path):
    path = tmp_path / "s.toml"
    path.write_text(WORLD + """
[[steps]]
say = "this is a person"
point = "platform_a"
[steps.expect]
status = "rejected"
says = "cannot be both"
kb_not = ["instance_of(platform_a, person)"]
""")
    report = run_scenario(load_scenario(path))
    assert report.passed, [(s.outcome.reply, s.unmet) for s in report.steps]


def test_rdf_import_of_a_contradiction_is_refused_and_the_kb_untouched(tmp_path: Path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(WORLD)
    ttl = tmp_path / "kb.ttl"
    assert main(["kb", "export", str(path), "-o", str(ttl)]) == 0
    bad = tmp_path / "bad.ttl"
    text = ttl.read_text()
    assert "\t  sandy:person ;" in text
    bad.write_text(text.replace("\t  sandy:person ;", "\t  sandy:person , sandy:mug ;", 1))
    capsys.readouterr()
    assert main(["kb", "import", str(bad), "--into", str(tmp_path / "kbd")]) == 2
    assert "ada cannot be both" in capsys.readouterr().err
    assert main(["kb", "import", str(ttl), "--into", str(tmp_path / "kbd")]) == 0
