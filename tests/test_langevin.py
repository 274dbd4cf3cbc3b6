"""The Langevin thermostat: Boltzmann's local-energy law, equipartition, seeds and resuming."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from interrupt import interrupted_at
from refusal import assert_refused

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import RunState, integrate_stream
from floquet_breathers.integrators.langevin import Thermostat, gaussian_noise
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.thermal import (
    ThermalSetup,
    ThermalSetupError,
    random_state,
    run_from_state,
)

#: A weakly coupled chain (local energies close to independent oscillators').
CHAIN = dict(N=32, kappa=0.01, potential="linear", delta=0.05, h=2 * math.pi / 4)


def _bath_run(params, temperature, seed=1, t_record=3000.0, friction=0.5, dt=0.05):
    setup = ThermalSetup(t_therm=100.0, t_record=t_record, sample_dt=0.5, dt=dt,
                         therm_sample_dt=5.0, thermostat="langevin", temperature=temperature,
                         friction=friction, noise_seed=seed)
    u0, p0, _ = random_state(params.N, kinetic_energy=temperature / 2, seed=seed)
    return run_from_state(params, u0, p0, setup)


@pytest.mark.parametrize(("potential", "temperature"), [
    ("linear", 0.05), ("linear", 0.5), ("cantilever", 1e-3), ("phi4(beta=0.5)", 0.01)])
def test_local_energy_law_is_boltzmann_at_the_bath_temperature(potential, temperature):
    fields = {**CHAIN, "potential": potential}
    if potential != "linear":
        fields.pop("delta")
    run = _bath_run(LatticeParams(**fields), temperature)
    assert run.status == "ok"
    test = run.exponential_test(mu=temperature)  # exp(-e/T)/T, the bath's T itself
    assert not test.rejected(0.01), test.summary()
    assert run.exponential_test(mu=1.1 * temperature).rejected(0.01)  # the test has power
    # equipartition of the harmonic limit: T per site (kinetic T/2, potential T/2)
    assert run.mean_energy_per_site() == pytest.approx(temperature, rel=0.04)
    assert run.mu() == pytest.approx(temperature, rel=0.04)


def test_a_seed_reproduces_the_run_and_another_seed_does_not():
    params = LatticeParams(**CHAIN)
    a = _bath_run(params, 0.1, seed=7, t_record=100.0)
    b = _bath_run(params, 0.1, seed=7, t_record=100.0)
    c = _bath_run(params, 0.1, seed=8, t_record=100.0)
    assert np.array_equal(a.u, b.u) and np.array_equal(a.p, b.p)
    assert not np.allclose(a.p, c.p)


def test_the_noise_is_standard_normal_and_independent_across_steps_and_sites():
    draws = np.stack([gaussian_noise(3, 0, k, 64) for k in range(400)])
    assert abs(draws.mean()) < 0.02 and draws.std() == pytest.approx(1.0, abs=0.02)
    corr = np.corrcoef(draws[:-1].ravel(), draws[1:].ravel())[0, 1]
    assert abs(corr) < 0.03
    assert not np.array_equal(gaussian_noise(3, 0, 5, 8), gaussian_noise(3, 1, 5, 8))


class _Stop(Exception):
    pass


class _Sink:
    """Keeps the last state; raises after ``stop`` blocks (a killed run)."""

    def __init__(self, stop=None):
        self.stop, self.blocks, self.state, self.p = stop, 0, None, []

    def write(self, block, state):
        self.blocks += 1
        self.state = state
        self.p.append(np.array(block.p, copy=True))
        if self.stop is not None and self.blocks == self.stop:
            raise _Stop


def test_a_resumed_run_draws_the_noise_of_an_uninterrupted_one():
    params = LatticeParams(**CHAIN)
    bath = Thermostat(0.1, 0.3, seed=5)
    zero = np.zeros(params.N)
    whole = _Sink()
    integrate_stream(params, zero, zero, 60.0, 0.05, whole, sample_every=4, block_rows=20,
                     thermostat=bath, k_error_limit=1e-3)
    cut = _Sink(stop=4)
    with pytest.raises(_Stop):
        integrate_stream(params, zero, zero, 60.0, 0.05, cut, sample_every=4, block_rows=20,
                         thermostat=bath, k_error_limit=1e-3)
    state = cut.state
    assert isinstance(state, RunState) and 0 < state.sample < 300
    rest = _Sink()
    summary = integrate_stream(params, zero, zero, 60.0, 0.05, rest, sample_every=4,
                               block_rows=20, resume=state, thermostat=bath,
                               k_error_limit=1e-3)
    assert summary.status == "ok" and summary.scheme == "baoab"
    assert np.array_equal(rest.state.u, whole.state.u)
    assert np.array_equal(rest.state.p, whole.state.p)


def test_energy_balance_books_the_heat_and_converges_at_second_order():
    params = LatticeParams(**{**CHAIN, "Omega": 0.3})
    zero = np.zeros(params.N)
    errors = []
    for dt in (0.1, 0.05):
        summary = integrate_stream(params, zero, zero, 400.0, dt, _Sink(), sample_every=2,
                                   thermostat=Thermostat(0.1, 0.3, seed=2), k_error_limit=1.0)
        errors.append(summary.max_relative_k_error)
    assert errors[1] < errors[0] / 2.5  # second order (4 ideally), noisy
    assert errors[1] < 1e-3


def test_bad_bath_settings_are_refused():
    with pytest.raises(ThermalSetupError, match="temperature"):
        ThermalSetup(thermostat="langevin", temperature=0.0, friction=0.1)
    with pytest.raises(ThermalSetupError, match="heat bath"):
        ThermalSetup(temperature=0.1)
    with pytest.raises(ParameterError, match="friction"):
        Thermostat(0.1, 0.0).check_lattice(LatticeParams(N=4))
    with pytest.raises(ParameterError, match="damping"):
        Thermostat(0.1, 0.1).check_lattice(LatticeParams(N=4, damping=0.1))


def test_thermalize_cli_runs_a_langevin_bath(capsys, tmp_path):
    out = tmp_path / "bath.h5"
    code = main(["thermalize", "--N", "16", "--kappa", "0.01", "--thermostat", "langevin",
                 "--temperature", "0.1", "--friction", "0.5", "--t-therm", "50",
                 "--t-record", "400", "--dt", "0.05", "--seed", "3", "--out", str(out),
                 "--json", "--quiet"])
    assert code == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["thermostat"] == "langevin" and summary["temperature"] == 0.1
    assert summary["mean_energy_per_site"] == pytest.approx(0.1, rel=0.15)
    assert out.exists()


@pytest.mark.parametrize(("extra", "words"), [
    (["--thermostat", "langevin"], "--temperature"),
    (["--temperature", "0.1"], "--temperature"),
    (["--friction", "0.1"], "--friction"),
    (["--thermostat", "langevin", "--temperature", "-1"], "--temperature")])
def test_thermalize_refuses_an_inconsistent_bath(capsys, tmp_path, extra, words):
    out = tmp_path / "bath.h5"
    code = main(["thermalize", "--N", "8", "--t-therm", "1", "--t-record", "2",
                 "--out", str(out), *extra])
    assert_refused(capsys, code, words, out, tmp_path / "bath.h5.partial")


@pytest.mark.slow
def test_thermalize_langevin_interrupted_then_resumed_equals_the_whole_run(
        tmp_path, capsys, monkeypatch):
    """Ctrl-C in the record, then ``thermalize --resume``: the file's bath (T, gamma, seed)
    is taken again and the record equals an uninterrupted run's bit for bit."""
    import h5py

    from floquet_breathers.thermal.streamed import StreamedThermalRun

    monkeypatch.chdir(tmp_path)
    argv = ["thermalize", "--N", "512", "--kappa", "0.01", "--thermostat", "langevin",
            "--temperature", "0.1", "--friction", "0.5", "--t-therm", "20", "--t-record",
            "400", "--dt", "0.05", "--seed", "9", "--json", "--no-progress", "--threads", "1"]
    assert main([*argv, "--out", "full.h5"]) == 0
    capsys.readouterr()
    # Ctrl-C at the third block: the initial sample, one block of the record, then this
    with monkeypatch.context() as patch:
        patch.setattr(StreamedThermalRun, "write",
                      interrupted_at(StreamedThermalRun.write, 3))
        assert main([*argv, "--out", "cut.h5"]) == 130
    capsys.readouterr()
    assert main(["thermalize", "--out", "cut.h5", "--resume", "--json", "--no-progress",
                 "--threads", "1"]) == 0
    with h5py.File("full.h5") as a, h5py.File("cut.h5") as b:
        for name in ("times", "u", "p", "E"):
            assert np.array_equal(a[name][()], b[name][()]), name
        assert b.attrs["setup_thermostat"] == "langevin"
