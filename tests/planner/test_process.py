"""planner.process and planner.downward: forked planner work under a timeout leaves no
process behind, and Fast Downward without its driver plans exactly as the driver does."""

from __future__ import annotations

import os
import select
import time
from pathlib import Path

import pytest

import planner
from planner import downward
from planner.process import run_forked, run_process
from tests.planner.examples import SOLVABLE, UNSOLVABLE
from tests.planner.test_solve import FAST_DOWNWARD, _children_of_this_process

LINUX = pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def test_a_forked_function_returns_its_exit_code_and_output() -> None:
    def work() -> int:
        print("translated")
        return 12

    outcome = run_forked(work, 10)
    assert (outcome.returncode, outcome.timed_out) == (12, False)
    assert outcome.stdout.strip() == "translated"


def test_an_exception_in_the_child_is_exit_code_70_with_its_traceback() -> None:
    def work() -> int:
        raise RuntimeError("the translator broke")

    outcome = run_forked(work, 10)
    assert outcome.returncode == 70
    assert "RuntimeError: the translator broke" in outcome.stdout


@LINUX
def test_timeout_stops_the_forked_child_and_its_children(tmp_path: Path) -> None:
    marker = tmp_path / "pids"

    def work() -> int:
        import subprocess

        child = subprocess.Popen(["sleep", "30"])
        marker.write_text(f"{os.getpid()} {child.pid}")
        time.sleep(30)
        return 0

    outcome = run_forked(work, 0.5)
    assert outcome.timed_out and outcome.returncode is None
    assert _children_of_this_process() == []
    assert not any(_alive(int(pid)) for pid in marker.read_text().split())


@LINUX
def test_an_interrupt_while_waiting_still_stops_the_child(monkeypatch: pytest.MonkeyPatch,
                                                         tmp_path: Path) -> None:
    marker = tmp_path / "pid"

    def work() -> int:
        marker.write_text(str(os.getpid()))
        time.sleep(30)
        return 0

    real = select.select

    def interrupted(*args: object) -> object:
        while not marker.exists():
            time.sleep(0.01)
        monkeypatch.setattr(select, "select", real)
        raise KeyboardInterrupt

    monkeypatch.setattr(select, "select", interrupted)
    with pytest.raises(KeyboardInterrupt):
        run_forked(work, 60)
    assert _children_of_this_process() == []
    assert not _alive(int(marker.read_text()))


def test_run_process_reads_stdin_from_a_file(tmp_path: Path) -> None:
    source = tmp_path / "in.txt"
    source.write_text("begin_version\n")
    outcome = run_process(["cat"], 10, stdin=source)
    assert outcome.stdout == "begin_version\n"


@FAST_DOWNWARD
@pytest.mark.parametrize("engine", ["fast-downward", "fast-downward-opt"])
@pytest.mark.parametrize("example", [*SOLVABLE, *UNSOLVABLE], ids=lambda e: e.name)
def test_without_the_driver_fast_downward_writes_the_drivers_plan(
    example: object, engine: str, tmp_path: Path
) -> None:
    task = planner.build_task(example.snapshot, example.goals, prune=True)  # type: ignore[attr-defined]
    spec = planner.ENGINES[engine]
    answers = {}
    for way in ("driver", "direct"):
        folder = tmp_path / way
        domain, problem = planner.pddl_io.write_task(task, folder)
        plan = folder / "plan.txt"
        if way == "driver":
            outcome = run_process(spec.command(domain, problem, plan), 60, cwd=folder)
        else:
            outcome = downward.run(engine, task, domain, problem, plan, 60)
        answers[way] = (outcome.returncode, plan.read_text() if plan.exists() else None)
    assert answers["direct"] == answers["driver"]


def test_the_lama_search_options_are_the_drivers_alias() -> None:
    options = downward.search_options("fast-downward")
    assert options[0] == "--search" and "lazy_greedy" in options[1]
    assert downward.search_options("fast-downward-opt") == ("--search", "astar(lmcut())")
