"""Seeds from the anticontinuous limit (kappa = 0).

At ``kappa = 0`` every site is the single modulated oscillator (paper eq.
``nonlinearcondensed`` without coupling)

.. math::

    \\ddot u = -a u - (b_0 + b_1 \\cos(\\phi - \\Omega t))\\, g(u),

and a breather with coding ``sigma_n`` in {-1, 0, 1} is ``u_n(t) = sigma_n U(t)`` with
``U`` a ``T``-periodic orbit of fundamental frequency ``wb`` (for a force odd in ``u``;
otherwise a site coded -1 carries the orbit of the same frequency started at the other
turning point).  ``U`` is found by one-degree-of-freedom shooting with the package's
integrator (a ring of N = 3 uncoupled sites, site 0 carrying the orbit), exact to
round-off:

* in phase: ``U(0) = s A, U'(0) = 0`` and ``U'(T/2) = 0`` (``s = +-1`` the side of the
  turning point, :attr:`BreatherProblem.turning`);
* in quadrature (odd forces only): ``U(0) = 0, U'(0) = P`` and ``U(T/2) = 0``.

Among the orbits with that symmetry the one with fundamental frequency ``wb`` is the one
whose phase-plane angle ``theta = atan2(-U', U)`` turns by exactly ``m_b pi`` in
``[0, T/2]`` (``theta`` increases monotonically because the force is restoring).  The
amplitude is bracketed around the unmodulated oscillator's amplitude-frequency relation

.. math::

    \\frac{2\\pi}{\\omega(A)} = 4 \\int_0^A \\frac{du}{\\sqrt{2 (V(A) - V(u))}},
    \\qquad V(u) = \\tfrac12 a u^2 + b_0 G(u),

and the winding condition is solved with Brent's method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from floquet_breathers.integrators import evolve, integrate
from floquet_breathers.model.energy import static_potential
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.oscillator import (
    OscillatorError,
    amplitude_for_frequency,
    frequency_range,
    oscillator_frequency,
)
from floquet_breathers.orbits.problem import BreatherProblem


class SeedError(ValueError):
    """No anticontinuous orbit could be built; the message says why and what to try."""


@dataclass(frozen=True)
class SingleOscillatorOrbit:
    """The ``T``-periodic symmetric orbit of the modulated single oscillator.

    Attributes
    ----------
    family : {"in", "quad"}
    amplitude : float
        ``U(0)`` (in phase) or ``U'(0)`` (in quadrature), > 0.
    u0, p0 : float
        Initial state of the orbit.
    residual : float
        ``|U'(T/2)|`` (in phase) or ``|U(T/2)|`` (in quadrature).
    periodicity_error : float
        ``max |x(T) - x(0)|`` of the orbit.
    guess : float
        Amplitude (or velocity) of the unmodulated oscillator used to bracket.
    """

    family: str
    amplitude: float
    u0: float
    p0: float
    residual: float
    periodicity_error: float
    guess: float


def _single_site_params(problem: BreatherProblem, phi: float) -> LatticeParams:
    """Three uncoupled sites (site 0 carries the orbit) with the problem's on-site model."""
    return problem.params.with_(N=3, kappa=0.0, h=0.0, phi=phi, coupling_epsilon=0.0,
                                coupling_alpha=0.0, coupling_beta=0.0, boundary="periodic")


def _half_steps(problem: BreatherProblem, dt_max: float) -> int:
    return max(8, math.ceil(0.5 * problem.period / dt_max))


def single_oscillator_orbit(problem: BreatherProblem, dt_max: float = 0.05,
                            n_half: int | None = None, phi: float | None = None,
                            turning: int | None = None) -> SingleOscillatorOrbit:
    """Shoot the single modulated oscillator's orbit with frequency ``wb`` (module docstring).

    Parameters
    ----------
    problem : BreatherProblem
        Supplies the potential, ``wb``, the ratio (``T``) and the family.
    dt_max : float
        Largest time step; the half period is split into ``ceil(T / (2 dt_max))`` steps.
    n_half : int, optional
        Steps per half period (overrides ``dt_max``), to match a lattice shooting grid.
    phi : float, optional
        Modulation phase; default the problem's (0 when it is not 0 or pi).
    turning : {+1, -1}, optional
        In phase: the side of the turning point ``U(0)``; default the problem's.
    """
    if phi is None:
        phi = problem.params.phi if problem.modulation_phase_kind is not None else 0.0
    side = problem.turning if turning is None else int(turning)
    params = _single_site_params(problem, phi)
    half = 0.5 * problem.period
    steps = int(n_half) if n_half is not None else _half_steps(problem, dt_max)
    target = problem.ratio.breather_periods * math.pi
    quad = problem.family == "quad"
    try:
        a_guess = amplitude_for_frequency(params, problem.wb, turning=side)
    except OscillatorError as exc:
        raise SeedError(str(exc)) from None
    if quad:
        guess = math.sqrt(2.0 * float(static_potential(params, np.array(a_guess))))
    else:
        guess = a_guess

    def start(x: float) -> tuple[np.ndarray, np.ndarray]:
        u0 = np.zeros(3)
        p0 = np.zeros(3)
        if quad:
            p0[0] = x
        else:
            u0[0] = side * x
        return u0, p0

    def winding_error(x: float) -> float:
        u0, p0 = start(x)
        traj = integrate(params, u0, p0, half, half / steps, stop_on_blow_up=False)
        if traj.times.size != steps + 1:
            return math.nan
        theta = np.unwrap(np.arctan2(-traj.p[:, 0], traj.u[:, 0]))
        return float(theta[-1] - theta[0] - target)

    def half_residual(x: float) -> float:
        """``(-1)^m_b`` times ``-s U'(T/2)`` (in phase) or ``U(T/2)`` (quadrature): the
        same sign as the winding error while that is within (-pi, pi), and cheaper to
        compute (no sampling)."""
        u0, p0 = start(x)
        u, p, _ = evolve(params, u0, p0, 0.0, half, steps)
        sign = 1.0 if problem.ratio.breather_periods % 2 == 0 else -1.0
        return sign * float(u[0]) if quad else -sign * side * float(p[0])

    root = _bracket_root(winding_error, guess, problem, polish=half_residual)
    u0, p0 = start(root)
    u_half, p_half, _ = evolve(params, u0, p0, 0.0, half, steps)
    residual = abs(u_half[0]) if quad else abs(p_half[0])
    u_end, p_end, _ = evolve(params, u_half, p_half, half, half, steps)
    periodicity = float(max(abs(u_end[0] - u0[0]), abs(p_end[0] - p0[0])))
    return SingleOscillatorOrbit(problem.family, float(root), float(u0[0]), float(p0[0]),
                                 float(residual), periodicity, float(guess))


#: Relative offsets (in log amplitude) of the outward bracket search around the guess.
_OFFSETS = (0.0, 0.02, 0.05, 0.1, 0.2, 0.4, 0.8, 1.4, 2.5)


def _bracket_root(func, guess: float, problem: BreatherProblem, polish=None) -> float:
    """Root of the winding error nearest (in log) to ``guess``: an outward search on both
    sides of the guess until the error changes sign, then Brent's method (on ``polish``,
    a cheaper function with the same sign, when both ends are within pi of the root)."""
    points: dict[float, float] = {}
    for offset in _OFFSETS:
        for x in {guess * math.exp(offset), guess * math.exp(-offset)}:
            points[x] = func(x)
        xs = sorted(points)
        brackets = []
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True):
            f0, f1 = points[x0], points[x1]
            if not (math.isfinite(f0) and math.isfinite(f1)):
                continue
            if f0 == 0.0:
                return float(x0)
            # a jump of 2 pi or more between points is a branch change, not a root
            if f0 * f1 < 0 and abs(f1 - f0) < 2 * math.pi:
                brackets.append((x0, x1))
        if brackets:
            x0, x1 = min(brackets, key=lambda b: abs(math.log(math.sqrt(b[0] * b[1]) / guess)))
            target = func
            if polish is not None and max(abs(points[x0]), abs(points[x1])) < 0.9 * math.pi:
                target = polish
            return float(brentq(target, x0, x1, xtol=1e-15 * guess,
                                rtol=4 * np.finfo(float).eps, maxiter=200))
    raise SeedError(
        f"the single modulated oscillator has no {problem.family}-family orbit with frequency "
        f"wb = {problem.wb} and ratio {problem.ratio} near amplitude {guess:.4g}; the "
        "modulation may be too strong or wb too close to a parametric resonance: try another "
        "wb, the other family, or modulation phase pi")


def anticontinuous_seed(problem: BreatherProblem, dt_max: float = 0.05,
                        n_half: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Initial state ``(u0, p0)`` of the kappa = 0 breather with the problem's coding.

    Coded sites get ``sigma_n (U(0), U'(0))`` (a force odd in u), or, without that
    symmetry, the orbit of the problem's turning point for ``sigma_n = 1`` and of the
    other turning point for ``sigma_n = -1``; the other sites rest.  When the problem is
    not reversible (``h != 0`` or ``phi`` not 0 / pi), site ``n`` sees the modulation
    phase ``phi_n = h n + phi``; its orbit is the ``phi = 0`` orbit delayed by
    ``t_n = phi_n / Omega`` (``u_n(t) = U(t - t_n)``), so ``u_n(0) = U(T - t_n)``.
    """
    signs = problem.site_signs
    odd = problem.params.has_odd_force
    orbits: dict[float, tuple[float, float]] = {}
    for sign in sorted({float(s) for s in signs[signs != 0]}, reverse=True):
        if odd and orbits:
            first = next(iter(orbits.values()))
            orbits[sign] = (-first[0], -first[1])
            continue
        turning = problem.turning if (odd or sign > 0) else -problem.turning
        orbit = single_oscillator_orbit(problem, dt_max=dt_max, n_half=n_half, turning=turning)
        factor = sign if odd else 1.0
        orbits[sign] = (factor * orbit.u0, factor * orbit.p0)
    n = problem.params.N
    u0 = np.zeros(n)
    p0 = np.zeros(n)
    if problem.is_reversible:
        for site in problem.sites:
            if signs[site] != 0:
                u0[site], p0[site] = orbits[float(signs[site])]
        return u0, p0
    params = _single_site_params(problem, 0.0)
    period = problem.period
    for site in problem.sites:
        if signs[site] == 0:
            continue
        phase = (problem.params.h * site + problem.params.phi) % (2.0 * math.pi)
        duration = (period - phase / problem.Omega) % period
        start_u, start_p = orbits[float(signs[site])]
        u_s, p_s = np.array([start_u, 0.0, 0.0]), np.array([start_p, 0.0, 0.0])
        if duration > 0:
            u_s, p_s, _ = evolve(params, u_s, p_s, 0.0, duration,
                                 max(1, math.ceil(duration / dt_max)))
        u0[site], p0[site] = u_s[0], p_s[0]
    return u0, p0


__all__ = ["SeedError", "SingleOscillatorOrbit", "amplitude_for_frequency", "anticontinuous_seed",
           "frequency_range", "oscillator_frequency", "single_oscillator_orbit"]
