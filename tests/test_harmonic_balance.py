"""Physics and numerics checks of the harmonic-balance (Fourier) Newton solver."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from floquet_breathers.integrators import evolve
from floquet_breathers.model import LatticeParams
from floquet_breathers.model.energy import onsite_potential
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.orbits import fourier_system as fsys
from floquet_breathers.orbits.fourier_basis import FourierBasis, grid_size
from floquet_breathers.orbits.harmonic_balance import (
    HarmonicBalanceError,
    HarmonicBalanceResult,
    solve_harmonic_balance_raw,
)

WB = 0.98


def weak_amplitude(params: LatticeParams, wb: float, static: float = 1.0) -> float:
    """Amplitude of the soft cantilever oscillator at frequency wb, to first order in A^2.

    With the on-site factor ``b = 1 + static * d2`` (``static = cos phi`` for a frozen
    modulation, 0 for a slow one), ``omega^2 = 1 + (b - 1) d1 - (9/8) b A^2 / d0^5`` from
    the quartic term of G (Lindstedt); used only as a seed.
    """
    b = 1 + static * params.d2
    return math.sqrt(8 * params.d0**5 * (1 + (b - 1) * params.d1 - wb**2) / (9 * b))


def st_breather(ratio: tuple[int, int] = (1, 1), N: int = 16, family: str = "in",
                **kw) -> HarmonicBalanceResult:
    """Sievers-Takeno breather at wb = 0.98 from a single-site seed."""
    m_b, m_m = ratio
    params = LatticeParams(N=N, Omega=WB * m_m / m_b)
    period = m_b * 2 * math.pi / WB
    u0 = np.zeros(N)
    p0 = np.zeros(N)
    if family == "in":
        u0[N // 2] = 1.75
    else:
        p0[N // 2] = 1.75
    return solve_harmonic_balance_raw(params, period, family, u0, p0, wb=WB, **kw)


# -- the basis ------------------------------------------------------------------------------
@pytest.mark.parametrize("family", ["in", "quad"])
@pytest.mark.parametrize("oversampling", [3.0, 4.0])
def test_basis_projection_inverts_synthesis_and_products_match_matrices(family, oversampling):
    rng = np.random.default_rng(3)
    basis = FourierBasis.build(family, 9, 2.7, oversampling)
    coeffs = rng.normal(size=(basis.size, 3))
    samples = basis.synthesize(coeffs)
    assert np.allclose(basis.project(samples), coeffs, atol=1e-13)
    assert np.allclose(samples, basis.evaluate(coeffs, basis.times), atol=1e-12)
    # spectral second derivative = -(k w)^2 c
    acc = basis.synthesize_derivative(coeffs, 2)
    k_w = (basis.harmonics * basis.omega)[:, None]
    assert np.allclose(basis.project(acc), -(k_w**2) * coeffs, atol=1e-11)
    # Toeplitz +/- Hankel blocks = P diag(c) S for an even c with content up to 3K
    t = basis.times
    even = np.stack([1.3 + np.cos(3 * basis.omega * t) + 0.4 * np.cos(25 * basis.omega * t),
                     np.exp(np.cos(basis.omega * t))], axis=1)
    synth = basis.synthesize(np.eye(basis.size))
    for n in range(2):
        direct = basis.project(even[:, [n]] * synth)
        assert np.allclose(basis.product_blocks(even)[n], direct, atol=1e-13)


# -- Jacobian against finite differences ----------------------------------------------------
def _central_differences(params, basis, x, eps=1e-6):
    """dR/dc by central differences of the residual, column by column."""
    columns = []
    for j in range(x.size):
        dx = np.zeros_like(x)
        dx[j] = eps
        plus = fsys.residual(params, basis, fsys.as_coefficients(x + dx, basis, params.N))
        minus = fsys.residual(params, basis, fsys.as_coefficients(x - dx, basis, params.N))
        columns.append(fsys.as_vector(plus - minus) / (2 * eps))
    return np.array(columns).T


@pytest.mark.parametrize("family", ["in", "quad"])
def test_analytic_jacobian_matches_central_differences(family):
    params = LatticeParams(N=4, kappa=0.05, Omega=0.45, d2=0.7)
    period = 2 * 2 * math.pi / params.Omega
    basis = FourierBasis.build(family, 10, period)
    rng = np.random.default_rng(7)
    coeffs = rng.normal(scale=0.3, size=(basis.size, params.N)) / (1 + basis.harmonics[:, None])
    coeffs[:, 1] *= 4  # a large-amplitude site: strongly nonlinear stiffness
    jac = fsys.jacobian(params, basis, coeffs, sparse=False)
    x = fsys.as_vector(coeffs)
    fd = _central_differences(params, basis, x)
    rel = np.max(np.abs(jac - fd)) / np.max(np.abs(jac))
    assert rel < 1e-6, rel
    sparse = fsys.jacobian(params, basis, coeffs, sparse=True).toarray()
    assert np.array_equal(sparse, jac)


@pytest.mark.parametrize("boundary", ["periodic", "free", "fixed"])
@pytest.mark.parametrize("bonds", [{"coupling_alpha": 0.3, "coupling_beta": 0.8},
                                   {"coupling_epsilon": 0.4}])
def test_jacobian_of_fpu_and_modulated_bonds_matches_central_differences(bonds, boundary):
    """FPU and stiffness-modulated bonds (time-dependent coupling blocks; h = phi = 0
    keeps the lattice reversible): the analytic Jacobian against central differences of
    the residual, J x against the assembled matrix, and a linear solve."""
    params = LatticeParams(N=5, kappa=0.08, Omega=0.45, d2=0.5, h=0.0, boundary=boundary,
                           **bonds)
    basis = FourierBasis.build("in", 8, 2 * 2 * math.pi / params.Omega)
    rng = np.random.default_rng(3)
    coeffs = rng.normal(scale=0.3, size=(basis.size, params.N)) / (1 + basis.harmonics[:, None])
    coeffs[:, 2] *= 4
    jac = fsys.jacobian(params, basis, coeffs, sparse=False)
    x = fsys.as_vector(coeffs)
    fd = _central_differences(params, basis, x)
    assert np.max(np.abs(jac - fd)) / np.max(np.abs(jac)) < 1e-6
    coupling = fsys.coupling_blocks(params, basis, coeffs)
    blocks = fsys.onsite_blocks(params, basis, coeffs, coupling)
    v = rng.normal(size=x.size)
    assert np.allclose(fsys.apply_jacobian(params, blocks, v, coupling), jac @ v,
                       rtol=1e-12, atol=1e-12)
    for method in ("dense", "block", "sparse"):
        solve = fsys.solve_linear(params, blocks, jac @ v, method, coupling)
        assert np.max(np.abs(solve.x - v)) < 1e-8, method


def test_linear_solvers_agree():
    """Ring block elimination, dense LU and SuperLU give the same Newton step."""
    params = LatticeParams(N=7, kappa=0.02, Omega=0.3)
    basis = FourierBasis.build("in", 12, 2 * math.pi / 0.3)
    rng = np.random.default_rng(2)
    coeffs = rng.normal(scale=0.5, size=(basis.size, params.N))
    blocks = fsys.onsite_blocks(params, basis, coeffs)
    rhs = rng.normal(size=params.N * basis.size)
    dense_jac = fsys.assemble_dense(params, blocks)
    solutions = {}
    for method in fsys.LINEAR_SOLVERS:
        out = fsys.solve_linear(params, blocks, rhs, method)
        assert out.method == method
        assert np.max(np.abs(dense_jac @ out.x - rhs)) < 1e-10 * np.max(np.abs(rhs))
        solutions[method] = out.x
    assert np.allclose(solutions["block"], solutions["sparse"], rtol=1e-10, atol=1e-12)


# -- linear limits --------------------------------------------------------------------------
@pytest.mark.parametrize("kappa, delta", [(0.0, 0.0), (0.1, 0.05)])
@pytest.mark.parametrize("family", ["in", "quad"])
def test_linear_lattice_gives_the_trivial_orbit_in_one_newton_step(kappa, delta, family):
    """Away from resonances the only periodic orbit of a linear lattice is u = 0, and
    Newton with the exact Jacobian reaches it from any seed in one step."""
    params = linear_lattice(N=5, kappa=kappa, delta=delta, Omega=0.3)
    period = 2 * math.pi / params.Omega
    rng = np.random.default_rng(0)
    seed = rng.normal(size=(12, params.N))
    result = solve_harmonic_balance_raw(params, period, family, coefficients=seed,
                                        n_harmonics=11)
    assert result.status.code == "trivial"
    assert result.converged
    assert result.iterations == 1
    assert np.max(np.abs(result.coefficients)) < 1e-13


def test_exact_phonon_resonance_is_reported_as_singular():
    """kappa = 0, linear potential, T = 2 pi: the harmonic k = 1 is at the phonon frequency."""
    params = linear_lattice(N=3, kappa=0.0, delta=0.0, Omega=1.0)
    result = solve_harmonic_balance_raw(params, 2 * math.pi, "in",
                                        coefficients=np.ones((4, 3)), n_harmonics=3)
    assert not result.converged
    assert result.status.code == "singular-jacobian"
    assert any("phonon" in tip for tip in result.status.advice)


# -- single oscillators: independent checks -------------------------------------------------
def quadrature_period(params: LatticeParams, amplitude: float) -> float:
    """2 pi / omega(A) = 4 int_0^A du / sqrt(2 (V(A) - V(u))) for a static on-site V."""
    def v(u: float) -> float:
        state = np.zeros(params.N)
        state[0] = u
        return float(onsite_potential(params, state, 0.0)[0])

    # u = A sin(s) removes the endpoint singularity
    def integrand(s: float) -> float:
        gap = v(amplitude) - v(amplitude * math.sin(s))
        return amplitude * math.cos(s) / math.sqrt(2 * gap)

    value, _ = quad(integrand, 0, math.pi / 2, epsabs=0, epsrel=1e-13, limit=200)
    return 4 * value


@pytest.mark.parametrize("wb", [0.99, 0.95])
def test_free_oscillator_period_matches_the_energy_integral(wb):
    """Omega = 0, kappa = 0: the amplitude found for period T has T(A) = T."""
    params = LatticeParams(N=3, kappa=0.0, Omega=0.0, d2=0.3)
    period = 2 * math.pi / wb
    u0 = np.array([weak_amplitude(params, wb, static=1.0), 0.0, 0.0])
    result = solve_harmonic_balance_raw(params, period, "in", u0, None, n_harmonics="auto",
                                        wb=wb)
    assert result.status.code == "converged", result.status
    amplitude = result.u0[0]
    assert abs(quadrature_period(params, amplitude) - period) < 1e-11 * period
    assert np.max(np.abs(result.u0[1:])) == 0.0


@pytest.mark.parametrize("family", ["in", "quad"])
def test_modulated_single_oscillator_returns_to_its_initial_state(family):
    """N = 3, kappa = 0, weak nonlinearity, small slow modulation: integrating the HB
    initial state over the common period T with the symplectic integrator closes the orbit."""
    wb, m_b = 0.995, 4
    params = LatticeParams(N=3, kappa=0.0, d2=0.05, Omega=wb / m_b)
    period = m_b * 2 * math.pi / wb
    amplitude = weak_amplitude(params, wb, static=0.0)
    u0 = np.array([0.0, amplitude, 0.0])
    p0 = np.array([0.0, wb * amplitude, 0.0])
    result = solve_harmonic_balance_raw(params, period, family, u0, p0, n_harmonics="auto",
                                        wb=wb)
    assert result.status.code == "converged", result.status
    assert result.truncation_estimate < 1e-13
    n_steps = math.ceil(period / 0.01)
    u_end, p_end, _ = evolve(params, result.u0, result.p0, 0.0, period, n_steps)
    assert np.max(np.abs(u_end - result.u0)) < 1e-10
    assert np.max(np.abs(p_end - result.p0)) < 1e-10
    # and along the way the integrated orbit is the Fourier series
    u_mid, p_mid, _ = evolve(params, result.u0, result.p0, 0.0, period / 3, n_steps // 3)
    assert np.max(np.abs(u_mid - result.u_of_t(period / 3))) < 1e-10


# -- truncation: spectral convergence in K --------------------------------------------------
def test_initial_state_converges_spectrally_in_the_number_of_harmonics():
    changes = []
    estimates = []
    for h in (6, 10, 14):
        coarse = st_breather((1, 1), N=12, harmonics_of_wb=h)
        fine = st_breather((1, 1), N=12, n_harmonics=2 * coarse.n_harmonics)
        assert coarse.status.code == "converged" and fine.status.code == "converged"
        changes.append(np.max(np.abs(coarse.u0 - fine.u0)))
        estimates.append(coarse.truncation_estimate)
    # geometric (spectral) decay: each 4 more harmonics of wb gain 1.5 digits or more, at a
    # steady rate (an algebraic decay K^-p would have ratios creeping towards 1)
    gains = [changes[1] / changes[0], changes[2] / changes[1]]
    assert max(gains) < 10**-1.5, changes
    assert 1 / 3 < gains[1] / gains[0] < 3, changes
    # the truncation estimate is of the order of the actual change of u(0)
    for change, estimate in zip(changes, estimates, strict=True):
        assert 1e-2 * estimate < change < 1e3 * estimate, (changes, estimates)


# -- symmetry of the two families, checked by time integration ------------------------------
@pytest.mark.parametrize("family, phi", [("in", 0.0), ("quad", 0.0), ("in", math.pi)])
def test_integrated_orbit_has_the_family_symmetry(family, phi):
    """In phase: u(-t) = u(t), p(-t) = -p(t); in quadrature: u(-t) = -u(t), p(-t) = p(t).

    Checked on the trajectory integrated forwards and backwards from the HB initial state,
    and at t = T/2, where the exact orbit is on the symmetry plane again."""
    m_b, m_m = 2, 1
    params = LatticeParams(N=8, Omega=WB * m_m / m_b, phi=phi)
    period = m_b * 2 * math.pi / WB
    u0 = np.zeros(8)
    p0 = np.zeros(8)
    (u0 if family == "in" else p0)[4] = 1.75
    result = solve_harmonic_balance_raw(params, period, family, u0, p0, n_harmonics="auto",
                                        wb=WB)
    assert result.status.code == "converged", result.status
    sign = 1.0 if family == "in" else -1.0
    assert np.max(np.abs(result.p0 if family == "in" else result.u0)) < 1e-15
    t = 0.37 * period
    steps = math.ceil(t / 0.01)
    u_f, p_f, _ = evolve(params, result.u0, result.p0, 0.0, t, steps)
    u_b, p_b, _ = evolve(params, result.u0, result.p0, 0.0, -t, steps)
    assert np.max(np.abs(u_b - sign * u_f)) < 1e-10
    assert np.max(np.abs(p_b + sign * p_f)) < 1e-10
    u_h, p_h, _ = evolve(params, result.u0, result.p0, 0.0, period / 2, 2 * steps)
    on_plane = p_h if family == "in" else u_h
    assert np.max(np.abs(on_plane)) < 1e-10


# -- performance-relevant default and result object -----------------------------------------
def test_sievers_takeno_ratio_10_converges_with_the_default_harmonics(tmp_path):
    result = st_breather((10, 1), N=16)
    assert result.status.code == "converged", result.status
    assert result.n_harmonics == 15 * 10 + 2
    assert result.residual <= 1e-13
    assert result.iterations <= 8
    # the breather is localized: the tails are much smaller than the centre
    assert abs(result.u0[8]) > 1.0 > 100 * abs(result.u0[0])
    path = result.save(tmp_path / "hb.h5")
    loaded = HarmonicBalanceResult.load(path)
    assert np.array_equal(loaded.coefficients, result.coefficients)
    assert loaded.status == result.status
    assert loaded.params == result.params
    times = np.linspace(0, result.period, 7)
    assert np.array_equal(loaded.u_of_t(times), result.u_of_t(times))
    assert result.metadata["m_b"] == 10 and result.metadata["m_m"] == 1


def test_not_converged_status_says_what_to_try():
    result = st_breather((1, 1), N=8, max_iter=1)
    assert not result.converged
    assert result.status.code == "max-iterations"
    assert result.iterations == 1 and len(result.residual_history) == 2
    assert any("seed" in tip for tip in result.status.advice)
    floor = st_breather((1, 1), N=8, tol=1e-30)
    assert floor.status.code == "stalled"
    assert floor.residual < 1e-15
    assert "round-off" in " ".join(floor.status.advice)


# -- input errors ---------------------------------------------------------------------------
def test_inputs_the_method_cannot_treat_raise_clear_errors():
    params = LatticeParams(N=5, Omega=0.5)
    period = 2 * math.pi / 0.5
    u0 = np.full(5, 0.1)
    with pytest.raises(HarmonicBalanceError, match="h = 0"):
        solve_harmonic_balance_raw(params.with_(h=0.5), period, "in", u0)
    with pytest.raises(HarmonicBalanceError, match="phi"):
        solve_harmonic_balance_raw(params.with_(phi=0.3), period, "in", u0)
    with pytest.raises(HarmonicBalanceError, match="modulation periods"):
        solve_harmonic_balance_raw(params, 1.5 * period, "in", u0)
    with pytest.raises(ValueError, match="family"):
        solve_harmonic_balance_raw(params, period, "sideways", u0)
    with pytest.raises(HarmonicBalanceError, match="N = 5"):
        solve_harmonic_balance_raw(params, period, "in", np.ones(4))
    with pytest.raises(HarmonicBalanceError, match="n_harmonics"):
        solve_harmonic_balance_raw(params, period, "in", u0, n_harmonics=0)
    with pytest.raises(HarmonicBalanceError, match="GB"):
        solve_harmonic_balance_raw(params, period, "in", u0, n_harmonics=4000)
    assert grid_size(10) >= 44


def test_fourier_options_are_the_loose_keywords():
    """``options=FourierOptions(...)`` and the older keywords of the same names solve the
    same orbit; bad options are refused before any computing."""
    from dataclasses import replace

    from floquet_breathers.orbits import FourierOptions

    options = FourierOptions(n_harmonics=20, max_iter=2, linear_solver="sparse")
    by_options = st_breather((1, 1), N=8, options=options)
    by_keywords = st_breather((1, 1), N=8, n_harmonics=20, max_iter=2, linear_solver="sparse")
    np.testing.assert_array_equal(by_options.coefficients, by_keywords.coefficients)
    assert by_options.iterations == by_keywords.iterations <= 2
    assert by_options.metadata["linear_solver"] == "sparse"
    # a keyword replaces the field of the options object
    more = st_breather((1, 1), N=8, options=options, max_iter=30)
    assert more.converged and more.iterations > by_options.iterations
    np.testing.assert_array_equal(
        more.coefficients, st_breather((1, 1), N=8, options=replace(options, max_iter=30))
        .coefficients)
    with pytest.raises(HarmonicBalanceError, match="unknown keyword"):
        st_breather((1, 1), N=8, max_iterations=3)
    with pytest.raises(HarmonicBalanceError, match="linear_solver"):
        FourierOptions(linear_solver="cholesky")
    with pytest.raises(HarmonicBalanceError, match="tol > 0"):
        FourierOptions(tol=0.0)
