"""The checkout stays clean and portable (the ``make test`` tree guard, tests/tree_guard.py)."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from tests import tree_guard


def _git(root: Path, *args: str) -> None:
    subprocess.run(["git", "-C", str(root), *args], check=True, capture_output=True)


@pytest.fixture
def repo(tmp_path: Path) -> Path:
    try:
        _git(tmp_path, "init", "-q")
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("git is not installed")
    (tmp_path / "a.txt").write_text("a\n")
    _git(tmp_path, "add", "a.txt")
    _git(tmp_path, "-c", "user.email=t@t", "-c", "user.name=t", "commit", "-qm", "init")
    return tmp_path


def test_every_tracked_name_of_this_checkout_is_portable():
    if not tree_guard.in_git_checkout():
        pytest.skip("not a git checkout")
    assert tree_guard.odd_names() == []


def test_an_untouched_tree_passes(repo: Path):
    assert tree_guard.check(tree_guard.snapshot(repo), repo) == []


@pytest.mark.parametrize(
    "damage",
    [
        lambda r: (r / "new.png").write_bytes(b"x"),
        lambda r: (r / "a.txt").write_text("changed\n"),
        lambda r: (r / "a.txt").unlink(),
    ],
    ids=["new file", "modified", "deleted"],
)
def test_a_written_tree_fails(repo: Path, damage):
    before = tree_guard.snapshot(repo)
    damage(repo)
    assert tree_guard.check(before, repo)


def test_a_change_to_an_already_modified_file_fails(repo: Path):
    (repo / "a.txt").write_text("work in progress\n")
    before = tree_guard.snapshot(repo)
    (repo / "a.txt").write_text("rewritten by a test\n")
    assert any("modified" in p or "changed" in p for p in tree_guard.check(before, repo))


def test_an_odd_name_fails_even_when_it_was_there_before(repo: Path):
    (repo / "\u00c5\x7f.pnml").write_text("<pnml/>")
    before = tree_guard.snapshot(repo)
    problems = tree_guard.check(before, repo)
    assert len(problems) == 1 and "outside [A-Za-z0-9._/+-]" in problems[0]


def test_outside_git_the_guard_passes_and_says_so(tmp_path: Path, capsys):
    if tree_guard.in_git_checkout(tmp_path):
        pytest.skip("the temporary directory is inside a git work tree")
    assert tree_guard.main(["check", "whatever"], tmp_path) == 0
    assert "not a git checkout" in capsys.readouterr().err
