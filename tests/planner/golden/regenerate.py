"""Regenerate the golden PDDL files of tests/planner/golden/ (see README.md there).

    .venv/bin/python tests/planner/golden/regenerate.py

Run it only after a deliberate change of the domain or of the PDDL layout, and review the
diff: the golden test fails on any other change of the written files.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2]))  # the repository root, for tests.planner.examples

from planner import write_pddl  # noqa: E402
from tests.planner.examples import EXAMPLES  # noqa: E402

GOLDEN_EXAMPLE = "fetch_unseen_screwdriver"
"""The example written to the golden files."""


def main() -> int:
    """Write domain.pddl and problem.pddl of :data:`GOLDEN_EXAMPLE` next to this script."""
    example = EXAMPLES[GOLDEN_EXAMPLE]
    for path in write_pddl(example.snapshot, example.goals, HERE):
        print(f"wrote {path.relative_to(HERE.parents[2])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
