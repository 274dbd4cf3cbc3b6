"""Self-describing result files (HDF5), written atomically; no pickle anywhere.

A result file holds named arrays (datasets) and attributes.  Every file carries the
attributes ``kind`` (what object it stores), ``package_version``, ``code_version``
(version and git commit, :mod:`floquet_breathers.io.provenance`), ``created`` and the
parameters as individual attributes and as one JSON string ``parameters_json`` so any
HDF5 or netCDF reader sees them (a parameter that is ``None`` appears only in the JSON).
Every dataset has named dimensions, units and long names, with the coordinates ``t``
and ``n`` (:mod:`floquet_breathers.io.netcdf`), so ``xarray.open_dataset(path,
engine="h5netcdf")`` (or :func:`open_dataset`) reads the file as it is.  Files are
written to a temporary name in the same folder and renamed into place, so a crash never
leaves a half-written result.
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import json
import os
from collections.abc import Collection, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import h5py
import numpy as np

from floquet_breathers.io.atomic import atomic_path
from floquet_breathers.io.netcdf import ADDED_ATTRIBUTE, added_variables, annotate, attribute_value
from floquet_breathers.io.provenance import code_version, package_version


class ResultFileError(ValueError):
    """A result file that cannot be read as the expected kind of object."""


@contextlib.contextmanager
def incomplete_file(path: str | os.PathLike[str], kind: str) -> Iterator[None]:
    """Turn a missing entry (array or attribute) or an unreadable value met while an object
    is built from ``path`` into a :class:`ResultFileError` naming the file and the entry."""
    try:
        yield
    except KeyError as exc:
        raise ResultFileError(f"{path}: this {kind!r} file lacks {exc.args[0]!r} (a damaged or "
                              f"partly written file); write it again") from None
    except (TypeError, json.JSONDecodeError) as exc:
        raise ResultFileError(f"{path}: an entry of this {kind!r} file cannot be read ({exc}); "
                              "write it again") from None


def write_header(handle: h5py.File, kind: str, parameters: Mapping[str, Any],
                 extra_attrs: Mapping[str, Any] | None = None) -> None:
    """The attributes every result file carries (module docstring)."""
    handle.attrs["kind"] = kind
    handle.attrs["package_version"] = package_version()
    handle.attrs["code_version"] = code_version()
    handle.attrs["created"] = _dt.datetime.now(_dt.timezone.utc).isoformat()
    handle.attrs["parameters_json"] = json.dumps(dict(parameters), default=float)
    set_attributes(handle, {f"param_{k}": v for k, v in parameters.items()})
    set_attributes(handle, extra_attrs or {})


def set_attributes(handle: h5py.File | h5py.Group, values: Mapping[str, Any]) -> None:
    """Set attributes; a ``None`` value removes the attribute (no 'None' strings)."""
    for key, value in values.items():
        if value is None:
            if key in handle.attrs:
                del handle.attrs[key]
            continue
        handle.attrs[key] = attribute_value(value)


def n_sites_of(parameters: Mapping[str, Any]) -> int | None:
    """The lattice size of a parameter set (for the ``site`` dimension), if it has one."""
    n = parameters.get("N")
    return int(n) if isinstance(n, int | np.integer) and not isinstance(n, bool) else None


def write_result(path: str | os.PathLike[str], kind: str, arrays: Mapping[str, Any],
                 parameters: Mapping[str, Any], extra_attrs: Mapping[str, Any] | None = None,
                 groups: Mapping[str, Mapping[str, Any]] | None = None,
                 dims: Mapping[str, tuple[str, ...] | str] | None = None,
                 coordinates: Mapping[str, Any] | None = None) -> Path:
    """Write arrays and attributes to ``path`` atomically.

    Parameters
    ----------
    path : path-like
        Destination (``.h5``); parent folders are created.
    kind : str
        Name of the stored object, checked by :func:`read_result`.
    arrays : mapping
        Dataset name -> array.
    parameters : mapping
        Model and run parameters; stored as attributes and as ``parameters_json``.
    extra_attrs : mapping, optional
        Further scalar or JSON-able attributes.
    groups : mapping, optional
        Group name -> mapping of dataset name -> array.
    dims : mapping, optional
        Dataset name -> its dimension names (or the name of its leading dimension) where
        the conventions of :mod:`floquet_breathers.io.netcdf` do not name them.
    coordinates : mapping, optional
        Further coordinates for xarray: name -> ``None`` (an array of ``arrays``) or the
        values of a new one (its dimension in ``dims``); readers skip the new ones.
    """
    path = Path(path)
    with atomic_path(path) as tmp_name:
        with h5py.File(tmp_name, "w") as handle:
            write_header(handle, kind, parameters, extra_attrs)
            for name, array in arrays.items():
                handle.create_dataset(name, data=np.asarray(array))
            for group_name, members in (groups or {}).items():
                group = handle.create_group(group_name)
                for name, array in members.items():
                    group.create_dataset(name, data=np.asarray(array))
            annotate(handle, n_sites_of(parameters), dims, coordinates=coordinates)
    return path


def open_dataset(path: str | os.PathLike[str], **kwargs: Any) -> Any:
    """The result file ``path`` as an :class:`xarray.Dataset` (engine ``h5netcdf``):
    named dimensions, the coordinates ``t``, ``n``, ``q``, ``w`` where the file has them,
    units, long names and the parameters as attributes.  Needs the optional extra
    ``pip install 'floquet-breathers[xarray]'``."""
    try:
        import xarray
    except ImportError as exc:
        raise ImportError(f"open_dataset needs xarray and h5netcdf ({exc}); install them with "
                          "pip install 'floquet-breathers[xarray]'") from None
    kwargs.setdefault("engine", "h5netcdf")
    dataset = xarray.open_dataset(path, **kwargs)
    # labels are stored as fixed-width bytes (HDF5's portable strings): give them as text
    labels = [name for name, var in dataset.variables.items() if var.dtype.kind == "S"]
    for name in labels:
        dataset[name] = dataset[name].astype(str)
    return dataset


class StoredRows:
    """A dataset left in its file, read by rows when sliced: ``rows[a:b]`` (or any
    index of the first axis) reads those rows, ``np.asarray(rows)`` all of it.

    For records larger than the memory (:func:`read_result` with ``lazy``); the file is
    opened for every read, so the object outlives no handle.
    """

    def __init__(self, path: str | os.PathLike[str], name: str, shape: tuple[int, ...],
                 dtype: np.dtype):
        self.path, self.name, self.shape, self.dtype = Path(path), name, tuple(shape), dtype

    @property
    def ndim(self) -> int:
        return len(self.shape)

    @property
    def nbytes(self) -> int:
        return int(np.prod(self.shape)) * self.dtype.itemsize

    def __len__(self) -> int:
        return self.shape[0]

    def __getitem__(self, index: Any) -> np.ndarray:
        with h5py.File(self.path, "r") as handle:
            return np.asarray(handle[self.name][index])

    def __array__(self, dtype: Any = None, copy: Any = None) -> np.ndarray:
        values = self[()]
        return values if dtype is None else values.astype(dtype)

    def __repr__(self) -> str:
        return f"StoredRows({str(self.path)!r}, {self.name!r}, shape={self.shape})"


def iterate_rows(datasets: Sequence[Any], step: int, stop: int | None = None
                 ) -> Iterator[tuple[int, list[np.ndarray]]]:
    """``(first row, [rows a:b of every dataset])`` in chunks of ``step`` rows up to
    ``stop``; the datasets are arrays or :class:`StoredRows` of one file (opened once for
    the whole pass)."""
    stop = len(datasets[0]) if stop is None else min(stop, len(datasets[0]))
    stored = [d for d in datasets if isinstance(d, StoredRows)]
    with contextlib.ExitStack() as stack:
        handle = stack.enter_context(h5py.File(stored[0].path, "r")) if stored else None
        sources = [handle[d.name] if isinstance(d, StoredRows) and handle is not None else d
                   for d in datasets]
        for a in range(0, stop, step):
            b = min(stop, a + step)
            yield a, [np.asarray(source[a:b]) for source in sources]


def open_result(path: str | os.PathLike[str]) -> h5py.File:
    """The result file ``path`` opened for reading (:class:`ResultFileError` when it is
    missing or not HDF5)."""
    path = Path(path)
    if not path.exists():
        raise ResultFileError(f"{path}: no such file")
    try:
        return h5py.File(path, "r")
    except OSError as exc:
        raise ResultFileError(f"{path}: not an HDF5 result file ({exc})") from exc


def read_result(path: str | os.PathLike[str], kind: str | None = None,
                lazy: Collection[str] = ()
                ) -> tuple[dict[str, Any], dict[str, Any], dict[str, Any]]:
    """Read a file written by :func:`write_result`.

    Returns ``(arrays, parameters, attrs)``; groups appear in ``arrays`` as
    ``"group/name"`` keys; the datasets named in ``lazy`` stay in the file, as
    :class:`StoredRows`.  Raises :class:`ResultFileError` naming the problem when
    the file is missing, not HDF5, or of another kind.
    """
    path = Path(path)
    with open_result(path) as handle:
        found = handle.attrs.get("kind")
        if kind is not None and found != kind:
            raise ResultFileError(
                f"{path}: holds a {found!r}, expected a {kind!r}; pass a file written by the "
                f"matching command")
        arrays: dict[str, Any] = {}
        skip = added_variables(handle)

        def visit(name: str, obj: Any) -> None:
            if isinstance(obj, h5py.Dataset) and name not in skip:
                arrays[name] = (StoredRows(path, name, obj.shape, obj.dtype) if name in lazy
                                else obj[()])

        handle.visititems(visit)
        parameters = json.loads(handle.attrs.get("parameters_json", "{}"))
        attrs = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in handle.attrs.items()
                 if k != ADDED_ATTRIBUTE}
    return arrays, parameters, attrs
