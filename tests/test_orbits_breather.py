"""The Breather result: energy at the common period, files, seeds, flags, Fourier agreement."""

import math

import numpy as np
import pytest

from floquet_breathers.integrators import integrate
from floquet_breathers.model.energy import hamiltonian
from floquet_breathers.orbits import Breather, BreatherProblem, ProblemError, find_breather

WB = 0.98


@pytest.fixture(scope="module")
def doubling():
    """Omega = 2 wb (paper Sec. 5.A), in phase: T = T_b = 2 T_m."""
    return find_breather(BreatherProblem.create(WB, "1/2", "in", "st"))


def test_energy_repeats_at_half_breather_periods_for_omega_2wb(doubling):
    """u(T_b/2) = -u(0), p = 0 and cos(Omega t) = 1 at t = k T_b/2, so H(k T_b/2) = H(0).

    Integrated over 100 breather periods on a grid 3 times finer than the solver's, so
    the check also covers the discretization error of the orbit.
    """
    b = doubling
    assert b.converged and b.period == pytest.approx(2 * math.pi / WB)
    steps = 3 * b.n_steps
    traj = integrate(b.params, b.u0, b.p0, 100 * b.period, b.period / steps,
                     sample_every=steps // 2)
    h = traj.hamiltonian
    assert h.size == 201
    assert np.max(np.abs(h - h[0])) / abs(h[0]) < 1e-9
    assert h[0] == pytest.approx(b.energy, rel=1e-15)
    # and H is not conserved in between (the test could fail): dH/dt != 0 at T_b/8
    quarter = integrate(b.params, b.u0, b.p0, b.period / 8, b.period / 64)
    assert abs(quarter.hamiltonian[-1] - h[0]) / abs(h[0]) > 1e-4


@pytest.mark.parametrize("ratio, family", [("10/3", "in"), ("10", "quad")])
def test_energy_repeats_at_the_common_period(ratio, family):
    b = find_breather(BreatherProblem.create(WB, ratio, family, "st"))
    assert b.converged, b.status
    steps = 2 * b.n_steps
    traj = integrate(b.params, b.u0, b.p0, 5 * b.period, b.period / steps, sample_every=steps)
    h = traj.hamiltonian
    assert np.max(np.abs(h - h[0])) / abs(h[0]) < 1e-9
    # energy is exchanged with the modulation within a period
    fine = integrate(b.params, b.u0, b.p0, b.period, b.period / b.n_steps, sample_every=4)
    assert np.ptp(fine.hamiltonian) / abs(h[0]) > 1e-4


def test_save_load_round_trip(tmp_path, doubling):
    path = doubling.save(tmp_path / "b.h5")
    back = Breather.load(path)
    assert back.problem == doubling.problem
    np.testing.assert_array_equal(back.u0, doubling.u0)
    np.testing.assert_array_equal(back.p0, doubling.p0)
    np.testing.assert_array_equal(back.residual_history, doubling.residual_history)
    assert back.status == doubling.status
    assert back.n_steps == doubling.n_steps and back.residual == doubling.residual
    assert back.summary() == doubling.summary()


def test_load_rejects_other_files(tmp_path, doubling):
    traj = doubling.trajectory()
    path = traj.save(tmp_path / "traj.h5")
    with pytest.raises(ValueError, match="expected a 'Breather'"):
        Breather.load(path)


def test_trajectory_is_periodic_and_on_the_solver_grid(doubling):
    traj = doubling.trajectory(n_periods=2, samples_per_period=doubling.n_steps // 2)
    assert traj.times[-1] == pytest.approx(2 * doubling.period)
    np.testing.assert_allclose(traj.u[-1], doubling.u0, atol=1e-12)
    refined = doubling.trajectory(samples_per_period=7)
    assert refined.times.size == 8
    np.testing.assert_allclose(refined.u[-1], doubling.u0, atol=1e-9)


def test_seed_from_a_breather_and_wrong_size(doubling):
    again = find_breather(doubling.problem, seed=doubling)
    assert again.converged and again.iterations == 0
    other = BreatherProblem.create(WB, "1/2", "in", "st", N=20)
    with pytest.raises(ProblemError, match="N = 16"):
        find_breather(other, seed=doubling)
    with pytest.raises(ProblemError, match="method"):
        find_breather(doubling.problem, method="spectral")


def test_breather_inside_the_band_is_allowed_but_flagged(doubling):
    """Continue the Omega = 2 wb breather from wb = 0.98 into the band (wb = 1.002)."""
    seed = doubling
    for wb in (0.99, 0.997, 1.002):
        seed = find_breather(BreatherProblem.create(wb, "1/2", "in", "st"), seed=seed)
        assert seed.converged, seed.status
    assert seed.flags["in_band"] is True
    assert any("phonon band" in a for a in seed.status.advice)
    assert doubling.flags["in_band"] is False
    energy = hamiltonian(seed.params, seed.u0, seed.p0, 0.0)
    assert seed.energy == pytest.approx(float(energy))


@pytest.mark.slow
def test_phonobreather_past_the_replica_collision():
    """wb/Omega = 40 > 32.3: wb + Omega is in the band; a q = pi background appears."""
    b = find_breather(BreatherProblem.create(WB, "40", "in", "st"))
    assert b.converged, b.status
    assert b.kappa_path, "direct Newton fails here; the kappa continuation should be used"
    assert b.flags["in_replica"] and b.flags["phonobreather"]
    assert b.flags["background_q"] == pytest.approx(math.pi)
    small = find_breather(BreatherProblem.create(WB, "10", "in", "st"))
    assert not small.flags["phonobreather"]


@pytest.mark.parametrize("ratio, family", [("1/2", "in"), ("1", "quad")])
def test_shooting_and_harmonic_balance_agree(ratio, family):
    pr = BreatherProblem.create(WB, ratio, family, "page-anti")
    shot = find_breather(pr)
    fourier = find_breather(pr, method="fourier")
    assert shot.converged and fourier.converged, (shot.status, fourier.status)
    scale = np.max(np.abs(shot.u0) + np.abs(shot.p0))
    assert np.max(np.abs(fourier.u0 - shot.u0)) < 1e-8 * scale
    assert np.max(np.abs(fourier.p0 - shot.p0)) < 1e-8 * scale
    # the harmonic-balance orbit is periodic under our integrator too
    assert fourier.periodicity_error < 1e-8
