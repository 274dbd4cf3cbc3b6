"""Newton shooting for T-periodic breathers with the exact tangent map of the integrator.

Two forms (``x(t) = (u(t), p(t))``, ``phi_t`` the numerical flow from ``t = 0``, ``T`` the
common period):

* **full**: unknowns ``x0 = (u0, p0)`` (2N), residual ``R(x0) = phi_T(x0) - x0``,
  Jacobian ``M - I`` with ``M`` the monodromy.  The Newton step is taken with the SVD
  pseudo-inverse (singular values below ``rcond * sigma_max`` dropped), because a
  multiplier close to +1 (slow modulation; the remnant of the autonomous phase mode)
  makes ``M - I`` nearly singular along one direction.
* **reduced** (time-reversible problems, ``h = 0``, ``phi`` in {0, pi}): in phase the
  unknowns are ``u0`` (N) with ``p0 = 0`` and the residual is ``R = p(T/2)``; in
  quadrature the unknowns are ``p0`` with ``u0 = 0`` and ``R = u(T/2)``.  The orbit is
  then fixed by the reversor ``G`` (``(u, p) -> (u, -p)`` in phase, ``(-u, p)`` in
  quadrature) at ``t = 0`` and ``t = T/2``; since ``t -> -t`` and ``t -> T - t`` are
  symmetries of the equations, ``x(-t) = G x(t)`` and ``x(T - t) = G x(t)``, so
  ``x(t + T) = x(t)``.  Jacobian: the ``N x N`` block ``dp(T/2)/du0`` (resp.
  ``du(T/2)/dp0``) of the half-period tangent map.

Damped and driven lattices (docs/damped.rst) take the full form only: damping breaks time
reversal, and no phase condition is needed, because the drive (or damping with the
parametric drive) fixes the phase, so ``M - I`` has no +1 direction to remove; the
Jacobian is the damped tangent map.  The trivial state is not an orbit of a driven
lattice, so it is not rejected there.

The time grid has an even number ``n_steps`` of equal steps per period (``dt <= dt_max``,
default 0.05 with the 6th-order ``srkn14a`` scheme), so ``T/2`` is a grid point and the
orbit is an exact periodic orbit of the numerical map.  Once the residual is small the
last Jacobian is reused (chord steps, residual-only integrations), which is where most of
the speed comes from.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal, Protocol

import numpy as np

from floquet_breathers.integrators import (
    DEFAULT_SCHEME,
    evolve,
    get_scheme,
    propagate_tangent,
    resolved_steps,
)
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.newton import newton_solve
from floquet_breathers.orbits.problem import BreatherProblem, ProblemError
from floquet_breathers.orbits.status import SolverStatus

Form = Literal["reduced", "full"]


@dataclass(frozen=True)
class ShootingOptions:
    """Numerical options of Newton shooting.

    Attributes
    ----------
    dt_max : float
        Largest time step; ``n_steps = 2 ceil(T / (2 dt_max))``.
    steps_per_period : int, optional
        Exact number of steps per common period (even), overriding ``dt_max``.
    tol : float
        Target ``max |R|``.
    accept_tol : float
        When Newton stops decreasing the residual (round-off floor) below this value the
        orbit is accepted as converged and the reason says so.
    max_iter : int
        Largest number of Newton / chord updates.
    rcond : float
        Relative cutoff of the pseudo-inverse of the Newton matrix.
    chord_below : float
        Reuse the last Jacobian once ``max |R|`` is below this value.
    scheme : str
        Integration scheme (see :mod:`floquet_breathers.integrators.schemes`).
    """

    dt_max: float = 0.05
    steps_per_period: int | None = None
    tol: float = 1e-13
    accept_tol: float = 1e-10
    max_iter: int = 40
    rcond: float = 1e-10
    chord_below: float = 1e-6
    scheme: str = DEFAULT_SCHEME

    def __post_init__(self) -> None:
        if not (self.dt_max > 0 and math.isfinite(self.dt_max)):
            raise ValueError(f"dt_max must be a positive number, got {self.dt_max!r}")
        if self.steps_per_period is not None:
            n = self.steps_per_period
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2 or n % 2:
                raise ValueError(
                    f"steps_per_period must be an even integer >= 2 (T/2 must be a grid point), "
                    f"got {n!r}")
        for name in ("tol", "accept_tol", "rcond", "chord_below"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        if not (isinstance(self.max_iter, int) and self.max_iter >= 1):
            raise ValueError(f"max_iter must be a positive integer, got {self.max_iter!r}")
        get_scheme(self.scheme)


class PeriodicProblem(Protocol):
    """What :func:`steps_per_period` reads: a lattice and the orbit's period (a
    :class:`BreatherProblem` or a traveling problem)."""

    @property
    def params(self) -> LatticeParams: ...
    @property
    def period(self) -> float: ...


def steps_per_period(problem: PeriodicProblem, options: ShootingOptions | None = None) -> int:
    """Even number of steps per common period: ``dt = T / n_steps <= dt_max`` and at least
    ``MIN_STEPS_PER_PERIOD`` steps per modulation period and per period of the fastest
    linear mode (:func:`floquet_breathers.integrators.resolved_steps`; a problem that would
    need more than ``MAX_STEPS`` is refused with the estimate)."""
    options = options or ShootingOptions()
    if options.steps_per_period is not None:
        return int(options.steps_per_period)
    try:
        n = resolved_steps(problem.params, problem.period, options.dt_max, even=True,
                           what=f"one period T = {problem.period:.6g} of the orbit")
    except ValueError as exc:
        raise ProblemError(str(exc)) from None
    return max(8, n)


@dataclass(frozen=True)
class ShootingResult:
    """What Newton shooting returns (the :class:`~floquet_breathers.orbits.breather.Breather`
    is built from it).

    Attributes
    ----------
    u0, p0 : (N,) arrays
        Initial state of the orbit at ``t = 0``.
    status : SolverStatus
    form : {"reduced", "full"}
    n_steps : int
        Steps per common period.
    iterations : int
        Newton + chord updates made.
    jacobian_evaluations : int
        Tangent-map integrations (the expensive part).
    residual : float
        Final ``max |R|``.
    residual_history : (k,) array
        ``max |R|`` at the start and after every update.
    sigma_min : float
        Smallest singular value of the last Newton matrix (``nan`` if none was formed);
        for a converged full form, of ``M - I`` at the orbit itself.
    periodicity_error : float
        ``max |x(T) - x(0)|`` of the final orbit integrated over the full period.
    """

    u0: np.ndarray
    p0: np.ndarray
    status: SolverStatus
    form: str
    n_steps: int
    iterations: int
    jacobian_evaluations: int
    residual: float
    residual_history: np.ndarray
    sigma_min: float
    periodicity_error: float
    kappa_path: tuple[float, ...] = field(default_factory=tuple)


# -- residuals ------------------------------------------------------------------------------
def split_unknowns(problem: BreatherProblem, x: np.ndarray, form: Form
                   ) -> tuple[np.ndarray, np.ndarray]:
    """The state ``(u0, p0)`` of the Newton unknowns of ``form`` (the inverse of
    :func:`unknowns`)."""
    n = problem.params.N
    if form == "full":
        return x[:n].copy(), x[n:].copy()
    zeros = np.zeros(n)
    return (x.copy(), zeros) if problem.family == "in" else (zeros, x.copy())


def unknowns(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray, form: Form) -> np.ndarray:
    """The Newton unknowns of ``form`` for the state ``(u0, p0)``."""
    if form == "full":
        return np.concatenate([u0, p0]).astype(float)
    return np.array(u0 if problem.family == "in" else p0, dtype=float)


def shooting_residual(problem: BreatherProblem, x: np.ndarray, form: Form, n_steps: int,
                      jacobian: bool = True, scheme: str = DEFAULT_SCHEME
                      ) -> tuple[np.ndarray, np.ndarray | None]:
    """Residual ``R(x)`` of the shooting form and (optionally) its exact Jacobian.

    Reduced in phase: ``R = p(T/2)``, ``dR/dx = dp(T/2)/du0``; reduced in quadrature:
    ``R = u(T/2)``, ``dR/dx = du(T/2)/dp0``; full: ``R = phi_T(x) - x``, ``dR/dx = M - I``.
    """
    params = problem.params
    n = params.N
    x = np.asarray(x, dtype=float)
    u0, p0 = split_unknowns(problem, x, form)
    if form == "full":
        duration, steps = problem.period, n_steps
    else:
        duration, steps = 0.5 * problem.period, n_steps // 2
    if not jacobian:
        u, p, _ = evolve(params, u0, p0, 0.0, duration, steps, scheme)
        tangent = None
    else:
        columns = np.eye(2 * n)
        if form == "reduced":
            columns = columns[:, :n] if problem.family == "in" else columns[:, n:]
        u, p, _, tangent = propagate_tangent(params, u0, p0, 0.0, duration, steps,
                                             tangent=columns, scheme=scheme)
    if form == "full":
        residual = np.concatenate([u, p]) - x
        jac = None if tangent is None else tangent - np.eye(2 * n)
    elif problem.family == "in":
        residual = p
        jac = None if tangent is None else tangent[n:]
    else:
        residual = u
        jac = None if tangent is None else tangent[:n]
    return residual, jac


def periodicity_error(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray, n_steps: int,
                      scheme: str = DEFAULT_SCHEME) -> float:
    """``max |x(T) - x(0)|`` over the full common period."""
    u, p, _ = evolve(problem.params, u0, p0, 0.0, problem.period, n_steps, scheme)
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(p))):
        return math.inf
    return float(max(np.max(np.abs(u - u0)), np.max(np.abs(p - p0))))


# -- Newton ---------------------------------------------------------------------------------
def resolve_form(problem: BreatherProblem, form: str) -> Form:
    """``"auto"`` -> reduced for reversible problems, full otherwise; checks the choice."""
    if form == "auto":
        return "reduced" if problem.is_reversible else "full"
    if form == "reduced":
        problem.require_reversible()
        return "reduced"
    if form == "full":
        return "full"
    raise ProblemError(f"unknown shooting form {form!r}; use 'auto', 'reduced' or 'full'")


def newton_shooting(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray,
                    form: str = "auto", options: ShootingOptions | None = None
                    ) -> ShootingResult:
    """Newton-shoot a ``T``-periodic orbit from the seed ``(u0, p0)``.

    For the reduced form the seed's ``p0`` (in phase) or ``u0`` (in quadrature) is
    ignored: the symmetry sets it to zero.  The iteration is
    :func:`.newton.newton_solve` (pseudo-inverse steps, damping, chord steps, round-off
    floor, trivial-orbit rejection); see the module docstring for the forms.
    """
    options = options or ShootingOptions()
    chosen = resolve_form(problem, form)
    n = problem.params.N
    u0 = _vector(u0, n, "u0")
    p0 = _vector(p0, n, "p0")
    n_steps = steps_per_period(problem, options)
    x = unknowns(problem, u0, p0, chosen)

    def evaluate(z: np.ndarray, jac: bool):
        return shooting_residual(problem, z, chosen, n_steps, jacobian=jac, scheme=options.scheme)

    # u = p = 0 is an orbit unless a drive acts: only then is a converged zero state trivial
    seed_size = None if problem.params.is_driven else float(np.max(np.abs(x)))
    newton = newton_solve(evaluate, x, options, refresh_at_solution=chosen == "full",
                          trivial_scale=seed_size)
    converged, sigma_min, dropped = newton.converged, newton.sigma_min, newton.dropped
    u_end, p_end = split_unknowns(problem, newton.x, chosen)
    history = list(newton.history)
    advice = failure_advice(problem, history, sigma_min) if not converged else problem_warnings(
        problem)
    if dropped:
        advice.append(
            f"the Newton matrix has {dropped} near-null direction(s) (sigma_min = "
            f"{sigma_min:.1e}): a Floquet multiplier pair sits at +1 to round-off, so the "
            "orbit is one of a near-continuum periodic to round-off, not isolated"
            + ("; the reduced symmetric form selects the time-reversible one"
               if chosen == "full" and problem.is_reversible else ""))
    status = SolverStatus(converged, newton.reason, tuple(advice))
    period_err = periodicity_error(problem, u_end, p_end, n_steps, options.scheme)
    return ShootingResult(u_end, p_end, status, chosen, n_steps, newton.iterations,
                          newton.jacobian_evaluations, float(history[-1]), newton.history,
                          sigma_min, period_err)


def problem_warnings(problem: BreatherProblem) -> list[str]:
    """Warnings that hold whatever the solver did (band / replica coincidences)."""
    out = []
    for r in problem.resonances:
        out.append(f"warning: {r.describe()}; the breather may have a phonon background "
                   "(phonobreather)")
    return out


def failure_advice(problem: BreatherProblem, history: list[float], sigma_min: float) -> list[str]:
    """What to try after a failed Newton run."""
    advice = []
    if history[-1] <= 1e-10:
        advice.append("the coded orbit collapsed: it does not persist at these parameters; "
                      "choose another family, coding or wb, or continue in kappa")
    elif len(history) > 1 and history[-1] > 0.5 * history[0] or not math.isfinite(history[-1]):
        advice.append("bad seed: the residual hardly decreased; start from the anticontinuous "
                      "seed, another coding, or a nearby converged breather (seed=...)")
    if problem.params.kappa > 0:
        advice.append("continue in kappa from the anticontinuous limit (continuation='kappa')")
    if math.isfinite(sigma_min) and sigma_min < 1e-6:
        advice.append(f"the Newton matrix is nearly singular (sigma_min = {sigma_min:.1e}): a "
                      "Floquet multiplier is close to +1, e.g. wb/Omega close to a phonon "
                      "resonance; change wb slightly")
    for r in problem.resonances:
        advice.append(f"{r.describe()}: the breather may not exist as a localized orbit here; "
                      "try a wb outside the band replicas")
    if problem.ratio.m_b > 20:
        advice.append("long common period (m_b > 20): errors grow over T; try a smaller "
                      "dt_max or continuation in kappa")
    return advice


def _vector(value, n: int, name: str) -> np.ndarray:
    arr = np.asarray(value, dtype=float).reshape(-1)
    if arr.shape != (n,):
        raise ValueError(f"{name} must have N = {n} entries (one per site), got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} has non-finite entries; pass finite numbers")
    return arr


__all__ = ["ShootingOptions", "ShootingResult", "failure_advice", "newton_shooting",
           "periodicity_error", "problem_warnings", "resolve_form", "shooting_residual",
           "split_unknowns", "steps_per_period", "unknowns"]
