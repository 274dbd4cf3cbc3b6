"""XTDFT (paper eq. XTDFTdef): definition, sign convention, bands of thermalized chains, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.integrators import integrate
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.spectral.xtdft import (
    DispersionMap,
    SpectralInputError,
    band_agreement,
    site_summed_spectrum,
    xtdft,
)


def first_order(q, kappa, Omega, h, m, omega0=1.0):
    """Test-local first-order band -m Omega + sqrt(w0^2 + 2 kappa (1 - cos(q + m h)))."""
    return -m * Omega + np.sqrt(omega0**2 + 2 * kappa * (1 - np.cos(q + m * h)))


def thermal_record(params, t_record, sample_dt=0.5, t_therm=100.0, seed=1):
    """Random velocities, a short dephasing, then a record sampled every sample_dt."""
    rng = np.random.default_rng(seed)
    p0 = rng.uniform(-0.5, 0.5, params.N)
    dt = sample_dt / 2
    warm = integrate(params, np.zeros(params.N), p0, t_therm, dt, sample_every=int(t_therm / dt))
    n = int(round(t_record / sample_dt))
    rec = integrate(params, warm.u[-1], warm.p[-1], t_therm + n * sample_dt, dt, sample_every=2,
                    t0=t_therm)
    return rec.u[:n]


def test_matches_direct_double_sum():
    """FFT implementation against the literal double sum of eq. XTDFTdef."""
    rng = np.random.default_rng(3)
    n_t, n, dt = 24, 7, 0.9
    u = rng.standard_normal((n_t, n))
    d = xtdft(u, dt, longest_period=1.0)
    nl = np.arange(n_t)[:, None]
    nn = np.arange(n)[None, :]
    t = nl * dt
    direct = np.empty((n_t // 2 + 1, n), dtype=complex)
    for r in range(n_t // 2 + 1):
        w_r = r / n_t * 2 * math.pi / dt
        for k in range(n):
            q_k = 2 * math.pi * k / n
            direct[r, k] = np.sum(np.exp(1j * (q_k * nn - w_r * t)) * u) / math.sqrt(n_t * n)
    power = np.abs(direct) ** 2
    np.testing.assert_allclose(d.intensity * d.peak, power, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(d.w, 2 * math.pi * np.arange(n_t // 2 + 1) / (n_t * dt))
    np.testing.assert_allclose(d.q, 2 * math.pi * np.arange(n) / n)
    assert d.resolution == pytest.approx(2 * math.pi / (n_t * dt))


@pytest.mark.parametrize("k0, r0", [(3, 40), (13, 77)])
def test_plane_wave_sign_convention(k0, r0):
    """cos(q0 n - w0 t) = Re exp(i[q0 n - w0 t]) peaks at (+q0, +w0); reversed wave at -q0."""
    n, n_t, dt = 16, 256, 0.25
    q0 = 2 * math.pi * k0 / n
    w0 = 2 * math.pi * r0 / (n_t * dt)
    t = np.arange(n_t)[:, None] * dt
    sites = np.arange(n)[None, :]
    d = xtdft(np.cos(q0 * sites - w0 * t), dt)
    r, k = np.unravel_index(np.argmax(d.intensity), d.intensity.shape)
    assert (k, r) == (k0, r0)
    assert d.w[r] == pytest.approx(w0) and d.q[k] == pytest.approx(q0)
    # all the weight of the positive half sits in that one bin
    assert d.intensity.sum() == pytest.approx(1.0, rel=1e-9)
    back = xtdft(np.cos(q0 * sites + w0 * t), dt)
    r, k = np.unravel_index(np.argmax(back.intensity), back.intensity.shape)
    assert (k, r) == ((n - k0) % n, r0)


def test_site_summed_spectrum_is_parseval_sum_over_q():
    rng = np.random.default_rng(0)
    u = rng.standard_normal((200, 9))
    d = xtdft(u, 0.5)
    w, s = site_summed_spectrum(u, 0.5)
    np.testing.assert_allclose(w, d.w)
    np.testing.assert_allclose(s, (d.intensity * d.peak).sum(axis=1), rtol=1e-10)


def test_unmodulated_ridges_on_phonon_band():
    """Thermalized linear chain: for every q the XTDFT peak lies within 2 bins of w_q."""
    params = linear_lattice(32, kappa=0.1, delta=0.0)
    d = xtdft(thermal_record(params, t_record=1000.0), 0.5, params=params)
    wq = np.sqrt(1 + 2 * params.kappa * (1 - np.cos(d.q)))
    ridge = d.ridge((0.5, 2.0))
    assert np.all(np.abs(ridge - wq) <= 2 * d.resolution)
    agreement = band_agreement(d, wq)
    assert agreement.fraction > 0.9
    assert agreement.control_fraction < 0.01
    # one curve, +-2 bins: 4 or 5 of the frequency bins at each q are counted
    assert 4 / d.w.size <= agreement.coverage <= 5 / d.w.size


def test_time_modulation_replicas():
    """h = 0: sidebands at w_q -+ Omega hold far more weight than curves shifted by Omega/2."""
    kappa, delta, Omega = 0.1, 0.075, 0.1
    params = linear_lattice(32, kappa=kappa, delta=delta, Omega=Omega)
    d = xtdft(thermal_record(params, t_record=1000.0), 0.5, params=params, window="hann")
    for m in (+1, -1):
        replica = first_order(d.q, kappa, Omega, 0.0, m)
        agreement = band_agreement(d, replica, control_shift=Omega / 2)
        assert agreement.fraction > 5 * agreement.control_fraction
        assert agreement.fraction > 1e-3
    main = band_agreement(d, first_order(d.q, kappa, Omega, 0.0, 0))
    assert main.fraction > 0.5


def test_sideband_intensity_matches_first_order_perturbation():
    """Sideband/main weight per q equals ((delta/2) / ((w_q +- Omega)^2 - w_q^2))^2.

    First order in delta of the Hill problem (w + m Omega)^2 A_m = w_q^2 A_m
    + (delta/2)(A_{m+1} + A_{m-1}) on the branch A_0 = 1 gives the sideband amplitude
    A_{+-1} = (delta/2) / ((w_q +- Omega)^2 - w_q^2) at frequency w_q +- Omega.
    """
    kappa, delta, Omega = 0.1, 0.075, 0.1
    params = linear_lattice(32, kappa=kappa, delta=delta, Omega=Omega)
    d = xtdft(thermal_record(params, t_record=1000.0, seed=2), 0.5, params=params,
              window="hann")
    wq = first_order(d.q, kappa, Omega, 0.0, 0)

    def weight_near(curve):
        near = np.abs(d.w[:, None] - curve[None, :]) <= 2 * d.resolution
        return (d.intensity * near).sum(axis=0)

    main = weight_near(wq)
    for sign in (+1, -1):
        side = weight_near(wq + sign * Omega)
        predicted = ((delta / 2) / ((wq + sign * Omega) ** 2 - wq**2)) ** 2
        assert side.sum() / main.sum() == pytest.approx((predicted * main).sum() / main.sum(),
                                                        rel=0.1)


def test_negative_band_is_folded():
    """A curve w(q) < 0 is counted at (-q, -w): real data put cos(q0 n - w0 t) there too."""
    n, n_t, dt = 8, 128, 0.5
    k0, r0 = 2, 20
    q0, w0 = 2 * math.pi * k0 / n, 2 * math.pi * r0 / (n_t * dt)
    t = np.arange(n_t)[:, None] * dt
    d = xtdft(np.cos(q0 * np.arange(n)[None, :] - w0 * t), dt)
    curve = np.full(n, np.nan)
    curve[(-k0) % n] = -w0
    assert band_agreement(d, curve).fraction == pytest.approx(1.0)
    curve_wrong = np.full(n, np.nan)
    curve_wrong[k0] = -w0
    assert band_agreement(d, curve_wrong).fraction == pytest.approx(0.0, abs=1e-12)


def test_save_load_roundtrip(tmp_path):
    params = linear_lattice(8, kappa=0.1, delta=0.05, Omega=0.1, h=0.5)
    rng = np.random.default_rng(1)
    d = xtdft(rng.standard_normal((500, 8)), 0.5, params=params, metadata={"seed": 4})
    path = d.save(tmp_path / "map.h5")
    back = DispersionMap.load(path)
    np.testing.assert_array_equal(back.intensity, d.intensity)
    np.testing.assert_array_equal(back.q, d.q)
    assert back.params == params
    assert back.t_record == d.t_record and back.window is None
    assert back.metadata["seed"] == 4


def test_nyquist_error_names_band_top():
    params = linear_lattice(16, kappa=0.1, delta=0.05, Omega=0.1)
    u = np.zeros((400, 16))
    u[0, 0] = 1.0
    with pytest.raises(SpectralInputError, match="Nyquist.*band top.*sample_dt <"):
        xtdft(u, 3.0, params=params)


def test_short_record_errors_name_the_period():
    params = linear_lattice(16, kappa=0.1, delta=0.05, Omega=0.01)
    u = np.ones((400, 16))
    # 200 time units < 3 modulation periods (3 * 628)
    with pytest.raises(SpectralInputError, match="modulation period"):
        xtdft(u, 0.5, params=params)
    with pytest.raises(SpectralInputError, match="on-site period"):
        xtdft(np.ones((20, 16)), 0.5)


def test_bad_data_errors():
    u = np.ones((200, 8))
    u[17, 3] = np.nan
    with pytest.raises(SpectralInputError, match="non-finite.*sample 17, site 3"):
        xtdft(u, 0.5)
    with pytest.raises(SpectralInputError, match="real"):
        xtdft(np.ones((200, 8)) * 1j, 0.5)
    with pytest.raises(SpectralInputError, match="shape"):
        xtdft(np.ones(200), 0.5)
    with pytest.raises(SpectralInputError, match="sample_dt"):
        xtdft(np.ones((200, 8)), -1.0)
    with pytest.raises(SpectralInputError, match="non-finite"):
        site_summed_spectrum(u, 0.5)
