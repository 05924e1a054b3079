"""Console sessions (kbengine.app.session): resumed only when the journal is the one
saved with the world; otherwise set aside, never lost; one world per folder."""

from __future__ import annotations

from pathlib import Path

import pytest

from kbengine.app.session import JOURNAL, Session, session_key
from kbengine.errors import KBInputError


@pytest.fixture()
def scenario(tmp_path: Path) -> Path:
    path = tmp_path / "flat.toml"
    path.write_text("name = 'flat'\n", encoding="utf-8")
    return path


def _saved(folder: Path, scenario: Path) -> Session:
    s = Session(folder, scenario, "flat")
    (folder / JOURNAL).write_bytes(b"one record\n")
    s.save(b"the world", 5.0, {"alias": {"x": "y"}})
    s.close()
    return s


def test_a_saved_session_resumes_with_its_world(tmp_path: Path, scenario: Path) -> None:
    folder = tmp_path / "s"
    assert Session(folder, scenario, "flat").status == "new"
    _saved(folder, scenario)
    s = Session(folder, scenario, "flat")
    assert s.status == "resumed"
    assert s.state is not None and s.state.world == b"the world" and s.state.time == 5.0
    assert s.state.robot == {"alias": {"x": "y"}}


def test_knowledge_newer_than_its_world_is_set_aside(tmp_path: Path, scenario: Path) -> None:
    folder = tmp_path / "s"
    _saved(folder, scenario)
    with open(folder / JOURNAL, "ab") as f:  # a command committed, then the console died
        f.write(b"another record\n")
    s = Session(folder, scenario, "flat")
    assert s.status == "stale" and "changed after the world was saved" in s.note
    assert s.state is None and not (folder / JOURNAL).exists()
    assert (folder / "stale-1" / JOURNAL).read_bytes() == b"one record\nanother record\n"


def test_a_folder_belongs_to_one_world(tmp_path: Path, scenario: Path) -> None:
    folder = tmp_path / "s"
    _saved(folder, scenario)
    other = tmp_path / "other.toml"
    other.write_text("name = 'other'\n", encoding="utf-8")
    with pytest.raises(KBInputError, match="holds the session of 'flat'"):
        Session(folder, other, "other", explicit=True)
    s = Session(folder, other, "other", explicit=True, fresh=True)  # --fresh starts over there
    assert s.status == "fresh" and not (folder / JOURNAL).exists()
    assert session_key(scenario) != session_key(other) and session_key(scenario).startswith("flat-")


def test_one_console_at_a_time(tmp_path: Path, scenario: Path) -> None:
    import subprocess
    import sys

    folder = tmp_path / "s"
    s = Session(folder, scenario, "flat")
    code = ("import sys; from pathlib import Path; from kbengine.app.session import Session\n"
            "try:\n Session(Path(sys.argv[1]), Path(sys.argv[2]), 'flat')\n"
            "except Exception as e:\n print(e); sys.exit(3)\n")
    run = subprocess.run([sys.executable, "-c", code, str(folder), str(scenario)],
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 3 and "open in another sandy repl" in run.stdout
    s.close()
