"""No crash at process exit: ``sandy kb export`` / ``kb import`` used to segfault (rc -11)
in about one run of four, after their work was done, when SWI-Prolog was halted while
semweb's RDF garbage-collection thread still ran (fixed by ``rdf_stop_gc`` at exit)."""

from __future__ import annotations

import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from tests.kb.test_disjointness import WORLD

RUNS = 12


def _sandy(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "kbengine", *args], capture_output=True,
                          text=True, timeout=300, check=False)


@pytest.mark.slow
def test_export_and_import_exit_with_their_code_every_time(tmp_path: Path) -> None:
    scenario = tmp_path / "s.toml"
    scenario.write_text(WORLD)
    ttl = tmp_path / "kb.ttl"
    assert _sandy("kb", "export", str(scenario), "-o", str(ttl)).returncode == 0
    bad = tmp_path / "bad.ttl"
    bad.write_text(ttl.read_text().replace("\t  sandy:person ;", "\t  sandy:person , sandy:mug ;", 1))

    def one(i: int) -> tuple[str, int, str]:
        if i % 3 == 0:
            done = _sandy("kb", "export", str(scenario), "-o", str(tmp_path / f"e{i}.ttl"))
            return ("export", done.returncode, done.stderr)
        if i % 3 == 1:
            done = _sandy("kb", "import", str(ttl), "--into", str(tmp_path / f"kb{i}"))
            return ("import", done.returncode, done.stderr)
        done = _sandy("kb", "import", str(bad), "--into", str(tmp_path / f"kb{i}"))
        return ("import-inconsistent", done.returncode, done.stderr)

    with ThreadPoolExecutor(max_workers=3) as pool:
        results = list(pool.map(one, range(RUNS)))
    expected = {"export": 0, "import": 0, "import-inconsistent": 2}
    wrong = [(what, rc, err[-300:]) for what, rc, err in results if rc != expected[what]]
    assert wrong == []
    assert not [err for _, _, err in results if "Traceback" in err or "Warning" in err]
