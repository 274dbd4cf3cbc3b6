"""Exact traveling breathers: the orbit against an independent integrator, the direction of
motion, the free directions, the Jacobian, S_s M, the stationary limit s = 0, Lemma 1 and
the bad inputs that must be refused."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import linear_sum_assignment

from floquet_breathers.continuation import solve_traveling, traveling_spectrum
from floquet_breathers.integrators import symplecticity_error
from floquet_breathers.model import force
from floquet_breathers.model.energy import local_energies
from floquet_breathers.orbits import (
    BreatherProblem,
    ProblemError,
    ShootingOptions,
    TravelingBreather,
    TravelingProblem,
    anticontinuous_seed,
    commensurate_sets,
    find_breather,
    find_traveling_breather,
    place_on_modulation,
    traveling_residual,
)
from floquet_breathers.orbits.moving import energy_centre, shift_states
from floquet_breathers.orbits.shooting import steps_per_period
from floquet_breathers.orbits.traveling_problem import lemma1_integer
from floquet_breathers.stability import floquet_spectrum

T_F = 57.84785  # s = 1, m_b = 9: V_b = 0.01729, omega_i = 0.97754 (a kick of about -0.5)
H32 = 2 * math.pi / 32


def problem(**fields) -> TravelingProblem:
    base = dict(N=32, kappa=0.1, d2=0.0)
    base.update(fields)
    m_m = base.pop("m_m", 0)
    step = base.pop("step", 1)
    return TravelingProblem.create(step, 9, m_m, T_F=T_F, **base)


@pytest.fixture(scope="module")
def free() -> TravelingBreather:
    """The unmodulated traveling breather, from the kicked seed."""
    orbit = find_traveling_breather(problem())
    assert orbit.converged, orbit.status
    return orbit


@pytest.fixture(scope="module")
def surfing(free) -> TravelingBreather:
    """Riding the modulation wave h = 2 pi/32 at its minimum, d2 = 0.4."""
    search = solve_traveling(problem(h=H32, d2=0.4), "min", seed=free, d2_step=0.2)
    assert search.converged, search.reason
    return search.orbit


def dop853_shift_defect(orbit: TravelingBreather) -> float:
    """max |S_s x(T_F) - x(0)| integrating (u0, p0) with scipy's DOP853 (rtol 1e-12)."""
    n, params = orbit.params.N, orbit.params

    def rhs(t, y):
        return np.concatenate([y[n:], force(params, y[:n], t)])

    sol = solve_ivp(rhs, (0.0, orbit.T_F), orbit.state, method="DOP853", rtol=1e-12,
                    atol=1e-12)
    return float(np.max(np.abs(shift_states(sol.y[:, -1], orbit.step) - orbit.state)))


# -- the orbit is exact ---------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("which", ["free", "surfing"])
def test_orbit_repeats_shifted_under_an_independent_integrator(which, request):
    orbit = request.getfixturevalue(which)
    assert orbit.residual < 1e-12 and orbit.shift_periodicity_error < 1e-12
    assert dop853_shift_defect(orbit) < 1e-8
    # a breather, not the trivial orbit, and not shifted by another step
    assert orbit.core_amplitude > 0.5
    wrong = orbit.problem.with_(step=2)
    r, _ = traveling_residual(wrong, orbit.state, orbit.n_steps, jacobian=False)
    assert np.max(np.abs(r)) > 1e-2


def test_energy_centre_moves_towards_plus_n_for_positive_step(free):
    assert free.displacement == pytest.approx(1.0, abs=0.02)
    run = free.trajectory(n_periods=3, samples_per_period=8)
    centre = energy_centre(run.local_energies())
    assert centre[-1] - centre[0] == pytest.approx(3.0, abs=0.05)
    backwards = find_traveling_breather(problem(step=-1))
    assert backwards.converged, backwards.status
    assert backwards.displacement == pytest.approx(-1.0, abs=0.02)
    assert backwards.seed_info["kick"] > 0 > free.seed_info["kick"]


def test_unmodulated_orbit_has_two_free_directions_time_shift_and_translation(free):
    """d2 = 0: S_s M - I has two singular values at round-off, spanned by the time-shift
    and translation generators; a modulation leaves one."""
    sigma = free.singular_values
    assert free.near_null == 2 and sigma[1] < 1e-12 < 1e-3 < sigma[2]
    assert free.free["time shift"] > 0.99 and free.free["translation"] > 0.95
    assert free.free["explained"] > 0.95
    # the time shift really is free: the orbit shifted by any time solves the same problem
    later = free.trajectory(1, 16)
    k = 5
    r, _ = traveling_residual(free.problem, np.concatenate([later.u[k], later.p[k]]),
                              free.n_steps, jacobian=False)
    assert np.max(np.abs(r)) < 1e-8


def test_modulation_leaves_one_free_direction(surfing):
    assert surfing.near_null == 1
    assert surfing.singular_values[0] < 1e-12 < 1e-3 < surfing.singular_values[1]
    assert surfing.free["explained"] > 0.99


def test_jacobian_is_the_shifted_tangent_map_minus_identity():
    pr = TravelingProblem.create(1, 2, 1, T_F=7.0, N=8, kappa=0.1, d2=0.5, h=2 * math.pi / 8,
                                 phi=0.3)
    rng = np.random.default_rng(4)
    x = rng.uniform(-1.0, 1.0, 16)
    n_steps = steps_per_period(pr, ShootingOptions(dt_max=0.05))
    _, jac = traveling_residual(pr, x, n_steps)
    fd = np.empty_like(jac)
    h = 1e-6
    for j in range(16):
        e = np.zeros(16)
        e[j] = h
        plus, _ = traveling_residual(pr, x + e, n_steps, jacobian=False)
        minus, _ = traveling_residual(pr, x - e, n_steps, jacobian=False)
        fd[:, j] = (plus - minus) / (2 * h)
    assert np.max(np.abs(jac - fd)) < 1e-7 * max(1.0, np.max(np.abs(jac)))


def test_floquet_operator_is_symplectic_and_pairs_multipliers(surfing):
    spec = traveling_spectrum(surfing)
    assert spec.shift == 1 and spec.symplecticity_error < 1e-12
    assert symplecticity_error(spec.monodromy) < 1e-12
    lam = spec.multipliers
    cost = np.abs((1 / lam)[:, None] - lam[None, :])
    rows, cols = linear_sum_assignment(cost)
    assert cost[rows, cols].max() < 1e-6
    # the modulation must repeat after T_F and the shift: otherwise S_s M is refused
    with pytest.raises(ValueError, match="Lemma 1"):
        floquet_spectrum(surfing.params.with_(Omega=0.01), surfing.u0, surfing.p0, 0.0,
                         surfing.T_F, surfing.n_steps, shift=1)
    with pytest.raises(ValueError, match="symmetry"):
        floquet_spectrum(surfing.params, surfing.u0, surfing.p0, 0.0, surfing.T_F,
                         surfing.n_steps, shift=1, symmetry="in")


def test_surfing_at_the_minimum_is_stable_and_at_the_maximum_unstable(free, surfing):
    assert surfing.stability == "stable" and surfing.max_abs_multiplier < 1 + 1e-6
    top = solve_traveling(problem(h=H32, d2=0.4), "max", seed=free, d2_step=0.2)
    assert top.converged, top.reason
    assert top.orbit.stability == "real instability" and top.orbit.max_abs_multiplier > 1.1
    # the placement put the centres at the modulation minimum / maximum
    for orbit, sign in ((surfing, -1.0), (top.orbit, 1.0)):
        e = local_energies(orbit.params, orbit.u0, orbit.p0, 0.0)
        x = float(energy_centre(e, unwrap=False))
        assert sign * math.cos(orbit.params.h * x + orbit.params.phi) > 0.99


def test_melnikov_placement_zeroes_the_first_order_energy_change(free):
    """For h = 0, Omega = 2 omega_i: the moved orbit's Z is real (M(phi) = 0)."""
    pr = problem(m_m=18, d2=0.4)
    for centre, sign in (("min", -1), ("max", 1)):
        placed = place_on_modulation(pr, free.u0, free.p0, centre, free.n_steps)
        z = placed.melnikov_z * np.exp(1j * pr.params.phi)
        assert abs(z.imag) < 1e-9 * abs(z) and sign * z.real > 0
        assert 0 <= placed.time_shift < 2 * math.pi / pr.Omega


# -- the stationary limit ---------------------------------------------------------------------
def test_step_zero_reproduces_the_stationary_breather_and_its_multipliers():
    """wb/Omega = 1/2 in phase (full-form Newton matrix not singular): the shifted solver
    with s = 0 finds find_breather's orbit; both spectra agree to 1e-10."""
    stat = BreatherProblem.create(0.98, "1/2", "in", "st", N=12)
    reference = find_breather(stat)
    assert reference.converged
    pr = TravelingProblem.create(0, 1, 2, T_F=stat.period, N=12)
    assert pr.Omega == pytest.approx(stat.Omega, rel=1e-14) and pr.is_stationary
    u0, p0 = anticontinuous_seed(stat)
    found = find_traveling_breather(pr, seed=(u0 * 1.02, p0 + 0.01))
    assert found.converged, found.status
    assert np.max(np.abs(found.u0 - reference.u0)) < 1e-9
    assert np.max(np.abs(found.p0 - reference.p0)) < 1e-9
    ours = floquet_spectrum(pr.params, found.u0, found.p0, 0.0, pr.T_F, reference.n_steps,
                            shift=0)
    theirs = floquet_spectrum(stat.params, reference.u0, reference.p0, 0.0, stat.period,
                              reference.n_steps)
    cost = np.abs(ours.multipliers[:, None] - theirs.multipliers[None, :])
    rows, cols = linear_sum_assignment(cost)
    assert cost[rows, cols].max() < 1e-10


# -- Lemma 1 and bad input ---------------------------------------------------------------------
def test_lemma1_sets_and_derived_quantities():
    pr = problem(h=H32, m_m=0)
    assert pr.Omega == pytest.approx(H32 / T_F) and pr.is_surfing
    assert pr.modulation_velocity == pytest.approx(pr.V_b)
    assert lemma1_integer(pr.h, pr.step, pr.Omega, pr.T_F) == pytest.approx(-pr.m_m, abs=1e-12)
    timed = problem(m_m=18)
    assert timed.Omega == pytest.approx(2 * timed.omega_i) and timed.setting == "unmodulated"
    for row in commensurate_sets(32, H32, 0.0173, 0.977, Omega=0.0034, count=8):
        assert row.Omega == pytest.approx(0.0034)
        r = lemma1_integer(H32, row.step, row.Omega, row.T_F)
        assert r == pytest.approx(round(r), abs=1e-9) and -round(r) == row.m_m
        assert row.omega_i == pytest.approx(2 * math.pi * row.m_b / row.T_F)
        assert row.V_b == pytest.approx(row.step / row.T_F)
        assert math.gcd(math.gcd(row.step, row.m_b), row.m_m) == 1
    free_sets = commensurate_sets(32, 0.0, 0.0173, 0.977)
    assert (free_sets[0].step, free_sets[0].m_b) == (1, 9)
    assert free_sets[0].omega_i == pytest.approx(0.977)


def test_bad_inputs_are_refused_with_the_fix():
    with pytest.raises(ProblemError, match=r"2 pi j/N.*2pi\*1/32 = 0\.19634954"):
        problem(h=0.3)
    with pytest.raises(ProblemError, match="step must be an integer"):
        TravelingProblem.create(1.5, 9, 0, T_F=T_F, N=32)
    with pytest.raises(ProblemError, match="Lemma 1"):
        TravelingProblem(problem(h=H32).params.with_(Omega=0.01), 1, 9, 0, T_F)
    with pytest.raises(ProblemError, match="m_m = 0"):
        TravelingProblem(problem(h=H32).params.with_(Omega=(H32 + 2 * math.pi) / T_F), 1, 9,
                         0, T_F)
    with pytest.raises(ProblemError, match="exactly one"):
        TravelingProblem.create(1, 9, 0, T_F=T_F, omega_i=0.97, N=32)
    with pytest.raises(ProblemError, match="m_b"):
        TravelingProblem.create(1, 0, 0, T_F=T_F, N=32)
    with pytest.raises(ProblemError, match="zero state"):
        find_traveling_breather(problem(), seed=(np.zeros(32), np.zeros(32)))
    with pytest.raises(ProblemError, match="N = 32"):
        find_traveling_breather(problem(), seed=(np.zeros(16), np.ones(16)))


def test_a_trivial_solution_is_not_reported_as_a_breather():
    """A tiny seed in the linear regime converges to u = p = 0: refused by amplitude."""
    seed = (1e-7 * np.exp(-0.5 * (np.arange(32) - 16.0) ** 2), np.zeros(32))
    result = find_traveling_breather(problem(), seed=seed)
    assert not result.converged
    assert "trivial" in result.status.reason
