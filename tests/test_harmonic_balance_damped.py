"""Harmonic balance of damped driven lattices: the full (cosine and sine) basis.

The basis maps (synthesis, projection, d/dt, the product blocks of a function that is not
even), the closed-form response of the damped linear oscillator, the analytic Jacobian
against finite differences, a dissipative breather equal to Newton shooting's, and the
refusals (a reversible family for a damped lattice, the full basis on an autonomous one).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits import fourier_system as fsys
from floquet_breathers.orbits.breather import find_breather
from floquet_breathers.orbits.damped_seeds import damped_seed
from floquet_breathers.orbits.fourier_basis import FourierBasis
from floquet_breathers.orbits.harmonic_balance import (
    HarmonicBalanceError,
    HarmonicBalanceResult,
    solve_harmonic_balance,
    solve_harmonic_balance_raw,
)
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.shooting import ShootingOptions

GAMMA, AMPLITUDE, OMEGA_D = 0.05, 0.1, 1.3


def hard_lattice(**changes) -> LatticeParams:
    """Hard (phi4, beta = 1) damped oscillators, weakly coupled, under a uniform drive."""
    fields = dict(N=8, kappa=0.01, potential="phi4(beta=1.0)", d2=0.0, damping=GAMMA,
                  drive_amplitude=AMPLITUDE, drive_frequency=OMEGA_D)
    fields.update(changes)
    return LatticeParams(**fields)


# -- the full basis ---------------------------------------------------------------------------
def test_full_basis_synthesis_projection_and_derivative():
    basis = FourierBasis.build("full", 7, 2.7)
    coeffs = np.random.default_rng(1).normal(size=(basis.size, 3))
    samples = basis.synthesize(coeffs)
    assert np.allclose(basis.project(samples), coeffs, atol=1e-13)
    assert np.allclose(basis.evaluate(coeffs, basis.times), samples, atol=1e-13)
    # d/dt as a matrix on the coefficients is the spectral derivative of the samples
    derivative = basis.synthesize(basis.derivative_matrix() @ coeffs)
    assert np.allclose(derivative, basis.synthesize_derivative(coeffs), atol=1e-12)
    assert np.allclose(derivative, basis.evaluate(coeffs, basis.times, derivative=1),
                       atol=1e-12)
    with pytest.raises(ValueError, match="only the full basis"):
        FourierBasis.build("in", 7, 2.7).derivative_matrix()


def test_full_product_blocks_project_products_with_a_function_that_is_not_even():
    basis = FourierBasis.build("full", 6, 1.9)
    rng = np.random.default_rng(2)
    weight = basis.synthesize(rng.normal(size=(basis.size, 2)))  # no symmetry in t
    blocks = basis.product_blocks(weight)
    for j in range(basis.size):
        phi = basis.synthesize(np.eye(basis.size)[:, j])
        assert np.allclose(blocks[:, :, j].T, basis.project(weight * phi[:, None]), atol=1e-13)


# -- physics ----------------------------------------------------------------------------------
@pytest.mark.parametrize("w", [0.6, 0.97, 1.4])
def test_damped_linear_oscillator_response_is_the_closed_form(w):
    """``u = a cos(w t - theta)``, ``a = A / sqrt((1 - w^2)^2 + gamma^2 w^2)``,
    ``tan theta = gamma w / (1 - w^2)``, at every site of a uniformly driven linear ring."""
    lattice = LatticeParams(N=4, kappa=0.3, potential="linear", d2=0.0, damping=GAMMA,
                            drive_amplitude=AMPLITUDE, drive_frequency=w)
    result = solve_harmonic_balance_raw(lattice, 2 * math.pi / w, "full", np.full(4, 0.1),
                                        np.zeros(4), n_harmonics=3)
    assert result.converged, result.status.reason
    amplitude = AMPLITUDE / math.hypot(1 - w**2, GAMMA * w)
    theta = math.atan2(GAMMA * w, 1 - w**2)
    k = result.n_harmonics
    assert np.allclose(result.coefficients[1], amplitude * math.cos(theta), rtol=1e-12)
    assert np.allclose(result.coefficients[k + 1], amplitude * math.sin(theta), rtol=1e-12)
    others = np.delete(result.coefficients, [1, k + 1], axis=0)
    assert np.max(np.abs(others)) < 1e-14


@pytest.mark.parametrize("changes", [{}, {"coupling_beta": 0.5, "delta": 0.3, "Omega": 2.6}],
                         ids=["harmonic-bonds", "fpu-bonds-modulated"])
def test_analytic_jacobian_matches_finite_differences(changes):
    lattice = hard_lattice(N=3, kappa=0.2, **changes)
    basis = FourierBasis.build("full", 5, 2 * math.pi / OMEGA_D)
    coeffs = 0.3 * np.random.default_rng(3).normal(size=(basis.size, lattice.N))
    analytic = fsys.jacobian(lattice, basis, coeffs, sparse=False)
    x = fsys.as_vector(coeffs)
    numeric = np.empty_like(analytic)
    eps = 1e-6
    for i in range(x.size):
        step = np.zeros_like(x)
        step[i] = eps
        plus, minus = (fsys.residual(lattice, basis, fsys.as_coefficients(x + s, basis, 3))
                       for s in (step, -step))
        numeric[:, i] = (fsys.as_vector(plus) - fsys.as_vector(minus)) / (2 * eps)
    assert np.max(np.abs(analytic - numeric)) < 1e-7 * np.max(np.abs(analytic))
    # the damping is in it: without it the Jacobian differs by gamma D on every site
    undamped = fsys.jacobian(lattice.with_(damping=0.0), basis, coeffs, sparse=False)
    block = basis.size
    assert np.allclose((analytic - undamped)[:block, :block],
                       GAMMA * basis.derivative_matrix(), atol=1e-14)


@pytest.fixture(scope="module")
def breather_problem() -> BreatherProblem:
    """One site on the high branch, the others low (N = 8)."""
    return BreatherProblem.create(OMEGA_D, "1", mode="H,L,L", params=hard_lattice())


@pytest.fixture(scope="module")
def shot(breather_problem):
    result = find_breather(breather_problem, options=ShootingOptions(dt_max=0.01))
    assert result.status.converged
    return result


@pytest.mark.parametrize("linear_solver", ["dense", "block", "sparse"])
def test_dissipative_breather_is_the_shooting_orbit(breather_problem, shot, linear_solver):
    """Harmonic balance from the anticontinuous seed and Newton shooting reach the same
    orbit to 1e-10, whichever linear solver takes Newton's steps."""
    result = solve_harmonic_balance(breather_problem, *damped_seed(breather_problem),
                                    n_harmonics="auto", linear_solver=linear_solver)
    assert result.converged and result.family == "full", result.status.reason
    assert result.metadata["linear_solver"] == linear_solver
    assert result.equation_residual() < 1e-10
    assert np.max(np.abs(result.u0 - shot.u0)) < 1e-10
    assert np.max(np.abs(result.p0 - shot.p0)) < 1e-10
    # a breather, not the uniform response: the high site stands out
    assert np.argmax(np.abs(result.u0)) == breather_problem.site_branches.index("H")


def test_full_result_round_trips_through_its_file(tmp_path):
    lattice = hard_lattice(N=3, kappa=0.0)
    result = solve_harmonic_balance_raw(lattice, 2 * math.pi / OMEGA_D, "full",
                                        np.full(3, 0.1), np.zeros(3), n_harmonics=9)
    assert result.converged
    loaded = HarmonicBalanceResult.load(result.save(tmp_path / "hb.h5"))
    assert loaded.family == "full" and loaded.n_harmonics == 9
    assert np.array_equal(loaded.u0, result.u0) and np.array_equal(loaded.p0, result.p0)


# -- refusals ---------------------------------------------------------------------------------
@pytest.mark.parametrize("family", ["in", "quad"])
def test_reversible_families_are_refused_for_a_damped_lattice(family):
    with pytest.raises(HarmonicBalanceError, match="use family 'full'"):
        solve_harmonic_balance_raw(hard_lattice(), 2 * math.pi / OMEGA_D, family,
                                   np.full(8, 0.1), np.zeros(8), n_harmonics=5)


def test_full_basis_is_refused_on_an_autonomous_lattice():
    lattice = LatticeParams(N=4, kappa=0.01, potential="phi4(beta=1.0)", d2=0.0)
    with pytest.raises(HarmonicBalanceError, match="zero mode"):
        solve_harmonic_balance_raw(lattice, 2 * math.pi / 1.3, "full", np.full(4, 0.1),
                                   np.zeros(4), n_harmonics=5)


@pytest.mark.parametrize(("family", "phase"), [("quad", 0.0), ("in", 0.4)])
def test_a_drive_that_breaks_the_family_symmetry_is_refused(family, phase):
    lattice = hard_lattice(damping=0.0, drive_phase=phase)
    with pytest.raises(HarmonicBalanceError, match="use family 'full'"):
        solve_harmonic_balance_raw(lattice, 2 * math.pi / OMEGA_D, family, np.full(8, 0.1),
                                   np.zeros(8), n_harmonics=5)


def test_undamped_driven_response_is_the_same_in_the_in_phase_and_full_bases():
    """A drive with phase 0 keeps time reversal: the cosine series holds the orbit, and the
    full basis finds it with zero sine coefficients."""
    lattice = hard_lattice(N=3, kappa=0.0, damping=0.0)
    period = 2 * math.pi / OMEGA_D
    seed = (np.full(3, -0.15), np.zeros(3))
    cosine = solve_harmonic_balance_raw(lattice, period, "in", *seed, n_harmonics=21)
    full = solve_harmonic_balance_raw(lattice, period, "full", *seed, n_harmonics=21)
    assert cosine.converged and full.converged
    assert np.allclose(full.coefficients[:22], cosine.coefficients, atol=1e-13)
    assert np.max(np.abs(full.coefficients[22:])) < 1e-13
