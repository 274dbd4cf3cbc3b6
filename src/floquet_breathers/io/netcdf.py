"""netCDF-4 conventions for every result file: named dimensions, coordinates, units.

A netCDF-4 file is an HDF5 file whose datasets carry *dimension scales*; readers such as
``xarray.open_dataset(path, engine="h5netcdf")`` then see named dimensions instead of
``phony_dim_0``.  :func:`annotate` gives every dataset of a file its dimensions once,
for every kind of result, from three rules applied in this order:

1. ``dims`` given by the writer for a dataset (a tuple of names, or one name for the
   leading axis, e.g. ``"point"`` for the points of a branch);
2. the table :data:`VARIABLES` of the names the toolkit uses (``times`` -> ``time``,
   ``u`` -> ``(time, site)``, ``multipliers`` -> ``mode``, ``q``, ``w`` ...);
3. by size: an axis of length ``N`` is ``site``, of length ``2N`` ``phase``; any other
   axis is ``<dataset>_<axis>``.

A dimension name used with two lengths in one file is made unique per dataset.  Each
dimension is an HDF5 dimension scale: the 1-D dataset of the same name when there is one
(``q``, ``w``: coordinate variables), else a data-less scale marked as netCDF does.  The
coordinates ``t`` (of ``time``, the values of ``times``) and ``n`` (of ``site``, the site
indices) are added as variables and named in each variable's ``coordinates`` attribute,
so xarray shows them as coordinates.  Units and long names come from :data:`VARIABLES`
(all quantities are in the scaled units of the model: time in ``1/omega_phys``, lengths
in ``sigma``; ``units = "1"`` marks them dimensionless).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import h5py
import numpy as np

#: Marker netCDF-4 puts in the NAME attribute of a dimension without a variable.
DIMENSION_MARKER = "This is a netCDF dimension but not a netCDF variable."
#: Root attribute listing the datasets :func:`annotate` added (scales, ``t``, ``n``),
#: which readers of the toolkit's own arrays skip.
ADDED_ATTRIBUTE = "netcdf_added_variables"

_T = ("time",)
_TS = ("time", "site")

#: Known dataset names: (dimensions, units, long name).
VARIABLES: dict[str, tuple[tuple[str, ...] | None, str, str]] = {
    "times": (_T, "1", "time (scaled, 1/omega_phys)"),
    "t": (_T, "1", "time (scaled, 1/omega_phys)"),
    "n": (("site",), "1", "site index"),
    "u": (_TS, "1", "displacement u_n (scaled, sigma)"),
    "p": (_TS, "1", "momentum p_n = du_n/dt (scaled)"),
    "local_energies": (_TS, "1", "local energy e_n (scaled)"),
    "e": (_TS, "1", "local energy e_n (scaled)"),
    "H": (_T, "1", "Hamiltonian H(u, p, t) (scaled energy)"),
    "K": (_T, "1", "conserved K = H + E of the extended phase space (scaled energy)"),
    "E": (_T, "1", "extended-phase-space momentum E (scaled energy)"),
    "P": (_T, "1", "participation number P = (sum e_n)^2 / sum e_n^2"),
    "energy_centre": (_T, "1", "energy centre sum n e_n / sum e_n (site units)"),
    "u0": (("site",), "1", "displacement u_n at t0 (scaled)"),
    "p0": (("site",), "1", "momentum p_n at t0 (scaled)"),
    "core": (("site",), "1", "1 on the sites of the breather core"),
    "therm_times": (("therm_time",), "1", "time of the thermalization samples (scaled)"),
    "therm_participation": (("therm_time",), "1", "participation number while thermalizing"),
    "therm_participation_outside": (("therm_time",), "1",
                                    "participation number outside the core while thermalizing"),
    "multipliers": (("mode",), "1", "Floquet multiplier lambda"),
    "krein": (("mode",), "1", "Krein signature (+1, -1, 0)"),
    "krein_values": (("mode",), "1", "Krein quantity Im sum xi conj(eta)"),
    "thresholds": (("mode",), "1", "uncertainty of the multiplier"),
    "participation": (("mode",), "1", "participation number of the eigenvector"),
    "center_weight": (("mode",), "1", "weight of the eigenvector near the centre"),
    "localized": (("mode",), "1", "1 for a localized (internal) mode"),
    "group": (("mode",), "1", "group of multipliers (index)"),
    "eigenvectors": (("phase", "mode"), "1", "eigenvectors (columns) in (u, p) ordering"),
    "monodromy": (("phase", "phase_in"), "1", "monodromy matrix (Floquet operator)"),
    "mu": (("mu_mode",), "1", "eigenvalue mu of the half-period reduction"),
    "mu_thresholds": (("mu_mode",), "1", "uncertainty of mu"),
    "q": (("q",), "rad/site", "wave number q"),
    "w": (("w",), "1", "frequency w (scaled, omega_phys)"),
    "intensity": (("w", "q"), "1", "XTDFT intensity |F(q, w)|^2 (maximum 1)"),
    "residual_history": (("iteration",), "1", "Newton residual per iteration"),
    "kappa_path": (("kappa_step",), "1", "coupling of each continuation step from kappa = 0"),
    "singular_values": (None, "1", "smallest singular values of the Newton matrix"),
}


def _known(name: str) -> tuple[tuple[str, ...] | None, str, str] | None:
    return VARIABLES.get(name.rsplit("/", 1)[-1])


def dimensions_of(name: str, shape: tuple[int, ...], n_sites: int | None,
                  given: tuple[str, ...] | str | None = None) -> tuple[str, ...]:
    """Dimension names of dataset ``name`` of ``shape`` (rules 1-3 of the module)."""
    base = name.rsplit("/", 1)[-1]
    rank = len(shape)
    if isinstance(given, str):
        lead: tuple[str, ...] = (given,)
    elif given is not None:
        lead = tuple(given)
    else:
        known = _known(name)
        lead = known[0] if known is not None and known[0] is not None else ()
    if len(lead) > rank:
        lead = ()
    dims = list(lead)
    for axis in range(len(lead), rank):
        size = shape[axis]
        if n_sites and size == n_sites:
            dims.append("site")
        elif n_sites and size == 2 * n_sites:
            dims.append("phase")
        else:
            dims.append(f"{base}_{axis}")
    return tuple(dims)


def _unique_dims(table: Mapping[str, tuple[tuple[str, ...], tuple[int, ...]]]
                 ) -> dict[str, tuple[str, ...]]:
    """The dims of every dataset, a name used with two lengths made unique per dataset.

    The first dataset (in order) to use a name keeps it; coordinate variables (1-D,
    named like their dimension) go first so they keep their own name.
    """
    sizes: dict[str, int] = {}
    out: dict[str, tuple[str, ...]] = {}
    order = sorted(table, key=lambda k: (not (len(table[k][0]) == 1 and table[k][0][0] == k),
                                         list(table).index(k)))
    for name in order:
        dims, shape = table[name]
        fixed = []
        for axis, (dim, size) in enumerate(zip(dims, shape, strict=True)):
            if dim in fixed or sizes.get(dim, size) != size:
                dim = f"{dim}_{name.rsplit('/', 1)[-1]}_{axis}"
            sizes.setdefault(dim, size)
            fixed.append(dim)
        out[name] = tuple(fixed)
    return out


def annotate(handle: h5py.File, n_sites: int | None = None,
             dims: Mapping[str, tuple[str, ...] | str] | None = None,
             growing: tuple[str, ...] = (), sites: np.ndarray | None = None) -> None:
    """Give every dataset of the root group of ``handle`` dimension scales, units, long
    names and the coordinates ``t`` and ``n`` (module docstring).

    ``growing`` names the dimensions that grow while a file is streamed (their scales
    are resizable); ``sites`` are the site indices of the ``site`` axis (default
    ``0 .. N-1``).
    """
    given = dict(dims or {})
    datasets = {k: v for k, v in handle.items() if isinstance(v, h5py.Dataset)}
    table = {}
    for name, ds in datasets.items():
        if ds.dtype.kind in "OSU" and ds.ndim == 0:
            continue
        table[name] = (dimensions_of(name, ds.shape, n_sites, given.get(name)), ds.shape)
    named = _unique_dims(table)
    sizes = {d: s for name, (_, shape) in table.items()
             for d, s in zip(named[name], shape, strict=True)}
    coordinates = []
    if "time" in sizes and "times" in datasets and "t" not in datasets:
        _new(handle, "t", handle["times"][()], "time" in growing)
        named["t"], coordinates = ("time",), ["t"]
    elif "t" in datasets and named.get("t") == ("time",):
        coordinates = ["t"]
    if "site" in sizes and "n" not in datasets:
        values = np.arange(sizes["site"]) if sites is None else np.asarray(sites)
        _new(handle, "n", values.astype(np.int64), False)
        named["n"] = ("site",)
        coordinates.append("n")
    added = [c for c in coordinates if c not in datasets]
    scales = {}
    for dim, size in sizes.items():
        if dim in handle and isinstance(handle[dim], h5py.Dataset) and named.get(dim) == (dim,):
            scale = handle[dim]
            scale.make_scale(dim)
        else:
            grow = dim in growing
            scale = handle.create_dataset(dim, shape=(size,), dtype="f4",
                                          maxshape=(None,) if grow else None,
                                          chunks=(1024,) if grow else None)
            scale.make_scale(f"{DIMENSION_MARKER}{size:10d}")
            added.append(dim)
        scales[dim] = scale
    for name, dimensions in named.items():
        ds = handle[name]
        for axis, dim in enumerate(dimensions):
            if not (name == dim and axis == 0):
                ds.dims[axis].attach_scale(scales[dim])
        known = _known(name)
        if known is not None:
            ds.attrs["units"] = known[1]
            ds.attrs["long_name"] = known[2]
        own = [c for c in coordinates if c != name and set(named[c]) <= set(dimensions)]
        if own:
            ds.attrs["coordinates"] = " ".join(own)
    handle.attrs[ADDED_ATTRIBUTE] = " ".join(added)


def added_variables(handle: h5py.File) -> set[str]:
    """Names of the datasets :func:`annotate` added to ``handle``."""
    value = handle.attrs.get(ADDED_ATTRIBUTE, "")
    return set((value.decode() if isinstance(value, bytes) else str(value)).split())


def _new(handle: h5py.File, name: str, data: np.ndarray, grow: bool) -> None:
    if grow:
        handle.create_dataset(name, data=data, maxshape=(None,), chunks=(1024,))
    else:
        handle.create_dataset(name, data=data)


def attribute_value(value: Any) -> Any:
    """An attribute value netCDF readers take as it is: numbers and booleans as they are,
    text as text, containers as JSON text; ``None`` has no value (the caller skips it)."""
    import json

    if isinstance(value, bool | int | float | str | np.number | np.bool_):
        return value
    return json.dumps(value, default=float)


__all__ = ["ADDED_ATTRIBUTE", "DIMENSION_MARKER", "VARIABLES", "added_variables", "annotate",
           "attribute_value", "dimensions_of"]
