"""Seeds of the damped driven lattice from its anticontinuous limit (kappa = 0).

At ``kappa = 0`` every site is the single damped driven oscillator

.. math::

    \\ddot u + \\gamma \\dot u + V'(u, t) = A \\cos(\\omega_d t + \\psi),

whose primary-resonance (``wb = omega_d``) periodic responses coexist in a bistable range
of a soft or hard resonance: a low (``"L"``) and a high (``"H"``) branch, stable, and the
middle (``"M"``) one between them, unstable.  They are found in two steps:

1. the one-harmonic balance with the backbone ``omega(a)`` of the isolated oscillator
   (:func:`.oscillator.oscillator_frequency`) as its stiffness,

   .. math::

       a^2 \\left[ (\\omega(a)^2 - \\omega_d^2)^2 + \\gamma^2 \\omega_d^2 \\right] = A^2,
       \\qquad \\tan\\theta = \\frac{\\gamma \\omega_d}{\\omega(a)^2 - \\omega_d^2},

   whose roots in ``a`` (and, near a fold the balance misses, both sides of its near
   double roots) predict the responses; when two responses are found (responses come in
   odd numbers away from a fold) the amplitudes between them are scanned for the middle
   one ``u = a cos(omega_d t + psi - theta)``
   (exact for the linear oscillator, where ``omega(a) = omega_0``);
2. each root is refined by the package's full-form Newton shooting
   (:func:`.shooting.newton_shooting`) on a ring of three uncoupled sites, site 0 driven,
   exact to round-off on the lattice's time grid.

A breather's branch coding (``BreatherProblem.branches``) puts every site on one of them,
e.g. one site high and the others low: a dissipative breather (Marin, Falo, Martinez and
Floria).  :func:`frequency_response` repeats the two steps along a list of drive
frequencies (the frequency-response curve) and :func:`locate_fold` finds the exact end of
a bistable range by bisection with natural continuation of the branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from floquet_breathers._repr import Displayed, number
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.oscillator import amplitude_range, oscillator_frequency
from floquet_breathers.orbits.problem import BRANCHES, BreatherProblem
from floquet_breathers.orbits.ratio import FrequencyRatio
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting

#: Two refined responses closer than this (relative, in the state) are the same one.
_SAME = 1e-6
#: Amplitudes scanned by the one-harmonic balance.
_GRID = 600
#: Relative offset of the two seeds around a near-double root of the balance.
_NEAR_FOLD = 0.05
#: Seed amplitudes of the scan for a middle branch the balance missed.
_MIDDLE_SCAN = 8
#: Initial steps of the fold search between its inside and outside frequencies.
_FOLD_STEPS = 40


@dataclass(frozen=True, repr=False)
class Response(Displayed):
    """One periodic response of the single damped driven oscillator.

    Attributes
    ----------
    branch : str
        ``"L"``, ``"M"`` or ``"H"`` (by amplitude; ``"L"`` alone when it is unique).
    u0, p0 : float
        State at ``t = 0``.
    amplitude : float
        ``max |u(t)|`` estimate ``hypot(u0, p0 / omega_d)``.
    residual : float
        Final shooting residual.
    """

    branch: str
    u0: float
    p0: float
    amplitude: float
    residual: float

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [("branch", self.branch),
                                         ("amplitude", number(self.amplitude)),
                                         ("residual", number(self.residual, 2))]
        return fields, [("u0", number(self.u0, 10)), ("p0", number(self.p0, 10))]


def single_site_params(params: LatticeParams, site: int = 0) -> LatticeParams:
    """Three uncoupled sites with site ``site``'s on-site model, damping and drive on
    site 0 (its modulation phase ``h site + phi``)."""
    gamma = float(params.gamma[site])
    return params.with_(N=3, kappa=0.0, h=0.0, phi=params.h * site + params.phi,
                        coupling_epsilon=0.0, coupling_alpha=0.0, coupling_beta=0.0,
                        boundary="periodic", damping=gamma, quality_factor=None,
                        drive_amplitude=float(params.drive_amplitudes[site]),
                        drive_phase=float(params.drive_site_phases[site]),
                        drive_profile="site:0", drive_weights=None, drive_phases=None)


def balance_amplitudes(params: LatticeParams, omega_d: float) -> list[tuple[float, float]]:
    """Roots ``(a, theta)`` of the one-harmonic balance (module docstring) for site 0 of
    ``params`` (a :func:`single_site_params` lattice)."""
    amp = abs(float(params.drive_amplitudes[0]))
    gamma = float(params.gamma[0])
    if params.onsite.is_harmonic:
        w2 = params.linear_frequency ** 2
        a = amp / math.hypot(w2 - omega_d**2, gamma * omega_d)
        return [(a, math.atan2(gamma * omega_d, w2 - omega_d**2))]
    small, large = amplitude_range(params)
    grid = np.geomspace(small, 0.999 * large, _GRID)
    freq = np.asarray(oscillator_frequency(params, grid))

    def excess(a: float) -> float:
        w2 = float(oscillator_frequency(params, a)) ** 2
        return a * a * ((w2 - omega_d**2) ** 2 + (gamma * omega_d) ** 2) - amp * amp

    values = grid**2 * ((freq**2 - omega_d**2) ** 2 + (gamma * omega_d) ** 2) - amp**2
    amplitudes = [brentq(excess, grid[i], grid[i + 1], xtol=1e-14 * grid[i])
                  for i in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))]
    # near a fold the balance may miss a pair of roots the exact problem has: seed on both
    # sides of every positive local minimum that comes close to zero
    inner = np.flatnonzero((values[1:-1] < values[:-2]) & (values[1:-1] < values[2:])
                           & (values[1:-1] > 0) & (values[1:-1] < amp * amp)) + 1
    amplitudes += [grid[i] * f for i in inner for f in (1.0 - _NEAR_FOLD, 1.0 + _NEAR_FOLD)]
    roots = []
    for a in amplitudes:
        w2 = float(oscillator_frequency(params, a)) ** 2
        roots.append((float(a), math.atan2(gamma * omega_d, w2 - omega_d**2)))
    return roots


def oscillator_responses(params: LatticeParams, omega_d: float,
                         options: ShootingOptions | None = None) -> tuple[Response, ...]:
    """The coexisting primary-resonance responses of site 0 of a :func:`single_site_params`
    lattice at ``omega_d``, refined by Newton shooting and named by amplitude.

    Raises :class:`SeedError` when no response converges.
    """
    options = options or ShootingOptions()
    problem = _single_problem(params, omega_d)
    psi = float(params.drive_site_phases[0])
    found: list[tuple[float, float, float]] = []

    def refine(a: float, theta: float) -> None:
        """Newton from ``u = a cos(omega_d t + psi - theta)``; keep a new orbit."""
        u0 = np.zeros(3)
        p0 = np.zeros(3)
        u0[0] = a * math.cos(psi - theta)
        p0[0] = -a * omega_d * math.sin(psi - theta)
        result = newton_shooting(problem, u0, p0, form="full", options=options)
        if not result.status.converged:
            return
        state = (float(result.u0[0]), float(result.p0[0]), result.residual)
        scale = max(1.0, math.hypot(state[0], state[1]))
        if all(math.hypot(state[0] - f[0], state[1] - f[1]) > _SAME * scale for f in found):
            found.append(state)

    for a, theta in balance_amplitudes(problem.params, omega_d):
        refine(a, theta)
    if len(found) == 2:
        # responses come in odd numbers away from a fold: the balance mispredicted the
        # middle one (near a fold it sits close to the outer branch it meets); scan
        # amplitudes between the two with the balance's phase and a quarter-period lag
        low, high = sorted(math.hypot(f[0], f[1] / omega_d) for f in found)
        scan = np.geomspace(1.5 * low, 0.98 * high, _MIDDLE_SCAN)
        stiffness = np.asarray(oscillator_frequency(problem.params, scan)) ** 2
        for a, w2 in zip(scan, stiffness, strict=True):
            for theta in (math.atan2(params.gamma[0] * omega_d, w2 - omega_d**2),
                          0.5 * math.pi):
                if len(found) < 3:
                    refine(float(a), theta)
    if not found:
        raise SeedError(
            f"the single damped driven oscillator has no converged response at omega_d = "
            f"{omega_d:g}; try a smaller drive amplitude or a smaller dt_max")
    found.sort(key=lambda f: math.hypot(f[0], f[1] / omega_d))
    names = {1: ("L",), 2: ("L", "H"), 3: BRANCHES}.get(len(found))
    if names is None:
        names = tuple(f"B{i}" for i in range(len(found)))
    return tuple(Response(name, u, p, math.hypot(u, p / omega_d), r)
                 for name, (u, p, r) in zip(names, found, strict=True))


def damped_seed(problem: BreatherProblem, options: ShootingOptions | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """Initial state ``(u0, p0)`` of the kappa = 0 orbit with the problem's branch coding.

    Every site takes the response of its branch (``"L"`` outside the coded window) of its
    own single damped driven oscillator (its ``A_n``, ``psi_n``, ``gamma_n``).  Raises
    :class:`SeedError` naming the branches the oscillator has when the coding asks for
    one it does not have, or when ``wb != omega_d`` (only the primary resonance is seeded).
    """
    params = problem.params
    omega_d = params.drive_frequency
    if abs(problem.wb - omega_d) > 1e-12 * omega_d:
        raise SeedError(
            f"branch seeds are the primary resonance wb = omega_d; got wb = {problem.wb:g}, "
            f"omega_d = {omega_d:g}: use the ratio 1 against the drive")
    branches = problem.site_branches
    cache: dict[tuple[float, float, float], tuple[Response, ...]] = {}
    n = params.N
    u0 = np.zeros(n)
    p0 = np.zeros(n)
    for site in range(n):
        key = (float(params.gamma[site]), float(params.drive_amplitudes[site]),
               float(params.drive_site_phases[site]) % (2 * math.pi))
        if key not in cache:
            cache[key] = oscillator_responses(single_site_params(params, site), omega_d,
                                              options)
        by_name = {r.branch: r for r in cache[key]}
        wanted = branches[site]
        if wanted not in by_name:
            raise SeedError(
                f"code {problem.mode}: site {site} asks for branch {wanted}, but the single "
                f"damped driven oscillator at omega_d = {omega_d:g}, A = {key[1]:g}, gamma = "
                f"{key[0]:g} has only {', '.join(by_name)}; use those branches or move "
                "omega_d / A into the bistable range")
        u0[site], p0[site] = by_name[wanted].u0, by_name[wanted].p0
    return u0, p0


def frequency_response(params: LatticeParams, omegas: np.ndarray,
                       options: ShootingOptions | None = None
                       ) -> list[tuple[float, tuple[Response, ...]]]:
    """The frequency-response curve of site 0 of ``params`` (any lattice: its site-0
    oscillator is taken): the responses at every drive frequency of ``omegas``."""
    single = single_site_params(params, 0)
    return [(float(w), oscillator_responses(single, float(w), options)) for w in omegas]


def _single_problem(single: LatticeParams, omega_d: float) -> BreatherProblem:
    """The primary-resonance problem of site 0 of a :func:`single_site_params` lattice."""
    return BreatherProblem(single.with_(drive_frequency=omega_d), omega_d, FrequencyRatio(1),
                           "in", (1, 0, 0), first_site=0)


def locate_fold(params: LatticeParams, inside: float, outside: float, branch: str = "H",
                tol: float = 1e-8, options: ShootingOptions | None = None) -> float:
    """The drive frequency where ``branch`` of site 0's oscillator ends (a fold: it meets
    the middle branch and a multiplier goes through +1), between ``inside`` (bistable) and
    ``outside`` (beyond the fold), to ``tol``.

    Natural continuation with step halving: the branch's exact orbit at the last frequency
    reached seeds Newton shooting one step further; the step is taken when Newton converges
    to an orbit nearer that seed than half the distance to the other outer branch, halved
    otherwise, until it is below ``tol``.
    """
    options = options or ShootingOptions()
    single = single_site_params(params, 0)
    start = {r.branch: r for r in oscillator_responses(single, inside, options)}
    if len(start) != 3 or branch not in ("L", "H"):
        raise SeedError(f"no bistable range at omega_d = {inside:g} (responses "
                        f"{', '.join(start)}); give an inside frequency with L, M and H, and "
                        "branch L or H")
    other = start["L" if branch == "H" else "H"]
    state = np.array([start[branch].u0, start[branch].p0])
    gap = float(np.hypot(*(state - [other.u0, other.p0])))

    def follow(w: float, seed: np.ndarray) -> np.ndarray | None:
        result = newton_shooting(_single_problem(single, w), np.array([seed[0], 0.0, 0.0]),
                                 np.array([seed[1], 0.0, 0.0]), form="full", options=options)
        end = np.array([result.u0[0], result.p0[0]])
        if result.status.converged and float(np.hypot(*(end - seed))) < 0.5 * gap:
            return end
        return None

    # natural continuation in omega_d with step halving: a failed step (Newton fails or
    # jumps off the branch) halves the step, so the last frequency reached is the fold
    w, step = inside, (outside - inside) / _FOLD_STEPS
    while abs(step) > tol:
        found = follow(w + step, state) if abs(w + step - inside) < abs(outside - inside) \
            else None
        if found is None:
            step *= 0.5
        else:
            w, state = w + step, found
    if follow(outside, state) is not None:
        raise SeedError(f"branch {branch} still exists at omega_d = {outside:g}: give an "
                        "outside frequency beyond its fold")
    return w + 0.5 * step


__all__ = ["Response", "balance_amplitudes", "damped_seed", "frequency_response",
           "locate_fold", "oscillator_responses", "single_site_params"]
