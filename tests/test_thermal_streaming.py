"""Streamed thermal runs: the thermalize file equals the in-memory run bit for bit, memory
does not grow with the run, kill -9 + --resume ends bit-identical, and the XTDFT summed
sample by sample equals the XTDFT of the stored record."""

from __future__ import annotations

import json
import subprocess
import tracemalloc

import h5py
import numpy as np
import pytest
from test_streaming import _exe, run_whole_and_killed

from floquet_breathers.cli.main import main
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
    a, b = back.summary(), memory.summary()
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


def test_streamed_dispersion_memory_does_not_grow_with_the_run(tmp_path):
    short, long = _peak(100.0, tmp_path / "a.h5"), _peak(2000.0, tmp_path / "b.h5")
    extra = 400 * 8 * 2 * (2000 - 100)  # u and p of the long run's extra samples (dt 1)
    assert long - short < extra / 10


# long enough (a few seconds) that the kill lands in the run, not after its end
ARGS = ["thermalize", "--N", "400", "--t-therm", "12000", "--t-record", "400", "--dt", "0.1",
        "--sample-dt", "1", "--no-progress", "--checkpoint-every", "0.3", "--json"]


def test_thermalize_kill_9_then_resume_ends_bit_identical(tmp_path):
    full, cut = run_whole_and_killed(ARGS, tmp_path)
    with h5py.File(cut) as f:
        assert f.attrs["run_status"].startswith("running")
        assert f["therm_times"].shape[0] + f["times"].shape[0] < 12000 + 401  # cut short
    resumed = subprocess.run([_exe(), *ARGS, "--out", str(cut), "--resume"],
                             capture_output=True, text=True, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert "continuing" in resumed.stderr
    a_summary, b_summary = json.loads(full.stdout), json.loads(resumed.stdout)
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
