"""The executor: action protocol, firing order, guards, timeouts, traces, monitoring, repair."""

import io

from planner.pnp import (
    ExecutionStatus,
    Executor,
    compile_plan,
    default_rules,
    read_trace,
    replay,
)
from planner.pnp.rules import parse_rules
from tests.pnp.helpers import Script, hand_net, run


def test_linear_plan_runs_each_action_to_success_in_order() -> None:
    result, script, _ = run(compile_plan(["goto(a)", "pick(x,a)"]), Script(steps={"goto(a)": 3}))
    assert result.status is ExecutionStatus.GOAL
    assert script.log == ["start goto(a)", "step goto(a)", "step goto(a)", "step goto(a)",
                          "start pick(x,a)", "step pick(x,a)"]
    assert result.fired == ["goto(a).start", "goto(a).end", "pick(x,a).start", "pick(x,a).end"]


def test_action_factory_gets_the_name_and_arguments() -> None:
    seen = []
    script = Script()

    def factory(name, args):
        seen.append((name, args))
        return script.factory()(name, args)

    Executor(compile_plan(["handover(sd1, alice)"]), factory, lambda a: False).run(10)
    assert seen == [("handover", ("sd1", "alice"))]


def test_an_unhandled_failure_ends_the_run_naming_the_action() -> None:
    result, _, _ = run(compile_plan(["goto(a)", "pick(x,a)"]), Script(fails={"pick(x,a)"}))
    assert result.status is ExecutionStatus.FAIL
    assert result.failure.action == "pick(x,a)" and result.failure.kind == "action"
    assert result.failure.reason == "pick(x,a) could not finish"


def test_failure_transition_beats_an_interrupt_that_holds_at_the_same_time() -> None:
    rules = ("*if* obstacle *during* goto *do* goal\n"
             "*if* action_failed *during* goto *do* fail_plan")
    net = compile_plan(["goto(a)"], rules)
    holder = []
    script = Script(fails={"goto(a)"})
    ex = Executor(net, script.factory(), lambda a: holder[0].steps >= 2)  # obstacle at step 2
    holder.append(ex)
    result = ex.run(10)
    assert result.fired[-1] == "goto(a).fail"
    assert result.status is ExecutionStatus.FAIL


def test_interrupt_preempts_a_normal_end_when_both_are_enabled() -> None:
    net = compile_plan(["goto(a)", "say"], "*if* obstacle *during* goto *do* fail_plan")
    holder = []
    ex = Executor(net, Script().factory(), lambda a: holder[0].steps >= 2)
    holder.append(ex)
    result = ex.run(10)
    assert result.fired == ["goto(a).start", "goto(a).interrupt [obstacle]"]


def test_ties_go_to_the_first_transition_in_net_order() -> None:
    net = hand_net([("i", "init", 1), ("g1", "goal(1)", 0), ("g2", "goal(2)", 0)],
               [("t_second", "[c]"), ("t_first", "[c]")],
               [("i", "t_second"), ("t_second", "g1"), ("i", "t_first"), ("t_first", "g2")])
    result, _, ex = run(net, conditions={"c": True})
    assert result.fired == ["[c]"] and ex.marking == {"g1": 1}


def test_several_goal_and_fail_places() -> None:
    net = hand_net([("i", "init", 1), ("g1", "goal(1)", 0), ("g2", "goal(2)", 0), ("f", "fail(3)", 0)],
               [("a", "[x]"), ("b", "[y]"), ("c", "[z]")],
               [("i", "a"), ("a", "g1"), ("i", "b"), ("b", "g2"), ("i", "c"), ("c", "f")])
    assert run(net, conditions={"y": True})[2].marking == {"g2": 1}
    result, _, _ = run(net, conditions={"z": True})
    assert result.status is ExecutionStatus.FAIL and result.failure.place == "f"


def test_guarded_end_fires_when_the_guard_holds_and_stops_the_action() -> None:
    net = hand_net([("i", "init", 1), ("e", "goto(a).exec", 0), ("g", "goal", 0)],
               [("s", "goto(a).start"), ("t", "goto(a).end [near(robot,a)]")],
               [("i", "s"), ("s", "e"), ("e", "t"), ("t", "g")])
    holder = []
    script = Script(steps={"goto(a)": 100})
    ex = Executor(net, script.factory(), lambda a: holder[0].steps >= 4)
    holder.append(ex)
    assert ex.run(50).status is ExecutionStatus.GOAL
    assert script.log.count("step goto(a)") == 3
    assert script.log[-1] == "interrupt goto(a)"


def test_own_condition_is_asked_of_the_running_action() -> None:
    net = hand_net([("i", "init", 1), ("e", "look.exec", 0), ("g", "goal", 0)],
               [("s", "look.start"), ("t", "look.end [look.seen_it]")],
               [("i", "s"), ("s", "e"), ("e", "t"), ("t", "g")])

    class Look:
        name, failure_reason, n = "look", None, 0

        def start(self):
            pass

        def step(self, dt):
            self.n += 1
            return "running"

        def interrupt(self):
            pass

        def resume(self):
            pass

        def condition(self, name):
            return name == "seen_it" and self.n >= 2

    asked = []
    ex = Executor(net, lambda n, a: Look(), lambda a: asked.append(a) or False)
    assert ex.run(10).status is ExecutionStatus.GOAL and asked == []


def test_per_action_timeout_goes_through_the_fail_transition() -> None:
    net = compile_plan("goto(a)|3", default_rules(["goto"]))
    result, script, _ = run(net, Script(steps={"goto(a)": 99}))
    assert result.status is ExecutionStatus.FAIL
    assert result.failure.kind == "timeout" and "timed out after 3 s" in result.failure.reason
    assert script.log.count("step goto(a)") == 3


def test_unhandled_timeout_gives_timeout_status() -> None:
    result, _, _ = run(compile_plan(["goto(a)"]), Script(steps={"goto(a)": 99}),
                       timeouts={"goto(a)": 2})
    assert result.status is ExecutionStatus.TIMEOUT and result.failure.action == "goto(a)"


def test_step_limit_gives_timeout() -> None:
    result, _, _ = run(compile_plan(["goto(a)"]), Script(steps={"goto(a)": 99}), max_steps=5)
    assert result.status is ExecutionStatus.TIMEOUT and result.steps == 5


def test_stuck_when_nothing_can_ever_fire() -> None:
    net = hand_net([("i", "init", 1), ("e", "a.exec", 0), ("x", "", 0), ("g", "goal", 0)],
               [("s", "a.start"), ("e1", "a.end"), ("j", "")],
               [("i", "s"), ("s", "e"), ("e", "e1"), ("e1", "x"), ("x", "j"), ("g", "j")])
    result, _, _ = run(net)
    assert result.status is ExecutionStatus.STUCK


def test_waiting_on_a_guard_is_not_stuck() -> None:
    net = hand_net([("i", "init", 1), ("g", "goal", 0)], [("t", "[door_open]")],
               [("i", "t"), ("t", "g")])
    assert run(net, max_steps=20)[0].status is ExecutionStatus.TIMEOUT


def _traced_run(net, conditions):
    buf = io.StringIO()
    holder = []
    ex = Executor(net, Script(steps={"goto(a)": 2}).factory(),
                  lambda a: conditions(a, holder[0].steps), trace=buf)
    holder.append(ex)
    return ex.run(100), buf.getvalue()


def test_same_run_same_trace_and_replay_reproduces_the_markings() -> None:
    net = compile_plan("goto(a); {x} || {y; z}; < c ? p : (not c) ? q >",
                       default_rules(["goto"]))

    def cond(atom, step):
        return atom == "c" and step > 3

    r1, t1 = _traced_run(net, cond)
    r2, t2 = _traced_run(net, cond)
    assert t1 == t2 and r1.fired == r2.fired
    records = read_trace(t1.splitlines())
    assert {r["event"] for r in records} == {"init", "fire", "action", "end"}
    assert all("wall" not in k for r in records for k in r)
    back = replay(net, records)
    assert back.fired == r1.fired and back.markings[-1] == r1.marking and back.status == "goal"


def test_interrupt_stops_running_actions() -> None:
    script = Script(steps={"goto(a)": 10})
    ex = Executor(compile_plan(["goto(a)"]), script.factory(), lambda a: False)
    ex.tick()
    assert ex.interrupt() is ExecutionStatus.INTERRUPTED
    assert script.log[-1] == "interrupt goto(a)"
    assert ex.tick() is ExecutionStatus.INTERRUPTED
    ex.resume()
    assert ex.run(20).status is ExecutionStatus.GOAL


def test_precondition_mismatch_stops_before_the_start_with_a_named_failure() -> None:
    script = Script()
    ex = Executor(compile_plan(["goto(a)", "pick(x,a)"]), script.factory(), lambda a: False,
                  precondition=lambda action: action != "pick(x,a)")
    result = ex.run(10)
    assert result.status is ExecutionStatus.FAIL
    assert result.failure.kind == "precondition" and result.failure.action == "pick(x,a)"
    assert "start pick(x,a)" not in script.log


def test_effect_mismatch_fails_and_the_agent_resumes_with_a_replannedhand_net() -> None:
    script = Script()
    holder = {"checked": 0}

    def effect(action):
        holder["checked"] += 1
        return action != "pick(x,a)"

    buf = io.StringIO()
    ex = Executor(compile_plan(["goto(a)", "pick(x,a)", "goto(b)"]), script.factory(),
                  lambda a: False, effect=effect, trace=buf)
    result = ex.run(20)
    assert result.status is ExecutionStatus.FAIL
    assert result.failure.kind == "effect" and result.failure.action == "pick(x,a)"
    repaired = compile_plan(["search(x,a)", "pick(x,a)", "goto(b)"], name="repaired")
    ex.effect = None
    ex.resume_with(repaired)
    final = ex.run(40)
    assert final.status is ExecutionStatus.GOAL
    assert final.fired[-2:] == ["goto(b).start", "goto(b).end"]
    assert "search(x,a).start" in final.fired
    assert '"event":"resume"' in buf.getvalue()


def test_resume_with_an_explicit_safe_marking() -> None:
    ex = Executor(compile_plan(["goto(a)"]), Script(fails={"goto(a)"}).factory(),
                  lambda a: False)
    assert ex.run(10).status is ExecutionStatus.FAIL
    net = compile_plan(["goto(a)", "pick(x,a)"])
    after_goto = next(p for p in net.places if net.inputs_of(p) == ["t1"])
    ex.resume_with(net, marking={after_goto: 1})
    assert ex.run(10).fired[-2:] == ["pick(x,a).start", "pick(x,a).end"]


def test_the_kept_candidate_set_is_the_one_the_marking_enables_after_every_firing(
    monkeypatch,
) -> None:
    """The executor updates its candidates incrementally; they must always equal those the
    whole net would give (interrupts, recovery, failures and a replan included)."""
    checked = []
    real = Executor._marking_changed

    def checking(self, tid):
        real(self, tid)
        net = self.net
        every = {t for t in net.transitions if net.marking_enabled(self.marking, t)}
        assert set(self._candidates()) == every
        checked.append(tid)

    monkeypatch.setattr(Executor, "_marking_changed", checking)
    rules = ("*if* obstacle *during* goto *do* say_excuse_me; restart_action\n"
             "*if* action_failed *during* pick *do* fail_plan")
    plan = ["goto(a)", "pick(x,a)", "goto(b)", "place(x,b)"]
    net = compile_plan(plan, [*default_rules(plan), *parse_rules(rules)])
    holder = []
    ex = Executor(net, Script(steps={"goto(a)": 3}).factory(),
                  lambda a: a == "obstacle" and holder[0].steps == 2)
    holder.append(ex)
    assert ex.run(50).status is ExecutionStatus.GOAL
    ex.resume_with(compile_plan(["goto(c)"]))
    assert ex.run(100).status is ExecutionStatus.GOAL
    failing = Executor(net, Script(fails={"pick(x,a)"}).factory(), lambda a: False)
    assert failing.run(50).status is ExecutionStatus.FAIL
    assert len(checked) > 10
