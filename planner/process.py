"""Planner child processes under a timeout: nothing outlives the call that started it.

Two ways to run planner work, with the same guarantees: :func:`run_process` starts a program
(pyperplan, Fast Downward's ``downward`` search binary), :func:`run_forked` runs a Python
function in a forked copy of this interpreter (Fast Downward's translator, already imported
here, so a plan call pays neither an interpreter start nor the translator's imports). Either
child runs in its own session; on timeout, on an exception (Ctrl-C included) and after a
normal exit its whole process group is terminated and the child reaped.

>>> outcome = run_forked(lambda: print("translated") or 0, 10.0)
>>> outcome.returncode, outcome.stdout.strip()
(0, 'translated')
"""

from __future__ import annotations

import contextlib
import gc
import os
import select
import signal
import subprocess
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = ["TERMINATE_GRACE_S", "ProcessOutcome", "run_forked", "run_process"]

TERMINATE_GRACE_S = 0.5
"""Seconds a planner gets to exit after SIGTERM before its process group is killed."""

_CRASHED = 70
"""The exit code of a forked child whose function raised (EX_SOFTWARE)."""


@dataclass(frozen=True)
class ProcessOutcome:
    """What a planner child process did: its exit code (``None`` if it was stopped),
    whether the timeout stopped it, its output and its wall time."""

    returncode: int | None
    timed_out: bool
    stdout: str
    stderr: str
    elapsed_s: float


def _signal_group(pid: int, sig: int, *, leader: bool = True) -> None:
    """Send ``sig`` to the session led by ``pid`` and, with ``leader`` (only while ``pid``
    is not reaped: a reaped pid may be reused), to ``pid`` itself, in case it has not made
    its own session yet."""
    for send in (os.killpg, os.kill) if leader else (os.killpg,):
        with contextlib.suppress(ProcessLookupError, PermissionError):
            send(pid, sig)


def _kill_group(process: subprocess.Popen[bytes]) -> None:
    """Stop ``process`` and everything in its session: SIGTERM, a grace period, SIGKILL,
    and reap it."""
    for sig, wait in ((signal.SIGTERM, TERMINATE_GRACE_S), (signal.SIGKILL, None)):
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(process.pid, sig)
        try:
            process.wait(timeout=wait)
            if sig == signal.SIGTERM:
                # the leader is gone; its children may not be
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(process.pid, signal.SIGKILL)
            return
        except subprocess.TimeoutExpired:
            continue


def run_process(
    command: Sequence[str], timeout: float, *, cwd: Path | None = None,
    stdin: Path | None = None,
) -> ProcessOutcome:
    """Run a planner command in its own session under a wall-clock ``timeout``, reading
    ``stdin`` (a file) or nothing.

    On timeout, on an exception (Ctrl-C included) and after a normal exit, the process group
    is terminated and the child reaped, so no planner process outlives this call.
    """
    start = time.perf_counter()
    with contextlib.ExitStack() as files:
        source = files.enter_context(stdin.open("rb")) if stdin is not None else None
        process = subprocess.Popen(
            list(command), stdin=source if source is not None else subprocess.DEVNULL,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=cwd, start_new_session=True,
        )
    timed_out = False
    out, err = b"", b""
    try:
        out, err = process.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        timed_out = True
    finally:
        if process.returncode is None or timed_out:
            _kill_group(process)
        else:
            # a normal exit: stragglers left in the group (none for FD) are killed too
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(process.pid, signal.SIGKILL)
        if timed_out:
            with contextlib.suppress(subprocess.TimeoutExpired, ValueError):
                out, err = process.communicate(timeout=TERMINATE_GRACE_S)
    return ProcessOutcome(
        returncode=None if timed_out else process.returncode,
        timed_out=timed_out,
        stdout=out.decode(errors="replace"),
        stderr=err.decode(errors="replace"),
        elapsed_s=time.perf_counter() - start,
    )


def _child(work: Callable[[], int], write_fd: int, read_fd: int) -> None:
    """The forked side of :func:`run_forked`: a new session, output into the pipe, the
    default signal dispositions, ``work()``'s result as the exit code. Never returns."""
    code = _CRASHED
    try:
        os.close(read_fd)
        os.setsid()
        for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGPIPE):
            signal.signal(sig, signal.SIG_DFL)
        null = os.open(os.devnull, os.O_RDONLY)
        os.dup2(null, 0)
        os.dup2(write_fd, 1)
        os.dup2(write_fd, 2)
        # fresh stream objects: a lock another thread held at fork time is not ours
        sys.stdout = sys.stderr = open(1, "w", closefd=False)  # noqa: SIM115
        code = work()
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else 1
    except BaseException:  # the child must exit, whatever the work raised
        with contextlib.suppress(BaseException):
            traceback.print_exc()
    finally:
        with contextlib.suppress(BaseException):
            sys.stdout.flush()
        os._exit(code)


def _reap(pid: int, deadline: float) -> int | None:
    """Wait for ``pid`` until ``deadline``; its exit code, or ``None`` if still running."""
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return os.waitstatus_to_exitcode(status)
        if time.perf_counter() >= deadline:
            return None
        time.sleep(0.0005)


def _stop_forked(pid: int) -> None:
    """SIGTERM the child's session, a grace period, SIGKILL; the child is reaped."""
    _signal_group(pid, signal.SIGTERM)
    if _reap(pid, time.perf_counter() + TERMINATE_GRACE_S) is None:
        _signal_group(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    _signal_group(pid, signal.SIGKILL, leader=False)  # what the child left in its session


def run_forked(work: Callable[[], int], timeout: float) -> ProcessOutcome:
    """Run ``work()`` in a forked child in its own session under a wall-clock ``timeout``.

    The child's output (stdout and stderr together, in :attr:`ProcessOutcome.stdout`) comes
    back through a pipe; ``work``'s return value is its exit code (70 if it raised; the
    traceback is in the output). The guarantees are :func:`run_process`'s: on timeout, on an
    exception here (Ctrl-C included) and after a normal exit, the child's process group is
    terminated and the child reaped.
    """
    start = time.perf_counter()
    deadline = start + timeout
    read_fd, write_fd = os.pipe()
    # the parent's objects go to the collector's permanent generation for the fork, so the
    # child's collections do not touch (and so copy) every page of the parent's heap
    gc.freeze()
    try:
        pid = os.fork()
        if pid == 0:
            _child(work, write_fd, read_fd)
    finally:
        gc.unfreeze()  # the child never gets here: it leaves by os._exit
    os.close(write_fd)
    chunks: list[bytes] = []
    timed_out, returncode, finished = False, None, False
    try:
        while True:
            remaining = deadline - time.perf_counter()
            if remaining <= 0 or not select.select([read_fd], [], [], remaining)[0]:
                timed_out = True
                break
            data = os.read(read_fd, 1 << 16)
            if not data:
                break
            chunks.append(data)
        if not timed_out:
            returncode = _reap(pid, deadline)
            timed_out = returncode is None
        finished = not timed_out
    finally:
        os.close(read_fd)
        if finished:
            _signal_group(pid, signal.SIGKILL, leader=False)  # stragglers in its session
        else:
            _stop_forked(pid)
    return ProcessOutcome(
        returncode=returncode, timed_out=timed_out,
        stdout=b"".join(chunks).decode(errors="replace"), stderr="",
        elapsed_s=time.perf_counter() - start,
    )
