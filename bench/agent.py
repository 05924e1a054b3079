"""Benchmark of the whole robot (issue 8): utterance-to-first-action latency and
simulated time against wall time for every bundled scenario.

    .venv/bin/python bench/agent.py [--repeat N]

Prints p50/p90 of the wall time from an utterance to the start of the first action in the
Sandy world (parse + ground + snapshot + plan + compile + first tick), and for each bundled
scenario its simulated seconds, wall seconds and the real-time factor (sim / wall).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

# bench/qsr.py would shadow the qsr package: drop this folder from the import path
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).parent.resolve()]

from kbengine.agent.robot import Robot  # noqa: E402
from kbengine.scenario.format import load_scenario  # noqa: E402
from kbengine.scenario.runner import run_scenario  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


class FirstAction(Exception):
    """Raised from the narrator when the first action starts, to stop the clock."""


def latency(repeat: int) -> list[float]:
    scenario = load_scenario(ROOT / "scenarios" / "sandy.toml")
    step = next(s for s in scenario.steps if s.kind == "say")
    times = []
    for _ in range(repeat):
        started: dict[str, float] = {}

        def narrate(line: str, started: dict[str, float] = started) -> None:
            if line.startswith("Sandy starts") and "t" not in started:
                started["t"] = time.perf_counter()
                raise FirstAction

        robot = Robot(scenario, narrate=narrate)
        t0 = time.perf_counter()
        try:
            robot.hear(step.value, speaker=step.by)
        except FirstAction:
            pass
        times.append(started.get("t", time.perf_counter()) - t0)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    lat = sorted(latency(args.repeat))
    p50 = statistics.median(lat)
    p90 = lat[min(len(lat) - 1, int(0.9 * len(lat)))]
    print(f"utterance -> first action (Sandy world, n={len(lat)}): p50 {p50 * 1000:.0f} ms, p90 {p90 * 1000:.0f} ms")
    print(f"{'scenario':<18} {'sim s':>8} {'wall s':>8} {'sim/wall':>9}  passed")
    for path in sorted((ROOT / "scenarios").glob("*.toml")):
        scenario = load_scenario(path)
        t0 = time.perf_counter()
        report = run_scenario(scenario)
        wall = time.perf_counter() - t0
        sim = sum(s.outcome.time for s in report.steps)
        print(f"{path.stem:<18} {sim:8.1f} {wall:8.2f} {sim / wall if wall else 0:9.1f}  {report.passed}")


if __name__ == "__main__":
    main()
