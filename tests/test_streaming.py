"""Streamed runs: the same samples as in memory, bounded memory, checkpoints that survive
kill -9 and a resume that ends bit-identical to an uninterrupted run."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import h5py
import numpy as np
import pytest

from floquet_breathers.cli.main import main
from floquet_breathers.integrators import Trajectory, integrate, integrate_stream
from floquet_breathers.integrators.stream import TrajectoryWriter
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


def _exe() -> str:
    return str(Path(sys.executable).with_name("floquet-breathers"))


ARGS = ["simulate", "--N", "1000", "--kappa", "0.1", "--Omega", "0.05", "--h", "2pi/1000",
        "--t-final", "6000", "--dt", "0.1", "--sample-every", "10", "--no-progress",
        "--checkpoint-every", "0.5"]


def _wait_for_a_checkpoint(path: Path, process: subprocess.Popen) -> None:
    """Wait until the file has changed at least 0.6 s after it appeared (a checkpoint with
    samples, not the creation and the checkpoint of sample 0) and then stayed unchanged
    for 0.1 s (the checkpoint written, the run computing)."""
    deadline = time.monotonic() + 120
    born = last = None
    changed = 0.0
    while True:
        assert process.poll() is None, "the run ended before it was stopped"
        assert time.monotonic() < deadline
        if path.exists():
            stamp = path.stat().st_mtime
            if born is None:
                born = stamp
            if stamp != last:
                last, changed = stamp, time.monotonic()
            elif stamp - born > 0.6 and time.monotonic() - changed > 0.1:
                return
        time.sleep(0.01)


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # test runners may start us with it ignored


def run_whole_and_killed(args: list[str], folder: Path
                         ) -> tuple[subprocess.CompletedProcess, Path]:
    """Run the command ``args`` to its end into ``folder/full.h5``, and again into
    ``folder/cut.h5`` killed with SIGKILL after its first checkpoint; returns the whole
    run and the cut file."""
    full = subprocess.run([_exe(), *args, "--out", str(folder / "full.h5")],
                          capture_output=True, text=True, timeout=600)
    assert full.returncode == 0, full.stderr
    cut = folder / "cut.h5"
    process = subprocess.Popen([_exe(), *args, "--out", str(cut)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    try:
        _wait_for_a_checkpoint(cut, process)
        os.kill(process.pid, signal.SIGKILL)
    finally:
        process.wait(timeout=60)
    return full, cut


def test_kill_9_then_resume_ends_bit_identical(tmp_path):
    full, cut = run_whole_and_killed(ARGS, tmp_path)
    with h5py.File(cut) as f:  # a valid file holding everything to its checkpoint
        kept = f["u"].shape[0]
        assert f.attrs["run_status"].startswith("running")
        assert 1 < kept < 6001 and f["checkpoint"].attrs["rows"] == kept
    resumed = subprocess.run([_exe(), "simulate", "--out", str(cut), "--resume", "--json",
                              "--no-progress"], capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert "continuing" in resumed.stderr and "took over the stale lock" in resumed.stderr
    assert json.loads(resumed.stdout)["status"] == "ok"
    with h5py.File(tmp_path / "full.h5") as a, h5py.File(cut) as b:
        assert a["u"].shape[0] == 6001
        for name in (*SERIES, "checkpoint/u", "checkpoint/p"):
            assert np.array_equal(a[name][()], b[name][()]), name
        assert a.attrs["run_status"] == b.attrs["run_status"] == "ok"
        assert a["checkpoint"].attrs["energy"] == b["checkpoint"].attrs["energy"]


def test_ctrl_c_keeps_the_samples_and_says_how_to_resume(tmp_path):
    cut = tmp_path / "cut.h5"
    process = subprocess.Popen([_exe(), *ARGS, "--out", str(cut)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint)
    _wait_for_a_checkpoint(cut, process)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130
    assert err.strip().splitlines()[-1].startswith(f"interrupted; kept {cut}")
    run = Trajectory.load(cut)
    assert run.status.startswith("interrupted at t = ") and "--resume" in run.status
    assert run.times.size > 1 and np.isfinite(run.u).all()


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
