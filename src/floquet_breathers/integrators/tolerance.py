"""The time step for a tolerance: :func:`dt_for_tolerance`.

For a symplectic scheme of order ``r`` the relative error of the conserved ``K = H + E``
stays bounded over a run and scales as (for a damped, driven lattice ``E`` holds the
energy the damping took and the drive's work, so ``K`` is the energy balance and its
error converges at the same order: :mod:`.kernels`)

.. math::

    \\varepsilon(\\Delta t) = \\max_t \\frac{|K(t) - K(0)|}{|K(0)|} \\approx C\\,\\Delta t^{r},

so one short probe run at a trial step ``dt_1`` with error ``eps_1`` gives the step for a
tolerance ``tol``: ``dt = dt_1 (s tol / eps_1)^(1/r)`` with a safety factor ``s`` (the
long run visits states the probe did not).  A second probe at that ``dt`` checks the
prediction and corrects it once more with the same law.  The step is never beyond
:func:`~floquet_breathers.integrators.max_stable_dt` (scaled by :data:`STABLE_FRACTION`)
nor coarser than :data:`~floquet_breathers.integrators.MIN_STEPS_PER_PERIOD` steps per
modulation period and per drive period; the resolution of the fastest mode is left to
the tolerance (the K error measures it).  A tolerance that would need more than
:data:`~floquet_breathers.integrators.MAX_STEPS` steps is refused with the estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from floquet_breathers.integrators.api import (
    MAX_STEPS,
    MIN_STEPS_PER_PERIOD,
    RunState,
    SampleBlock,
    integrate_stream,
    max_stable_dt,
)
from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, Scheme, get_scheme
from floquet_breathers.model.params import LatticeParams

#: Default tolerance of the relative K error over a run.
DEFAULT_TOL = 1e-10
#: Target error of the prediction, as a fraction of the tolerance.
SAFETY = 0.3
#: Largest step as a fraction of the linear stability limit.
STABLE_FRACTION = 0.8
#: Samples of K taken along one probe.
PROBE_SAMPLES = 400
#: Most probe runs of one choice.
MAX_PROBES = 6
#: Errors below this are round-off, not the scheme's error (no fit from them).
ROUND_OFF = 1e-14


@dataclass(frozen=True)
class StepChoice:
    """The chosen ``dt`` and the probes behind it (step, relative K error)."""

    dt: float
    tol: float
    order: int
    dt_limit: float
    probe_time: float
    probes: list[tuple[float, float]] = field(default_factory=list)

    @property
    def limited(self) -> bool:
        """True when the step is the largest allowed one (the tolerance allowed more)."""
        return self.dt >= self.dt_limit * (1 - 1e-12)

    def summary(self) -> dict:
        return {"dt": self.dt, "tol": self.tol, "order": self.order, "dt_limit": self.dt_limit,
                "probe_time": self.probe_time,
                "probes": [{"dt": d, "K_error": e if math.isfinite(e) else None,
                            "blew_up": not math.isfinite(e)} for d, e in self.probes]}


class _Deviation:
    """A sink keeping nothing but what :func:`integrate_stream` reports."""

    def write(self, block: SampleBlock, state: RunState) -> None:
        pass


def largest_dt(params: LatticeParams, scheme: str | Scheme = DEFAULT_SCHEME) -> float:
    """The coarsest step allowed: stability and resolution limits (module docstring)."""
    chosen = get_scheme(scheme)
    limit = STABLE_FRACTION * max_stable_dt(params, chosen)
    if params.is_modulated and params.Omega > 0:
        limit = min(limit, params.modulation_period / MIN_STEPS_PER_PERIOD)
    if params.is_driven:
        limit = min(limit, 2 * math.pi / params.drive_frequency / MIN_STEPS_PER_PERIOD)
    return limit


def _probe(params: LatticeParams, u0: np.ndarray, p0: np.ndarray, t0: float, duration: float,
           dt: float, scheme: Scheme, threads: int | None) -> float:
    steps = max(1, round(duration / dt))
    every = max(1, steps // PROBE_SAMPLES)
    done = integrate_stream(params, u0, p0, t0 + duration, dt, _Deviation(), scheme=scheme,
                            sample_every=every, t0=t0, threads=threads,
                            k_error_limit=math.inf)
    if done.status != "ok":
        return math.inf
    return done.max_relative_k_error


def dt_for_tolerance(params: LatticeParams, u0, p0, tol: float = DEFAULT_TOL, t0: float = 0.0,
                     duration: float | None = None, scheme: str | Scheme = DEFAULT_SCHEME,
                     threads: int | None = None, probe_time: float | None = None
                     ) -> StepChoice:
    """The step whose relative K error over a run from ``(u0, p0)`` is about ``tol``.

    Parameters
    ----------
    params, u0, p0, t0
        The lattice and the initial state (the probe runs from it).
    tol : float
        Target of ``max |K - K(0)| / |K(0)|`` over the run (> 0).
    duration : float, optional
        Length of the run; the probe takes at most a tenth of it beyond 100 time units.
    probe_time : float, optional
        Length of each probe (default: ``min(duration, max(100, min(2 pi/Omega,
        duration/10)))``).

    Returns
    -------
    StepChoice
        ``dt`` and the probes; ``limited`` when the stability or resolution limit, not
        the tolerance, set it.
    """
    if not (isinstance(tol, int | float) and math.isfinite(tol) and 0 < tol < 1):
        raise ValueError(f"tol must be a number in (0, 1), got {tol!r}")
    if tol < ROUND_OFF:  # refused before any probe: no step can reach it or show it reached
        raise ValueError(f"tol = {tol:g} is below the round-off of K ({ROUND_OFF:g}): no step "
                         f"reaches it; give a tolerance >= {ROUND_OFF:g}")
    chosen = get_scheme(scheme)
    u0 = np.asarray(u0, dtype=float)
    p0 = np.asarray(p0, dtype=float)
    limit = largest_dt(params, chosen)
    if probe_time is None:
        span = duration if duration is not None else 1000.0
        slow = params.modulation_period if (params.is_modulated and params.Omega > 0) else 0.0
        probe_time = min(span, max(100.0, min(slow, span / 10)))
    if not probe_time > 0:
        raise ValueError(f"probe_time must be positive, got {probe_time!r}")
    probes: list[tuple[float, float]] = []
    dt = 0.5 * limit
    for _ in range(MAX_PROBES):
        error = _probe(params, u0, p0, t0, probe_time, dt, chosen, threads)
        probes.append((dt, error))
        failed = [d for d, e in probes if not e <= tol]
        if not math.isfinite(error):
            if len(probes) >= 2 and not math.isfinite(probes[-2][1]):
                break  # blows up at a 4x smaller step too: the state escapes; the run says so
            dt *= 0.25  # a blow-up at this step: far too coarse
            continue
        if error < ROUND_OFF:  # round-off only, nothing to fit: halfway (in log) up
            if dt >= limit:
                break
            top = min([d for d in failed if d > dt], default=limit)
            if top / dt < 1.25:
                break
            dt = math.sqrt(dt * top) if top < limit else limit
            continue
        new = min(limit, dt * (SAFETY * tol / error) ** (1.0 / chosen.order))
        needed = (duration if duration is not None else probe_time) / new
        if needed > MAX_STEPS:
            # name a better scheme only when there is one
            scheme_fix = ("" if chosen.name == DEFAULT_SCHEME
                          else f"the higher-order scheme {DEFAULT_SCHEME}, ")
            raise ValueError(
                f"tol = {tol:g} needs dt ~ {new:.3g} with {chosen.name} (order "
                f"{chosen.order}; K error {error:.2e} at dt = {dt:.4g}), i.e. {needed:.3g} "
                f"steps, more than the {MAX_STEPS:.0e} a step choice may plan: use "
                f"{scheme_fix}a larger tolerance, a shorter run or a fixed --dt")
        if error <= tol and 0.8 <= new / dt <= 1.25:
            break  # the prediction is where the probe already is
        dt = new
    passed = [d for d, e in probes if e <= tol]
    if passed and (max(passed) >= dt or probes[-1][0] == dt):
        dt = max(passed)  # the largest step a probe confirmed
    return StepChoice(dt=float(dt), tol=float(tol), order=chosen.order, dt_limit=float(limit),
                      probe_time=float(probe_time), probes=probes)


__all__ = ["DEFAULT_TOL", "SAFETY", "StepChoice", "dt_for_tolerance", "largest_dt"]
