"""Console sessions: a world's knowledge is kept with that world (``sandy repl``).

A session is one folder: the KB's journal (``journal.jsonl``), the simulated world's state
when the session last stood still (``world-<sha256>.state``) and ``session.json``, which
names the scenario (its title, file and the SHA-256 of its text), the world file, the
SHA-256 of the journal as it was when the world was saved, and the robot's own state
(the geometry it believes, names it resolved, its random generator). By default each
scenario has its own folder under :data:`SESSIONS_DIR` (``~/.sandy/sessions/``), named
``STEM-HASH`` after the scenario's file name and text, so another world, or the same
file once edited, never resumes knowledge that does not belong to it.

On open, a session is resumed only when the journal is exactly the one that was saved
with the world: then the world is restored and the robot believes what it believed. When
they disagree (the process died while a command ran, the folder was edited, or it was
written by an older Sandy), the old files are moved into ``stale-N/`` and the session
starts from the scenario's knowledge -- never a reset world under an old KB, never
knowledge thrown away silently.

The world state is a pickle of the simulator (:meth:`sim2d.World.snapshot`): a session
folder is trusted like any file that a program of yours writes; do not open folders
from someone else.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from kbengine.errors import KBInputError

__all__ = ["SESSIONS_DIR", "Session", "SessionState", "session_key"]

#: Where the console keeps one folder per scenario unless ``--kb-dir`` says otherwise.
SESSIONS_DIR = Path("~/.sandy/sessions")
#: The files of a session folder.
JOURNAL = "journal.jsonl"
META = "session.json"
LOCK = "session.lock"
FORMAT = 1


def _sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def session_key(path: Path) -> str:
    """The folder name of a scenario's session: its file stem and the hash of its text."""
    stem = "".join(ch if ch.isalnum() or ch in "-_" else "_" for ch in path.stem) or "world"
    return f"{stem}-{_sha256(path.read_bytes())[:12]}"


@dataclass
class SessionState:
    """What a resumed session gives back: the world's state and the robot's."""

    world: bytes
    time: float
    robot: dict[str, Any]


class Session:
    """One open session folder, locked against a second console while it is open.

    ``status`` says how it began: ``"resumed"``, ``"new"``, ``"fresh"`` (``--fresh`` or
    ``:reset``) or ``"stale"`` (the saved knowledge did not match its world; ``note``
    says why and where the old files went).
    """

    def __init__(self, folder: Path, scenario_path: Path, scenario_name: str, *,
                 fresh: bool = False, explicit: bool = False) -> None:
        self.folder = Path(folder).expanduser()
        self.scenario_path = Path(scenario_path)
        self.scenario_name = scenario_name
        self.scenario_sha = _sha256(self.scenario_path.read_bytes())
        self.status = "new"
        self.note = ""
        self.state: SessionState | None = None
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            self._lock: IO[bytes] | None = open(self.folder / LOCK, "ab")  # noqa: SIM115
        except OSError as exc:
            raise KBInputError(f"cannot use {self.folder} for the session: {exc.strerror or exc}") from None
        try:
            fcntl.lockf(self._lock.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self._lock.close()
            self._lock = None
            raise KBInputError(f"the session in {self.folder} is open in another sandy repl") from None
        try:
            self._open(fresh=fresh, explicit=explicit)
        except BaseException:
            self.close()
            raise

    @property
    def journal_dir(self) -> Path:
        """The folder the KB journals into (the session folder itself)."""
        return self.folder

    # ------------------------------------------------------------------ opening
    def _meta(self) -> dict[str, Any] | None:
        path = self.folder / META
        if not path.exists():
            return None
        try:
            meta = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError, UnicodeDecodeError):
            return {}
        return meta if isinstance(meta, dict) else {}

    def _open(self, *, fresh: bool, explicit: bool) -> None:
        meta = self._meta()
        journal = self.folder / JOURNAL
        if fresh:
            self.wipe()
            self.status = "fresh"
            return
        if meta is None and not journal.exists():
            return  # a new session
        scenario = (meta or {}).get("scenario") or {}
        if explicit and meta and scenario.get("sha256") not in (None, self.scenario_sha):
            raise KBInputError(
                f"{self.folder} holds the session of {scenario.get('name')!r} "
                f"({scenario.get('path')}), not of {self.scenario_name!r}: choose another --kb-dir, "
                "or start this world there with --fresh")
        why = self._disagreement(meta, journal)
        if why is None:
            self.status = "resumed"
            return
        self.note = f"{why}; kept in {self._set_aside()}"
        self.status = "stale"

    def _disagreement(self, meta: dict[str, Any] | None, journal: Path) -> str | None:
        """Why the saved knowledge cannot be resumed with its world, or None (and load it)."""
        if not meta:
            return "the knowledge has no saved world"
        if meta.get("format") != FORMAT:
            return f"the session was saved in another format ({meta.get('format')!r})"
        if (meta.get("scenario") or {}).get("sha256") != self.scenario_sha:
            return "the session belongs to another version of the scenario"
        world = meta.get("world") or {}
        try:
            data = (self.folder / str(world.get("file"))).read_bytes()
            journal_bytes = journal.read_bytes() if journal.exists() else b""
        except OSError:
            return "the saved world is missing"
        if _sha256(data) != world.get("sha256"):
            return "the saved world is damaged"
        if _sha256(journal_bytes) != world.get("journal_sha256"):
            return "the knowledge changed after the world was saved (a command did not finish)"
        self.state = SessionState(data, float(world.get("time", 0.0)), dict(meta.get("robot") or {}))
        return None

    def _set_aside(self) -> Path:
        n = 1
        while (self.folder / f"stale-{n}").exists():
            n += 1
        aside = self.folder / f"stale-{n}"
        aside.mkdir()
        for path in self._files():
            os.replace(path, aside / path.name)
        return aside

    def _files(self) -> list[Path]:
        """The session's own files (journal, world states, metadata), not the lock or stale-N/."""
        names = [JOURNAL, META, JOURNAL.replace(".jsonl", ".tmp")]
        found = [self.folder / n for n in names if (self.folder / n).exists()]
        found += sorted(self.folder.glob("world-*.state"))
        return found

    def wipe(self) -> None:
        """Forget the session's knowledge and world (``--fresh``, ``:reset``)."""
        for path in self._files():
            path.unlink()
        self.state = None

    # ------------------------------------------------------------------ saving
    def save(self, world_state: bytes, time: float, robot: dict[str, Any]) -> None:
        """Save the world beside the journal as it is now, and the robot's own state.

        The world file is named by its hash and written before ``session.json`` (which
        is replaced atomically), so a crash leaves the previous consistent pair.
        """
        digest = _sha256(world_state)
        name = f"world-{digest[:16]}.state"
        journal = self.folder / JOURNAL
        meta = {
            "format": FORMAT,
            "scenario": {"name": self.scenario_name, "path": str(self.scenario_path),
                         "sha256": self.scenario_sha},
            "world": {"file": name, "sha256": digest, "time": time,
                      "journal_sha256": _sha256(journal.read_bytes() if journal.exists() else b"")},
            "robot": robot,
        }
        _write_atomic(self.folder / name, world_state)
        _write_atomic(self.folder / META, json.dumps(meta, indent=1, sort_keys=True).encode("utf-8"))
        for old in self.folder.glob("world-*.state"):
            if old.name != name:
                old.unlink()

    def close(self) -> None:
        """Release the folder (the files stay)."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)
