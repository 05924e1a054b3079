"""``sandy pnp check|run|compile`` (docs/cli.md): JSON fields, statuses, exit codes."""

import contextlib
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from kbengine.app.cli import main

DATA = Path(__file__).parent / "data"


def sandy(*args: str) -> subprocess.CompletedProcess[str]:
    """Run ``sandy pnp ARGS`` in this process (the console script's entry point)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(["pnp", *args])
        except SystemExit as exc:
            code = int(exc.code or 0)
    return subprocess.CompletedProcess(args, code, out.getvalue(), err.getvalue())


def test_the_console_script_runs_pnp_check_in_a_subprocess() -> None:
    r = subprocess.run([sys.executable, "-m", "kbengine", "pnp", "check",
                        str(DATA / "jarp_interrupt.pnml"), "--json"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0 and json.loads(r.stdout)["safe"] is True


@pytest.fixture(scope="module")
def compiled(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("cli")
    (d / "plan.txt").write_text("goto(platform_a)\nsearch(sd1,platform_a)\npick(sd1,platform_a)\n")
    (d / "plan.er").write_text("*if* action_failed *during* pick *do* fail_plan\n")
    r = sandy("compile", str(d / "plan.txt"), "--rules", str(d / "plan.er"), "-o",
              str(d / "plan.pnml"), "--sensing", "search(sd1,platform_a)=on(sd1,platform_a)",
              "--dot", str(d / "plan.dot"))
    assert r.returncode == 0, r.stderr
    return d


def test_compile_writes_pnml_and_dot(compiled) -> None:
    assert "<pnml>" in (compiled / "plan.pnml").read_text()
    assert (compiled / "plan.dot").read_text().startswith("digraph")


def test_compile_without_output_prints_pnml(compiled) -> None:
    r = sandy("compile", str(compiled / "plan.txt"))
    assert r.returncode == 0 and r.stdout.startswith("<?xml")


def test_check_json_has_the_spec_fields(compiled) -> None:
    r = sandy("check", str(compiled / "plan.pnml"), "--json")
    assert r.returncode == 0, r.stdout
    data = json.loads(r.stdout)
    for key in ("places", "transitions", "actions", "conditions", "safe", "goal_reachable",
                "dead_transitions", "problems"):
        assert key in data
    assert data["safe"] and data["goal_reachable"] and data["problems"] == []
    assert data["conditions"] == ["on(sd1,platform_a)"]


def test_check_of_a_failing_net_exits_1(tmp_path) -> None:
    (tmp_path / "p.txt").write_text("a; < c ? b : d ? e >\n")
    sandy("compile", str(tmp_path / "p.txt"), "-o", str(tmp_path / "p.pnml"))
    r = sandy("check", str(tmp_path / "p.pnml"), "--json")
    assert r.returncode == 1 and json.loads(r.stdout)["problems"]


def _run(path: Path, outcomes: dict | None, tmp_path: Path, *extra: str) -> tuple[int, dict]:
    args = ["run", str(path), "--json", *extra]
    if outcomes is not None:
        (tmp_path / "o.json").write_text(json.dumps(outcomes))
        args += ["--outcomes", str(tmp_path / "o.json")]
    r = sandy(*args)
    assert "Traceback" not in r.stderr
    return r.returncode, json.loads(r.stdout)


def test_run_statuses_goal_fail_stuck_timeout(compiled, tmp_path) -> None:
    plan = compiled / "plan.pnml"
    code, out = _run(plan, {"actions": {"goto": 2}, "conditions": {"on(sd1,platform_a)": True}},
                     tmp_path)
    assert (code, out["status"]) == (0, "goal") and out["fired"][-1] == "pick(sd1,platform_a).end"
    assert out["steps"] == 5
    code, out = _run(plan, {"actions": {"pick(sd1,platform_a)": "fail"},
                            "conditions": {"on(sd1,platform_a)": True}}, tmp_path)
    assert (code, out["status"]) == (1, "fail") and out["fired"][-1] == "pick(sd1,platform_a).fail"
    code, out = _run(plan, {"actions": {"goto": 50}}, tmp_path, "--max-steps", "10")
    assert (code, out["status"]) == (1, "timeout")
    (tmp_path / "stuck.pnml").write_text(
        "<pnml><net id='n'><place id='i'><name><value>init</value></name><initialMarking>"
        "<value>1</value></initialMarking></place><place id='g'><name><value>goal</value>"
        "</name></place><place id='x'/><transition id='t'/><arc id='a' source='i' target='t'/>"
        "<arc id='b' source='x' target='t'/><arc id='c' source='t' target='g'/></net></pnml>")
    code, out = _run(tmp_path / "stuck.pnml", None, tmp_path)
    assert (code, out["status"]) == (1, "stuck")


def test_run_conditions_per_step(tmp_path) -> None:
    code, out = _run(DATA / "pnpgen_sensing.pnml",
                     {"conditions": {"saidyes": [False, True]}}, tmp_path)
    assert out["status"] == "goal" and out["fired"][-1] == "bye_h2.end"


def test_run_writes_a_deterministic_trace(compiled, tmp_path) -> None:
    traces = []
    for k in range(2):
        sandy("run", str(compiled / "plan.pnml"), "--trace", str(tmp_path / f"t{k}.jsonl"))
        traces.append((tmp_path / f"t{k}.jsonl").read_text())
    assert traces[0] == traces[1] and traces[0].count("\n") > 3


@pytest.mark.parametrize(
    ("args", "content"),
    [
        (("check",), "<pnml><net><place id='a'></net>"),
        (("check",), "<pnml><net id='n'><place id='a'/><transition id='t'/>"
                     "<arc id='x' source='t' target='nowhere'/></net></pnml>"),
        (("run",), "not xml at all"),
    ],
)
def test_bad_pnml_exits_2_with_one_clear_line(args, content, tmp_path) -> None:
    path = tmp_path / "bad.pnml"
    path.write_text(content)
    r = sandy(*args, str(path))
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and str(path) in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_bad_outcomes_and_bad_plans_exit_2(compiled, tmp_path) -> None:
    (tmp_path / "o.json").write_text('{"actions": {"goto": "maybe"}}')
    r = sandy("run", str(compiled / "plan.pnml"), "--outcomes", str(tmp_path / "o.json"))
    assert r.returncode == 2 and "actions.goto" in r.stderr
    (tmp_path / "bad.txt").write_text("a; < c ? b\n")
    r = sandy("compile", str(tmp_path / "bad.txt"))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    (tmp_path / "bad.er").write_text("*if* x *during* a *do* r; explode\n")
    r = sandy("compile", str(compiled / "plan.txt"), "--rules", str(tmp_path / "bad.er"))
    assert r.returncode == 2 and "bad.er:1" in r.stderr
    r = sandy("check", str(tmp_path / "missing.pnml"))
    assert r.returncode == 2


def test_compile_refuses_words_that_are_not_one_action_and_names_the_file(tmp_path) -> None:
    plan = tmp_path / "words.txt"
    plan.write_text("goto kitchen; pick mug\n")
    r = sandy("compile", str(plan), "-o", str(tmp_path / "w.pnml"))
    assert r.returncode == 2 and not (tmp_path / "w.pnml").exists()
    assert f"{plan}: 'goto kitchen' is 2 words" in r.stderr and "goto(kitchen)" in r.stderr
    assert "Traceback" not in r.stderr


def test_run_refuses_outcomes_for_actions_or_conditions_the_net_lacks(compiled, tmp_path) -> None:
    for doc, field in (({"actions": {"gotoo": "fail"}}, "actions.gotoo"),
                       ({"conditions": {"on(sd1,platform_z)": True}}, "conditions.on(sd1,platform_z)")):
        outcomes = tmp_path / "o.json"
        outcomes.write_text(json.dumps(doc))
        r = sandy("run", str(compiled / "plan.pnml"), "--outcomes", str(outcomes))
        assert r.returncode == 2 and f"{outcomes}: {field}" in r.stderr, r.stderr
    outcomes.write_text(json.dumps({"actions": {"pick": "fail", "goto(platform_a)": 2}}))
    assert sandy("run", str(compiled / "plan.pnml"), "--outcomes", str(outcomes)).returncode == 1


def test_deeply_nested_outcomes_are_refused(compiled, tmp_path) -> None:
    outcomes = tmp_path / "deep.json"
    outcomes.write_text("[" * 100000 + "]" * 100000)
    r = sandy("run", str(compiled / "plan.pnml"), "--outcomes", str(outcomes))
    assert r.returncode == 2 and "nested too deeply" in r.stderr


@pytest.mark.parametrize(("plan", "rules", "message"), [
    ("{" * 3000 + "a" + "}" * 3000, None, "blocks nested 3000 levels deep"),
    ("goto(a)", "*if* " + "(not " * 3000 + "x" + ")" * 3000 + " *during* goto *do* skip_action",
     "guard nested 3000 levels deep"),
    ("goto(a)", b"\xff\xfe\x00binary", "not UTF-8 text"),
])
def test_hostile_plans_and_rules_exit_2_with_a_message(tmp_path, plan, rules, message) -> None:
    (tmp_path / "p.txt").write_text(plan)
    args = ["compile", str(tmp_path / "p.txt"), "-o", str(tmp_path / "p.pnml")]
    if rules is not None:
        path = tmp_path / "r.er"
        path.write_bytes(rules) if isinstance(rules, bytes) else path.write_text(rules)
        args += ["--rules", str(path)]
    r = sandy(*args)
    assert r.returncode == 2 and message in r.stderr and "Traceback" not in r.stderr
