"""Family identity: is a converged orbit the one its seed predicts?

Far from the anticontinuous limit Newton can converge from the seed to an orbit of
another family (a wide breather, a multi-site orbit).  :func:`check_identity` accepts a
direct solve only when the orbit keeps what the seed predicts, within what the seed's
own accuracy allows:

* **coding** - the coded sites keep the seed's signs of ``s_n = u_n + p_n / wb`` and the
  largest amplitude stays on a coded site;
* **distance and core amplitude** - with site amplitudes
  ``a_n = sqrt(u_n^2 + (p_n / wb)^2)`` and the seed's core amplitude
  ``A_0 = max_coded a_n``, both ``max_n |x_n - x_seed,n|`` (in the same units) and
  ``|A - A_0|`` are at most the seed error bound ``eps`` (:func:`seed_error_bound`);
* **participation** - ``P = (sum a_n^2)^2 / sum a_n^4`` stays below the larger of the
  participation of the seed with the two neighbours of every coded site raised to
  ``min(eps, A_0)`` and ``(1 + PARTICIPATION_JUMP)`` times the seed's (no jump to a wide
  orbit).

The seed error bound comes from first-order perturbation theory of the anticontinuous
limit: at coupling ``kappa`` the seed (exact at ``kappa_s``, 0 for the anticontinuous
seed) leaves the residual force ``(kappa - kappa_s) (Delta s)_n`` on site n
(``s_n = u_n + p_n / wb`` of the seed), and a site responds to a force at the harmonics
``k wb`` with the gain ``1 / g``, so

.. math::

    \\varepsilon = \\frac{|\\kappa - \\kappa_s| \\, \\max_n |(\\Delta s)_n|}{g},
    \\qquad g = \\min_{k = 1, 2, 3} \\operatorname{dist}\\big((k w_b)^2,
    [\\omega_{lo}^2, \\omega_{hi}^2]\\big),

with ``[omega_lo, omega_hi]`` the phonon band at ``kappa`` (``Delta`` the discrete
Laplacian; for the anticontinuous seed ``max |Delta s| = max |Delta sigma| A_0``).  It
grows linearly with kappa and without bound when a harmonic of wb enters the band.  The
check can only prove identity while ``eps <= TRUSTED_FRACTION * A_0``: beyond that the
seed cannot tell families apart, and the caller must path-follow from a trusted point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from floquet_breathers.model.observables import participation as site_participation
from floquet_breathers.orbits.problem import BreatherProblem

#: The seed proves identity only while its error bound is below this fraction of A_0.
TRUSTED_FRACTION = 0.5
#: Smallest bound (relative to A_0): the round-off of the seed and of Newton.
FLOOR = 1e-6
#: Relative growth of the participation always allowed (a continuous change, not a jump).
PARTICIPATION_JUMP = 0.25
#: Largest relative change of the core amplitude from a kicked (traveling) seed.
MOTION_CORE_CHANGE = 0.5
#: Harmonics of wb checked against the phonon band in the gain of the bound.
HARMONICS = (1, 2, 3)


@dataclass(frozen=True)
class IdentityCheck:
    """The outcome of :func:`check_identity`.

    Attributes
    ----------
    holds : bool
        The orbit is proven to be the seed's family.
    reason : str
        Why not (empty when it holds).
    bound : float
        Seed error bound ``eps`` (module docstring; ``inf`` when a harmonic of wb is in the
        band or the seed's accuracy is unknown).
    distance : float
        ``max_n |x_n - x_seed,n|`` in amplitude units.
    core, seed_core : float
        Core amplitude of the orbit and of the seed.
    participation, seed_participation, max_participation : float
        ``P`` of the orbit, of the seed, and the largest ``P`` allowed.
    """

    holds: bool
    reason: str
    bound: float
    distance: float
    core: float
    seed_core: float
    participation: float
    seed_participation: float
    max_participation: float

    def to_dict(self) -> dict[str, float | bool | str]:
        return {"holds": self.holds, "reason": self.reason, "bound": self.bound,
                "distance": self.distance, "core": self.core, "seed_core": self.seed_core,
                "participation": self.participation,
                "seed_participation": self.seed_participation,
                "max_participation": self.max_participation}


def amplitudes(problem: BreatherProblem, u0: np.ndarray, p0: np.ndarray) -> np.ndarray:
    """Site amplitudes ``a_n = sqrt(u_n^2 + (p_n / wb)^2)`` at ``t = 0``."""
    return np.hypot(np.asarray(u0, float), np.asarray(p0, float) / problem.wb)


def participation(a: np.ndarray) -> float:
    """Participation number ``P = (sum a_n^2)^2 / sum a_n^4`` of site amplitudes ``a``
    (1 for one excited site, N for a uniform state; nan for no amplitude).

    :func:`floquet_breathers.model.observables.participation` of the weights ``a_n^2``.
    """
    p = float(site_participation(np.asarray(a, float) ** 2))
    return p if p > 0 else math.nan


def band_gap(problem: BreatherProblem) -> float:
    """``g`` of the module docstring: the distance of ``(k wb)^2``, k = 1, 2, 3, to the
    squared phonon band at the problem's kappa (0 when one is inside)."""
    lo, hi = problem.params.band_edges
    gaps = []
    for k in HARMONICS:
        w2 = (k * problem.wb) ** 2
        gaps.append(0.0 if lo**2 <= w2 <= hi**2 else min(abs(w2 - lo**2), abs(w2 - hi**2)))
    return min(gaps)


def laplacian_amplitude(problem: BreatherProblem, a: np.ndarray) -> float:
    """``max_n |(Delta a)_n|`` of site values ``a`` on the problem's ring or chain."""
    a = np.asarray(a, float)
    if problem.params.is_periodic:
        lap = np.roll(a, 1) + np.roll(a, -1) - 2.0 * a
    else:
        padded = np.concatenate([[0.0], a, [0.0]])
        lap = padded[:-2] + padded[2:] - 2.0 * a
    return float(np.max(np.abs(lap))) if lap.size else 0.0


def seed_error_bound(problem: BreatherProblem, seed: tuple[np.ndarray, np.ndarray],
                     seed_kappa: float = 0.0) -> float:
    """``eps`` of the module docstring for a seed exact at ``seed_kappa``."""
    a = amplitudes(problem, *seed)
    core = float(np.max(a[problem.coded_sites])) if a.size else 0.0
    gap = band_gap(problem)
    dk = abs(problem.params.kappa - seed_kappa)
    # signed amplitudes, so that anti-phase neighbours count with their sign
    signed = np.asarray(seed[0], float) + np.asarray(seed[1], float) / problem.wb
    forcing = dk * laplacian_amplitude(problem, signed)
    if forcing == 0.0:
        return FLOOR * core
    if gap <= 0.0:
        return math.inf
    return max(forcing / gap, FLOOR * core)


def _neighbour_participation(problem: BreatherProblem, a: np.ndarray, level: float) -> float:
    """Participation of ``a`` with the ring neighbours of the coded sites raised to at
    least ``level``."""
    raised = np.array(a, float)
    n = raised.size
    for site in problem.coded_sites:
        for other in (site - 1, site + 1):
            if problem.params.is_periodic or 0 <= other < n:
                raised[other % n] = max(raised[other % n], level)
    return participation(raised)


def check_identity(problem: BreatherProblem, seed: tuple[np.ndarray, np.ndarray],
                   state: tuple[np.ndarray, np.ndarray], bound: float | None = None,
                   accuracy_known: bool = True) -> IdentityCheck:
    """Is ``state`` the orbit of ``problem`` that ``seed`` predicts (module docstring)?

    Parameters
    ----------
    problem : BreatherProblem
    seed : (u0, p0)
        The seed Newton started from.
    state : (u0, p0)
        The converged orbit.
    bound : float, optional
        The seed error bound; default :func:`seed_error_bound` of an anticontinuous seed
        (exact at kappa = 0).  An infinite bound proves nothing: the check fails.
    accuracy_known : bool
        False for a seed of unknown accuracy (a user's guess, the previous point of a
        path): only coding and participation are checked, the participation allowed to
        reach that of the seed with the coded sites' neighbours at the core amplitude.
    """
    a_seed = amplitudes(problem, *seed)
    a = amplitudes(problem, *state)
    coded = problem.coded_sites
    seed_core = float(np.max(a_seed[coded]))
    core = float(np.max(a[coded])) if np.all(np.isfinite(a)) else math.nan
    if not accuracy_known:
        eps = math.inf
    else:
        eps = seed_error_bound(problem, seed) if bound is None else float(bound)
    du = np.asarray(state[0], float) - np.asarray(seed[0], float)
    dp = (np.asarray(state[1], float) - np.asarray(seed[1], float)) / problem.wb
    distance = float(np.max(np.hypot(du, dp)))
    p_seed = participation(a_seed)
    p_max = max(_neighbour_participation(problem, a_seed, min(eps, seed_core)),
                (1.0 + PARTICIPATION_JUMP) * p_seed)
    p = participation(a)

    def outcome(reason: str) -> IdentityCheck:
        return IdentityCheck(not reason, reason, eps, distance, core, seed_core, p, p_seed,
                             p_max)

    if not math.isfinite(core):
        return outcome("the orbit is not finite")
    s_seed = np.sign(seed[0][coded] + seed[1][coded] / problem.wb)
    s = np.sign(state[0][coded] + state[1][coded] / problem.wb)
    if np.any(s != s_seed):
        return outcome("a coded site has the other sign than in the seed (another coding)")
    top = int(np.argmax(a))
    if top not in set(coded.tolist()):
        return outcome(f"the largest amplitude is on site {top}, off the coded sites "
                       f"{coded.tolist()} (another family)")
    if not p <= p_max * (1.0 + 1e-9):
        return outcome(f"participation {p:.3g} jumped above {p_max:.3g} (seed {p_seed:.3g}): "
                       "a wider orbit of another family")
    if not accuracy_known:
        return outcome("")
    if not math.isfinite(eps):
        return outcome("the seed error bound is infinite (a harmonic of wb lies in the phonon "
                       "band at this kappa): the seed cannot prove the family")
    if eps > TRUSTED_FRACTION * seed_core:
        return outcome(f"the seed error bound {eps:.3g} exceeds {TRUSTED_FRACTION} of the "
                       f"core amplitude {seed_core:.3g} at kappa = {problem.params.kappa:g}: "
                       "the seed cannot tell families apart here")
    if distance > eps:
        return outcome(f"the orbit is {distance:.3g} from its seed, more than the seed's error "
                       f"bound {eps:.3g}")
    if abs(core - seed_core) > eps:
        return outcome(f"the core amplitude {core:.4g} differs from the seed's {seed_core:.4g} "
                       f"by more than the bound {eps:.3g}")
    return outcome("")


def check_motion(seed_core: float, seed_participation: float, core: float,
                 participation_number: float) -> IdentityCheck:
    """The family check of an orbit without an anticontinuous coding (a traveling breather
    from its kicked seed): the core amplitude over one period changes by at most
    ``MOTION_CORE_CHANGE`` of the seed's, and the participation number does not jump
    (at most ``(1 + PARTICIPATION_JUMP)`` times the seed's).  The kicked seed's accuracy is
    not known in closed form, so the bound is a fixed fraction: a larger change means
    Newton converged to another orbit (a stationary one, a wider one, a phonon)."""
    bound = MOTION_CORE_CHANGE * seed_core
    distance = abs(core - seed_core)
    p_max = (1.0 + PARTICIPATION_JUMP) * seed_participation
    reason = ""
    if not (math.isfinite(core) and math.isfinite(participation_number)):
        reason = "the orbit is not finite"
    elif distance > bound:
        reason = (f"the core amplitude {core:.4g} differs from the seed's {seed_core:.4g} by "
                  f"more than {MOTION_CORE_CHANGE} of it")
    elif participation_number > p_max:
        reason = (f"participation {participation_number:.3g} jumped above {p_max:.3g} (seed "
                  f"{seed_participation:.3g}): a wider orbit of another family")
    return IdentityCheck(not reason, reason, bound, distance, core, seed_core,
                         participation_number, seed_participation, p_max)


__all__ = ["FLOOR", "MOTION_CORE_CHANGE", "PARTICIPATION_JUMP", "TRUSTED_FRACTION",
           "IdentityCheck", "amplitudes", "band_gap", "check_identity", "check_motion",
           "participation", "seed_error_bound"]
