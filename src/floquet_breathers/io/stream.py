"""Streaming result files: rows appended checkpoint by checkpoint, bounded memory,
crash-safe by construction.

:class:`StreamWriter` makes a result file (the layout and conventions of
:func:`~floquet_breathers.io.hdf5.write_result`: header attributes, named dimensions,
units) whose *series* grow along the ``time`` dimension as a run goes:

* while the run streams, its data go to the journal ``<out>.partial``
  (:mod:`floquet_breathers.io.journal`): :meth:`~StreamWriter.append` buffers rows in
  memory; :meth:`~StreamWriter.checkpoint` writes them as one segment of append-only
  ``.npy`` files, with the state needed to resume, each flushed to the disk, and only
  then rewrites the manifest atomically.  A ``kill -9`` at any instant leaves the
  journal of the last committed checkpoint (files the manifest does not list are
  dropped on resume); SIGINT and SIGTERM are held while a checkpoint is written
  (:func:`deferred_signals`).
* :meth:`~StreamWriter.close` assembles the result ``<out>`` from the journal into a
  temporary file, segment by segment, and renames it into place when the run ends
  (finished, interrupted, or stopped by numerical trouble).  Its layout is that of a
  file written in one go: header, chunked gzip series, dimension scales, the group
  ``checkpoint`` (the state the run ended with) and the attributes.  After a final
  status the journal is removed; after an interruption it is kept for ``--resume``.
* :meth:`~StreamWriter.resume` verifies the journal (size and CRC-32 of every listed
  file), cuts it back to the newest segment that verifies (saying so in
  :attr:`Checkpoint.note`), and goes on appending after it.  A result file of the
  previous format (series written in place, a ``checkpoint`` group) is imported as
  segment 1 of a new journal.
* A full disk (``ENOSPC``, or ``EFBIG`` past ``ulimit -f``) is a
  :class:`StreamDiskFull` naming the output; the journal keeps its last checkpoint.

The caller holds the output's lock (:class:`~floquet_breathers.io.lock.OutputLock`),
which covers the journal, for as long as it writes.  Peak memory is the buffer (a
checkpoint is forced when it holds ``buffer_bytes``), whatever the length of the run;
assembly holds a few chunks.
"""

from __future__ import annotations

import contextlib
import errno
import json
import os
import resource
import signal
import tempfile
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from floquet_breathers.io.atomic import atomic_path, fsync_folder, temporary_prefix
from floquet_breathers.io.hdf5 import ResultFileError, n_sites_of, set_attributes, write_header
from floquet_breathers.io.journal import Journal, JournalError, journal_path, plain
from floquet_breathers.io.netcdf import ADDED_ATTRIBUTE, added_variables, annotate

#: Group of a streamed file holding the state to resume from.
CHECKPOINT_GROUP = "checkpoint"
#: Target size of one compressed chunk (bytes, before compression).
CHUNK_BYTES = 2**20
#: gzip level of the series: 1 (fast; the states of a run compress little more at 9).
COMPRESSION_LEVEL = 1
#: Chunks of a series written to the result at a time when it is assembled.
ASSEMBLY_CHUNKS = 8
#: Key of the site indices among the journal's static arrays.
SITES_KEY = "@sites"
#: Attributes :func:`~floquet_breathers.io.hdf5.write_header` and annotate set.
_HEADER_ATTRS = ("kind", "package_version", "code_version", "created", "parameters_json",
                 ADDED_ATTRIBUTE)
#: Statuses of a run that has not ended.
OPEN_STATUSES = ("running", "interrupted", "terminated")


@dataclass(frozen=True)
class Series:
    """A growing dataset: its row shape (``()`` for one number per sample), the
    dimensions of the row axes and the growing leading axis (``time`` unless given:
    series of one ``axis`` have the same number of rows, those of another axis, e.g. the
    thermalization samples before a record, grow on their own)."""

    row_shape: tuple[int, ...] = ()
    dims: tuple[str, ...] = ()
    dtype: str = "f8"
    axis: str = "time"

    @property
    def row_bytes(self) -> int:
        return int(np.dtype(self.dtype).itemsize * np.prod(self.row_shape, dtype=np.int64))


@dataclass(frozen=True)
class Checkpoint:
    """What a streamed run holds to resume: the arrays and attributes of its checkpoint,
    the rows of its series, the file attributes and the static arrays."""

    arrays: dict[str, np.ndarray]
    attrs: dict[str, Any]
    rows: int
    file_attrs: dict[str, Any]
    axis_rows: dict[str, int] = field(default_factory=dict)
    #: the arrays written once when the run was created (initial state ...)
    static: dict[str, np.ndarray] = field(default_factory=dict)
    #: one line when the journal was cut back to an older checkpoint ("" otherwise)
    note: str = ""


class StreamDiskFull(ResultFileError):
    """The disk filled up (or the file size limit was reached) while a run streamed."""


#: Errors of a full disk: errno, and the words HDF5 puts in its messages (no errno).
_FULL = {errno.ENOSPC: "No space left on device", errno.EFBIG: "File too large",
         errno.EDQUOT: "Disk quota exceeded"}


def _disk_full(exc: OSError) -> bool:
    if exc.errno is None:
        for number, words in _FULL.items():
            if words in str(exc):
                exc.errno, exc.strerror = number, words
    return exc.errno in _FULL


def _what_is_full(exc: OSError) -> str:
    what = {errno.EFBIG: "the file size limit is reached",
            errno.EDQUOT: "the disk quota is exceeded"}.get(exc.errno or 0, "the disk is full")
    return f"{what} ({exc.strerror})"


def _spec_dict(spec: Series) -> dict[str, Any]:
    return {"row_shape": list(spec.row_shape), "dims": list(spec.dims), "dtype": spec.dtype,
            "axis": spec.axis}


def _spec(data: Mapping[str, Any]) -> Series:
    return Series(tuple(int(n) for n in data["row_shape"]), tuple(data["dims"]),
                  str(data["dtype"]), str(data["axis"]))


def _decoded(attrs: Mapping[str, Any]) -> dict[str, Any]:
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in attrs.items()}


class StreamWriter:
    """Append the rows of named series to the journal of one result (module docstring).

    Parameters
    ----------
    path : path-like
        The result file.
    series : mapping
        Series name -> :class:`Series`.
    journal : Journal
        The run's journal (made by :meth:`create` or reopened by :meth:`resume`).
    rows : int or mapping
        Rows already committed (0 for a new run; set by :meth:`resume`): one number
        for the ``time`` axis, or axis -> rows.
    buffer_bytes : int
        Rows held in memory before :meth:`append` asks for a checkpoint
        (:attr:`needs_checkpoint`).
    checkpoint_seconds : float
        Wall time after which :attr:`needs_checkpoint` is true anyway.
    """

    def __init__(self, path: str | os.PathLike[str], series: Mapping[str, Series],
                 journal: Journal, rows: int | Mapping[str, int] = 0,
                 buffer_bytes: int = 64 * 2**20, checkpoint_seconds: float = 60.0):
        self.path = Path(path)
        self.series = dict(series)
        self.journal = journal
        axes = {spec.axis for spec in self.series.values()} | {"time"}
        given = rows if isinstance(rows, Mapping) else {"time": rows}
        self.axis_rows = {axis: int(given.get(axis, 0)) for axis in axes}
        self.buffer_bytes = int(buffer_bytes)
        self.checkpoint_seconds = float(checkpoint_seconds)
        segments = journal.segments
        self.file_attrs: dict[str, Any] = dict(
            segments[-1]["file_attrs"] if segments else journal.manifest["file_attrs"])
        self._buffers: dict[str, list[np.ndarray]] = {name: [] for name in self.series}
        self._buffered = 0
        self._last = time.monotonic()
        self.checkpoints = 0

    # -- creating and reopening ---------------------------------------------------------------
    @classmethod
    def create(cls, path: str | os.PathLike[str], kind: str, series: Mapping[str, Series],
               parameters: Mapping[str, Any], extra_attrs: Mapping[str, Any] | None = None,
               static: Mapping[str, Any] | None = None, sites: np.ndarray | None = None,
               **options: Any) -> StreamWriter:
        """Start the journal of a new run with the ``static`` arrays (no result file yet);
        :class:`ResultFileError` when a stopped run's journal is in the way."""
        path = Path(path)
        refuse_stopped_run(path)
        arrays = {name: np.asarray(array) for name, array in (static or {}).items()}
        if sites is not None:
            arrays[SITES_KEY] = np.asarray(sites)
        header = {"kind": kind, "series": {n: _spec_dict(s) for n, s in series.items()},
                  "parameters": dict(parameters), "header_attrs": dict(extra_attrs or {}),
                  "file_attrs": dict(extra_attrs or {})}
        try:
            journal = Journal.create(journal_path(path), header, arrays)
        except OSError as exc:
            if _disk_full(exc):
                raise StreamDiskFull(f"{path}: {_what_is_full(exc)} before the run "
                                     "started; free space (or raise the file size "
                                     "limit, ulimit -f) and start again") from None
            raise
        return cls(path, series, journal, 0, **options)

    @staticmethod
    def read_checkpoint(path: str | os.PathLike[str], kind: str) -> Checkpoint:
        """The checkpoint a run would resume from: the newest verified one of its journal,
        else (a file of the previous format) its ``checkpoint`` group;
        :class:`ResultFileError` when there is none, or it is of another kind."""
        path = Path(path)
        folder = journal_path(path)
        if folder.is_dir():
            journal = Journal.read(folder)
            return _journal_checkpoint(path, journal, kind)
        if not path.is_file():
            raise ResultFileError(f"{path}: no such file to resume")
        return _file_checkpoint(path, kind)

    @classmethod
    def resume(cls, path: str | os.PathLike[str], kind: str, series: Mapping[str, Series],
               **options: Any) -> tuple[StreamWriter, Checkpoint]:
        """Reopen a run at its checkpoint: the journal verified and cut back to it
        (unlisted files dropped), or a file of the previous format imported."""
        path = Path(path)
        folder = journal_path(path)
        if folder.is_dir():
            journal = Journal.read(folder)
            checkpoint = _journal_checkpoint(path, journal, kind)
            missing = [n for n in series if n not in journal.manifest["series"]]
            if missing or any(_spec(journal.manifest["series"][n]) != s
                              for n, s in series.items() if n not in missing):
                raise ResultFileError(f"{path}: its run keeps other series than asked "
                                      f"({', '.join(missing) or 'another shape'}); resume with "
                                      "the same --save, --sites and observables")
            keep = int(checkpoint.attrs["segment"])
            if keep < len(journal.segments):
                journal.cut(keep)
            else:
                journal.drop_unlisted()
        else:
            checkpoint = _file_checkpoint(path, kind)
            journal = _import(path, kind, series, checkpoint)
        rows = {spec.axis: checkpoint.axis_rows.get(spec.axis, 0) for spec in series.values()}
        rows["time"] = checkpoint.rows
        return cls(path, series, journal, rows, **options), checkpoint

    # -- writing ------------------------------------------------------------------------------
    @property
    def rows(self) -> int:
        """Rows committed along the ``time`` axis."""
        return self.axis_rows["time"]

    @property
    def last_time(self) -> float | None:
        """Time of the last committed checkpoint (None before the first)."""
        return _stopped_time(self.journal)

    def append(self, rows: Mapping[str, np.ndarray], axis: str = "time") -> None:
        """Buffer rows (copies) of every series of ``axis``; they all get the same number
        of rows."""
        names = [name for name, spec in self.series.items() if spec.axis == axis]
        counts = {len(np.asarray(rows[name])) for name in names}
        if len(counts) != 1:
            raise ValueError(f"every series of {axis!r} needs the same number of rows, got "
                             f"{counts}")
        for name in names:
            block = np.array(rows[name], dtype=self.series[name].dtype, copy=True)
            self._buffers[name].append(block)
            self._buffered += block.nbytes

    @property
    def needs_checkpoint(self) -> bool:
        """True when the buffer is full or the checkpoint interval has passed."""
        return (self._buffered >= self.buffer_bytes
                or time.monotonic() - self._last >= self.checkpoint_seconds)

    def checkpoint(self, state: Mapping[str, np.ndarray], state_attrs: Mapping[str, Any],
                   attrs: Mapping[str, Any] | None = None) -> None:
        """Commit the buffered rows, the resume state and ``attrs`` as one segment of the
        journal (:meth:`Journal.add_segment`); :class:`StreamDiskFull` when the disk is
        full (the journal keeps the previous checkpoint)."""
        pending = {name: np.concatenate(parts) for name, parts in self._buffers.items()
                   if parts}
        total = dict(self.axis_rows)
        for name, block in pending.items():
            axis = self.series[name].axis
            total[axis] = self.axis_rows[axis] + len(block)
        file_attrs = {**self.file_attrs, **plain(dict(attrs or {}))}
        group_attrs = {**state_attrs, "rows": total["time"],
                       **{f"rows_{a}": n for a, n in total.items() if a != "time"}}
        try:
            # a signal held meanwhile is raised on leaving: the writer is up to date then
            with deferred_signals():
                self.journal.add_segment(pending, state, {
                    "rows": total, "state_attrs": group_attrs, "file_attrs": file_attrs})
                self.file_attrs = file_attrs
                self.axis_rows = total
                self._buffers = {name: [] for name in self.series}
                self._buffered = 0
                self._last = time.monotonic()
                self.checkpoints += 1
        except OSError as exc:
            if not _disk_full(exc):
                raise
            at = group_attrs.get("time")
            raise StreamDiskFull(
                f"{self.path}: {_what_is_full(exc)} writing the checkpoint"
                + (f" at t = {float(at):.6g}" if at is not None else "") + "; "
                + self._kept_line()) from None

    def _kept_line(self) -> str:
        stopped = self.last_time
        if stopped is None:
            return f"nothing was kept; remove {self.journal.folder} and start again"
        return (f"{self.journal.folder} keeps the run up to t = {stopped:.6g}: free space (or "
                "raise the file size limit, ulimit -f) and continue with --resume")

    def close(self, final: bool) -> Path:
        """Assemble the result from the journal (:func:`assemble`); remove the journal
        after a ``final`` status, keep it (for ``--resume``) otherwise."""
        try:
            assemble(self.journal, self.path)
        except OSError as exc:
            if not _disk_full(exc):
                raise
            kept = (self._kept_line() if not final else
                    f"{self.journal.folder} holds the whole run: free space (or raise the "
                    "file size limit, ulimit -f) and write the result with --resume")
            raise StreamDiskFull(f"{self.path}: {_what_is_full(exc)} writing the result; "
                                 f"{kept}") from None
        if final:
            self.journal.remove()
        return self.path


def refuse_stopped_run(path: str | os.PathLike[str]) -> None:
    """:class:`ResultFileError` when ``<path>.partial`` holds a stopped run (a new run
    would lose it)."""
    folder = journal_path(path)
    if not folder.exists():
        return
    try:
        stopped = _stopped_time(Journal.read(folder))
    except JournalError:
        stopped = None
    where = (f"a run stopped at t = {stopped:.6g}" if stopped is not None
             else "a run stopped before its first checkpoint")
    raise ResultFileError(f"{folder} holds {where}; continue it with --resume, or remove it")


def complete_journal(path: str | os.PathLike[str]) -> bool:
    """When ``<path>.partial`` holds a run that ended (its result was not written, e.g.
    on a full disk): write the result from it, remove it and return True."""
    folder = journal_path(path)
    if not folder.is_dir():
        return False
    journal = Journal.read(folder)
    if not journal.segments or _status(journal).startswith(OPEN_STATUSES):
        return False
    count, bad = journal.verified_segments()
    if count < len(journal.segments):
        return False  # resume cuts it back and runs again
    assemble(journal, path)
    journal.remove()
    return True


def _status(journal: Journal) -> str:
    segments = journal.segments
    attrs = segments[-1]["file_attrs"] if segments else journal.manifest["file_attrs"]
    return str(attrs.get("run_status", attrs.get("status", "")))


def _stopped_time(journal: Journal) -> float | None:
    for segment in reversed(journal.segments):
        at = (segment.get("state_attrs") or {}).get("time")
        if at is not None:
            return float(at)
    return None


def _journal_checkpoint(path: Path, journal: Journal, kind: str) -> Checkpoint:
    found = journal.manifest.get("kind")
    if found != kind:
        raise ResultFileError(f"{journal.folder}: holds a {found!r}, not a streamed {kind!r}")
    if not journal.segments:
        raise ResultFileError(f"{journal.folder}: the run stopped before its first checkpoint; "
                              "remove it and start again without --resume")
    count, bad = journal.verified_segments()
    if count == 0:
        raise ResultFileError(f"{journal.folder}: no checkpoint reads back as written "
                              f"({', '.join(bad[:3])} damaged); remove it and start again "
                              "without --resume")
    segment = journal.segments[count - 1]
    note = ""
    if count < len(journal.segments):
        note = (f"{', '.join(bad[:3])} in {journal.folder} failed verification; continuing "
                f"from the checkpoint at t = {float(segment['state_attrs']['time']):.6g} "
                f"(segment {count} of {len(journal.segments)})")
    arrays = {name: journal.load(entry) for name, entry in segment["state"].items()}
    static = {name: journal.load(entry) for name, entry in journal.manifest["static"].items()
              if name != SITES_KEY}
    attrs = {**segment["state_attrs"], "segment": count}
    rows = {k: int(v) for k, v in segment["rows"].items()}
    parameters = journal.manifest["parameters"]
    file_attrs = {"kind": kind, "parameters_json": json.dumps(parameters, default=float),
                  **{f"param_{k}": v for k, v in parameters.items()},
                  **journal.manifest["header_attrs"], **segment["file_attrs"]}
    return Checkpoint(arrays, attrs, rows["time"], file_attrs, rows, static, note)


def _file_checkpoint(path: Path, kind: str) -> Checkpoint:
    """The checkpoint of a result file (a finished run, or one of the previous format)."""
    try:
        with h5py.File(path, "r") as handle:
            found = handle.attrs.get("kind")
            if found != kind:
                raise ResultFileError(f"{path}: holds a {found!r}, not a streamed {kind!r}")
            group = handle.get(CHECKPOINT_GROUP)
            if group is None:
                raise ResultFileError(f"{path}: holds no checkpoint to resume from (not "
                                      "written by a streamed run)")
            if "sample" not in group.attrs:
                raise ResultFileError(f"{path}: the run stopped before its first "
                                      "checkpoint; start it again without --resume")
            arrays = {k: v[()] for k, v in group.items()}
            attrs = _decoded(group.attrs)
            file_attrs = _decoded(handle.attrs)
            rows = int(group.attrs["rows"])
            axis_rows = {k[len("rows_"):]: int(v) for k, v in group.attrs.items()
                         if k.startswith("rows_")}
            added = added_variables(handle)
            static = {k: v[()] for k, v in handle.items() if isinstance(v, h5py.Dataset)
                      and k not in added and (v.ndim == 0 or v.maxshape[0] is not None)}
    except OSError as exc:
        raise ResultFileError(f"{path}: cannot be read ({exc}); it was damaged - start the "
                              "run again without --resume") from None
    return Checkpoint(arrays, attrs, rows, file_attrs, {"time": rows, **axis_rows}, static)


def _import(path: Path, kind: str, series: Mapping[str, Series],
            checkpoint: Checkpoint) -> Journal:
    """A journal whose segment 1 is a result file of the previous format (its rows up to
    its checkpoint, its state), read and written in blocks."""
    status = str(checkpoint.file_attrs.get("run_status", ""))
    if not status.startswith(OPEN_STATUSES):
        raise ResultFileError(f"{path}: holds a run that is already complete (status: "
                              f"{status}); nothing to resume - start a new file without "
                              "--resume")
    file_attrs = {k: v for k, v in checkpoint.file_attrs.items()
                  if k not in _HEADER_ATTRS and not k.startswith("param_")}
    parameters = json.loads(checkpoint.file_attrs["parameters_json"])
    rows = {spec.axis: checkpoint.axis_rows.get(spec.axis, 0) for spec in series.values()}
    rows["time"] = checkpoint.rows
    try:
        with h5py.File(path, "r") as handle:
            missing = [name for name in series if name not in handle]
            if missing:
                raise ResultFileError(f"{path}: has no series {', '.join(missing)}; resume "
                                      "with the same --save, --sites and observables")
            static = dict(checkpoint.static)
            if "n" in handle:
                static[SITES_KEY] = handle["n"][()]
            header = {"kind": kind, "series": {n: _spec_dict(s) for n, s in series.items()},
                      "parameters": parameters, "header_attrs": file_attrs,
                      "file_attrs": file_attrs}
            journal = Journal.create(journal_path(path), header, static)
            entries = {}
            for name, spec in series.items():
                count = rows[spec.axis]
                ds = handle[name]
                step = max(1, CHUNK_BYTES // max(1, spec.row_bytes))
                entries[name] = journal.write_blocks(
                    f"seg000001.{name}.npy", (count, *spec.row_shape), spec.dtype,
                    (ds[i:min(i + step, count)] for i in range(0, count, step))).to_dict()
    except OSError as exc:
        with contextlib.suppress(NameError):
            journal.remove()
        raise ResultFileError(f"{path}: cannot be read ({exc}); it was damaged - start the "
                              "run again without --resume") from None
    states = {name: journal.write_array(f"seg000001.state.{name}.npy", np.asarray(array))
              .to_dict() for name, array in checkpoint.arrays.items()}
    fsync_folder(journal.folder)
    journal.segments.append({"index": 1, "series": entries, "state": states, "rows": rows,
                             "state_attrs": plain(checkpoint.attrs),
                             "file_attrs": plain(file_attrs)})
    journal.commit()
    return journal


def _layout(handle: h5py.File, journal: Journal, series: Mapping[str, Series]) -> None:
    """The empty result of a journal: header, empty series, static arrays, scales."""
    m = journal.manifest
    write_header(handle, m["kind"], m["parameters"], m["header_attrs"])
    for name, spec in series.items():
        chunk_rows = max(1, CHUNK_BYTES // max(1, spec.row_bytes))
        handle.create_dataset(name, shape=(0, *spec.row_shape),
                              maxshape=(None, *spec.row_shape), dtype=spec.dtype,
                              chunks=(chunk_rows, *spec.row_shape), compression="gzip",
                              compression_opts=COMPRESSION_LEVEL, shuffle=True)
    sites = None
    for name, entry in m["static"].items():
        if name == SITES_KEY:
            sites = journal.load(entry)
        else:
            handle.create_dataset(name, data=journal.load(entry))
    dims = {name: (spec.axis, *spec.dims) for name, spec in series.items()}
    growing = tuple({"time"} | {spec.axis for spec in series.values()})
    annotate(handle, n_sites_of(m["parameters"]), dims, growing=growing, sites=sites)
    handle.create_group(CHECKPOINT_GROUP)


def _row_blocks(journal: Journal, name: str, block_rows: int) -> Iterator[np.ndarray]:
    """The rows of series ``name`` over the segments, in blocks of ``block_rows`` (the
    last one shorter)."""
    pending: list[np.ndarray] = []
    held = 0
    for segment in journal.segments:
        entry = segment["series"].get(name)
        if entry is None or int(entry["rows"]) == 0:
            continue
        data = journal.load(entry, mmap=True)
        start = 0
        while start < len(data):
            take = min(len(data) - start, block_rows - held)
            pending.append(data[start:start + take])
            held += take
            start += take
            if held == block_rows:
                yield np.concatenate(pending)
                pending, held = [], 0
    if pending:
        yield np.concatenate(pending)


def result_bytes(journal: Journal) -> int:
    """An upper bound of the size of the assembled result: the raw bytes of every file
    of the journal (gzip of a state's floats saves little and never adds more than a
    fraction of a percent), plus 1 % and 1 MiB of metadata."""
    files = list(journal.manifest["static"].values())
    for segment in journal.segments:
        files += list(segment["series"].values())
    files += list((journal.segments[-1].get("state") or {}).values())
    raw = sum(int(e["bytes"]) for e in files)
    return int(raw * 1.01) + 2**20


def _check_room(path: Path, journal: Journal) -> None:
    """Raise the OSError of a full disk (or of the file size limit) *before* HDF5 writes:
    HDF5 cannot fail cleanly in the middle of a file (it reports the failed writes while
    it releases its objects, and may crash).  The room is probed by allocating the
    bound :func:`result_bytes` for a temporary file beside ``path``."""
    need = result_bytes(journal)
    limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    if limit != resource.RLIM_INFINITY and need > limit:
        raise OSError(errno.EFBIG, f"File too large: the result needs up to {need:,} bytes")
    path.parent.mkdir(parents=True, exist_ok=True)
    # a temporary of the result's own name: a kill here leaves what the lock removes
    fd, probe = tempfile.mkstemp(prefix=temporary_prefix(path), suffix=".tmp", dir=path.parent)
    try:
        os.posix_fallocate(fd, 0, need)
    except OSError as exc:
        if exc.errno in _FULL:
            raise OSError(exc.errno, f"{exc.strerror}: the result needs up to {need:,} "
                                     "bytes") from None
        free = os.statvfs(path.parent)  # no fallocate on this file system
        if free.f_bavail * free.f_frsize < need:
            raise OSError(errno.ENOSPC, "No space left on device: the result needs up to "
                                        f"{need:,} bytes") from None
    finally:
        os.close(fd)
        os.unlink(probe)


def assemble(journal: Journal, path: str | os.PathLike[str]) -> Path:
    """Write the result of a journal to ``path`` atomically, series by series in blocks
    of :data:`ASSEMBLY_CHUNKS` whole chunks (bounded memory).

    The layout is that of a result written in one go: header, chunked gzip series,
    static arrays, dimension scales and netCDF annotations, the ``checkpoint`` group
    (the newest state and its attributes) and the file attributes.
    """
    series = {name: _spec(data) for name, data in journal.manifest["series"].items()}
    segments = journal.segments
    if not segments:
        raise ResultFileError(f"{journal.folder}: no checkpoint to write a result from")
    last = segments[-1]
    total = {k: int(v) for k, v in last["rows"].items()}
    _check_room(Path(path), journal)
    with atomic_path(path) as tmp_name, h5py.File(tmp_name, "w") as handle:
        _layout(handle, journal, series)
        for name, spec in series.items():
            ds = handle[name]
            ds.resize(total.get(spec.axis, 0), axis=0)
            chunk_rows = ds.chunks[0]
            position = 0
            for block in _row_blocks(journal, name, chunk_rows * ASSEMBLY_CHUNKS):
                if position + len(block) > ds.shape[0]:
                    break
                ds[position:position + len(block)] = block
                position += len(block)
            if position != ds.shape[0]:
                raise ResultFileError(f"{journal.folder}: series {name} holds {position} rows, "
                                      f"its manifest {ds.shape[0]}")
        _resize_scales(handle, total)
        group = handle[CHECKPOINT_GROUP]
        for name, entry in (last.get("state") or {}).items():
            group.create_dataset(name, data=journal.load(entry))
        set_attributes(group, last["state_attrs"])
        set_attributes(handle, last["file_attrs"])
    return Path(path)


@contextlib.contextmanager
def deferred_signals() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while a checkpoint is written: their handlers run when it
    is complete (an exception raised inside the HDF5 library could be lost, or cut the
    write in two).  Outside the main thread (no handlers can be set) it does nothing."""
    caught: list[tuple[int, Any]] = []
    previous: dict[int, Any] = {}
    try:
        for number in (signal.SIGINT, signal.SIGTERM):
            previous[number] = signal.signal(number, lambda n, f: caught.append((n, f)))
    except ValueError:  # not the main thread
        for held, handler in previous.items():
            signal.signal(held, handler)
        previous = {}
    try:
        yield
    finally:
        for held, handler in previous.items():
            signal.signal(held, handler)
        for held, frame in caught[:1]:
            handler = previous.get(held)
            if callable(handler):
                handler(held, frame)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(held)


def _resize_scales(handle: h5py.File, rows: Mapping[str, int]) -> None:
    """The scale of every growing axis (``time``, ...) follows its series."""
    for name, count in rows.items():
        if name in handle and handle[name].maxshape[0] is None:
            handle[name].resize(count, axis=0)


__all__ = ["CHECKPOINT_GROUP", "Checkpoint", "OPEN_STATUSES", "Series", "StreamDiskFull",
           "StreamWriter", "assemble", "complete_journal", "journal_path",
           "refuse_stopped_run"]
