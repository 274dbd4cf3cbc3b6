"""netCDF-4 conventions for every result file: named dimensions, coordinates, units.

A netCDF-4 file is an HDF5 file whose datasets carry *dimension scales*; readers such as
``xarray.open_dataset(path, engine="h5netcdf")`` then see named dimensions instead of
``phony_dim_0``.  :func:`annotate` gives every dataset of a file its dimensions once,
for every kind of result, from three rules applied in this order:

1. ``dims`` given by the writer for a dataset (a tuple of names, or one name for the
   leading axis, e.g. ``"point"`` for the points of a branch, ``"event"`` for its events:
   the other axes then follow rules 2 and 3, so ``multipliers`` of a branch are
   ``(point, mode)`` and ``u0`` ``(point, site)``);
2. the table :data:`VARIABLES` of the names the toolkit uses (``times`` -> ``time``,
   ``u`` -> ``(time, site)``, ``multipliers`` -> ``mode``, ``q``, ``w`` ...);
3. by size: an axis of length ``N`` is ``site``, of length ``2N`` ``phase``; any other
   axis is ``<dataset>_<axis>``.

A dimension name used with two lengths in one file is made unique per dataset.  Each
dimension is an HDF5 dimension scale: the 1-D dataset of the same name when there is one
(``q``, ``w``: coordinate variables), else a data-less scale marked as netCDF does.  The
coordinates ``t`` (of ``time``, the values of ``times``) and ``n`` (of ``site``, the site
indices) are added as variables and named in each variable's ``coordinates`` attribute,
so xarray shows them as coordinates; a writer names further coordinates (``coordinates``:
the parameters along a branch, ``wb``, ``kappa``, ...), existing 1-D datasets or new
ones, so ``ds.max_abs.plot(x="wb")`` works.  Units and long names come from :data:`VARIABLES`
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
    # the parameters a branch, panorama or stability map runs over (coordinates of `point`)
    "values": (None, "1", "value of the continuation parameter"),
    "second_values": (None, "1", "value of the second parameter (one row per value)"),
    "wb": (None, "1", "breather frequency wb (scaled, omega_phys)"),
    "Omega": (None, "1", "modulation frequency Omega (scaled, omega_phys)"),
    "period": (None, "1", "common period T (scaled, 1/omega_phys)"),
    "kappa": (None, "1", "coupling kappa"),
    "d0": (None, "1", "static on-site stiffness modulation d0"),
    "d2": (None, "1", "time-modulation amplitude d2"),
    "omega0": (None, "1", "on-site linear frequency omega0 (scaled)"),
    "h": (None, "rad/site", "wave number h of the travelling modulation"),
    "phi": (None, "rad", "phase phi of the modulation"),
    "delta": (None, "1", "stiffness modulation depth delta"),
    "T_F": (None, "1", "period T_F of a traveling breather (scaled, 1/omega_phys)"),
    "V_b": (None, "site/time", "velocity V_b of a traveling breather (sites per scaled time)"),
    "m_m": (None, "1", "modulation order m_m (wb/Omega = m_b/m_m)"),
    "family": (None, "1", "breather family"),
    "max_abs": (None, "1", "largest Floquet multiplier modulus max |lambda|"),
    "stability": (None, "1", "stability class"),
    "codes": (None, "1", "stability class (index into the map's classes; -1 not computed)"),
    "resolution": (None, "1", "resolution of the stability verdict (0: fully resolved)"),
    "residual": (None, "1", "max |R| of the orbit's Newton residual"),
    "arclength": (None, "1", "position along the branch (parameter units)"),
    "event_value": (("event",), "1", "value of the continuation parameter at the event"),
    "event_type": (("event",), "1", "type of the event"),
    "event_row": (("event",), "1", "row of the stability map (second parameter index)"),
    "event_amplitude": (("event",), "1", "centre amplitude of the orbit at the event"),
    "event_u0": (("event", "site"), "1", "displacement u_n at t0 of the orbit at the event"),
    "event_p0": (("event", "site"), "1", "momentum p_n at t0 of the orbit at the event"),
    "event_vectors": (("event", "vector", "phase"), "1",
                      "eigenvectors of the multipliers involved in the event"),
}


def _known(name: str) -> tuple[tuple[str, ...] | None, str, str] | None:
    return VARIABLES.get(name.rsplit("/", 1)[-1])


def _described(name: str) -> tuple[tuple[str, ...] | None, str, str] | None:
    """The table entry for units and long name: of the name, else of its longest known
    ``_``-suffix (``in_wb`` -> ``wb``: figure data prefix a family to each array)."""
    known = _known(name)
    parts = name.rsplit("/", 1)[-1].split("_")
    for k in range(1, len(parts)):
        if known is not None:
            break
        known = VARIABLES.get("_".join(parts[k:]))
    return known


def dimensions_of(name: str, shape: tuple[int, ...], n_sites: int | None,
                  given: tuple[str, ...] | str | None = None) -> tuple[str, ...]:
    """Dimension names of dataset ``name`` of ``shape`` (rules 1-3 of the module)."""
    base = name.rsplit("/", 1)[-1]
    rank = len(shape)
    known = _known(name)
    if isinstance(given, str):
        # a leading record axis; the rest as the table names one record
        rest = known[0] if known is not None and known[0] is not None else ()
        if rest[:1] == (given,):  # the table names the record axis too (event_u0)
            rest = rest[1:]
        lead: tuple[str, ...] = (given, *rest) if len(rest) < rank else (given,)
    elif given is not None:
        lead = tuple(given)
    else:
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
             growing: tuple[str, ...] = (), sites: np.ndarray | None = None,
             coordinates: Mapping[str, Any] | None = None) -> None:
    """Give every dataset of the root group of ``handle`` dimension scales, units, long
    names and the coordinates ``t`` and ``n`` (module docstring).

    ``growing`` names the dimensions that grow while a file is streamed (their scales
    are resizable); ``sites`` are the site indices of the ``site`` axis (default
    ``0 .. N-1``); ``coordinates`` names further coordinates: an existing 1-D dataset
    (value ``None``) or a new one (its values; its dimension from ``dims``, e.g. the
    parameter ``kappa`` of a branch continued in kappa, over ``point``).
    """
    given = dict(dims or {})
    extra = dict(coordinates or {})
    new_coordinates = [c for c, v in extra.items() if v is not None and c not in handle]
    for name in new_coordinates:
        handle.create_dataset(name, data=np.asarray(extra[name]))
    datasets = {k: v for k, v in handle.items() if isinstance(v, h5py.Dataset)}
    table = {}
    for name, ds in datasets.items():
        if ds.dtype.kind in "OSU" and ds.ndim == 0:
            continue
        table[name] = (dimensions_of(name, ds.shape, n_sites, given.get(name)), ds.shape)
    named = _unique_dims(table)
    sizes = {d: s for name, (_, shape) in table.items()
             for d, s in zip(named[name], shape, strict=True)}
    coordinates = [c for c in extra if c in named and len(named[c]) == 1]
    if "time" in sizes and "times" in datasets and "t" not in datasets:
        _new(handle, "t", handle["times"][()], "time" in growing)
        named["t"] = ("time",)
        coordinates.append("t")
    elif "t" in datasets and named.get("t") == ("time",):
        coordinates.append("t")
    if "site" in sizes and "n" not in datasets:
        values = np.arange(sizes["site"]) if sites is None else np.asarray(sites)
        _new(handle, "n", values.astype(np.int64), False)
        named["n"] = ("site",)
        coordinates.append("n")
    added = [c for c in coordinates if c not in datasets] + new_coordinates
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
        known = _described(name)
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
