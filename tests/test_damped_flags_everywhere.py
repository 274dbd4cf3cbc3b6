"""The damping and drive flags on panorama, stability-map, traveling, dispersion and
thermalize: each either computes the damped (driven) lattice and records it in its files,
or refuses it before computing with one line naming the flag, the reason and the fix
(exit 2, nothing written); ``--chirp`` is simulate's alone."""

from __future__ import annotations

import json

import numpy as np
import pytest

from floquet_breathers.model.energy import local_energies
from floquet_breathers.model.params import LatticeParams

#: A small thermal run of each thermal command (modulated linear ring, no seam).
THERMAL = ("--N", "16", "--h", "2pi/16", "--t-therm", "0", "--t-record", "200",
           "--sample-dt", "0.5", "--quiet")
#: A damped driven phi^4 trimer whose coded breather (one site high) the continuation finds.
DAMPED_DRIVEN = ("--N", "3", "--kappa", "0.01", "--potential", "phi4(beta=1.0)", "--d2", "0",
                 "--damping", "0.05", "--drive-amplitude", "0.1", "--drive-frequency", "1.3",
                 "--code", "H,L,L")
SMALL_MAP = ("--second", "delta", "--second-values", "0:0.01:2", "--workers", "0", "--quiet")


def run(capsys, *argv: str) -> tuple[int, str, str]:
    from floquet_breathers.cli.main import main

    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def assert_refused(code: int, err: str, *words: str) -> None:
    """Exit 2 with one ``error:`` line that holds every word (the flag, reason, fix)."""
    lines = [line for line in err.splitlines() if not line.startswith("warning:")]
    assert code == 2 and len(lines) == 1 and lines[0].startswith("error: "), err
    for word in words:
        assert word in lines[0], (word, lines[0])


def energy_decay_rate(run_file) -> tuple[float, LatticeParams]:
    """Slope of log H(t) of a thermal run file (H summed from its u, p) and its lattice."""
    from floquet_breathers.thermal import ThermalRun

    record = ThermalRun.load(run_file)
    energy = [local_energies(record.params, u, p, t).sum()
              for u, p, t in zip(record.u, record.p, record.times, strict=True)]
    return float(np.polyfit(record.times, np.log(energy), 1)[0]), record.params


# -- --chirp belongs to simulate ------------------------------------------------------------
@pytest.mark.parametrize("command, reason", [
    ("panorama", "no periodic orbit"), ("stability-map", "no periodic orbit"),
    ("traveling", "no periodic orbit"), ("breather", "no periodic orbit"),
    ("continue", "no periodic orbit"), ("response", "no periodic orbit"),
    ("dispersion", "not stationary"),
    ("thermalize", "not stationary")])
def test_chirp_is_refused_off_simulate(capsys, tmp_path, command, reason):
    out = tmp_path / "out"
    code, _, err = run(capsys, command, "--chirp", "0.9:1.1:0.001", "--out", str(out))
    assert_refused(code, err, "--chirp", reason, "simulate --chirp")
    assert not out.exists()


# -- refused where the computation has no damped orbit -----------------------------------
@pytest.mark.parametrize("flags, flag", [
    (("--damping", "0.01"), "--damping"), (("--Q", "100"), "--Q"),
    (("--drive-amplitude", "0.1", "--drive-frequency", "0.9"), "--drive-amplitude")])
def test_traveling_refuses_a_damped_or_driven_lattice(capsys, tmp_path, flags, flag):
    out = tmp_path / "t.h5"
    code, _, err = run(capsys, "traveling", "--mb", "1", "--TF", "10", *flags, "--out",
                       str(out))
    assert_refused(code, err, flag, "S_s", f"drop {flag}")
    assert not out.exists()


@pytest.mark.parametrize("flags, flag", [
    (("--damping", "0.001"), "--damping"),
    (("--drive-amplitude", "0.1", "--drive-frequency", "0.98"), "--drive-amplitude")])
def test_panorama_refuses_a_damped_or_driven_lattice(capsys, tmp_path, flags, flag):
    out = tmp_path / "pan"
    code, _, err = run(capsys, "panorama", "--mm", "5", *flags, "--out", str(out))
    assert_refused(code, err, flag, "kappa = 0", "stability-map --code")
    assert not out.exists()


def test_zero_damping_is_the_hamiltonian_lattice(capsys, tmp_path):
    # --damping 0 is no damping: not refused (the run then fails on --mm only)
    code, _, err = run(capsys, "panorama", "--mm", "0", "--damping", "0", "--out",
                       str(tmp_path / "pan"))
    assert_refused(code, err, "--mm")


# -- computed and recorded where it is supported ------------------------------------------
def test_stability_map_of_a_damped_driven_breather_records_it(capsys, tmp_path):
    out = tmp_path / "map"
    code, stdout, err = run(capsys, "stability-map", *DAMPED_DRIVEN, "--vary", "kappa",
                            "--values", "0.01:0.03:3", *SMALL_MAP, "--out", str(out), "--json")
    assert code == 0, err
    summary = json.loads(stdout)
    assert summary["sweep"]["done"] == 2 and summary["sweep"]["failed"] == 0
    import h5py

    for name in ("stability_map.h5", "row000.h5", "row001.h5"):
        with h5py.File(out / name) as f:
            params = LatticeParams.from_dict(json.loads(f.attrs["parameters_json"]))
        assert params.damping == 0.05 and params.drive_amplitude == 0.1
        assert params.drive_frequency == 1.3


def test_stability_map_refuses_wb_as_an_axis_of_a_driven_lattice(capsys, tmp_path):
    out = tmp_path / "map"
    code, _, err = run(capsys, "stability-map", *DAMPED_DRIVEN, "--values", "1.2:1.3:3",
                       *SMALL_MAP, "--out", str(out))
    assert_refused(code, err, "--vary wb", "--drive-frequency", "drive_frequency")
    assert not out.exists()


def test_dispersion_run_loses_energy_at_the_damping_rate(capsys, tmp_path):
    gamma = 0.02
    rates = {}
    for damping in (0.0, gamma):
        path = tmp_path / f"run{damping}.h5"
        code, stdout, err = run(capsys, "dispersion", *THERMAL, "--Omega", "0.5",
                                "--damping", str(damping), "--save-run", str(path), "--json")
        assert code == 0, err
        assert json.loads(stdout).get("gamma", 0.0) == damping  # absent when Hamiltonian
        rates[damping], params = energy_decay_rate(path)
        assert params.damping == damping  # the run file records the lattice's damping
    # d<H>/dt = -gamma sum p^2 = -gamma H on average (equipartition of the linear lattice)
    assert abs(rates[0.0]) < 1e-2 * gamma
    assert rates[gamma] == pytest.approx(-gamma, rel=0.05)


def test_thermalize_run_is_damped_and_records_the_drive(capsys, tmp_path):
    path = tmp_path / "run.h5"
    code, stdout, err = run(capsys, "thermalize", *THERMAL, "--Q", "50", "--drive-amplitude",
                            "1e-6", "--drive-frequency", "0.7", "--out", str(path), "--json")
    assert code == 0, err
    rate, params = energy_decay_rate(path)
    summary = json.loads(stdout)  # the summary says so, and claims no equilibrium
    assert summary["gamma"] == pytest.approx(params.linear_frequency / 50, rel=1e-12)
    assert summary["quality_factor"] == 50 and summary["drive_frequency"] == 0.7
    assert summary["thermalized"] is False and "relaxes to rest" in summary["message"]
    assert params.quality_factor == 50 and params.drive_amplitude == 1e-6
    assert params.drive_frequency == 0.7
    # gamma = omega_lin / Q; the drive is too weak to hold back the decay
    assert rate == pytest.approx(-params.linear_frequency / 50, rel=0.05)


def test_thermalize_refuses_a_lattice_damping_beside_the_bath(capsys, tmp_path):
    path = tmp_path / "run.h5"
    code, _, err = run(capsys, "thermalize", *THERMAL, "--damping", "0.05", "--thermostat",
                       "langevin", "--temperature", "0.1", "--out", str(path))
    assert_refused(code, err, "--damping", "--thermostat langevin", "--friction")
    assert not path.exists()


# -- the multiplier plot of a damped orbit -------------------------------------------------
def multiplier_axes(params: LatticeParams, wb: float, ratio: str, coding: str):
    """The Axes of plot_multipliers for the breather of ``params`` and its spectrum."""
    from floquet_breathers.orbits import BreatherProblem
    from floquet_breathers.orbits.breather import find_breather
    from floquet_breathers.plotting.floquet import plot_multipliers
    from floquet_breathers.stability.floquet import floquet_spectrum

    breather = find_breather(BreatherProblem.create(wb, ratio, mode=coding, params=params))
    assert breather.converged
    spectrum = floquet_spectrum(breather)
    return plot_multipliers(spectrum).axes[0], spectrum


def test_damped_multipliers_are_drawn_with_the_circle_they_pair_about(tmp_path):
    from floquet_breathers.plotting.floquet import PAIRING_CIRCLE_GID

    gamma = 0.05
    damped = LatticeParams(N=3, kappa=0.01, potential="phi4(beta=1.0)", d2=0.0,
                           damping=gamma, drive_amplitude=0.1, drive_frequency=1.3)
    ax, spectrum = multiplier_axes(damped, 1.3, "1", "H,L,L")
    circles = [line for line in ax.get_lines() if line.get_gid() == PAIRING_CIRCLE_GID]
    assert len(circles) == 1 and circles[0].get_linestyle() == "--"
    x, y = circles[0].get_data()
    radius = np.exp(-gamma * spectrum.period / 2)
    np.testing.assert_allclose(np.hypot(x, y), radius, rtol=1e-12)
    assert "gamma" in circles[0].get_label()
    # the multipliers pair about it: each has a partner with lambda lambda' = r^2
    lam = np.asarray(spectrum.multipliers)
    products = np.abs(lam[:, None] * lam[None, :] - radius**2).min(axis=1)
    assert np.max(products) < 1e-8
    assert any(t.get_text() == circles[0].get_label() for t in ax.get_legend().get_texts())
    ax.figure.savefig(tmp_path / "damped.png")


def test_a_hamiltonian_orbit_has_only_the_unit_circle():
    from floquet_breathers.plotting.floquet import PAIRING_CIRCLE_GID

    ax, _ = multiplier_axes(LatticeParams(N=3, kappa=0.01), 0.98, "1", "st")
    assert not [line for line in ax.get_lines() if line.get_gid() == PAIRING_CIRCLE_GID]
    radii = [np.hypot(*line.get_data()) for line in ax.get_lines() if len(line.get_xdata()) > 2]
    assert len(radii) == 1 and np.allclose(radii[0], 1.0)


@pytest.mark.parametrize("command, flags, fix", [
    ("thermalize", ("--t-record", "30000", "--damping", "0.01"), "smaller --damping"),
    ("dispersion", ("--Omega", "0.5", "--t-record", "100", "--Q", "0.1"), "larger --Q")])
def test_a_thermal_run_damped_beyond_resolution_is_refused(capsys, tmp_path, command, flags,
                                                             fix):
    # its energy would fall by exp(-gamma t) below what the participation resolves
    path = tmp_path / "run.h5"
    target = "--out" if command == "thermalize" else "--save-run"
    code, _, err = run(capsys, command, "--N", "16", "--h", "2pi/16", "--t-therm", "0",
                       *flags, target, str(path), "--quiet")
    assert_refused(code, err, flags[-2], "exp(-gamma t)", fix)
    assert not path.exists()


def test_a_resumed_damped_run_keeps_its_damping_and_refuses_another(capsys, tmp_path,
                                                                   monkeypatch):
    import h5py

    from floquet_breathers.spectral.xtdft import XtdftAccumulator

    path = tmp_path / "run.h5"
    # interrupted at the record's first sample: the thermalization is its checkpoint
    argv = ["dispersion", *THERMAL, "--t-therm", "20", "--Omega", "0.5", "--save-run",
            str(path)]

    def interrupted(self, first, u):
        raise KeyboardInterrupt

    with monkeypatch.context() as patch:
        patch.setattr(XtdftAccumulator, "add", interrupted)
        code, _, err = run(capsys, *argv, "--damping", "0.02")
    assert code == 130, err
    with h5py.File(path) as f:
        assert f.attrs["run_status"].startswith("interrupted")
    code, _, err = run(capsys, "dispersion", "--resume", "--save-run", str(path), "--damping",
                       "0.03", "--quiet")
    assert_refused(code, err, "--resume", "another lattice")
    code, _, err = run(capsys, "dispersion", "--resume", "--save-run", str(path), "--quiet")
    assert code == 0, err
    rate, params = energy_decay_rate(path)
    assert params.damping == 0.02 and rate == pytest.approx(-0.02, rel=0.05)
