"""Run many independent jobs: in-process, on a local process pool, or on a Dask cluster.

:func:`run_sweep` skips the jobs whose result file already exists in the output folder,
runs the others and saves each result *in this process* as soon as it arrives (so the
same code works when the workers are on other machines), atomically, to
``<out>/<key>.h5``.  A job that raises is recorded in ``<out>/<key>.failed.json`` with
its message and traceback and does not stop the sweep; it is retried on the next run
unless ``retry_failed=False``.  An interrupted sweep (killed, Ctrl-C) therefore
resumes where it stopped by running it again.

Backends:

* ``workers=0``: in this process, one job after the other (debugging, small runs);
* default: :class:`concurrent.futures.ProcessPoolExecutor` with ``workers`` processes
  (default: the CPUs available to this process).  The workers end with their parent:
  on Linux the kernel kills them when it dies (``PR_SET_PDEATHSIG``), elsewhere each
  worker watches its parent PID once a second; they ignore SIGINT (Ctrl-C reaches the
  parent, which kills them) and the parent kills them at once when it is interrupted
  or terminated, so only the finished jobs (already saved) remain;
* ``scheduler="tcp://host:8786"``: a Dask distributed cluster through
  ``dask.distributed.Client(scheduler)``.  Dask is optional and imported only then.

Every worker (pool process or Dask task) runs the kernels on one thread
(:func:`~floquet_breathers.integrators.threads.single_thread_worker`): the sweep is
parallel over jobs, and threads inside the workers would only oversubscribe the cores.
"""

from __future__ import annotations

import ctypes
import datetime as _dt
import multiprocessing
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Generator, Iterable, Mapping
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from floquet_breathers._repr import Displayed, number
from floquet_breathers.integrators.threads import fork_is_safe, single_thread_worker
from floquet_breathers.io import write_json_atomic
from floquet_breathers.progress import Progress, as_progress
from floquet_breathers.sweeps.jobs import (
    Job,
    SweepError,
    check_jobs,
    failure_path,
    is_done,
    result_path,
    save_result,
)

DASK_HINT = 'pip install "dask[distributed]"'


@dataclass(frozen=True)
class JobOutcome:
    """What happened to one job.

    Attributes
    ----------
    key : str
    status : {"done", "skipped", "failed"}
        Computed now, found finished from an earlier run, or raised.
    path : Path
        Result file (``done`` / ``skipped``) or failure record (``failed``).
    message : str
        Error message of a failed job (empty otherwise).
    seconds : float
        Time spent in the job function (0 when skipped).
    worker : str
        Where it ran (``"pid 1234 on host"``; empty when skipped).
    """

    key: str
    status: str
    path: Path
    message: str = ""
    seconds: float = 0.0
    worker: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"key": self.key, "status": self.status, "path": str(self.path),
                "message": self.message, "seconds": self.seconds, "worker": self.worker}


@dataclass(frozen=True, repr=False)
class SweepReport(Displayed):
    """Outcomes of a sweep run, in the order the jobs finished (skipped ones first)."""

    out_dir: Path
    backend: str
    workers: int
    outcomes: tuple[JobOutcome, ...]
    seconds: float

    def _with(self, status: str) -> list[JobOutcome]:
        return [o for o in self.outcomes if o.status == status]

    @property
    def done(self) -> list[JobOutcome]:
        return self._with("done")

    @property
    def skipped(self) -> list[JobOutcome]:
        return self._with("skipped")

    @property
    def failed(self) -> list[JobOutcome]:
        return self._with("failed")

    @property
    def ok(self) -> bool:
        return not self.failed

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [
            ("out_dir", repr(str(self.out_dir))), ("backend", self.backend),
            ("done", len(self.done)), ("skipped", len(self.skipped)),
            ("failed", len(self.failed)), ("seconds", number(self.seconds, 3)),
            ("status", "'ok'" if self.ok else "'failed jobs'")]
        return fields, [(f"failed {o.key}", o.message) for o in self.failed]

    def summary(self) -> str:
        """What ran, what was skipped and why a job failed (one line each)."""
        lines = [f"sweep in {self.out_dir} ({self.backend}, {self.workers} worker(s)): "
                 f"{len(self.done)} done, {len(self.skipped)} already finished, "
                 f"{len(self.failed)} failed, {self.seconds:.1f} s"]
        lines += [f"  failed {o.key}: {o.message}" for o in self.failed]
        return "\n".join(lines)

    def to_dict(self) -> dict[str, Any]:
        return {"out_dir": str(self.out_dir), "backend": self.backend, "workers": self.workers,
                "seconds": self.seconds, "done": len(self.done), "skipped": len(self.skipped),
                "failed": len(self.failed), "outcomes": [o.to_dict() for o in self.outcomes]}


# -- executing one job (in the worker) -------------------------------------------------------
def execute_job(function: Callable[..., Any], kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """Run ``function(**kwargs)`` and return ``{"result"}`` or ``{"error", "traceback"}``
    with the time and the worker's identity; never raises (so any exception, picklable
    or not, reaches the parent as text)."""
    start = time.perf_counter()
    worker = f"pid {os.getpid()} on {os.uname().nodename}"
    try:
        result = function(**dict(kwargs))
    except Exception as exc:  # recorded, the sweep goes on
        return {"error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc(),
                "seconds": time.perf_counter() - start, "worker": worker}
    return {"result": result, "seconds": time.perf_counter() - start, "worker": worker}


# -- backends ---------------------------------------------------------------------------------
def available_cores() -> int:
    """CPUs this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


#: What a backend yields: each job with its worker's answer, as they finish.
Answers = Generator[tuple[Job, dict[str, Any]], None, None]


def _inline(jobs: list[Job]) -> Answers:
    for job in jobs:
        yield job, execute_job(job.function, job.kwargs)


_PR_SET_PDEATHSIG = 1


def _watch_parent(parent: int) -> None:
    while True:
        time.sleep(1.0)
        if os.getppid() != parent:
            os._exit(1)


def execute_job_one_thread(function: Callable[..., Any], kwargs: Mapping[str, Any]
                           ) -> dict[str, Any]:
    """:func:`execute_job` on one kernel thread (:func:`threads.single_thread_worker`):
    what a Dask worker runs, so workers sharing a machine do not oversubscribe it."""
    single_thread_worker()
    return execute_job(function, kwargs)


def _worker_init(parent: int) -> None:
    """Initializer of a pool worker: one kernel thread, die with the parent, leave Ctrl-C
    to the parent."""
    single_thread_worker()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent:  # the parent died before the line above
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True).start()


def _kill_workers(executor: ProcessPoolExecutor) -> None:
    for process in list((getattr(executor, "_processes", None) or {}).values()):
        try:
            process.kill()
        except (OSError, ValueError, AttributeError):
            continue
    for process in list((getattr(executor, "_processes", None) or {}).values()):
        try:
            process.join(timeout=5)
        except (OSError, ValueError, AssertionError, AttributeError):
            continue


def _process_pool(jobs: list[Job], workers: int) -> Answers:
    # workers are forked (fast, the imports inherited) unless this process has run
    # threaded kernels: then they are spawned, as a forked child would be killed
    context = None if fork_is_safe() else multiprocessing.get_context("spawn")
    executor = ProcessPoolExecutor(max_workers=workers, initializer=_worker_init,
                                   initargs=(os.getpid(),), mp_context=context)
    try:
        futures = {executor.submit(execute_job, job.function, dict(job.kwargs)): job
                   for job in jobs}
        for future in as_completed(futures):
            job = futures[future]
            try:
                yield job, future.result()
            except Exception as exc:  # the worker died (e.g. killed) or could not unpickle
                yield job, {"error": f"{type(exc).__name__}: {exc}", "traceback": "",
                            "seconds": 0.0, "worker": "process pool"}
    except BaseException:
        # interrupted (Ctrl-C, SIGTERM, the consumer stopped): the running jobs are
        # abandoned, so stop their workers now instead of waiting for them
        _kill_workers(executor)
        executor.shutdown(wait=False, cancel_futures=True)
        raise
    executor.shutdown(wait=True, cancel_futures=True)


def import_distributed():
    """The ``dask.distributed`` module, or :class:`SweepError` saying how to install it."""
    try:
        import dask.distributed as distributed
    except ImportError as exc:
        raise SweepError(
            f"a Dask scheduler address was given but dask.distributed is not installed "
            f"({exc}); install it with: {DASK_HINT} (or run without --scheduler to use the "
            "local process pool)") from None
    return distributed


def _dask(jobs: list[Job], scheduler: str) -> Answers:
    distributed = import_distributed()
    try:
        client = distributed.Client(scheduler)
    except OSError as exc:
        raise SweepError(f"cannot connect to the Dask scheduler at {scheduler!r}: {exc}; "
                         "check the address (e.g. tcp://host:8786) and that it is running"
                         ) from None
    try:
        stamp = _dt.datetime.now().strftime("%Y%m%d%H%M%S%f")
        futures = {client.submit(execute_job_one_thread, job.function, dict(job.kwargs),
                                 key=f"floquet-{job.key}-{stamp}", pure=False): job
                   for job in jobs}
        for future in distributed.as_completed(list(futures)):
            job = futures[future]
            try:
                yield job, future.result()
            except Exception as exc:  # a lost worker, a cancelled task
                yield job, {"error": f"{type(exc).__name__}: {exc}", "traceback": "",
                            "seconds": 0.0, "worker": f"dask {scheduler}"}
    finally:
        client.close()


# -- the sweep --------------------------------------------------------------------------------
def _manifest(out_dir: Path, jobs: list[Job], status: dict[str, str], backend: str) -> None:
    write_json_atomic(out_dir / "sweep.json", {
        "updated": _dt.datetime.now(_dt.timezone.utc).isoformat(), "backend": backend,
        "jobs": [{"key": j.key, "function": f"{j.function.__module__}.{j.function.__qualname__}",
                  "status": status.get(j.key, "pending")} for j in jobs]})


def run_sweep(jobs: Iterable[Job], out_dir: str | os.PathLike[str], workers: int | None = None,
              scheduler: str | None = None, progress: Progress | bool | None = True,
              retry_failed: bool = True,
              report: Callable[[JobOutcome], None] | None = None) -> SweepReport:
    """Run the unfinished jobs and save every result as soon as it arrives.

    Parameters
    ----------
    jobs : iterable of Job
        Keys must be unique.
    out_dir : path-like
        Output folder (created); ``<key>.h5`` per finished job.
    workers : int, optional
        Local processes (default: available cores); ``0`` runs the jobs in this process.
        Ignored with ``scheduler``.
    scheduler : str, optional
        Address of a Dask distributed scheduler; needs ``pip install "dask[distributed]"``.
    progress : Progress or bool
        Count the finished jobs in a task "sweep" (:mod:`floquet_breathers.progress`;
        True: a bar on stderr), with a note per failed job.
    retry_failed : bool
        Run again the jobs that failed in an earlier run (default); otherwise skip them.
    report : callable, optional
        Called with each :class:`JobOutcome` as it happens.

    Returns
    -------
    SweepReport
    """
    start = time.perf_counter()
    jobs = check_jobs(list(jobs))
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if scheduler is not None:
        import_distributed()  # fail early, before anything is written
        backend, n_workers = f"dask {scheduler}", 0
    else:
        if workers is None:
            workers = available_cores()
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 0:
            raise SweepError(f"workers must be an integer >= 0 (0: run in this process), got "
                             f"{workers!r}")
        backend = "in-process" if workers == 0 else "process pool"
        n_workers = max(1, workers)

    outcomes: list[JobOutcome] = []
    status: dict[str, str] = {}
    pending: list[Job] = []
    for job in jobs:
        failed_before = failure_path(out_dir, job.key).exists()
        if is_done(out_dir, job.key):
            outcome = JobOutcome(job.key, "skipped", result_path(out_dir, job.key))
        elif failed_before and not retry_failed:
            outcome = JobOutcome(job.key, "skipped", failure_path(out_dir, job.key),
                                 "failed in an earlier run (retry_failed=False)")
        else:
            pending.append(job)
            continue
        outcomes.append(outcome)
        status[job.key] = "done" if outcome.path.suffix == ".h5" else "failed"
        if report is not None:
            report(outcome)
    _manifest(out_dir, jobs, status, backend)
    if scheduler is not None:
        stream = _dask(pending, scheduler)
    elif workers == 0 or not pending:
        stream = _inline(pending)
    else:
        stream = _process_pool(pending, min(n_workers, len(pending)))
    bar = as_progress(progress)
    bar.start(len(pending), "sweep")
    try:
        for job, answer in stream:
            outcome = _record(out_dir, job, answer)
            outcomes.append(outcome)
            status[job.key] = outcome.status
            _manifest(out_dir, jobs, status, backend)
            bar.advance(1)
            if outcome.status == "failed":
                bar.note(f"job {job.key} failed: {outcome.message}")
            if report is not None:
                report(outcome)
    finally:
        bar.close()
        stream.close()  # shuts the pool / client down also when interrupted
    return SweepReport(out_dir, backend, n_workers, tuple(outcomes), time.perf_counter() - start)


def _record(out_dir: Path, job: Job, answer: dict[str, Any]) -> JobOutcome:
    """Save a job's result (or its failure) atomically."""
    seconds = float(answer.get("seconds", 0.0))
    worker = str(answer.get("worker", ""))
    fail = failure_path(out_dir, job.key)
    if "error" not in answer:
        path = result_path(out_dir, job.key)
        try:
            save_result(answer["result"], path, job.key)
        except Exception as exc:  # an unsavable result is that job's failure
            answer = {"error": f"saving the result failed: {type(exc).__name__}: {exc}",
                      "traceback": traceback.format_exc()}
        else:
            if fail.exists():
                fail.unlink()
            return JobOutcome(job.key, "done", path, "", seconds, worker)
    write_json_atomic(fail, {"key": job.key, "error": answer["error"],
                             "traceback": answer.get("traceback", ""), "worker": worker,
                             "kwargs": {k: repr(v) for k, v in job.kwargs.items()}})
    return JobOutcome(job.key, "failed", fail, str(answer["error"]), seconds, worker)


__all__ = ["DASK_HINT", "JobOutcome", "SweepReport", "available_cores", "execute_job",
           "import_distributed", "run_sweep"]
