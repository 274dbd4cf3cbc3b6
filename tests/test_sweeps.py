"""The sweep runner (process pool, in-process, Dask wiring, resume, failures) and the
stability panorama built on it."""

from __future__ import annotations

import json
import os
import sys
import time
import types
from concurrent.futures import Future
from fractions import Fraction

import numpy as np
import pytest

from floquet_breathers.continuation import ContinuationOptions, continue_in_frequency
from floquet_breathers.orbits import BreatherProblem
from floquet_breathers.sweeps import (
    DASK_HINT,
    Job,
    Panorama,
    PanoramaSpec,
    SweepError,
    load_dict_result,
    reduced_ratio,
    run_panorama,
    run_sweep,
)


# -- cheap module-level jobs (picklable) --------------------------------------------------------
def square(x: float, log: str | None = None) -> dict:
    if log is not None:
        with open(log, "a") as handle:
            handle.write(f"{x}\n")
    return {"x": x, "square": x * x, "pid": os.getpid(), "values": np.arange(3) * x}


def square_once_there(x: float, path: str) -> dict:
    """:func:`square`, returned only once the file ``path`` exists (a guard of 120 s)."""
    for _ in range(12000):
        if os.path.exists(path):
            return square(x)
        time.sleep(0.01)
    raise TimeoutError(f"{path} never appeared")


def explode(x: float) -> dict:
    raise ValueError(f"bad value {x}")


def unsavable(x: float) -> object:
    return object()


def jobs_for(xs, **kwargs) -> list[Job]:
    return [Job(f"sq{x}", square, {"x": x, **kwargs}) for x in xs]


# -- the runner ---------------------------------------------------------------------------------
def test_pool_runs_jobs_in_worker_processes(tmp_path):
    report = run_sweep(jobs_for(range(4)), tmp_path, workers=2, progress=False)
    assert report.backend == "process pool" and report.ok
    assert len(report.done) == 4
    pids = set()
    for x in range(4):
        data = load_dict_result(tmp_path / f"sq{x}.h5")
        assert data["square"] == x * x
        np.testing.assert_array_equal(data["values"], np.arange(3) * x)
        pids.add(int(data["pid"]))
    assert os.getpid() not in pids  # computed in other processes
    manifest = json.loads((tmp_path / "sweep.json").read_text())
    assert [j["status"] for j in manifest["jobs"]] == ["done"] * 4


def test_in_process_backend_gives_the_same_results(tmp_path):
    report = run_sweep(jobs_for([3, 5]), tmp_path, workers=0, progress=False)
    assert report.backend == "in-process" and len(report.done) == 2
    data = load_dict_result(tmp_path / "sq5.h5")
    assert data["square"] == 25 and int(data["pid"]) == os.getpid()


def test_each_result_is_saved_as_soon_as_it_finishes(tmp_path):
    # the slow job ends only once the fast one's result is on disk
    jobs = [Job("slow", square_once_there, {"x": 1.0, "path": str(tmp_path / "fast.h5")}),
            Job("fast", square, {"x": 2.0})]
    seen = []

    def check(outcome):
        seen.append((outcome.key, (tmp_path / "fast.h5").exists(),
                     (tmp_path / "slow.h5").exists()))

    run_sweep(jobs, tmp_path, workers=2, progress=False, report=check)
    # the fast job was on disk while the slow one was still running
    assert seen[0] == ("fast", True, False)
    assert seen[1] == ("slow", True, True)


@pytest.mark.slow
def test_rerun_skips_finished_jobs(tmp_path):
    log = tmp_path / "executions.log"
    jobs = jobs_for(range(6), log=str(log))
    out = tmp_path / "out"
    # an interrupted sweep: only half of the jobs got done
    first = run_sweep(jobs[:3], out, workers=2, progress=False)
    assert len(first.done) == 3
    stamps = {j.key: os.stat(out / f"{j.key}.h5").st_mtime_ns for j in jobs[:3]}
    again = run_sweep(jobs, out, workers=2, progress=False)
    assert sorted(o.key for o in again.skipped) == ["sq0", "sq1", "sq2"]
    assert sorted(o.key for o in again.done) == ["sq3", "sq4", "sq5"]
    # each job ran exactly once over the two runs, finished files untouched
    assert sorted(float(x) for x in log.read_text().split()) == [0, 1, 2, 3, 4, 5]
    assert all(os.stat(out / f"{k}.h5").st_mtime_ns == t for k, t in stamps.items())
    third = run_sweep(jobs, out, workers=2, progress=False)
    assert len(third.skipped) == 6 and not third.done


@pytest.mark.slow
def test_failures_are_recorded_and_do_not_stop_the_sweep(tmp_path):
    jobs = [*jobs_for([1, 2]), Job("boom", explode, {"x": 7}), Job("odd", unsavable, {"x": 1})]
    report = run_sweep(jobs, tmp_path, workers=2, progress=False)
    assert len(report.done) == 2 and sorted(o.key for o in report.failed) == ["boom", "odd"]
    record = json.loads((tmp_path / "boom.failed.json").read_text())
    assert record["error"] == "ValueError: bad value 7"
    assert "explode" in record["traceback"]
    assert "no save(path)" in json.loads((tmp_path / "odd.failed.json").read_text())["error"]
    assert not (tmp_path / "boom.h5").exists()
    assert "boom" in report.summary()
    # failed jobs are retried by default, skipped on request
    assert len(run_sweep(jobs, tmp_path, workers=0, progress=False).failed) == 2
    quiet = run_sweep(jobs, tmp_path, workers=0, progress=False, retry_failed=False)
    assert len(quiet.skipped) == 4 and not quiet.failed
    # a job that succeeds later clears its failure record
    fixed = [Job("boom", square, {"x": 7})]
    assert len(run_sweep(fixed, tmp_path, workers=0, progress=False).done) == 1
    assert not (tmp_path / "boom.failed.json").exists()


def test_bad_jobs_are_refused():
    with pytest.raises(SweepError, match="duplicate"):
        run_sweep([Job("a", square, {"x": 1}), Job("a", square, {"x": 2})], "unused")
    with pytest.raises(SweepError, match="file-name-safe"):
        Job("../escape", square)
    with pytest.raises(SweepError, match="workers"):
        run_sweep(jobs_for([1]), "unused_dir", workers=-1)


def test_missing_dask_gives_the_install_command(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask", None)  # import dask -> ImportError
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(SweepError) as info:
        run_sweep(jobs_for([1]), tmp_path / "d", scheduler="tcp://127.0.0.1:8786")
    assert DASK_HINT in str(info.value) and "scheduler" in str(info.value)
    assert not list((tmp_path / "d").glob("*.h5"))


def test_dask_backend_submits_every_job_and_saves_results(tmp_path, monkeypatch):
    """A stand-in ``dask.distributed`` (same calls: Client(address), submit(..., key,
    pure), as_completed, result, close) checks the wiring without a cluster."""
    calls = {}

    class Client:
        def __init__(self, address):
            calls["address"] = address
            calls["keys"] = []

        def submit(self, fn, *args, key=None, pure=True):
            calls["keys"].append(key)
            assert pure is False
            future = Future()
            future.set_result(fn(*args))
            return future

        def close(self):
            calls["closed"] = True

    fake = types.ModuleType("dask.distributed")
    fake.Client = Client
    fake.as_completed = lambda futures: iter(futures)
    package = types.ModuleType("dask")
    package.distributed = fake
    monkeypatch.setitem(sys.modules, "dask", package)
    monkeypatch.setitem(sys.modules, "dask.distributed", fake)
    report = run_sweep(jobs_for([2, 3]), tmp_path, scheduler="tcp://10.0.0.1:8786",
                       progress=False)
    assert calls["address"] == "tcp://10.0.0.1:8786" and calls["closed"]
    assert len(set(calls["keys"])) == 2 and all("sq" in k for k in calls["keys"])
    assert report.backend.startswith("dask") and len(report.done) == 2
    assert load_dict_result(tmp_path / "sq3.h5")["square"] == 9


# -- the panorama -------------------------------------------------------------------------------
SPEC = PanoramaSpec(m_m=(3, 10), wb_seed=0.98, wb_min=0.975, wb_max=0.985,
                    options=ContinuationOptions(step=0.005))


@pytest.fixture(scope="module")
def panorama_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("panorama")
    pan, report = run_panorama(SPEC, out, workers=2, progress=False)
    assert report.ok and len(report.done) == 4
    return out, pan


def test_reduced_ratios():
    assert str(reduced_ratio(10, 4)) == "5/2"
    assert str(reduced_ratio(10, 10)) == "1"
    assert str(reduced_ratio(10, 30)) == "1/3"


@pytest.mark.slow
def test_panorama_points_lie_on_lines_of_slope_mb_over_mm(panorama_dir):
    _, pan = panorama_dir
    assert len(pan) == 4 * 3 and not pan.missing
    for m in SPEC.m_m:
        sel = pan.m_m == m
        np.testing.assert_allclose(pan.wb[sel] / pan.Omega[sel], float(Fraction(10, m)),
                                   rtol=1e-14)
    assert set(pan.family) == {"in", "quad"}
    assert set(pan.stability) <= {"stable", "real instability", "period-doubling instability",
                                  "oscillatory instability"}


def test_panorama_class_agrees_with_a_direct_continuation(panorama_dir):
    _, pan = panorama_dir
    for family in ("in", "quad"):
        branch = continue_in_frequency(BreatherProblem.create(0.98, "1", family, "st"), 0.985,
                                       ContinuationOptions(step=0.005))
        sel = (pan.m_m == 10) & (pan.family == family) & np.isclose(pan.wb, 0.985)
        assert sel.sum() == 1
        assert pan.stability[sel][0] == branch.stability[-1]
        assert pan.max_abs[sel][0] == pytest.approx(branch.max_abs[-1], abs=1e-9)


def test_panorama_files_reload_and_resume(panorama_dir, tmp_path):
    out, pan = panorama_dir
    again = Panorama.from_dir(out)
    np.testing.assert_array_equal(again.wb, pan.wb)
    path = pan.save(tmp_path / "pan.h5")
    loaded = Panorama.load(path)
    np.testing.assert_array_equal(loaded.Omega, pan.Omega)
    assert list(loaded.stability) == list(pan.stability)
    assert loaded.spec == pan.spec and loaded.branches == pan.branches
    _, report = run_panorama(SPEC, out, workers=2, progress=False)
    assert len(report.skipped) == 4 and not report.done
    other = PanoramaSpec(m_m=(3,), wb_min=0.97, options=SPEC.options)
    with pytest.raises(SweepError, match="other settings"):
        run_panorama(other, out, workers=0, progress=False)
