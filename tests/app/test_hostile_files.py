"""Hostile files for ``sandy map`` and ``sandy qsr``: devices, image and YAML bombs, deep
JSON -- exit 2 with a message naming the file, refused before any big allocation."""

from __future__ import annotations

from pathlib import Path

import pytest
from PIL import Image

from kbengine.app.cli import main

MAP_YAML = "image: {image}\nresolution: 0.05\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n"


def _huge_pgm(tmp_path: Path) -> Path:
    (tmp_path / "huge.pgm").write_bytes(b"P5\n15000 15000\n255\n" + b"\x00" * 100)
    (tmp_path / "m.yaml").write_text(MAP_YAML.format(image="huge.pgm"))
    return tmp_path / "m.yaml"


def _huge_png(tmp_path: Path) -> Path:
    Image.new("1", (15000, 15000)).save(tmp_path / "huge.png")  # small file, huge image
    (tmp_path / "m.yaml").write_text(MAP_YAML.format(image="huge.png"))
    return tmp_path / "m.yaml"


def _yaml_bomb(tmp_path: Path) -> Path:
    lines = ['a0: &a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    lines += [f"a{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, 9)]
    (tmp_path / "m.yaml").write_text("\n".join(lines) + "\nimage: x.pgm\n")
    return tmp_path / "m.yaml"


def _deep_json(tmp_path: Path) -> Path:
    (tmp_path / "s.json").write_text('{"objects": ' + "[" * 100000 + "]" * 100000 + "}")
    return tmp_path / "s.json"


@pytest.mark.parametrize(("command", "make", "message"), [
    (["map", "info"], _huge_pgm, "15000 x 15000 pixels"),
    (["map", "info"], _huge_png, "huge.png"),
    (["map", "info"], _yaml_bomb, "anchors and aliases"),
    (["map", "info"], lambda _: Path("/dev/zero"), "not a regular file"),
    (["qsr"], _deep_json, "nested too deeply"),
    (["qsr"], lambda _: Path("/dev/zero"), "not a regular file"),
])
def test_hostile_input_exits_2_with_a_message(command, make, message, tmp_path, capsys) -> None:
    path = make(tmp_path)
    assert main([*command, str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and str(path) in err and "Traceback" not in err


@pytest.mark.parametrize("size", ["1e-9", "nan", "-1"])
def test_a_grid_cell_below_the_map_resolution_is_refused(size, capsys) -> None:
    floor = Path(__file__).resolve().parents[1] / "semantic_map" / "data" / "floor.yaml"
    assert main(["map", "abstract", str(floor), "--method", "grid", "--cell-size", size]) == 2
    assert "--cell-size" in capsys.readouterr().err


@pytest.mark.parametrize("command", [
    ["qsr", "/dev/zero", "--json"],
    ["pnp", "check", "/dev/null", "--json"],
    ["kb", "import", "/nonexistent.ttl", "--into", "KB", "--json"],
    ["plan", "/nonexistent.toml", "go to the platform", "--json"],
    ["ground", "/nonexistent.toml", "go to the platform", "--json"],
])
def test_json_is_a_json_document_for_errors_too(command, tmp_path, capsys, monkeypatch) -> None:
    import json

    monkeypatch.chdir(tmp_path)
    assert main(command) == 2
    doc = json.loads(capsys.readouterr().out)
    assert doc["error"] == "invalid input" and doc["problems"]
