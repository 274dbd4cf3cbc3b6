"""Streamed thermal runs: the thermalize file equals the in-memory run bit for bit, memory
does not grow with the run, kill -9 + --resume ends bit-identical, and the XTDFT summed
sample by sample equals the XTDFT of the stored record."""

from __future__ import annotations

import json
import tracemalloc

import h5py
import numpy as np
import pytest
from kill_helpers import run_in_process, run_whole_and_killed

from floquet_breathers.cli.main import main
from floquet_breathers.io.hdf5 import iterate_rows
from floquet_breathers.io.stream import journal_path
from floquet_breathers.model import LatticeParams
from floquet_breathers.spectral.xtdft import XtdftAccumulator, xtdft
from floquet_breathers.thermal import ThermalRun, ThermalSetup, random_state, run_from_state
from floquet_breathers.thermal.streamed import StreamedThermalRun

PARAMS = LatticeParams(N=32, kappa=0.1, potential="linear", delta=0.05, Omega=0.05, h=0.5)
SETUP = ThermalSetup(t_therm=120.0, t_record=400.0, sample_dt=0.5, dt=0.1)
RECORD_FIELDS = ("therm_times", "therm_participation", "therm_participation_outside", "times",
                 "u", "p", "u0", "p0", "core")


def _state(seed=2):
    return random_state(PARAMS.N, "random-velocities", amplitude=0.5, kinetic_energy=None,
                        seed=seed)


def test_streamed_thermal_file_equals_the_in_memory_run(tmp_path):
    u0, p0, record = _state()
    core = np.zeros(PARAMS.N, dtype=bool)
    core[14:18] = True
    memory = run_from_state(PARAMS, u0, p0, SETUP, initial=record, core=core)
    streamed = StreamedThermalRun(PARAMS, SETUP, u0, p0, tmp_path / "th.h5", initial=record,
                                  core=core, save=("u", "p", "e"))
    streamed.run(u0, p0)
    back = ThermalRun.load(tmp_path / "th.h5")
    for name in RECORD_FIELDS:
        assert np.array_equal(getattr(back, name), getattr(memory, name)), name
    assert back.max_relative_k_error == memory.max_relative_k_error
    with h5py.File(tmp_path / "th.h5") as f:
        e = memory.local_energies()
        assert np.array_equal(f["local_energies"][()], e)
        assert np.array_equal(f["P_outside"][()], memory.participation(outside_core=True))
    a, b = back.to_dict(), memory.to_dict()
    a.pop("wall_time_s"), b.pop("wall_time_s")
    assert a == b


@pytest.mark.parametrize("window", [None, "hann"])
def test_xtdft_summed_sample_by_sample_equals_the_stored_series(window):
    u0, p0, record = _state(5)
    memory = run_from_state(PARAMS, u0, p0, SETUP, initial=record)
    expected = memory.dispersion(window=window)
    accumulator = XtdftAccumulator(PARAMS.N, SETUP.n_record, SETUP.sample_dt, window=window,
                                   group=37)
    StreamedThermalRun(PARAMS, SETUP, u0, p0, None, initial=record, xtdft=accumulator
                       ).run(u0, p0)
    got = accumulator.result(params=PARAMS)
    assert got.n_samples == expected.n_samples and np.array_equal(got.w, expected.w)
    assert got.peak == pytest.approx(expected.peak, rel=1e-12)
    assert np.max(np.abs(got.intensity - expected.intensity)) < 1e-12


def test_xtdft_accumulator_in_any_cut_equals_the_fft():
    rng = np.random.default_rng(0)
    u = rng.normal(size=(301, 12))
    expected = xtdft(u[:300], 0.3, longest_period=1.0, window="hann")
    accumulator = XtdftAccumulator(12, 300, 0.3, window="hann", group=16)
    start = 0
    for count in (1, 15, 2, 100, 183):  # the last block runs past the record: ignored
        accumulator.add(start, u[start:start + count])
        start += count
    got = accumulator.result(longest_period=1.0)
    assert np.max(np.abs(got.intensity - expected.intensity)) < 1e-13
    with pytest.raises(ValueError, match="in order"):
        accumulator.add(3, u[:2])


def _peak(t_therm: float, path) -> int:
    setup = ThermalSetup(t_therm=t_therm, t_record=400.0, sample_dt=0.5, dt=0.1)
    params = PARAMS.with_(N=400)
    u0, p0, record = random_state(400, "random-velocities", amplitude=0.5,
                                  kinetic_energy=None, seed=1)
    accumulator = XtdftAccumulator(400, setup.n_record, setup.sample_dt)
    tracemalloc.start()
    StreamedThermalRun(params, setup, u0, p0, path, initial=record, save=("H",),
                       xtdft=accumulator).run(u0, p0)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak


@pytest.mark.slow
def test_streamed_dispersion_memory_does_not_grow_with_the_run(tmp_path):
    short, long = _peak(100.0, tmp_path / "a.h5"), _peak(2000.0, tmp_path / "b.h5")
    extra = 400 * 8 * 2 * (2000 - 100)  # u and p of the long run's extra samples (dt 1)
    assert long - short < extra / 10


ARGS = ["thermalize", "--N", "128", "--t-therm", "12000", "--t-record", "200", "--dt", "0.1",
        "--sample-dt", "1", "--no-progress", "--checkpoint-every", "0.01", "--json",
        "--threads", "1"]


@pytest.mark.faults
def test_thermalize_kill_9_then_resume_ends_bit_identical(tmp_path):
    full, cut = run_whole_and_killed(ARGS, tmp_path)
    assert not cut.exists() and journal_path(cut).is_dir()
    # a flag contradicting the run is refused before anything runs
    manifest = (journal_path(cut) / "manifest.json").read_bytes()
    for flag in (["--t-record", "500"], ["--kinetic-energy", "0.3"], ["--seed", "5"]):
        code, _, err = run_in_process(["thermalize", "--out", str(cut), "--resume", *flag])
        assert code == 2 and flag[0] in err, err
        last = err.strip().splitlines()[-1]
        assert last.startswith("error: --resume") and "Traceback" not in err
    assert (journal_path(cut) / "manifest.json").read_bytes() == manifest
    # the journal supplies the lattice, the run times and the initial state
    code, out, err = run_in_process(["thermalize", "--out", str(cut), "--resume", "--json",
                                     "--no-progress", "--threads", "1"])
    assert code == 0, err
    assert "continuing" in err and not journal_path(cut).exists()
    a_summary, b_summary = json.loads(full), json.loads(out)
    for key in ("mean_participation", "mu", "max_relative_K_error", "test"):
        assert a_summary[key] == b_summary[key], key
    with h5py.File(tmp_path / "full.h5") as a, h5py.File(cut) as b:
        for name in (*RECORD_FIELDS, "P", "P_outside", "H", "K", "E", "checkpoint/u"):
            assert np.array_equal(a[name][()], b[name][()]), name
        assert a.attrs["status"] == b.attrs["status"] == "ok"


def test_dispersion_without_storing_u_or_p(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    argv = ["dispersion", "--N", "24", "--t-therm", "20", "--t-record", "400", "--json",
            "--no-progress", "--quiet"]
    assert main([*argv, "--out", "a.h5", "--save-run", "run.h5"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert main([*argv, "--out", "b.h5", "--save-run", "light.h5", "--save", "none",
                 "--observables", "energy_centre"]) == 0
    light = json.loads(capsys.readouterr().out)
    assert light["band_weight_fraction"] == full["band_weight_fraction"]
    with h5py.File("light.h5") as f, h5py.File("a.h5") as a, h5py.File("b.h5") as b:
        assert "u" not in f and "p" not in f and f["energy_centre"].shape == f["P"].shape
        assert np.array_equal(a["intensity"][()], b["intensity"][()])
    # the map of the streamed run equals the XTDFT of the record kept in run.h5
    run = ThermalRun.load("run.h5")
    with h5py.File("a.h5") as a:
        assert np.max(np.abs(a["intensity"][()] - run.dispersion().intensity)) < 1e-12


@pytest.mark.slow
def test_a_record_left_on_disk_is_analysed_like_the_record_in_memory(tmp_path, monkeypatch):
    """A record loaded as StoredRows (too large for memory) is read in chunks of a few
    rows; every analysis gives what the arrays in memory give, and the analysis holds far
    less than the record."""
    import floquet_breathers.thermal.run as thermal_run

    u0, p0, record = _state(3)
    core = np.zeros(PARAMS.N, dtype=bool)
    core[10:13] = True
    setup = ThermalSetup(t_therm=50.0, t_record=2000.0, sample_dt=0.5, dt=0.1)
    StreamedThermalRun(PARAMS, setup, u0, p0, tmp_path / "th.h5", initial=record,
                       core=core, save=("u", "p")).run(u0, p0)
    memory = ThermalRun.load(tmp_path / "th.h5", in_memory=True)
    monkeypatch.setattr(thermal_run, "CHUNK_BYTES", 16 * PARAMS.N * 97)  # 97 rows a chunk
    disk = ThermalRun.load(tmp_path / "th.h5", in_memory=False)
    assert disk.record_on_disk and not memory.record_on_disk
    assert disk.u[5:9].shape == (4, PARAMS.N) and np.array_equal(disk.u[5:9], memory.u[5:9])
    assert np.array_equal(disk.local_energies(), memory.local_energies())
    for outside in (False, True):
        assert np.array_equal(disk.participation(outside), memory.participation(outside))
        assert disk.mu(outside) == pytest.approx(memory.mu(outside), rel=1e-13)
        a, b = disk.energy_histogram(outside, bins=30), memory.energy_histogram(outside, bins=30)
        assert a.n_samples == b.n_samples
        assert np.max(np.abs(a.density - b.density) * a.n_samples * np.diff(a.edges)) <= 1
        tests = [run.exponential_test(outside, thin_time=3, thin_sites=2) for run in (disk, memory)]
        assert tests[0].n_samples == tests[1].n_samples
        assert tests[0].statistic == pytest.approx(tests[1].statistic, rel=1e-9)
    assert np.max(np.abs(disk.dispersion().intensity - memory.dispersion().intensity)) < 1e-12
    # mu and P(t) are read once and kept; what a caller does to the returned P stays there
    reads = []
    monkeypatch.setattr(thermal_run, "iterate_rows",
                        lambda *a, **k: reads.append(1) or iterate_rows(*a, **k))
    fresh = ThermalRun.load(tmp_path / "th.h5", in_memory=False)
    first = fresh.participation(True)
    first[:] = 0.0
    assert np.array_equal(fresh.participation(True), memory.participation(True))
    assert fresh.mu(True) == fresh.mu(True) == disk.mu(True) and len(reads) == 2
    (w_disk, s_disk), (w_mem, s_mem) = disk.site_summed_spectrum(), memory.site_summed_spectrum()
    assert np.array_equal(w_disk, w_mem) and np.allclose(s_disk, s_mem, rtol=1e-12, atol=0)
    times, e, group = disk.energy_rows(max_rows=100, max_sites=8)
    assert group == 4 and e.shape == (times.size, PARAMS.N // 4)
    assert np.allclose(e[1], memory.local_energies()[np.searchsorted(memory.times, times[1])]
                       .reshape(-1, 4).mean(axis=1), rtol=1e-14, atol=0)
    # the default strides come from the first LAG_WINDOW_BYTES of the record, and at most
    # MAX_TEST_SAMPLES samples are tested
    monkeypatch.setattr(thermal_run, "LAG_WINDOW_BYTES", 8 * PARAMS.N * 100)
    monkeypatch.setattr(thermal_run, "MAX_TEST_SAMPLES", 5000)
    lagged = disk.exponential_test(True)
    assert 2500 < lagged.n_samples <= 5000
    tracemalloc.start()
    disk.to_dict()
    disk.energy_histogram(True)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    record_bytes = disk.u.nbytes + disk.p.nbytes
    assert peak < record_bytes / 4, (peak, record_bytes)


@pytest.mark.slow
def test_thermalize_analyses_a_large_record_from_its_file(tmp_path, capsys, monkeypatch):
    """The command's analysis of a record left on disk (the limit set to 0 here) prints
    the numbers of the same record read into memory, and draws its figure."""
    import floquet_breathers.thermal.run as thermal_run

    args = ["thermalize", "--N", "40", "--t-therm", "50", "--t-record", "300", "--seed", "4",
            "--no-progress", "--json"]
    assert main([*args, "--out", str(tmp_path / "a.h5")]) == 0
    memory = json.loads(capsys.readouterr().out)
    monkeypatch.setattr(thermal_run, "RECORD_IN_MEMORY_BYTES", 0)
    monkeypatch.setattr(thermal_run, "CHUNK_BYTES", 16 * 40 * 57)
    assert main([*args, "--out", str(tmp_path / "b.h5"), "--plot", str(tmp_path / "b.png")]) == 0
    disk = json.loads(capsys.readouterr().out)
    for key in ("mu", "mean_participation", "test", "message"):
        got, want = disk[key], memory[key]
        if isinstance(want, dict):
            got = {k: v for k, v in got.items() if k != "caveat"}
            want = {k: v for k, v in want.items() if k != "caveat"}
            assert got.keys() == want.keys()
            for k in want:
                assert got[k] == (pytest.approx(want[k], rel=1e-9)
                                  if isinstance(want[k], float) else want[k]), k
        else:
            assert got == (pytest.approx(want, rel=1e-12) if isinstance(want, float) else want)
    assert (tmp_path / "b.png").stat().st_size > 10_000


def test_dispersion_interrupted_then_resumed_from_its_file_alone(tmp_path, capsys, monkeypatch):
    """Ctrl-C in the record, then ``dispersion --resume --save-run F`` with no other run
    flag: the file gives the lattice, the times and the initial state, and the map equals
    that of an uninterrupted run."""
    monkeypatch.chdir(tmp_path)
    argv = ["dispersion", "--N", "24", "--t-therm", "20", "--t-record", "400", "--kappa",
            "0.12", "--seed", "7", "--json", "--no-progress"]
    assert main([*argv, "--out", "full.h5", "--save-run", "full-run.h5"]) == 0
    capsys.readouterr()
    calls = {"n": 0}
    add = XtdftAccumulator.add

    def interrupted_add(self, first, u):
        calls["n"] += 1
        if calls["n"] == 1:
            raise KeyboardInterrupt
        return add(self, first, u)

    with monkeypatch.context() as patch:
        patch.setattr(XtdftAccumulator, "add", interrupted_add)
        code = main([*argv, "--out", "cut.h5", "--save-run", "run.h5"])
    assert code == 130 and not (tmp_path / "cut.h5").exists()
    with h5py.File("run.h5") as f:
        assert f.attrs["run_status"].startswith("interrupted")
    capsys.readouterr()
    assert main(["dispersion", "--resume", "--save-run", "run.h5", "--out", "cut.h5",
                 "--json", "--no-progress"]) == 0
    with h5py.File("full.h5") as a, h5py.File("cut.h5") as b:
        assert np.array_equal(a["intensity"][()], b["intensity"][()])
