"""Train the frame model on the repository's HuRIC folder and write the packaged file.

Run from a checkout: ``python -m kbengine.language.train [--data tests/data/huric/en]
[--out kbengine/language/data/frame_model.pkl]``. Training is deterministic (same data,
same file); it takes about a minute on one core.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from kbengine.language.frame_model import MODEL_FILE, train
from kbengine.language.huric import load_corpus

_ROOT = Path(__file__).resolve().parents[2]


def main(argv: list[str] | None = None) -> int:
    """Train and write the model; exit code 2 when the data folder has no example."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", default=str(_ROOT / "tests" / "data" / "huric" / "en"))
    ap.add_argument("--out", default=str(Path(__file__).resolve().parent / "data" / MODEL_FILE))
    args = ap.parse_args(argv)
    examples = load_corpus(args.data)
    if not examples:
        print(f"train: no HuRIC example under {args.data}", file=sys.stderr)
        return 2
    model = train(examples)
    Path(args.out).write_bytes(model.dumps())
    print(f"trained on {len(examples)} examples -> {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
