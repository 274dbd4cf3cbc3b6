"""The damping and drive flags of ``simulate`` and ``params``: refusals (exit 2, one line
naming the flag, nothing written), result files that record them, and the lab conversion
of a quality factor and a base acceleration."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.io import read_result
from floquet_breathers.model.lab import LabParameters, scale
from floquet_breathers.model.params import LatticeParams


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("flags, words", [
    (["--damping", "-0.1"], "--damping"),
    (["--damping", "0.1", "--Q", "20"], "--damping and --Q"),
    (["--drive-amplitude", "0.1"], "--drive-frequency must be > 0"),
    (["--drive-amplitude", "0.1", "--drive-frequency", "1", "--drive-profile", "site:16"],
     "site:16: K must be a site 0..15"),
    (["--drive-profile", "site:two"], "K must be a site index"),
    (["--drive-profile", "no-such-file.txt"], "none of uniform, staggered, site:K"),
    (["--Q", "0"], "--Q"),
    (["--drive-frequency", "nan"], "--drive-frequency"),
])
def test_simulate_refuses_bad_damping_and_drive_before_computing(capsys, tmp_path, flags,
                                                                 words):
    out = tmp_path / "run.h5"
    code, stdout, err = run(capsys, "simulate", "--N", "16", "--t-final", "5", "--out",
                            str(out), *flags)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and words in lines[0], err
    assert "Traceback" not in err and not out.exists() and stdout == ""


def test_profile_file_of_another_length_is_refused(capsys, tmp_path):
    profile = tmp_path / "profile.txt"
    np.savetxt(profile, np.ones((5, 2)))
    code, _, err = run(capsys, "simulate", "--N", "16", "--t-final", "5", "--drive-amplitude",
                       "0.1", "--drive-frequency", "1", "--drive-profile", str(profile))
    assert code == 2 and "need 16 rows" in err and len(err.strip().splitlines()) == 1


def test_simulate_records_damping_and_drive_and_decays(capsys, tmp_path):
    profile = tmp_path / "profile.txt"
    weights = np.linspace(0.0, 1.0, 8)
    np.savetxt(profile, np.column_stack([weights, np.arange(8) * 0.5]))
    out = tmp_path / "run.h5"
    code, stdout, err = run(capsys, "simulate", "--N", "8", "--t-final", "40", "--dt", "0.1",
                            "--damping", "0.05", "--drive-amplitude", "0.01",
                            "--drive-frequency", "0.9", "--drive-profile", str(profile),
                            "--out", str(out), "--json", "--quiet")
    assert code == 0, err
    summary = json.loads(stdout)
    assert summary["status"] == "ok" and summary["max_relative_K_error"] < 1e-8
    assert summary["H_final"] < 0.5 * summary["H_initial"]  # the damping took energy
    _, stored, _ = read_result(out)
    params = LatticeParams.from_dict(stored)
    assert params.damping == 0.05 and params.drive_profile == "custom"
    assert np.allclose(params.drive_amplitudes, 0.01 * weights)
    assert np.allclose(params.drive_site_phases, np.arange(8) * 0.5)
    # --init from that file keeps its damping and drive unless a flag overrides them
    again = tmp_path / "again.h5"
    code, _, err = run(capsys, "simulate", "--init", str(out), "--t-final", "5", "--dt", "0.1",
                       "--Q", "40", "--out", str(again), "--quiet")
    assert code == 0, err
    _, stored, _ = read_result(again)
    continued = LatticeParams.from_dict(stored)
    assert continued.quality_factor == 40 and continued.damping == 0.0
    assert continued.drive_profile == "custom" and continued.drive_frequency == 0.9


def test_lab_quality_factor_and_base_acceleration_scale():
    lab = LabParameters(Q=150.0, base_acceleration=0.8, drive_frequency=240.0, drive_phase=0.3)
    model = scale(lab)
    assert model.gamma == pytest.approx(lab.omega_00 / 150.0 * model.tau)
    # the base acceleration in scaled units: a0 tau^2 / sigma
    assert model.drive_amplitude == pytest.approx(0.8 * model.tau**2 / model.sigma)
    assert model.drive_frequency == pytest.approx(240.0 * model.tau)
    assert model.drive_phase == pytest.approx(0.3 + math.pi)
    lattice = model.lattice(N=8)
    assert lattice.is_damped and lattice.is_driven
    assert np.allclose(lattice.gamma, model.gamma)


def test_params_prints_scaled_damping_and_drive(capsys):
    code, out, err = run(capsys, "params", "--Q", "200", "--drive-amplitude", "0.5",
                         "--drive-frequency", "230", "--json")
    assert code == 0, err
    scaled = json.loads(out)["scaled"]
    model = scale(LabParameters(Q=200.0, base_acceleration=0.5, drive_frequency=230.0))
    assert scaled["gamma"] == pytest.approx(model.gamma)
    assert scaled["drive_amplitude"] == pytest.approx(model.drive_amplitude)
    code, out, _ = run(capsys, "params", "--Q", "200", "--drive-amplitude", "0.5",
                       "--drive-frequency", "230")
    assert code == 0 and f"--damping {model.gamma!r}" in out
    code, _, err = run(capsys, "params", "--Q", "200", "--damping", "1")
    assert code == 2 and "--damping and --Q" in err
