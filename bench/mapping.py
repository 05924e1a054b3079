"""Benchmark of the semantic map (thesis 6.1.2, Alg. 4): prints figures, asserts nothing.

1. events per second through phi_ISM with 100, 1k and 10k known entities (per-event cost
   and its ratio to the 100-entity baseline measured in the same run);
2. A-Grid build time and compression on a 1000 x 1000 map (and the other approximations);
3. compression and structural bias (Def. 4.4, measured as in 6.1.2) of every approximation
   on seeded generated worlds and on the real floor plan of tests/semantic_map/data.

Run: ``.venv/bin/python bench/mapping.py [--seed S] [--events N]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np
from shapely.geometry import Polygon, box

from kbengine.kb import KnowledgeBase
from kbengine.kb.terms import Change
from kbengine.semantic_map import approximation as ap
from kbengine.semantic_map.events import Event, absence_event
from kbengine.semantic_map.metric_map import load_map
from kbengine.semantic_map.model import EntityGeometry, SemanticMap
from kbengine.semantic_map.phi_ism import process_event

ROOT = Path(__file__).resolve().parent.parent
CLASSES = [("furniture", "object"), ("platform", "furniture"), ("table", "furniture"), ("tool", "object"),
           ("screwdriver", "tool"), ("container", "object"), ("box", "container")]
FURNITURE = {"table", "platform", "shelf", "cabinet", "bed", "sofa"}


def populated(n: int, rng: np.random.Generator, plan: ap.FloorPlan) -> SemanticMap:
    """A semantic map with n known entities (platforms and boxes) spread over the plan."""
    kb = KnowledgeBase()
    for child, parent in CLASSES:
        kb.add_class(child, parent)
    sm = SemanticMap(kb, plan.metric)
    w = plan.metric.width * plan.metric.resolution
    h = plan.metric.height * plan.metric.resolution
    changes: list[Change] = []
    for k in range(n):
        cls = "platform" if k % 4 == 0 else "box"
        x, y = rng.uniform(0.5, w - 1.5), rng.uniform(0.5, h - 1.0)
        g = box(x, y, x + (1.2 if cls == "platform" else 0.3), y + (0.6 if cls == "platform" else 0.3))
        name = f"{cls}_{k + 1}"
        changes.append(Change.tell("instance_of", name, cls))
        changes += [Change.tell(f[0], *f[1:]) for f in sm.ps_facts(name, g)]
        sm.put_geometry(EntityGeometry(name, cls, g, None, None, "bench", 0.0))
    sm.counters = {"platform": n, "box": n}
    for start in range(0, len(changes), 20000):
        kb.apply(changes[start : start + 20000], check=False)
    return sm


def event_stream(sm: SemanticMap, count: int, rng: np.random.Generator) -> list[Event]:
    """New objects, re-observations of known ones (slightly moved) and absences, mixed."""
    names = sorted(sm.entities)
    platforms = [n for n in names if n.startswith("platform")]
    boxes = [n for n in names if n.startswith("box")]
    w = sm.metric.width * sm.metric.resolution
    h = sm.metric.height * sm.metric.resolution
    out = []
    for t in range(count):
        kind = t % 4
        if kind in (0, 1):  # a new screwdriver somewhere
            x, y = rng.uniform(0.5, w - 1), rng.uniform(0.5, h - 1)
            out.append(Event("screwdriver", box(x, y, x + 0.25, y + 0.05), "bench", float(t)))
        elif kind == 2:  # a known box seen again, moved by a few centimetres
            name = names[int(rng.integers(len(names)))]
            c = sm.entities[name].geometry.centroid
            dx, dy = rng.normal(0, 0.05, 2)
            out.append(Event("box" if name.startswith("box") else "platform",
                             box(c.x - 0.15 + dx, c.y - 0.15 + dy, c.x + 0.15 + dx, c.y + 0.15 + dy), "bench", float(t)))
        else:  # the robot looks for a known box on a platform and does not see it there
            platform = platforms[int(rng.integers(len(platforms)))]
            item = boxes[int(rng.integers(len(boxes)))]
            out.append(absence_event(item, platform, time=float(t)))
    return out


def bench_phi_ism(seed: int, events: int) -> list[dict]:
    plan = ap.generate_floor_plan(seed, size=(50.0, 50.0), rooms=(6, 6), furniture_per_room=0, objects_per_room=0)
    rows = []
    for n in (100, 1000, 10000):
        rng = np.random.default_rng(seed)
        t0 = time.perf_counter()
        sm = populated(n, rng, plan)
        setup = time.perf_counter() - t0
        stream = event_stream(sm, events, rng)
        statuses: dict[str, int] = {}
        per_event = []
        for e in stream:
            s = time.perf_counter()
            r = process_event(sm, e)
            per_event.append(time.perf_counter() - s)
            statuses[r.status.value] = statuses.get(r.status.value, 0) + 1
        assert sm.kb.is_consistent()
        total = sum(per_event)
        rows.append({"known": n, "events": len(stream), "events_per_s": len(stream) / total,
                     "p50_ms": 1000 * statistics.median(per_event),
                     "p99_ms": 1000 * float(np.percentile(per_event, 99)), "setup_s": setup, "statuses": statuses})
        sm.kb.close()
    base = rows[0]["p50_ms"]
    for row in rows:
        row["p50_ratio_to_100"] = row["p50_ms"] / base
    return rows


def bench_agrid(seed: int) -> list[dict]:
    plan = ap.generate_floor_plan(seed, size=(50.0, 50.0), rooms=(6, 6))
    assert plan.metric.width == 1000 and plan.metric.height == 1000
    rows = []
    for method in ("agrid", "grid", "bbox"):
        times = []
        for _ in range(3):
            t0 = time.perf_counter()
            a = ap.build(method, plan.metric)
            times.append(time.perf_counter() - t0)
        rows.append({"method": method, "map": "1000x1000", "cells": a.cells,
                     "compression": a.compression(plan.metric), "build_ms_best_of_3": 1000 * min(times)})
    return rows


def _split(entities: dict) -> tuple[dict, dict]:
    furniture = {n: g for n, (c, g) in entities.items() if c in FURNITURE}
    objects = {n: g for n, (c, g) in entities.items() if c not in FURNITURE}
    return furniture, objects


def bench_bias(seed: int) -> list[dict]:
    rows = []
    plans = [ap.generate_floor_plan(seed + k) for k in range(5)]
    real = load_map(ROOT / "tests/semantic_map/data/floor.yaml")
    truth = json.loads((ROOT / "tests/semantic_map/data/floor_entities.json").read_text())
    real_entities = {n: (e["class"], Polygon(e["polygon"])) for n, e in truth.items()}
    for method in ("agrid", "grid", "bbox"):
        for group in ("furniture", "objects", "all"):
            comp, bias, ext = [], [], []
            for plan in plans:
                furniture, objects = _split(plan.entities)
                chosen = {"furniture": furniture, "objects": objects, "all": {**furniture, **objects}}[group]
                m = ap.measure(method, plan.metric, chosen)
                comp.append(m.compression)
                bias += list(m.biases.values())
                ext.append(m.extent_bias_mean)
            rows.append({"method": method, "world": f"generated x{len(plans)}", "entities": group,
                         "n": len(bias), "compression": float(np.mean(comp)), "bias_mean": float(np.mean(bias)),
                         "bias_std": float(np.std(bias)), "extent_bias_mean": float(np.mean(ext))})
        m = ap.measure(method, real, {n: g for n, (_, g) in real_entities.items()})
        rows.append({"method": method, "world": "floor.pgm (real)", "entities": "furniture", "n": len(m.biases),
                     "compression": m.compression, "bias_mean": m.bias_mean, "bias_std": m.bias_std,
                     "extent_bias_mean": m.extent_bias_mean})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--events", type=int, default=400)
    args = parser.parse_args()
    print(f"seed {args.seed}")
    print("\n== phi_ISM throughput (mixed events: 50% new, 25% re-observed, 25% absences)")
    print("   (per-event cost should not grow with the number of known entities)")
    print(f"{'known':>6} {'events/s':>9} {'p50 ms':>8} {'p99 ms':>8} {'p50/p50@100':>12} {'setup s':>8}  statuses")
    for r in bench_phi_ism(args.seed, args.events):
        print(f"{r['known']:>6} {r['events_per_s']:>9.1f} {r['p50_ms']:>8.2f} {r['p99_ms']:>8.2f} "
              f"{r['p50_ratio_to_100']:>12.2f} {r['setup_s']:>8.2f}  {r['statuses']}")
    print("\n== approximation build on a 1000 x 1000 map (0.05 m, 36 rooms)")
    for r in bench_agrid(args.seed):
        print(f"{r['method']:>6}: {r['cells']:>7} cells, compression {100 * r['compression']:.2f}%, "
              f"build {r['build_ms_best_of_3']:.1f} ms")
    print("\n== compression and structural bias (area ratio - 1; extent = linear size ratio - 1)")
    print("   thesis (A-Grid, [43]): compression ~98.5%, structural bias 57% +- 18.5")
    for r in bench_bias(args.seed):
        print(f"{r['method']:>6} {r['world']:<18} {r['entities']:<9} n={r['n']:<4} "
              f"compression {100 * r['compression']:6.2f}%  bias {100 * r['bias_mean']:7.1f}% +- {100 * r['bias_std']:6.1f}"
              f"  extent {100 * r['extent_bias_mean']:6.1f}%")


if __name__ == "__main__":
    main()
