"""Benchmark of qsr/ (issue 4): microseconds per pair for each calculus on 50 random boxes,
and the cost of a "which X are near Y" query with and without the spatial index.

Prints figures only. Baselines: the plain-Python per-pair reference of the same relation
measured in this run, and QSRlib's published cost on this kind of machine (about 9 us per
pair for rcc8 and 11 us for cardir; quoted, not measured here -- QSRlib is not installed).

    .venv/bin/python bench/qsr.py [--seed S]
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

# this script is bench/qsr.py: keep its folder off the path so "import qsr" finds the package
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).parent.resolve()]

import numpy as np  # noqa: E402

import qsr  # noqa: E402
from qsr import ObjectArrays, SpatialIndex, box_region, compute, evaluate  # noqa: E402
from qsr.calculi import CALCULI, tuples_for  # noqa: E402
from qsr.directions import cardir_box_scalar  # noqa: E402
from qsr.topology import rcc8_box_scalar  # noqa: E402

QSRLIB_US_PER_PAIR = {"rcc8": 9.0, "cardir": 11.0}


def best_seconds(fn: Callable[[], object], repeat: int = 7, number: int = 1) -> float:
    """The best of ``repeat`` timings of ``number`` calls, per call."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - start) / number)
    return best


def bench_calculi(rng: np.random.Generator) -> None:
    n = 50
    rows = np.column_stack([rng.uniform(0, 50, (n, 2)), rng.uniform(3, 6, (n, 2))])
    objs = ObjectArrays.from_xywl([f"o{i}" for i in range(n)], rows, rng.uniform(-180, 180, n))
    pairs = tuples_for(n, 2)
    triples = tuples_for(n, 3)
    print(f"calculi on {n} random boxes: {len(pairs)} ordered pairs, {len(triples)} triples")
    print(f"{'calculus':<12}{'us/tuple':>10}{'vs scalar':>11}{'vs QSRlib':>11}")
    boxes = [tuple(b) for b in objs.boxes]
    scalar = {
        "rcc8": lambda: [rcc8_box_scalar(boxes[i], boxes[j]) for i, j in pairs.tolist()],
        "cardir": lambda: [cardir_box_scalar(boxes[i], boxes[j]) for i, j in pairs.tolist()],
    }
    for cid, calc in CALCULI.items():
        tuples = pairs if calc.arity == 2 else triples
        seconds = best_seconds(lambda cid=cid, tuples=tuples: compute(cid, objs, tuples), number=5)
        us = seconds / len(tuples) * 1e6
        vs_scalar = vs_qsrlib = ""
        if cid in scalar:
            scalar_us = best_seconds(scalar[cid], repeat=3) / len(pairs) * 1e6
            vs_scalar = f"{scalar_us / us:9.0f}x"
            vs_qsrlib = f"{QSRLIB_US_PER_PAIR[cid] / us:9.0f}x"
            print(f"{cid + ' (py)':<12}{scalar_us:10.3f}  (plain-Python per-pair reference)")
        print(f"{cid:<12}{us:10.3f}{vs_scalar:>11}{vs_qsrlib:>11}")


def bench_evaluate(rng: np.random.Generator) -> None:
    regions = [
        box_region(f"o{i}", *rng.uniform(0, 50, 2), *rng.uniform(3, 6, 2), heading=0.0)
        for i in range(50)
    ]
    print("\nper-pair evaluate on exact geometry (us per call, 2450 pairs):")
    for relation in ("near", "next_to", "on", "left_of", "north_of"):
        def run(relation=relation):
            for a in regions:
                for b in regions:
                    if a is not b:
                        evaluate(relation, a, [b])

        print(f"  {relation:<10}{best_seconds(run, repeat=3) / 2450 * 1e6:10.2f}")


def bench_index(rng: np.random.Generator) -> None:
    print('\n"which X are near Y" (ms per query; constant density, ~1 object per 4 m^2):')
    print(f"{'objects':>8}{'index':>10}{'no index':>11}{'speed-up':>10}{'hits':>6}")
    for n in (100, 1_000, 10_000):
        side = float(np.sqrt(4.0 * n))
        xy = rng.uniform(0, side, (n, 2))
        wl = rng.uniform(0.2, 1.5, (n, 2))
        regions = [box_region(f"r{i}", *p, *s) for i, (p, s) in enumerate(zip(xy, wl))]
        index = SpatialIndex(regions)
        grounds = [regions[k] for k in rng.choice(n, 5, replace=False)]
        def indexed(index=index, grounds=grounds):
            return [index.query("near", g) for g in grounds]

        def exhaustive(index=index, grounds=grounds):
            return [index.query_all("near", g) for g in grounds]

        fast = best_seconds(indexed, repeat=3) / 5
        slow = best_seconds(exhaustive, repeat=1 if n >= 10_000 else 3) / 5
        hits = sum(len(index.query("near", g)) for g in grounds) / 5
        print(f"{n:>8}{fast * 1e3:10.3f}{slow * 1e3:11.2f}{slow / fast:9.0f}x{hits:6.1f}")


def main() -> None:
    """Run every benchmark and print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=4)
    args = parser.parse_args()
    print(f"qsr benchmark, seed {args.seed}, numpy {np.__version__}, {len(qsr.CALCULI)} calculi")
    bench_calculi(np.random.default_rng(args.seed))
    bench_evaluate(np.random.default_rng(args.seed))
    bench_index(np.random.default_rng(args.seed))


if __name__ == "__main__":
    main()
