"""Any Klein-Gordon lattice: on-site potentials, bond terms and ends against closed forms.

Each test can fail when the physics of a model is wrong: isolated-oscillator periods
against elliptic integrals, normal modes of free and clamped chains, K = H + E
conservation (the kernels against the numpy Hamiltonian and dH/dt), tangent maps against
finite differences, breathers by two independent solvers, and clear refusals.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import ellipk

from floquet_breathers.integrators import evolve, integrate, monodromy, symplecticity_error
from floquet_breathers.integrators.lattice_model import (
    sampled_hamiltonian,
    sampled_local_energies,
)
from floquet_breathers.model import LatticeParams, ParameterError, force
from floquet_breathers.model.energy import hamiltonian, local_energies, static_potential
from floquet_breathers.model.potentials import PotentialError, UserPotential
from floquet_breathers.orbits import BreatherProblem, ProblemError, find_breather
from floquet_breathers.orbits.oscillator import amplitude_for_frequency, oscillator_frequency
from floquet_breathers.spectral.normal_modes import chain_frequencies, normal_modes
from floquet_breathers.spectral.xtdft import band_agreement
from floquet_breathers.stability import floquet_spectrum
from floquet_breathers.thermal.dispersion import dispersion_experiment
from floquet_breathers.thermal.run import ThermalSetup

MODELS = {
    "cantilever": {},
    "phi4-soft": {"potential": "phi4(beta=-0.1)", "delta": 0.05},
    "phi4-hard": {"potential": "phi4(beta=0.3)", "delta": 0.05, "modulation": "harmonic"},
    "morse": {"potential": "morse(D=0.5, b=1)", "delta": 0.04},
    "sine-gordon": {"potential": "sine-gordon", "delta": 0.05},
    "poly": {"potential": "poly(c2=1, c3=-0.3, c4=0.2)", "delta": 0.03},
}
COUPLINGS = {
    "harmonic": {},
    "stiffness-modulated": {"coupling_epsilon": 0.3},
    "fpu": {"coupling_alpha": 0.2, "coupling_beta": 0.5},
}


# -- the isolated oscillator ----------------------------------------------------------------
def pendulum_frequency(amplitude: float) -> float:
    """omega = 2 pi / (4 K(m)), m = sin^2(A/2), for u'' = -sin u."""
    return 2 * math.pi / (4 * ellipk(math.sin(amplitude / 2) ** 2))


def duffing_frequency(amplitude: float, beta: float) -> float:
    """Hard Duffing u'' + u + beta u^3 = 0: T = 4 K(m) / sqrt(1 + beta A^2),
    m = beta A^2 / (2 (1 + beta A^2))."""
    s = 1 + beta * amplitude**2
    return 2 * math.pi * math.sqrt(s) / (4 * ellipk(beta * amplitude**2 / (2 * s)))


@pytest.mark.parametrize("amplitude", [0.2, 1.0, 2.5])
def test_pendulum_frequency_is_the_elliptic_integral(amplitude):
    params = LatticeParams(potential="sine-gordon", kappa=0.0)
    assert oscillator_frequency(params, amplitude) == pytest.approx(
        pendulum_frequency(amplitude), rel=1e-10)


@pytest.mark.parametrize("amplitude", [0.5, 2.0])
def test_hard_duffing_frequency_is_the_elliptic_integral(amplitude):
    params = LatticeParams(potential="phi4(beta=0.5)", kappa=0.0)
    assert oscillator_frequency(params, amplitude) == pytest.approx(
        duffing_frequency(amplitude, 0.5), rel=1e-10)


@pytest.mark.parametrize("turning", [1, -1])
@pytest.mark.parametrize("amplitude", [0.2, 0.45])
def test_morse_frequency_on_both_sides(amplitude, turning):
    """omega(E) = omega0 sqrt(1 - E/D) with omega0 = sqrt(2 D) b, from either turning point."""
    D, b = 0.5, 1.3
    params = LatticeParams(potential=f"morse(D={D}, b={b})", kappa=0.0)
    energy = float(static_potential(params, np.array(turning * amplitude)))
    expected = math.sqrt(2 * D) * b * math.sqrt(1 - energy / D)
    assert oscillator_frequency(params, amplitude, turning) == pytest.approx(expected, rel=1e-10)


@pytest.mark.parametrize(("spec", "wb", "closed_form"), [
    ("sine-gordon", 0.9, pendulum_frequency),
    ("phi4(beta=0.5)", 1.15, lambda a: duffing_frequency(a, 0.5)),
])
def test_breather_at_zero_coupling_has_the_closed_form_amplitude(spec, wb, closed_form):
    problem = BreatherProblem.create(wb, "1", potential=spec, kappa=0.0, N=8)
    breather = find_breather(problem)
    assert breather.converged
    expected = brentq(lambda a: closed_form(a) - wb, 1e-3, 3.0, xtol=1e-15)
    assert breather.u0[problem.center_site] == pytest.approx(expected, rel=1e-10)
    assert np.max(np.abs(np.delete(breather.u0, problem.center_site))) == 0.0


def test_morse_breather_starts_at_the_chosen_turning_point():
    wb = 0.85
    for turning in (1, -1):
        problem = BreatherProblem.create(wb, "1", potential="morse(D=0.5, b=1)", kappa=0.0, N=8,
                                         turning=turning)
        breather = find_breather(problem)
        centre = breather.u0[problem.center_site]
        assert np.sign(centre) == turning
        amp = amplitude_for_frequency(problem.params, wb, turning)
        assert abs(centre) == pytest.approx(amp, rel=1e-9)


# -- linear chains with ends ----------------------------------------------------------------
@pytest.mark.parametrize("boundary", ["free", "fixed"])
@pytest.mark.parametrize("k", [1, 4])
def test_normal_modes_of_free_and_clamped_chains_return_after_one_period(boundary, k):
    n_sites, kappa = 12, 0.3
    n = np.arange(n_sites)
    if boundary == "free":
        shape = np.cos(k * math.pi * (n + 0.5) / n_sites)
        omega = math.sqrt(1 + 4 * kappa * math.sin(k * math.pi / (2 * n_sites)) ** 2)
    else:
        shape = np.sin(k * math.pi * (n + 1) / (n_sites + 1))
        omega = math.sqrt(1 + 4 * kappa * math.sin(k * math.pi / (2 * (n_sites + 1))) ** 2)
    params = LatticeParams(N=n_sites, kappa=kappa, potential="linear", delta=0.0,
                           boundary=boundary)
    u, p, _ = evolve(params, shape, np.zeros(n_sites), 0.0, 2 * math.pi / omega, 400)
    assert np.max(np.abs(u - shape)) < 1e-10
    assert np.max(np.abs(p)) < 1e-10


# -- the kernels against the numpy model ---------------------------------------------------
@pytest.mark.parametrize("boundary", ["periodic", "free", "fixed"])
@pytest.mark.parametrize("coupling", list(COUPLINGS))
@pytest.mark.parametrize("model", list(MODELS))
def test_k_is_conserved_and_tangent_is_the_exact_jacobian(model, coupling, boundary):
    """K = H + E (compiled H, equal to the numpy one: next test; kernel E) conserved to the
    scheme's accuracy; the extended tangent map matches central differences of the flow
    and is symplectic."""
    params = LatticeParams(N=7, kappa=0.2, Omega=0.7, h=0.9, boundary=boundary,
                           **MODELS[model], **COUPLINGS[coupling])
    rng = np.random.default_rng(7)
    u0, p0 = rng.uniform(-0.4, 0.4, 7), rng.uniform(-0.4, 0.4, 7)
    run = integrate(params, u0, p0, 20.0, 0.05)
    assert run.max_relative_k_error < 1e-12
    matrix, _, _ = monodromy(params, u0, p0, 0.0, 3.0, 60, extended=True)
    assert symplecticity_error(matrix) < 1e-12

    def flow(x):
        u, p, e = evolve(params, x[:7], x[8:15], x[7], 3.0, 60)
        return np.concatenate([u, [x[7] + 3.0], p, [x[15] + e]])

    x0 = np.concatenate([u0, [0.0], p0, [0.0]])
    step = 1e-6
    columns = [(flow(x0 + d) - flow(x0 - d)) / (2 * step) for d in step * np.eye(16)]
    assert np.max(np.abs(np.array(columns).T - matrix)) < 1e-7


@pytest.mark.parametrize("boundary", ["periodic", "free", "fixed"])
@pytest.mark.parametrize("coupling", list(COUPLINGS))
@pytest.mark.parametrize("model", [*MODELS, "user"])
def test_compiled_energies_equal_the_numpy_energies(model, coupling, boundary,
                                                   pendulum_pointers):
    """The compiled local energies and H of sampled states (what runs report and save)
    against the numpy formulas of ``model.energy``, at several times (the modulation).
    The specialized user potential's energies: the slow dynamics test below."""
    fields = ({"potential": pendulum_pointers, "delta": 0.05} if model == "user"
              else MODELS[model])
    params = LatticeParams(N=9, kappa=0.2, Omega=0.7, h=0.9, boundary=boundary, **fields,
                           **COUPLINGS[coupling])
    rng = np.random.default_rng(11)
    u, p = rng.uniform(-0.6, 0.6, (5, 9)), rng.uniform(-0.6, 0.6, (5, 9))
    times = np.array([0.0, 0.3, 1.7, 4.0, 9.1])
    e, h = sampled_local_energies(params, times, u, p)
    assert np.max(np.abs(e - local_energies(params, u, p, times))) < 1e-14
    assert np.max(np.abs(h - hamiltonian(params, u, p, times))) < 1e-13
    assert np.array_equal(sampled_hamiltonian(params, times, u, p), h)
    h_one = sampled_hamiltonian(params, times[2], u[2], p[2])
    assert h_one.shape == () and h_one == h[2]


@pytest.mark.parametrize("boundary", ["periodic", "free", "fixed"])
@pytest.mark.parametrize("model", ["morse", "sine-gordon"])
def test_trajectory_agrees_with_solve_ivp_on_the_numpy_force(model, boundary):
    params = LatticeParams(N=6, kappa=0.15, Omega=0.5, h=0.4, boundary=boundary,
                           coupling_epsilon=0.2, coupling_beta=0.3, **MODELS[model])
    rng = np.random.default_rng(3)
    u0, p0 = rng.uniform(-0.5, 0.5, 6), np.zeros(6)

    def rhs(t, y):
        return np.concatenate([y[6:], force(params, y[:6], t)])

    ref = solve_ivp(rhs, (0.0, 15.0), np.concatenate([u0, p0]), method="DOP853", rtol=1e-12,
                    atol=1e-13)
    u, p, _ = evolve(params, u0, p0, 0.0, 15.0, 600)
    assert np.max(np.abs(np.concatenate([u, p]) - ref.y[:, -1])) < 1e-9


def test_fitted_order_holds_for_other_models():
    params = LatticeParams(N=6, kappa=0.2, Omega=0.6, h=0.5, coupling_epsilon=0.2,
                           boundary="fixed", **MODELS["morse"])
    u0 = np.linspace(-0.4, 0.5, 6)
    p0 = np.zeros(6)
    ref, _, _ = evolve(params, u0, p0, 0.0, 10.0, 4000, "srkn14a")
    for scheme, order in (("leapfrog", 2), ("forest-ruth", 4), ("srkn14a", 6)):
        errors = [np.max(np.abs(evolve(params, u0, p0, 0.0, 10.0, n, scheme)[0] - ref))
                  for n in (50, 100)]
        assert math.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.35)


# -- user potentials (the session's pendulum: tests/conftest.py) ------------------------------
# specialized: the kernels are compiled for these very functions (kernels.UNCACHED, half a
# minute and more); as pointers the disk-cached kernels run them
@pytest.mark.parametrize("potential", ["pendulum_pointers",
                                       pytest.param("pendulum", marks=pytest.mark.slow)])
def test_user_potential_gives_the_same_dynamics_as_the_built_in_one(potential, request):
    user = request.getfixturevalue(potential)
    assert user.is_even
    built_in = LatticeParams(N=8, kappa=0.1, Omega=0.3, h=0.5, potential="sine-gordon",
                             delta=0.05)
    mine = built_in.with_(potential=user)
    u0 = np.linspace(-1.0, 1.2, 8)
    a = integrate(built_in, u0, np.zeros(8), 30.0, 0.05)
    b = integrate(mine, u0, np.zeros(8), 30.0, 0.05)
    assert np.max(np.abs(a.u - b.u)) < 1e-13
    assert np.max(np.abs(a.hamiltonian - b.hamiltonian)) < 1e-13
    assert mine.to_dict()["potential"] == "user:pendulum"
    with pytest.raises(ParameterError, match="user potential 'pendulum'"):
        LatticeParams.from_dict(mine.to_dict())
    assert LatticeParams.from_dict(mine.to_dict(), potential=user).potential is user


def test_user_potential_with_a_wrong_derivative_is_refused():
    with pytest.raises(PotentialError, match="dV is not the derivative of V"):
        UserPotential(lambda u: 1.0 - math.cos(u), lambda u: 2.0 * math.sin(u),
                      lambda u: 2.0 * math.cos(u))
    with pytest.raises(PotentialError, match="d2V is not the derivative of dV"):
        UserPotential(lambda u: 1.0 - math.cos(u), lambda u: math.sin(u), lambda u: 1.0)
    with pytest.raises(PotentialError, match="cannot be compiled by numba"):
        UserPotential(lambda u: np.linalg.eig(u), lambda u: u, lambda u: 1.0)
    with pytest.raises(PotentialError, match="u = 0 must be a minimum"):
        UserPotential(lambda u: u + u * u, lambda u: 1.0 + 2 * u, lambda u: 2.0)


# -- breathers of other potentials ---------------------------------------------------------
@pytest.mark.parametrize(("model", "wb"), [("phi4-soft", 0.9), ("phi4-hard", 1.2),
                                           ("sine-gordon", 0.9), ("morse", 0.9)])
def test_breathers_by_shooting_and_fourier_agree(model, wb):
    fields = dict(MODELS[model], delta=0.0)
    fields.pop("modulation", None)
    problem = BreatherProblem.create(wb, "2", N=14, kappa=0.01, **fields)
    shot = find_breather(problem)
    assert shot.converged, shot.status
    if not problem.params.has_odd_force:  # Morse: shooting only (no quadrature check)
        assert shot.periodicity_error < 1e-10
        return
    fourier = find_breather(problem, method="fourier", n_harmonics="auto")
    assert fourier.converged, fourier.status
    assert np.max(np.abs(shot.u0 - fourier.u0)) < 1e-9


@pytest.mark.parametrize("bonds", [{"coupling_beta": 0.5}, {"coupling_alpha": 0.1,
                                                            "coupling_beta": 0.3},
                                   {"coupling_epsilon": 0.3, "h": 0.0}])
def test_breathers_of_fpu_and_modulated_bonds_by_shooting_and_fourier_agree(bonds):
    """The Fourier solver with time-dependent coupling blocks (FPU bonds; bonds modulated
    in time, h = 0, with the on-site modulation) finds a time-periodic orbit: the
    integrator run from its initial state over one period returns to it."""
    problem = BreatherProblem.create(0.97, "2", N=12, kappa=0.05, **bonds)
    fourier = find_breather(problem, method="fourier", n_harmonics="auto")
    assert fourier.converged, fourier.status
    period = problem.period
    u, p, _ = evolve(problem.params, fourier.u0, fourier.p0, 0.0, period, 4000)
    assert np.max(np.abs(np.concatenate([u - fourier.u0, p - fourier.p0]))) < 1e-9
    assert np.max(np.abs(fourier.u0)) > 0.3  # a breather, not the rest state


def test_hard_breathers_lie_above_the_band_with_staggered_tails():
    problem = BreatherProblem.create(1.2, "1", N=14, kappa=0.02, potential="phi4(beta=0.3)",
                                     delta=0.0)
    breather = find_breather(problem)
    assert breather.converged
    centre = problem.center_site
    tail = breather.u0[centre + 1:centre + 4]
    assert np.all(tail[:-1] * tail[1:] < 0)  # neighbours alternate: out-of-phase tails
    with pytest.raises(Exception, match="above the phonon band"):
        find_breather(BreatherProblem.create(0.9, "1", potential="phi4(beta=0.3)", delta=0.0))


def test_small_amplitude_spectrum_approaches_the_phonon_multipliers():
    """A weak sine-Gordon breather near the band edge: its phonon multipliers approach
    exp(-+i omega_q T) of the linear chain."""
    kappa, n_sites, wb = 0.01, 12, 0.995
    problem = BreatherProblem.create(wb, "1", N=n_sites, kappa=kappa, potential="sine-gordon",
                                     delta=0.0)
    breather = find_breather(problem)
    assert breather.converged
    spec = floquet_spectrum(problem.params, breather.u0, breather.p0, 0.0, problem.period,
                            breather.n_steps)
    q = 2 * math.pi * np.arange(n_sites) / n_sites
    phonons = np.exp(-1j * np.sqrt(1 + 2 * kappa * (1 - np.cos(q))) * problem.period)
    phonons = np.concatenate([phonons, phonons.conj()])
    distance = np.min(np.abs(spec.multipliers[:, None] - phonons[None, :]), axis=1)
    # all but the breather's own pair and its internal mode sit near a phonon multiplier
    assert np.sort(distance)[-4] < 0.05


# -- clear errors ---------------------------------------------------------------------------
def test_quadrature_family_of_a_non_even_potential_is_refused():
    with pytest.raises(ProblemError, match="not even in u"):
        BreatherProblem.create(0.9, "1", family="quad", potential="morse(D=0.5, b=1)")
    with pytest.raises(ProblemError, match="cubic bond term"):
        BreatherProblem.create(0.9, "1", family="quad", coupling_alpha=0.1)


@pytest.mark.parametrize(("fields", "message"), [
    ({"potential": "lennard-jones"}, "unknown potential 'lennard-jones'"),
    ({"potential": "phi4(beta=x)"}, "is not a number"),
    ({"potential": "morse", "omega0": 2.0}, "sets its own linear frequency"),
    ({"potential": "phi4(beta=-0.1)", "delta": 1.5}, "must be < omega_lin"),
    ({"potential": "linear", "modulation": "magnetic"}, "cantilever's"),
])
def test_bad_models_are_refused_with_the_fix(fields, message):
    with pytest.raises(ParameterError, match=message):
        LatticeParams(**fields)


# -- linear theory for general lattices ----------------------------------------------------
@pytest.mark.parametrize("boundary", ["periodic", "free", "fixed"])
def test_dynamical_matrix_reproduces_the_closed_form_chain_modes(boundary):
    params = LatticeParams(N=11, kappa=0.3, potential="phi4(beta=-0.1)", boundary=boundary)
    modes = normal_modes(params)
    assert np.allclose(modes.frequencies, chain_frequencies(11, 0.3, 1.0, boundary), atol=1e-13)


def test_normal_mode_of_a_static_stiffness_modulated_chain_returns_after_its_period():
    """The dynamical matrix (numpy) and the kernels (numba) describe the same chain."""
    params = LatticeParams(N=10, kappa=0.4, potential="linear", delta=0.1, h=0.7, phi=0.3,
                           coupling_epsilon=0.5, boundary="fixed")
    modes = normal_modes(params)
    for k in (0, 6):
        shape = modes.shapes[:, k]
        period = 2 * math.pi / modes.frequencies[k]
        u, p, _ = evolve(params, shape, np.zeros(10), 0.0, period, 500)
        assert np.max(np.abs(u - shape)) < 1e-10 and np.max(np.abs(p)) < 1e-10


def test_xtdft_ridges_of_a_stiffness_modulated_chain_lie_on_the_exact_bands():
    """A thermalized linear ring with modulated bonds only: its XTDFT weight sits on the
    exact Floquet-Bloch bands (Hill with epsilon) far more than on curves shifted by
    half a replica spacing."""
    params = LatticeParams(N=48, kappa=0.4, potential="linear", delta=0.0,
                           coupling_epsilon=0.5, Omega=0.5, h=2 * math.pi * 6 / 48)
    experiment = dispersion_experiment(params, ThermalSetup(t_therm=200.0, t_record=800.0,
                                                            sample_dt=0.5), theory="exact",
                                       orders=(-1, 0, 1))
    shifted = band_agreement(experiment.map, experiment.bands + 0.5 * params.Omega,
                             w_range=experiment.w_range)
    assert experiment.agreement.fraction > 0.8
    assert experiment.agreement.fraction > 3 * shifted.fraction
    # the first-order replicas miss the weight the bonds' modulation moves between bands
    first = dispersion_experiment(params, run=experiment.run, theory="first-order",
                                  orders=(-1, 0, 1))
    assert experiment.agreement.fraction > first.agreement.fraction + 0.1


def test_kernel_sincos_matches_the_math_library_to_an_ulp():
    """The sine-Gordon kernel's own sin/cos (range reduction + minimax polynomials)."""
    from floquet_breathers.integrators.kernels import sincos

    @njit
    def worst(x):
        err = 0.0
        for i in range(x.size):
            s, c = sincos(x[i])
            err = max(err, abs(s - math.sin(x[i])), abs(c - math.cos(x[i])))
        return err

    rng = np.random.default_rng(5)
    assert worst(rng.uniform(-4.0, 4.0, 200_000)) <= 2.3e-16
    assert worst(rng.uniform(-1e4, 1e4, 200_000)) <= 4.5e-16
    assert worst(np.array([1e6, -3e7, np.pi / 4, -np.pi / 2])) <= 2.3e-16
