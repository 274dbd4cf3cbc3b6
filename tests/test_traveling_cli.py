"""The ``traveling`` command: JSON fields, files, seeds, the commensurate-set helper, refused
input (exit 2, nothing written), and traveling breathers in ``simulate`` / ``thermalize``."""

from __future__ import annotations

import json

import h5py
import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.orbits import TravelingBreather, load_orbit, traveling_residual

FIELDS = ("u0", "p0", "T_F", "Omega", "h", "step", "m_b", "m_m", "V_b", "omega_F", "omega_i",
          "residual", "iterations", "singular_values", "multipliers", "krein",
          "max_abs_multiplier", "stability", "stability_tolerance", "energy", "participation",
          "core_amplitude", "wing_amplitude", "params")
EXAMPLE = ["traveling", "--N", "32", "--kappa", "0.1", "--h", "2pi/32", "--step", "1", "--mb",
           "9", "--mm", "0", "--TF", "57.84785"]


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.fixture(scope="module")
def surfing_file(tmp_path_factory):
    """The issue's example: surfing at the modulation minimum, d2 = 0.4."""
    folder = tmp_path_factory.mktemp("trav")
    path = folder / "t.h5"
    code = main([*EXAMPLE, "--d2", "0.4", "--centre-at", "min", "--json", "--out", str(path),
                 "--plot", str(folder / "t.png")])
    assert code == 0
    return path


def test_example_json_holds_every_field(capsys, tmp_path):
    out = tmp_path / "free.h5"
    code, stdout, _ = run(capsys, *EXAMPLE, "--d2", "0", "--json", "--out", str(out))
    assert code == 0
    report = json.loads(stdout)
    for name in FIELDS:
        assert name in report, name
    assert report["converged"] and report["residual"] < 1e-12
    assert report["step"] == 1 and report["m_b"] == 9 and report["T_F"] == 57.84785
    assert report["omega_i"] == pytest.approx(2 * np.pi * 9 / 57.84785)
    assert report["V_b"] == pytest.approx(1 / 57.84785)
    assert report["h"] == pytest.approx(2 * np.pi / 32)
    assert len(report["multipliers"]) == 64 and len(report["multipliers"][0]) == 2
    assert report["params"]["kappa"] == 0.1 and report["params"]["N"] == 32
    assert report["near_null"] == 2 and report["wing_amplitude"] < 0.05
    orbit = TravelingBreather.load(out)
    assert np.array_equal(orbit.u0, np.array(report["u0"]))
    assert orbit.stability == report["stability"]


def test_surfing_example_file_plot_and_reseed(surfing_file, capsys):
    orbit = load_orbit(surfing_file)
    assert isinstance(orbit, TravelingBreather) and orbit.params.d2 == 0.4
    assert orbit.stability == "stable" and orbit.problem.is_surfing
    r, _ = traveling_residual(orbit.problem, orbit.state, orbit.n_steps, jacobian=False)
    assert np.max(np.abs(r)) < 1e-12
    assert surfing_file.with_name("t.png").stat().st_size > 10_000
    code, stdout, _ = run(capsys, *EXAMPLE, "--d2", "0.4", "--from", str(surfing_file),
                          "--json", "--no-spectrum")
    report = json.loads(stdout)
    assert code == 0 and report["iterations"] == 0 and report["stability"] is None


def test_simulate_and_thermalize_take_a_traveling_breather(surfing_file, capsys, tmp_path):
    out = tmp_path / "run.h5"
    code, stdout, _ = run(capsys, "simulate", "--init", str(surfing_file), "--t-final", "60",
                          "--json", "--no-progress", "--out", str(out))
    assert code == 0 and json.loads(stdout)["max_relative_K_error"] < 1e-10
    with h5py.File(out) as handle:  # the orbit's own lattice, not the model flags' N = 128
        assert handle.attrs["param_N"] == 32 and handle.attrs["param_d2"] == 0.4
        assert handle.attrs["param_h"] == pytest.approx(2 * np.pi / 32)
    code, stdout, _ = run(capsys, "thermalize", "--breather", str(surfing_file), "--embed-N",
                          "64", "--core", "11", "--t-therm", "20", "--t-record", "100",
                          "--sample-dt", "1", "--json", "--no-progress")
    assert code == 0 and json.loads(stdout)["N"] == 64


def test_list_sets_helper(capsys):
    code, stdout, _ = run(capsys, "traveling", "--list-sets", "--Vb", "0.0173", "--omega-i",
                          "0.977", "--Omega", "0.0034", "--h", "2pi/32", "--json")
    assert code == 0
    sets = json.loads(stdout)["sets"]
    assert sets[0]["step"] == 1 and sets[0]["m_b"] == 9 and sets[0]["m_m"] == 0
    assert sets[0]["Omega"] == pytest.approx(0.0034)


@pytest.mark.parametrize("argv, message", [
    (["--h", "0.3"], "--h: h = 0.3 is not of the form 2 pi j/N"),
    (["--step", "1.5"], "argument --step: '1.5' is not a whole number"),
    (["--mb", "0"], "argument --mb: 0 is out of range; need an integer >= 1"),
    (["--Omega", "0.1"], "violate Lemma 1"),
    (["--omega-i", "0.9"], "drop --omega-i"),
    (["--dt-max", "0"], "argument --dt-max: 0 is out of range"),
    (["--seed", "auto"], "--seed is the random seed of simulate and thermalize"),
])
def test_bad_input_is_refused_before_computing(argv, message, capsys, tmp_path):
    base = dict(zip(EXAMPLE[1::2], EXAMPLE[2::2], strict=True))
    base.update(dict(zip(argv[::2], argv[1::2], strict=True)))
    flags = [x for kv in base.items() for x in kv]
    out = tmp_path / "never.h5"
    code, stdout, err = run(capsys, "traveling", *flags, "--out", str(out))
    assert code == 2 and message in err and not out.exists() and stdout == ""
    assert err.count("\n") == 1 and "Traceback" not in err


def test_non_finite_spectrum_writes_no_orbit_file(monkeypatch, capsys, tmp_path):
    """Multipliers that are not finite are numerical trouble (exit 2, one line), and no orbit
    file is written as if the run were good."""
    import dataclasses

    import floquet_breathers.continuation as continuation

    real = continuation.traveling_spectrum

    def overflowing(orbit):
        spectrum = real(orbit)
        return dataclasses.replace(spectrum, multipliers=np.full_like(spectrum.multipliers,
                                                                      np.nan))

    monkeypatch.setattr(continuation, "traveling_spectrum", overflowing)
    out = tmp_path / "t.h5"
    code, stdout, err = run(capsys, *EXAMPLE, "--d2", "0", "--json", "--out", str(out),
                            "--quiet")
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 2 and stdout == "" and len(lines) == 1, err
    assert lines[0].startswith("error: the orbit holds non-finite numbers (multipliers")
    assert not out.exists()
