"""The README's CLI tour runs as written, on the files of ``examples/`` (exit 0 each)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from kbengine.app.cli import main

ROOT = Path(__file__).resolve().parents[2]
SKIP = ("run", "repl", "experiment", "demo")  # played elsewhere (bundled scenarios, slow tests)


def tour() -> list[list[str]]:
    """The ``sandy ...`` lines of the README's tour, comments dropped, in order."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = text.split("## A short tour of the CLI", 1)[1].split("```sh", 1)[1].split("```", 1)[0]
    lines = [re.sub(r"\s+#.*$", "", line).strip() for line in block.splitlines()]
    return [shlex.split(line)[1:] for line in lines if line.startswith("sandy ")]


def test_the_tour_uses_only_files_the_repository_has() -> None:
    for args in tour():
        for word in args:
            if word.startswith(("examples/", "scenarios/")) and "*" not in word:
                assert (ROOT / word).exists(), word


@pytest.mark.slow
def test_every_tour_command_exits_0(tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)  # outputs (plan.pnml, out/, ...) land here
    ran = []
    for args in tour():
        if args[0] in SKIP:
            continue
        args = [str(ROOT / a) if a.startswith(("examples/", "scenarios/")) else a for a in args]
        code = main(args)
        captured = capsys.readouterr()
        assert code == 0, (args, captured.err[-500:])
        ran.append(args[0])
    assert {"parse", "ground", "plan", "qsr", "pnp", "map", "kb"} <= set(ran)
