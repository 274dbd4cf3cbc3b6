"""Harmonic balance and Newton shooting agree on the same breather (independent methods).

Shooting finds the periodic orbit of the symplectic integrator's map (time domain, exact
tangent map); harmonic balance finds the Fourier coefficients of the ODE's orbit (frequency
domain, AFT Jacobian).  Paper values kappa = 0.0052, d0 = 2.1087, d2 = 0.6996, N = 16.
"""

from __future__ import annotations

import numpy as np
import pytest

from floquet_breathers.integrators import integrate
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.harmonic_balance import solve_harmonic_balance
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.seeds import anticontinuous_seed
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting


def shooting_orbit(problem: BreatherProblem, dt_max: float = 0.025):
    """Shooting solution and its trajectory sampled ~200 times over the common period."""
    result = newton_shooting(problem, *anticontinuous_seed(problem),
                             options=ShootingOptions(dt_max=dt_max))
    assert result.status.converged, result.status
    traj = integrate(problem.params, result.u0, result.p0, t_final=problem.period,
                     dt=problem.period / result.n_steps,
                     sample_every=max(1, result.n_steps // 200))
    return result, traj


@pytest.mark.parametrize("ratio, family", [("2", "in"), ("1/2", "in"), ("2", "quad"),
                                           ("1", "quad")])
def test_harmonic_balance_and_shooting_give_the_same_orbit(ratio, family):
    problem = BreatherProblem.create(0.98, ratio, family, "st", N=16)
    hb = solve_harmonic_balance(problem, n_harmonics="auto")
    assert hb.status.code == "converged", hb.status
    shot, traj = shooting_orbit(problem)
    assert np.max(np.abs(traj.u - hb.u_of_t(traj.times))) < 1e-9
    assert np.max(np.abs(traj.p - hb.p_of_t(traj.times))) < 1e-9
    # a genuine breather: localized, not the trivial orbit
    centre = problem.center_site
    amp = np.max(np.abs(traj.u), axis=0)
    assert amp[centre] > 1.0 > 50 * amp[(centre + problem.params.N // 2) % problem.params.N]


@pytest.mark.slow  # tens of seconds
def test_page_mode_agrees_at_ratio_10():
    problem = BreatherProblem.create(0.98, "10", "in", "page-anti", N=16)
    hb = solve_harmonic_balance(problem, n_harmonics="auto")
    assert hb.status.code == "converged", hb.status
    _, traj = shooting_orbit(problem, dt_max=0.05)
    assert np.max(np.abs(traj.u - hb.u_of_t(traj.times))) < 1e-9


def test_truncation_estimate_bounds_the_error_of_the_default_harmonics():
    """With the paper's ~15 harmonics of wb the orbit differs from the shooting one by
    about the reported truncation estimate times the amplitude."""
    problem = BreatherProblem.create(0.98, "2", "in", "st", N=16)
    hb = solve_harmonic_balance(problem)
    assert hb.status.code == "converged"
    assert hb.n_harmonics == 15 * 2 + 2
    _, traj = shooting_orbit(problem)
    error = np.max(np.abs(traj.u - hb.u_of_t(traj.times)))
    scale = np.max(np.abs(traj.u))
    assert 1e-2 * hb.truncation_estimate < error / scale < 1e2 * hb.truncation_estimate


def test_find_breather_fourier_method_uses_harmonic_balance():
    problem = BreatherProblem.create(0.98, "1/2", "in", "st", N=16)
    by_fourier = find_breather(problem, method="fourier", n_harmonics="auto")
    by_shooting = find_breather(problem, method="shooting")
    assert by_fourier.status.converged, by_fourier.status
    assert np.max(np.abs(by_fourier.u0 - by_shooting.u0)) < 1e-9
