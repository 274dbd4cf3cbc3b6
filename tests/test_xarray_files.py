"""Every kind of file the toolkit writes opens in xarray as it is: named dimensions (no
``phony_dim``), the coordinates it has, units and long names, parameters as attributes
without 'None' strings, text as text."""

from __future__ import annotations

import numpy as np
import pytest

xarray = pytest.importorskip("xarray", reason="xarray is not installed (pip install "
                             "'floquet-breathers[xarray]')")
pytest.importorskip("h5netcdf", reason="h5netcdf is not installed (pip install "
                    "'floquet-breathers[xarray]')")

from floquet_breathers.cli.main import main  # noqa: E402
from floquet_breathers.io import open_dataset  # noqa: E402

TRAVELING = ["traveling", "--N", "32", "--kappa", "0.1", "--d2", "0", "--h", "2pi/32",
             "--step", "1", "--mb", "9", "--mm", "0", "--TF", "57.84785"]

#: kind -> (command line writing it, file, dims the main variables must have, units of)
CASES = {
    "Trajectory": (["simulate", "--N", "16", "--t-final", "20", "--out", "{d}/run.h5"],
                   "run.h5", {"u": ("time", "site"), "H": ("time",)}, ("u", "K")),
    "Trajectory (observables only)": (
        ["simulate", "--N", "16", "--t-final", "20", "--save", "H,K", "--observables",
         "P,energy_centre", "--out", "{d}/obs.h5"], "obs.h5", {"P": ("time",)}, ("P",)),
    "Breather": (["breather", "--N", "12", "--ratio", "10", "--out", "{d}/b.h5"], "b.h5",
                 {"u0": ("site",)}, ("u0",)),
    "FloquetSpectrum": (["breather", "--N", "12", "--ratio", "10", "--out", "{d}/b.h5"],
                        "b_spectrum.h5", {"multipliers": ("mode",)}, ("multipliers",)),
    "HarmonicBalance": (["breather", "--N", "12", "--ratio", "10", "--method", "fourier",
                         "--out", "{d}/hb.h5"], "hb.h5", {"u0": ("site",)}, ("u0",)),
    "TravelingBreather": ([*TRAVELING, "--out", "{d}/t.h5"], "t.h5", {"u0": ("site",)},
                          ("u0",)),
    "Branch": (["continue", "--N", "12", "--ratio", "10", "--wb-stop", "0.975", "--out",
                "{d}/branch.h5", "--no-progress"], "branch.h5", {}, ()),
    "ThermalRun": (["thermalize", "--N", "32", "--t-therm", "20", "--t-record", "20",
                    "--out", "{d}/th.h5", "--no-progress"], "th.h5",
                   {"u": ("time", "site"), "u0": ("site",)}, ("u",)),
    "ThermalRun (streamed, observables)": (
        ["dispersion", "--N", "32", "--t-therm", "10", "--t-record", "400", "--save", "H",
         "--observables", "energy_centre", "--save-run", "{d}/light.h5", "--no-progress"],
        "light.h5", {"therm_participation": ("therm_time",), "P": ("time",),
                     "energy_centre": ("time",), "H": ("time",)}, ("P", "H")),
    "DispersionMap": (["dispersion", "--N", "32", "--t-therm", "10", "--t-record", "400",
                       "--out", "{d}/map.h5", "--no-progress"], "map.h5",
                      {"intensity": ("w", "q")}, ("intensity", "q", "w")),
    "FloquetBlochBands": (["bands", "--kappa", "0.1", "--delta", "0.05", "--Omega", "0.05",
                           "--h", "0.5", "--nq", "21", "--out", "{d}/bands.h5"], "bands.h5",
                          {}, ("q",)),
}


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    folder = tmp_path_factory.mktemp("kinds")
    done = {}
    for kind, (argv, name, _, _) in CASES.items():
        path = folder / name
        if not path.exists():
            code = main([a.replace("{d}", str(folder)) for a in argv] + ["--quiet"])
            assert code == 0, kind
        done[kind] = path
    return done


def _check_dataset(ds, dims, units):
    for name, var in ds.variables.items():
        assert not any(d.startswith("phony_dim") for d in var.dims), (name, var.dims)
    for name, expected in dims.items():
        assert ds[name].dims == expected, (name, ds[name].dims)
    for name in units:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    for key, value in ds.attrs.items():
        assert value is not None and not (isinstance(value, str) and value == "None"), key
        assert not isinstance(value, bytes), key
    assert isinstance(ds.attrs["kind"], str) and isinstance(ds.attrs["parameters_json"], str)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_xarray_opens_every_kind(kind, written):
    _, _, dims, units = CASES[kind]
    with open_dataset(written[kind]) as ds:
        _check_dataset(ds, dims, units)
        if "time" in ds.dims:
            assert "t" in ds.coords and ds["t"].dims == ("time",)
            assert np.all(np.diff(ds["t"].values) > 0)
        if "site" in ds.dims:
            assert "n" in ds.coords and ds["n"].dims == ("site",)
        if kind.startswith("Trajectory"):
            assert ds.attrs["param_N"] == 16 and "param_delta" not in ds.attrs
        if kind == "DispersionMap":
            assert set(ds.coords) >= {"q", "w"}
    # and plain xarray with the engine named reads the same
    with xarray.open_dataset(written[kind], engine="h5netcdf") as plain:
        assert set(plain.variables) == set(open_dataset(written[kind]).variables)


def test_figure_data_and_sweep_records(tmp_path):
    from floquet_breathers.paper.datafile import save_figure_data
    from floquet_breathers.sweeps.jobs import save_result

    path = tmp_path / "fig.h5"
    save_figure_data(path, "fig_test", {"times": np.linspace(0, 1, 5),
                                        "energies": np.ones((5, 16)), "label": "x",
                                        "N": 16}, quick=True)
    with open_dataset(path) as ds:
        _check_dataset(ds, {"times": ("time",)}, ("times",))
    record = save_result({"wb": 0.98, "max_abs": 1.0, "multipliers": np.ones(4)},
                         tmp_path / "job.h5", "job")
    with open_dataset(record) as ds:
        _check_dataset(ds, {}, ())


def test_the_site_range_of_a_stream_is_its_coordinate(tmp_path):
    path = tmp_path / "part.h5"
    assert main(["simulate", "--N", "40", "--t-final", "10", "--sites", "10:20", "--out",
                 str(path), "--quiet"]) == 0
    with open_dataset(path) as ds:
        assert list(ds["n"].values) == list(range(10, 20))
        assert ds["u"].sizes["site"] == 10
