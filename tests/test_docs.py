"""The docs live in the repository: README and docs/ link only to files that a clone has,
and no file points at a development machine's shared folder."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")


@pytest.mark.parametrize("doc", DOCS, ids=[str(d.relative_to(ROOT)) for d in DOCS])
def test_every_relative_link_resolves_inside_the_repository(doc: Path) -> None:
    bad = []
    for target in LINK.findall(doc.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target):
            continue  # a web address
        path = (doc.parent / target).resolve()
        if not path.is_relative_to(ROOT) or not path.exists():
            bad.append(target)
    assert bad == []


def test_the_cli_and_scenario_documents_are_in_docs() -> None:
    assert (ROOT / "docs" / "cli.md").exists() and (ROOT / "docs" / "scenario.md").exists()
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "](docs/cli.md)" in readme and "](docs/scenario.md)" in readme


def test_no_file_points_outside_the_repository() -> None:
    pattern = re.compile(r"\.\./shared|/work/shared|shared/spec/")
    here = Path(__file__).resolve()
    offenders = [
        str(p.relative_to(ROOT))
        for folder in ("kbengine", "qsr", "planner", "sim2d", "prolog", "tests", "docs", "bench")
        for p in (ROOT / folder).rglob("*")
        if p.suffix in {".py", ".md", ".pl", ".toml"} and p != here
        and pattern.search(p.read_text(encoding="utf-8", errors="replace"))
    ] + [n for n in ("README.md", "Makefile") if pattern.search((ROOT / n).read_text())]
    assert offenders == []
