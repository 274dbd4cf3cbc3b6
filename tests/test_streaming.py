"""Streamed runs: the same samples as in memory, bounded memory, a journal whose
checkpoints survive kill -9 and a resume that ends bit-identical to an uninterrupted run."""

from __future__ import annotations

import json
import os
import signal
import tracemalloc

import h5py
import numpy as np
import pytest
from kill_helpers import (
    committed_segments,
    datasets,
    run_in_process,
    run_whole_and_killed,
    start_command,
    wait_exit,
    wait_for_segments,
)

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import Trajectory, integrate, integrate_stream
from floquet_breathers.integrators.stream import TrajectoryWriter
from floquet_breathers.io.lock import lock_path_of
from floquet_breathers.io.stream import journal_path
from floquet_breathers.model import LatticeParams
from floquet_breathers.thermal.observables import energy_centre, participation

SERIES = ("times", "u", "p", "local_energies", "H", "K", "E")


def _lattice(n=24):
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=2 * np.pi / n)
    rng = np.random.default_rng(4)
    return params, rng.uniform(-0.5, 0.5, n), rng.uniform(-0.1, 0.1, n)


def _run(params):
    return {"scheme": "srkn14a", "dt": 0.1, "t0": 0.0, "t_final": 60.0, "sample_every": 3}


@pytest.mark.parametrize("block_rows", [1, 7, None])
def test_streamed_and_in_memory_runs_give_identical_samples(tmp_path, block_rows):
    params, u0, p0 = _lattice()
    memory = integrate(params, u0, p0, 60.0, 0.1, sample_every=3)
    memory.save(tmp_path / "memory.h5")
    writer = TrajectoryWriter(params, tmp_path / "stream.h5", _run(params), buffer_bytes=3000)
    done = integrate_stream(params, u0, p0, 60.0, 0.1, writer, sample_every=3,
                            block_rows=block_rows)
    writer.finish(done)
    assert writer.writer.checkpoints > 2  # the small buffer forced several checkpoints
    with h5py.File(tmp_path / "memory.h5") as a, h5py.File(tmp_path / "stream.h5") as b:
        for name in SERIES:
            assert np.array_equal(a[name][()], b[name][()]), name
    back = Trajectory.load(tmp_path / "stream.h5")
    assert back.status == "ok" and back.n_steps == memory.n_steps
    assert done.max_relative_k_error == memory.max_relative_k_error


def test_site_range_and_observables_without_u_and_p(tmp_path):
    params, u0, p0 = _lattice()
    memory = integrate(params, u0, p0, 60.0, 0.1, sample_every=3)
    writer = TrajectoryWriter(params, tmp_path / "obs.h5", _run(params), save=("e", "H"),
                              sites=(5, 9), observables={"P": participation,
                                                          "energy_centre": energy_centre})
    writer.finish(integrate_stream(params, u0, p0, 60.0, 0.1, writer, sample_every=3))
    e = memory.local_energies()
    with h5py.File(tmp_path / "obs.h5") as f:
        assert "u" not in f and "p" not in f and "K" not in f
        assert np.array_equal(f["local_energies"][()], e[:, 5:9])
        assert np.array_equal(f["n"][()], np.arange(5, 9))
        assert np.allclose(f["P"][()], participation(e), rtol=1e-14)
        assert np.allclose(f["energy_centre"][()], energy_centre(e), rtol=1e-14)
        assert np.array_equal(f["H"][()], memory.hamiltonian)


def test_energy_centre_follows_a_localized_energy_across_the_seam():
    e = np.zeros((3, 10))
    e[0, 2] = 1.0
    e[1, [9, 0]] = 1.0  # either side of the seam: centre at 9.5
    e[2, 4:7] = [1.0, 2.0, 1.0]
    assert energy_centre(e) == pytest.approx([2.0, 9.5, 5.0])
    assert energy_centre(e[2:], periodic=False) == pytest.approx([5.0])


class _Nothing:
    def write(self, block, state):
        pass


def test_peak_memory_does_not_grow_with_the_run_length():
    """tracemalloc peak of a streamed run (no file): the block buffers, not the samples."""
    params, u0, p0 = _lattice(2000)
    peaks = []
    for t_final in (20.0, 200.0):
        tracemalloc.start()
        integrate_stream(params, u0, p0, t_final, 0.1, _Nothing(), sample_every=1,
                         block_rows=16)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    samples_bytes = 2000 * 8 * 2 * 2001  # what keeping u and p of the long run would take
    assert peaks[1] < 1.2 * peaks[0] + 2**20
    assert peaks[1] < samples_bytes / 10


ARGS = ["simulate", "--N", "64", "--kappa", "0.1", "--Omega", "0.05", "--h", "2pi/64",
        "--t-final", "8000", "--dt", "0.05", "--sample-every", "40", "--no-progress",
        "--checkpoint-every", "0.01", "--threads", "1"]


@pytest.mark.faults
def test_kill_9_then_resume_ends_bit_identical(tmp_path):
    """Killed once its journal lists two checkpoints: no result file yet, the journal
    resumes to a file equal to the uninterrupted run's, dataset for dataset."""
    _, cut = run_whole_and_killed(ARGS, tmp_path)
    assert not cut.exists() and committed_segments(cut) >= 2
    code, out, err = run_in_process(["simulate", "--out", str(cut), "--resume", "--json",
                                     "--no-progress", "--threads", "1"])
    assert code == 0, err
    assert "continuing" in err and "took over the stale lock" in err
    assert json.loads(out)["status"] == "ok"
    assert not journal_path(cut).exists() and not lock_path_of(cut).exists()
    full, resumed = datasets(tmp_path / "full.h5"), datasets(cut)
    assert full.keys() == resumed.keys() and full["u"].shape[0] == 4001
    for name in full:
        assert np.array_equal(full[name], resumed[name]), name
    with h5py.File(tmp_path / "full.h5") as a, h5py.File(cut) as b:
        assert a.attrs["run_status"] == b.attrs["run_status"] == "ok"
        assert a["checkpoint"].attrs["energy"] == b["checkpoint"].attrs["energy"]


@pytest.mark.faults
def test_ctrl_c_keeps_the_samples_and_says_how_to_resume(tmp_path):
    cut, err = tmp_path / "cut.h5", tmp_path / "err.txt"
    pid = start_command([*ARGS, "--out", str(cut)], stderr=err)
    assert wait_for_segments(cut, pid, 2)
    os.kill(pid, signal.SIGINT)
    assert wait_exit(pid) == 130
    assert err.read_text().strip().splitlines()[-1].startswith(f"interrupted; kept {cut}")
    run = Trajectory.load(cut)  # the file of the samples so far, and the journal kept
    assert run.status.startswith("interrupted at t = ") and "--resume" in run.status
    assert run.times.size > 1 and np.isfinite(run.u).all()
    assert committed_segments(cut) >= 2
    # a new run into the same file would lose the stopped one: refused
    code, _, text = run_in_process([*ARGS, "--out", str(cut)])
    assert code == 2 and f"{journal_path(cut)} holds a run stopped at t = " in text
    assert "--resume" in text and len(text.strip().splitlines()) == 1


def test_resume_refusals(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--N", "16", "--t-final", "10", "--out", "done.h5",
                 "--quiet"]) == 0
    capsys.readouterr()
    assert main(["simulate", "--out", "done.h5", "--resume", "--quiet"]) == 2
    assert "holds a finished run" in capsys.readouterr().err
    assert main(["simulate", "--out", "none.h5", "--resume", "--quiet"]) == 2
    assert "no such file to resume" in capsys.readouterr().err
    assert main(["simulate", "--resume", "--quiet"]) == 2
    assert "--resume" in capsys.readouterr().err
    with h5py.File("done.h5", "r+") as f:
        f.attrs["run_status"] = "interrupted at t = 5"
    assert main(["simulate", "--out", "done.h5", "--resume", "--N", "17", "--quiet"]) == 2
    assert "another lattice" in capsys.readouterr().err


def test_the_command_streams_only_what_is_asked(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["simulate", "--N", "32", "--t-final", "50", "--out", "obs.h5", "--save", "H,K",
                 "--observables", "P,energy_centre", "--sample-dt", "0.5", "--json",
                 "--quiet"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "ok" and summary["max_relative_K_error"] < summary["tol"]
    with h5py.File("obs.h5") as f:
        assert sorted(k for k in f if k in ("u", "p", "local_energies")) == []
        assert f["P"].shape == f["H"].shape == f["times"].shape
        assert np.allclose(np.diff(f["times"][()]), 0.5, rtol=0.2)
