"""The verdict on the Floquet multipliers of a damped orbit: attractor or unstable.

With one damping ``gamma`` the monodromy is conformally symplectic,
``M^T J M = exp(-gamma T) J`` (docs/damped.rst), so the multipliers pair as

.. math::

    \\lambda \\lambda' = e^{-\\gamma T},

symmetric about the circle of radius ``r = exp(-gamma T / 2)`` instead of the unit circle.
The orbit is an **attractor** when every multiplier is inside the unit circle
(``max |lambda| < 1``), **unstable** when one is outside; the one of largest modulus says
how it leaves (through +1: a fold; -1: period doubling; a complex pair: Neimark-Sacker),
with the classes of :func:`.classify.multiplier_kind`.  A forced orbit has no +1 phase
multiplier to set aside: the drive fixes the phase.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from floquet_breathers._repr import Displayed, number
from floquet_breathers.model.params import LatticeParams
from floquet_breathers.stability.classify import STABLE, StabilityVerdict, multiplier_kind

ATTRACTOR = "attractor"
UNSTABLE = "unstable"
MARGINAL = "marginal"

#: Smallest resolution of ``|lambda| - 1`` (round-off of the eigenvalues).
_MIN_TOL = 1e-9


@dataclass(frozen=True, repr=False)
class DissipativeVerdict(Displayed):
    """Attractor or not, with the damped pairing check.

    Attributes
    ----------
    verdict : {"attractor", "unstable", "marginal"}
        All multipliers inside the unit circle / one outside / one within ``tolerance``.
    max_abs : float
        ``max |lambda|``.
    kind : str
        Class of the multiplier of largest modulus once outside (empty for an attractor).
    radius : float
        ``exp(-gamma T / 2)``, the circle the multipliers pair about.
    pairing_error : float
        ``max_i min_j |lambda_i lambda_j - exp(-gamma T)|`` (``nan`` with per-site
        damping, where the pairing does not hold).
    tolerance : float
        Resolution of ``|lambda| - 1`` used for the verdict.
    """

    verdict: str
    max_abs: float
    kind: str
    radius: float
    pairing_error: float
    tolerance: float

    @property
    def is_attractor(self) -> bool:
        return self.verdict == ATTRACTOR

    @property
    def message(self) -> str:
        what = {ATTRACTOR: "attractor: every multiplier inside the unit circle",
                UNSTABLE: f"unstable ({self.kind}): a multiplier outside the unit circle",
                MARGINAL: "marginal: a multiplier on the unit circle within the resolution"}
        return (f"{what[self.verdict]}, max |lambda| = {self.max_abs:.12g}; pairs about the "
                f"circle of radius exp(-gamma T/2) = {self.radius:.12g} (pairing error "
                f"{self.pairing_error:.1e})")

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [("", repr(self.verdict)),
                                         ("max_abs", number(self.max_abs, 10)),
                                         ("radius", number(self.radius, 10))]
        if self.kind:
            fields.append(("kind", self.kind))
        rows: list[tuple[str, Any]] = [("pairing error", number(self.pairing_error, 2)),
                                       ("tolerance", number(self.tolerance, 2)),
                                       ("message", self.message)]
        return fields, rows

    def to_dict(self) -> dict[str, object]:
        return {"verdict": self.verdict, "attractor": self.is_attractor,
                "max_abs": self.max_abs, "kind": self.kind, "radius": self.radius,
                "pairing_error": self.pairing_error, "tolerance": self.tolerance}


def damped_pairing_error(multipliers: ArrayLike, product: float) -> float:
    """``max_i min_j |lambda_i lambda_j - product|`` (``product = exp(-gamma T)``)."""
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    if lam.size == 0:
        return 0.0
    return float(np.max(np.min(np.abs(lam[:, None] * lam[None, :] - product), axis=1)))


def dissipative_verdict(multipliers: ArrayLike, gamma: ArrayLike, period: float
                        ) -> DissipativeVerdict:
    """The :class:`DissipativeVerdict` of the multipliers of a ``T``-periodic orbit of a
    lattice with damping ``gamma`` (one value, or one per site)."""
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    gammas = np.atleast_1d(np.asarray(gamma, dtype=float))
    mean = float(np.mean(gammas))
    product = math.exp(-mean * float(period))
    uniform = bool(np.all(gammas == gammas[0]))
    pairing = damped_pairing_error(lam, product) if uniform else math.nan
    moduli = np.abs(lam)
    worst = int(np.argmax(moduli))
    max_abs = float(moduli[worst])
    tolerance = max(_MIN_TOL, 10.0 * pairing) if uniform else 1e-6
    if max_abs < 1.0 - tolerance:
        verdict, kind = ATTRACTOR, ""
    elif max_abs > 1.0 + tolerance:
        verdict, kind = UNSTABLE, multiplier_kind(lam[worst], 1e-6)
    else:
        verdict, kind = MARGINAL, multiplier_kind(lam[worst], 1e-6)
    return DissipativeVerdict(verdict, max_abs, kind, math.sqrt(product), pairing, tolerance)


def pairing_radius(params: LatticeParams, period: float) -> float:
    """``exp(-gamma T / 2)`` (mean ``gamma`` with per-site damping; 1 undamped): ``M / r``
    is symplectic for one ``gamma``, so its symplecticity error measures the accuracy of a
    damped monodromy as ``M``'s does for the Hamiltonian one."""
    return math.exp(-0.5 * params.mean_gamma * float(period))


def as_stability_verdict(verdict: DissipativeVerdict, multipliers: ArrayLike
                         ) -> StabilityVerdict:
    """The verdict in the classes of :mod:`.classify` (``"stable"`` for an attractor or a
    marginal orbit, else the class of the multiplier that left the unit circle), so that
    every reader of ``FloquetSpectrum.stability`` sees the damped verdict."""
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    if verdict.verdict == UNSTABLE:
        outside = tuple(int(i) for i in np.flatnonzero(np.abs(lam) > 1.0 + verdict.tolerance))
        return StabilityVerdict(verdict.kind, verdict.max_abs, (verdict.kind,), outside,
                                verdict.tolerance, verdict.message)
    return StabilityVerdict(STABLE, verdict.max_abs, (), (), verdict.tolerance,
                            verdict.message)


__all__ = ["ATTRACTOR", "MARGINAL", "UNSTABLE", "DissipativeVerdict", "damped_pairing_error",
           "as_stability_verdict", "dissipative_verdict", "pairing_radius"]
