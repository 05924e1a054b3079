"""Benchmark of ``sandy experiment grounding`` (thesis 6.3.1, Fig. 6.6; issue 9).

Prints, for the full default run (25 instances, 2 left out, 50 commands, 5 runs: 12,000
groundings), the time and groundings per second in both modes, whether the two modes
agree, the same run without the KB read cache (the baseline, measured here), and the
per-call figures of the parts other helpers own (grounder, KB, parser).

    .venv/bin/python bench/experiment.py [--quick]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from dataclasses import replace
from pathlib import Path

# bench/ holds a qsr.py: keep this folder off the path so "import qsr" finds the package
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).parent.resolve()]

from kbengine.experiments.grounding import (  # noqa: E402
    GroundingParameters,
    _Run,
    oracle_parse,
    run_grounding_experiment,
)
from kbengine.experiments.layout import generate_commands, generate_layout  # noqa: E402


def _run(label: str, params: GroundingParameters, **kw) -> dict:
    t0 = time.perf_counter()
    summary = run_grounding_experiment(params, **kw)
    wall = time.perf_counter() - t0
    print(f"{label:<34} {summary['groundings']:>6} groundings  {wall:6.2f} s  "
          f"{summary['groundings'] / wall:7.0f} groundings/s  (elapsed_s {summary['elapsed_s']})")
    return summary


def _per_call() -> None:
    """Figures for the owners: one grounding at full knowledge, one KB query, one parse."""
    from kbengine.kb import Var
    from kbengine.language.grounding import ground
    from kbengine.language.lexicon import Lexicon
    from kbengine.language.parser import parse

    layout = generate_layout(seed=1)
    commands = generate_commands(layout, seed=1)
    run = _Run(layout, commands, "oracle", None, kb_cache=False)
    try:
        for t, inst in enumerate(layout.instances):
            run.insert(inst.name, t)
        parses = [oracle_parse(c) for c in commands]
        for use_qsr in (True, False):
            times = []
            for p in parses:
                t0 = time.perf_counter()
                ground(p, run.kb, run.geometry, speaker=None, use_qsr=use_qsr, learn=False)
                times.append(time.perf_counter() - t0)
            print(f"  ground(), 25 known, use_qsr={use_qsr!s:<5}  median "
                  f"{statistics.median(times) * 1e3:6.2f} ms")
        t0 = time.perf_counter()
        n = 500
        for _ in range(n):
            run.kb.instances("chair")
        print(f"  kb.instances(cls)                 {(time.perf_counter() - t0) / n * 1e3:6.3f} ms a call")
        t0 = time.perf_counter()
        for _ in range(n):
            run.kb.ask("is_a", "chair", Var("P"))
        print(f"  kb.ask(is_a, C, P)                {(time.perf_counter() - t0) / n * 1e3:6.3f} ms a call")
        lexicon = Lexicon.from_kb(run.kb)
        parse(commands[0].text, lexicon)  # the grammar is built once
        t0 = time.perf_counter()
        for c in commands:
            parse(c.text, lexicon)
        print(f"  parse() of a generated sentence   {(time.perf_counter() - t0) / len(commands) * 1e3:6.2f} ms a sentence")
    finally:
        run.close()


def main() -> None:
    """Run the benchmark and print its figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2 runs instead of 5")
    args = ap.parse_args()
    params = GroundingParameters(runs=2 if args.quick else 5)
    print(f"grounding experiment, {params.instances} instances, {params.left_out} left out, "
          f"{params.commands} commands, {params.runs} runs, seed {params.seed}")
    oracle = _run("oracle mode", params)
    parser = _run("parser mode", replace(params, mode="parser"))
    print(f"  parser mode: {parser['parses']['parsed']} sentences parsed, "
          f"{parser['parses']['reused']} parses reused")
    agree = oracle["rows"] == parser["rows"]
    print(f"modes agree on every run and step: {agree}")
    base = _run("oracle mode, no KB read cache", params, kb_cache=False)
    ratio = base["elapsed_s"] / oracle["elapsed_s"] if oracle["elapsed_s"] else float("nan")
    print(f"speed-up of the KB read cache: {ratio:.2f}x (same run, same result: "
          f"{base['rows'] == oracle['rows']})")
    print(f"final with QSR {oracle['final']['with_qsr']['mean']:.3f} ± "
          f"{oracle['final']['with_qsr']['std']:.3f}, without QSR "
          f"{oracle['final']['without_qsr']['mean']:.3f} ± "
          f"{oracle['final']['without_qsr']['std']:.3f}")
    print("per call (owners' hot spots):")
    _per_call()


if __name__ == "__main__":
    main()
