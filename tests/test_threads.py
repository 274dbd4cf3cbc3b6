"""Threaded kernels agree with the serial ones; the thread setting and its small-problem rule."""

from __future__ import annotations

import multiprocessing

import numpy as np
import pytest

from floquet_breathers.integrators import evolve, integrate, propagate_tangent, threads
from floquet_breathers.model import LatticeParams


def _two_threads_available() -> bool:
    return threads.available_threads() >= 2


needs_two = pytest.mark.skipif(not _two_threads_available(),
                               reason="numba has one thread here (NUMBA_NUM_THREADS=1)")


@needs_two
@pytest.mark.parametrize("fields", [{}, {"coupling_epsilon": 0.3, "coupling_beta": 0.2,
                                         "boundary": "free", "potential": "sine-gordon",
                                         "delta": 0.05},
                                    {"coupling_epsilon": 0.2, "coupling_alpha": 0.1,
                                     "boundary": "fixed", "d2": 0.3}])
def test_threaded_state_equals_the_serial_state(fields, monkeypatch):
    monkeypatch.setattr(threads, "machine_busy", lambda: False)  # run threaded under load too
    # not a multiple of the block size, so the blocks differ in length
    n = 2 * threads.MIN_SITES_PER_THREAD + 777
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=0.5, **fields)
    rng = np.random.default_rng(0)
    u0, p0 = rng.uniform(-0.5, 0.5, n), np.zeros(n)
    assert threads.threads_for(n, threads=2) == 2
    u1, p1, e1 = evolve(params, u0, p0, 0.0, 5.0, 100, threads=1)
    u2, p2, e2 = evolve(params, u0, p0, 0.0, 5.0, 100, threads=2)
    # the same arithmetic per site and the same blocks: identical states and E
    assert np.array_equal(u1, u2) and np.array_equal(p1, p2) and e1 == e2
    runs = [integrate(params, u0, p0, 5.0, 0.05, sample_every=50, threads=k) for k in (1, 2)]
    assert np.array_equal(runs[0].u, runs[1].u) and np.array_equal(runs[0].p, runs[1].p)
    assert np.array_equal(runs[0].conserved, runs[1].conserved)
    assert runs[0].max_relative_k_error < 1e-8


def test_the_block_kernel_equals_one_block_and_solve_ivp():
    """The state-alone kernel in blocks (ghost values at the block ends) is the same map as
    in one block: the blocks' states agree to round-off with a lattice small enough for
    one block, integrated as the same ring of copies, and with solve_ivp."""
    from scipy.integrate import solve_ivp

    from floquet_breathers.integrators.kernels import STATE_BLOCK_SITES
    from floquet_breathers.model import force

    small = 101  # one block
    copies = 3 * STATE_BLOCK_SITES // small + 1  # several blocks, cut inside a copy
    params = LatticeParams(N=small, kappa=0.2, Omega=0.3, h=2 * np.pi / small,
                           coupling_epsilon=0.2, coupling_beta=0.3)
    big = params.with_(N=small * copies)
    rng = np.random.default_rng(4)
    u0, p0 = rng.uniform(-0.4, 0.4, small), rng.uniform(-0.2, 0.2, small)
    u1, p1, e1 = evolve(params, u0, p0, 0.0, 6.0, 300)
    ub, pb, eb = evolve(big, np.tile(u0, copies), np.tile(p0, copies), 0.0, 6.0, 300)
    assert np.max(np.abs(ub - np.tile(u1, copies))) < 1e-13
    assert np.max(np.abs(pb - np.tile(p1, copies))) < 1e-13
    assert eb == pytest.approx(copies * e1, rel=1e-12, abs=1e-12)

    def rhs(t, y):
        return np.concatenate([y[small:], force(params, y[:small], t)])

    ref = solve_ivp(rhs, (0.0, 6.0), np.concatenate([u0, p0]), method="DOP853", rtol=1e-12,
                    atol=1e-13)
    assert np.max(np.abs(ub[:small] - ref.y[:small, -1])) < 1e-9


@needs_two
@pytest.mark.parametrize("extended", [False, True])
def test_tangent_blocks_equal_the_serial_tangent(extended):
    params = LatticeParams(N=100, kappa=0.1, Omega=0.3, h=0.5, coupling_epsilon=0.2)
    rng = np.random.default_rng(1)
    u0, p0 = rng.uniform(-0.5, 0.5, 100), rng.uniform(-0.1, 0.1, 100)
    serial = propagate_tangent(params, u0, p0, 0.0, 2.0, 40, extended=extended, threads=1)
    assert threads.threads_for(100, 200, threads=2) == 2
    threaded = propagate_tangent(params, u0, p0, 0.0, 2.0, 40, extended=extended, threads=2)
    assert np.array_equal(serial[3], threaded[3])
    assert np.array_equal(serial[0], threaded[0]) and serial[2] == threaded[2]


def test_small_problems_run_on_one_thread():
    assert threads.threads_for(160, threads=2) == 1
    assert threads.threads_for(16, 32, threads=2) == 1
    with pytest.raises(ValueError, match="threads must be a positive integer"):
        threads.threads_for(100, threads=0)


def test_a_thread_count_beyond_the_cores_is_refused_with_the_range(monkeypatch):
    monkeypatch.delenv(threads.ENV_VARIABLE, raising=False)
    available = threads.available_threads()
    with pytest.raises(ValueError, match=rf"exceeds the {available} kernel threads.*"
                                         rf"use 1 \.\. {available}"):
        threads.set_threads(10**6)
    assert threads.get_threads() == available  # the refused call changed nothing
    with pytest.raises(ValueError, match=rf"use 1 \.\. {available}"):
        threads.threads_for(10**6, threads=available + 1)
    monkeypatch.setenv(threads.ENV_VARIABLE, str(available + 1))
    with pytest.raises(ValueError, match=rf"{threads.ENV_VARIABLE} = {available + 1} exceeds"):
        threads.get_threads()
    threads.set_threads(available)
    try:
        assert threads.get_threads() == available
    finally:
        threads.set_threads(None)


def test_setting_and_environment(monkeypatch):
    monkeypatch.setenv(threads.ENV_VARIABLE, "1")
    assert threads.get_threads() == 1
    monkeypatch.setenv(threads.ENV_VARIABLE, "many")
    with pytest.raises(ValueError, match="FLOQUET_BREATHERS_THREADS"):
        threads.get_threads()
    threads.set_threads(1)
    try:
        assert threads.get_threads() == 1
    finally:
        threads.set_threads(None)


def _worker_threads(_):
    return threads.get_threads()


def test_a_pool_worker_reports_one_thread():
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(1, initializer=threads.single_thread_worker) as pool:
        assert pool.map(_worker_threads, [0]) == [1]


def test_a_dask_worker_reports_one_thread(tmp_path):
    """The Dask backend runs every job on one kernel thread, whatever the worker's
    environment says."""
    distributed = pytest.importorskip("dask.distributed",
                                      reason="dask[distributed] is not installed")
    from floquet_breathers.sweeps.runner import execute_job_one_thread

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None, worker_dashboard_address=None,
                                  env={threads.ENV_VARIABLE: "2"}) as cluster, \
            distributed.Client(cluster) as client:
        before = client.submit(_worker_threads, 0, pure=False).result()
        answer = client.submit(execute_job_one_thread, _worker_threads, {"_": 0},
                               pure=False).result()
    assert before == min(2, threads.available_threads())
    assert answer["result"] == 1


def test_the_process_pool_of_sweeps_runs_one_thread_per_worker(tmp_path):
    from floquet_breathers.sweeps import Job, run_sweep
    from floquet_breathers.sweeps.jobs import load_dict_result

    jobs = [Job(key=f"j{i}", function=_threads_dict, kwargs={"i": i}) for i in range(2)]
    report = run_sweep(jobs, tmp_path, workers=2, progress=False)
    assert report.ok
    for i in range(2):
        assert load_dict_result(tmp_path / f"j{i}.h5")["threads"] == 1


def _threads_dict(i):
    return {"threads": threads.get_threads(), "i": i}


@pytest.mark.parametrize("value, expected", [("1", 1), ("0", None)])
def test_the_threads_flag_sets_the_process_setting(value, expected, monkeypatch):
    from floquet_breathers.cli import common

    seen = []
    monkeypatch.setattr(threads, "set_threads", lambda n: seen.append(n))
    parser = common.Parser()
    common.add_threads_argument(parser)
    common.apply_threads_argument(parser.parse_args(["--threads", value]))
    assert seen == [expected]


@pytest.mark.parametrize("value", ["many", "1000000"])
def test_a_bad_thread_environment_is_refused_with_exit_2(value, monkeypatch, capsys):
    from floquet_breathers.cli.main import main

    monkeypatch.setenv(threads.ENV_VARIABLE, value)
    assert main(["params", "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.err.startswith("error:") and "FLOQUET_BREATHERS_THREADS" in captured.err
    assert len(captured.err.strip().splitlines()) == 1 and captured.out == ""


def test_the_threaded_twin_has_its_own_cache_entry():
    """Numba's disk cache is keyed by the function's qualified name and line, not by the
    parallel option: twins of one name would load each other's machine code (the
    threaded kernel then runs serially).  The twins must differ in name, and only the
    threaded one is compiled with parfors."""
    from floquet_breathers.integrators import kernels

    serial, threaded = kernels.evolve_tangent, kernels.evolve_tangent_threaded
    assert serial.py_func.__qualname__ != threaded.py_func.__qualname__
    assert threaded.targetoptions.get("parallel") and not serial.targetoptions.get("parallel")
    assert threaded.py_func.__code__.co_code == serial.py_func.__code__.co_code


def test_a_sweep_after_threaded_kernels_spawns_its_workers(tmp_path):
    """Forking a process that has run OpenMP threads kills the child: a sweep started
    after a threaded run (a notebook: a large simulation, then a panorama) must still
    finish, with fresh (spawned) workers.  Run in a separate interpreter, so this test
    process keeps forking."""
    import subprocess
    import sys

    script = f"""
import numpy as np
from floquet_breathers.integrators import threads
from floquet_breathers.integrators.warm_up import GROUPS, warm_up
from floquet_breathers.sweeps import Job, run_sweep
from floquet_breathers.sweeps.jobs import load_dict_result
from tests.test_threads import _threads_dict

warm_up(GROUPS)  # threaded runs too: OpenMP has started
assert not threads.fork_is_safe()
jobs = [Job(key=f"j{{i}}", function=_threads_dict, kwargs={{"i": i}}) for i in range(2)]
report = run_sweep(jobs, {str(tmp_path)!r}, workers=2, progress=False)
print(report.ok, [load_dict_result({str(tmp_path)!r} + f"/j{{i}}.h5")["i"] for i in range(2)])
"""
    root = __file__.rsplit("/tests/", 1)[0]
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            cwd=root, timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["True", "[0,", "1]"], result.stdout + result.stderr


def test_a_specialized_user_potential_runs_on_kernels_kept_out_of_the_disk_cache():
    """Kernels compiled for a user potential's njit functions serve one process only;
    kept in numba's disk cache they would pile up, and another process's entry could be
    taken for a match and fail to load.  Built-in shapes and cfunc pointers stay cached."""
    from numba import njit

    from floquet_breathers.integrators import kernels
    from floquet_breathers.integrators.lattice_model import kernel_user
    from floquet_breathers.model.potentials import UserPotential

    value = njit(lambda u: 0.5 * u * u + 0.25 * u**4)
    slope = njit(lambda u: u + u**3)
    curvature = njit(lambda u: 1.0 + 3 * u * u)
    lattice = LatticeParams(N=6, kappa=0.1, Omega=0.3, h=0.5, potential="phi4(beta=1)",
                            delta=0.05)
    user = lattice.with_(potential=UserPotential(value, slope, curvature, label="quartic"))
    pointers = lattice.with_(potential=UserPotential(value, slope, curvature,
                                                     label="quartic", specialize=False))
    assert kernels.for_model(kernel_user(user)) is kernels.UNCACHED
    assert kernels.for_model(kernel_user(lattice)) is kernels
    assert kernels.for_model(kernel_user(pointers)) is kernels
    for name in ("evolve_tangent", "evolve_tangent_threaded", "evolve_tangent_blocks",
                 "record_curvatures", "sample_energies", "sample_energies_threaded"):
        assert type(getattr(kernels.UNCACHED, name)._cache).__name__ == "NullCache", name
        assert type(getattr(kernels, name)._cache).__name__ != "NullCache", name
    u0 = np.linspace(-0.5, 0.5, 6)
    a = integrate(user, u0, np.zeros(6), 10.0, 0.05)
    b = integrate(pointers, u0, np.zeros(6), 10.0, 0.05)
    assert np.max(np.abs(a.u - b.u)) < 1e-13 and a.max_relative_k_error < 1e-10


class _FakeRun:
    """A clock and a probe for :class:`threads.ThreadChooser`: a step on ``k`` threads
    takes ``per_step[k]`` fake seconds."""

    def __init__(self, per_step):
        self.per_step = dict(per_step)
        self.now = 0.0
        self.probed = []

    def clock(self):
        return self.now

    def probe(self, k, steps):
        self.probed.append(k)
        self.now += self.per_step[k] * steps

    def run(self, chooser, step, steps):
        """The run's own window: ``steps`` steps on the chooser's current count."""
        used, _ = chooser.window(step)
        chooser.record(used, steps, self.per_step[used] * steps)
        return step + steps


def test_the_chooser_keeps_the_faster_count_and_follows_a_change_of_load():
    fake = _FakeRun({1: 1.0, 2: 0.55})  # a quiet machine: two threads win
    n_sites = threads.PROBE_SITE_STEPS  # one step per probe
    chooser = threads.ThreadChooser(2, n_sites, 10**6, clock=fake.clock, busy=lambda: False)
    assert chooser.adaptive and chooser.probe_steps == 1
    assert chooser.window(0) == (2, 0)  # a check is due at the start
    assert chooser.check(0, fake.probe) == 2 and fake.probed == [2, 1]  # both probed
    step, windows = 0, []
    for _ in range(3):  # the choice holds: windows double, only one thread is probed
        used, until = chooser.window(step)
        assert used == 2 and until > 0
        windows.append(until)
        step = fake.run(chooser, step, until)
        fake.probed.clear()
        assert chooser.check(step, fake.probe) == 2 and fake.probed == [1]
    assert windows == [threads.FIRST_WINDOW_PROBES * 2**i for i in range(3)]
    fake.per_step[2] = 3.0  # a CPU hog arrives: two threads lose
    step = fake.run(chooser, step, chooser.window(step)[1])
    assert chooser.check(step, fake.probe) == 1
    assert chooser.checks[-1].measured == 2 and chooser.checks[-1].per_step_many == 3.0
    assert chooser.window(step)[1] == 4 * threads.FIRST_WINDOW_PROBES  # halved
    fake.per_step[2] = 0.55  # the hog is gone: the next check goes back to two
    step = fake.run(chooser, step, chooser.window(step)[1])
    fake.probed.clear()
    assert chooser.check(step, fake.probe) == 2 and fake.probed == [2]
    assert "adaptive between 1 and 2, 6 checks, one thread chosen at 1" in chooser.finish()


def test_a_busy_machine_keeps_one_thread_without_timing_more():
    """Other runnable tasks fill every core: one thread, and no probe of two (a probe on
    a busy machine costs what the second thread loses); a run on two threads is still
    compared with one before it is given up."""
    fake = _FakeRun({1: 1.0, 2: 0.55})
    busy = [True]
    chooser = threads.ThreadChooser(2, threads.PROBE_SITE_STEPS, 10**6, clock=fake.clock,
                                    busy=lambda: busy[0])
    assert chooser.check(0, fake.probe) == 1 and fake.probed == []
    step = fake.run(chooser, 0, chooser.window(0)[1])
    assert chooser.check(step, fake.probe) == 1 and fake.probed == []
    assert chooser.checks[-1].busy and chooser.checks[-1].per_step_one == 1.0
    busy[0] = False  # the load is gone: two threads are timed again, and win
    step = fake.run(chooser, step, chooser.window(step)[1])
    assert chooser.check(step, fake.probe) == 2 and fake.probed == [2]
    busy[0] = True  # busy again, but two threads measured faster than a probe of one
    step = fake.run(chooser, step, chooser.window(step)[1])
    fake.probed.clear()
    assert chooser.check(step, fake.probe) == 2 and fake.probed == [1]


def test_short_and_one_thread_runs_do_not_adapt():
    n_sites = threads.PROBE_SITE_STEPS  # one step per probe
    total = threads.MIN_RUN_PROBES - 1
    short = threads.ThreadChooser(2, n_sites, total, busy=lambda: False)
    assert not short.adaptive and short.window(0) == (2, None)
    assert "run too short" in short.summary()
    crowded = threads.ThreadChooser(2, n_sites, total, busy=lambda: True)
    assert crowded.window(0) == (1, None) and "busy" in crowded.summary()
    single = threads.ThreadChooser(1, n_sites, 10**9, busy=lambda: True)
    assert not single.adaptive and single.window(0) == (1, None)


def test_busy_means_other_runnable_tasks_on_every_core_at_three_looks(monkeypatch):
    import os

    cores = len(os.sched_getaffinity(0))
    looks = []
    monkeypatch.setattr(threads, "other_runnable", lambda: looks.pop(0))
    looks[:] = [cores, cores + 3, cores]
    assert threads.machine_busy()
    looks[:] = [cores + 5, cores - 1, cores + 5]  # a passing spike is not load
    assert not threads.machine_busy()
    looks[:] = [None]
    assert not threads.machine_busy()
    monkeypatch.undo()
    count = threads.other_runnable()
    assert count is None or count >= 0


@needs_two
def test_a_run_switching_thread_counts_equals_the_serial_run(monkeypatch):
    """The adaptive choice changes speed only: a run forced to switch between one and two
    threads at every check is bit-identical to a serial run (calls are cut at samples)."""
    from floquet_breathers.integrators import api

    n = 2 * threads.MIN_SITES_PER_THREAD + 777
    monkeypatch.setattr(threads, "PROBE_SITE_STEPS", n)  # one step per probe
    monkeypatch.setattr(threads, "MIN_RUN_PROBES", 8)
    monkeypatch.setattr(threads, "FIRST_WINDOW_PROBES", 7)  # not a multiple of a sample
    monkeypatch.setattr(threads, "machine_busy", lambda: False)
    ran = []

    class Alternating(threads.ThreadChooser):
        def check(self, step, probe):
            super().check(step, probe)
            self.current = 1 if len(self.checks) % 2 else self.threads
            return self.current

        def record(self, used, steps, seconds):
            ran.append(used)
            super().record(used, steps, seconds)

    monkeypatch.setattr(api, "ThreadChooser", Alternating)
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=0.5, coupling_epsilon=0.2)
    rng = np.random.default_rng(2)
    u0, p0 = rng.uniform(-0.5, 0.5, n), np.zeros(n)
    switching = integrate(params, u0, p0, 3.0, 0.05, sample_every=4, threads=2)
    assert {1, 2} <= set(ran) and len(ran) >= 4
    ran.clear()
    serial = integrate(params, u0, p0, 3.0, 0.05, sample_every=4, threads=1)
    assert set(ran) == {1}
    assert np.array_equal(switching.u, serial.u) and np.array_equal(switching.p, serial.p)
    assert np.array_equal(switching.conserved, serial.conserved)


def test_idle_kernel_threads_are_asked_to_sleep_before_openmp_starts():
    """GNU OpenMP reads its wait policy once, when it is loaded (at numba's first threaded
    kernel): the import sets a passive policy before that, and keeps a user's own."""
    import os
    import subprocess
    import sys

    script = """
import os
import floquet_breathers.integrators
maps = open("/proc/self/maps").read()
print(os.environ.get("OMP_WAIT_POLICY"), "libgomp" in maps)
"""
    env = {k: v for k, v in os.environ.items() if k != threads.WAIT_POLICY_VARIABLE}
    for preset, expected in ((None, "PASSIVE"), ("ACTIVE", "ACTIVE")):
        if preset:
            env[threads.WAIT_POLICY_VARIABLE] = preset
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                             env=env, timeout=120)
        assert out.returncode == 0, out.stderr
        assert out.stdout.split() == [expected, "False"], out.stdout


@needs_two
@pytest.mark.slow
def test_next_to_cpu_hogs_an_adaptive_run_checks_and_equals_the_serial_run(caplog):
    """Two busy-looping processes beside an adaptive run: it checks its thread count as it
    goes (logged), ends, and gives the serial run's numbers bit for bit.  Which count wins
    depends on the machine, so only the behaviour is asserted."""
    import logging
    import subprocess
    import sys

    n = 2 * threads.MIN_SITES_PER_THREAD
    params = LatticeParams(N=n, kappa=0.1, Omega=0.05, h=0.5)
    rng = np.random.default_rng(3)
    u0, p0 = rng.uniform(-0.5, 0.5, n), np.zeros(n)
    probe = -(-threads.PROBE_SITE_STEPS // n)
    t_final = 0.1 * 2 * threads.MIN_RUN_PROBES * probe  # twice the shortest adaptive run
    hog = "import time\nend = time.monotonic() + 300\nwhile time.monotonic() < end:\n    pass"
    hogs = [subprocess.Popen([sys.executable, "-c", hog]) for _ in range(2)]
    try:
        with caplog.at_level(logging.DEBUG, logger=threads.__name__):
            loaded = integrate(params, u0, p0, t_final, 0.1, sample_every=5, threads=2)
    finally:
        for process in hogs:
            process.kill()
            process.wait()
    lines = [r.getMessage() for r in caplog.records if r.name == threads.__name__]
    assert sum(line.startswith("threads at step") for line in lines) >= 2
    assert "adaptive between 1 and 2" in lines[-1]
    serial = integrate(params, u0, p0, t_final, 0.1, sample_every=5, threads=1)
    assert np.array_equal(loaded.u, serial.u) and np.array_equal(loaded.p, serial.p)
    assert np.array_equal(loaded.conserved, serial.conserved)
