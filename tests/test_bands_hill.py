"""Exact Floquet-Bloch bands (Hill problem) against perturbation theory, Mathieu and symmetries."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.model.params import ParameterError
from floquet_breathers.spectral.bands import first_order_bands, unmodulated_band
from floquet_breathers.spectral.hill import FloquetBlochBands, floquet_bloch_bands
from floquet_breathers.spectral.space_modulation import IncommensurateModulationError

KAPPA = 0.1


def _bar_w(q, kappa=KAPPA, omega0=1.0):
    return np.sqrt(omega0**2 + 2 * kappa * (1 - np.cos(q)))


def test_unmodulated_band_is_the_delta_zero_limit_of_the_exact_bands():
    q = np.linspace(0, 2 * np.pi, 17)
    exact = floquet_bloch_bands(q, KAPPA, 0.0, 0.4, 0.7, n_harmonics=4)
    assert np.allclose(exact.band(0).real, unmodulated_band(q, KAPPA), atol=1e-13, rtol=0)
    # every harmonic is a pure first-order replica when delta = 0
    fo = first_order_bands(q, KAPPA, 0.4, 0.7, orders=range(-4, 5))
    for m, w in fo.items():
        assert np.allclose(exact.band(m).real, w, atol=1e-13, rtol=0)


@pytest.mark.parametrize(("Omega", "h", "m"), [(0.3, 0.5, 0), (0.3, 0.5, 1), (0.3, 0.5, -2),
                                               (0.3, 0.0, 0), (0.6, 2.0, -1)])
def test_exact_bands_approach_first_order_with_error_delta_squared(Omega, h, m):
    q = 1.0
    deltas = np.array([1e-2, 5e-3, 2.5e-3])
    first = first_order_bands([q], KAPPA, Omega, h, orders=[m])[m][0]
    errors = np.array([abs(floquet_bloch_bands([q], KAPPA, d, Omega, h, n_harmonics=12).band(m)[0]
                           - first) for d in deltas])
    slope = np.polyfit(np.log(deltas), np.log(errors), 1)[0]
    assert abs(slope - 2) < 0.3, (slope, errors)


@pytest.mark.parametrize(("Omega", "h", "m"), [(0.3, 0.5, 0), (0.3, 0.5, 2), (0.6, 2.0, -1)])
def test_second_order_coefficient_matches_perturbation_theory(Omega, h, m):
    # (w + m Omega)^2 - bw_m^2 = (delta/2)^2 sum_{+-} 1 / ((w + (m+-1) Omega)^2 - bw_{m+-1}^2)
    # so w = w1 + c2 delta^2 + O(delta^4), c2 = S / (2 bw_m)
    q, delta = 0.8, 2e-3
    bw = _bar_w(q + m * h)
    s = 0.25 * sum(1 / ((bw + sign * Omega) ** 2 - _bar_w(q + (m + sign) * h) ** 2)
                   for sign in (1, -1))
    c2 = s / (2 * bw)
    exact = floquet_bloch_bands([q], KAPPA, delta, Omega, h, n_harmonics=12).band(m)[0].real
    first = first_order_bands([q], KAPPA, Omega, h, orders=[m])[m][0]
    assert (exact - first) / delta**2 == pytest.approx(c2, rel=1e-3)


def test_zone_shift_and_mirror_symmetries_of_the_exact_bands():
    # (q, w, A_m) ~ (q + h, w + Omega, A_{m+1}): band m-1 at q + h is band m at q shifted;
    # reality of u: the - branch at q is minus the + branch at -q with m -> -m
    q = np.linspace(0.1, 6.0, 13)
    Omega, h, delta = 0.35, 0.9, 0.06
    here = floquet_bloch_bands(q, KAPPA, delta, Omega, h, n_harmonics=16)
    shifted = floquet_bloch_bands(q + h, KAPPA, delta, Omega, h, n_harmonics=16)
    mirror = floquet_bloch_bands(-q, KAPPA, delta, Omega, h, n_harmonics=16)
    assert here.status == "ok" and here.max_growth_rate == 0
    for m in range(-3, 4):
        assert np.allclose(shifted.band(m - 1), here.band(m) + Omega, atol=1e-12, rtol=0)
        assert np.allclose(here.band(m, -1), -np.conj(mirror.band(-m, 1)), atol=1e-12, rtol=0)


def test_weights_are_normalized_and_replicas_are_weaker_than_the_main_band():
    q = np.linspace(0, 2 * np.pi, 33)
    bands = floquet_bloch_bands(q, KAPPA, 0.05, 0.5, 0.5)
    assert np.allclose(bands.weights.sum(axis=2), 1.0, atol=1e-12)
    vis = {m: bands.visibility[:, bands.column(m)] for m in range(-3, 4)}
    assert np.all(vis[0] > 0.99)
    for m in (1, 2, 3):
        # each order further from the main band is weaker, on both sides
        assert np.all(vis[m] < vis[m - 1]) and np.all(vis[-m] < vis[-m + 1])
    # first-order estimate of |A_0|^2 for the m = +-1 replicas: ((delta/2) / detuning)^2
    for m in (1, -1):
        w = bands.band(m).real
        estimate = (0.025 / (w**2 - _bar_w(q) ** 2)) ** 2
        assert np.allclose(vis[m], estimate, rtol=0.05)
    assert np.all(bands.dominant_harmonic[:, :bands.harmonics.size] == bands.harmonics)


def test_convergence_in_the_number_of_harmonics():
    q = np.linspace(0, 2 * np.pi, 24)
    args = (KAPPA, 0.05, 0.15, 0.5)
    reference = floquet_bloch_bands(q, *args, n_harmonics=24)
    errors = []
    for M in (2, 3, 4, 5, 6, 8, 10, 12):
        trial = floquet_bloch_bands(q, *args, n_harmonics=M)
        errors.append(max(np.abs(trial.band(m) - reference.band(m)).max() for m in (-1, 0, 1)))
        if M <= 4:
            assert "not converged" in trial.status and "n_harmonics" in trial.status
    errors = np.array(errors)
    above_roundoff = errors[:-1] > 1e-13
    assert np.all(np.diff(errors)[above_roundoff] < 0), errors
    assert errors[0] > 1e-6 and errors[-1] < 1e-13, errors


@pytest.mark.parametrize(("kappa", "delta", "Omega", "h"),
                         [(0.1, 0.05, 0.05, 0.5), (0.1, 0.075, 0.1, 0.0),
                          (0.0052, 0.075, 0.02, 0.5)])
def test_default_truncation_is_converged_for_the_paper_parameters(kappa, delta, Omega, h):
    q = np.linspace(0, 2 * np.pi, 16)
    auto = floquet_bloch_bands(q, kappa, delta, Omega, h)
    more = floquet_bloch_bands(q, kappa, delta, Omega, h, n_harmonics=auto.n_harmonics + 6)
    assert auto.status == "ok"
    for m in range(-3, 4):
        assert np.abs(auto.band(m) - more.band(m)).max() < 1e-11


@pytest.mark.parametrize("omega0", [1.0, 1.5])
def test_principal_parametric_tongue_growth_rate_is_delta_over_4_omega0(omega0):
    # u'' + (omega0^2 + delta cos(2 omega0 t)) u = 0: first-order Mathieu rate delta/(4 omega0)
    deltas = np.array([4e-3, 2e-3, 1e-3])
    ratios = []
    for delta in deltas:
        bands = floquet_bloch_bands([0.0], KAPPA, delta, 2 * omega0, 0.0, n_harmonics=6,
                                    omega0=omega0)
        assert bands.unstable[0]
        ratios.append(bands.max_growth_rate / (delta / (4 * omega0)))
    deviation = np.abs(np.array(ratios) - 1)
    assert np.all(deviation < deltas), ratios
    assert np.all(np.diff(deviation) < 0)  # the first-order result is approached as delta -> 0
    # the unstable pair sits at w = omega0 (period doubling) and mixes m = 0 and m = -1
    col = bands.column(0)
    assert bands.frequencies[0, col].real == pytest.approx(omega0, abs=1e-9)
    assert bands.weights[0, col, bands.harmonics.tolist().index(-1)] == pytest.approx(0.5, abs=1e-3)


def test_tongue_profile_and_edges_follow_first_order_mathieu_theory():
    # growth = (1/2) sqrt((delta / 2 omega0)^2 - sigma^2), sigma = Omega - 2 omega_q
    delta, q = 2e-3, 1.2
    wq = _bar_w(q)
    half_width = delta / (2 * wq)
    for frac in (0.0, 0.5, 0.9):
        Omega = 2 * wq + frac * half_width
        bands = floquet_bloch_bands([q], KAPPA, delta, Omega, 0.0, n_harmonics=6)
        expected = 0.5 * math.sqrt(half_width**2 - (frac * half_width) ** 2)
        assert bands.max_growth_rate == pytest.approx(expected, rel=2e-3)
    for frac in (-1.2, 1.2):
        outside = floquet_bloch_bands([q], KAPPA, delta, 2 * wq + frac * half_width, 0.0,
                                      n_harmonics=6)
        assert outside.max_growth_rate == 0 and not outside.unstable[0]


@pytest.mark.parametrize("Omega", [0.7, 0.9, 1.3, 2.5])
def test_no_growth_far_from_resonance(Omega):
    q = np.linspace(0, 2 * np.pi, 48)
    bands = floquet_bloch_bands(q, KAPPA, 0.05, Omega, 0.0, n_harmonics=12)
    assert bands.max_growth_rate == 0 and not bands.unstable.any()
    assert bands.status == "ok"


def test_folded_quasi_frequencies_are_in_the_zone():
    bands = floquet_bloch_bands(np.linspace(0, 2 * np.pi, 9), KAPPA, 0.05, 0.4, 0.5)
    folded = bands.folded_quasi_frequencies
    assert np.all((folded >= 0) & (folded < 0.4))
    assert np.allclose(np.exp(-2j * np.pi * folded / 0.4),
                       np.exp(-2j * np.pi * bands.quasi_frequencies / 0.4), atol=1e-12)


def test_save_load_roundtrip(tmp_path):
    bands = floquet_bloch_bands(np.linspace(0, 2 * np.pi, 11), KAPPA, 0.2, 2.1, 0.3)
    assert bands.unstable.any()
    path = bands.save(tmp_path / "bands.h5")
    back = FloquetBlochBands.load(path)
    assert np.array_equal(back.frequencies, bands.frequencies)
    assert np.array_equal(back.weights, bands.weights)
    assert np.array_equal(back.growth_rates, bands.growth_rates)
    assert (back.Omega, back.h, back.n_harmonics, back.status, back.method) == \
        (bands.Omega, bands.h, bands.n_harmonics, bands.status, bands.method)


@pytest.mark.parametrize(("kwargs", "needle"), [
    (dict(delta=-0.01), "delta must be >= 0"),
    (dict(delta=1.2), "must be < omega0^2"),
    (dict(n_harmonics=0), "n_harmonics must be an integer M >= 1"),
    (dict(n_harmonics=2.5), "n_harmonics must be an integer M >= 1"),
    (dict(n_harmonics=True), "n_harmonics must be an integer M >= 1"),
    (dict(Omega=-0.1), "Omega must be >= 0"),
    (dict(kappa=-1.0), "kappa must be >= 0"),
    (dict(q=[0.0, np.nan]), "non-finite"),
    (dict(Omega=0.0, h=0.5), "2 pi j / L"),
])
def test_bad_input_gives_clear_errors(kwargs, needle):
    args = dict(q=[0.0, 1.0], kappa=KAPPA, delta=0.05, Omega=0.3, h=0.5)
    args.update(kwargs)
    with pytest.raises(ValueError, match=needle.replace("^", r"\^")):
        floquet_bloch_bands(**args)


def test_static_modulation_with_irrational_h_is_an_incommensurate_error():
    with pytest.raises(IncommensurateModulationError):
        floquet_bloch_bands([0.0], KAPPA, 0.05, 0.0, 1.0)


def test_first_order_input_errors():
    with pytest.raises(ParameterError, match="orders must be integers"):
        first_order_bands([0.0], KAPPA, 0.1, 0.0, orders=[0.5])
    with pytest.raises(ParameterError, match="branch"):
        first_order_bands([0.0], KAPPA, 0.1, 0.0, branch=2)
    with pytest.raises(ParameterError, match="outside the computed harmonics"):
        floquet_bloch_bands([0.0], KAPPA, 0.05, 0.3, 0.5, n_harmonics=2).band(3)
