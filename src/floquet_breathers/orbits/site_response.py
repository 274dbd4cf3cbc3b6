"""The single damped site of the anticontinuous limit: its responses, their prediction and
their refinement (shared by :mod:`.damped_seeds` and :mod:`.parametric_seeds`).

At ``kappa = 0`` every site of a damped lattice is one damped oscillator, under the
additive drive, the parametric modulation or both.  Its periodic responses are predicted
by a one-harmonic balance with the backbone ``omega(a)`` of the free oscillator
(:func:`.oscillator.oscillator_frequency`) as its stiffness, ``E(a) = 0`` for an excess
function ``E`` of the amplitude that each kind of response states, and refined by the
package's full-form Newton shooting on a ring of three uncoupled sites, site 0 carrying
the response (:func:`single_site_params`); the refined orbit is exact to round-off on the
lattice's time grid.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from floquet_breathers._repr import Displayed, number
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.orbits.oscillator import amplitude_range
from floquet_breathers.orbits.problem import BreatherProblem
from floquet_breathers.orbits.seeds import SeedError
from floquet_breathers.orbits.shooting import ShootingOptions, newton_shooting

#: Two refined responses closer than this (relative, in the state) are the same one.
SAME = 1e-6
#: Amplitudes scanned by a one-harmonic balance.
GRID = 600
#: Relative offset of the two seeds around a near-double root of a balance.
NEAR_FOLD = 0.05


@dataclass(frozen=True, repr=False)
class Response(Displayed):
    """One periodic response of the single damped (driven or modulated) oscillator.

    Attributes
    ----------
    branch : str
        Its name in a branch coding: ``"L"``, ``"M"`` or ``"H"`` for the additive drive (by
        amplitude; ``"L"`` alone when it is unique), ``"P"`` / ``"-P"`` for the parametric
        response and its half-period shift (:mod:`.parametric_seeds`).
    u0, p0 : float
        State at ``t = 0``.
    amplitude : float
        Size estimate ``hypot(u0, p0 / w)``, ``w`` the response frequency.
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


def balance_roots(params: LatticeParams, excess: Callable[[np.ndarray], np.ndarray],
                  level: float) -> list[float]:
    """Amplitudes ``a`` with ``excess(a) = 0`` on the oscillator's amplitude range.

    Sign changes of ``excess`` on a geometric grid are refined by Brent's method; near a
    fold the balance may miss a pair of roots the exact problem has, so both sides of every
    positive local minimum below ``level`` (the size of the excess' forcing term) are
    returned too, as seeds.
    """
    small, large = amplitude_range(params)
    grid = np.geomspace(small, 0.999 * large, GRID)
    values = np.asarray(excess(grid), dtype=float)

    def scalar(a: float) -> float:
        return float(np.asarray(excess(np.array([a])))[0])

    roots = [brentq(scalar, grid[i], grid[i + 1], xtol=1e-14 * grid[i])
             for i in np.flatnonzero(np.sign(values[:-1]) != np.sign(values[1:]))]
    inner = np.flatnonzero((values[1:-1] < values[:-2]) & (values[1:-1] < values[2:])
                           & (values[1:-1] > 0) & (values[1:-1] < level)) + 1
    roots += [grid[i] * f for i in inner for f in (1.0 - NEAR_FOLD, 1.0 + NEAR_FOLD)]
    return [float(a) for a in roots]


def refine_response(problem: BreatherProblem, u: float, p: float,
                    options: ShootingOptions) -> tuple[float, float, float] | None:
    """Full-form Newton shooting of ``problem`` (a :func:`single_site_params` lattice, site
    0 carrying the orbit) from ``(u, p)`` on site 0; ``(u0, p0, residual)`` of the
    converged orbit, ``None`` when Newton fails."""
    u0 = np.zeros(3)
    p0 = np.zeros(3)
    u0[0], p0[0] = u, p
    result = newton_shooting(problem, u0, p0, form="full", options=options)
    if not result.status.converged:
        return None
    return float(result.u0[0]), float(result.p0[0]), float(result.residual)


def coded_seed(problem: BreatherProblem, site_key: Callable[[int], Hashable],
               responses: Callable[[int], tuple[Response, ...]],
               describe: Callable[[Hashable, str], str]) -> tuple[np.ndarray, np.ndarray]:
    """The initial state ``(u0, p0)`` that puts every site on its branch
    (``problem.site_branches``).

    ``responses(site)`` are the responses of the site's own oscillator, computed once per
    ``site_key(site)`` (sites with the same damping and drive share them); a site asking
    for a branch its oscillator does not have raises :class:`SeedError` with
    ``describe(key, names)``, which names the oscillator, the branches ``names`` it has and
    the fix.
    """
    branches = problem.site_branches
    cache: dict[Hashable, tuple[Response, ...]] = {}
    n = problem.params.N
    u0 = np.zeros(n)
    p0 = np.zeros(n)
    for site in range(n):
        key = site_key(site)
        if key not in cache:
            cache[key] = responses(site)
        by_name = {r.branch: r for r in cache[key]}
        wanted = branches[site]
        if wanted not in by_name:
            raise SeedError(f"code {problem.mode}: site {site} asks for branch {wanted}, but "
                            f"{describe(key, ', '.join(by_name))}")
        u0[site], p0[site] = by_name[wanted].u0, by_name[wanted].p0
    return u0, p0


def is_new(found: list[tuple[float, float, float]], state: tuple[float, float, float]) -> bool:
    """``state`` differs from every response in ``found`` (relative :data:`SAME`)."""
    scale = max(1.0, math.hypot(state[0], state[1]))
    return all(math.hypot(state[0] - f[0], state[1] - f[1]) > SAME * scale for f in found)


__all__ = ["Response", "balance_roots", "coded_seed", "is_new", "refine_response",
           "single_site_params"]
