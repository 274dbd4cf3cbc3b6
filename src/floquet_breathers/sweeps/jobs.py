"""Jobs of a sweep and where their results live.

A :class:`Job` is a key (unique within the sweep, used as a file name), a function and
its keyword arguments.  Both must be picklable (a module-level function and plain
values) because they travel to worker processes or to a Dask cluster.  The function
returns a result object with ``save(path)`` (e.g. a
:class:`~floquet_breathers.continuation.Branch`) or a dict of arrays and scalars.

Layout of an output folder:

* ``<key>.h5`` - the result of a finished job (written atomically, so its existence
  means the job is done);
* ``<key>.failed.json`` - the error message and traceback of a failed job;
* ``sweep.json`` - the list of jobs and their status, rewritten after every job.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from floquet_breathers.io import read_result, write_json_atomic, write_result

_KEY = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$")
#: ``kind`` of the files written for dict results.
DICT_KIND = "SweepResult"


class SweepError(ValueError):
    """Bad sweep input (duplicate keys, unsavable results, missing Dask ...)."""


@dataclass(frozen=True)
class Job:
    """One independent computation of a sweep.

    Attributes
    ----------
    key : str
        Unique name, also the result file's stem: letters, digits and ``_ . + -``.
    function : callable
        Module-level function called as ``function(**kwargs)``.
    kwargs : mapping
        Its keyword arguments (picklable values).
    """

    key: str
    function: Callable[..., Any]
    kwargs: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not isinstance(self.key, str) or not _KEY.match(self.key):
            raise SweepError(f"job key {self.key!r} must be a file-name-safe string (letters, "
                             "digits, _ . + -, not starting with a dot)")
        if not callable(self.function):
            raise SweepError(f"job {self.key!r}: function must be callable, got "
                             f"{type(self.function).__name__}")


def check_jobs(jobs: list[Job]) -> list[Job]:
    """The jobs as a list, with unique keys (else :class:`SweepError` naming them)."""
    jobs = list(jobs)
    for job in jobs:
        if not isinstance(job, Job):
            raise SweepError(f"sweep jobs must be Job objects, got {type(job).__name__}")
    keys = [j.key for j in jobs]
    dupes = sorted({k for k in keys if keys.count(k) > 1})
    if dupes:
        raise SweepError(f"duplicate job keys {dupes}: each job needs its own result file")
    return jobs


def claim_folder(out_dir: Path, spec_file: str, spec: dict[str, Any],
                 read: Callable[[Path], dict[str, Any]], what: str) -> None:
    """Create ``out_dir`` and write ``spec`` to ``out_dir/spec_file``, or check that the
    spec already there (read by ``read``, which names a bad file) is the same: a folder
    made with other settings is refused, its files would be mixed up."""
    out_dir.mkdir(parents=True, exist_ok=True)
    spec_path = out_dir / spec_file
    if spec_path.exists():
        if read(spec_path) != json.loads(json.dumps(spec)):
            raise SweepError(f"{out_dir} holds a {what} with other settings ({spec_file} "
                             "differs); use another --out folder or delete that one")
    else:
        write_json_atomic(spec_path, spec)


def result_path(out_dir: str | os.PathLike[str], key: str) -> Path:
    return Path(out_dir) / f"{key}.h5"


def failure_path(out_dir: str | os.PathLike[str], key: str) -> Path:
    return Path(out_dir) / f"{key}.failed.json"


def failure_message(path: str | os.PathLike[str]) -> str:
    """The error recorded in a job's ``<key>.failed.json``; a record that cannot be read
    (damaged, cut short) says so instead of stopping the whole sweep."""
    try:
        record = json.loads(Path(path).read_text())
        return str(record.get("error", "")) if isinstance(record, dict) else str(record)
    except (OSError, ValueError) as exc:
        return f"the failure record {path} cannot be read ({type(exc).__name__}); delete it"


def is_done(out_dir: str | os.PathLike[str], key: str) -> bool:
    """True when the job's result file exists and is a readable HDF5 file."""
    path = result_path(out_dir, key)
    return path.is_file() and h5py.is_hdf5(path)


def save_result(result: Any, path: Path, key: str) -> Path:
    """Save a job's result: its own ``save(path)``, or a dict of arrays and scalars."""
    if hasattr(result, "save") and callable(result.save):
        result.save(path)
        return path
    if isinstance(result, Mapping):
        arrays = {k: np.asarray(v) for k, v in result.items() if isinstance(v, np.ndarray | list)}
        scalars = {k: v for k, v in result.items() if k not in arrays}
        write_result(path, DICT_KIND, arrays=arrays, parameters=scalars,
                     extra_attrs={"job": key})
        return path
    raise SweepError(f"job {key!r} returned a {type(result).__name__}, which has no save(path) "
                     "and is not a dict of arrays and scalars")


def load_dict_result(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A dict result written by :func:`save_result`."""
    arrays, scalars, _ = read_result(path, DICT_KIND)
    return {**scalars, **arrays}


__all__ = ["DICT_KIND", "Job", "SweepError", "check_jobs", "claim_folder", "failure_message",
           "failure_path", "is_done",
           "load_dict_result", "result_path", "save_result"]
