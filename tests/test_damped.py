"""The damped, driven lattice in the model and integrator layers.

``u'' + gamma u' = F(u, t) + A_n cos(omega_d t + psi_n)``: the parameter fields, the
splitting kernels (order, conformal symplecticity, the energy balance), closed forms of
the damped linear oscillator and chain, and ``gamma = 0, A = 0`` as the Hamiltonian
lattice bit for bit.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from floquet_breathers.integrators import api
from floquet_breathers.integrators.schemes import SCHEMES
from floquet_breathers.model import energy
from floquet_breathers.model.params import LatticeParams, ParameterError

GAMMA = 0.07


def damped_lattice(**changes) -> LatticeParams:
    """A small nonlinear, modulated, damped and driven lattice."""
    fields = dict(N=6, kappa=0.05, Omega=0.37, h=0.9, damping=GAMMA, drive_amplitude=0.02,
                  drive_frequency=0.83, drive_phase=0.4, drive_profile="staggered")
    fields.update(changes)
    return LatticeParams(**fields)


def initial(n: int, seed: int = 3) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-0.6, 0.6, n), rng.uniform(-0.2, 0.2, n)


# -- parameters -------------------------------------------------------------------------------
def test_fields_give_gamma_and_drive_profiles():
    q = LatticeParams(N=5, potential="phi4(beta=-0.1)", quality_factor=40.0)
    assert np.allclose(q.gamma, q.linear_frequency / 40.0) and q.is_damped
    staggered = damped_lattice(N=4)
    assert np.allclose(np.cos(staggered.drive_site_phases - 0.4), [1, -1, 1, -1])
    site = damped_lattice(drive_profile="site:2")
    assert np.flatnonzero(site.drive_amplitudes).tolist() == [2]
    custom = damped_lattice(N=3, drive_profile="custom", drive_weights=(1.0, 0.5, 0.0),
                            drive_phases=(0.0, 1.0, 2.0))
    assert np.allclose(custom.drive_amplitudes, [0.02, 0.01, 0.0])
    assert np.allclose(custom.drive_site_phases, [0.4, 1.4, 2.4])
    assert not LatticeParams(N=4, drive_frequency=2.0).is_driven


@pytest.mark.parametrize("changes, words", [
    (dict(damping=-0.1), "damping must be >= 0"),
    (dict(damping=(0.1, -0.1, 0, 0, 0, 0)), "damping must be >= 0 at every site"),
    (dict(damping=(0.1, 0.2)), "one value per site"),
    (dict(damping=math.nan), "damping must be finite"),
    (dict(drive_frequency=0.0), "drive_frequency must be > 0"),
    (dict(drive_amplitude=math.inf), "drive_amplitude must be finite"),
    (dict(drive_profile="site:6"), "site 0..5"),
    (dict(drive_profile="site:x"), "integer site index"),
    (dict(drive_profile="ring"), "drive_profile must be one of"),
    (dict(quality_factor=10.0), "not both"),
    (dict(damping=0.0, quality_factor=-1.0), "Q must be > 0"),
])
def test_bad_damping_and_drive_are_refused_naming_the_field(changes, words):
    with pytest.raises(ParameterError, match=words):
        damped_lattice(**changes)


def test_to_dict_round_trip_and_files_before_load():
    for params in (damped_lattice(), damped_lattice(damping=(0.0, 0.1, 0.2, 0.0, 0.1, 0.3)),
                   damped_lattice(damping=0.0, quality_factor=25.0),
                   damped_lattice(drive_profile="custom", drive_weights=(1, 2, 3, 4, 5, 6))):
        data = params.to_dict()
        assert LatticeParams.from_dict(data) == params
        # stored as plain lists (JSON) and read back as arrays (HDF5 attributes)
        data = {k: (np.asarray(v) if isinstance(v, list) else v) for k, v in data.items()}
        assert LatticeParams.from_dict(data) == params
    old = {k: v for k, v in LatticeParams(N=7).to_dict().items()
           if not (k.startswith("drive_") or k in ("damping", "quality_factor"))}
    loaded = LatticeParams.from_dict(old)
    assert loaded == LatticeParams(N=7) and loaded.is_hamiltonian


def test_result_file_records_damping_and_drive(tmp_path):
    from floquet_breathers.io.hdf5 import read_result, write_result

    params = damped_lattice(damping=(0.0, 0.1, 0.2, 0.0, 0.1, 0.3), drive_profile="site:1")
    write_result(tmp_path / "x.h5", "test", arrays={"u": np.zeros(3)},
                 parameters=params.to_dict())
    _, stored, _ = read_result(tmp_path / "x.h5")
    assert LatticeParams.from_dict(stored) == params


# -- gamma = 0, A = 0 is the Hamiltonian lattice, bit for bit ---------------------------------
@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_zero_damping_and_drive_are_the_hamiltonian_kernels_bit_for_bit(scheme):
    base = dict(N=6, kappa=0.05, Omega=0.37, h=0.9, coupling_epsilon=0.1)
    plain = LatticeParams(**base)
    zeros = (LatticeParams(**base, damping=0.0, drive_amplitude=0.0, drive_frequency=0.8),
             LatticeParams(**base, damping=(0.0,) * 6, drive_profile="site:3"))
    u0, p0 = initial(6)
    reference = [api.evolve(plain, u0, p0, 0.2, 3.0, 60, scheme=scheme),
                 api.propagate_tangent(plain, u0, p0, 0.2, 3.0, 60, extended=True,
                                       scheme=scheme)[3],
                 api.integrate(plain, u0, p0, 3.0, 0.05, scheme=scheme).conserved]
    for params in zeros:
        assert params.is_hamiltonian
        u, p, e = api.evolve(params, u0, p0, 0.2, 3.0, 60, scheme=scheme)
        assert u.tobytes() == reference[0][0].tobytes()
        assert p.tobytes() == reference[0][1].tobytes() and e == reference[0][2]
        tangent = api.propagate_tangent(params, u0, p0, 0.2, 3.0, 60, extended=True,
                                        scheme=scheme)[3]
        assert tangent.tobytes() == reference[1].tobytes()
        run = api.integrate(params, u0, p0, 3.0, 0.05, scheme=scheme)
        assert run.conserved.tobytes() == reference[2].tobytes()
    # and a small damping is not the Hamiltonian path (the comparison can fail)
    tiny = api.evolve(LatticeParams(**base, damping=1e-3), u0, p0, 0.2, 3.0, 60,
                      scheme=scheme)
    assert tiny[1].tobytes() != reference[0][1].tobytes()


# -- order, tangent, conformal symplecticity --------------------------------------------------
def reference_flow(params: LatticeParams, u0, p0, t0: float, duration: float) -> np.ndarray:
    """The end state by scipy's DOP853 at rtol 1e-12 (an independent integrator)."""
    n = params.N

    def rhs(t, y):
        return np.concatenate([y[n:], energy.acceleration(params, y[:n], y[n:], t)])

    sol = solve_ivp(rhs, (t0, t0 + duration), np.concatenate([u0, p0]), method="DOP853",
                    rtol=1e-12, atol=1e-13)
    assert sol.success
    return sol.y[:, -1]


@pytest.mark.parametrize("scheme, steps", [("leapfrog", (40, 80, 160)),
                                           ("forest-ruth", (20, 40, 80)),
                                           ("srkn6b", (10, 20, 40)),
                                           ("srkn14a", (5, 10, 20))])
def test_every_scheme_keeps_its_order_with_damping_and_drive(scheme, steps):
    params = damped_lattice(damping=0.3, drive_amplitude=0.2)
    u0, p0 = initial(params.N)
    duration = 4.0
    exact = reference_flow(params, u0, p0, 0.1, duration)
    errors = []
    for n_steps in steps:
        u, p, _ = api.evolve(params, u0, p0, 0.1, duration, n_steps, scheme=scheme)
        errors.append(np.max(np.abs(np.concatenate([u, p]) - exact)))
    fitted = np.polyfit(np.log(duration / np.array(steps)), np.log(errors), 1)[0]
    assert fitted == pytest.approx(SCHEMES[scheme].order, abs=0.35), errors


def test_tangent_map_is_conformally_symplectic_and_matches_finite_differences():
    params = damped_lattice()
    u0, p0 = initial(params.N)
    duration, n_steps = 6.0, 200
    matrix, _, _ = api.monodromy(params, u0, p0, 0.3, duration, n_steps)
    j = api.symplectic_form(2 * params.N)
    shrink = math.exp(-GAMMA * duration)
    assert np.max(np.abs(matrix.T @ j @ matrix - shrink * j)) < 1e-12
    assert np.linalg.det(matrix) == pytest.approx(shrink ** params.N, rel=1e-10)
    # pairing of the multipliers: lambda lambda' = exp(-gamma T)
    moduli = np.sort(np.abs(np.linalg.eigvals(matrix)))
    assert np.allclose(moduli * moduli[::-1], shrink, rtol=1e-8)
    step = 1e-6
    columns = []
    for k in range(2 * params.N):
        delta = np.zeros(2 * params.N)
        delta[k] = step
        ends = []
        for sign in (1, -1):
            y = np.concatenate([u0, p0]) + sign * delta
            u, p, _ = api.evolve(params, y[:params.N], y[params.N:], 0.3, duration, n_steps)
            ends.append(np.concatenate([u, p]))
        columns.append((ends[0] - ends[1]) / (2 * step))
    assert np.max(np.abs(np.array(columns).T - matrix)) < 1e-7


def test_extended_tangent_matches_finite_differences_in_t_and_e():
    params = damped_lattice()
    u0, p0 = initial(params.N)
    n = params.N
    t0, duration, n_steps = 0.3, 3.0, 100
    matrix, _, _ = api.monodromy(params, u0, p0, t0, duration, n_steps, extended=True)
    step = 1e-6
    ends = []
    for sign in (1, -1):  # vary the start time: the numerical map's t column
        u, p, e = api.evolve(params, u0, p0, t0 + sign * step, duration, n_steps)
        ends.append(np.concatenate([u, [t0 + sign * step + duration], p, [e]]))
    column = (ends[0] - ends[1]) / (2 * step)
    assert np.max(np.abs(column - matrix[:, n])) < 1e-7
    rows = []
    for k in range(n):  # the E row against a varied p_k
        energies = []
        for sign in (1, -1):
            p = p0.copy()
            p[k] += sign * step
            energies.append(api.evolve(params, u0, p, t0, duration, n_steps)[2])
        rows.append((energies[0] - energies[1]) / (2 * step))
    assert np.max(np.abs(np.array(rows) - matrix[2 * n + 1, n + 1:2 * n + 1])) < 1e-7


def test_threaded_kernel_is_the_serial_one_bit_for_bit():
    params = damped_lattice(N=4200, kappa=0.1, damping=0.05)
    u0, p0 = initial(params.N)
    serial = api.evolve(params, u0, p0, 0.0, 1.0, 20, threads=1)
    threaded = api.evolve(params, u0, p0, 0.0, 1.0, 20, threads=2)
    assert serial[0].tobytes() == threaded[0].tobytes()
    assert serial[1].tobytes() == threaded[1].tobytes() and serial[2] == threaded[2]


# -- the energy balance -----------------------------------------------------------------------
@pytest.mark.parametrize("scheme", sorted(SCHEMES))
def test_energy_balance_residual_converges_at_the_scheme_order(scheme):
    params = damped_lattice(damping=0.2, drive_amplitude=0.1)
    u0, p0 = initial(params.N)
    order = SCHEMES[scheme].order
    dts = {2: (0.1, 0.05), 4: (0.2, 0.1), 6: (0.4, 0.2)}[order]
    errors = [api.integrate(params, u0, p0, 20.0, dt, scheme=scheme).max_relative_k_error
              for dt in dts]
    assert math.log2(errors[0] / errors[1]) == pytest.approx(order, abs=0.5), errors


def test_energy_balance_is_the_integral_of_power_and_drive_work():
    """H(t) - H(0) = int (dH/dt|explicit - sum gamma p^2) dt along a fine run (the kernel's E
    against an independent trapezoid quadrature of the model layer's powers)."""
    params = damped_lattice(damping=0.2, drive_amplitude=0.1)
    u0, p0 = initial(params.N)
    run = api.integrate(params, u0, p0, 10.0, 0.005)
    power = (energy.hamiltonian_time_derivative(params, run.u, run.times)
             - energy.dissipated_power(params, run.p))
    from scipy.integrate import cumulative_trapezoid

    budget = cumulative_trapezoid(power, run.times, initial=0.0)
    change = run.hamiltonian - run.hamiltonian[0]
    assert np.max(np.abs(change)) > 0.05  # the damping and the drive do work
    assert np.max(np.abs(change - budget)) < 1e-5
    assert np.max(np.abs(run.energy_momentum + change)) < 1e-9  # K = H + E is conserved
    assert np.allclose(run.hamiltonian, energy.hamiltonian(params, run.u, run.p, run.times),
                       atol=1e-12)


# -- closed forms -----------------------------------------------------------------------------
def test_damped_linear_oscillator_reaches_the_steady_response_amplitude():
    gamma, w, amplitude = 0.1, 0.8, 0.01
    params = LatticeParams(N=3, kappa=0.0, potential="linear", delta=0.0, damping=gamma,
                           drive_amplitude=amplitude, drive_frequency=w)
    period = 2 * math.pi / w
    run = api.integrate(params, np.zeros(3), np.zeros(3), 400 * period, period / 200,
                        sample_every=1)
    tail = run.times > 395 * period
    t, u = run.times[tail], run.u[tail, 0]
    basis = np.column_stack([np.cos(w * t), np.sin(w * t)])
    coefficients = np.linalg.lstsq(basis, u, rcond=None)[0]
    expected = amplitude / math.sqrt((1 - w * w) ** 2 + gamma * gamma * w * w)
    assert np.hypot(*coefficients) == pytest.approx(expected, rel=1e-6)
    assert np.max(np.abs(basis @ coefficients - u)) < 1e-5 * expected  # no transient left
    # the phase lag: tan(phi) = gamma w / (1 - w^2)
    lag = math.atan2(coefficients[1], coefficients[0])
    assert lag == pytest.approx(math.atan2(gamma * w, 1 - w * w), abs=1e-6)


def test_every_normal_mode_of_the_damped_linear_chain_decays_at_half_gamma():
    gamma, kappa, n = 0.12, 0.3, 8
    params = LatticeParams(N=n, kappa=kappa, potential="linear", delta=0.0, damping=gamma)
    duration, n_steps = 5.0, 2000
    matrix, _, _ = api.monodromy(params, np.zeros(n), np.zeros(n), 0.0, duration, n_steps)
    multipliers = np.linalg.eigvals(matrix)
    assert np.allclose(np.abs(multipliers), math.exp(-gamma * duration / 2), rtol=1e-12)
    # their phases are the damped mode frequencies sqrt(omega_q^2 - gamma^2/4) (step error)
    q = 2 * math.pi * np.arange(n) / n
    damped_w = np.sqrt(1 + 2 * kappa * (1 - np.cos(q)) - gamma**2 / 4)
    expected = np.sort(np.abs(np.angle(np.exp(1j * damped_w * duration))))
    found = np.sort(np.abs(np.angle(multipliers)))
    assert np.allclose(np.sort(np.concatenate([expected, expected])), found, atol=1e-6)
    # a single mode started alone decays as exp(-gamma t / 2) (its energy as exp(-gamma t))
    mode = np.cos(2 * math.pi * 3 * np.arange(n) / n)
    run = api.integrate(params, mode, np.zeros(n), 60.0, 0.01, sample_every=10)
    envelope = np.hypot(run.u @ mode, (run.p @ mode) / damped_w[3])
    rate = -np.polyfit(run.times, np.log(envelope), 1)[0]
    assert rate == pytest.approx(gamma / 2, rel=2e-3)


def test_tol_chooses_a_step_whose_damped_run_meets_the_balance_tolerance():
    from floquet_breathers.integrators.tolerance import dt_for_tolerance

    params = damped_lattice(damping=0.1, drive_amplitude=0.05)
    u0, p0 = initial(params.N)
    choice = dt_for_tolerance(params, u0, p0, tol=1e-8, duration=60.0, scheme="srkn6b")
    assert choice.dt <= 2 * math.pi / params.drive_frequency / 20
    run = api.integrate(params, u0, p0, 60.0, choice.dt, scheme="srkn6b")
    assert run.status == "ok" and run.max_relative_k_error <= 1e-8


def test_per_site_damping_follows_the_flow_and_shrinks_volume_by_its_sum():
    gammas = (0.0, 0.05, 0.2, 0.1, 0.0, 0.3)
    params = damped_lattice(damping=gammas, drive_profile="site:2", drive_amplitude=0.1)
    u0, p0 = initial(params.N)
    exact = reference_flow(params, u0, p0, 0.1, 4.0)
    u, p, _ = api.evolve(params, u0, p0, 0.1, 4.0, 80, scheme="srkn14a")
    assert np.max(np.abs(np.concatenate([u, p]) - exact)) < 1e-9
    matrix, u_t, p_t = api.monodromy(params, u0, p0, 0.1, 4.0, 80, scheme="srkn14a")
    assert np.allclose(u_t, u, rtol=0, atol=1e-13) and np.allclose(p_t, p, rtol=0, atol=1e-13)
    assert np.linalg.det(matrix) == pytest.approx(math.exp(-sum(gammas) * 4.0), rel=1e-10)


def test_a_run_from_rest_measures_its_balance_against_the_energy_it_gains():
    """K(0) = H(0) = 0 from rest: the balance error is relative to the largest |H|, |E|,
    the same in memory and streamed."""
    from floquet_breathers.integrators.api import integrate_stream

    class Keep:
        def write(self, block, state):
            pass

    params = damped_lattice(damping=0.05, drive_amplitude=0.05)
    zero = np.zeros(params.N)
    errors = []
    for dt in (0.2, 0.1):
        run = api.integrate(params, zero, zero, 40.0, dt, scheme="srkn6b")
        streamed = integrate_stream(params, zero, zero, 40.0, dt, Keep(), scheme="srkn6b",
                                    block_rows=37)
        assert run.status == "ok" == streamed.status and run.hamiltonian[0] == 0.0
        assert streamed.max_relative_k_error == pytest.approx(run.max_relative_k_error,
                                                              rel=1e-9)
        errors.append(run.max_relative_k_error)
    assert math.log2(errors[0] / errors[1]) == pytest.approx(4, abs=0.5), errors
