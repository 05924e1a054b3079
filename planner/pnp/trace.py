"""JSON-lines execution traces and replay (thesis 2.3: the marking is the plan's state).

Every line is one JSON object with sorted keys and an ``event``:

* ``init`` -- ``net``, ``marking`` (place id -> tokens) before anything fires;
* ``fire`` -- ``transition`` (id), ``label``, ``conditions`` (the guard atoms it asked and
  their values), ``marking`` after firing;
* ``action`` -- ``action``, ``status`` (``succeeded``, ``failed``, ``timeout``), ``reason``;
* ``end`` -- ``status`` (``goal``, ``fail``, ``stuck``, ``timeout``, ``interrupted``),
  ``failure`` (or null);
* ``resume`` -- ``net`` and ``marking`` when the agent continues with a new net.

Every record has ``step`` (executor ticks so far) and ``time`` (simulated seconds); there is
no wall-clock time, so the same run writes the same trace.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

from planner.pnp.errors import PNPExecutionError, PNPFormatError
from planner.pnp.model import Marking, PetriNetPlan

__all__ = ["TraceWriter", "read_trace", "replay", "ReplayResult"]


class TraceWriter:
    """Writes trace records as JSON lines to a text stream (or collects them if None)."""

    def __init__(self, stream: TextIO | None) -> None:
        self.stream = stream
        self.records: list[dict[str, Any]] = []

    def write(self, record: dict[str, Any]) -> None:
        """Write one record (keys sorted, compact separators)."""
        self.records.append(record)
        if self.stream is not None:
            self.stream.write(json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n")


def read_trace(source: str | Path | Iterable[str]) -> list[dict[str, Any]]:
    """Read trace records from a file path or an iterable of lines."""
    if isinstance(source, (str, Path)):
        try:
            lines: Iterable[str] = Path(source).read_text(encoding="utf-8").splitlines()
        except OSError as exc:
            raise PNPFormatError(f"{source}: cannot read the trace: {exc}") from None
    else:
        lines = source
    records = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except json.JSONDecodeError as exc:
            raise PNPFormatError(f"trace line {number}: not JSON: {exc.msg}") from None
        if not isinstance(record, dict) or "event" not in record:
            raise PNPFormatError(f"trace line {number}: expected an object with an 'event'")
        records.append(record)
    return records


@dataclass
class ReplayResult:
    """What a replay reproduced: the markings after each firing, the labels, the end status."""

    markings: list[Marking] = field(default_factory=list)
    fired: list[str] = field(default_factory=list)
    status: str | None = None


def replay(net: PetriNetPlan, records: Iterable[dict[str, Any]]) -> ReplayResult:
    """Re-fire a trace's transitions on ``net`` from its initial marking, checking that each
    was enabled and that the markings agree with the trace (a divergence raises
    :class:`PNPExecutionError` naming the record). A ``resume`` record ends the replay of
    this net (the rest belongs to the new one)."""
    marking = net.initial_marking()
    result = ReplayResult(markings=[dict(marking)])
    for k, record in enumerate(records):
        event = record.get("event")
        if event == "init":
            recorded = {p: int(n) for p, n in record.get("marking", {}).items()}
            if recorded != marking:
                raise PNPExecutionError(f"trace record {k}: initial marking differs from the net's")
        elif event == "fire":
            t = record.get("transition")
            if t not in net.transitions:
                raise PNPExecutionError(f"trace record {k}: unknown transition {t!r}")
            if not net.marking_enabled(marking, t):
                raise PNPExecutionError(f"trace record {k}: transition {t!r} is not enabled")
            marking = net.fire(marking, t)
            if "marking" in record and {p: int(n) for p, n in record["marking"].items()} != marking:
                raise PNPExecutionError(f"trace record {k}: marking after {t!r} differs")
            result.markings.append(dict(marking))
            result.fired.append(net.transitions[t].label)
        elif event == "end":
            result.status = record.get("status")
        elif event == "resume":
            break
    return result
