"""Regenerate the golden PNML and DOT files: ``.venv/bin/python tests/pnp/golden/regen.py``.

Run it after an intended change to the compiler or the PNML/DOT writers, review the diff,
and commit the files with the change.
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parents[2]))

from planner.pnp import dot_string, pnml_string  # noqa: E402
from tests.pnp.golden.cases import cases  # noqa: E402


def main() -> None:
    """Write every golden file next to this script."""
    for stem, (net, flavour) in cases().items():
        (HERE / f"{stem}.pnml").write_text(pnml_string(net, flavour=flavour), encoding="utf-8")
        (HERE / f"{stem}.dot").write_text(dot_string(net), encoding="utf-8")
        print(f"wrote {stem}.pnml and {stem}.dot")


if __name__ == "__main__":
    main()
