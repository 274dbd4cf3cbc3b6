"""Physics checks of the Floquet spectra: analytic limits, independent integrations,
symplectic structure, extended system, half-period reduction and classification."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, linear_sum_assignment

from floquet_breathers.integrators import monodromy, symplecticity_error
from floquet_breathers.model import LatticeParams
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.stability import (
    OSCILLATORY,
    PERIOD_DOUBLING,
    REAL,
    STABLE,
    floquet_spectrum,
    mu_matrix,
    reduced_matrix,
    symplectic_inverse,
)

WB = 0.98  # breather frequency of the paper's examples


# -- helpers -------------------------------------------------------------------------------
def matched_distance(a, b) -> float:
    """Largest distance after the best one-to-one matching of two sets of complex numbers."""
    a, b = np.asarray(a, complex), np.asarray(b, complex)
    assert a.shape == b.shape
    cost = np.abs(a[:, None] - b[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max())


def in_phase_orbit(params: LatticeParams, period: float, u_guess, n_steps: int) -> np.ndarray:
    """Newton on u0 with p0 = 0 for p(T/2) = 0 (an in-phase orbit symmetric about t = 0).

    The Jacobian of p(T/2) with respect to u0 is the C block of the half-period map.
    """
    u0 = np.array(u_guess, float)
    zero = np.zeros(params.N)
    for _ in range(40):
        half, _, p_half = monodromy(params, u0, zero, 0.0, period / 2, n_steps // 2)
        if np.max(np.abs(p_half)) < 1e-13:
            return u0
        u0 = u0 - np.linalg.solve(half[params.N:, :params.N], p_half)
    raise AssertionError("in-phase Newton did not converge")


def quadrature_orbit(params: LatticeParams, period: float, p_guess, n_steps: int) -> np.ndarray:
    """Newton on p0 with u0 = 0 for u(T/2) = 0 (Jacobian: the B block of the half map)."""
    p0 = np.array(p_guess, float)
    zero = np.zeros(params.N)
    for _ in range(40):
        half, u_half, _ = monodromy(params, zero, p0, 0.0, period / 2, n_steps // 2)
        if np.max(np.abs(u_half)) < 1e-13:
            return p0
        p0 = p0 - np.linalg.solve(half[:params.N, params.N:], u_half)
    raise AssertionError("quadrature Newton did not converge")


def single_site_amplitude(params: LatticeParams, period: float) -> float:
    """Amplitude of the kappa = 0 in-phase orbit at site 0, by 1-D shooting with solve_ivp.

    Paper eq. ``nonlinearscaled`` for one cantilever; the root of p(T/2; A) = 0.
    """
    d0, d1, d2, om = params.d0, params.d1, params.d2, params.Omega

    def rhs(t, y):
        u, p = y
        return [p, -u + d1 * u - (1 + d2 * np.cos(params.phi - om * t)) * u
                / (u * u + d0 * d0) ** 1.5]

    def p_half(amplitude):
        sol = solve_ivp(rhs, (0, period / 2), [amplitude, 0.0], method="DOP853", rtol=1e-13,
                        atol=1e-13)
        return sol.y[1, -1]

    grid = np.linspace(0.5, 4.0, 36)
    values = [p_half(a) for a in grid]
    k = next(i for i in range(len(grid) - 1) if values[i] * values[i + 1] < 0)
    return brentq(p_half, grid[k], grid[k + 1], xtol=1e-15, rtol=1e-15)


@pytest.fixture(scope="module")
def breather():
    """Single-site in-phase breather, Omega = 2 wb, N = 8, paper parameters."""
    params = LatticeParams(N=8, Omega=2 * WB)
    period = 2 * np.pi / WB
    n_steps = 128
    guess = np.zeros(params.N)
    guess[3] = single_site_amplitude(params.with_(N=3, kappa=0.0), period)
    u0 = in_phase_orbit(params, period, guess, n_steps)
    return params, u0, np.zeros(params.N), period, n_steps


# -- analytic limit: the linear unmodulated chain -----------------------------------------
@pytest.mark.parametrize("period", [4.0, 7.3])
def test_linear_chain_multipliers_are_phonon_phases_with_krein_signs(period):
    """Multipliers exp(-+ i w_q T), w_q^2 = w0^2 + 2 kappa (1 - cos q); Krein +1 for
    exp(-i w_q T) and -1 for exp(+i w_q T) (also when w_q T wraps past pi)."""
    params = linear_lattice(N=8, kappa=0.1, delta=0.0)
    q = 2 * np.pi * np.arange(params.N) / params.N
    w = np.sqrt(params.omega0**2 + 2 * params.kappa * (1 - np.cos(q)))
    spectrum = floquet_spectrum(params, np.zeros(8), np.zeros(8), 0.0, period,
                                n_steps=int(period / 0.005))
    expected = np.concatenate([np.exp(-1j * w * period), np.exp(1j * w * period)])
    assert matched_distance(spectrum.multipliers, expected) < 1e-10
    cost = np.abs(spectrum.multipliers[:, None] - expected[None, :])
    rows, cols = linear_sum_assignment(cost)
    signs = np.where(cols < params.N, 1, -1)  # +1 for the e^{-i w T} half of `expected`
    np.testing.assert_array_equal(spectrum.krein[rows], signs)
    assert spectrum.stability == STABLE
    assert not np.any(spectrum.localized)  # phonons are extended


# -- independent integration: kappa = 0 lattices --------------------------------------------
def mathieu_multipliers(omega0, depth, phase, omega, t0, period):
    """Eigenvalues of the monodromy of u'' = -(w0^2 + delta cos(phase - Omega t)) u by DOP853."""

    def rhs(t, y):
        x = y.reshape(2, 2)
        k = omega0**2 + depth * np.cos(phase - omega * t)
        return np.array([x[1], -k * x[0]]).ravel()

    sol = solve_ivp(rhs, (t0, t0 + period), np.eye(2).ravel(), method="DOP853", rtol=1e-12,
                    atol=1e-12)
    return np.linalg.eigvals(sol.y[:, -1].reshape(2, 2))


def test_uncoupled_linear_lattice_matches_mathieu_equation():
    """kappa = 0, u = 0: each site is a Mathieu equation with its own phase h n + phi."""
    params = linear_lattice(N=3, kappa=0.0, delta=0.3, Omega=1.7, h=2 * np.pi / 3, phi=0.4)
    period, t0 = 2 * 2 * np.pi / params.Omega, 0.3
    spectrum = floquet_spectrum(params, np.zeros(3), np.zeros(3), t0, period, n_steps=1600)
    reference = np.concatenate([
        mathieu_multipliers(1.0, 0.3, params.h * n + params.phi, params.Omega, t0, period)
        for n in range(params.N)])
    assert matched_distance(spectrum.multipliers, reference) < 1e-9


def test_uncoupled_cantilever_orbit_matches_variational_equation():
    """kappa = 0 lattice with one excited cantilever: multipliers of its periodic orbit
    (variational equation by DOP853) and of the Mathieu equations of the sites at rest."""
    params = LatticeParams(N=3, kappa=0.0, Omega=WB, h=2 * np.pi / 3)
    period = 2 * np.pi / WB
    amplitude = single_site_amplitude(params, period)
    d0, d1, d2 = params.d0, params.d1, params.d2

    def rhs(t, y):
        u, p, *x = y
        x = np.reshape(x, (2, 2))
        m = 1 + d2 * np.cos(params.phi - params.Omega * t)
        r2 = u * u + d0 * d0
        force = -u + d1 * u - m * u / r2**1.5
        stiffness = 1 - d1 + m * (d0 * d0 - 2 * u * u) / r2**2.5
        return [p, force, *np.array([x[1], -stiffness * x[0]]).ravel()]

    sol = solve_ivp(rhs, (0, period), [amplitude, 0.0, *np.eye(2).ravel()], method="DOP853",
                    rtol=1e-12, atol=1e-12)
    excited = np.linalg.eigvals(sol.y[2:, -1].reshape(2, 2))
    # At rest: u'' = -(w0^2 - d1 + (1 + d2 cos theta_n) d1) u = -(1 + d1 d2 cos theta_n) u.
    rest = [mathieu_multipliers(1.0, d1 * d2, params.h * n, params.Omega, 0.0, period)
            for n in (1, 2)]
    spectrum = floquet_spectrum(params, np.array([amplitude, 0.0, 0.0]), np.zeros(3), 0.0,
                                period, n_steps=2000)
    reference = np.concatenate([excited, *rest])
    assert spectrum.orbit_residual < 1e-9
    assert matched_distance(spectrum.multipliers, reference) < 1e-8
    # The excited site's pair is its localized (internal) mode.
    nearest = np.argmin(np.abs(spectrum.multipliers - excited[0]))
    assert spectrum.localized[nearest] and spectrum.center_weight[nearest] > 0.999


# -- structure: symplecticity, pairs, extended system ------------------------------------
def test_breather_monodromy_is_symplectic_with_paired_multipliers(breather):
    params, u0, p0, period, n_steps = breather
    spectrum = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps)
    assert spectrum.orbit_residual < 1e-12
    assert spectrum.symplecticity_error < 1e-12
    assert spectrum.pairing_error < 1e-10
    lam = spectrum.multipliers
    for group in spectrum.groups:
        members = lam[list(group)]
        # each set is closed under conj and 1/lambda
        for value in members:
            assert np.min(np.abs(members - np.conj(value))) < 1e-10
            assert np.min(np.abs(members - 1 / value)) < 1e-10
    assert sum(len(g) for g in spectrum.groups) == 2 * params.N
    # The breather has internal modes localized at its centre (site 3).
    assert spectrum.center == 3
    assert spectrum.localized[spectrum.most_localized]


def test_extended_system_adds_a_double_unit_multiplier(breather):
    params, u0, p0, period, n_steps = breather
    plain = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps)
    extended = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps, extended=True)
    assert extended.multipliers.size == 2 * params.N + 2
    assert extended.symplecticity_error < 1e-12
    distance = np.abs(extended.multipliers - 1.0)
    unit = np.argsort(distance)[:2]
    assert distance[unit].max() < 1e-8
    others = np.delete(extended.multipliers, unit)
    assert matched_distance(others, plain.multipliers) < 1e-10
    assert extended.extended_unit_distance < 1e-8
    assert np.all(extended.krein[unit] == 0)
    assert extended.stability == plain.stability
    # with the reversor: half-period extended map continued over the second half
    symmetric = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps, extended=True,
                                 symmetry="in")
    assert matched_distance(symmetric.multipliers, extended.multipliers) < 1e-10
    assert matched_distance(symmetric.mu, floquet_spectrum(params, u0, p0, 0.0, period,
                                                           n_steps=n_steps, symmetry="in").mu
                            ) < 1e-13


# -- half-period reduction ---------------------------------------------------------------
def check_half_period_identity(params, u0, p0, period, n_steps):
    full, _, _ = monodromy(params, u0, p0, 0.0, period, n_steps)
    half, _, _ = monodromy(params, u0, p0, 0.0, period / 2, n_steps // 2)
    n = params.N
    p_matrix = reduced_matrix(half)
    average = 0.5 * (full + symplectic_inverse(full))
    expected = np.block([[p_matrix, np.zeros((n, n))], [np.zeros((n, n)), p_matrix.T]])
    scale = max(1.0, np.abs(full).max())
    assert np.abs(average - expected).max() < 1e-11 * scale
    # P - I = 2 B^T C and lambda + 1/lambda = 2 (1 + mu) for the eigenvalues of M.
    mu = np.linalg.eigvals(mu_matrix(half))
    assert np.abs(p_matrix - np.eye(n) - mu_matrix(half)).max() < 1e-11 * scale
    lam = np.linalg.eigvals(full)
    assert matched_distance(np.repeat(2 * (1 + mu), 2), lam + 1 / lam) < 1e-9
    return mu


def test_half_period_identity_in_phase_breather(breather):
    params, u0, p0, period, n_steps = breather
    mu = check_half_period_identity(params, u0, p0, period, n_steps)
    spectrum = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps, symmetry="in")
    assert matched_distance(spectrum.mu, mu) < 1e-12
    direct = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps)
    assert matched_distance(spectrum.multipliers, direct.multipliers) < 1e-10
    assert spectrum.stability == direct.stability


def test_half_period_identity_in_quadrature_breather():
    """Equal-period breather in quadrature (u(0) = 0), found by Newton on p0."""
    params = LatticeParams(N=8, Omega=WB)
    period, n_steps = 2 * np.pi / WB, 128
    guess = np.zeros(params.N)
    guess[3] = 1.5 * WB
    p0 = quadrature_orbit(params, period, guess, n_steps)
    u0 = np.zeros(params.N)
    mu = check_half_period_identity(params, u0, p0, period, n_steps)
    spectrum = floquet_spectrum(params, u0, p0, 0.0, period, n_steps=n_steps, symmetry="quad")
    assert matched_distance(spectrum.mu, mu) < 1e-12
    assert spectrum.orbit_residual < 1e-12


@pytest.mark.parametrize("h", [0.0, np.pi])
def test_half_period_identity_trivial_orbit_of_modulated_linear_lattice(h):
    params = linear_lattice(N=6, kappa=0.1, delta=0.2, Omega=1.3, h=h)
    zero = np.zeros(params.N)
    check_half_period_identity(params, zero, zero, 2 * 2 * np.pi / params.Omega, 200)
    for symmetry in ("in", "quad"):
        spectrum = floquet_spectrum(params, zero, zero, 0.0, 2 * 2 * np.pi / params.Omega,
                                    n_steps=200, symmetry=symmetry)
        assert spectrum.mu.size == params.N


# -- classification on constructed cases -------------------------------------------------
@pytest.mark.parametrize(("omega", "cycles", "expected"), [
    (2.0, 1, PERIOD_DOUBLING),  # first Mathieu tongue over one modulation period: near -1
    (2.0, 2, REAL),             # the same over two periods: near +1
    (2.6, 1, STABLE),           # outside every tongue of the band [1, 1.183]
])
def test_mathieu_tongue_classification(omega, cycles, expected):
    """Parametric resonance Omega ~ 2 omega0 of the u = 0 state (h = 0, both reversors)."""
    params = linear_lattice(N=4, kappa=0.1, delta=0.1, Omega=omega)
    zero = np.zeros(params.N)
    period = cycles * 2 * np.pi / omega
    for symmetry in (None, "in", "quad"):
        spectrum = floquet_spectrum(params, zero, zero, 0.0, period, n_steps=200 * cycles,
                                    symmetry=symmetry)
        assert spectrum.stability == expected, (symmetry, spectrum.message)
        assert spectrum.stability_direct == expected
    if expected == STABLE:
        assert spectrum.max_abs < 1 + 1e-10
    else:
        # growth rate of the first tongue: sigma = sqrt((delta/4)^2 - (Omega/2 - w0)^2)/w0 -ish
        assert spectrum.max_abs > 1 + 0.01


def test_sum_resonance_gives_oscillatory_instability_of_opposite_krein_modes():
    """Omega = w_0 + w_h couples the phonon q = 0 (negative frequency) to q = h: a complex
    quadruplet; just off the resonance band the same pair stays on the circle."""
    n = 8
    h = 2 * np.pi / n
    kappa = 0.5
    w = np.sqrt(1 + 2 * kappa * (1 - np.cos(np.array([0.0, h]))))
    zero = np.zeros(n)
    params = linear_lattice(N=n, kappa=kappa, delta=0.1, Omega=w.sum(), h=h)
    period = 2 * np.pi / params.Omega
    spectrum = floquet_spectrum(params, zero, zero, 0.0, period, n_steps=200)
    assert spectrum.stability == OSCILLATORY, spectrum.message
    assert spectrum.max_abs > 1.01
    off = floquet_spectrum(params.with_(Omega=w.sum() + 0.2), zero, zero, 0.0,
                           2 * np.pi / (w.sum() + 0.2), n_steps=200)
    assert off.stability == STABLE
    assert set(np.unique(off.krein)) == {-1, 1}


def test_symmetric_verdict_resolves_near_unit_pair(breather):
    """Unstable equal-period in-phase breather: mu > 0 simple, |lambda| - 1 ~ sqrt(2 mu)."""
    params = LatticeParams(N=8, Omega=WB)
    period, n_steps = 2 * np.pi / WB, 128
    guess = np.zeros(params.N)
    guess[3] = single_site_amplitude(params.with_(N=3, kappa=0.0), period)
    u0 = in_phase_orbit(params, period, guess, n_steps)
    spectrum = floquet_spectrum(params, u0, np.zeros(params.N), 0.0, period, n_steps=n_steps,
                                symmetry="in")
    assert spectrum.stability == REAL
    mu_max = spectrum.mu.real.max()
    assert mu_max > 100 * spectrum.mu_tolerance
    lam_max = 1 + mu_max + np.sqrt(mu_max * (2 + mu_max))
    assert abs(spectrum.max_abs - lam_max) < 1e-12
    assert abs(spectrum.max_abs_direct - lam_max) < 1e-8
    assert symplecticity_error(spectrum.monodromy) < 1e-12
