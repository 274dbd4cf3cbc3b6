"""The time grid of a run: the stable step, the steps a duration needs.

* :func:`highest_frequency` - bound of the lattice's linear frequencies,
  ``omega_max = sqrt(max on-site stiffness + 4 kappa (1 + epsilon))``;
* :func:`max_stable_dt`, :func:`check_dt` - the scheme's linear stability limit
  ``dt < c / omega_max``;
* :func:`required_steps`, :func:`resolved_steps` - steps over a duration with
  ``dt <= dt_max`` and at least :data:`MIN_STEPS_PER_PERIOD` per modulation, drive and
  fastest-mode period.
"""

from __future__ import annotations

import math

import numpy as np

from floquet_breathers.integrators.schemes import DEFAULT_SCHEME, Scheme, get_scheme
from floquet_breathers.model.params import LatticeParams

#: Fewest steps per modulation period and per period of the fastest linear mode.
MIN_STEPS_PER_PERIOD = 20
#: Most steps one computation may take before it is refused as too long.
MAX_STEPS = 50_000_000


def highest_frequency(params: LatticeParams) -> float:
    """Upper bound of the lattice's linear frequencies (about u = 0, any time):
    ``sqrt(max on-site stiffness + 4 kappa (1 + epsilon))``.

    Nonlinear terms can raise the local frequencies of large amplitudes (hard potentials,
    quartic bonds); the K error of a run catches what this bound misses.
    """
    a, c, b0, b1 = params.onsite_coefficients
    onsite = a + abs(c) + (b0 + abs(b1)) * max(params.onsite.curvature_at_zero(), 0.0)
    return math.sqrt(max(onsite, 0.0) + 4.0 * params.kappa * (1.0 + params.coupling_epsilon))


def max_stable_dt(params: LatticeParams, scheme: str | Scheme = DEFAULT_SCHEME) -> float:
    """Largest dt within the scheme's linear stability limit for the fastest mode."""
    return get_scheme(scheme).stability_limit / highest_frequency(params)


def check_dt(params: LatticeParams, dt: float, scheme: str | Scheme = DEFAULT_SCHEME) -> None:
    """Refuse a step beyond the linear stability limit (ValueError naming the limit)."""
    chosen = get_scheme(scheme)
    limit = max_stable_dt(params, chosen)
    if dt > limit:
        raise ValueError(
            f"dt = {dt:g} is beyond the stability limit of {chosen.name} for this lattice: "
            f"dt < {chosen.stability_limit:.4g} / omega_max = {limit:.4g} (omega_max = "
            f"{highest_frequency(params):.4g}, its fastest linear frequency); use a smaller dt")


def required_steps(params: LatticeParams, duration: float, dt_max: float
                   ) -> tuple[float, str]:
    """``(steps, why)``: the steps over ``duration`` that ``dt <= dt_max`` and at least
    :data:`MIN_STEPS_PER_PERIOD` per modulation period, per drive period and per period of
    the fastest linear mode ask for, and which of these rules sets the number."""
    needed, why = duration / dt_max, f"dt <= {dt_max:g}"
    if params.Omega > 0 and params.is_modulated:
        per_mod = MIN_STEPS_PER_PERIOD * duration / params.modulation_period
        if per_mod > needed:
            needed, why = per_mod, (f"{MIN_STEPS_PER_PERIOD} steps per modulation period "
                                    f"2 pi/Omega = {params.modulation_period:.3g}")
    if params.is_driven:
        fastest_drive = params.max_drive_frequency  # a chirp's larger end
        per_drive = MIN_STEPS_PER_PERIOD * duration * fastest_drive / (2 * math.pi)
        if per_drive > needed:
            needed, why = per_drive, (f"{MIN_STEPS_PER_PERIOD} steps per drive period "
                                      f"2 pi/omega_d = {2 * math.pi / fastest_drive:.3g}")
    fastest = 2 * math.pi / highest_frequency(params)
    per_mode = MIN_STEPS_PER_PERIOD * duration / fastest
    if per_mode > needed:
        needed, why = per_mode, (f"{MIN_STEPS_PER_PERIOD} steps per period {fastest:.3g} of "
                                 "the fastest linear mode")
    return needed, why


def resolved_steps(params: LatticeParams, duration: float, dt_max: float, even: bool = False,
                   what: str = "the run") -> int:
    """Steps over ``duration`` by the rules of :func:`required_steps`.

    Raises ``ValueError`` with the estimate when more than :data:`MAX_STEPS` are needed
    (e.g. a modulation a billion times faster than the breather).
    """
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"the duration of {what} must be a positive finite number, got "
                         f"{duration!r}")
    needed, why = required_steps(params, duration, dt_max)
    if needed > MAX_STEPS:
        advice = ("the duration is too long for this step: choose a shorter period (a ratio "
                  "with a smaller m_b) or a larger dt_max" if why.startswith("dt") else
                  "the modulation or the lattice is too fast for this duration: choose a "
                  "slower modulation (another ratio), a softer lattice or a shorter run")
        raise ValueError(f"{what} over t = {duration:.4g} needs {needed:.3g} time steps ({why}), "
                         f"more than the limit {MAX_STEPS:.0e}; {advice}")
    n = max(1, math.ceil(needed - 1e-9))
    if even:
        n += n % 2
    return n


def check_steps(duration: float, n_steps: int) -> None:
    """Refuse a step count that is not a positive integer or a non-finite duration."""
    if not (isinstance(n_steps, int | np.integer) and n_steps >= 1):
        raise ValueError(f"n_steps must be a positive integer, got {n_steps!r}")
    if not math.isfinite(duration):
        raise ValueError(f"duration must be finite, got {duration!r}")


__all__ = ["MAX_STEPS", "MIN_STEPS_PER_PERIOD", "check_dt", "check_steps", "highest_frequency",
           "max_stable_dt", "required_steps", "resolved_steps"]
