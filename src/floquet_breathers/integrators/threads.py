"""How many threads the kernels use: one setting, with a default that is right.

* ``threads=None`` (the default of every integrator call) follows the process setting:
  :func:`set_threads`, else the environment variable ``FLOQUET_BREATHERS_THREADS``, else
  all cores (``numba.config.NUMBA_NUM_THREADS``).
* Small problems run on one thread whatever the setting: below :data:`MIN_SITES_PER_THREAD`
  sites per thread (state alone) or :data:`MIN_WORK_PER_THREAD` site-columns per thread
  (tangent maps) the threads would wait on each other longer than they compute.
* Workers of the process pool and of Dask sweeps are set to one thread each
  (:func:`single_thread_worker`), so a sweep never runs more threads than cores.

Threaded and serial runs give identical numbers: the state alone is advanced in blocks of
sites fixed by N (:data:`.kernels.STATE_BLOCK_SITES`) whose ``dV/dt`` sums are added in
block order; the tangent columns are computed block by block with identical arithmetic;
the energies of the samples are summed one sample per thread.
"""

from __future__ import annotations

import os

#: Environment variable holding the default thread count.
ENV_VARIABLE = "FLOQUET_BREATHERS_THREADS"
#: Fewest sites per thread for the threaded state kernel.
MIN_SITES_PER_THREAD = 20_000
#: Fewest site-columns (N x columns) per thread for the threaded tangent kernel.
MIN_WORK_PER_THREAD = 8_000

_setting: int | None = None


def available_threads() -> int:
    """Threads numba may use in this process (cores, or ``NUMBA_NUM_THREADS``)."""
    from numba import config

    return int(config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]


def _check(threads: int, what: str) -> int:
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 1:
        raise ValueError(f"{what} must be a positive integer, got {threads!r}")
    return min(int(threads), available_threads())


def set_threads(threads: int | None) -> None:
    """Set this process's thread count (``None``: back to the environment / all cores)."""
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


__all__ = ["ENV_VARIABLE", "MIN_SITES_PER_THREAD", "MIN_WORK_PER_THREAD", "apply",
           "available_threads", "fork_is_safe", "get_threads", "set_threads",
           "single_thread_worker", "threads_for"]
