"""The journal of a streamed run: append-only segment files and an atomic manifest.

While a run streams, its data go to the folder ``<out>.partial`` (:func:`journal_path`)
beside the result ``<out>``.  Every checkpoint adds one *segment*: a ``.npy`` file (numpy
format, no pickle) for each series with new rows and for each array of the resume state.
Each file is written to a temporary name, flushed to the disk (``os.fsync``) and renamed;
the folder is flushed; only then is ``manifest.json`` rewritten the same way (temporary
name, fsync, rename, fsync of the folder).  The manifest lists every file with its rows,
byte size and CRC-32 (:func:`zlib.crc32`), so

* a file the manifest does not list does not exist (a checkpoint cut by a kill leaves
  only unlisted files, removed by :meth:`Journal.drop_unlisted`);
* a listed file is never rewritten (the committed prefix stays as it was written);
* :meth:`Journal.verified_segments` finds how many segments read back exactly as they
  were written, and :meth:`Journal.cut` drops the rest.

The crash safety does not depend on timing: whatever instant a kill lands at, the last
manifest on disk names complete, flushed files only.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import zlib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.io.atomic import durable_write, fsync_folder
from floquet_breathers.io.hdf5 import ResultFileError

#: Suffix of the journal folder of a result: ``<out>.partial``.
JOURNAL_SUFFIX = ".partial"
#: The manifest of a journal.
MANIFEST = "manifest.json"
#: Format version of the manifest.
FORMAT_VERSION = 1
#: Bytes read at a time to check a file.
READ_BYTES = 4 * 2**20
#: Newest segments whose resume states are kept (older states are removed).
KEPT_STATES = 2


class JournalError(ResultFileError):
    """A journal that cannot be used (no manifest, another format, nothing verifies)."""


def journal_path(out: str | os.PathLike[str]) -> Path:
    """The journal folder of the result ``out``: ``<out>.partial``."""
    out = Path(out)
    return out.with_name(out.name + JOURNAL_SUFFIX)


class _Checksummed:
    """A write-only file wrapper that counts bytes and sums their CRC-32."""

    def __init__(self, handle: Any):
        self.handle = handle
        self.size = 0
        self.crc = 0

    def write(self, data: bytes | memoryview) -> int:
        self.handle.write(data)
        self.crc = zlib.crc32(data, self.crc)
        self.size += len(data)
        return len(data)


def plain(value: Any) -> Any:
    """``value`` as JSON can hold it (numpy scalars and arrays as numbers and lists)."""
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, bytes):
        return value.decode()
    return value


@dataclass(frozen=True)
class Entry:
    """One file of a journal: its name, rows (leading axis), byte size and CRC-32."""

    file: str
    rows: int
    size: int
    crc32: int

    def to_dict(self) -> dict[str, Any]:
        return {"file": self.file, "rows": self.rows, "bytes": self.size, "crc32": self.crc32}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Entry:
        return cls(str(data["file"]), int(data["rows"]), int(data["bytes"]), int(data["crc32"]))


class Journal:
    """The journal folder of one result (module docstring).

    Parameters
    ----------
    folder : path-like
        The journal folder (:func:`journal_path` of the result).
    manifest : dict
        What :meth:`read` returned, or a new manifest (:meth:`create`).
    """

    def __init__(self, folder: str | os.PathLike[str], manifest: dict[str, Any]):
        self.folder = Path(folder)
        self.manifest = manifest

    # -- creating and reading -----------------------------------------------------------------
    @classmethod
    def create(cls, folder: str | os.PathLike[str], header: Mapping[str, Any],
               static: Mapping[str, np.ndarray]) -> Journal:
        """A new journal holding ``header`` (kind, series, attributes ...) and the
        ``static`` arrays, and no segment."""
        folder = Path(folder)
        folder.mkdir(parents=True)
        fsync_folder(folder.parent)
        journal = cls(folder, {"format": FORMAT_VERSION, **plain(header), "static": {},
                               "segments": []})
        journal.manifest["static"] = {name: journal.write_array(f"static.{name}.npy", array)
                                      .to_dict() for name, array in static.items()}
        fsync_folder(folder)
        journal.commit()
        return journal

    @classmethod
    def read(cls, folder: str | os.PathLike[str]) -> Journal:
        """The journal in ``folder``; :class:`JournalError` when its manifest is missing or
        unreadable."""
        folder = Path(folder)
        try:
            text = (folder / MANIFEST).read_text()
        except FileNotFoundError:
            raise JournalError(f"{folder}: holds no {MANIFEST} (the run was killed before "
                               "its journal was made); remove it and start again") from None
        try:
            manifest = json.loads(text)
            version = manifest["format"]
        except (ValueError, KeyError, TypeError):
            raise JournalError(f"{folder}/{MANIFEST} cannot be read; remove {folder} and start "
                               "again") from None
        if version != FORMAT_VERSION:
            raise JournalError(f"{folder}: journal format {version}, this version reads "
                               f"{FORMAT_VERSION}; finish it with the version that wrote it")
        return cls(folder, manifest)

    # -- files ----------------------------------------------------------------------------------
    def write_array(self, name: str, array: np.ndarray) -> Entry:
        """Write ``array`` durably as ``name`` (``.npy``; the caller flushes the folder
        before it lists the file)."""
        array = np.ascontiguousarray(array)
        with durable_write(self.folder / name, sync_folder=False) as handle:
            sink = _Checksummed(handle)
            np.lib.format.write_array(sink, array, allow_pickle=False)
        return Entry(name, int(array.shape[0]) if array.ndim else 1, sink.size, sink.crc)

    def write_blocks(self, name: str, shape: tuple[int, ...], dtype: Any,
                     blocks: Iterable[np.ndarray]) -> Entry:
        """Write an array of ``shape`` from consecutive row ``blocks`` (bounded memory)."""
        header = {"descr": np.lib.format.dtype_to_descr(np.dtype(dtype)),
                  "fortran_order": False, "shape": tuple(shape)}
        with durable_write(self.folder / name, sync_folder=False) as handle:
            sink = _Checksummed(handle)
            np.lib.format.write_array_header_1_0(sink, header)
            for block in blocks:
                sink.write(np.ascontiguousarray(block, dtype=dtype).tobytes())
        return Entry(name, int(shape[0]), sink.size, sink.crc)

    def load(self, entry: Mapping[str, Any] | Entry, mmap: bool = False) -> np.ndarray:
        """The array of a listed file (``mmap``: read lazily, for bounded memory)."""
        e = entry if isinstance(entry, Entry) else Entry.from_dict(entry)
        return np.load(self.folder / e.file, mmap_mode="r" if mmap else None,
                       allow_pickle=False)

    def verify(self, entry: Mapping[str, Any] | Entry) -> bool:
        """True when the listed file has its size and CRC-32."""
        e = entry if isinstance(entry, Entry) else Entry.from_dict(entry)
        crc, size = 0, 0
        try:
            with open(self.folder / e.file, "rb") as handle:
                while chunk := handle.read(READ_BYTES):
                    crc = zlib.crc32(chunk, crc)
                    size += len(chunk)
        except OSError:
            return False
        return size == e.size and crc == e.crc32

    def listed(self) -> set[str]:
        """Every file the manifest names."""
        names = {MANIFEST} | {e["file"] for e in self.manifest["static"].values()}
        for segment in self.manifest["segments"]:
            names |= {e["file"] for e in segment["series"].values()}
            names |= {e["file"] for e in (segment.get("state") or {}).values()}
        return names

    def drop_unlisted(self) -> list[str]:
        """Remove the files the manifest does not list (a cut checkpoint's); returns them."""
        keep = self.listed()
        dropped = []
        for entry in self.folder.iterdir():
            if entry.name not in keep:
                with contextlib.suppress(OSError):
                    if entry.is_dir():
                        shutil.rmtree(entry)
                    else:
                        entry.unlink()
                    dropped.append(entry.name)
        return sorted(dropped)

    # -- segments -------------------------------------------------------------------------------
    @property
    def segments(self) -> list[dict[str, Any]]:
        return self.manifest["segments"]

    def add_segment(self, rows: Mapping[str, np.ndarray], state: Mapping[str, np.ndarray],
                    record: Mapping[str, Any]) -> None:
        """Commit one checkpoint: the new ``rows`` of each series, the resume ``state``
        and ``record`` (state attributes, committed rows per axis, file attributes)."""
        index = len(self.segments) + 1
        series = {name: self.write_array(f"seg{index:06d}.{name}.npy", block).to_dict()
                  for name, block in rows.items()}
        states = {name: self.write_array(f"seg{index:06d}.state.{name}.npy",
                                         np.asarray(array)).to_dict()
                  for name, array in state.items()}
        fsync_folder(self.folder)
        old_states = [s for s in self.segments[:max(0, len(self.segments) - KEPT_STATES + 1)]
                      if s.get("state")]
        stale = [e["file"] for s in old_states for e in s["state"].values()]
        for s in old_states:  # what only a resume from this segment would need
            s["state"] = None
            s.pop("state_attrs", None)
            s.pop("file_attrs", None)
        self.segments.append({"index": index, "series": series, "state": states,
                              **plain(record)})
        self.commit()
        for name in stale:  # no longer listed: a kill before this leaves them unlisted
            with contextlib.suppress(OSError):
                (self.folder / name).unlink()

    def commit(self) -> None:
        """Rewrite the manifest atomically and durably."""
        text = json.dumps(self.manifest, indent=1, allow_nan=True)
        with durable_write(self.folder / MANIFEST) as handle:
            handle.write(text.encode())

    def verified_segments(self) -> tuple[int, list[str]]:
        """``(k, bad)``: the first ``k`` segments verify and the ``k``-th has a verified
        state (0 when none has); ``bad`` names the files that failed."""
        bad = [e["file"] for e in self.manifest["static"].values() if not self.verify(e)]
        if bad:
            return 0, bad
        good = 0
        for segment in self.segments:
            failed = [e["file"] for e in segment["series"].values() if not self.verify(e)]
            if failed:
                bad += failed
                break
            good += 1
        for k in range(good, 0, -1):
            state = self.segments[k - 1].get("state")
            if state:
                failed = [e["file"] for e in state.values() if not self.verify(e)]
                if not failed:
                    return k, bad
                bad += failed
        return 0, bad

    def cut(self, count: int) -> None:
        """Keep the first ``count`` segments only (the manifest first, then the files)."""
        del self.segments[count:]
        self.commit()
        self.drop_unlisted()

    def remove(self) -> None:
        """Remove the whole journal (after its result is in place)."""
        shutil.rmtree(self.folder, ignore_errors=True)
        with contextlib.suppress(OSError):
            fsync_folder(self.folder.parent)


__all__ = ["Entry", "FORMAT_VERSION", "JOURNAL_SUFFIX", "Journal", "JournalError", "KEPT_STATES",
           "MANIFEST", "journal_path", "plain"]
