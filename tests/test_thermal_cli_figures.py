"""`dispersion` / `thermalize` commands and the dispersion / thermal figure modules."""

from __future__ import annotations

import json

import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.io import write_result
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.spectral.xtdft import DispersionMap
from floquet_breathers.thermal import ThermalRun

SMALL = ["--N", "24", "--t-therm", "50", "--t-record", "400", "--sample-dt", "0.5",
         "--dt", "0.25", "--no-progress"]


def run_cli(capsys, *argv):
    code = main(list(argv))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_dispersion_command_json_and_file(tmp_path, capsys):
    out = tmp_path / "map.h5"
    code, stdout, _ = run_cli(capsys, "dispersion", *SMALL, "--Omega", "0.1", "--json",
                              "--out", str(out), "--plot", str(tmp_path / "map.png"))
    assert code == 0
    summary = json.loads(stdout)
    assert summary["N"] == 24 and summary["potential"] == "linear"
    assert summary["delta"] == pytest.approx(0.05) and summary["h"] == pytest.approx(0.5)
    assert summary["band_weight_fraction"] > 0.5
    assert summary["band_weight_fraction"] > 3 * summary["control_weight_fraction"]
    dmap = DispersionMap.load(out)
    assert dmap.params.N == 24 and dmap.params.Omega == pytest.approx(0.1)
    assert dmap.metadata["seed"] == 0
    assert (tmp_path / "map.png").stat().st_size > 0


def test_dispersion_command_errors(capsys):
    code, _, err = run_cli(capsys, "dispersion", *SMALL, "--sample-dt", "3.0")
    assert code == 2 and "Nyquist" in err and "sample_dt <" in err
    code, _, err = run_cli(capsys, "dispersion", *SMALL[:-3], "--t-record", "30",
                           "--no-progress", "--Omega", "0.1")
    assert code == 2 and "modulation period" in err
    code, _, err = run_cli(capsys, "dispersion", *SMALL, "--theory", "exact", "--Omega", "0",
                           "--h", "1.0")
    assert code == 2 and "2 pi" in err


@pytest.mark.slow
def test_thermalize_command_noisy_breather(tmp_path, capsys):
    small = LatticeParams(N=16, Omega=0.049)
    u0 = np.zeros(16)
    u0[8] = 0.6
    breather = write_result(tmp_path / "b.h5", "Breather", {"u0": u0, "p0": np.zeros(16)},
                            small.to_dict())
    out = tmp_path / "run.h5"
    code, stdout, _ = run_cli(capsys, "thermalize", "--breather", str(breather), "--embed-N",
                              "40", "--core", "5", "--t-therm", "50", "--t-record", "200",
                              "--sample-dt", "1", "--dt", "0.1", "--json", "--out", str(out),
                              "--plot", str(tmp_path / "run.png"), "--no-progress")
    assert code == 0
    summary = json.loads(stdout)
    assert summary["N"] == 40 and summary["core_sites"] == 5
    assert summary["equilibrium_participation"] == 17.5
    run = ThermalRun.load(out)
    assert run.params.kappa == small.kappa and run.params.Omega == pytest.approx(0.049)
    assert run.initial.source == str(breather)
    assert np.mean(run.p0[~run.core] ** 2 / 2) == pytest.approx(0.002)


def test_thermalize_command_errors(tmp_path, capsys):
    code, _, err = run_cli(capsys, "thermalize", "--breather", str(tmp_path / "none.h5"),
                           "--no-progress")
    assert code == 2 and "no such file" in err
    code, _, err = run_cli(capsys, "thermalize", "--init", "random-positions",
                           "--kinetic-energy", "0.1", "--no-progress")
    assert code == 2 and "kinetic-energy" in err


def test_fig_mod_spt_quick_data():
    """Quick fig_mod_spt: most weight on the bands; exact Hill bands at least as good."""
    from floquet_breathers.paper.figures import fig_mod_spt

    data = fig_mod_spt.compute(True)
    assert data["intensity"].shape == (data["w"].size, 120)
    assert data["bands"].shape == (7, 120)
    assert data["band_weight_fraction"] > 0.5
    assert data["exact_band_weight_fraction"] >= data["band_weight_fraction"]
    assert data["band_weight_fraction"] > 3 * data["control_weight_fraction"]
    fig = fig_mod_spt.SPEC.plot(data)
    assert len(fig.axes) >= 1


def test_fig_thermalbreather_quick_data():
    """Quick noisy system: the breather core keeps most energy, outside P near (N-11)/2."""
    from floquet_breathers.paper.figures import fig_thermalbreather

    data = fig_thermalbreather.compute(True)
    assert data["source"].startswith("exact breather")
    assert data["target"] == pytest.approx(74.5)
    assert data["core_energy_fraction"] > 0.5
    assert abs(data["mean_P_record"] / data["target"] - 1) < 0.2
    fig_thermalbreather.SPEC.plot(data)
