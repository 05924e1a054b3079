"""``sandy qsr`` (docs/cli.md): scenes from JSON, QSRlib traces in the golden format."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from kbengine.app.cli import main
from tests.qsr.conftest import GOLDEN

SCENE = {
    "objects": [
        {"name": "table", "x": 0, "y": 0, "w": 2, "l": 1, "heading": 90},
        {"name": "cup", "x": 0.2, "y": 0.1, "w": 0.2, "l": 0.2},
        {"name": "chair", "x": -3, "y": 0, "w": 0.5, "l": 0.5},
    ]
}


def _run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(["qsr", *argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize(("data", "calc"), [("data1", "rcc8"), ("data1", "ra"), ("data4", "tpcc")])
def test_qsrlib_csv_output_is_the_golden_file(capsys, data, calc):
    code, out, err = _run(capsys, "--qsrlib-csv", str(GOLDEN / f"{data}.csv"), "--calculi", calc)
    assert code == 0 and err == ""
    assert out == (GOLDEN / f"{data}_{calc}_defaults.txt").read_text()


def test_diff_against_the_golden_file_is_empty(tmp_path):
    out = tmp_path / "ours.txt"
    with out.open("w") as fh:
        proc = subprocess.run(
            [sys.executable, "-m", "kbengine", "qsr", "--qsrlib-csv", str(GOLDEN / "data1.csv"),
             "--calculi", "cardir"],
            stdout=fh, stderr=subprocess.PIPE, text=True, check=False,
        )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    diff = subprocess.run(
        ["diff", str(out), str(GOLDEN / "data1_cardir_defaults.txt")],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert (diff.returncode, diff.stdout) == (0, "")


def test_argd_option_sets_the_bands(capsys):
    code, out, _ = _run(
        capsys, "--qsrlib-csv", str(GOLDEN / "data1.csv"), "--calculi", "argd",
        "--argd", "touching=3,apart=100",
    )  # fmt: skip
    lines = json.loads(out)
    assert code == 0 and lines[0] == "1.0,o1,o2,{'argd': 'apart'}"  # centres 4.24 apart
    assert {line.split("'")[3] for line in lines} == {"touching", "apart"}


def test_scene_json_relates_every_ordered_pair(capsys, tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    code, out, err = _run(capsys, str(path), "--calculi", "rcc8,intrinsic4,support", "--json")
    assert code == 0 and err == ""
    doc = json.loads(out)
    pairs = {(r["a"], r["b"]): r for r in doc["relations"]}
    assert len(pairs) == 6
    assert pairs[("cup", "table")]["rcc8"] == "ntpp"
    assert pairs[("table", "cup")]["rcc8"] == "ntppi"
    assert pairs[("cup", "table")]["support"] == "on"
    assert pairs[("chair", "table")]["intrinsic4"] == "left"
    assert pairs[("table", "chair")]["intrinsic4"] is None  # the chair has no heading


def test_scene_ternary_calculi_give_triples(capsys, tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps({**SCENE, "options": {"calculi": ["tpcc", "between"]}}))
    code, out, _ = _run(capsys, str(path), "--json")
    triples = json.loads(out)["relations"]
    assert code == 0 and len(triples) == 6
    assert all({"a", "b", "c", "tpcc", "between"} <= set(t) for t in triples)


def test_scene_text_output_one_line_per_pair(capsys, tmp_path):
    path = tmp_path / "scene.json"
    path.write_text(json.dumps(SCENE))
    code, out, _ = _run(capsys, str(path), "--calculi", "rcc8,cardir")
    assert code == 0
    assert out.splitlines()[0] == "table,cup: rcc8=ntppi cardir=sw"
    assert len(out.splitlines()) == 6


@pytest.mark.parametrize(
    ("content", "argv", "message"),
    [
        ("{not json", ["--json"], "invalid JSON"),
        (json.dumps({"objects": [{"name": "a", "x": 0, "y": 0, "w": 1, "l": 1}]}), [], "at least 2"),
        (json.dumps({"objects": [{"name": "a", "x": 0, "y": 0, "w": -1, "l": 1},
                                 {"name": "b", "x": 0, "y": 0, "w": 1, "l": 1}]}), [], "objects[0].w"),
        (json.dumps({"objects": [{"name": "A", "x": 0, "y": 0, "w": 1, "l": 1},
                                 {"name": "b", "x": 0, "y": 0, "w": 1, "l": 1}]}), [], "objects[0].name"),
        (json.dumps(SCENE), ["--calculi", "rcc9"], "unknown calculus 'rcc9'"),
        (json.dumps({**SCENE, "options": {"projection": {"neutral": -1}}}),
         ["--calculi", "projection"], "neutral"),
        (json.dumps({**SCENE, "options": {"observer": "robot"}}), [], "options: unknown key"),
        (json.dumps({**SCENE, "options": {"reld": {"nearish": 1}}}), ["--calculi", "reld"],
         "options.reld"),
    ],
)  # fmt: skip
def test_bad_scene_input_exits_2_with_one_message(capsys, tmp_path, content, argv, message):
    path = tmp_path / "scene.json"
    path.write_text(content)
    code, out, err = _run(capsys, str(path), *argv)
    # --json prints a JSON document, errors included (docs/cli.md); otherwise stdout is empty
    assert code == 2 and (json.loads(out)["error"] if "--json" in argv else out == "")
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize(
    ("csv_text", "argv", "message"),
    [
        ("o1,x1,y1,w1,l1\no1,1,2,3\n", ["--calculi", "rcc8"], ":2: 4 fields"),
        ("o1,x1,y1,w1,l1,o2,x2,y2,w2,l2\no1,1,2,3,4,o2,1,1,z,1\n", ["--calculi", "rcc8"], "w2"),
        ("a,b,c\n", ["--calculi", "rcc8"], "header"),
        ("o1,x1,y1,w1,l1,o2,x2,y2,w2,l2\no1,1,2,3,4,o2,1,1,1,1\n", ["--calculi", "rcc8,tpcc"],
         "binary and ternary"),
        ("o1,x1,y1,w1,l1,o2,x2,y2,w2,l2\no1,1,2,3,4,o2,1,1,1,1\n", [], "needs --calculi"),
    ],
)  # fmt: skip
def test_bad_qsrlib_input_exits_2(capsys, tmp_path, csv_text, argv, message):
    path = tmp_path / "trace.csv"
    path.write_text(csv_text)
    code, out, err = _run(capsys, "--qsrlib-csv", str(path), *argv)
    assert code == 2 and out == "" and message in err and "Traceback" not in err


def test_usage_errors_exit_2(capsys, tmp_path):
    assert _run(capsys)[0] == 2
    assert _run(capsys, str(tmp_path / "missing.json"))[0] == 2
    code, _, err = _run(capsys, "x.json", "--qsrlib-csv", "y.csv", "--calculi", "rcc8")
    assert code == 2 and "not both" in err


def test_help_documents_the_output_format(capsys):
    with pytest.raises(SystemExit) as info:
        main(["qsr", "--help"])
    out = capsys.readouterr().out
    assert info.value.code == 0
    assert "NO trailing newline" in out and "diff" in out and "tpcc" in out


def test_list_names_every_calculus_and_marks_the_qsrlib_ones(capsys):
    import qsr

    code, out, _ = _run(capsys, "--list")
    assert code == 0
    heads = [line.split(" ")[0] for line in out.splitlines() if not line.startswith(" ")]
    assert heads == list(qsr.CALCULI)
    assert "tpcc (3-ary) [QSRlib]" in out and "reld (2-ary):" in out
