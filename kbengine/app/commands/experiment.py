"""``sandy experiment NAME``: experiments that reproduce the thesis's results (spec/cli.md
"Experiments"; ``grounding`` is the thought experiment of thesis 6.3.1, Fig. 6.6)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

#: Experiments by name, with a one-line description.
EXPERIMENTS = {
    "grounding": "the grounding-rate thought experiment of thesis 6.3.1 (Fig. 6.6)",
}


def _fail(message: str) -> int:
    print(f"sandy experiment: error: {message}", file=sys.stderr)
    return 2


def cmd_experiment(args: argparse.Namespace) -> int:
    """Run the experiment ``args.name``, write its files, print its summary."""
    if args.name not in EXPERIMENTS:
        return _fail(f"unknown experiment {args.name!r} (one of {', '.join(EXPERIMENTS)})")
    from kbengine.experiments.grounding import (
        GroundingParameters,
        run_grounding_experiment,
        write_outputs,
    )

    params = GroundingParameters(instances=args.instances, left_out=args.left_out,
                                 commands=args.commands, ambiguity=args.ambiguity,
                                 runs=args.runs, seed=args.seed, mode=args.mode)
    try:
        params.validate()
    except ValueError as exc:
        return _fail(str(exc))
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        return _fail(f"--out {out} exists and is not a folder")
    print(f"grounding experiment ({params.mode} mode), seed {params.seed}", file=sys.stderr)
    try:
        summary = run_grounding_experiment(params,
                                           progress=lambda line: print(line, file=sys.stderr))
    except ValueError as exc:  # the layout cannot supply the commands asked for
        return _fail(str(exc))
    try:
        paths = write_outputs(summary, out)
    except OSError as exc:
        return _fail(f"cannot write to {out}: {exc.strerror or exc}")
    doc = {k: v for k, v in summary.items() if k != "rows"}
    if args.json:
        print(json.dumps(doc, indent=2))
        return 0
    final = doc["final"]
    print(f"seed {doc['seed']}, {params.runs} runs, {doc['commands']['total']} commands "
          f"({doc['commands']['ambiguous']} ambiguous), known = 0..{doc['curve'][-1]['known']}")
    print(f"final: with QSR {final['with_qsr']['mean']:.3f} ± {final['with_qsr']['std']:.3f}, "
          f"without QSR {final['without_qsr']['mean']:.3f} ± {final['without_qsr']['std']:.3f}; "
          f"{doc['groundings']} groundings in {doc['elapsed_s']:.1f} s")
    for note in doc["notes"]:
        print(f"note: {note}")
    for path in paths:
        print(f"wrote {path}")
    return 0


def register(sub) -> None:
    """Add ``experiment`` to the ``sandy`` parser."""
    p = sub.add_parser("experiment", help="reproduce an experiment of the thesis",
                       description="; ".join(f"{k}: {v}" for k, v in EXPERIMENTS.items()))
    p.add_argument("name", help="experiment name: " + ", ".join(EXPERIMENTS))
    p.add_argument("--runs", type=int, default=5, help="runs from scratch (default 5)")
    p.add_argument("--seed", type=int, default=1,
                   help="seed of the layout, commands and insertion orders (default 1)")
    p.add_argument("--out", default="out", help="folder for NAME.csv, NAME.png, summary.json")
    p.add_argument("--json", action="store_true", help="print the summary as JSON on stdout")
    p.add_argument("--instances", type=int, default=25, help="instances in the layout (default 25)")
    p.add_argument("--left-out", type=int, default=2,
                   help="instances never inserted (default 2)")
    p.add_argument("--commands", type=int, default=50, help="commands per step (default 50)")
    p.add_argument("--ambiguity", type=float, default=0.95,
                   help="fraction of ambiguous commands (default 0.95)")
    p.add_argument("--mode", choices=("oracle", "parser"), default="oracle",
                   help="oracle: perfect predicates; parser: generated sentences through "
                        "the real parser")
    p.set_defaults(func=cmd_experiment)
