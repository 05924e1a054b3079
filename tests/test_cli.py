"""The ``sandy`` command's contract: help, exit codes, one-line errors."""

import subprocess
import sys


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "kbengine", *args], capture_output=True, text=True)


def test_help_lists_every_subcommand_and_exits_zero() -> None:
    result = run("--help")
    assert result.returncode == 0
    for name in ("demo", "run", "repl", "parse", "ground", "plan", "qsr", "pnp", "map", "kb", "experiment"):
        assert name in result.stdout


def test_unknown_subcommand_is_a_usage_error_without_traceback() -> None:
    result = run("fly-to-the-moon")
    assert result.returncode == 2
    assert "Traceback" not in result.stderr
