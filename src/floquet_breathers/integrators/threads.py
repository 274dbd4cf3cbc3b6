"""How many threads the kernels use: one setting, with a default that is right.

* ``threads=None`` (the default of every integrator call) follows the process setting:
  :func:`set_threads`, else the environment variable ``FLOQUET_BREATHERS_THREADS``, else
  all cores (``numba.config.NUMBA_NUM_THREADS``).
* Small problems run on one thread whatever the setting: below :data:`MIN_SITES_PER_THREAD`
  sites per thread (state alone) or :data:`MIN_WORK_PER_THREAD` site-columns per thread
  (tangent maps) the threads would wait on each other longer than they compute.
* Workers of the process pool and of Dask sweeps are set to one thread each
  (:func:`single_thread_worker`), so a sweep never runs more threads than cores.
* A thread count outside ``1 .. available_threads()`` is refused (ValueError naming the
  range); the command line's ``--threads`` reduces it to the cores with a note.

Robust to a loaded machine (two threads never much slower than one):

* Idle kernel threads sleep instead of spinning: ``OMP_WAIT_POLICY=PASSIVE`` is set at
  import, unless the environment sets a policy, before numba starts GNU OpenMP (which reads
  it once).  The kernels fork and join once per integrator stage; spinning threads at
  those joins burn the cores that a descheduled partner or another process needs, which
  made two threads up to ten times slower than one next to a CPU hog.
* Long sampled runs (:func:`~floquet_breathers.integrators.integrate` and its stream)
  choose between one thread and ``n`` as they go (:class:`ThreadChooser`): the count
  that ran the last window is rated by it, the other by a few steps of a throwaway copy
  of the state; the faster runs the next window of samples, and windows double while
  the choice holds.  While other runnable tasks fill every core (:func:`machine_busy`)
  one thread is kept without timing more; a short run busy at its start runs on one.
  Each choice is logged (logger ``floquet_breathers.integrators.threads``, level DEBUG).

Threaded and serial runs give identical numbers: the state alone is advanced in blocks of
sites fixed by N (:data:`.kernels.STATE_BLOCK_SITES`) whose ``dV/dt`` sums are added in
block order; the tangent columns are computed block by block with identical arithmetic;
the energies of the samples are summed one sample per thread.
"""

from __future__ import annotations

import logging
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass

#: Environment variable holding the default thread count.
ENV_VARIABLE = "FLOQUET_BREATHERS_THREADS"
#: Fewest sites per thread for the threaded state kernel.
MIN_SITES_PER_THREAD = 20_000
#: Fewest site-columns (N x columns) per thread for the threaded tangent kernel.
MIN_WORK_PER_THREAD = 8_000

#: GNU OpenMP's wait policy variable (read once, when numba first starts its threads).
WAIT_POLICY_VARIABLE = "OMP_WAIT_POLICY"
#: Work of one timing probe of :class:`ThreadChooser`, in site-steps (about 40 ms on one
#: thread for the cantilever chain; at least one step).
PROBE_SITE_STEPS = 300_000
#: A run adapts only when it is at least this many probe lengths long (so the probes
#: cost a few per cent at most); shorter runs keep the asked-for thread count (one
#: thread if the machine is busy at their start).
MIN_RUN_PROBES = 128
#: Steps of the first window after a check, in probe lengths; doubled while the choice
#: holds, halved when it changes, within ``FIRST_WINDOW_PROBES .. MAX_WINDOW_PROBES``.
FIRST_WINDOW_PROBES = 16
MAX_WINDOW_PROBES = 512

_setting: int | None = None
_log = logging.getLogger(__name__)
# Before numba's threading layer starts (it starts at the first threaded kernel or
# set_num_threads): idle OpenMP threads sleep at the joins instead of spinning.
os.environ.setdefault(WAIT_POLICY_VARIABLE, "PASSIVE")


def available_threads() -> int:
    """Threads numba may use in this process (cores, or ``NUMBA_NUM_THREADS``)."""
    from numba import config

    return int(config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]


def _check(threads: int, what: str) -> int:
    """``threads`` if it is an integer in ``1 .. available_threads()``, else ValueError."""
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"{what} must be a positive integer, got {threads!r}")
    available = available_threads()
    if threads > available:
        raise ValueError(f"{what} = {threads} exceeds the {available} kernel threads of this "
                         f"machine (cores or NUMBA_NUM_THREADS): use 1 .. {available}")
    return int(threads)


def set_threads(threads: int | None) -> None:
    """Set this process's thread count (``None``: back to the environment / all cores).

    Raises ValueError for a count outside ``1 .. available_threads()``.
    """
    global _setting
    _setting = None if threads is None else _check(threads, "threads")


def get_threads() -> int:
    """The thread count that ``threads=None`` means now."""
    if _setting is not None:
        return _setting
    text = os.environ.get(ENV_VARIABLE, "").strip()
    if text:
        try:
            value = int(text)
        except ValueError:
            raise ValueError(f"{ENV_VARIABLE}={text!r} must be a positive integer") from None
        return _check(value, ENV_VARIABLE)
    return available_threads()


def threads_for(n_sites: int, n_columns: int = 0, threads: int | None = None) -> int:
    """Threads to use for a problem of ``n_sites`` (and ``n_columns`` tangent columns)."""
    wanted = get_threads() if threads is None else _check(threads, "threads")
    if n_columns:
        useful = (n_sites * n_columns) // MIN_WORK_PER_THREAD
    else:
        useful = n_sites // MIN_SITES_PER_THREAD
    return max(1, min(wanted, useful, n_columns if n_columns else wanted))


def other_runnable() -> int | None:
    """Tasks runnable on the machine now besides the caller (``/proc/loadavg``; ``None``
    where that cannot be read)."""
    try:
        with open("/proc/loadavg") as handle:
            running = int(handle.read().split()[3].split("/")[0])
    except (OSError, IndexError, ValueError):
        return None
    return max(0, running - 1)


def machine_busy() -> bool:
    """Whether other runnable tasks fill every core, so an extra kernel thread could only
    take turns with them: the fewest of three looks 1 ms apart (a passing spike is not
    load) against the cores this process may use.  False where it cannot be told."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    fewest = None
    for look in range(3):
        if look:
            time.sleep(0.001)
        count = other_runnable()
        if count is None:
            return False
        fewest = count if fewest is None else min(fewest, count)
    return fewest is not None and fewest >= cores


@dataclass(frozen=True)
class ThreadCheck:
    """One check of :class:`ThreadChooser` at ``step``: seconds per step on one thread and
    on ``threads`` (``measured``: the count whose rate came from the window just run, 0 when
    none; a count neither measured nor probed has ``nan``), whether the machine was
    ``busy`` (:func:`machine_busy`), and the count ``chosen`` for the next window."""

    step: int
    threads: int
    per_step_one: float
    per_step_many: float
    measured: int
    busy: bool
    chosen: int


class ThreadChooser:
    """One thread or ``threads`` for a long run, chosen by timing both now and then.

    A check compares seconds per step on one thread and on ``threads``: the count that
    ran the window just finished is rated by that window (:meth:`record`), the other by
    ``probe(k, steps)`` (a throwaway copy of the state advanced ``probe_steps`` steps on
    ``k`` threads); at the first check both are probed.  The faster runs the next window.
    While the machine is busy (:func:`machine_busy`: other runnable tasks fill every
    core) one thread is kept without probing more (a run on ``threads`` is still compared
    with a probe of one thread first).  A window is :data:`FIRST_WINDOW_PROBES` probe
    lengths, doubled at each check that confirms the choice (up to
    :data:`MAX_WINDOW_PROBES`) and halved at one that changes it, so the probes cost a
    few per cent.  Which count runs changes only the speed: the
    threaded and serial kernels give identical numbers, and runs are cut at samples only.

    Runs shorter than :data:`MIN_RUN_PROBES` probe lengths and one-thread runs do not
    adapt: :meth:`window` is then the whole run, on ``threads``, or on one thread if the
    machine is busy at the start.

    Parameters
    ----------
    threads : int
        The thread count asked for (:func:`threads_for`).
    n_sites, total_steps : int
        Size of the run (sites, steps still to take).
    clock : callable, optional
        Seconds now (``time.perf_counter``; a test passes its own).
    busy : callable, optional
        Whether the machine is busy now (:func:`machine_busy`; a test passes its own).
    """

    def __init__(self, threads: int, n_sites: int, total_steps: int,
                 clock: Callable[[], float] = time.perf_counter,
                 busy: Callable[[], bool] | None = None) -> None:
        self.threads = threads
        self.probe_steps = max(1, -(-PROBE_SITE_STEPS // max(1, n_sites)))
        self.adaptive = threads > 1 and total_steps >= MIN_RUN_PROBES * self.probe_steps
        self.checks: list[ThreadCheck] = []
        self._clock = clock
        self._busy = machine_busy if busy is None else busy
        self.busy_at_start = threads > 1 and not self.adaptive and self._busy()
        self.current = 1 if self.busy_at_start else threads
        self._window_probes = FIRST_WINDOW_PROBES
        self._next_check = 0
        self._run_seconds = 0.0
        self._run_steps = 0

    def window(self, step: int) -> tuple[int, int | None]:
        """(threads, steps until the next check or ``None``: no more checks) at ``step``."""
        if not self.adaptive:
            return self.current, None
        return self.current, max(0, self._next_check - step)

    def record(self, threads: int, steps: int, seconds: float) -> None:
        """A call of the run took ``seconds`` for ``steps`` steps on ``threads``."""
        if threads == self.current:
            self._run_seconds += seconds
            self._run_steps += steps

    def _probe(self, probe: Callable[[int, int], object], threads: int) -> float:
        start = self._clock()
        probe(threads, self.probe_steps)
        return (self._clock() - start) / self.probe_steps

    def check(self, step: int, probe: Callable[[int, int], object]) -> int:
        """Rate one thread and ``threads`` at ``step`` (``probe`` runs a throwaway copy);
        returns the count for the next window, and logs the choice."""
        measured = self.current if self.checks and self._run_steps >= self.probe_steps else 0
        busy = self._busy()
        rate = {}
        if busy and measured != self.threads:  # one thread, without timing the other
            rate = {self.threads: math.nan, 1: math.nan}
            if measured:
                rate[1] = self._run_seconds / self._run_steps
            chosen = 1
        else:
            for k in (self.threads, 1):
                rate[k] = (self._run_seconds / self._run_steps if k == measured
                           else self._probe(probe, k))
            chosen = 1 if rate[1] < rate[self.threads] else self.threads
        if not self.checks:
            self._window_probes = FIRST_WINDOW_PROBES
        elif chosen == self.current:
            self._window_probes = min(2 * self._window_probes, MAX_WINDOW_PROBES)
        else:
            self._window_probes = max(self._window_probes // 2, FIRST_WINDOW_PROBES)
        self.current = chosen
        self._next_check = step + self._window_probes * self.probe_steps
        self._run_seconds, self._run_steps = 0.0, 0
        self.checks.append(ThreadCheck(step, self.threads, rate[1], rate[self.threads],
                                       measured, busy, chosen))
        how = f"{measured} measured on the run" if measured else "none measured"
        _log.debug("threads at step %d: %.4g s per step on 1 thread, %.4g s on %d (%s%s); "
                   "running %d until step %d", step, rate[1], rate[self.threads], self.threads,
                   how, ", machine busy" if busy else "", chosen, self._next_check)
        return chosen

    def finish(self) -> str:
        """:meth:`summary`, logged (DEBUG) at the end of a run."""
        line = self.summary()
        _log.debug(line)
        return line

    def summary(self) -> str:
        """One line: the thread counts used and why."""
        if not self.adaptive:
            if self.threads == 1:
                return "threads: 1 (one thread asked for)"
            return (f"threads: {self.current} of {self.threads} (run too short to time"
                    + ("; the machine was busy: other runnable tasks filled every core)"
                       if self.busy_at_start else ")"))
        serial = sum(c.chosen == 1 for c in self.checks)
        return (f"threads: adaptive between 1 and {self.threads}, {len(self.checks)} checks, "
                f"one thread chosen at {serial}")


def apply(threads: int) -> None:
    """Make numba's parallel loops in this thread use ``threads`` threads."""
    from numba import set_num_threads

    set_num_threads(threads)


def fork_is_safe() -> bool:
    """Whether this process may fork workers: not once numba's parallel threads have run
    in it (a forked child of a process using GNU OpenMP is killed when it uses OpenMP
    itself), nor when that cannot be told."""
    try:
        from numba.np.ufunc import parallel
    except ImportError:  # pragma: no cover - numba is a dependency
        return False
    return getattr(parallel, "_is_initialized", True) is False


def single_thread_worker() -> None:
    """Initializer of sweep workers: one thread per worker (no oversubscription)."""
    os.environ[ENV_VARIABLE] = "1"
    set_threads(1)


__all__ = ["ENV_VARIABLE", "MIN_SITES_PER_THREAD", "MIN_WORK_PER_THREAD", "ThreadCheck",
           "ThreadChooser", "WAIT_POLICY_VARIABLE", "apply", "available_threads",
           "fork_is_safe", "get_threads", "machine_busy", "other_runnable", "set_threads",
           "single_thread_worker", "threads_for"]
