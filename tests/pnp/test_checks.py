"""Static checks: 1-safety, goal reachability, dead transitions, sensing branches, tracing."""

from hypothesis import given, settings
from hypothesis import strategies as st

from planner.pnp import Rule, check, compile_plan, default_rules
from planner.pnp.rules import FINALS
from tests.pnp.helpers import hand_net


def test_a_compiled_plan_passes_every_check() -> None:
    report = check(compile_plan(["goto(a)", "pick(x,a)"]))
    assert report.ok and report.safe and report.goal_reachable
    assert report.actions == ["goto(a)", "pick(x,a)"]
    assert report.places == 5 and report.transitions == 4


def test_a_net_that_puts_two_tokens_in_a_place_is_not_safe() -> None:
    net = hand_net([("i", "init", 1), ("p", "", 0), ("g", "goal", 0)],
               [("t", ""), ("u", "")],
               [("i", "t"), ("t", "p", 2), ("p", "u", 2), ("u", "g")])
    report = check(net)
    assert not report.safe
    assert any("not 1-safe" in p for p in report.problems)


def test_unbounded_net_terminates_and_is_not_safe() -> None:
    net = hand_net([("i", "init", 1), ("p", "", 0), ("g", "goal", 0)],
               [("t", ""), ("u", "")],
               [("i", "t"), ("t", "i"), ("t", "p"), ("i", "u"), ("u", "g")])
    assert not check(net).safe


def test_goal_unreachable_and_dead_transitions_are_reported() -> None:
    net = hand_net([("i", "init", 1), ("a", "a.exec", 0), ("x", "", 0), ("g", "goal", 0)],
               [("s", "a.start"), ("e", "a.end"), ("never", "b.start")],
               [("i", "s"), ("s", "a"), ("a", "e"), ("e", "x"), ("x", "never"), ("g", "never")])
    report = check(net)
    assert not report.goal_reachable
    assert report.dead_transitions == ["never"]
    assert any("no goal marking" in p for p in report.problems)


def test_a_trap_that_cannot_reach_the_goal_is_reported() -> None:
    net = hand_net([("i", "init", 1), ("trap", "", 0), ("g", "goal", 0)],
               [("ok", "[c]"), ("bad", "[not c]"), ("loop", "")],
               [("i", "ok"), ("ok", "g"), ("i", "bad"), ("bad", "trap"), ("trap", "loop"),
                ("loop", "trap")])
    report = check(net)
    assert not report.goal_reachable
    assert any("neither a goal nor a fail place" in p for p in report.problems)


def test_fail_places_are_absorbing_and_do_not_break_goal_reachability() -> None:
    plan = ["goto(a)", "pick(x,a)"]
    report = check(compile_plan(plan, default_rules(plan)))
    assert report.goal_reachable and report.ok


def test_sensing_branches_must_be_complete() -> None:
    net = compile_plan("a; < c ? p : d ? q >")
    problems = check(net).problems
    assert any("not complete" in p and "c=false, d=false" in p for p in problems)


def test_sensing_branches_must_be_mutually_exclusive() -> None:
    net = compile_plan("a; < c ? p : (or c d) ? q : (not c) ? r >")
    problems = check(net).problems
    assert any("both hold" in p for p in problems)


def test_execution_place_not_traced_to_a_plan_step_is_reported() -> None:
    net = compile_plan(["goto(a)", "goto(b)"])
    exec_place = next(iter(net.exec_places()))
    del net.steps[exec_place]
    assert any("not traced to a plan step" in p for p in check(net).problems)


def test_unknown_words_and_missing_start_are_reported() -> None:
    net = hand_net([("i", "init", 1), ("a", "a.exec", 0), ("g", "goal", 0)],
               [("e", "a.finish")], [("i", "e"), ("e", "a")])
    problems = check(net).problems
    assert any("unknown words" in p for p in problems)
    assert any("no a.start into it" in p for p in problems)


ACTIONS = st.sampled_from(["goto(a)", "goto(b)", "pick(x,a)", "place(x,b)", "search(x,a)",
                           "say_hello", "follow(bob)"])
CONDITIONS = st.sampled_from(["obstacle", "action_failed", "(not path_free)",
                              "(and personhere (not closetotarget))", "battery_low"])
RULES = st.builds(
    Rule,
    condition=CONDITIONS,
    action=st.sampled_from(["goto", "pick", "place", "search", "say_hello", "*"]),
    recovery=st.lists(st.sampled_from(["say_sorry", "wait", "back_off"]), max_size=2).map(tuple),
    final=st.sampled_from(FINALS),
)


@settings(max_examples=40, deadline=None, derandomize=True)
@given(plan=st.lists(ACTIONS, min_size=1, max_size=8), rules=st.lists(RULES, max_size=4),
       defaults=st.booleans())
def test_random_linear_plans_with_random_rules_are_safe_and_reach_the_goal(
        plan, rules, defaults) -> None:
    all_rules = [*rules, *(default_rules(plan) if defaults else [])]
    report = check(compile_plan(plan, all_rules))
    assert report.safe
    assert report.goal_reachable
    assert report.dead_transitions == []


def test_restarting_the_plan_from_inside_a_parallel_block_is_caught_as_unsafe() -> None:
    net = compile_plan("{a} || {b}; c", "*if* x *during* a *do* restart_plan")
    report = check(net)
    assert not report.safe and not report.ok


def test_exploration_limit_is_reported() -> None:
    net = compile_plan("{a; b; c} || {d; e; f} || {g; h; i}")
    report = check(net, max_markings=50)
    assert not report.complete
    assert any("exceeds 50 markings" in p for p in report.problems)


INLINE_STEP = st.recursive(
    ACTIONS,
    lambda inner: st.one_of(
        st.tuples(st.just("cond"), st.lists(inner, min_size=1, max_size=2),
                  st.lists(inner, max_size=2)).map(
            lambda t: f"< c ? {'; '.join(t[1])} : (not c) ? {'; '.join(t[2])} >"),
        st.lists(st.lists(inner, min_size=1, max_size=2), min_size=2, max_size=3).map(
            lambda blocks: " || ".join("{" + "; ".join(b) + "}" for b in blocks)),
    ),
    max_leaves=6,
)


@settings(max_examples=30, deadline=None, derandomize=True)
@given(steps=st.lists(INLINE_STEP, min_size=1, max_size=4),
       rule=st.sampled_from(["", "*if* obstacle *during* goto *do* say_sorry; skip_action",
                             "*if* action_failed *during* pick *do* fail_plan",
                             "*if* (not path_free) *during* * *do* wait; restart_action"]))
def test_random_inline_plans_compile_to_safe_nets_that_reach_the_goal(steps, rule) -> None:
    report = check(compile_plan("; ".join(steps), rule))
    assert report.safe and report.goal_reachable and report.ok, report.problems
