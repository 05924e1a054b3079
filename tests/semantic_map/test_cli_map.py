"""``sandy map info|abstract|compare`` (docs/cli.md)."""

from __future__ import annotations

import json
from pathlib import Path

from shapely.geometry import box

from kbengine.app.cli import main
from kbengine.semantic_map.events import Event
from kbengine.semantic_map.model import SemanticMap
from kbengine.semantic_map.phi_ism import process_event
from tests.semantic_map.conftest import make_kb, make_metric

DATA = Path(__file__).parent / "data"


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_map_info_json(capsys):
    code, out, _ = run(capsys, "map", "info", str(DATA / "floor.yaml"), "--json")
    info = json.loads(out)
    assert code == 0
    assert {k: info[k] for k in ("width", "height", "resolution", "origin")} == {
        "width": 240, "height": 180, "resolution": 0.05, "origin": [-0.5, -0.5, 0.0]}
    assert info["free"] + info["occupied"] + info["unknown"] == 240 * 180


def test_map_abstract_json_and_png(capsys, tmp_path):
    png = tmp_path / "a.png"
    code, out, _ = run(capsys, "map", "abstract", str(DATA / "floor.yaml"), "--method", "agrid", "--png", str(png),
                       "--entities", str(DATA / "floor_entities.json"), "--json")
    result = json.loads(out)
    assert code == 0 and png.stat().st_size > 0
    assert {"method", "cells", "compression", "seconds"} <= set(result)
    assert result["method"] == "agrid" and 0.9 < result["compression"] < 1.0 and result["entities"] == 7
    code, out, _ = run(capsys, "map", "abstract", str(DATA / "floor.yaml"), "--method", "grid", "--cell-size", "0.25")
    assert code == 0 and out.startswith("grid: ")


def test_bad_input_exits_2_with_one_line(capsys, tmp_path):
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.05\n")
    code, out, err = run(capsys, "map", "info", str(tmp_path / "m.yaml"))
    assert code == 2 and out == "" and "missing field 'origin'" in err and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, "map", "abstract", str(DATA / "floor.yaml"), "--method", "bbox", "--max-cell", "1")
    assert code == 2 and "does not apply" in err
    code, _, err = run(capsys, "map", "compare", str(tmp_path), str(tmp_path))
    assert code == 2 and "not a semantic map folder" in err


def test_map_compare_prints_both_parts(capsys, tmp_path):
    for name, with_table in (("gt", True), ("a", False)):
        kb = make_kb()
        sm = SemanticMap(kb, make_metric())
        process_event(sm, Event("platform", box(1.4, 4.4, 2.6, 5.0), "t", 0, entity="platform_a"))
        if with_table:
            process_event(sm, Event("table", box(4, 2, 5.2, 2.8), "t", 0, entity="table_1"))
        sm.save(tmp_path / name)
        kb.close()
    code, out, _ = run(capsys, "map", "compare", str(tmp_path / "a"), str(tmp_path / "gt"), "--json")
    d = json.loads(out)
    assert code == 0
    assert d["predicates"]["delta"] == ["instance_of(table_1, table)"] and d["geometric"]["missing"] == ["table_1"]
    code, out, _ = run(capsys, "map", "compare", str(tmp_path / "a"), str(tmp_path / "gt"))
    assert code == 0 and "geometric part" in out and "|Delta| = 1" in out and "Delta + instance_of(table_1, table)" in out
