"""Streaming result files: rows appended checkpoint by checkpoint, bounded memory.

:class:`StreamWriter` writes a result file (the layout and conventions of
:func:`~floquet_breathers.io.hdf5.write_result`: header attributes, named dimensions,
units) whose *series* grow along the ``time`` dimension as a run goes:

* the file is created atomically (temporary name, rename) with every series empty;
* :meth:`~StreamWriter.append` buffers rows in memory; :meth:`~StreamWriter.checkpoint`
  writes them (chunked, gzip-compressed datasets) together with the state needed to
  resume (group ``checkpoint``) and the given attributes, then closes the file.  Between
  checkpoints the file on disk is untouched, so a kill (even ``kill -9``) leaves the
  valid file of the last checkpoint; SIGINT and SIGTERM are held while a checkpoint is
  written (:func:`deferred_signals`), so they never cut one in two.  A hard kill during
  the write itself leaves the previous checkpoint in practice (HDF5 writes its metadata
  when the file is closed; 16 of 16 kills at random times, some inside writes, left a
  readable file), though HDF5 does not promise it; :meth:`resume` says so when a file
  cannot be read.
* :meth:`~StreamWriter.resume` reopens such a file, returns its checkpoint and goes on
  appending after its last row.

The caller holds the output's lock (:class:`~floquet_breathers.io.lock.OutputLock`) for
as long as it writes.  Peak memory is the buffer (a checkpoint is forced when it holds
``buffer_bytes``), whatever the length of the run.
"""

from __future__ import annotations

import contextlib
import os
import signal
import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from floquet_breathers.io.atomic import atomic_path
from floquet_breathers.io.hdf5 import ResultFileError, n_sites_of, set_attributes, write_header
from floquet_breathers.io.netcdf import annotate

#: Group of a streamed file holding the state to resume from.
CHECKPOINT_GROUP = "checkpoint"
#: Target size of one compressed chunk (bytes, before compression).
CHUNK_BYTES = 2**20
#: gzip level of the series: 1 (fast; the states of a run compress little more at 9).
COMPRESSION_LEVEL = 1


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
    """What a streamed file holds to resume: the arrays and attributes of its
    ``checkpoint`` group and the rows of its series."""

    arrays: dict[str, np.ndarray]
    attrs: dict[str, Any]
    rows: int
    file_attrs: dict[str, Any]
    axis_rows: dict[str, int] = field(default_factory=dict)


class StreamWriter:
    """Append the rows of named series to one result file (module docstring).

    Parameters
    ----------
    path : path-like
        The result file.
    series : mapping
        Series name -> :class:`Series`.
    rows : int or mapping
        Rows already in the file (0 for a new one; set by :meth:`resume`): one number
        for the ``time`` axis, or axis -> rows.
    buffer_bytes : int
        Rows held in memory before :meth:`append` asks for a checkpoint
        (:attr:`needs_checkpoint`).
    checkpoint_seconds : float
        Wall time after which :attr:`needs_checkpoint` is true anyway.
    """

    def __init__(self, path: str | os.PathLike[str], series: Mapping[str, Series],
                 rows: int | Mapping[str, int] = 0, buffer_bytes: int = 64 * 2**20,
                 checkpoint_seconds: float = 60.0):
        self.path = Path(path)
        self.series = dict(series)
        axes = {spec.axis for spec in self.series.values()} | {"time"}
        given = rows if isinstance(rows, Mapping) else {"time": rows}
        self.axis_rows = {axis: int(given.get(axis, 0)) for axis in axes}
        self.buffer_bytes = int(buffer_bytes)
        self.checkpoint_seconds = float(checkpoint_seconds)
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
        """Create the file (atomically) with empty series and the ``static`` arrays."""
        path = Path(path)
        with atomic_path(path) as tmp_name, h5py.File(tmp_name, "w") as handle:
            write_header(handle, kind, parameters, extra_attrs)
            for name, spec in series.items():
                chunk_rows = max(1, CHUNK_BYTES // max(1, spec.row_bytes))
                handle.create_dataset(name, shape=(0, *spec.row_shape),
                                      maxshape=(None, *spec.row_shape), dtype=spec.dtype,
                                      chunks=(chunk_rows, *spec.row_shape), compression="gzip",
                                      compression_opts=COMPRESSION_LEVEL, shuffle=True)
            for name, array in (static or {}).items():
                handle.create_dataset(name, data=np.asarray(array))
            dims = {name: (spec.axis, *spec.dims) for name, spec in series.items()}
            growing = tuple({"time"} | {spec.axis for spec in series.values()})
            annotate(handle, n_sites_of(parameters), dims, growing=growing, sites=sites)
            handle.create_group(CHECKPOINT_GROUP)
        return cls(path, series, 0, **options)

    @staticmethod
    def read_checkpoint(path: str | os.PathLike[str], kind: str) -> Checkpoint:
        """The checkpoint of a streamed file; :class:`ResultFileError` when the file is
        missing, damaged, of another kind or holds no checkpoint."""
        path = Path(path)
        if not path.is_file():
            raise ResultFileError(f"{path}: no such file to resume")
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
                attrs = {k: (v.decode() if isinstance(v, bytes) else v)
                         for k, v in group.attrs.items()}
                file_attrs = {k: (v.decode() if isinstance(v, bytes) else v)
                              for k, v in handle.attrs.items()}
                rows = int(group.attrs["rows"])
                axis_rows = {k[len("rows_"):]: int(v) for k, v in group.attrs.items()
                             if k.startswith("rows_")}
        except OSError as exc:
            raise ResultFileError(f"{path}: cannot be read ({exc}); the run was probably "
                                  "killed while it wrote a checkpoint - start it again "
                                  "without --resume") from None
        return Checkpoint(arrays, attrs, rows, file_attrs, {"time": rows, **axis_rows})

    @classmethod
    def resume(cls, path: str | os.PathLike[str], kind: str, series: Mapping[str, Series],
               **options: Any) -> tuple[StreamWriter, Checkpoint]:
        """Reopen a streamed file at its checkpoint (rows past it are dropped)."""
        checkpoint = cls.read_checkpoint(path, kind)
        rows = {spec.axis: checkpoint.axis_rows.get(spec.axis, 0) for spec in series.values()}
        rows["time"] = checkpoint.rows
        with h5py.File(path, "r+") as handle:
            for name, spec in series.items():
                if name not in handle:
                    raise ResultFileError(f"{path}: has no series {name!r}; resume with the "
                                          "same --save, --sites and observables")
                handle[name].resize(rows[spec.axis], axis=0)
            _resize_scales(handle, rows)
        return cls(path, series, rows, **options), checkpoint

    # -- writing ------------------------------------------------------------------------------
    @property
    def rows(self) -> int:
        """Rows written along the ``time`` axis."""
        return self.axis_rows["time"]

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
        """Write the buffered rows, the resume state and ``attrs``; close the file."""
        pending = {name: (np.concatenate(parts) if parts else None)
                   for name, parts in self._buffers.items()}
        total = dict(self.axis_rows)
        for name, block in pending.items():
            if block is not None:
                total[self.series[name].axis] = self.axis_rows[self.series[name].axis] + len(block)
        with deferred_signals(), h5py.File(self.path, "r+") as handle:
            for name, block in pending.items():
                if block is None:
                    continue
                ds = handle[name]
                start = self.axis_rows[self.series[name].axis]
                ds.resize(start + len(block), axis=0)
                ds[start:] = block
            _resize_scales(handle, total)
            group = handle[CHECKPOINT_GROUP]
            for name, array in state.items():
                array = np.asarray(array)
                if name in group and group[name].shape == array.shape:
                    group[name][...] = array
                else:
                    if name in group:
                        del group[name]
                    group.create_dataset(name, data=array)
            set_attributes(group, {**state_attrs, "rows": total["time"],
                                   **{f"rows_{a}": n for a, n in total.items() if a != "time"}})
            set_attributes(handle, attrs or {})
        self.axis_rows = total
        self._buffers = {name: [] for name in self.series}
        self._buffered = 0
        self._last = time.monotonic()
        self.checkpoints += 1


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
        for number, handler in previous.items():
            signal.signal(number, handler)
        previous = {}
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        for number, frame in caught[:1]:
            handler = previous.get(number)
            if callable(handler):
                handler(number, frame)
            elif handler == signal.SIG_DFL:
                signal.raise_signal(number)


def _resize_scales(handle: h5py.File, rows: Mapping[str, int]) -> None:
    """The scale of every growing axis (``time``, ...) follows its series."""
    for name, count in rows.items():
        if name in handle and handle[name].maxshape[0] is None:
            handle[name].resize(count, axis=0)


__all__ = ["CHECKPOINT_GROUP", "Checkpoint", "Series", "StreamWriter"]
