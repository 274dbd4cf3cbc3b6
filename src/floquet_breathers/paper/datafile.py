"""The results-folder data-file format: what a figure writes and the report reads.

One HDF5 result file ``<out>/<label>.h5`` of kind ``FigureData`` per registered figure
(or data producer): the arrays of its data dict become datasets, its scalars (str, int,
float, bool) the ``parameters`` attributes; the attributes ``figure`` (the label),
``reproduce_mode`` (``quick`` or ``full``) and ``code_version`` (package version and git
commit, written by :func:`floquet_breathers.io.write_result`) record how it was made.
String lists are stored as byte arrays (:func:`strings`, read back by :func:`text`).
For xarray, the arrays along a parameter named ``<prefix>wb`` (or ``kappa``, ``d2``,
``values``, ... of :data:`POINT_COORDINATES`) share the dimension ``<prefix>point`` with
that parameter as coordinate (:func:`point_layout`), so ``ds.in_max_abs.plot(x="in_wb")``
works.

A leaf of the paper application: it imports only :mod:`floquet_breathers.io`, so the
figures, the claims, the report and ``reproduce`` can all read and write the format
without importing each other.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from floquet_breathers.io import (
    ResultFileError,
    nonfinite_entries,
    read_result,
    write_result,
)
from floquet_breathers.io import code_version as current_code_version

KIND = "FigureData"
#: Names of the 1-D arrays (after a prefix such as ``in_``) a figure's points run along.
POINT_COORDINATES = ("wb", "Omega", "kappa", "d2", "T_F", "V_b", "values")


def mode_name(quick: bool) -> str:
    """``"quick"`` or ``"full"``: the name of a run's mode in the data files."""
    return "quick" if quick else "full"


def strings(values: list[str]) -> np.ndarray:
    """A list of str as a byte array (how string lists are stored)."""
    return np.array([v.encode() for v in values], dtype=bytes)


def text(values: Any) -> list[str]:
    """Stored string arrays (bytes) back as a list of str."""
    return [v.decode() if isinstance(v, bytes) else str(v) for v in np.atleast_1d(values)]


def point_layout(arrays: Mapping[str, np.ndarray]
                 ) -> tuple[dict[str, str], dict[str, None]]:
    """``(dims, coordinates)`` for :func:`~floquet_breathers.io.write_result`: each
    ``<prefix><name>`` of :data:`POINT_COORDINATES` (1-D) is a coordinate of the dimension
    ``<prefix>point``, the leading axis of every ``<prefix>...`` array of its length (the
    longest prefix wins)."""
    groups: dict[str, int] = {}
    coordinates: dict[str, None] = {}
    for name, array in arrays.items():
        for coord in POINT_COORDINATES:
            prefix = name[:-len(coord)]
            if name.endswith(coord) and (not prefix or prefix.endswith("_")) and (
                    np.ndim(array) == 1 and groups.get(prefix, len(array)) == len(array)):
                groups[prefix] = len(array)
                coordinates[name] = None
    dims: dict[str, str] = {}
    for name, array in arrays.items():
        fits = [p for p, n in groups.items() if name.startswith(p) and np.ndim(array) >= 1
                and np.shape(array)[0] == n]
        if fits:
            dims[name] = f"{max(fits, key=len)}point"
    return dims, {c: None for c in coordinates if c in dims}


def save_figure_data(path: Path, label: str, data: dict[str, Any], quick: bool | None = None
                     ) -> Path:
    """Arrays become datasets, scalars attributes (``parameters``) of one HDF5 file;
    the mode is stored as ``reproduce_mode``.  Non-finite numbers are refused."""
    bad = nonfinite_entries(data)
    if bad:
        raise ValueError(f"the data of {label} holds non-finite numbers ({', '.join(bad[:4])}); "
                         "not saved")
    arrays = {k: v for k, v in data.items() if isinstance(v, np.ndarray)}
    scalars = {k: v for k, v in data.items() if not isinstance(v, np.ndarray)}
    extra = {"figure": label}
    if quick is not None:
        extra["reproduce_mode"] = mode_name(quick)
    dims, coordinates = point_layout(arrays)
    return write_result(path, KIND, arrays=arrays, parameters=scalars, extra_attrs=extra,
                        dims=dims, coordinates=coordinates)


def load_figure_data(path: Path) -> dict[str, Any]:
    """The data dict of a data file (scalars and arrays in one dict)."""
    arrays, scalars, _ = read_result(path, KIND)
    return {**scalars, **arrays}


def file_attributes(path: Path) -> dict[str, Any]:
    """The attributes of a data file (version, mode, creation time), ``{}`` if absent."""
    try:
        _, _, attrs = read_result(path)
    except Exception:
        return {}
    return attrs


def recorded_mode(attrs: Mapping[str, Any]) -> str | None:
    """``"quick"`` / ``"full"`` if the data file records its mode, else ``None``."""
    for key in ("mode", "reproduce_mode", "param_mode"):
        value = attrs.get(key)
        if isinstance(value, str) and value in ("quick", "full"):
            return value
    for key in ("quick", "param_quick"):
        if key in attrs:
            return "quick" if bool(attrs[key]) else "full"
    return None


def recorded_version(attrs: Mapping[str, Any]) -> str:
    """The version the file carries (package version, plus the git commit if recorded)."""
    version = str(attrs.get("code_version") or attrs.get("package_version") or "unknown")
    commit = attrs.get("git_commit")
    if commit and str(commit) not in version:
        version += f" ({commit})"
    return version


def reuse_problem(data_path: Path, quick: bool) -> str | None:
    """Why the existing data file cannot be reused by this run (None: it can)."""
    try:
        _, _, attrs = read_result(data_path, KIND)
    except ResultFileError as exc:
        return f"unreadable ({exc})"
    made_mode = attrs.get("reproduce_mode")
    if made_mode != mode_name(quick):
        return (f"it was made in {made_mode or 'an unrecorded'} mode, this run is "
                f"{mode_name(quick)}")
    made_code = attrs.get("code_version")
    if made_code != current_code_version():
        return (f"it was made by code {made_code or 'of unknown version'}, this is "
                f"{current_code_version()}")
    return None


__all__ = ["KIND", "POINT_COORDINATES", "file_attributes", "load_figure_data", "mode_name",
           "point_layout", "recorded_mode", "recorded_version", "reuse_problem",
           "save_figure_data", "strings", "text"]
