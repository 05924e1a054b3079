"""A test run leaves the checkout as it found it, and every file name is portable.

``make test`` takes a snapshot of the git working tree before the tests and checks it after
them: a test that writes into the repository (instead of ``tmp_path``) or a tracked file
whose name is outside ``[A-Za-z0-9._/+-]`` fails the run. Outside a git checkout (an
unpacked source archive) there is nothing to compare and both steps say so and pass.

    python -m tests.tree_guard snapshot          # prints a snapshot on stdout
    python -m tests.tree_guard check SNAPSHOT    # exit 1 with the differences
"""

from __future__ import annotations

import hashlib
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PORTABLE = re.compile(r"[A-Za-z0-9._/+-]+")
"""A file name a user can type, quote-free, in any shell and on any file system."""


def _git(root: Path, *args: str) -> bytes | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(root), *args], capture_output=True, check=False, timeout=60
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return done.stdout if done.returncode == 0 else None


def in_git_checkout(root: Path = ROOT) -> bool:
    """Whether ``root`` is a git work tree (and git is installed)."""
    return _git(root, "rev-parse", "--is-inside-work-tree") == b"true\n"


def odd_names(root: Path = ROOT) -> list[str]:
    """Tracked and untracked (not ignored) paths whose names are not :data:`PORTABLE`."""
    out = _git(root, "ls-files", "-z", "--cached", "--others", "--exclude-standard") or b""
    names = [n.decode("utf-8", "backslashreplace") for n in out.split(b"\0") if n]
    return sorted(n for n in names if not PORTABLE.fullmatch(n))


def snapshot(root: Path = ROOT) -> str:
    """The state of the working tree: status lines, untracked files and a hash of the diff."""
    status = (_git(root, "status", "--porcelain=v1", "-z", "--untracked-files=all") or b"").split(b"\0")
    diff = _git(root, "diff", "HEAD", "--binary") or b""
    lines = sorted(s.decode("utf-8", "backslashreplace") for s in status if s)
    return "\n".join([f"diff {hashlib.sha256(diff).hexdigest()}", *lines])


def check(before: str, root: Path = ROOT) -> list[str]:
    """What differs from ``before``, plus any non-portable name (empty when all is well)."""
    problems = [f"file name outside [A-Za-z0-9._/+-]: {n!r}" for n in odd_names(root)]
    after = snapshot(root)
    if after != before:
        old, new = set(before.splitlines()), set(after.splitlines())
        changed = sorted(line for line in new - old if not line.startswith("diff "))
        gone = sorted(line for line in old - new if not line.startswith("diff "))
        problems.append("the test run changed the working tree:")
        problems += [f"  now   {line}" for line in changed] + [f"  was   {line}" for line in gone]
        if not changed and not gone:
            problems.append("  (tracked files were modified; see git diff)")
    return problems


def main(argv: list[str], root: Path = ROOT) -> int:
    """Command line: ``snapshot`` or ``check SNAPSHOT`` (of the checkout at ``root``)."""
    if not in_git_checkout(root):
        if argv[:1] == ["check"]:
            print("tree guard: not a git checkout, nothing to check", file=sys.stderr)
        return 0
    if argv[:1] == ["snapshot"]:
        print(snapshot(root))
        return 0
    if argv[:1] == ["check"] and len(argv) == 2:
        problems = check(argv[1], root)
        for p in problems:
            print(f"tree guard: {p}", file=sys.stderr)
        return 1 if problems else 0
    print("usage: python -m tests.tree_guard snapshot | check SNAPSHOT", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
