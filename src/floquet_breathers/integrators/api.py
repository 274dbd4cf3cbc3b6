"""Entry points of the integrator layer (the sampled runs here, the rest re-exported).

* :func:`evolve` - advance a state over an interval (no sampling), returns the end state.
* :func:`propagate_tangent` - the same with tangent columns; :func:`monodromy` builds
  the Jacobian of the numerical map over an interval (2N x 2N, or (2N+2) x (2N+2) for the
  extended autonomous system with ``t`` and ``E``).
* :func:`integrate` - a sampled trajectory with H and K, as a :class:`Trajectory`.
* :func:`integrate_stream` - the same samples handed to a writer block by block
  (bounded memory, checkpoints, resume from a :class:`RunState`).

Phase-space ordering of matrices: ``(u_0..u_{N-1}, p_0..p_{N-1})``; extended:
``(u_0..u_{N-1}, t, p_0..p_{N-1}, E)``, i.e. coordinates first, then their momenta, so
the symplectic form is ``J = [[0, I], [-I, 0]]`` in both cases.

By job: the time grid in :mod:`.steps`, advancing a state in :mod:`.state`, the tangent
maps in :mod:`.tangent`, the sampled runs (:func:`integrate`, :func:`integrate_stream`)
here; this module re-exports the others' entry points for its callers.
"""

from __future__ import annotations

import math
import numbers
import time as _time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from floquet_breathers.integrators.langevin import SCHEME_NAME as LANGEVIN_SCHEME
from floquet_breathers.integrators.langevin import Thermostat
from floquet_breathers.integrators.lattice_model import (
    energy_scale,
    sampled_hamiltonian,
)
from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, Scheme, get_scheme
from floquet_breathers.integrators.state import (
    Compiled,
    IntegrationBlowUp,
    blow_up_advice,
    checked_state,
    evolve,
    run_state,
)
from floquet_breathers.integrators.steps import (
    MAX_STEPS,
    MIN_STEPS_PER_PERIOD,
    check_dt,
    highest_frequency,
    max_stable_dt,
    required_steps,
    resolved_steps,
)
from floquet_breathers.integrators.tangent import (
    MAX_RECORD_BYTES,
    RecordedOrbit,
    monodromy,
    propagate_tangent,
    record_orbit,
    symplectic_form,
    symplecticity_error,
)
from floquet_breathers.integrators.threads import ThreadChooser, threads_for
from floquet_breathers.integrators.trajectory import Trajectory
from floquet_breathers.model.params import LatticeParams, require_params
from floquet_breathers.progress import NO_PROGRESS, Progress, as_progress

#: Largest relative K error of a run whose status is "ok" (above it: "inaccurate").
K_ERROR_LIMIT = 1e-6


def _check_run(params: LatticeParams, t_final: float, dt: float, t0: float, sample_every: int,
               k_error_limit: float, chosen: Scheme) -> tuple[int, float, int]:
    """Refuse bad run arguments; returns ``(n_steps, dt_used, n_samples)``."""
    require_params(params)
    for name, value in (("t_final", t_final), ("t0", t0)):
        if not (isinstance(value, numbers.Real) and math.isfinite(value)):
            raise ValueError(f"{name} must be a finite number, got {value!r}")
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt must be a positive number, got {dt!r}")
    if not t_final > t0:
        raise ValueError(f"t_final = {t_final} must be larger than t0 = {t0}")
    if not (isinstance(sample_every, int | np.integer) and sample_every >= 1):
        raise ValueError(f"sample_every must be a positive integer, got {sample_every!r}")
    if not (k_error_limit > 0):
        raise ValueError(f"k_error_limit must be a positive number, got {k_error_limit!r}")
    check_dt(params, dt, chosen)
    n_steps = max(1, round((t_final - t0) / dt))
    if n_steps > MAX_STEPS:
        raise ValueError(f"the run needs {n_steps:.3g} steps of dt = {dt:g}, more than the "
                         f"limit {MAX_STEPS:.0e}; use a larger dt (up to "
                         f"{max_stable_dt(params, chosen):.3g}) or a shorter run")
    n_samples = n_steps // sample_every
    if n_samples < 1:
        raise ValueError(f"sample_every = {sample_every} exceeds the {n_steps} steps of the run")
    return n_steps, (t_final - t0) / n_steps, n_samples


def _sample_loop(params: LatticeParams, chosen: Scheme, u: np.ndarray, p: np.ndarray,
                 energy: np.ndarray, t0: float, dt_used: float, sample_every: int, first: int,
                 n_samples: int, chunk: int, threads: int | None,
                 rows: Callable[[int, int], tuple[np.ndarray, np.ndarray, np.ndarray]],
                 progress: Progress | bool | None = False,
                 thermostat: Thermostat | None = None
                 ) -> Iterator[tuple[int, int, bool]]:
    """The one sampling loop of :func:`integrate` and :func:`integrate_stream`.

    Advances ``(u, p, energy)`` in place from sample ``first`` to ``n_samples`` in calls
    of at most ``chunk`` samples; ``rows(start, count)`` gives the arrays (u, p, E rows)
    where samples ``start + 1 .. start + count`` go.  Yields ``(start, written, finite)``
    after each call; stops after a call that met a non-finite state (``finite`` False,
    the last written row being the first non-finite one).

    With more than one thread a long run picks one thread or all of them as it goes
    (:class:`.threads.ThreadChooser`, timing throwaway copies of the state); calls are
    cut at samples only, so the numbers do not depend on the choices.  ``progress``
    counts the samples of a task "integrating" (:mod:`floquet_breathers.progress`).
    """
    c = Compiled.build(params, chosen, thermostat)
    chooser = ThreadChooser(threads_for(params.N, threads=threads), params.N,
                            (n_samples - first) * sample_every)

    def probe(count: int, steps: int) -> None:
        run_state(u.copy(), p.copy(), energy.copy(), float(t0), dt_used, steps, c, count,
                   first_step=done * sample_every)

    bar = as_progress(progress)
    bar.start(n_samples, "integrating")
    bar.advance(first)
    done = first
    try:
        while done < n_samples:
            used, until = chooser.window(done * sample_every)
            if until == 0:
                chooser.check(done * sample_every, probe)
                used, until = chooser.window(done * sample_every)
            todo = min(chunk, n_samples - done)
            if until is not None:  # up to the sample at or after the next check
                todo = min(todo, -(-until // sample_every))
            u_rows, p_rows, e_rows = rows(done, todo)
            began = _time.perf_counter()
            got = run_state(u, p, energy, float(t0), dt_used, sample_every * todo, c, used,
                             sample_every, u_rows, p_rows, e_rows,
                             first_step=done * sample_every)
            chooser.record(used, sample_every * got, _time.perf_counter() - began)
            start, done = done, done + got
            bar.advance(got)
            yield start, got, got == todo
            if got < todo:
                return
    finally:
        chooser.finish()
        bar.close()


def integrate(params: LatticeParams, u0, p0, t_final: float, dt: float,
              scheme: str | Scheme = DEFAULT_SCHEME, sample_every: int = 1, t0: float = 0.0,
              progress: Progress | bool | None = False,
              stop_on_blow_up: bool = True, k_error_limit: float = K_ERROR_LIMIT,
              threads: int | None = None) -> Trajectory:
    """Integrate from ``t0`` to ``t_final`` with step ``dt``, sampling every ``sample_every``.

    The number of steps is ``round((t_final - t0) / dt)`` (so ``dt`` is adjusted by at
    most half a step to land on ``t_final``).  Samples include the initial state.  All
    samples are kept in memory; :func:`integrate_stream` hands them to a writer as they
    come instead (the same loop, the same numbers).

    Raises :class:`IntegrationBlowUp` with the time of the first non-finite sample (of
    the state or of its energy) and what to try when the state blows up (unless
    ``stop_on_blow_up`` is false, in which case the trajectory is cut there and
    ``Trajectory.status`` says so).  A ``dt`` beyond the scheme's linear stability limit
    is refused (:func:`check_dt`); a run whose relative K error exceeds
    ``k_error_limit`` gets the status ``"inaccurate: ..."``.  ``progress`` (a
    :class:`~floquet_breathers.progress.Progress`, or True for a bar on stderr) counts
    the samples.

    Parameters beyond ten: the user-facing entry; after the state and the grid every
    parameter is an independent run setting with a default (one per flag of
    ``simulate``).
    """
    chosen = get_scheme(scheme)
    n_steps, dt_used, n_samples = _check_run(params, t_final, dt, t0, sample_every,
                                             k_error_limit, chosen)
    u, p = checked_state(params, u0, p0)
    u_out = np.empty((n_samples + 1, params.N))
    p_out = np.empty((n_samples + 1, params.N))
    e_out = np.empty(n_samples + 1)
    u_out[0], p_out[0], e_out[0] = u, p, 0.0
    energy = np.zeros(1)
    progress = as_progress(progress)
    # with progress shown, a bar step every 1 % of the samples
    chunk = max(1, min(n_samples, n_samples // 100 if progress is not NO_PROGRESS
                       else n_samples))
    written = 0
    wall = _time.perf_counter()
    status = "ok"
    for start, got, finite in _sample_loop(
            params, chosen, u, p, energy, t0, dt_used, sample_every, 0, n_samples, chunk,
            threads, lambda a, k: (u_out[a + 1:], p_out[a + 1:], e_out[a + 1:]), progress):
        written = start + got
        if not finite:
            t_bad = t0 + written * sample_every * dt_used
            status = f"blow-up: non-finite state at t = {t_bad:.6g}; {blow_up_advice(params)}"
            if stop_on_blow_up:
                raise IntegrationBlowUp(status, t_bad)
    wall = _time.perf_counter() - wall
    rows = written + 1
    times = t0 + np.arange(rows) * sample_every * dt_used
    run = Trajectory.from_samples(params, times, u_out[:rows], p_out[:rows], e_out[:rows],
                                  scheme=chosen.name, dt=dt_used, n_steps=written * sample_every,
                                  wall_time=wall, status=status)
    # a finite state can still overflow its energy (u^2 of u ~ 1e200)
    bad = np.flatnonzero(~(np.isfinite(run.hamiltonian) & np.isfinite(run.energy_momentum)))
    if bad.size and status == "ok":
        t_bad = float(times[bad[0]])
        status = (f"blow-up: non-finite energy at t = {t_bad:.6g} (the state is too large for "
                  f"double precision); {blow_up_advice(params)}")
        if stop_on_blow_up:
            raise IntegrationBlowUp(status, t_bad)
        keep = max(1, int(bad[0]))
        run = Trajectory.from_samples(params, times[:keep], u_out[:keep], p_out[:keep],
                                      e_out[:keep], scheme=chosen.name, dt=dt_used,
                                      n_steps=(keep - 1) * sample_every, wall_time=wall,
                                      status=status)
    if status == "ok" and run.max_relative_k_error > k_error_limit:
        run = replace(run, status=inaccurate_status(run.max_relative_k_error, k_error_limit,
                                                    dt_used))
    return run


def inaccurate_status(k_error: float, limit: float, dt_used: float) -> str:
    """The status of a run whose relative K error ``k_error`` exceeds ``limit``."""
    return (f"inaccurate: max relative K error {k_error:.2e} exceeds {limit:.0e}; use a "
            f"smaller dt (now {dt_used:.4g}) or a higher-order scheme")


@dataclass(frozen=True)
class SampleBlock:
    """Consecutive samples ``first, first + 1, ...`` of a streamed run (sample 0 is the
    state at ``t0``); the arrays are views valid only during the sink's ``write``."""

    first: int
    times: np.ndarray
    u: np.ndarray
    p: np.ndarray
    energy_momentum: np.ndarray
    hamiltonian: np.ndarray

    @property
    def conserved(self) -> np.ndarray:
        """K = H + E at the samples."""
        return self.hamiltonian + self.energy_momentum


@dataclass(frozen=True)
class RunState:
    """The state of a run at sample ``sample`` (what a checkpoint holds to resume):
    ``u``, ``p``, the extended momentum ``energy`` and ``K`` at sample 0 (``k_start``)
    with the largest ``|K - K(0)|`` so far (``k_deviation``)."""

    sample: int
    u: np.ndarray
    p: np.ndarray
    energy: float
    k_start: float
    k_deviation: float = 0.0


@dataclass(frozen=True)
class StreamSummary:
    """What :func:`integrate_stream` did: the fields of :meth:`Trajectory.summary`."""

    samples: int
    t_final: float
    dt: float
    n_steps: int
    scheme: str
    wall_time: float
    max_relative_k_error: float
    H_initial: float
    H_final: float
    status: str
    state: RunState

    def summary(self) -> dict:
        return {"steps": int(self.n_steps), "samples": int(self.samples), "dt": float(self.dt),
                "scheme": self.scheme, "t_final": float(self.t_final),
                "wall_time_s": float(self.wall_time),
                "max_relative_K_error": float(self.max_relative_k_error),
                "H_initial": float(self.H_initial), "H_final": float(self.H_final),
                "status": self.status}


class SampleSink(Protocol):
    """Receiver of a streamed run: ``write`` gets every block of samples with the state
    after it (block arrays are reused after the call returns)."""

    def write(self, block: SampleBlock, state: RunState) -> None: ...


def integrate_stream(params: LatticeParams, u0, p0, t_final: float, dt: float,
                     sink: SampleSink, scheme: str | Scheme = DEFAULT_SCHEME,
                     sample_every: int = 1, t0: float = 0.0,
                     progress: Progress | bool | None = False,
                     k_error_limit: float = K_ERROR_LIMIT, threads: int | None = None,
                     block_rows: int | None = None, resume: RunState | None = None,
                     block_bytes: int = 32 * 2**20, thermostat: Thermostat | None = None
                     ) -> StreamSummary:
    """:func:`integrate` with the samples handed to ``sink`` block by block, so memory
    stays bounded whatever the run length (at most ``block_rows`` samples, by default as
    many as fit in ``block_bytes``).

    The steps, samples, H and K are exactly those of :func:`integrate` (the same loop).
    ``resume`` continues a run from a checkpoint (:class:`RunState`, with the run's
    original ``t0``, ``t_final``, ``dt`` and ``sample_every``): the continued run takes
    exactly the steps of an uninterrupted one.  A blow-up (non-finite state or energy)
    ends the run with that status, the samples before it written; a relative K error
    above ``k_error_limit`` gives the status ``"inaccurate: ..."``.

    With a ``thermostat`` (:class:`.langevin.Thermostat`) the steps are the Langevin
    BAOAB splitting instead of ``scheme`` (whose stability limit it shares with the
    leapfrog's, checked as such); ``K = H + E`` then books the bath's heat in ``E``.

    Parameters beyond ten: :func:`integrate`'s settings plus the sink, the block size,
    the resume state and the heat bath of a streamed run.
    """
    chosen = get_scheme("leapfrog" if thermostat is not None else scheme)
    n_steps, dt_used, n_samples = _check_run(params, t_final, dt, t0, sample_every,
                                             k_error_limit, chosen)
    n = params.N
    # a block fits in block_bytes and takes at most ~2^21 site-steps (a fraction of a
    # second), so Ctrl-C and checkpoints are never far away
    rows = block_rows or max(1, min(n_samples, block_bytes // (16 * n + 8),
                                    2**21 // (sample_every * n)))
    u_buf = np.empty((rows + 1, n))
    p_buf = np.empty((rows + 1, n))
    e_buf = np.empty(rows + 1)
    energy = np.zeros(1)
    if resume is None:
        u, p = checked_state(params, u0, p0)
        h0 = float(sampled_hamiltonian(params, t0, u, p))
        state = RunState(0, u.copy(), p.copy(), 0.0, h0)
        block = SampleBlock(0, np.array([float(t0)]), u[None, :], p[None, :], np.zeros(1),
                            np.array([h0]))
        sink.write(block, state)
    else:
        if not 0 <= resume.sample <= n_samples:
            raise ValueError(f"the checkpoint is at sample {resume.sample}, outside the run's "
                             f"0..{n_samples}")
        u, p = checked_state(params, resume.u, resume.p)
        energy[0] = resume.energy
        state = resume
    k0 = state.k_start
    # a damped or driven run: the largest |H| and |E| seen (from the resumed state on)
    bath = thermostat is not None
    scale = energy_scale(params, k0, [] if resume is None else [
        float(sampled_hamiltonian(params, t0 + state.sample * sample_every * dt_used, u, p))],
        [state.energy], bath)
    deviation = state.k_deviation
    h_last = k0 if resume is None else math.nan
    wall = _time.perf_counter()
    status = "ok"
    for start, got, finite in _sample_loop(
            params, chosen, u, p, energy, t0, dt_used, sample_every, state.sample, n_samples,
            rows, threads, lambda a, k: (u_buf, p_buf, e_buf), progress, thermostat):
        times = t0 + np.arange(start + 1, start + got + 1) * sample_every * dt_used
        h = sampled_hamiltonian(params, times, u_buf[:got], p_buf[:got], threads=threads)
        good = np.isfinite(h) & np.isfinite(e_buf[:got])
        if finite and not good.all():
            status = (f"blow-up: non-finite energy at t = {times[~good][0]:.6g} (the state is "
                      f"too large for double precision); {blow_up_advice(params)}")
        elif not finite:
            status = (f"blow-up: non-finite state at t = {times[-1]:.6g}; "
                      f"{blow_up_advice(params)}")
        keep = got if status == "ok" else int(np.argmin(good))
        if keep:
            k = h[:keep] + e_buf[:keep]
            deviation = max(deviation, float(np.max(np.abs(k - k0))))
            scale = max(scale, energy_scale(params, k0, h[:keep], e_buf[:keep], bath))
            h_last = float(h[keep - 1])
            index = start + keep
            state = RunState(index, u_buf[keep - 1].copy(), p_buf[keep - 1].copy(),
                             float(e_buf[keep - 1]), k0, deviation)
            sink.write(SampleBlock(start + 1, times[:keep], u_buf[:keep], p_buf[:keep],
                                   e_buf[:keep], h[:keep]), state)
        if status != "ok":
            break
    wall = _time.perf_counter() - wall
    k_error = deviation / scale
    if status == "ok" and k_error > k_error_limit:
        status = inaccurate_status(k_error, k_error_limit, dt_used)
    return StreamSummary(samples=state.sample + 1, t_final=t0 + state.sample * sample_every
                         * dt_used, dt=dt_used, n_steps=state.sample * sample_every,
                         scheme=LANGEVIN_SCHEME if thermostat is not None else chosen.name,
                         wall_time=wall, max_relative_k_error=k_error,
                         H_initial=k0, H_final=h_last, status=status, state=state)


#: This module's entry points and those it re-exports from :mod:`.steps`, :mod:`.state`
#: and :mod:`.tangent`.
__all__ = ["K_ERROR_LIMIT", "MAX_RECORD_BYTES", "MAX_STEPS", "MIN_STEPS_PER_PERIOD",
           "IntegrationBlowUp", "RecordedOrbit", "RunState", "SampleBlock", "SampleSink",
           "StreamSummary", "check_dt", "evolve", "highest_frequency", "inaccurate_status",
           "integrate", "integrate_stream", "max_stable_dt", "monodromy", "propagate_tangent",
           "record_orbit", "required_steps", "resolved_steps", "symplectic_form",
           "symplecticity_error"]
