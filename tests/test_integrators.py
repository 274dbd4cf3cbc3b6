"""Physics checks of the splitting schemes and their tangent maps."""

from __future__ import annotations

import numpy as np
import pytest

from floquet_breathers.integrators import (
    SCHEMES,
    IntegrationBlowUp,
    Trajectory,
    evolve,
    integrate,
    monodromy,
    propagate_tangent,
    symplecticity_error,
)
from floquet_breathers.model import LatticeParams, hamiltonian, hamiltonian_time_derivative
from floquet_breathers.model.energy import phonon_frequency

MODULATED = LatticeParams(N=8, kappa=0.1, Omega=0.7, h=0.5, d2=0.7)


def random_state(n: int, seed: int = 1, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return scale * rng.uniform(-1, 1, n), 0.5 * scale * rng.uniform(-1, 1, n)


def fitted_order(step_counts, errors) -> float:
    """Least-squares slope of log(error) against log(dt) over the usable points."""
    counts = np.asarray(step_counts, float)
    errors = np.asarray(errors, float)
    keep = (errors > 1e-12) & (errors < 1e-2)
    assert keep.sum() >= 3, f"too few points in the asymptotic range: {errors}"
    slope, _ = np.polyfit(np.log(1 / counts[keep]), np.log(errors[keep]), 1)
    return slope


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_observed_order_matches_declared_order(name):
    """Error of the end state against a fine reference decays as dt^order (+-0.3)."""
    u0, p0 = random_state(MODULATED.N)
    duration = 10.0
    reference, _, _ = evolve(MODULATED, u0, p0, 0.0, duration, 16000, "srkn14a")
    counts = [round(12 * 2 ** (k / 2)) for k in range(13)]
    errors = [np.max(np.abs(evolve(MODULATED, u0, p0, 0.0, duration, n, name)[0] - reference))
              for n in counts]
    order = fitted_order(counts, errors)
    assert abs(order - SCHEMES[name].order) < 0.3, (name, order, errors)


@pytest.mark.parametrize("name", sorted(SCHEMES))
def test_extended_energy_error_decays_with_declared_order(name):
    """K = H + E of the time-dependent system is conserved to the scheme's order."""
    u0, p0 = random_state(MODULATED.N, seed=2)
    duration = 10.0
    h0 = hamiltonian(MODULATED, u0, p0, 0.0)
    counts = [round(12 * 2 ** (k / 2)) for k in range(13)]
    errors = []
    for n in counts:
        u, p, energy = evolve(MODULATED, u0, p0, 0.0, duration, n, name)
        errors.append(abs(hamiltonian(MODULATED, u, p, duration) + energy - h0))
    order = fitted_order(counts, errors)
    # K errors can converge faster than the state (symmetric schemes); never slower.
    assert order > SCHEMES[name].order - 0.3, (name, order, errors)


def test_unmodulated_energy_conserved_without_drift():
    """Omega = 0: H itself is conserved; over a long run its error stays bounded (no drift)."""
    params = LatticeParams(N=16, kappa=0.05)
    u0, p0 = random_state(16, seed=3)
    traj = integrate(params, u0, p0, t_final=2000.0, dt=0.1, scheme="srkn6b", sample_every=100)
    error = np.abs(traj.hamiltonian - traj.hamiltonian[0])
    assert error.max() < 1e-7
    first, second = error[: error.size // 2].max(), error[error.size // 2:].max()
    assert second < 3 * first + 1e-12


def test_linear_chain_matches_normal_modes():
    """Linear unmodulated ring against its exact normal-mode solution (FFT over sites)."""
    params = LatticeParams(N=12, kappa=0.3, potential="linear", delta=0.0)
    u0, p0 = random_state(12, seed=4)
    t = 7.3
    q = 2 * np.pi * np.fft.fftfreq(12)
    w = phonon_frequency(params, q)
    uk, pk = np.fft.fft(u0), np.fft.fft(p0)
    exact = np.fft.ifft(uk * np.cos(w * t) + pk / w * np.sin(w * t)).real
    u, _, _ = evolve(params, u0, p0, 0.0, t, 400, "srkn14a")
    assert np.max(np.abs(u - exact)) < 1e-11


def test_dhdt_formula_matches_finite_difference_of_h():
    """dH/dt = b1 Omega sum sin(theta_n) G(u_n) (paper eq. dHdt) along a trajectory."""
    u0, p0 = random_state(MODULATED.N, seed=5)
    traj = integrate(MODULATED, u0, p0, t_final=5.0, dt=1e-3, sample_every=10)
    spacing = traj.times[1] - traj.times[0]
    finite_difference = (traj.hamiltonian[2:] - traj.hamiltonian[:-2]) / (2 * spacing)
    formula = hamiltonian_time_derivative(MODULATED, traj.u[1:-1], traj.times[1:-1])
    scale = np.max(np.abs(formula))
    assert scale > 1e-2  # the modulation really changes H
    assert np.max(np.abs(finite_difference - formula)) < 1e-4 * scale


def test_energy_momentum_tracks_h_change():
    """E(t) = H(0) - H(t) up to the integration error (K conserved)."""
    u0, p0 = random_state(MODULATED.N, seed=6)
    traj = integrate(MODULATED, u0, p0, t_final=50.0, dt=0.02, sample_every=50)
    assert np.ptp(traj.hamiltonian) > 1e-2
    assert traj.max_relative_k_error < 1e-10


@pytest.mark.parametrize("extended", [False, True])
def test_tangent_map_matches_central_finite_differences(extended):
    """Columns of the monodromy against central differences of the numerical flow."""
    params = MODULATED
    n = params.N
    u0, p0 = random_state(n, seed=7, scale=0.8)
    t0, duration, steps = 0.3, 6.0, 120
    matrix, _, _ = monodromy(params, u0, p0, t0, duration, steps, extended=extended)
    eps = 1e-6
    x0 = np.concatenate([u0, p0])
    for col in range(2 * n):
        dx = np.zeros(2 * n)
        dx[col] = eps
        plus = np.concatenate(evolve(params, *np.split(x0 + dx, 2), t0, duration, steps)[:2])
        minus = np.concatenate(evolve(params, *np.split(x0 - dx, 2), t0, duration, steps)[:2])
        fd = (plus - minus) / (2 * eps)
        j = col if (not extended or col < n) else col + 1
        rows = np.r_[0:n, n + 1:2 * n + 1] if extended else np.arange(2 * n)
        assert np.max(np.abs(matrix[rows, j] - fd)) < 1e-6 * max(1.0, np.max(np.abs(fd)))
    if extended:
        # Column of the time coordinate: vary the start time t0 of the same map.
        def end(t_start):
            u, p, energy = evolve(params, u0, p0, t_start, duration, steps)
            return np.concatenate([u, [t_start + duration], p, [energy]])

        fd = (end(t0 + eps) - end(t0 - eps)) / (2 * eps)
        assert np.max(np.abs(matrix[:, n] - fd)) < 1e-6 * max(1.0, np.max(np.abs(fd)))
        # E enters nothing: its column is a unit vector.
        unit = np.zeros(2 * n + 2)
        unit[-1] = 1.0
        assert np.array_equal(matrix[:, -1], unit)


@pytest.mark.parametrize("extended", [False, True])
def test_monodromy_is_symplectic_with_reciprocal_conjugate_multipliers(extended):
    params = LatticeParams(N=16, Omega=0.98 / 5)
    u0 = np.zeros(16)
    u0[8] = 1.2
    period = 5 * 2 * np.pi / 0.98
    matrix, _, _ = monodromy(params, u0, np.zeros(16), 0.0, period, 640, extended=extended)
    assert symplecticity_error(matrix) < 1e-12
    eigenvalues = np.linalg.eigvals(matrix)
    for lam in eigenvalues:
        for partner in (1 / lam, np.conj(lam)):
            distance = np.min(np.abs(eigenvalues - partner))
            # a multiplier near a double root is only defined to ~sqrt(round-off)
            assert distance < 1e-6 * max(1.0, abs(partner)), (lam, partner)
    if extended:
        assert np.sum(np.abs(eigenvalues - 1) < 1e-8) >= 2


def test_tangent_with_custom_columns_equals_matrix_product():
    u0, p0 = random_state(MODULATED.N, seed=8)
    full, _, _ = monodromy(MODULATED, u0, p0, 0.0, 3.0, 60)
    columns = np.random.default_rng(0).normal(size=(2 * MODULATED.N, 3))
    *_, propagated = propagate_tangent(MODULATED, u0, p0, 0.0, 3.0, 60, tangent=columns)
    assert np.allclose(propagated, full @ columns, atol=1e-12)


def test_trajectory_round_trip(tmp_path):
    u0, p0 = random_state(MODULATED.N, seed=9)
    traj = integrate(MODULATED, u0, p0, t_final=2.0, dt=0.01, sample_every=5)
    traj.metadata["seed"] = 9
    path = traj.save(tmp_path / "run.h5")
    back = Trajectory.load(path)
    assert back.params == traj.params
    assert np.array_equal(back.u, traj.u) and np.array_equal(back.p, traj.p)
    assert np.array_equal(back.times, traj.times)
    assert np.array_equal(back.conserved, traj.conserved)
    assert back.scheme == traj.scheme and back.n_steps == traj.n_steps
    assert int(back.metadata["seed"]) == 9


def test_non_finite_initial_state_is_rejected():
    u0 = np.zeros(MODULATED.N)
    u0[3] = np.nan
    with pytest.raises(ValueError, match="site 3"):
        evolve(MODULATED, u0, np.zeros(MODULATED.N), 0.0, 1.0, 10)


def test_wrong_state_size_is_rejected():
    with pytest.raises(ValueError, match="N = 8"):
        evolve(MODULATED, np.zeros(5), np.zeros(5), 0.0, 1.0, 10)


def test_unknown_scheme_lists_the_registry():
    with pytest.raises(ValueError, match="srkn14a"):
        evolve(MODULATED, np.zeros(8), np.zeros(8), 0.0, 1.0, 10, "rk4")


def test_blow_up_reports_time_and_advice():
    """A linear lattice at the parametric resonance Omega = 2 omega0 grows without bound."""
    params = LatticeParams(N=4, kappa=0.0, potential="linear", delta=0.9, Omega=2.0)
    with pytest.raises(IntegrationBlowUp, match="parametric resonance") as info:
        integrate(params, np.full(4, 1e-3), np.zeros(4), t_final=1e5, dt=0.05,
                  sample_every=100)
    assert 0 < info.value.time < 1e5


def test_model_tuples_have_every_field_of_the_kernels():
    """The kernels unpack ``model`` by position: the tuple of a lattice and the small one
    that compiles them (warm_up) must both carry every field of MODEL_FIELDS, in order."""
    from floquet_breathers.integrators import kernels
    from floquet_breathers.integrators.lattice_model import kernel_model

    chirped = LatticeParams(N=4, damping=0.05, drive_amplitude=0.1, drive_frequency=1.2,
                            drive_chirp=(1.2, 1.4, 1e-3, 0.0, 0.0))
    for model in (kernels.test_model(), kernel_model(LatticeParams(N=4)), kernel_model(chirped)):
        assert len(model) == len(kernels.MODEL_FIELDS)
    chirp = kernel_model(chirped)[kernels.MODEL_FIELDS.index("chirp")]
    assert chirp.shape == (5,)
