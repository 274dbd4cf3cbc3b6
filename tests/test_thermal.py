"""Thermalization runs: participation N/2, exponential local energies, noisy systems, files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from floquet_breathers.io import write_result
from floquet_breathers.model.params import LatticeParams, linear_lattice
from floquet_breathers.thermal import (
    InitialStateError,
    ThermalDataError,
    ThermalRun,
    ThermalSetup,
    ThermalSetupError,
    core_mask,
    decorrelation_lag,
    embed_state,
    energy_histogram,
    exponential_test,
    load_breather_state,
    noisy_breather,
    participation,
    random_state,
    thermalize,
)

SETUP = ThermalSetup(t_therm=200.0, t_record=4000.0, sample_dt=1.0, dt=0.25)


def test_participation_limits():
    assert participation(np.array([0.0, 3.0, 0.0])) == pytest.approx(1.0)
    assert participation(np.full(7, 2.0)) == pytest.approx(7.0)
    # i.i.d. exponential energies: E[(sum e)^2] / E[sum e^2] = (N + 1) / 2
    rng = np.random.default_rng(0)
    e = rng.exponential(0.3, size=(4000, 100))
    assert participation(e).mean() == pytest.approx(50.5, rel=0.01)
    with pytest.raises(ThermalDataError):
        participation(np.zeros(4))


def test_exponential_test_on_exact_samples():
    """Independent exponential samples pass; the same samples against a wrong mu fail."""
    rng = np.random.default_rng(5)
    e = rng.exponential(2.0, size=(300, 10))
    good = exponential_test(e, 2.0, thin_time=1, thin_sites=1)
    assert not good.rejected(0.01) and good.n_samples == 3000
    assert exponential_test(e, 2.0, e_cut=1.0, thin_time=1, thin_sites=1,
                            method="chi2").p_value > 0.01
    assert exponential_test(e, 2.4, thin_time=1, thin_sites=1).rejected(0.01)
    assert exponential_test(e, 2.4, thin_time=1, thin_sites=1, method="chi2").rejected(0.01)


def test_histogram_density_normalized():
    rng = np.random.default_rng(2)
    e = rng.exponential(1.5, size=20000)
    hist = energy_histogram(e, 1.5, bins=30, e_max=40.0)
    assert np.sum(hist.density * np.diff(hist.edges)) == pytest.approx(1.0)
    assert np.sum(hist.theory * np.diff(hist.edges)) == pytest.approx(1.0, abs=1e-6)
    # bins expecting >= 500 counts agree within 3 Poisson sigma
    np.testing.assert_allclose(hist.density[:4], hist.theory[:4], rtol=0.15)


def test_decorrelation_lag_of_ar1():
    """AR(1) with coefficient a has autocorrelation a^k: lag where it drops below 0.1."""
    rng = np.random.default_rng(1)
    a, n = 0.9, 100000
    x = np.empty(n)
    x[0] = 0
    noise = rng.standard_normal(n)
    for i in range(1, n):
        x[i] = a * x[i - 1] + noise[i]
    expected = math.ceil(math.log(0.1) / math.log(a))
    assert abs(decorrelation_lag(x[:, None]) - expected) <= 2


def test_linear_chain_reaches_participation_half_n_and_exponential_law():
    """Weakly coupled linear chain (kappa 0.02, N 120) from random velocities, 3 seeds.

    mean P within 5 % of N/2 (seed average), the KS test on thinned samples above the
    first bin does not reject at 1 %, and a mu 20 % too large is rejected.
    """
    params = linear_lattice(120, kappa=0.02, delta=0.0)
    deviations = []
    for seed in range(3):
        run = thermalize(params, SETUP, init="random-velocities", amplitude=0.5, seed=seed)
        diagnosis = run.diagnose()
        deviations.append(diagnosis.relative_deviation)
        assert not diagnosis.test.rejected(0.01), diagnosis.test
        assert diagnosis.test.n_samples > 1000
        wrong = run.exponential_test(mu=1.2 * run.mu())
        assert wrong.rejected(0.01)
        # virial theorem of the harmonic chain: mean local energy = <p^2> = mu
        assert run.local_energies().mean() == pytest.approx(run.mu(), rel=0.02)
    assert abs(np.mean(deviations)) < 0.05


def test_energy_conserved_in_unmodulated_run():
    params = linear_lattice(24, kappa=0.1, delta=0.0)
    run = thermalize(params, ThermalSetup(t_therm=50, t_record=100, sample_dt=0.5, dt=0.1),
                     init="random-positions", amplitude=0.5, seed=3)
    h = run.local_energies().sum(axis=1)
    assert np.ptp(h) / h[0] < 1e-9
    assert run.max_relative_k_error < 1e-9
    np.testing.assert_allclose(run.times[0], 50.0)
    assert run.times.size == 201 and run.record_samples() == 200


def test_random_state_seeded_and_scaled():
    u, p, rec = random_state(50, "random-velocities", kinetic_energy=0.01, seed=7)
    assert np.all(u == 0) and np.mean(p**2 / 2) == pytest.approx(0.01)
    u2, p2, _ = random_state(50, "random-velocities", kinetic_energy=0.01, seed=7)
    np.testing.assert_array_equal(p, p2)
    assert rec.seed == 7 and rec.kinetic_energy == 0.01
    u, p, rec = random_state(50, "random-positions", amplitude=0.5, seed=None)
    assert np.all(np.abs(u) <= 0.5) and np.all(p == 0) and rec.seed >= 0
    u3, _, _ = random_state(50, "random-positions", amplitude=0.5, seed=rec.seed)
    np.testing.assert_array_equal(u, u3)
    with pytest.raises(InitialStateError, match="kind"):
        random_state(5, "hot")
    with pytest.raises(InitialStateError, match="amplitude"):
        random_state(5, "random-positions", amplitude=-1)


def test_embed_and_core():
    u_small = np.zeros(16)
    u_small[3] = 1.0
    u_small[[2, 4]] = 0.1
    u0, p0, center = embed_state(u_small, np.zeros(16), 160)
    assert center == 80 and u0[80] == 1.0 and u0[79] == u0[81] == 0.1
    assert np.count_nonzero(u0) == 3
    mask = core_mask(160, 80, 11)
    assert mask.sum() == 11 and mask[75] and mask[85] and not mask[74] and not mask[86]
    with pytest.raises(InitialStateError):
        core_mask(10, 0, 10)


def test_noisy_breather_run_and_file_roundtrip(tmp_path):
    """A site-localized excitation of the cantilever lattice embedded with noise outside the
    core: the core keeps its energy, P outside the core is extensive; the run and the
    breather file round-trip."""
    small = LatticeParams(N=16, Omega=0.049)
    u_small = np.zeros(16)
    u_small[8] = 0.6
    path = write_result(tmp_path / "breather.h5", "Breather",
                        arrays={"u0": u_small, "p0": np.zeros(16)},
                        parameters=small.to_dict())
    state = load_breather_state(path)
    assert state.params == small
    big = state.params.with_(N=80)
    setup = ThermalSetup(t_therm=100, t_record=400, sample_dt=1.0, dt=0.1)
    run = noisy_breather(big, state.u0, state.p0, setup, core=11, kinetic_energy=1e-4, seed=3,
                         source=str(path))
    assert run.has_core and run.core.sum() == 11 and run.initial.seed == 3
    assert np.mean(run.p0[~run.core] ** 2 / 2) == pytest.approx(1e-4)
    e = run.local_energies()
    core_share = e[:, run.core].sum(axis=1) / e.sum(axis=1)
    assert core_share.min() > 0.5
    p_out = run.participation(outside_core=True)
    assert run.equilibrium_participation(outside_core=True) == 34.5
    assert p_out.mean() > 10 * run.participation().mean() / 2
    saved = run.save(tmp_path / "run.h5")
    back = ThermalRun.load(saved)
    np.testing.assert_array_equal(back.u, run.u)
    np.testing.assert_array_equal(back.core, run.core)
    assert back.params == big and back.setup == setup and back.initial == run.initial
    np.testing.assert_array_equal(back.participation(True), p_out)


def test_setup_errors():
    with pytest.raises(ThermalSetupError, match="t_record"):
        ThermalSetup(t_record=0.1, sample_dt=1.0)
    with pytest.raises(ThermalSetupError, match="dt"):
        ThermalSetup(dt=-0.1)
    with pytest.raises(ValueError):
        ThermalSetup(scheme="euler")


def test_ks_distance_of_strongly_coupled_chain_is_small_but_nonzero():
    """kappa = 0.1: the exponential law is only approximate (e_n shares bond energy).

    The exact canonical law is a generalized chi-square; its KS distance to Exp(mu),
    computed here by sampling that law, matches the run's KS distance.
    """
    kappa, n = 0.1, 120
    params = linear_lattice(n, kappa=kappa, delta=0.0)
    run = thermalize(params, SETUP, init="random-velocities", amplitude=0.5, seed=0)
    measured = run.exponential_test().statistic
    # canonical ensemble at kT = 1: u ~ N(0, K^-1), e_0 = p^2/2 + u_0^2/2 + bond halves
    k = (np.eye(n) * (1 + 2 * kappa) - kappa * (np.roll(np.eye(n), 1, 0)
                                                 + np.roll(np.eye(n), -1, 0)))
    a = np.zeros((n, n))
    a[0, 0] = 0.5
    for i, j in ((0, 1), (n - 1, 0)):
        d = np.zeros(n)
        d[j], d[i] = 1.0, -1.0
        a += 0.25 * kappa * np.outer(d, d)
    chol = np.linalg.cholesky(np.linalg.inv(k))
    lam = np.linalg.eigvalsh(chol.T @ a @ chol)
    lam = np.append(lam[np.abs(lam) > 1e-12], 0.5)
    z = np.random.default_rng(0).standard_normal((200000, lam.size))
    e = (z**2) @ lam
    cut = 6 / 40
    x = e[e > cut] - cut
    exact = stats.kstest(x, "expon", args=(0, 1.0)).statistic
    assert 0.01 < exact < 0.05
    assert measured == pytest.approx(exact, abs=0.015)


def test_noisy_breather_spectrum_shows_breather_line_and_replicas():
    """Exact breather (wb 0.98, Omega = wb/20) in a noisy N = 64 lattice: the site-summed
    spectrum peaks at wb and stands out at wb -+ Omega (paper Fig. O_wdiv20_fft)."""
    from floquet_breathers.orbits import BreatherProblem, find_breather

    wb = 0.98
    breather = find_breather(BreatherProblem.create(wb, 20, family="in", mode="st", N=16))
    assert breather.converged
    omega = breather.params.Omega
    setup = ThermalSetup(t_therm=100, t_record=1000, sample_dt=0.5, dt=0.1)
    run = noisy_breather(breather.params.with_(N=64), breather.u0, breather.p0, setup,
                         core=11, kinetic_energy=0.002, seed=2)
    w, s = run.site_summed_spectrum()
    dw = w[1] - w[0]
    window = (w > 0.85) & (w < 1.15)
    assert abs(w[window][np.argmax(s[window])] - wb) <= dw
    floor = np.median(s[window])
    for line in (wb - omega, wb + omega):
        near = np.abs(w - line) <= dw
        assert s[near].max() > 30 * floor  # about 100 observed; gaps between lines ~ 10
