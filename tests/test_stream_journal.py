"""The journal of a streamed run: segments and manifest read back as written, a damaged
file cuts the run back to the newest checkpoint that verifies, files the manifest does
not list are dropped, the assembled result has the layout of a file written in one go,
and ``--resume`` refuses the flags that would change the run."""

from __future__ import annotations

import subprocess

import h5py
import numpy as np
import pytest
from kill_helpers import exe, run_in_process

from floquet_breathers.integrators import Trajectory, integrate, integrate_stream
from floquet_breathers.integrators.stream import TrajectoryWriter
from floquet_breathers.io.hdf5 import ResultFileError
from floquet_breathers.io.journal import MANIFEST, Journal
from floquet_breathers.io.stream import (
    Series,
    StreamWriter,
    assemble,
    journal_path,
)
from floquet_breathers.model import LatticeParams

PARAMS = LatticeParams(N=24, kappa=0.1, Omega=0.05, h=2 * np.pi / 24)
RUN = {"scheme": "srkn14a", "dt": 0.1, "t0": 0.0, "t_final": 60.0, "sample_every": 3}


def _state(n=24):
    rng = np.random.default_rng(4)
    return rng.uniform(-0.5, 0.5, n), rng.uniform(-0.1, 0.1, n)


class _StopAfter:
    """A sink that forwards blocks to a writer and stops the run (KeyboardInterrupt)
    after ``blocks`` of them, as Ctrl-C would."""

    def __init__(self, writer, blocks):
        self.writer, self.blocks = writer, blocks

    def write(self, block, state):
        self.writer.write(block, state)
        self.writer.checkpoint("running")  # every block is a checkpoint here
        self.blocks -= 1
        if self.blocks == 0:
            raise KeyboardInterrupt


def _interrupted_run(path, blocks=4, killed=False):
    """A run into ``path`` interrupted after ``blocks`` blocks of 7 samples (journal
    kept, result written with the interrupted status; ``killed``: stopped as by
    ``kill -9``, the journal only)."""
    u0, p0 = _state()
    writer = TrajectoryWriter(PARAMS, path, RUN)
    with pytest.raises(KeyboardInterrupt):
        integrate_stream(PARAMS, u0, p0, 60.0, 0.1, _StopAfter(writer, blocks),
                         sample_every=3, block_rows=7)
    if not killed:
        writer.interrupted()
    return writer


def _resume_to_end(path):
    writer = TrajectoryWriter(PARAMS, path, RUN, resume=True)
    u0, p0 = _state()
    done = integrate_stream(PARAMS, u0, p0, 60.0, 0.1, writer, sample_every=3,
                            block_rows=7, resume=writer.state)
    writer.finish(done)
    return writer


def test_segments_and_manifest_read_back_as_written(tmp_path):
    folder = tmp_path / "r.h5.partial"
    journal = Journal.create(folder, {"kind": "X", "series": {}, "file_attrs": {}},
                             {"u0": np.arange(5.0)})
    rng = np.random.default_rng(0)
    blocks = [rng.normal(size=(k, 3)) for k in (4, 0, 9)]
    for i, block in enumerate(blocks):
        journal.add_segment({"u": block}, {"u": block[-1:] if len(block) else np.zeros(1)},
                            {"rows": {"time": i}, "state_attrs": {"time": 0.5 * i,
                                                                   "value": np.float64(2.0)},
                             "file_attrs": {"status": f"s{i}"}})
    again = Journal.read(folder)
    assert again.manifest == journal.manifest
    assert again.verified_segments() == (3, [])
    for segment, block in zip(again.segments, blocks, strict=True):
        entry = segment["series"]["u"]
        assert entry["rows"] == len(block) and np.array_equal(again.load(entry), block)
    assert np.array_equal(again.load(again.manifest["static"]["u0"]), np.arange(5.0))
    # only the newest two segments keep a resume state; the older state files are gone
    assert [bool(s["state"]) for s in again.segments] == [False, True, True]
    assert sorted(p.name for p in folder.iterdir()) == sorted(again.listed())
    assert again.segments[-1]["state_attrs"]["value"] == 2.0


def test_a_damaged_file_cuts_the_run_back_to_the_newest_verified_checkpoint(tmp_path):
    out = tmp_path / "r.h5"
    _interrupted_run(out, killed=True)
    assert not out.exists()
    journal = Journal.read(journal_path(out))
    assert len(journal.segments) >= 4
    newest = journal.segments[-1]
    damaged = journal.folder / newest["series"]["u"]["file"]
    data = bytearray(damaged.read_bytes())
    data[-3] ^= 0xFF  # one flipped byte: same size, another CRC-32
    damaged.write_bytes(bytes(data))
    count, bad = journal.verified_segments()
    assert count == len(journal.segments) - 1 and bad == [damaged.name]
    checkpoint = StreamWriter.read_checkpoint(out, "Trajectory")
    assert damaged.name in checkpoint.note and "failed verification" in checkpoint.note
    assert checkpoint.rows == journal.segments[count - 1]["rows"]["time"]
    # the resumed run drops the damaged segment and ends equal to an uninterrupted run
    writer = _resume_to_end(out)
    assert writer.resumed.rows == checkpoint.rows and not journal_path(out).exists()
    u0, p0 = _state()
    memory = integrate(PARAMS, u0, p0, 60.0, 0.1, sample_every=3)
    run = Trajectory.load(out)
    assert np.array_equal(run.u, memory.u) and np.array_equal(run.times, memory.times)


def test_nothing_that_verifies_is_refused(tmp_path):
    out = tmp_path / "r.h5"
    _interrupted_run(out, blocks=2)
    journal = Journal.read(journal_path(out))
    first = journal.folder / journal.segments[0]["series"]["times"]["file"]
    first.write_bytes(first.read_bytes()[:-8])  # the oldest segment cut short
    with pytest.raises(ResultFileError, match="no checkpoint reads back as written"):
        StreamWriter.read_checkpoint(out, "Trajectory")
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", "--quiet"])
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "no checkpoint reads back as written" in err and "remove it" in err


def test_unlisted_files_are_dropped_on_resume(tmp_path):
    out = tmp_path / "r.h5"
    _interrupted_run(out)
    folder = journal_path(out)
    journal = Journal.read(folder)
    # what a kill inside a checkpoint leaves: files of the next segment, a temporary
    index = len(journal.segments) + 1
    (folder / f"seg{index:06d}.u.npy").write_bytes(b"half a segment")
    (folder / f".seg{index:06d}.p.npy.x1y2.tmp").write_bytes(b"temporary")
    _resume_to_end(out)
    assert not folder.exists()
    u0, p0 = _state()
    memory = integrate(PARAMS, u0, p0, 60.0, 0.1, sample_every=3)
    assert np.array_equal(Trajectory.load(out).p, memory.p)
    # and while a journal is open, the unlisted files go as soon as it is resumed
    _interrupted_run(tmp_path / "s.h5")
    stray = journal_path(tmp_path / "s.h5") / "seg999999.u.npy"
    stray.write_bytes(b"x")
    TrajectoryWriter(PARAMS, tmp_path / "s.h5", RUN, resume=True)
    assert not stray.exists()


def test_the_assembled_result_has_the_layout_of_a_file_written_in_one_go(tmp_path):
    out = tmp_path / "r.h5"
    u0, p0 = _state()
    writer = TrajectoryWriter(PARAMS, out, RUN, buffer_bytes=3000)
    done = integrate_stream(PARAMS, u0, p0, 60.0, 0.1, writer, sample_every=3, block_rows=7)
    assert not out.exists()  # the result appears when the run ends
    writer.finish(done)
    assert writer.writer.checkpoints > 2 and not journal_path(out).exists()
    memory = integrate(PARAMS, u0, p0, 60.0, 0.1, sample_every=3)
    run = Trajectory.load(out)
    for name in ("times", "u", "p", "hamiltonian", "energy_momentum"):
        assert np.array_equal(getattr(run, name), getattr(memory, name)), name
    with h5py.File(out) as f:
        for name in ("times", "u", "p", "local_energies", "H", "K", "E"):
            ds = f[name]
            assert ds.compression == "gzip" and ds.shuffle and ds.maxshape[0] is None, name
            assert ds.chunks is not None and ds.shape[0] == memory.times.size
        assert [d.label for d in f["u"].dims] == ["", ""] or f["u"].dims[1].keys() == ["site"]
        assert f["time"].maxshape == (None,) and f["time"].shape == (memory.times.size,)
        assert f["u"].attrs["coordinates"] == "t n" and f.attrs["kind"] == "Trajectory"
        assert np.array_equal(f["checkpoint/u"][()], memory.u[-1])
        assert f["checkpoint"].attrs["rows"] == memory.times.size
        assert f.attrs["run_status"] == "ok"


def test_a_file_of_the_previous_format_is_imported_and_resumed(tmp_path):
    """A result written in place with a checkpoint group (the previous format: the same
    layout as an interrupted run's result) and no journal continues bit-identically."""
    out = tmp_path / "r.h5"
    _interrupted_run(out)
    import shutil

    shutil.rmtree(journal_path(out))
    writer = _resume_to_end(out)
    assert writer.resumed is not None and writer.resumed.rows > 1
    u0, p0 = _state()
    memory = integrate(PARAMS, u0, p0, 60.0, 0.1, sample_every=3)
    run = Trajectory.load(out)
    assert np.array_equal(run.u, memory.u) and np.array_equal(run.times, memory.times)
    assert run.status == "ok"


def test_an_ended_run_whose_result_was_not_written_is_written_by_resume(tmp_path):
    out = tmp_path / "r.h5"
    u0, p0 = _state()
    writer = TrajectoryWriter(PARAMS, out, RUN)
    done = integrate_stream(PARAMS, u0, p0, 60.0, 0.1, writer, sample_every=3, block_rows=7)
    writer.checkpoint(done.status, done)  # the final checkpoint, then (say) a full disk
    assert not out.exists()
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", "--quiet"])
    assert code == 2 and "had ended; wrote" in err and "nothing left to resume" in err
    assert not journal_path(out).exists()
    assert np.array_equal(Trajectory.load(out).u, integrate(PARAMS, u0, p0, 60.0, 0.1,
                                                           sample_every=3).u)
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", "--quiet"])
    assert code == 2 and "already complete" in err


def test_assembly_is_the_same_from_any_cut_of_the_segments(tmp_path):
    """The rows of a series spread over segments of any size assemble to the same array
    (blocks of whole chunks across segment borders)."""
    import floquet_breathers.io.stream as stream

    out = tmp_path / "r.h5"
    rows = np.arange(3 * 1001, dtype=float).reshape(1001, 3)
    writer = StreamWriter.create(out, "Trajectory", {"x": Series((3,), ("site",))},
                                 PARAMS.to_dict(), {"run_status": "running"})
    start = 0
    for count in (1, 300, 0, 77, 623):
        writer.append({"x": rows[start:start + count]})
        writer.checkpoint({"u": np.zeros(3)}, {"time": float(start)})
        start += count
    for chunks in (1, 3, 50):
        stream.ASSEMBLY_CHUNKS = chunks
        try:
            with h5py.File(assemble(writer.journal, out)) as f:
                assert np.array_equal(f["x"][()], rows)
        finally:
            stream.ASSEMBLY_CHUNKS = 8


def _stopped_run(tmp_path):
    """A finished streamed simulate file marked as stopped at t = 40, and its bytes."""
    out = tmp_path / "r.h5"
    code, _, err = run_in_process(["simulate", "--N", "16", "--t-final", "40", "--dt", "0.1",
                                   "--out", str(out), "--quiet"])
    assert code == 0, err
    with h5py.File(out, "r+") as f:  # as if it had been stopped
        f.attrs["run_status"] = "interrupted at t = 40"
    before = out.read_bytes()
    return out, before


@pytest.mark.parametrize(("flag", "value"), [("--t-final", "80"), ("--seed", "3"),
                                             ("--init", "random-velocities"),
                                             ("--amplitude", "0.2"), ("--dt", "0.2"),
                                             ("--sample-every", "4"), ("--scheme", "leapfrog")])
def test_simulate_resume_refuses_a_flag_that_changes_the_run(tmp_path, flag, value):
    out, before = _stopped_run(tmp_path)
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", flag, value,
                                   "--quiet"])
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert "was run with" in err, err
    assert err.startswith(f"error: --resume: {out} was run with {flag} ") and "leave" in err
    assert out.read_bytes() == before and not journal_path(out).exists()
    # the same value is no contradiction
    same = {"--t-final": "40", "--seed": "0", "--init": "random-positions",
            "--amplitude": "0.5", "--dt": "0.1", "--sample-every": "20",
            "--scheme": "srkn14a"}[flag]
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", flag, same,
                                   "--quiet"])
    assert code == 0, err


def test_a_new_run_over_a_stopped_one_is_refused(tmp_path):
    out = tmp_path / "r.h5"
    _interrupted_run(out)
    manifest = (journal_path(out) / MANIFEST).read_bytes()
    code, _, err = run_in_process(["simulate", "--N", "24", "--t-final", "5", "--out",
                                   str(out), "--quiet"])
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert f"{journal_path(out)} holds a run stopped at t = " in err and "--resume" in err
    assert (journal_path(out) / MANIFEST).read_bytes() == manifest


@pytest.mark.slow
@pytest.mark.parametrize("every", ["4", "64"])
def test_a_full_disk_is_a_clean_error_and_the_journal_resumes(tmp_path, every):
    """``ulimit -f`` (EFBIG, as a full disk gives ENOSPC) while a checkpoint is written
    (``every`` 4: segments beyond the limit) or while the result is (64: segments
    within it, the result beyond): one line naming the output and what to do, exit 2,
    no lock, no h5py noise; --resume later ends equal to an uninterrupted run."""
    argv = ["simulate", "--N", "64", "--t-final", "4000", "--dt", "0.05", "--sample-every",
            every, "--no-progress", "--checkpoint-every", "0.01", "--threads", "1"]
    out = tmp_path / "cut.h5"
    command = " ".join([exe(), *argv, "--out", str(out)])
    done = subprocess.run(["bash", "-c", f"ulimit -f 300; exec {command}"],
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 2, (done.returncode, done.stderr)
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and str(out) in lines[0], lines
    assert "the file size limit is reached (File too large" in lines[0]
    assert "--resume" in lines[0] and "Exception ignored" not in done.stderr
    assert not (tmp_path / "cut.h5.lock").exists() and not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cut.h5.partial"]
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", "--quiet",
                                   "--threads", "1"])
    assert code == (0 if every == "4" else 2), err  # 64: the run had ended, now written
    code, _, err = run_in_process([*argv, "--out", str(tmp_path / "full.h5")])
    assert code == 0, err
    with h5py.File(out) as a, h5py.File(tmp_path / "full.h5") as b:
        for name in ("times", "u", "p", "local_energies", "H", "checkpoint/u"):
            assert np.array_equal(a[name][()], b[name][()]), name


def test_simulate_resume_refuses_a_tolerance(tmp_path):
    """The step of a streamed run is part of it: ``--tol`` with ``--resume`` is refused
    (it was silently ignored), the file untouched."""
    out, before = _stopped_run(tmp_path)
    code, _, err = run_in_process(["simulate", "--out", str(out), "--resume", "--tol", "1e-8",
                                   "--quiet"])
    assert code == 2 and len(err.strip().splitlines()) == 1, err
    assert err.startswith(f"error: --resume: {out} runs with the step dt = 0.1") and "--tol" in err
    assert out.read_bytes() == before
