"""Benchmark of the knowledge base (issue 2): asserts/s, query latency, incremental check.

Prints figures; nothing is asserted.  For scale: KnowRob's published figure is about
0.2 s per fact through its ROS interface.  Run: ``.venv/bin/python bench/kb.py``
(``--bulk`` for the bulk figures of issue 19 alone).

The bulk figures (issue 19) are ratios to a floor measured in the same run: inserting
100k ``instance_of`` facts in one checked transaction (``KnowledgeBase.apply``) against the
same ``assertz`` calls in a native ``swipl`` process, and listing the 100k instances
(``KnowledgeBase.instances``) against ``findall/3`` over them there.  Times are CPU seconds
(this process: Python and the embedded Prolog; the floor: ``statistics(cputime)``), so a
busy machine does not skew them; targets: at most 8x and at least 200k facts/s for the
insert, at most 60 ms for the listing.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time

from kbengine.kb import Change, KnowledgeBase, Term

SIZES = (1_000, 10_000, 100_000)


def build(n: int) -> KnowledgeBase:
    """A KB with n instances of a small hierarchy, each on a support."""
    kb = KnowledgeBase()
    kb.add_class("furniture", "object")
    kb.add_class("platform", "furniture")
    kb.add_class("tool", "object")
    kb.add_class("screwdriver", "tool")
    changes: list[Change] = []
    for i in range(n // 10):
        changes.append(Change.tell("instance_of", f"p{i}", "platform"))
    for i in range(n - n // 10):
        changes.append(Change.tell("instance_of", f"s{i}", "screwdriver"))
        changes.append(Change.tell("on", f"s{i}", f"p{i % (n // 10)}"))
    result = kb.apply(changes)
    assert result.committed
    return kb


def percentiles(samples: list[float]) -> tuple[float, float]:
    s = sorted(samples)
    return s[len(s) // 2], s[min(len(s) - 1, int(len(s) * 0.99))]


def bench_asserts() -> None:
    print("== asserts")
    kb = KnowledgeBase()
    n = 2_000
    t = time.perf_counter()
    for i in range(n):
        kb.add_instance(f"o{i}", "object")
    dt = time.perf_counter() - t
    print(f"one by one (checked transaction each, no journal): {n / dt:10.0f} facts/s")
    kb.close()
    with tempfile.TemporaryDirectory() as d:
        kb = KnowledgeBase(d)
        n2 = 300
        t = time.perf_counter()
        for i in range(n2):
            kb.add_instance(f"o{i}", "object")
        dt = time.perf_counter() - t
        print(f"one by one with fsync'd journal:                   {n2 / dt:10.0f} facts/s")
        kb.close()
    for journal in (False, True):
        with tempfile.TemporaryDirectory() as d:
            kb = KnowledgeBase(d if journal else None)
            n3 = 50_000
            changes = [Change.tell("instance_of", f"x{i}", "object") for i in range(n3)]
            t = time.perf_counter()
            result = kb.apply(changes)
            dt = time.perf_counter() - t
            assert result.committed
            label = "in one transaction" + (" with journal" if journal else "")
            print(f"{label:<51}: {n3 / dt:10.0f} facts/s   (KnowRob ~5 facts/s)")
            kb.close()


def bench_queries() -> None:
    print("== query latency (Python bridge vs the same query looped inside swipl)")
    for n in SIZES:
        kb = build(n)
        names = [f"s{i}" for i in range(0, n - n // 10, max(1, (n - n // 10) // 2000))]
        for label, make in [
            ("instance_of(E, screwdriver)", lambda e: ("instance_of", e, "screwdriver")),
            ("type_of(E, object)", lambda e: ("type_of", e, "object")),
            ("type_of(e) list", None),
        ]:
            samples = []
            for e in names:
                t = time.perf_counter()
                if make is None:
                    kb.type_of(e)
                else:
                    kb.holds(*make(e))
                samples.append(time.perf_counter() - t)
            p50, p99 = percentiles(samples)
            if make is None:
                goals = [Term("type_of", (e, Term("_dummy_var_", ()))) for e in names[:0]]
                ratio = ""
            else:
                goals = [Term(make(e)[0], make(e)[1:]) for e in names]
                inside = kb._call("kb_bench", goals)
                ratio = f"  swipl {inside * 1e6:7.1f} us  ratio {p50 / max(inside, 1e-9):5.1f}x"
            print(f"n={n:>7}  {label:<28} p50 {p50 * 1e6:7.1f} us  p99 {p99 * 1e6:7.1f} us"
                  f"{ratio}")
        all_samples = []
        for _ in range(5):
            t = time.perf_counter()
            kb.instances("platform")
            all_samples.append(time.perf_counter() - t)
        print(f"n={n:>7}  instances(platform) ({n // 10} results)  "
              f"median {statistics.median(all_samples) * 1e3:7.1f} ms")
        kb.close()


def bench_consistency() -> None:
    print("== consistency check after one change")
    for n in SIZES:
        kb = build(n)
        samples = []
        for i in range(50):
            change = [Change.tell("instance_of", f"new{i}", "screwdriver"),
                      Change.tell("on", f"new{i}", "p0")]
            t = time.perf_counter()
            result = kb.apply(change)
            samples.append(time.perf_counter() - t)
            assert result.committed
        p50, p99 = percentiles(samples)
        bad = []
        for i in range(20):
            t = time.perf_counter()
            other = f"p{(i + 1) % (n // 10)}"  # s{i} is on p{i}: a second support
            result = kb.apply([Change.tell("on", f"s{i}", other)])
            bad.append(time.perf_counter() - t)
            assert not result.committed
        b50, _ = percentiles(bad)
        tbox = []
        for i in range(20):
            t = time.perf_counter()
            kb.add_class(f"new_class_{i}", "furniture")
            tbox.append(time.perf_counter() - t)
        t50, _ = percentiles(tbox)
        t = time.perf_counter()
        kb.declare_disjoint("tool", "location")  # looks at every tool: 90% of the KB
        disjoint = time.perf_counter() - t
        t = time.perf_counter()
        violations = kb.violations()
        full = time.perf_counter() - t
        assert violations == []
        print(f"n={n:>7}  incremental (apply+check+commit) p50 {p50 * 1e3:6.2f} ms "
              f"p99 {p99 * 1e3:6.2f} ms | rejected change p50 {b50 * 1e3:6.2f} ms "
              f"| full check {full * 1e3:8.1f} ms")
        print(f"{'':11}TBox: new class p50 {t50 * 1e3:6.2f} ms | new disjoint(tool, location) "
              f"{disjoint * 1e3:8.1f} ms")
        kb.close()


BULK = 100_000

NATIVE = """
facts(N, Fs) :- N1 is N - 1,
    findall(instance_of(E, object), (between(0, N1, I), format(atom(E), 'x~d', [I])), Fs).
cpu(G, T) :- garbage_collect, statistics(cputime, T0), call(G), statistics(cputime, T1),
    T is T1 - T0.
main :- facts(%d, Fs), dynamic(nat:instance_of/2),
    cpu(forall(member(F, Fs), assertz(nat:F)), Insert),
    cpu(findall(E, nat:instance_of(E, object), _), List),
    format("~6f ~6f~n", [Insert, List]).
"""


def native_floor(n: int) -> tuple[float, float]:
    """CPU seconds of ``n`` plain asserts and of listing them, in a native ``swipl``."""
    with tempfile.TemporaryDirectory(prefix="sandy-bench-") as folder:
        script = f"{folder}/native.pl"
        with open(script, "w", encoding="utf-8") as file:
            file.write(NATIVE % n)
        out = subprocess.run(["swipl", "-q", "-g", "main", "-t", "halt", script],
                             capture_output=True, text=True, check=True).stdout.split()
    return float(out[0]), float(out[1])


def cpu(fn) -> tuple[float, object]:
    """CPU seconds of ``fn()`` in this process (Python and the embedded Prolog)."""
    start = time.process_time()
    value = fn()
    return time.process_time() - start, value


def bench_bulk(n: int = BULK, repeats: int = 3) -> None:
    """Bulk insert and listing against native swipl (issue 19)."""
    print(f"== bulk: {n} instance_of facts in one checked transaction, then listed")
    inserts, listings, floors = [], [], []
    for _ in range(repeats):
        kb = KnowledgeBase()
        changes = [Change.tell("instance_of", f"x{i}", "object") for i in range(n)]
        seconds, result = cpu(lambda kb=kb, changes=changes: kb.apply(changes))
        assert result.committed and len(result.changes) == n
        inserts.append(seconds)
        seconds, names = cpu(lambda kb=kb: kb.instances("object"))
        assert len(names) == n
        listings.append(seconds)
        kb.close()
        floors.append(native_floor(n))
    insert, listing = statistics.median(inserts), statistics.median(listings)
    native_insert = statistics.median(f[0] for f in floors)
    native_list = statistics.median(f[1] for f in floors)
    print(f"insert  {insert * 1e3:8.1f} ms cpu  {n / insert:9.0f} facts/s (target >= 200000)"
          f"  native swipl assertz {native_insert * 1e3:6.1f} ms"
          f"  ratio {insert / native_insert:5.1f}x (target <= 8x)")
    print(f"listing {listing * 1e3:8.1f} ms cpu (target <= 60 ms)"
          f"  native swipl findall {native_list * 1e3:6.1f} ms"
          f"  ratio {listing / native_list:5.1f}x")


def main() -> int:
    print(f"python {sys.version.split()[0]}")
    bench_bulk()
    if "--bulk" in sys.argv[1:]:
        return 0
    bench_asserts()
    bench_queries()
    bench_consistency()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
