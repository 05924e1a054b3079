"""The grounding-rate thought experiment of thesis 6.3.1 (Fig. 6.6).

Six assumptions, as in the thesis:

1. an initially empty semantic map with the basic concept hierarchy (a fresh
   :class:`~kbengine.kb.KnowledgeBase`, plus the classes of the layout under Location,
   Object and Connecting_Architecture);
2. an oracle that at each step picks one of the layout's instances (``instances``, 25 by
   default; ``left_out`` = 2 are never inserted) and emits a perfect event;
3. ``commands`` (50) commands, ``ambiguity`` (95%) of them ambiguous -- resolvable only
   with a spatial relation -- the rest unambiguous (:mod:`kbengine.experiments.layout`);
4. a perfect predicate generator: the oracle's frames go straight to the grounder (mode
   ``oracle``), or generated sentences go through the real parser (mode ``parser``);
5. the qualitative spatial reasoner of Fig. 6.4 (:mod:`qsr`), switched on and off;
6. a command counts as a success when it is grounded to its *intended* referent.

At every step (known = 0 ... instances - left_out) all commands are grounded with and
without QSR by the real grounder (Alg. 5) against the real KB; ``runs`` runs start from
scratch with different insertion orders and left-out instances.
"""

from __future__ import annotations

import csv
import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from kbengine.experiments.layout import (
    CLASS_POOL,
    Command,
    Layout,
    generate_commands,
    generate_layout,
)

__all__ = ["GroundingParameters", "run_grounding_experiment", "write_outputs"]


@dataclass(frozen=True)
class GroundingParameters:
    """Every parameter of the experiment (all recorded in summary.json)."""

    instances: int = 25
    left_out: int = 2
    commands: int = 50
    ambiguity: float = 0.95
    runs: int = 5
    seed: int = 1
    mode: str = "oracle"  # or "parser"

    def validate(self) -> None:
        """Raise ValueError naming the first parameter out of range."""
        if not 2 <= self.instances <= 60:
            raise ValueError("instances must be between 2 and 60")
        if not 0 <= self.left_out < self.instances:
            raise ValueError("left_out must be between 0 and instances - 1")
        if self.commands < 1:
            raise ValueError("commands must be at least 1")
        if not 0.0 <= self.ambiguity <= 1.0:
            raise ValueError("ambiguity must be a fraction between 0 and 1")
        if self.runs < 1:
            raise ValueError("runs must be at least 1")
        if self.mode not in ("oracle", "parser"):
            raise ValueError("mode must be oracle or parser")


def _counts_for(n: int) -> dict[str, int]:
    """Class counts for ``n`` instances, in the proportions of the default layout."""
    from kbengine.experiments.layout import DEFAULT_COUNTS

    if n == sum(DEFAULT_COUNTS.values()):
        return dict(DEFAULT_COUNTS)
    total = sum(DEFAULT_COUNTS.values())
    counts = {c: max(1, round(k * n / total)) for c, k in DEFAULT_COUNTS.items()}
    names = sorted(counts, key=lambda c: -DEFAULT_COUNTS[c])
    while sum(counts.values()) > n:
        for c in names:
            if sum(counts.values()) > n and counts[c] > 1:
                counts[c] -= 1
        if all(counts[c] == 1 for c in names) and sum(counts.values()) > n:
            counts.pop(names.pop())
    i = 0
    while sum(counts.values()) < n:
        counts[names[i % len(names)]] += 1
        i += 1
    return counts


def _oracle_parse(command: Command) -> Any:
    """The perfect predicate generator: the command's frame, built directly."""
    from kbengine.parser import Frame, ParseResult, ParseStatus, RefExpr, Relation

    relations = []
    if command.relation is not None:
        ground = RefExpr(text=f"the {command.landmark_cls}", head=command.landmark_cls, determiner="the")
        relations.append(Relation(command.relation, [ground]))
    goal = RefExpr(text=command.text.removeprefix("go to "), head=command.cls, determiner="the",
                   relations=relations)
    frame = Frame("Motion", "go", {"Goal": goal})
    return ParseResult(command.text, ParseStatus.PARSED, frames=[frame], readings=[[frame]])


class _Run:
    """One run from scratch: a fresh KB filled instance by instance."""

    def __init__(self, layout: Layout, commands: list[Command], order: list[str], mode: str) -> None:
        from kbengine.kb import KnowledgeBase
        from kbengine.lexicon import Lexicon

        self.layout = layout
        self.by_name = layout.by_name()
        self.commands = commands
        self.order = order
        self.mode = mode
        self.kb = KnowledgeBase()
        for cls, (basic, _, _) in sorted(CLASS_POOL.items()):
            if cls in layout.class_counts():
                self.kb.add_class(cls, basic)
        self.geometry: dict[str, Any] = {}
        self.lexicon_cls = Lexicon
        if mode == "parser":
            self._parses = None
        else:
            self._parses = [_oracle_parse(c) for c in commands]

    def insert(self, name: str) -> None:
        """A perfect event for one instance: its class and its geometry (phi_ISM, Alg. 4)."""
        inst = self.by_name[name]
        result = self.kb.apply([("tell", ("instance_of", name, inst.cls))])
        if not result.committed:  # a perfect event is always consistent
            raise RuntimeError(f"the KB rejected a perfect event: {result.violations}")
        self.geometry[name] = inst.region

    def score(self, use_qsr: bool) -> float:
        """Fraction of commands grounded to their intended referent."""
        from kbengine.grounding import GroundingStatus, ground
        from kbengine.parser import parse

        if self._parses is None:
            lexicon = self.lexicon_cls.from_kb(self.kb)
            parses = [parse(c.text, lexicon) for c in self.commands]
        else:
            parses = self._parses
        correct = 0
        for command, parsed in zip(self.commands, parses):
            result = ground(parsed, self.kb, self.geometry, speaker=None, use_qsr=use_qsr)
            if result.status is GroundingStatus.GROUNDED and result.roles.get("Goal") == command.target:
                correct += 1
        return correct / len(self.commands)


def run_grounding_experiment(
    params: GroundingParameters, *, progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the experiment; return the summary (see shared/spec/cli.md) plus per-run rows."""
    params.validate()
    say = progress or (lambda line: None)
    started = time.perf_counter()
    layout = generate_layout(seed=params.seed, counts=_counts_for(params.instances))
    commands = generate_commands(layout, n_commands=params.commands, ambiguous_fraction=params.ambiguity,
                                 seed=params.seed)
    rng = np.random.default_rng(params.seed)
    names = [i.name for i in layout.instances]
    steps = params.instances - params.left_out + 1  # known = 0 ... instances - left_out
    rows: list[dict[str, Any]] = []
    with_qsr = np.zeros((params.runs, steps))
    without_qsr = np.zeros((params.runs, steps))
    groundings = 0
    for run in range(params.runs):
        order = [names[i] for i in rng.permutation(len(names))]
        inserted, left_out = order[: len(order) - params.left_out], order[len(order) - params.left_out:]
        trial = _Run(layout, commands, inserted, params.mode)
        for known in range(steps):
            if known > 0:
                trial.insert(inserted[known - 1])
            with_qsr[run, known] = trial.score(True)
            without_qsr[run, known] = trial.score(False)
            groundings += 2 * len(commands)
            rows.append({"run": run, "known": known, "with_qsr": with_qsr[run, known],
                         "without_qsr": without_qsr[run, known],
                         "inserted": inserted[known - 1] if known else ""})
        say(f"run {run + 1}/{params.runs}: left out {', '.join(left_out)}; final with QSR "
            f"{with_qsr[run, -1]:.2f}, without {without_qsr[run, -1]:.2f}")
    curve = []
    for known in range(steps):
        curve.append({
            "known": known,
            "with_qsr_mean": float(with_qsr[:, known].mean()),
            "with_qsr_std": float(with_qsr[:, known].std()),
            "without_qsr_mean": float(without_qsr[:, known].mean()),
            "without_qsr_std": float(without_qsr[:, known].std()),
        })
    elapsed = time.perf_counter() - started
    ambiguous = sum(c.ambiguous for c in commands)
    return {
        "experiment": "grounding",
        "parameters": asdict(params),
        "seed": params.seed,
        "commands": {"total": len(commands), "ambiguous": ambiguous, "unambiguous": len(commands) - ambiguous,
                     "examples": [c.text for c in commands[:5]]},
        "curve": curve,
        "final": {
            "with_qsr": {"mean": curve[-1]["with_qsr_mean"], "std": curve[-1]["with_qsr_std"]},
            "without_qsr": {"mean": curve[-1]["without_qsr_mean"], "std": curve[-1]["without_qsr_std"]},
        },
        "groundings": groundings,
        "elapsed_s": round(elapsed, 3),
        "rows": rows,
    }


def write_outputs(summary: dict[str, Any], out: Path, name: str = "grounding") -> list[Path]:
    """Write NAME.csv (per run and step), NAME.png (Fig. 6.6) and summary.json."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    csv_path, png_path, json_path = out / f"{name}.csv", out / f"{name}.png", out / "summary.json"
    with csv_path.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.DictWriter(fh, fieldnames=["run", "known", "with_qsr", "without_qsr", "inserted"])
        writer.writeheader()
        for row in summary["rows"]:
            writer.writerow(row)
    curve = summary["curve"]
    known = [c["known"] for c in curve]
    n = summary["commands"]["total"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=120)
    for key, label, colour in (("with_qsr", "with QSR", "tab:blue"), ("without_qsr", "without QSR", "tab:red")):
        mean = np.array([c[f"{key}_mean"] for c in curve]) * n
        std = np.array([c[f"{key}_std"] for c in curve]) * n
        ax.plot(known, mean, marker="o", ms=3, color=colour, label=label)
        ax.fill_between(known, mean - std, mean + std, color=colour, alpha=0.2)
    ax.set_xlabel("instances known in the semantic map")
    ax.set_ylabel(f"commands correctly grounded (of {n})")
    ax.set_title("Grounding rate against knowledge (thesis Fig. 6.6)")
    ax.set_ylim(0, n)
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left")
    fig.tight_layout()
    fig.savefig(png_path)
    plt.close(fig)
    doc = {k: v for k, v in summary.items() if k != "rows"}
    json_path.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    return [csv_path, png_path, json_path]


def expected_with_qsr(known: int, instances: int, ambiguous_fraction: float) -> float:
    """A back-of-envelope model: an ambiguous command needs its target and its landmark.

    With k of n instances known in random order, both are known with probability
    k(k-1) / (n(n-1)), so the curve is convex (quadratic), not linear as Fig. 6.6 draws.
    """
    if instances < 2:
        return 0.0
    p_both = known * (known - 1) / (instances * (instances - 1))
    return ambiguous_fraction * p_both + (1 - ambiguous_fraction) * known / instances if known else 0.0
