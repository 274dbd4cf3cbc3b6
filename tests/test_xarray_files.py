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

from dataclasses import replace  # noqa: E402

from test_results_repr import (  # noqa: E402
    RESULTS,
    branch,
    curve,
    panorama,
    point,
    stability_map,
)

import floquet_breathers as fb  # noqa: E402
from floquet_breathers._repr import MAX_REPR  # noqa: E402
from floquet_breathers.cli.main import main  # noqa: E402
from floquet_breathers.continuation import Branch  # noqa: E402
from floquet_breathers.io import ResultFileError, open_dataset  # noqa: E402
from floquet_breathers.io.registry import file_kind as fb_kind  # noqa: E402
from floquet_breathers.sweeps.panorama import Panorama  # noqa: E402
from floquet_breathers.sweeps.stability_map import StabilityMap  # noqa: E402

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


# -- fb.load: every kind back as its type -----------------------------------------------------
#: CASES kind -> the type fb.load gives
LOADED_AS = {"Trajectory": "Trajectory", "Breather": "Breather",
             "FloquetSpectrum": "FloquetSpectrum", "HarmonicBalance": "Breather",
             "TravelingBreather": "TravelingBreather", "Branch": "Branch",
             "ThermalRun": "ThermalRun",
             "DispersionMap": "DispersionMap", "FloquetBlochBands": "FloquetBlochBands"}


def _one_line_summary_table(obj) -> None:
    text = repr(obj)
    assert "\n" not in text and len(text) <= MAX_REPR and "array(" not in text, text
    summary = obj.summary()
    assert isinstance(summary, str) and 2 <= len(summary.splitlines()) <= 40, summary
    assert obj._repr_html_().startswith("<table>")


def _synthetic_files(folder):
    """One file of every kind no command in CASES writes (built without solving)."""
    from floquet_breathers.paper.datafile import save_figure_data
    from floquet_breathers.sweeps.jobs import save_result

    paths = {"Panorama": panorama().save(folder / "pan.h5"),
             "StabilityMap": stability_map().save(folder / "map.h5"),
             "EventCurve": curve().save(folder / "curve.h5"),
             "HarmonicBalanceResult": RESULTS["HarmonicBalanceResult"][0]().save(
                 folder / "hb.h5"),
             "SpaceModulationSplitting": RESULTS["SpaceModulationSplitting"][0]().save(
                 folder / "split.h5"),
             "FigureData": save_figure_data(folder / "fig.h5", "fig_x",
                                            {"wb": np.linspace(0.9, 1, 3), "N": 12}),
             "SweepResult": save_result({"wb": 0.98, "max_abs": 1.0}, folder / "job.h5", "j"),
             "ResponseCurve": RESULTS["ResponseCurve"][0]().save(folder / "response.h5")}
    return paths



def test_fb_load_returns_the_right_type_for_every_kind(written, tmp_path):
    seen = set()
    for case, type_name in LOADED_AS.items():
        obj = fb.load(written[case])
        assert type(obj).__name__ == type_name, case
        _one_line_summary_table(obj)
        seen.add(fb_kind(written[case]))
    back = fb.load(written["Branch"])
    direct = Branch.load(written["Branch"])
    np.testing.assert_array_equal(back.multipliers, direct.multipliers)
    for kind, path in _synthetic_files(tmp_path).items():
        obj = fb.load(path)
        if kind in ("FigureData", "SweepResult"):
            assert isinstance(obj, dict) and obj["wb"] is not None
        else:
            assert type(obj).__name__ == kind
            _one_line_summary_table(obj)
        seen.add(kind)
    assert seen == set(fb.READERS), set(fb.READERS) ^ seen
    # a streamed record of a few series holds no states: the error says what to open it with
    for case in ("Trajectory (observables only)", "ThermalRun (streamed, observables)"):
        with pytest.raises(ResultFileError, match="open_dataset"):
            fb.load(written[case])


def test_fb_load_names_the_file_and_the_kinds_it_knows(tmp_path):
    from floquet_breathers.io import write_result

    odd = write_result(tmp_path / "odd.h5", "Mystery", {"x": np.ones(3)}, {})
    with pytest.raises(ResultFileError, match=r"odd\.h5.*'Mystery'.*Branch.*TravelingBreather"):
        fb.load(odd)
    with pytest.raises(ResultFileError, match="no such file"):
        fb.load(tmp_path / "absent.h5")
    (tmp_path / "notes.h5").write_text("not hdf5")
    with pytest.raises(ResultFileError, match="not an HDF5"):
        fb.load(tmp_path / "notes.h5")


# -- the point / event / mode layout of branch, panorama and stability-map files ----------------
def _plot(path, x: str = "wb", variable: str = "max_abs", **kwargs) -> None:
    """``open_dataset(path).max_abs.plot(x=...)`` on the Agg backend, as a user would."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with xarray.open_dataset(path, engine="h5netcdf") as ds:
        ds[variable].plot(x=x, **kwargs)
        plt.close("all")


def _described(ds, *names) -> None:
    for name in names:
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name


def kappa_branch() -> Branch:
    points = tuple(replace(point(0.98), value=k) for k in (0.1, 0.11, 0.12))
    return replace(branch(2), parameter="kappa", points=points, origin=0.1, targets=(0.12,))


def test_branch_files_have_points_modes_events_and_the_parameter_as_coordinate(tmp_path):
    for b in (branch(2), kappa_branch()):
        path = b.save(tmp_path / f"{b.parameter}.h5")
        _plot(path)
        with xarray.open_dataset(path, engine="h5netcdf") as ds:
            assert ds.max_abs.dims == ("point",) and ds.multipliers.dims == ("point", "mode")
            assert ds.u0.dims == ("point", "site") and ds.krein.dims == ("point", "mode")
            assert ds.event_u0.dims == ("event", "site") and ds.sizes["event"] == 2
            assert {b.parameter, "wb", "Omega", "event_value", "event_type"} <= set(ds.coords)
            np.testing.assert_array_equal(ds[b.parameter].values, b.values)
            np.testing.assert_array_equal(ds.event_value.values, [e.value for e in b.events])
            _described(ds, b.parameter, "wb", "Omega", "max_abs", "multipliers", "event_u0")
            assert len(ds.sizes) <= 12, dict(ds.sizes)  # named, not one per dataset
        with open_dataset(path) as ds:  # the package's opener gives the labels as text
            assert list(ds.event_type.values) == [e.type for e in b.events]
            assert "event_type" in ds.coords
        back = Branch.load(path)
        np.testing.assert_array_equal(back.values, b.values)
        np.testing.assert_array_equal(back.multipliers, b.multipliers)
        assert [e.value for e in back.events] == [e.value for e in b.events]


def test_branch_files_of_the_old_layout_still_load(tmp_path, monkeypatch):
    import floquet_breathers.continuation.branch as branch_module

    b = kappa_branch()
    new = Branch.load(b.save(tmp_path / "new.h5"))
    real = branch_module.write_result

    def old_writer(path, kind, arrays, parameters, extra_attrs=None, **_layout):
        return real(path, kind, arrays=arrays, parameters=parameters, extra_attrs=extra_attrs)

    monkeypatch.setattr(branch_module, "write_result", old_writer)
    old_path = b.save(tmp_path / "old.h5")
    with xarray.open_dataset(old_path, engine="h5netcdf") as ds:
        assert "point" not in ds.dims and "kappa" not in ds  # the layout before points
    old = Branch.load(old_path)
    assert old.parameter == new.parameter == "kappa" and len(old) == len(new) == 3
    for name in ("values", "wb", "max_abs", "multipliers", "u0"):
        np.testing.assert_array_equal(getattr(old, name), getattr(new, name))
    assert [repr(e) for e in old.events] == [repr(e) for e in new.events]


def test_panorama_and_stability_map_files_plot_against_wb(tmp_path):
    pan = panorama()
    path = pan.save(tmp_path / "pan.h5")
    _plot(path)
    with xarray.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.max_abs.dims == ("point",) and set(ds.sizes) == {"point"}
        assert {"wb", "Omega", "m_m", "family"} <= set(ds.coords)
        _described(ds, "wb", "Omega", "m_m", "max_abs")
    np.testing.assert_array_equal(Panorama.load(path).wb, pan.wb)
    sm = stability_map()
    path = sm.save(tmp_path / "map.h5")
    _plot(path, y="kappa")
    with xarray.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.max_abs.dims == ("row", "point") and ds.event_value.dims == ("event",)
        assert ds.wb.dims == ("point",) and ds.kappa.dims == ("row",)
        np.testing.assert_array_equal(ds.kappa.values, sm.spec.second_values)
        _described(ds, "wb", "kappa", "max_abs", "codes")
    back = StabilityMap.load(path)
    np.testing.assert_array_equal(back.codes, sm.codes)
    assert back.events == sm.events


@pytest.mark.slow
def test_every_file_continue_panorama_and_stability_map_write_plots_against_wb(tmp_path):
    runs = {
        "continue": ["continue", "--N", "12", "--ratio", "10", "--wb-stop", "0.975", "--out",
                     str(tmp_path / "c.h5")],
        "continue-kappa": ["continue", "--N", "12", "--ratio", "10", "--vary", "kappa",
                           "--stop", "0.11", "--out", str(tmp_path / "ck.h5")],
        "panorama": ["panorama", "--mm", "5,10", "--family", "in", "--wb-min", "0.975",
                     "--wb-max", "0.985", "--step", "0.005", "--workers", "0", "--out",
                     str(tmp_path / "pan")],
        "stability-map": ["stability-map", "--values", "0.965:0.975:3", "--second-values",
                          "0.5:0.7:2", "--N", "12", "--workers", "0", "--out",
                          str(tmp_path / "smap")],
    }
    for name, argv in runs.items():
        assert main([*argv, "--quiet"]) == 0, name
    files = sorted(tmp_path.rglob("*.h5"))
    kinds = {}
    for path in files:
        kind = fb_kind(path)
        kinds.setdefault(kind, []).append(path.name)
        assert kind in ("Branch", "Panorama", "StabilityMap"), (path, kind)
        _plot(path, **({"y": "d2"} if kind == "StabilityMap" else {}))
        with xarray.open_dataset(path, engine="h5netcdf") as ds:
            _described(ds, "wb", "max_abs")
    assert set(kinds) == {"Branch", "Panorama", "StabilityMap"}, kinds


def test_figure_data_files_put_each_family_on_its_points(tmp_path):
    from floquet_breathers.paper.datafile import load_figure_data, save_figure_data

    rng = np.random.default_rng(0)
    data = {"in_wb": np.linspace(0.95, 0.98, 5), "in_max_abs": 1 + rng.random(5),
            "in_multipliers_re": rng.random((5, 24)), "quad_wb": np.linspace(0.96, 0.98, 3),
            "quad_max_abs": 1 + rng.random(3), "band": rng.random((7, 40)), "N": 12}
    path = save_figure_data(tmp_path / "fig.h5", "fig_test", data, quick=True)
    _plot(path, x="in_wb", variable="in_max_abs")
    with xarray.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.in_max_abs.dims == ("in_point",) and ds.quad_max_abs.dims == ("quad_point",)
        assert ds.in_multipliers_re.dims[0] == "in_point"
        assert {"in_wb", "quad_wb"} <= set(ds.coords) and "band" in ds.data_vars
        _described(ds, "in_wb")
    back = load_figure_data(path)
    assert set(back) == set(data)
    for key, value in data.items():
        np.testing.assert_array_equal(back[key], value)
