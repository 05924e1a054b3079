"""Compiling linear and inline plans with execution rules (thesis 2.3 Fig. 2.4-2.5, 6.2.2)."""

import pytest

from planner.pnp import (
    ExecutionStatus,
    Executor,
    PlaceKind,
    PNPPlanSyntaxError,
    PNPRuleError,
    check,
    compile_plan,
    default_rules,
    parse_rules,
)
from tests.pnp.helpers import Script, run


def labels(net):
    return [t.label for t in net.transitions.values()]


def test_linear_plan_is_a_sequence_of_ordinary_actions_ending_in_goal() -> None:
    net = compile_plan(["goto(platform_a)", "pick(sd1, platform_a)"])
    assert labels(net) == ["goto(platform_a).start", "goto(platform_a).end",
                           "pick(sd1,platform_a).start", "pick(sd1,platform_a).end"]
    assert len(net.places_of_kind(PlaceKind.GOAL)) == 1
    assert net.places[net.places_of_kind(PlaceKind.INIT)[0]].tokens == 1
    assert sorted(s.action for s in net.steps.values()) == ["goto(platform_a)",
                                                            "pick(sd1,platform_a)"]


@pytest.mark.parametrize("text", ["a; b; c", "a\nb\nc\n", "a;b;c;", "# plan\na ; b # two\nc"])
def test_text_plans_one_action_per_line_or_semicolon_separated(text) -> None:
    net = compile_plan(text)
    assert [s.action for s in sorted(net.steps.values(), key=lambda s: s.index)] == ["a", "b", "c"]


def test_timeouts_with_a_bar_are_recorded() -> None:
    net = compile_plan("goto_printer|30; say_hello")
    assert net.timeouts == {"goto_printer": 30.0}


def test_sensing_action_has_true_and_false_end_transitions() -> None:
    net = compile_plan(["search(sd1,table)", "pick(sd1,table)"],
                       sensing={"search(sd1, table)": "on(sd1,table)"})
    ends = [t for t in net.transitions.values() if t.label.startswith("search(sd1,table).end")]
    assert len(ends) == 2
    report = check(net)
    assert report.ok, report.problems
    found, _, _ = run(net, conditions={"on(sd1,table)": True})
    missing, _, _ = run(net, conditions={"on(sd1,table)": False})
    assert found.status is ExecutionStatus.GOAL
    assert missing.status is ExecutionStatus.FAIL


def test_inline_conditional_takes_the_branch_whose_condition_holds() -> None:
    net = compile_plan("a; < c ? p : (not c) ? q >; z")
    assert check(net).ok
    yes, s1, _ = run(net, conditions={"c": True})
    no, s2, _ = run(net, conditions={"c": False})
    assert [x for x in s1.log if x.startswith("start")] == ["start a", "start p", "start z"]
    assert [x for x in s2.log if x.startswith("start")] == ["start a", "start q", "start z"]
    assert yes.status is no.status is ExecutionStatus.GOAL


def test_nested_conditionals_parse() -> None:
    net = compile_plan("a1; < c1 ? b1; < h ? x : (not h) ? y > : (not c1) ? b2 >; a3")
    assert check(net).ok
    result, script, _ = run(net, conditions={"c1": True, "h": False})
    assert [x for x in script.log if x.startswith("start")] == [
        "start a1", "start b1", "start y", "start a3"]


def test_parallel_blocks_fork_and_join() -> None:
    net = compile_plan("a; {b; c} || {d}; e")
    report = check(net)
    assert report.ok and report.safe
    result, script, _ = run(net, Script(steps={"c": 3}))
    starts = [x for x in script.log if x.startswith("start")]
    assert starts.index("start d") < starts.index("start c")  # d runs alongside b; c
    assert starts[-1] == "start e"  # e waits for both threads
    assert result.status is ExecutionStatus.GOAL


def test_label_and_goto_make_a_loop() -> None:
    net = compile_plan("LABEL_top; look; < found ? pick : (not found) ? GOTO_top >")
    assert check(net).ok
    script = Script()
    holder = []
    ex = Executor(net, script.factory(), lambda atom: atom == "found" and holder[0].steps >= 5)
    holder.append(ex)
    result = ex.run(50)
    assert result.status is ExecutionStatus.GOAL
    assert script.log.count("start look") >= 2
    assert script.log[-2:] == ["start pick", "step pick"]


def test_goto_without_label_is_an_error() -> None:
    with pytest.raises(PNPPlanSyntaxError, match="LABEL_nowhere"):
        compile_plan("a; GOTO_nowhere")


@pytest.mark.parametrize("bad", ["a; < c ? b", "a; < ? b >", "{a} || b", "a; (b", "a; }",
                                 "a; < (and c ? b >"])
def test_malformed_inline_plans_raise_a_syntax_error(bad) -> None:
    with pytest.raises(PNPPlanSyntaxError):
        compile_plan(bad)


def test_interrupt_rule_adds_a_guarded_interrupt_and_recovery() -> None:
    rules = "*if* obstacle *during* goto *do* say_excuse_me; restart_action"
    net = compile_plan(["goto(a)", "pick(x,a)"], rules)
    assert "goto(a).interrupt [obstacle]" in labels(net)
    assert check(net).ok
    calls = {"n": 0}

    def cond(atom):
        calls["n"] += 1
        return atom == "obstacle" and calls["n"] == 1

    result, script, _ = run(net, Script(steps={"goto(a)": 2}), cond)
    assert result.status is ExecutionStatus.GOAL
    starts = [x for x in script.log if x.startswith("start")]
    assert starts == ["start goto(a)", "start say_excuse_me", "start goto(a)", "start pick(x,a)"]


def test_action_failed_becomes_a_fail_transition_not_an_interrupt() -> None:
    net = compile_plan(["goto(a)"], "*if* action_failed *during* goto *do* fail_plan")
    assert "goto(a).fail" in labels(net)
    assert not any("interrupt" in label for label in labels(net))
    result, _, _ = run(net, Script(fails={"goto(a)"}))
    assert result.status is ExecutionStatus.FAIL
    assert result.failure.action == "goto(a)"
    assert "could not finish" in result.failure.reason


@pytest.mark.parametrize(
    ("final", "expected_starts", "status"),
    [
        ("fail_plan", ["a", "r"], ExecutionStatus.FAIL),
        ("goal", ["a", "r"], ExecutionStatus.GOAL),
        ("skip_action", ["a", "r", "b"], ExecutionStatus.GOAL),
        ("restart_action", ["a", "r", "a", "b"], ExecutionStatus.GOAL),
        ("restart_plan", ["a", "r", "a", "b"], ExecutionStatus.GOAL),
    ],
)
def test_every_final_of_a_rule(final, expected_starts, status) -> None:
    net = compile_plan("a; b", f"*if* action_failed *during* a *do* r; {final}")
    assert check(net).safe
    attempts = {"a": 0}

    script = Script()
    original = script.factory()

    def factory(name, args):
        action = original(name, args)
        if name == "a":
            attempts["a"] += 1
            if attempts["a"] == 1:
                script.fails.add("a")
            else:
                script.fails.discard("a")
        return action

    ex = Executor(net, factory, lambda a: False)
    result = ex.run(100)
    assert result.status is status
    assert [x.split()[1] for x in script.log if x.startswith("start")] == expected_starts


def test_goto_final_jumps_to_a_label() -> None:
    net = compile_plan("a; LABEL_back; b; c", "*if* action_failed *during* c *do* GOTO_back")
    assert any(p.label == "LABEL_back" for p in net.places.values())
    assert check(net).safe


def test_inline_rule_applies_to_the_previous_action() -> None:
    net = compile_plan("a; b; !*if* tired *do* rest; skip_action!; c")
    assert "b.interrupt [tired]" in labels(net)
    assert "a.interrupt [tired]" not in labels(net)


def test_rule_syntax_errors_name_the_line() -> None:
    with pytest.raises(PNPRuleError, match="rules:2"):
        parse_rules("# ok\n*if* x *during* a *do* r; explode\n")
    with pytest.raises(PNPRuleError, match="keywords"):
        parse_rules("*if* x *do* r; goal")
    with pytest.raises(PNPRuleError):
        parse_rules("*if* (and x *during* a *do* goal")


def test_pnpgen_rule_file_matches_actions_by_prefix() -> None:
    rules = parse_rules(
        "*if* (and personhere closetotarget) *during* goto *do* skip_action\n"
        "*if* (and personhere (not closetotarget)) *during* goto *do* say_MoveAway; "
        "waitfor_freespace; restart_action\n"
        "#*if* obstacle *during* goto *do* lookForPerson; fail_plan\n")
    net = compile_plan("goto_printer|30; say_hello; goto_home|15", rules)
    interrupts = [x for x in labels(net) if "interrupt" in x]
    assert len(interrupts) == 4
    assert check(net).ok


def test_default_rules_send_every_failure_to_a_fail_place() -> None:
    plan = ["goto(a)", "pick(x,a)", "goto(b)", "place(x,b)"]
    net = compile_plan(plan, default_rules(plan))
    assert sum(".fail" in x for x in labels(net)) == 4
    assert len(net.places_of_kind(PlaceKind.FAIL)) == 4
    report = check(net)
    assert report.ok, report.problems


def _has_cycle(net) -> bool:
    import networkx as nx

    g = nx.DiGraph([(a.source, a.target) for a in net.arcs])
    return not nx.is_directed_acyclic_graph(g)


def test_a_net_for_every_operator_of_fig_2_5() -> None:
    sequence = compile_plan("a; b")
    a_end = next(t for t in sequence.transitions.values() if t.label == "a.end").id
    b_start = next(t for t in sequence.transitions.values() if t.label == "b.start").id
    assert sequence.post(a_end) == sequence.pre(b_start)  # places merged (Fig. 2.5a)

    interrupt = compile_plan("a; b", "*if* obstacle *during* a *do* back_off; restart_action")
    t = next(t for t in interrupt.transitions.values() if t.label == "a.interrupt [obstacle]")
    assert interrupt.places[next(iter(interrupt.pre(t.id)))].label == "a.exec"  # Fig. 2.5b

    loop = compile_plan("LABEL_again; a; < done ? b : (not done) ? GOTO_again >")
    assert _has_cycle(loop) and not _has_cycle(sequence)  # Fig. 2.5c

    fork_join = compile_plan("{a} || {b} || {c}; d")
    fork = [t for t in fork_join.transitions.values() if len(fork_join.post(t.id)) == 3]
    join = [t for t in fork_join.transitions.values() if len(fork_join.pre(t.id)) == 3]
    assert len(fork) == 1 and len(join) == 1  # Fig. 2.5d
    for net in (sequence, interrupt, loop, fork_join):
        report = check(net)
        assert report.ok, report.problems


def test_empty_plan_is_init_to_goal_and_tuples_are_accepted() -> None:
    empty = compile_plan([])
    assert sorted(p.label for p in empty.places.values()) == ["goal", "init"]
    assert run(empty)[0].status is ExecutionStatus.GOAL
    net = compile_plan([("goto", ("platform_a",)), ("search", ("sd1", "platform_a"))])
    assert net.actions() == ["goto(platform_a)", "search(sd1,platform_a)"]


def test_rule_goto_to_a_missing_label_is_a_rule_error() -> None:
    with pytest.raises(PNPRuleError, match="LABEL_z"):
        compile_plan(["a"], "*if* x *during* a *do* GOTO_z")
