"""What the command line takes from files: seed files supply their parameters unless a
flag is given, ``continue --resume`` keeps the stored options, ``reproduce`` reuses only
data made in the same mode by the same code; and a closed output pipe is no traceback."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.figure import Figure

from floquet_breathers.cli.main import main
from floquet_breathers.continuation import Branch
from floquet_breathers.integrators import Trajectory
from floquet_breathers.orbits import Breather
from floquet_breathers.paper import datafile
from floquet_breathers.paper import reproduce as rep
from floquet_breathers.paper.registry import FigureSpec

EXE = str(Path(sys.executable).with_name("floquet-breathers"))


def _json(capsys, argv):
    code = main(argv)
    captured = capsys.readouterr()
    return code, json.loads(captured.out), captured.err


def test_breather_from_a_file_finds_the_same_orbit(tmp_path, capsys):
    out = tmp_path / "b.h5"
    code, first, _ = _json(capsys, ["breather", "--ratio", "10", "--code", "1,0,-1",
                                    "--modulation-phase", "pi", "--family", "quad", "--wb",
                                    "0.97", "--N", "14", "--out", str(out), "--json",
                                    "--no-spectrum"])
    assert code == 0 and first["converged"]
    # no flag but --from: every value comes from the file, Newton has nothing to do
    code, again, err = _json(capsys, ["breather", "--from", str(out), "--json",
                                      "--no-spectrum"])
    assert code == 0 and again["iterations"] == 0
    for key in ("wb", "ratio", "family", "coding", "N", "modulation_phase", "energy"):
        assert again[key] == first[key], key
    assert "from --from" in err and "coding 1,0,-1" in err and "wb = 0.97" in err
    # a flag given explicitly wins over the file, and the note says so
    code, other, err = _json(capsys, ["breather", "--from", str(out), "--kappa", "0.006",
                                      "--json", "--no-spectrum"])
    assert code == 0 and other["converged"] and other["params"]["kappa"] == 0.006
    assert "overridden by --kappa" in err
    assert other["energy"] != first["energy"]


def test_simulate_init_takes_the_lattice_of_the_file_and_continues_a_run(tmp_path, capsys):
    breather = tmp_path / "b.h5"
    assert main(["breather", "--ratio", "10", "--N", "12", "--out", str(breather),
                 "--no-spectrum", "--quiet"]) == 0
    capsys.readouterr()
    b = Breather.load(breather)
    code, summary, err = _json(capsys, ["simulate", "--init", str(breather), "--t-final",
                                        str(b.period), "--dt", str(b.period / b.n_steps),
                                        "--sample-every", str(b.n_steps), "--out",
                                        str(tmp_path / "run.h5"), "--json"])
    assert code == 0 and "took N" in err
    run = Trajectory.load(tmp_path / "run.h5")
    assert run.params.N == 12 and run.params.Omega == b.Omega and run.params.kappa == b.params.kappa
    # one common period of the breather's lattice brings the breather back to its start
    assert np.max(np.abs(run.u[-1] - b.u0)) < 1e-8 and np.max(np.abs(run.p[-1] - b.p0)) < 1e-8
    # a trajectory file is continued from its last sample and time
    code, more, _ = _json(capsys, ["simulate", "--init", str(tmp_path / "run.h5"), "--t-final",
                                   "5", "--json", "--out", str(tmp_path / "more.h5")])
    assert code == 0
    assert Trajectory.load(tmp_path / "more.h5").times[0] == run.times[-1]


def test_resume_keeps_the_stored_options_unless_given(tmp_path, capsys):
    out = tmp_path / "b.h5"
    assert main(["continue", "--ratio", "1/2", "--wb-stop", "0.97", "--step", "0.005",
                 "--max-background", "0.5", "--no-spectrum", "--dt-max", "0.04", "--out",
                 str(out), "--quiet"]) == 0
    stored = Branch.load(out).options
    capsys.readouterr()
    code, data, err = _json(capsys, ["continue", "--resume", "--out", str(out), "--wb-stop",
                                     "0.96", "--json"])
    assert code == 0 and data["points"] == 5
    assert Branch.load(out).options == stored  # no default replaced the stored options
    assert all(v is None for v in data["max_abs"])  # still no spectrum
    code, data, err = _json(capsys, ["continue", "--resume", "--out", str(out), "--wb-stop",
                                     "0.955", "--step", "0.0025", "--json"])
    assert code == 0
    resumed = Branch.load(out).options
    assert resumed.step == 0.0025 and resumed.max_background == 0.5
    assert resumed.shooting.dt_max == 0.04 and not resumed.spectrum
    assert "except --step" in err
    code = main(["continue", "--resume", "--out", str(out), "--kappa", "0.01"])
    assert code == 2 and "--kappa" in capsys.readouterr().err


@pytest.mark.app
def test_reproduce_recomputes_data_of_another_mode_or_code(tmp_path, monkeypatch):
    calls: list[bool] = []

    def compute(quick: bool) -> dict:
        calls.append(quick)
        return {"x": np.linspace(0, 1 if quick else 2, 5)}

    def plot(data: dict) -> Figure:
        fig = Figure()
        fig.add_subplot().plot(data["x"])
        return fig

    monkeypatch.setattr(rep, "registered_specs",
                        lambda: {"fig_a": FigureSpec("fig_a", "a", compute, plot)})
    assert rep.reproduce(tmp_path, quick=True)[0].status == "made"
    assert rep.reproduce(tmp_path, quick=True)[0].status == "reused"
    full = rep.reproduce(tmp_path, quick=False)[0]
    assert full.status == "made" and "made in quick mode, this run is full" in full.note
    assert datafile.load_figure_data(full.data_path)["x"][-1] == 2.0
    monkeypatch.setattr(datafile, "current_code_version", lambda: "9.9 git feedbeef")
    again = rep.reproduce(tmp_path, quick=False)[0]
    assert again.status == "made" and "this is 9.9 git feedbeef" in again.note
    assert calls == [True, False, False]


def test_reproduce_refuses_non_finite_figure_data(tmp_path, monkeypatch):
    spec = FigureSpec("fig_bad", "bad", lambda quick: {"x": np.array([1.0, math.inf])},
                      lambda data: Figure())
    monkeypatch.setattr(rep, "registered_specs", lambda: {"fig_bad": spec})
    outcome = rep.reproduce(tmp_path)[0]
    assert outcome.status.startswith("failed") and "non-finite" in outcome.status
    assert not outcome.data_path.exists()


def test_corrupt_panorama_spec_is_named(tmp_path, capsys):
    folder = tmp_path / "pan"
    folder.mkdir()
    (folder / "panorama.json").write_text("{not json")
    assert main(["panorama", "--out", str(folder), "--mm", "5", "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert f"{folder / 'panorama.json'} is not a readable panorama spec" in err


@pytest.mark.faults
def test_a_closed_pipe_ends_quietly_after_the_files_are_written(tmp_path):
    plot = tmp_path / "bands.png"
    done = subprocess.run(f"{EXE} bands --nq 3001 --table --plot {plot} | head -n 2",
                          shell=True, capture_output=True, text=True, timeout=120)
    assert "Traceback" not in done.stderr and "BrokenPipe" not in done.stderr
    assert len(done.stdout.splitlines()) == 2
    assert plot.read_bytes()[:4] == b"\x89PNG"
