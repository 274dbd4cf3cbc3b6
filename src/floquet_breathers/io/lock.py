"""One writer per output: a lock file ``<output>.lock`` beside each output.

The lock file holds the writer's PID, host, command and start time (JSON) and is
``flock``-ed while the writer runs, so the kernel releases it when the writer dies, even
by ``kill -9``.  A second writer either refuses at once with the holder's PID
(:class:`LockBusy`) or, with ``wait=True``, waits until the holder is done.  A lock
file left by a dead writer is taken over (the ``note`` callback says so), and the
stale temporary files of the output (:func:`~floquet_breathers.io.atomic.remove_stale_temporaries`)
are removed then.  :meth:`OutputLock.release` (also on any exception, through the
context manager) removes the lock file.

Linux/POSIX only (``fcntl``); on a network file system ``flock`` is as reliable as the
file system's own locking.
"""

from __future__ import annotations

import datetime as _dt
import fcntl
import json
import os
import socket
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from floquet_breathers.io.atomic import FILE_MODE, remove_stale_temporaries

Note = Callable[[str], None]


@dataclass(frozen=True)
class LockHolder:
    """Who holds (or held) a lock: PID, host, command line, start time (ISO)."""

    pid: int
    host: str
    command: str
    started: str

    def describe(self) -> str:
        return f"PID {self.pid} on {self.host} (since {self.started}: {self.command})"

    @classmethod
    def current(cls, command: str | None = None) -> LockHolder:
        return cls(os.getpid(), socket.gethostname(), command or " ".join(sys.argv),
                   _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"))

    @classmethod
    def parse(cls, text: str) -> LockHolder | None:
        try:
            data = json.loads(text)
            return cls(int(data["pid"]), str(data["host"]), str(data.get("command", "")),
                       str(data.get("started", "")))
        except (ValueError, KeyError, TypeError):
            return None


class LockBusy(RuntimeError):
    """Another live process holds the lock of the output."""

    def __init__(self, target: Path, holder: LockHolder | None):
        self.target = target
        self.holder = holder
        who = holder.describe() if holder else "another process (no PID recorded yet)"
        super().__init__(f"{target} is being written by {who}; wait for it, pass --wait-lock "
                         "to wait, or choose another output")


def lock_path_of(target: str | os.PathLike[str]) -> Path:
    """``<target>.lock``."""
    target = Path(target)
    return target.with_name(target.name + ".lock")


def _read(fd: int) -> str:
    os.lseek(fd, 0, os.SEEK_SET)
    chunks = []
    while True:
        chunk = os.read(fd, 4096)
        if not chunk:
            break
        chunks.append(chunk)
    return b"".join(chunks).decode(errors="replace")


class OutputLock:
    """Exclusive lock of one output file or folder (module docstring).

    Parameters
    ----------
    target : path-like
        The output; the lock file is ``lock_file`` or ``<target>.lock``.
    wait : bool
        Wait for a live holder instead of raising :class:`LockBusy`.
    command : str, optional
        Recorded in the lock file (default: this process's command line).
    note : callable, optional
        Receives one-line notes (waiting, stale lock taken over, temporaries removed).
    lock_file : path-like, optional
        Another lock file name (e.g. ``<folder>/panorama.json.lock`` for a folder).
    folder : bool
        ``target`` is a folder whose files all belong to the holder: the stale
        temporaries of all of them (also in subfolders) are removed.
    poll : float
        Seconds between attempts while waiting.
    """

    def __init__(self, target: str | os.PathLike[str], wait: bool = False,
                 command: str | None = None, note: Note | None = None,
                 lock_file: str | os.PathLike[str] | None = None, poll: float = 0.2,
                 folder: bool = False):
        self.target = Path(target)
        self.path = Path(lock_file) if lock_file is not None else lock_path_of(self.target)
        self.wait = wait
        self.command = command
        self.note = note or (lambda text: None)
        self.poll = poll
        self.folder = folder
        self._fd: int | None = None

    @property
    def held(self) -> bool:
        return self._fd is not None

    def acquire(self) -> OutputLock:
        if self._fd is not None:
            return self
        self.path.parent.mkdir(parents=True, exist_ok=True)
        waited = False
        while True:
            fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, FILE_MODE)
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                holder = LockHolder.parse(_read(fd))
                os.close(fd)
                if not self.wait:
                    raise LockBusy(self.target, holder) from None
                if not waited:
                    who = holder.describe() if holder else "another process"
                    self.note(f"waiting for {who} to finish writing {self.target}")
                    waited = True
                time.sleep(self.poll)
                continue
            # the holder before us may have removed the file between our open and flock
            try:
                linked = os.stat(self.path)
            except FileNotFoundError:
                os.close(fd)
                continue
            mine = os.fstat(fd)
            if (linked.st_ino, linked.st_dev) != (mine.st_ino, mine.st_dev):
                os.close(fd)
                continue
            break
        started = time.time()
        previous = LockHolder.parse(_read(fd))
        if previous is not None:
            self.note(f"took over the stale lock {self.path} of {previous.describe()}, "
                      "which ended without releasing it")
        text = json.dumps({**LockHolder.current(self.command).__dict__}).encode()
        os.ftruncate(fd, 0)
        os.lseek(fd, 0, os.SEEK_SET)
        os.write(fd, text)
        self._fd = fd
        removed = remove_stale_temporaries(self.target, older_than=started, folder=self.folder)
        if removed:
            self.note(f"removed {len(removed)} stale temporary file(s) of {self.target} left "
                      "by an interrupted writer")
        return self

    def release(self) -> None:
        fd, self._fd = self._fd, None
        if fd is None:
            return
        try:
            linked = os.stat(self.path)
            mine = os.fstat(fd)
            if (linked.st_ino, linked.st_dev) == (mine.st_ino, mine.st_dev):
                os.unlink(self.path)
        except FileNotFoundError:
            pass
        finally:
            os.close(fd)

    def __enter__(self) -> OutputLock:
        return self.acquire()

    def __exit__(self, *exc: Any) -> None:
        self.release()


__all__ = ["LockBusy", "LockHolder", "OutputLock", "lock_path_of"]
