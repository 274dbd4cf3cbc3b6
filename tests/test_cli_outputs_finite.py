"""Every file kind the command line writes holds only finite numbers, or the command
failed (exit 2) - also its JSON output; a blow-up keeps the finite part with its status."""

from __future__ import annotations

import json
import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import Trajectory

#: Scalar attributes that the library writes as NaN for "not applicable": the distance of
#: the extended system's +1 pair in a spectrum computed without it, sigma_min of a
#: Fourier solution (no shooting matrix), the kinetic energy of an initial draw that did
#: not impose one (and its amplitude when it did).  No dataset and no other attribute may
#: be non-finite.
NOT_APPLICABLE = {"extended_unit_distance", "sigma_min", "init_kinetic_energy",
                  "init_amplitude"}


def nonfinite_in_file(path: Path) -> list[str]:
    bad = []
    with h5py.File(path) as handle:
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and obj.dtype.kind in "fc":
                if not np.all(np.isfinite(obj[()])):
                    bad.append(f"dataset {name}")
        handle.visititems(visit)
        for key, value in handle.attrs.items():
            if isinstance(value, float | np.floating) and not math.isfinite(value):
                if key not in NOT_APPLICABLE:
                    bad.append(f"attribute {key}")
            elif isinstance(value, str | bytes) and key.endswith("_json"):
                text = value.decode() if isinstance(value, bytes) else value
                if "NaN" in text or "Infinity" in text:
                    bad.append(f"attribute {key}")
    return bad


def strict_json(text: str):
    def refuse(name):
        raise AssertionError(f"non-finite number {name} in the JSON output")
    return json.loads(text, parse_constant=refuse)


RUNS = {
    "simulate": ["simulate", "--N", "16", "--Omega", "0.05", "--h", "2pi/16", "--t-final",
                 "20", "--out", "sim.h5", "--plot", "sim.png", "--json"],
    "breather": ["breather", "--ratio", "10", "--N", "12", "--extended", "--out", "b.h5",
                 "--plot", "b.png", "--json"],
    "fourier": ["breather", "--ratio", "2", "--N", "12", "--method", "fourier", "--out",
                "bf.h5", "--json"],
    "continue": ["continue", "--ratio", "1", "--wb-stop", "0.97", "--step", "0.005", "--out",
                 "c.h5", "--plot", "c.png", "--json"],
    "continue-arclength": ["continue", "--ratio", "1/2", "--wb-start", "0.965", "--wb-stop",
                           "0.975", "--step", "0.005", "--predictor", "arclength", "--out",
                           "ca.h5", "--plot", "ca.png", "--json"],
    "stability-map": ["stability-map", "--values", "0.965:0.975:3", "--second-values",
                      "0.5:0.7:2", "--N", "12", "--workers", "0", "--out", "smap", "--plot",
                      "smap.png", "--json"],
    "continue-no-spectrum": ["continue", "--ratio", "1", "--wb-stop", "0.97", "--step",
                             "0.005", "--no-spectrum", "--json"],
    "panorama": ["panorama", "--mm", "5,10", "--wb-min", "0.975", "--wb-max", "0.985",
                 "--step", "0.005", "--workers", "0", "--out", "pan", "--plot", "pan.png",
                 "--json"],
    "bands": ["bands", "--Omega", "0.3", "--h", "0.5", "--nq", "21", "--out", "bands.h5",
              "--plot", "bands.png", "--json"],
    "dispersion": ["dispersion", "--N", "32", "--h", "2pi*4/32", "--t-therm", "50",
                   "--t-record", "400", "--out", "map.h5", "--save-run", "drun.h5", "--plot",
                   "map.png", "--json"],
    "thermalize": ["thermalize", "--N", "30", "--t-therm", "50", "--t-record", "100", "--out",
                   "th.h5", "--plot", "th.png", "--json"],
    "params": ["params", "--json"],
    "reproduce": ["reproduce", "--quick", "--only", "fig_phononL3", "--out", "figs", "--json"],
}


#: Runs of another kind than a unit test: a panorama (slow), a reproduction (app).
KINDS = {"panorama": pytest.mark.slow, "reproduce": pytest.mark.app}


@pytest.mark.slow
@pytest.mark.parametrize("name", [pytest.param(n, marks=KINDS.get(n, ())) for n in sorted(RUNS)])
def test_files_and_json_hold_only_finite_numbers(name, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main([*RUNS[name], "--quiet"])
    out = capsys.readouterr().out
    assert code == 0
    strict_json(out)
    written = sorted(tmp_path.rglob("*.h5"))
    assert written or name in ("params", "continue-no-spectrum")
    for path in written:
        assert nonfinite_in_file(path) == [], path
    for png in tmp_path.rglob("*.png"):
        assert png.read_bytes()[:4] == b"\x89PNG"


def test_thermalize_with_a_breather_file(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["breather", "--ratio", "10", "--out", "b.h5", "--quiet"]) == 0
    capsys.readouterr()
    assert main(["thermalize", "--breather", "b.h5", "--embed-N", "40", "--t-therm", "20",
                 "--t-record", "50", "--out", "noisy.h5", "--json"]) == 0
    captured = capsys.readouterr()
    assert strict_json(captured.out)["N"] == 40
    assert "took kappa, d0, d2" in captured.err  # the lattice of the file, N = --embed-N
    assert nonfinite_in_file(tmp_path / "noisy.h5") == []


def test_a_blow_up_fails_and_keeps_only_the_finite_samples(tmp_path, monkeypatch, capsys):
    """Sites started beyond the barrier of the soft phi^4 well escape to infinity."""
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", "--N", "16", "--potential", "phi4(beta=-1)", "--amplitude", "3",
                 "--sample-every", "2", "--t-final", "20", "--out", "run.h5", "--plot",
                 "run.png", "--json", "--quiet"])
    captured = capsys.readouterr()
    assert code == 2
    assert captured.err.startswith("error: blow-up") and "kept the" in captured.err
    assert strict_json(captured.out)["status"].startswith("blow-up")
    assert nonfinite_in_file(tmp_path / "run.h5") == []
    run = Trajectory.load(tmp_path / "run.h5")
    assert run.status.startswith("blow-up") and np.isfinite(run.hamiltonian).all()
    assert not (tmp_path / "run.png").exists()


def test_a_step_beyond_the_stability_limit_is_refused_before_computing(tmp_path, monkeypatch,
                                                                       capsys):
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", "--N", "16", "--kappa", "1e6", "--t-final", "20", "--dt", "0.05",
                 "--out", "run.h5", "--json", "--quiet"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert "beyond the stability limit" in captured.err and "omega_max = 2000" in captured.err
    assert list(tmp_path.iterdir()) == []


def test_an_overflowing_energy_with_a_finite_state_is_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main(["simulate", "--N", "16", "--amplitude", "1e200", "--t-final", "20", "--json",
                 "--out", "f.h5"])
    captured = capsys.readouterr()
    assert code == 2 and captured.out == ""
    assert "initial energy is not finite" in captured.err
    assert list(tmp_path.iterdir()) == []
