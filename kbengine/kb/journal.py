"""The journal of a knowledge base: committed transactions, append-only (thesis 6.3.2).

A robot resumes where it stopped: every transaction the KB commits is appended to
``DIR/journal.jsonl`` as one line ``CRC32 JSON\\n`` (the CRC of the JSON text, in hex) and
the file is fsync'd before :meth:`KnowledgeBase.apply` returns, so a committed
transaction survives ``kill -9``.  One process at a time writes a journal (a POSIX
``lockf`` lock, dropped by the kernel when the process dies); inside one process, keeping
a single writer per journal directory is the caller's job (close the old KB first).  On open, the records are replayed in order and the KB
they give is checked for consistency.  The newline that ends a record is its commit marker:
what follows the last newline is a torn write (the process died while writing it); it is
copied aside to ``journal.jsonl.torn-N`` and cut off, so the next append starts on a clean
line.  Any damaged complete record -- the last one included -- raises
:class:`KBJournalError` naming the file and the record, and leaves the file untouched.

A record is ``{"seq": N, "changes": [[op, pred, [args...]], ...]}`` with values encoded by
:func:`kbengine.kb.terms.encode_value` (atoms as JSON strings, Prolog strings as
``{"text": ...}``), never as Prolog text.
"""

from __future__ import annotations

import fcntl
import json
import os
import shutil
import zlib
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO

from kbengine.errors import KBJournalError
from kbengine.kb.terms import Change, decode_value, encode_value

__all__ = ["JOURNAL_FILE", "Journal", "read_records"]

#: The file inside a journal directory.
JOURNAL_FILE = "journal.jsonl"


def _encode(seq: int, changes: Sequence[Change]) -> bytes:
    payload = json.dumps(
        {"seq": seq,
         "changes": [[c.op, c.pred, [encode_value(a) for a in c.args]] for c in changes]},
        ensure_ascii=True, separators=(",", ":"),
    )
    crc = zlib.crc32(payload.encode("ascii"))
    return f"{crc:08x} {payload}\n".encode("ascii")


def _decode(line: bytes) -> tuple[int, list[Change]]:
    """The record of one complete line; raises ValueError saying what is damaged."""
    try:
        text = line.decode("ascii")
        crc_text, payload = text.rstrip("\n").split(" ", 1)
        if int(crc_text, 16) != zlib.crc32(payload.encode("ascii")):
            raise ValueError("its checksum does not match its contents")
        data = json.loads(payload)
        changes = [Change(op, pred, tuple(decode_value(a) for a in args))
                   for op, pred, args in data["changes"]]
        return int(data["seq"]), changes
    except (KeyError, TypeError, UnicodeDecodeError, RecursionError) as exc:
        raise ValueError(f"it is not a journal record ({type(exc).__name__})") from None
    except ValueError as exc:
        raise ValueError(str(exc) if "checksum" in str(exc) else "it is not a journal record") from None


def read_records(path: Path) -> tuple[list[list[Change]], int]:
    """The records of a journal file and the byte length of its complete part.

    Every complete line (ending in the newline that :meth:`Journal.append` writes last,
    the commit marker) must be a valid record numbered in order; anything else raises
    :class:`KBJournalError` naming the file and the record. What follows the last newline
    is a torn write -- a transaction that never committed -- and is not a record.
    """
    if not path.exists():
        return [], 0
    data = path.read_bytes()
    records: list[list[Change]] = []
    offset = 0
    lines = data.split(b"\n")
    for i, raw in enumerate(lines[:-1]):  # the part after the last newline is torn or empty
        try:
            seq, changes = _decode(raw + b"\n")
        except ValueError as exc:
            raise KBJournalError(f"{path}: record {i + 1} is damaged: {exc}; the journal is "
                                 "left as it is (restore it, or move it away to start "
                                 "afresh)") from None
        if seq != i + 1:
            raise KBJournalError(f"{path}: record {i + 1} is numbered {seq}: records are "
                                 "missing, repeated or out of order; the journal is left as it is")
        records.append(changes)
        offset += len(raw) + 1
    return records, offset


class Journal:
    """An append-only, fsync'd log of committed transactions in ``directory``."""

    def __init__(self, directory: Path, *, fsync: bool = True) -> None:
        self.directory = Path(directory)
        self.fsync = fsync
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            self.path = self.directory / JOURNAL_FILE
            self._records, valid = read_records(self.path)
            fresh = not self.path.exists()
            self._file: IO[bytes] | None = open(self.path, "ab")  # noqa: SIM115
            try:  # one writing process per journal: two would interleave their records
                fcntl.lockf(self._file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                self._file.close()
                self._file = None
                raise KBJournalError(f"the journal in {directory} is in use by another "
                                     "process") from None
            self.torn: Path | None = None
            if self._file.tell() != valid:  # a torn last write: keep it aside, then cut it
                self.torn = _set_aside(self.path)
                self._file.truncate(valid)
                self._file.seek(valid)
            if fresh and fsync:
                _fsync_dir(self.directory)
        except OSError as exc:
            raise KBJournalError(f"cannot open the journal in {directory}: {exc}") from exc
        self._seq = len(self._records)

    def records(self) -> Iterator[list[Change]]:
        """The committed transactions found on open, oldest first (each once)."""
        records, self._records = self._records, []
        yield from records

    def append(self, changes: Sequence[Change]) -> None:
        """Append one committed transaction and make it durable (fsync)."""
        if self._file is None:
            raise KBJournalError(f"the journal in {self.directory} is closed")
        self._seq += 1
        self._file.write(_encode(self._seq, changes))
        self._file.flush()
        if self.fsync:
            os.fsync(self._file.fileno())

    def rewrite(self, changes: Sequence[Change]) -> None:
        """Replace the journal by one record of ``changes`` (a snapshot), atomically.

        The new file is written and fsync'd beside the old one, then renamed over it, so a
        crash leaves either the old journal or the new one.
        """
        if self._file is None:
            raise KBJournalError(f"the journal in {self.directory} is closed")
        tmp = self.path.with_suffix(".tmp")
        try:
            with open(tmp, "wb") as f:
                f.write(_encode(1, changes))
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, self.path)
            _fsync_dir(self.directory)
            old, self._file = self._file, open(self.path, "ab")  # noqa: SIM115
            fcntl.lockf(self._file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            old.close()
        except OSError as exc:
            raise KBJournalError(f"cannot rewrite the journal in {self.directory}: {exc}") from exc
        self._seq = 1

    def close(self) -> None:
        """Close the file (records already appended are durable)."""
        if self._file is not None:
            self._file.close()
            self._file = None


def _set_aside(path: Path) -> Path:
    """Copy the journal as it was found to ``journal.jsonl.torn-N`` (the first free N)."""
    n = 1
    while path.with_name(f"{path.name}.torn-{n}").exists():
        n += 1
    aside = path.with_name(f"{path.name}.torn-{n}")
    shutil.copyfile(path, aside)
    return aside


def _fsync_dir(directory: Path) -> None:
    fd = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
