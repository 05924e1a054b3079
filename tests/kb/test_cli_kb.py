"""``sandy kb export`` and ``sandy kb import`` (docs/cli.md)."""

from __future__ import annotations

import json

import rdflib

from kbengine.app.cli import main
from kbengine.kb import KnowledgeBase

SCENARIO = """
name = "fetch"
seed = 7
[world]
size = [8.0, 6.0]
[[world.walls]]
points = [[0, 0], [8, 0]]
name = "outer_wall"
[[world.entities]]
name = "platform_a"
class = "platform"
center = [1.0, 5.2]
size = [1.2, 0.6]
color = "yellow"
[[world.entities]]
name = "sd1"
class = "slotted_screwdriver"
on = "platform_a"
[[world.people]]
name = "daniele"
pose = [4.0, 1.0, 90]
[knowledge]
classes = [["slotted_screwdriver", "screwdriver"], ["screwdriver", "tool"],
           ["tool", "object"], ["platform", "furniture"], ["furniture", "object"]]
known = "all"
facts = ["usually_stores(platform_a, slotted_screwdriver)"]
"""


def test_export_then_import_into_a_kb_directory(tmp_path, capsys):
    scenario = tmp_path / "s.toml"
    scenario.write_text(SCENARIO)
    for fmt, name, parser in [("turtle", "k.ttl", "turtle"), ("rdfxml", "k.rdf", "xml")]:
        out = tmp_path / name
        assert main(["kb", "export", str(scenario), "--format", fmt, "-o", str(out),
                     "--json"]) == 0
        summary = json.loads(capsys.readouterr().out)
        assert summary["instances"] == 5  # platform_a, sd1, outer_wall, daniele, robot
        assert len(rdflib.Graph().parse(out, format=parser)) > 0
    into = tmp_path / "kbdir"
    assert main(["kb", "import", str(tmp_path / "k.ttl"), "--into", str(into)]) == 0
    kb = KnowledgeBase(into)
    assert kb.holds("on", "sd1", "platform_a")
    assert kb.holds("color", "platform_a", "yellow")
    assert kb.type_of("outer_wall")[0] == "wall"
    kb.close()


def test_bad_input_exits_2_with_one_message(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("x = [")
    assert main(["kb", "export", str(bad), "-o", str(tmp_path / "o.ttl")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:1: (file): invalid TOML" in err and "Traceback" not in err
    assert main(["kb", "import", str(tmp_path / "missing.ttl"), "--into",
                 str(tmp_path / "d")]) == 2
    assert "no such file" in capsys.readouterr().err


BOMB = """<?xml version="1.0"?>
<!DOCTYPE rdf:RDF [
 <!ENTITY a "aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa">
""" + "".join(f' <!ENTITY {n} "{("&" + p + ";") * 10}">\n' for p, n in zip("abcdefgh", "bcdefghi")) + """]>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
         xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#">
<rdf:Description rdf:about="https://sandy-robot.github.io/kb#x"><rdfs:label>&i;</rdfs:label></rdf:Description>
</rdf:RDF>
"""


def _exported(tmp_path) -> str:
    scenario = tmp_path / "s.toml"
    scenario.write_text(SCENARIO)
    assert main(["kb", "export", str(scenario), "-o", str(tmp_path / "kb.ttl")]) == 0
    return (tmp_path / "kb.ttl").read_text()


def test_import_refuses_an_entity_expansion_bomb_before_parsing(tmp_path, capsys):
    bomb = tmp_path / "bomb.rdf"
    bomb.write_text(BOMB)
    assert main(["kb", "import", str(bomb), "--into", str(tmp_path / "kb")]) == 2
    assert "declares XML entities" in capsys.readouterr().err


def test_import_lists_what_it_cannot_take_and_imports_nothing(tmp_path, capsys):
    text = _exported(tmp_path).replace("sandy:daniele\n", "sandy:Daniele_R\n", 1)
    assert "sandy:Daniele_R" in text
    bad = tmp_path / "bad.ttl"
    bad.write_text(text)
    capsys.readouterr()
    assert main(["kb", "import", str(bad), "--into", str(tmp_path / "kb")]) == 2
    err = capsys.readouterr().err
    assert "cannot be taken" in err and "'Daniele_R' is not a name" in err
    assert KnowledgeBase(tmp_path / "kb").instances() == []


def test_import_refuses_an_integer_python_cannot_hold(tmp_path, capsys):
    text = _exported(tmp_path)
    big = tmp_path / "big.ttl"
    big.write_text(text.replace('sandy:pose "', "sandy:weight " + "9" * 10000 + ' ;\n\tsandy:pose "', 1))
    capsys.readouterr()
    assert main(["kb", "import", str(big), "--into", str(tmp_path / "kb")]) == 2
    err = capsys.readouterr().err
    assert "cannot read RDF" in err and "Traceback" not in err
