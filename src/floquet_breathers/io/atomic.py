"""Atomic file writes: write to a temporary name in the same folder, then rename.

The temporary file is ``.<name>.<random>.tmp`` beside the destination; it gets the
permissions a plain ``open(path, "w")`` would give (``0o666`` less the user's umask)
before it is renamed, so result files follow the umask.  A writer killed with
``kill -9`` leaves its temporary behind: :func:`remove_stale_temporaries` removes those
of one destination (call it while holding the destination's lock,
:mod:`floquet_breathers.io.lock`).

:func:`durable_write` and :func:`fsync_folder` make a write survive a crash of the whole
machine, not only of the process: the data are flushed to the disk (``os.fsync``) before
the rename, and the folder after it, so a file reached by its final name is complete.
"""

from __future__ import annotations

import json
import os
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


def _read_umask() -> int:
    # os.umask can only be read by setting it; done once, at import
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


#: The process's umask, read once.
UMASK = _read_umask()
#: Mode of a new result file: what ``open(path, "w")`` would create.
FILE_MODE = 0o666 & ~UMASK


def temporary_prefix(path: str | os.PathLike[str]) -> str:
    """Name prefix of the temporary files of ``path``: ``.<name>.``."""
    return f".{Path(path).name}."


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[str]:
    """Yield a temporary file name beside ``path``; rename it onto ``path`` on success.

    On any exception the temporary file is removed and ``path`` is left as it was, so a
    crash never leaves a half-written result.  Parent folders are created.  The file
    gets :data:`FILE_MODE` (the user's umask), also when it replaces an older one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(prefix=temporary_prefix(path), suffix=".tmp",
                                    dir=path.parent)
    os.close(fd)
    try:
        yield tmp_name
        os.chmod(tmp_name, FILE_MODE)
        os.replace(tmp_name, path)
    except BaseException:
        if os.path.exists(tmp_name):
            os.unlink(tmp_name)
        raise


def stale_temporaries(path: str | os.PathLike[str], older_than: float | None = None,
                      folder: bool = False) -> list[Path]:
    """Temporary files ``.<name>.*.tmp`` of ``path`` last modified before ``older_than``
    (a ``time.time()`` value; default: now); with ``folder``, those of every file in the
    folder ``path`` and its subfolders."""
    path = Path(path)
    limit = time.time() if older_than is None else older_than
    prefix = "." if folder else temporary_prefix(path)
    found = []
    try:
        entries = list(path.rglob(".*.tmp") if folder else path.parent.iterdir())
    except OSError:
        return []
    for entry in entries:
        if entry.name.startswith(prefix) and entry.name.endswith(".tmp"):
            try:
                if entry.is_file() and entry.stat().st_mtime <= limit:
                    found.append(entry)
            except OSError:
                continue
    return sorted(found)


def remove_stale_temporaries(path: str | os.PathLike[str], older_than: float | None = None,
                             folder: bool = False) -> list[Path]:
    """Remove what :func:`stale_temporaries` finds; returns the removed files.

    Only safe when no other process writes ``path`` (hold its lock): a live writer's
    temporary file is not told apart from a dead one's except by ``older_than``.
    """
    removed = []
    for entry in stale_temporaries(path, older_than, folder):
        try:
            entry.unlink()
        except FileNotFoundError:
            continue
        removed.append(entry)
    return removed


def fsync_folder(folder: str | os.PathLike[str]) -> None:
    """Flush a folder's entries (renames, new files) to the disk."""
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


@contextmanager
def durable_write(path: str | os.PathLike[str], sync_folder: bool = True) -> Iterator[Any]:
    """Yield a binary file open on a temporary name beside ``path``; on success flush it
    to the disk, rename it onto ``path`` and (``sync_folder``) flush the folder.

    A file reached by its final name is therefore complete, even after a ``kill -9`` or
    a power cut; on any exception (a full disk ...) the temporary is removed and ``path``
    is left as it was.  With ``sync_folder=False`` the caller flushes the folder once
    after several renames (:func:`fsync_folder`) before it relies on them.
    """
    path = Path(path)
    with atomic_path(path) as tmp_name:
        with open(tmp_name, "wb") as handle:
            yield handle
            handle.flush()
            os.fsync(handle.fileno())
    if sync_folder:
        fsync_folder(path.parent)


def write_json_atomic(path: str | os.PathLike[str], data: Any) -> Path:
    """Write ``data`` as JSON to ``path`` atomically.

    numpy scalars become numbers; any other non-JSON value is written as its ``str``.
    """
    with atomic_path(path) as tmp_name, open(tmp_name, "w") as handle:
        json.dump(data, handle, indent=1, default=_plain)
    return Path(path)


def _plain(value: Any) -> Any:
    return value.item() if hasattr(value, "item") and callable(value.item) else str(value)
