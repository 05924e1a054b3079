"""Benchmark of planner.pnp: compile and check time against plan length, executor overhead.

Run: ``.venv/bin/python bench/pnp.py`` (prints figures; asserts nothing).

* compile: a linear fetch-and-carry plan of N actions (10 -> 500) with the robot's default
  rules (a fail transition per action) and one interrupt rule on every ``goto``;
* check: the static checks of that net (reachability graph with networkx);
* executor: a run of the net with scripted one-step actions; ``init`` is building the
  executor (indexing the net), ``run`` the run without it; the overhead per firing is the
  run time minus a baseline that steps the same actions directly (no net), per firing.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from planner.pnp import ActionStatus, Executor, check, compile_plan, default_rules  # noqa: E402

SIZES = (10, 50, 100, 200, 500)
REPEATS = 3


class OneStep:
    """An action that succeeds at its first step."""

    failure_reason = None

    def __init__(self, name: str) -> None:
        self.name = name

    def start(self) -> None:
        pass

    def step(self, dt: float) -> ActionStatus:
        return ActionStatus.SUCCEEDED

    def interrupt(self) -> None:
        pass

    def resume(self) -> None:
        pass


def plan_of(n: int) -> list[str]:
    """A fetch-and-carry shaped plan of ``n`` actions."""
    pattern = ["goto(platform_{k})", "pick(item_{k},platform_{k})", "goto(table_{k})",
               "place(item_{k},table_{k})"]
    return [pattern[i % 4].format(k=i // 4) for i in range(n)]


def best(fn, repeats: int = REPEATS) -> float:
    """Median wall time of ``fn()`` over a few runs (seconds)."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    """Print a table of compile/check/run figures."""
    print(f"{'actions':>8} {'places':>7} {'trans':>6} {'compile ms':>11} {'check ms':>9} "
          f"{'markings':>9} {'init ms':>8} {'run ms':>8} {'firings':>8} {'us/firing':>10} {'baseline us':>12}")
    for n in SIZES:
        plan = plan_of(n)
        rules = [*default_rules(plan)]
        rules_text = "*if* obstacle *during* goto *do* say_excuse_me; restart_action"
        t_compile = best(lambda plan=plan, rules=rules: compile_plan(plan, rules))
        from planner.pnp.rules import parse_rules

        all_rules = rules + parse_rules(rules_text)
        net = compile_plan(plan, all_rules)
        report = check(net)
        t_check = best(lambda net=net: check(net), repeats=1 if n >= 200 else REPEATS)
        result_holder = {}

        def execute(net=net, holder=result_holder, limit=10 * n + 10):
            ex = Executor(net, lambda name, args: OneStep(name), lambda atom: False)
            holder["r"] = ex.run(limit)

        t_run = best(execute)
        t_init = best(lambda net=net: Executor(net, lambda name, a: OneStep(name),
                                               lambda a: False))
        t_run -= t_init
        firings = len(result_holder["r"].fired)

        def baseline(plan=plan):
            for a in plan:
                act = OneStep(a)
                act.start()
                act.step(1.0)

        t_base = best(baseline)
        overhead = (t_run - t_base) / firings * 1e6
        print(f"{n:>8} {len(net.places):>7} {len(net.transitions):>6} {t_compile*1e3:>11.2f} "
              f"{t_check*1e3:>9.1f} {report.markings:>9} {t_init*1e3:>8.1f} {t_run*1e3:>8.1f} {firings:>8} "
              f"{overhead:>10.1f} {t_base / firings * 1e6:>12.2f}")
        assert report.safe and report.goal_reachable, report.problems
    print("us/firing: executor run time per fired transition beyond stepping the actions "
          "directly (baseline us: that direct stepping, per firing); times are medians of "
          f"{REPEATS} runs")


if __name__ == "__main__":
    main()
