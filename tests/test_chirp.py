"""Chirped drives: the exact phase integral, the adiabatic response, the energy balance, the CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from interrupt import interrupted_at
from refusal import assert_refused
from scipy.integrate import solve_ivp

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import integrate, monodromy
from floquet_breathers.io import read_result
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.orbits.damped_seeds import oscillator_responses, single_site_params
from floquet_breathers.orbits.problem import BreatherProblem, ProblemError


def closed_phase(t, start, end, rate, t_start, back):
    """theta(t) written out independently: omega_s t plus the integral of omega - omega_s."""
    tau = np.maximum(np.asarray(t, float) - t_start, 0.0)
    s = np.sign(end - start)
    sweep = abs(end - start) / rate
    up = np.minimum(tau, sweep)
    extra = s * rate * up**2 / 2 + (end - start) * np.maximum(tau - sweep, 0.0)
    if back:
        down = np.clip(tau - sweep, 0.0, sweep)
        extra = (s * rate * up**2 / 2 + (end - start) * down - s * rate * down**2 / 2)
    return start * np.asarray(t, float) + extra


def closed_frequency(t, start, end, rate, t_start, back):
    tau = np.asarray(t, float) - t_start
    sweep = abs(end - start) / rate
    s = np.sign(end - start)
    up = start + s * rate * np.clip(tau, 0.0, sweep)
    if not back:
        return up
    return np.where(tau <= sweep, up, end - s * rate * np.clip(tau - sweep, 0.0, sweep))


def _driven(chirp, damping=0.0, amplitude=0.01, N=3):
    return LatticeParams(N=N, kappa=0.0, potential="linear", delta=0.0, damping=damping,
                         drive_amplitude=amplitude, drive_frequency=chirp[0], drive_chirp=chirp)


@pytest.mark.parametrize("chirp", [(0.8, 1.2, 0.01, 3.0, 0.0), (1.3, 0.7, 0.02, 0.0, 1.0),
                                   (0.9, 1.1, 0.005, -2.0, 1.0)])
def test_drive_force_is_the_closed_form_phase_integral(chirp):
    params = _driven(chirp, amplitude=0.3).with_(drive_profile="staggered")
    t = np.linspace(-5.0, 200.0, 2001)
    theta = closed_phase(t, *chirp)
    expected = 0.3 * np.cos(theta[:, None] + np.pi * np.arange(3))
    assert np.allclose(params.drive_force(t), expected, atol=1e-12, rtol=0)
    assert np.allclose(params.drive_phase_at(t)[1], closed_frequency(t, *chirp), atol=1e-13)
    # omega(t) is the derivative of theta(t)
    assert np.allclose(np.gradient(theta, t), closed_frequency(t, *chirp), atol=1e-3)


def test_kernel_drive_follows_the_chirped_phase():
    # an undamped oscillator driven through resonance: the kernel's trajectory against
    # scipy with the closed-form force
    chirp = (0.8, 1.2, 0.004, 10.0, 1.0)
    params = _driven(chirp)
    run = integrate(params, np.zeros(3), np.zeros(3), 260.0, 0.01, sample_every=50)
    assert run.status == "ok"

    def rhs(t, y):
        return [y[1], -y[0] + 0.01 * math.cos(closed_phase(t, *chirp))]

    ref = solve_ivp(rhs, (0, 260.0), [0.0, 0.0], t_eval=run.times, rtol=1e-11, atol=1e-13,
                    method="DOP853", max_step=0.5)
    assert np.abs(run.u[:, 0]).max() > 0.1  # it went through the resonance
    assert np.abs(ref.y[0] - run.u[:, 0]).max() < 1e-8


def test_a_chirp_that_has_not_started_is_the_unchirped_drive_bit_for_bit():
    plain = LatticeParams(N=4, kappa=0.1, damping=0.02, drive_amplitude=0.05,
                          drive_frequency=0.9)
    later = plain.with_(drive_chirp=(0.9, 1.1, 1e-3, 1e6, 0.0))
    u0 = np.array([0.1, -0.2, 0.05, 0.0])
    a = integrate(plain, u0, np.zeros(4), 50.0, 0.05, sample_every=10)
    b = integrate(later, u0, np.zeros(4), 50.0, 0.05, sample_every=10)
    assert np.array_equal(a.u, b.u) and np.array_equal(a.energy_momentum, b.energy_momentum)
    assert np.array_equal(a.hamiltonian, b.hamiltonian)


def _adiabatic_error(rate, gamma=0.2, amplitude=0.01):
    """Largest relative deviation of the amplitude from the steady response along a sweep
    0.6 -> 1.4 that starts on the steady state of omega = 0.6."""
    start, end = 0.6, 1.4
    params = _driven((start, end, rate, 0.0, 0.0), damping=gamma, amplitude=amplitude)
    steady = amplitude / (1 - start**2 + 1j * gamma * start)  # u = Re(steady e^{i w t})
    u0 = np.full(3, steady.real)
    p0 = np.full(3, (1j * start * steady).real)
    run = integrate(params, u0, p0, (end - start) / rate, 0.02, sample_every=25)
    omega = run.drive_frequency()
    amplitude_now = np.hypot(run.u[:, 0], run.p[:, 0] / omega)
    theory = amplitude / np.sqrt((1 - omega**2) ** 2 + gamma**2 * omega**2)
    return float(np.max(np.abs(amplitude_now / theory - 1)))


def test_slow_sweep_follows_the_steady_response_to_first_adiabatic_order():
    # A / sqrt((1 - w^2)^2 + g^2 w^2) along the sweep, with a deviation proportional to
    # the sweep rate (the first adiabatic correction)
    coarse, fine = _adiabatic_error(5e-4), _adiabatic_error(2.5e-4)
    assert coarse < 0.05  # rate 5e-4 << gamma^2 = 0.04: a few per cent
    assert coarse / fine == pytest.approx(2.0, rel=0.1)


def test_an_up_and_down_sweep_shows_the_hysteresis_of_a_hard_resonance():
    # a hard oscillator at omega_d = 1.15 has a low and a high response (L, H); a slow
    # sweep 0.9 -> 1.25 -> 0.9 passes 1.15 on H going up and on L coming down
    base = LatticeParams(N=3, kappa=0.0, potential="phi4(beta=1.0)", d2=0.0, damping=0.05,
                         drive_amplitude=0.05, drive_frequency=1.15)
    single = single_site_params(base)
    period = 2 * math.pi / 1.15
    peak = {}
    for response in oscillator_responses(single, 1.15):
        orbit = integrate(single, [response.u0, 0, 0], [response.p0, 0, 0], period,
                          period / 400)
        peak[response.branch] = np.abs(orbit.u[:, 0]).max()
    rate = 2e-4
    sweep = 0.35 / rate
    chirped = base.with_(drive_frequency=0.9, drive_chirp=(0.9, 1.25, rate, 0.0, 1.0))
    run = integrate(chirped, np.zeros(3), np.zeros(3), 2 * sweep, 0.05, sample_every=2)
    omega, t = run.drive_frequency(), run.times
    up = t[np.argmin(np.abs(np.where(t < sweep, omega, 9.0) - 1.15))]
    down = t[np.argmin(np.abs(np.where(t > sweep, omega, 9.0) - 1.15))]

    def reached(when):
        return np.abs(run.u[np.abs(t - when) < period, 0]).max()

    assert peak["H"] > 3 * peak["L"]
    assert reached(up) == pytest.approx(peak["H"], rel=0.02)
    assert reached(down) == pytest.approx(peak["L"], rel=0.02)


def test_energy_balance_closes_to_the_tolerance(capsys, tmp_path):
    out = tmp_path / "run.h5"
    code = main(["simulate", "--N", "6", "--kappa", "0.05", "--potential", "phi4(beta=1.0)",
                 "--d2", "0", "--damping", "0.05", "--drive-amplitude", "0.05", "--chirp",
                 "0.9:1.2:0.005", "--sweep", "return", "--t-final", "150", "--init", "zero",
                 "--tol", "1e-9", "--out", str(out), "--json", "--quiet"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "ok"
    assert summary["max_relative_K_error"] <= 1e-9
    arrays, params, _ = read_result(out)
    chirp = tuple(params["drive_chirp"])
    assert chirp == (0.9, 1.2, 0.005, 0.0, 1.0)
    assert np.allclose(arrays["drive_frequency"], closed_frequency(arrays["times"], *chirp),
                       atol=1e-14, rtol=0)


@pytest.mark.slow
def test_simulate_plots_the_chirp_figure(tmp_path):
    plot = tmp_path / "chirp.png"
    code = main(["simulate", "--N", "6", "--kappa", "0.05", "--potential", "phi4(beta=1.0)",
                 "--d2", "0", "--damping", "0.05", "--drive-amplitude", "0.05", "--chirp",
                 "0.9:1.2:0.01", "--t-final", "40", "--init", "zero", "--plot", str(plot),
                 "--quiet"])
    assert code == 0
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(("extra", "words"), [
    (["--chirp", "0.9:1.1"], "--chirp"),
    (["--chirp", "0.9:0.9:0.1"], "--chirp"),
    (["--chirp", "0.9:1.1:-1"], "--chirp"),
    (["--chirp", "0.9:1.1:0.01", "--drive-amplitude", "0"], "--drive-amplitude"),
    (["--chirp", "0.9:1.1:0.01", "--drive-amplitude", "0.1", "--drive-frequency", "1"],
     "--drive-frequency"),
    (["--sweep", "return", "--drive-amplitude", "0.1", "--drive-frequency", "1"], "--chirp")])
def test_simulate_refuses_a_bad_chirp(capsys, tmp_path, extra, words):
    out = tmp_path / "run.h5"
    code = main(["simulate", "--N", "4", "--t-final", "1", "--out", str(out), *extra])
    assert_refused(capsys, code, words, out, tmp_path / "run.h5.partial")


def test_a_chirped_drive_has_no_periodic_orbits_or_monodromy():
    params = _driven((0.9, 1.1, 0.01, 0.0, 0.0), damping=0.1)
    with pytest.raises(ParameterError, match="chirped"):
        monodromy(params, np.zeros(3), np.zeros(3), 0.0, 1.0, 10)
    with pytest.raises(ProblemError, match="chirped"):
        BreatherProblem.create(0.9, "1", params=params)


@pytest.mark.parametrize(("chirp", "words"), [
    ((0.9, 1.1, 0.0, 0.0, 0.0), "rate"), ((0.9, 0.9, 0.1, 0.0, 0.0), "differ"),
    ((0.9, 1.1, 0.1, 0.0, 2.0), "back"), ((0.9, 1.1, 0.1), "5 numbers")])
def test_bad_chirp_parameters_are_refused(chirp, words):
    with pytest.raises(ParameterError, match=words):
        LatticeParams(N=3, drive_amplitude=0.1, drive_frequency=0.9, drive_chirp=chirp)


@pytest.mark.slow
def test_a_chirped_run_interrupted_then_resumed_equals_the_whole_run(tmp_path, monkeypatch):
    """Ctrl-C after two blocks, then ``simulate --resume`` with no other flag: the file's
    chirp (its start time too) is taken again and the samples equal the whole run's."""
    import h5py

    from floquet_breathers.integrators.stream import TrajectoryWriter

    monkeypatch.chdir(tmp_path)
    argv = ["simulate", "--N", "1024", "--kappa", "0.01", "--potential", "phi4(beta=1.0)",
            "--d2", "0", "--damping", "0.05", "--drive-amplitude", "0.05", "--chirp",
            "0.9:1.2:0.002", "--t-final", "300", "--init", "zero", "--dt", "0.05",
            "--no-progress", "--threads", "1", "--quiet"]
    assert main([*argv, "--out", "full.h5"]) == 0
    with monkeypatch.context() as patch:
        patch.setattr(TrajectoryWriter, "write", interrupted_at(TrajectoryWriter.write, 3))
        assert main([*argv, "--out", "cut.h5"]) == 130
    assert main(["simulate", "--out", "cut.h5", "--resume", "--no-progress", "--threads", "1",
                 "--quiet"]) == 0
    with h5py.File("full.h5") as a, h5py.File("cut.h5") as b:
        for name in ("times", "u", "p", "E", "drive_frequency"):
            assert np.array_equal(a[name][()], b[name][()]), name
