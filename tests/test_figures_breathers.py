"""The breather figure modules: flat data that survives the file, plots from it, physics.

Each module's quick compute runs once (module-scoped fixture, a few seconds in all); the
data go through ``save_figure_data`` / ``load_figure_data`` and every check reads the
loaded dict, so the plots and checks see exactly what a data file holds.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest
from matplotlib.figure import Figure

from floquet_breathers.model.params import LatticeParams
from floquet_breathers.paper.datafile import load_figure_data, save_figure_data
from floquet_breathers.paper.figures import _breather_data as bd
from floquet_breathers.paper.registry import FIGURE_MODULES
from floquet_breathers.stability import floquet_spectrum

#: Module -> number of top-level axes of its figure (insets are child axes).
AXES = {"fig_o2wb_profile": 3, "fig_floquetextended": 3, "fig_wb3Ofloq_spec": 4,
        "fig_O_wdiv10_profile_floq": 4, "fig_O_wdiv20_fft": 4, "fig_phonobreather": 3,
        "fig_bothPage_prof_floq": 4}
#: Module -> prefixes of its Krein-coloured multiplier sets.
MULTIPLIER_SETS = {"fig_floquetextended": ("", "ext_"), "fig_wb3Ofloq_spec": ("", "alt_"),
                   "fig_O_wdiv10_profile_floq": ("",), "fig_phonobreather": ("",),
                   "fig_bothPage_prof_floq": ("in_", "anti_")}


@pytest.fixture(scope="module")
def figures(tmp_path_factory):
    """name -> (computed data, data loaded back from its HDF5 file)."""
    out = tmp_path_factory.mktemp("breather_figures")
    result = {}
    for name in AXES:
        module = importlib.import_module(f"floquet_breathers.paper.figures.{name}")
        data = module.compute(True)
        path = save_figure_data(out / f"{name}.h5", module.SPEC.label, data)
        result[name] = (data, load_figure_data(path))
    return result


def loaded(figures, name):
    return figures[name][1]


def multipliers(data, prefix=""):
    return np.asarray(data[f"{prefix}multipliers_re"]) + 1j * np.asarray(
        data[f"{prefix}multipliers_im"])


# -- contract -----------------------------------------------------------------------------------
def test_modules_are_registered_under_their_labels():
    for name in AXES:
        assert name in FIGURE_MODULES
        module = importlib.import_module(f"floquet_breathers.paper.figures.{name}")
        assert module.SPEC.label == name and module.SPEC.title


@pytest.mark.app
@pytest.mark.parametrize("name", list(AXES))
def test_data_is_flat_and_survives_the_file(figures, name):
    data, back = figures[name]
    assert set(back) == set(data)
    for key, value in data.items():
        if isinstance(value, np.ndarray):
            assert not np.iscomplexobj(value), key
            np.testing.assert_array_equal(back[key], value, err_msg=key)
        else:
            assert type(value) in (str, int, float, bool), (key, type(value))
            assert back[key] == value or (isinstance(value, float) and math.isnan(value)
                                          and math.isnan(back[key])), key
            assert type(back[key]) is type(value), key


@pytest.mark.app
@pytest.mark.parametrize("name", list(AXES))
def test_plot_draws_from_the_loaded_data(figures, name):
    module = importlib.import_module(f"floquet_breathers.paper.figures.{name}")
    data = loaded(figures, name)
    fig = module.SPEC.plot(data)
    assert isinstance(fig, Figure)
    assert len(fig.axes) == AXES[name]
    # every Krein-coloured set is drawn somewhere with its per-sign counts
    every_axes = [a for ax in fig.axes for a in (ax, *ax.child_axes)]
    drawn = []
    for ax in every_axes:
        counts = {c.get_gid(): len(c.get_offsets()) for c in ax.collections
                  if (c.get_gid() or "").startswith("krein")}
        if counts:
            drawn.append(counts)
    for prefix in MULTIPLIER_SETS.get(name, ()):
        krein = np.asarray(data[f"{prefix}krein"])
        expected = {f"krein{s:+d}": int(np.sum(krein == s)) for s in (1, -1, 0)
                    if np.any(krein == s)}
        assert expected in drawn, (prefix, expected, drawn)


def test_flat_rejects_objects_and_splits_complex():
    out = bd.flat({"z": np.array([1 + 2j]), "n": np.int64(3), "b": np.bool_(True),
                   "mask": np.array([True, False])})
    assert out["z_re"].tolist() == [1.0] and out["z_im"].tolist() == [2.0]
    assert type(out["n"]) is int and type(out["b"]) is bool
    assert out["mask"].dtype == np.int8
    with pytest.raises(TypeError, match="store arrays"):
        bd.flat({"bad": {"a": 1}})


def test_aligned_mode_ignores_the_global_phase():
    rng = np.random.default_rng(1)
    v = rng.normal(size=8) + 1j * rng.normal(size=8)
    xi, eta = bd.aligned_mode(v, 4)
    xi2, eta2 = bd.aligned_mode(v * np.exp(0.7j), 4)
    np.testing.assert_allclose(xi, xi2, atol=1e-14)
    np.testing.assert_allclose(eta, eta2, atol=1e-14)
    k = int(np.argmax(np.abs(xi)))
    assert abs(xi[k].imag) < 1e-14 and xi[k].real > 0


def test_band_replicas_hold_the_band_and_its_mirrors():
    top, omega = math.sqrt(1 + 4 * 0.0052), 2.94
    bands = bd.band_replicas(top, omega, range(-1, 3))
    rows = {tuple(np.round(r, 10)) for r in bands}
    assert (1.0, round(top, 10)) in rows  # the band itself
    assert (round(omega - top, 10), round(omega - 1, 10)) in rows  # Omega - omega_q
    assert np.all(bands >= 0)


# -- physics ------------------------------------------------------------------------------------
def test_o2wb_energy_equal_at_half_breather_periods(figures):
    """u(t + T_b/2) = -u(t) and cos(Omega t) = 1 at t = k T_b/2, so H(k T_b/2) = H(0)."""
    d = loaded(figures, "fig_o2wb_profile")
    h = np.asarray(d["H_half"])
    assert h.size == 2 * int(d["n_periods"]) + 1
    np.testing.assert_allclose(np.diff(d["t_half"]), d["breather_period"] / 2, rtol=1e-12)
    spread = np.max(np.abs(h - h[0])) / abs(h[0])
    assert spread < 1e-9 and d["H_half_spread"] == pytest.approx(spread, abs=1e-15)
    # ... although H is exchanged with the modulation within the period
    assert np.ptp(d["H"]) / abs(h[0]) > 1e-3
    assert d["half_period_antisymmetry"] < 1e-10
    np.testing.assert_array_equal(d["p0"], 0.0)


def test_extended_multipliers_are_the_plain_ones_plus_a_double_one(figures):
    d = loaded(figures, "fig_floquetextended")
    plain, ext = list(multipliers(d)), list(multipliers(d, "ext_"))
    assert len(ext) == len(plain) + 2 == 2 * int(d["N"]) + 2
    # greedy matching, independent of the module's assignment
    for lam in plain:
        j = int(np.argmin(np.abs(np.asarray(ext) - lam)))
        assert abs(ext[j] - lam) < 1e-8
        ext.pop(j)
    assert np.max(np.abs(np.asarray(ext) - 1.0)) < 1e-8
    krein_ext = np.asarray(d["ext_krein"])
    unit = np.argsort(np.abs(multipliers(d, "ext_") - 1.0))[:2]
    assert np.all(krein_ext[unit] == 0)
    # the isolated multiplier is localized at the centre
    assert d["mode_participation"] < 3
    assert int(np.argmax(np.abs(d["mode_xi_re"] + 1j * d["mode_xi_im"]))) == d["center"]


def test_wb3O_verdict_matches_the_multipliers_and_spectrum_peaks(figures):
    d = loaded(figures, "fig_wb3Ofloq_spec")
    lam = multipliers(d)
    top = lam[np.argmax(np.abs(lam))]
    assert abs(np.abs(top) - d["max_abs"]) < 1e-6 * d["max_abs"]
    if d["stability"] == "real instability":
        assert abs(top.imag) < 1e-8 and top.real > 1
    # noisy N = 160 spectrum: lines at wb and wb + Omega within the resolution
    assert abs(d["peak_wb"] - d["wb"]) <= d["resolution"]
    assert abs(d["peak_wb_plus_omega"] - (d["wb"] + d["Omega"])) <= d["resolution"]
    w, power = np.asarray(d["w"]), np.asarray(d["power"])
    assert abs(w[np.argmax(power)] - d["wb"]) <= d["resolution"]
    assert d["noisy_core_energy_end"] > 0.5  # the breather survives the noise


def test_wdiv10_reversible_orbit_and_phonons_of_the_empty_lattice(figures):
    d = loaded(figures, "fig_O_wdiv10_profile_floq")
    assert d["reversal_defect"] < 1e-9
    assert d["H_period_change"] < 1e-9 < 1e-3 < d["H_range_relative"]
    t = np.asarray(d["t"])
    assert t[-1] == pytest.approx(d["period"]) == pytest.approx(2 * math.pi / d["Omega"])
    np.testing.assert_allclose(d["ac_current"], np.cos(d["Omega"] * t), atol=1e-12)
    # Phonon multipliers of the breather lattice lie on the arcs of the modulated lattice
    # without breather, with the same Krein signs (the breather is localized).
    params = LatticeParams(N=int(d["N"]), Omega=float(d["Omega"]))
    zero = np.zeros(params.N)
    empty = floquet_spectrum(params, zero, zero, 0.0, float(d["period"]), int(d["n_steps"]),
                             symmetry="in")
    lam, krein = multipliers(d), np.asarray(d["krein"])
    phonons = np.asarray(d["localized"]) == 0
    for sign in (1, -1):
        arcs = np.angle(empty.multipliers[empty.krein == sign])
        ours = np.angle(lam[phonons & (krein == sign)])
        assert ours.size == params.N - 1
        assert arcs.min() - 0.01 <= ours.min() and ours.max() <= arcs.max() + 0.01
        # Krein + is exp(-i w T) with w T in (0, pi) mod 2 pi here: negative arguments
        assert np.all(np.sign(ours) == -sign)


def test_wdiv20_clean_peak_at_wb_and_phonons_only_with_noise(figures):
    d = loaded(figures, "fig_O_wdiv20_fft")
    w, power = np.asarray(d["clean_spec_w"]), np.asarray(d["clean_spec_power"])
    assert abs(w[np.argmax(power)] - d["wb"]) <= d["clean_resolution"] / 2
    assert abs(d["noisy_peak"] - d["wb"]) <= d["noisy_resolution"]
    # the clean XTDFT holds the lines wb +- Omega, and no phonons
    cw, intensity = np.asarray(d["clean_w"]), np.asarray(d["clean_intensity"]).sum(axis=1)
    for m in (-1, 1):
        row = int(np.argmin(np.abs(cw - (d["wb"] + m * d["Omega"]))))
        assert intensity[row] > 1e-4 * intensity.max()
    band = (cw >= 1.0) & (cw <= d["band_top"])
    assert intensity[band].max() < 1e-12 * intensity.max()
    assert d["clean_band_level"] < 1e-12 < 1e-4 < d["noisy_band_level"]


def test_phonobreather_background_past_the_threshold(figures):
    d = loaded(figures, "fig_phonobreather")
    wb, omega, top = d["wb"], d["Omega"], d["band_top"]
    assert top == pytest.approx(math.sqrt(1 + 4 * d["kappa"]))
    assert wb / omega > wb / (top - wb) == pytest.approx(d["threshold_ratio"])
    assert 1.0 < wb + omega < top  # the upper replica is inside the band
    assert d["background_q"] == pytest.approx(math.pi)
    assert d["background_alternation"] == 1.0 and d["background_relative"] > 1e-2
    # below the threshold (wb/Omega = 20) the background is orders of magnitude smaller
    assert loaded(figures, "fig_O_wdiv20_fft")["background_relative"] < 1e-3
    assert d["phonobreather"] and not loaded(figures, "fig_O_wdiv20_fft")["phonobreather"]


def test_page_modes_are_bond_symmetric_and_antisymmetric(figures):
    d = loaded(figures, "fig_bothPage_prof_floq")
    for prefix, sign in (("in_", 1), ("anti_", -1)):
        u0 = np.asarray(d[f"{prefix}u0"])
        c = int(d[f"{prefix}first_site"])
        assert abs(u0[c]) > 1.0
        assert u0[c] == pytest.approx(sign * u0[c + 1], rel=1e-10)
        assert d[f"{prefix}bond_defect"] < 1e-10
        np.testing.assert_array_equal(d[f"{prefix}p0"], 0.0)
        lam = multipliers(d, prefix)
        assert np.max(np.abs(lam)) == pytest.approx(d[f"{prefix}max_abs_direct"], rel=1e-12)
