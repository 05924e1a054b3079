"""planner.solve: every engine on the shared examples, statuses as values, timeouts."""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import planner
from planner import PlanStatus, Snapshot, check_actions, parse_action, solve
from planner.simplify import simulate
from tests.planner.examples import SOLVABLE, UNSOLVABLE, Example, office

solve_module = importlib.import_module("planner.solve")  # planner.solve is the function
ENGINES = planner.available_engines()
FAST_DOWNWARD = pytest.mark.skipif(
    "fast-downward" not in ENGINES, reason="Fast Downward is not installed"
)


def _reaches_goal(example: Example, steps: list[str]) -> bool:
    """An independent check of a plan: our own STRIPS simulation, not UP's validator."""
    task = planner.build_task(example.snapshot, example.goals)
    plan = planner.plan_from_actions(task, steps)
    pddl_steps = [
        (i.action.name, tuple(str(a.object().name) for a in i.actual_parameters))
        for i in plan.actions
    ]
    outcome = simulate(task.initial_facts, pddl_steps)
    return outcome is not None and all(goal in outcome[0] for goal in task.supported_goals)


@pytest.mark.parametrize("example", SOLVABLE, ids=lambda e: e.name)
def test_known_plans_of_the_examples_are_valid(example: Example) -> None:
    assert check_actions(example.snapshot, example.goals, example.valid_plan) is None
    assert _reaches_goal(example, list(example.valid_plan))


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("example", SOLVABLE, ids=lambda e: e.name)
def test_every_engine_finds_the_natural_plan(example: Example, engine: str) -> None:
    result = solve(example.snapshot, example.goals, engine=engine, timeout=30)
    assert result.status is PlanStatus.SOLVED, result.reason
    assert result.planner == engine
    assert result.reason is None
    if example.natural is not None:
        assert tuple(result.steps) == example.natural
    else:
        assert len(result.actions) == example.optimal_length
    assert _reaches_goal(example, result.steps)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("example", UNSOLVABLE, ids=lambda e: e.name)
def test_unsolvable_goals_are_a_status_with_the_reason(example: Example, engine: str) -> None:
    result = solve(example.snapshot, example.goals, engine=engine, timeout=30)
    assert result.status is PlanStatus.UNSOLVABLE
    assert result.actions == []
    assert result.reason
    for phrase in example.notes:
        assert phrase in result.reason


def test_plan_result_uses_the_contract_action_form() -> None:
    example = SOLVABLE[0]
    result = solve(example.snapshot, example.goals, engine="pyperplan")
    assert result.actions[0] == ("goto", ("platform_a",))
    assert result.actions == [parse_action(step) for step in result.steps]
    assert result.to_dict()["plan"] == list(example.natural or ())
    assert result.to_dict()["status"] == "solved"
    assert result.time_s > 0


def test_goals_may_be_given_as_text() -> None:
    example = SOLVABLE[0]
    result = solve(example.snapshot, ["held_by(sd1, daniele)"], engine="pyperplan")
    assert tuple(result.steps) == example.natural


def test_search_replans_to_the_next_candidate_when_the_kb_drops_one() -> None:
    both = office(("maybe_on", "sd1", "platform_a"), ("maybe_on", "sd1", "platform_b"))
    goals = [("held_by", "sd1", "daniele")]
    first = solve(both, goals, engine="pyperplan")
    searched = first.actions[1][1][1]
    assert first.actions[1][0] == "search" and searched in ("platform_a", "platform_b")
    both.facts.discard(("maybe_on", "sd1", searched))
    both.facts.add(("robot_at", searched))
    both.facts.discard(("robot_at", "start"))
    second = solve(both, goals, engine="pyperplan")
    other = "platform_b" if searched == "platform_a" else "platform_a"
    assert second.steps == [f"goto({other})", f"search(sd1, {other})", f"pick(sd1, {other})",
                            "goto(daniele)", "handover(sd1, daniele)"]


def test_unsupported_goal_predicate_is_a_status() -> None:
    result = solve(office(), [("near", "robot", "platform_a")], engine="pyperplan")
    assert result.status is PlanStatus.UNSUPPORTED
    assert "near(robot, platform_a)" in (result.reason or "")


def test_unknown_object_in_goal_is_a_clear_planning_error() -> None:
    with pytest.raises(planner.GoalError, match="unknown object 'sd9'") as info:
        solve(office(), [("held_by", "sd9", "daniele")])
    assert isinstance(info.value, ValueError)
    assert isinstance(info.value, planner.PlanningError)


def test_ill_typed_goal_is_a_planning_error() -> None:
    with pytest.raises(planner.GoalError, match="expected type person"):
        solve(office(), [("held_by", "sd1", "platform_a")])


@pytest.mark.parametrize("timeout", [0, -1, float("nan"), float("inf"), "5", True])
def test_bad_timeouts_are_rejected(timeout: object) -> None:
    with pytest.raises(planner.PlanningValueError, match="timeout"):
        solve(office(), [("robot_at", "platform_a")], timeout=timeout)  # type: ignore[arg-type]


def test_unknown_engine_is_rejected_with_the_known_names() -> None:
    with pytest.raises(planner.UnknownEngineError, match="fast-downward"):
        solve(office(), [("robot_at", "platform_a")], engine="lama")


def test_missing_fast_downward_falls_back_to_pyperplan(monkeypatch: pytest.MonkeyPatch,
                                                       tmp_path: Path) -> None:
    monkeypatch.setattr(solve_module, "_fast_downward_root", lambda: tmp_path / "none")
    result = solve(office(), [("robot_at", "platform_a")], engine="fast-downward")
    assert result.status is PlanStatus.SOLVED
    assert result.planner == "pyperplan"
    assert any("fast-downward is not available" in note for note in result.notes)
    without = solve(office(), [("robot_at", "platform_a")], fallback=False)
    assert without.status is PlanStatus.ERROR
    assert "not available" in (without.reason or "")


def test_workdir_keeps_the_files_the_planner_read(tmp_path: Path) -> None:
    example = SOLVABLE[0]
    solve(example.snapshot, example.goals, engine="pyperplan", workdir=tmp_path)
    assert (tmp_path / "domain.pddl").read_text() == planner.pddl_texts(
        example.snapshot, example.goals)[0]
    assert "(held_by sd1 daniele)" in (tmp_path / "problem.pddl").read_text()


@FAST_DOWNWARD
def test_optimal_engine_returns_an_optimal_plan() -> None:
    example = next(e for e in SOLVABLE if e.name == "two_goals")
    result = solve(example.snapshot, example.goals, engine="fast-downward-opt", simplify=False)
    assert result.status is PlanStatus.SOLVED
    assert len(result.actions) == example.optimal_length


def _scripted_engine(monkeypatch: pytest.MonkeyPatch, plan_text: str) -> None:
    """Replace pyperplan by a child process that writes ``plan_text`` as its plan."""

    def command(domain: Path, problem: Path, plan: Path) -> list[str]:
        return [sys.executable, "-c", f"open({str(plan)!r}, 'w').write({plan_text!r})"]

    spec = planner.ENGINES["pyperplan"]
    fake = planner.EngineSpec("pyperplan", spec.description, False, command,
                              lambda problem, plan: plan, lambda: None, spec.no_plan)
    monkeypatch.setattr(solve_module, "ENGINES", dict(planner.ENGINES, pyperplan=fake))


def test_redundant_steps_are_removed_and_noted(monkeypatch: pytest.MonkeyPatch) -> None:
    _scripted_engine(monkeypatch, "(goto start daniele)\n(goto daniele platform_a)\n; cost 2\n")
    result = solve(office(), [("robot_at", "platform_a")], engine="pyperplan", prune=False)
    assert result.steps == ["goto(platform_a)"]
    assert any("removed 1 redundant step" in note for note in result.notes)
    kept = solve(office(), [("robot_at", "platform_a")], engine="pyperplan", simplify=False,
                 prune=False)
    assert kept.steps == ["goto(daniele)", "goto(platform_a)"]


def test_an_invalid_plan_from_an_engine_is_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    _scripted_engine(monkeypatch, "(goto start daniele)\n")
    result = solve(office(), [("robot_at", "platform_a")], engine="pyperplan", prune=False)
    assert result.status is PlanStatus.ERROR
    assert "failed validation" in (result.reason or "")
    assert result.actions == []


def test_an_unreadable_plan_from_an_engine_is_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    _scripted_engine(monkeypatch, "(teleport start platform_a)\n")
    result = solve(office(), [("robot_at", "platform_a")], engine="pyperplan")
    assert result.status is PlanStatus.ERROR
    assert "teleport" in (result.reason or "")


# -- timeouts and child processes -----------------------------------------------------------


def _processes_in(folder: Path) -> list[int]:
    """Processes running in ``folder`` or naming it on their command line (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cwd = os.readlink(entry / "cwd")
            cmdline = (entry / "cmdline").read_bytes().decode(errors="replace")
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if state != "Z" and (cwd == str(folder) or str(folder) in cmdline):
            found.append(int(entry.name))
    return found


def _children_of_this_process() -> list[int]:
    children = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == os.getpid():
                children.append(int(entry.name))
    return children


def big_fetch_task(size: int) -> tuple[Snapshot, list[tuple[str, ...]]]:
    """``size`` places and items, every item a candidate on every place; fetch them all."""
    objects = {f"place_{i}": "platform" for i in range(size)}
    objects.update({f"item_{i}": "tool" for i in range(size)})
    objects.update(start="room", daniele="person")
    facts = {("robot_at", "start")}
    facts |= {("maybe_on", f"item_{i}", f"place_{j}") for i in range(size) for j in range(size)}
    goals = [("on", f"item_{i}", f"place_{(i + 1) % size}") for i in range(size)]
    types = {"platform": "place", "room": "place", "tool": "item"}
    return Snapshot(types, objects, facts), goals


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("engine", ENGINES)
def test_timeout_stops_the_planner_and_leaves_no_process(engine: str, tmp_path: Path) -> None:
    snapshot, goals = big_fetch_task(60)
    result = solve(snapshot, goals, engine=engine, timeout=1.0, workdir=tmp_path)
    assert result.status is PlanStatus.TIMEOUT
    assert "found no plan within the time limit of 1 s" in (result.reason or "")
    assert result.actions == []
    assert _processes_in(tmp_path) == []
    assert _children_of_this_process() == []


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_run_process_kills_grandchildren_on_timeout(tmp_path: Path) -> None:
    script = "import subprocess, time; subprocess.Popen(['sleep', '30']); time.sleep(30)"
    outcome = solve_module.run_process([sys.executable, "-c", script], 0.5, cwd=tmp_path)
    assert outcome.timed_out
    assert outcome.returncode is None
    assert _processes_in(tmp_path) == []
    assert _children_of_this_process() == []


def test_run_process_reports_exit_code_and_output(tmp_path: Path) -> None:
    script = "import sys; print('plan'); print('oops', file=sys.stderr); sys.exit(12)"
    outcome = solve_module.run_process([sys.executable, "-c", script], 10, cwd=tmp_path)
    assert (outcome.returncode, outcome.timed_out) == (12, False)
    assert outcome.stdout.strip() == "plan" and outcome.stderr.strip() == "oops"


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_an_interrupt_while_planning_still_cleans_up(monkeypatch: pytest.MonkeyPatch,
                                                      tmp_path: Path) -> None:
    import subprocess

    real = subprocess.Popen.communicate

    def interrupted(self: subprocess.Popen[bytes], timeout: float | None = None) -> object:
        if timeout is not None and timeout > 5:
            raise KeyboardInterrupt
        return real(self, timeout=timeout)

    monkeypatch.setattr(subprocess.Popen, "communicate", interrupted)
    with pytest.raises(KeyboardInterrupt):
        solve_module.run_process(["sleep", "30"], 60, cwd=tmp_path)
    assert _processes_in(tmp_path) == []
    assert _children_of_this_process() == []


@st.composite
def random_tasks(draw: st.DrawFn) -> tuple[Snapshot, list[tuple[str, ...]]]:
    """Small random offices: items on, in or maybe on places; one or two goals."""
    places = [f"platform_{i}" for i in range(draw(st.integers(2, 4)))]
    items = [f"item_{i}" for i in range(draw(st.integers(1, 3)))]
    objects = {p: "platform" for p in places} | {i: "tool" for i in items}
    objects |= {"box_1": "box", "daniele": "researcher", "start": "room"}
    holders = [*places, "box_1"]
    facts: set[tuple[str, ...]] = {("robot_at", draw(st.sampled_from(["start", *places])))}
    for item in items:
        kind = draw(st.sampled_from(["on", "in", "maybe_on", "maybe_in", "held_by", "none"]))
        if kind in ("on", "maybe_on"):
            facts.add((kind, item, draw(st.sampled_from(places))))
        elif kind in ("in", "maybe_in"):
            facts.add((kind, item, "box_1"))
        elif kind == "held_by":
            facts.add(("held_by", item, "daniele"))
    goal_facts = st.one_of(
        st.tuples(st.just("held_by"), st.sampled_from(items), st.just("daniele")),
        st.tuples(st.just("on"), st.sampled_from(items), st.sampled_from(places)),
        st.tuples(st.just("in"), st.sampled_from(items), st.just("box_1")),
        st.tuples(st.just("robot_at"), st.sampled_from(holders)),
    )
    goals = draw(st.lists(goal_facts, min_size=1, max_size=2, unique=True))
    types = {"platform": "place", "room": "place", "tool": "item", "box": "container",
             "researcher": "person"}
    return Snapshot(types, objects, facts), goals


@FAST_DOWNWARD
@settings(max_examples=6, derandomize=True, deadline=None)
@given(random_tasks())
def test_engines_agree_on_random_tasks_and_their_plans_validate(
    task: tuple[Snapshot, list[tuple[str, ...]]],
) -> None:
    snapshot, goals = task
    results = {engine: solve(snapshot, goals, engine=engine, timeout=30)
               for engine in ("fast-downward", "fast-downward-opt", "pyperplan")}
    statuses = {result.status for result in results.values()}
    assert len(statuses) == 1 and statuses <= {PlanStatus.SOLVED, PlanStatus.UNSOLVABLE}
    for result in results.values():
        if result.solved:
            assert check_actions(snapshot, goals, result.actions) is None
            assert len(result.actions) >= len(results["fast-downward-opt"].actions)


def test_an_engine_that_cannot_start_is_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    spec = planner.ENGINES["pyperplan"]
    broken = planner.EngineSpec("pyperplan", spec.description, False,
                                lambda d, p, plan: ["/nonexistent/planner"], spec.plan_file,
                                lambda: None, spec.no_plan)
    monkeypatch.setattr(solve_module, "ENGINES", dict(planner.ENGINES, pyperplan=broken))
    result = solve(office(), [("robot_at", "platform_a")], engine="pyperplan")
    assert result.status is PlanStatus.ERROR
    assert "cannot start pyperplan" in (result.reason or "")


def test_an_old_plan_is_invalid_once_the_kb_drops_the_searched_candidate() -> None:
    before = next(e for e in SOLVABLE if e.name == "fetch_unseen_screwdriver")
    after = next(e for e in SOLVABLE if e.name == "fetch_after_failed_search")
    reason = check_actions(after.snapshot, after.goals, before.valid_plan)
    assert reason is not None and "search(sd1, platform_a)" in reason
    assert check_actions(after.snapshot, after.goals, after.valid_plan) is None
