"""Stability classes of Floquet multipliers and their (lambda, 1/lambda, conj) sets.

The monodromy matrix ``M`` of a Hamiltonian system is real and symplectic, so with
every multiplier ``lambda`` also ``conj(lambda)``, ``1/lambda`` and ``1/conj(lambda)``
are multipliers.  Linear stability needs all of them on the unit circle.  The
classes (docs/conventions.rst, "Stability classes") are named by where the multiplier of
largest modulus sits once it has left the circle:

* ``"stable"``: ``|lambda| - 1`` below its stated threshold for every multiplier;
* ``"real instability"``: a real pair ``lambda > 1``, ``1/lambda`` (the +1 side);
* ``"period-doubling instability"``: a real pair ``lambda < -1``, ``1/lambda``;
* ``"oscillatory instability"``: a complex quadruplet off the circle.

For time-reversible orbits the verdict can be made on ``mu`` instead, the
eigenvalues of ``P - I`` with ``(M + M^{-1})/2 = diag(P, P^T)`` (see
:mod:`floquet_breathers.stability.reversible`), using

.. math::

    \\lambda + \\lambda^{-1} = 2 (1 + \\mu), \\qquad
    \\lambda_\\pm = 1 + \\mu \\pm \\sqrt{\\mu (2 + \\mu)} :

real ``-2 < mu < 0`` is a pair on the circle, real ``mu > 0`` a real pair above +1
(``|lambda| - 1 ~ sqrt(2 mu)``), real ``mu < -2`` a pair on the negative real axis
and complex ``mu`` a quadruplet.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floquet_breathers._repr import Displayed, number

STABLE = "stable"
REAL = "real instability"
PERIOD_DOUBLING = "period-doubling instability"
OSCILLATORY = "oscillatory instability"
STABILITY_CLASSES = (STABLE, REAL, PERIOD_DOUBLING, OSCILLATORY)


@dataclass(frozen=True, repr=False)
class StabilityVerdict(Displayed):
    """The stability class of a set of multipliers and how it was decided.

    Attributes
    ----------
    stability : str
        One of :data:`STABILITY_CLASSES`; the class of the most unstable multiplier.
    max_abs : float
        ``max |lambda|`` over all multipliers.
    kinds : tuple of str
        Every instability class present (empty when stable).
    unstable : tuple of int
        Indices of the multipliers (or of ``mu``) found outside the circle.
    tolerance : float
        Largest threshold used in the decision (resolution of the verdict).
    message : str
        One sentence saying what was found and at which resolution.
    """

    stability: str
    max_abs: float
    kinds: tuple[str, ...]
    unstable: tuple[int, ...]
    tolerance: float
    message: str

    @property
    def is_stable(self) -> bool:
        return self.stability == STABLE

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [("", repr(self.stability)),
                                         ("max_abs", number(self.max_abs, 10)),
                                         ("tolerance", number(self.tolerance, 2))]
        rows: list[tuple[str, Any]] = [("kinds", ", ".join(self.kinds) or "none"),
                                       ("multipliers outside", len(self.unstable)),
                                       ("message", self.message)]
        return fields, rows


def _thresholds(values: NDArray, thresholds: ArrayLike) -> NDArray[np.float64]:
    thr = np.broadcast_to(np.asarray(thresholds, dtype=float), values.shape).astype(float)
    if np.any(~np.isfinite(thr)) or np.any(thr < 0):
        raise ValueError("thresholds must be finite and non-negative")
    return thr


def multiplier_kind(value: complex, threshold: float) -> str:
    """Instability class of one multiplier with ``|lambda| > 1``: by its argument.

    ``|arg lambda| <= threshold`` is the positive real axis (real instability),
    ``|arg lambda| >= pi - threshold`` the negative one (period doubling), otherwise
    the multiplier belongs to a complex quadruplet (oscillatory).
    """
    angle = abs(float(np.angle(value)))
    if angle <= threshold:
        return REAL
    if angle >= np.pi - threshold:
        return PERIOD_DOUBLING
    return OSCILLATORY


def _verdict(kinds_by_index: dict[int, str], moduli: NDArray, max_abs: float, tolerance: float,
             resolution: str) -> StabilityVerdict:
    if not kinds_by_index:
        return StabilityVerdict(STABLE, max_abs, (), (), tolerance,
                                f"stable: no multiplier off the unit circle by more than the "
                                f"resolution ({resolution}); max |lambda| = {max_abs:.15g}")
    worst = max(kinds_by_index, key=lambda i: moduli[i])
    kinds = tuple(k for k in STABILITY_CLASSES if k in kinds_by_index.values())
    stability = kinds_by_index[worst]
    return StabilityVerdict(stability, max_abs, kinds, tuple(sorted(kinds_by_index)), tolerance,
                            f"{stability}: max |lambda| = {max_abs:.15g} (|lambda| - 1 = "
                            f"{max_abs - 1:.3g}) beyond the resolution ({resolution})")


def classify_multipliers(multipliers: ArrayLike, thresholds: ArrayLike) -> StabilityVerdict:
    """Classify multipliers: unstable where ``|lambda| - 1 > threshold``.

    Parameters
    ----------
    multipliers : array of complex
        Eigenvalues of the monodromy matrix.
    thresholds : float or array
        Resolution of ``|lambda| - 1`` for each multiplier (see
        :func:`floquet_breathers.stability.precision.eigenvalue_uncertainty`).
    """
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    thr = _thresholds(lam, thresholds)
    moduli = np.abs(lam)
    kinds = {int(i): multiplier_kind(lam[i], thr[i])
             for i in np.flatnonzero(moduli - 1.0 > thr)}
    max_abs = float(moduli.max()) if lam.size else 1.0
    tolerance = float(thr.max(initial=0.0))
    return _verdict(kinds, moduli, max_abs, tolerance, f"|lambda| - 1 <= {tolerance:.2g}")


def multipliers_from_mu(mu: ArrayLike) -> NDArray[np.complex128]:
    """The pairs ``lambda_+-  = 1 + mu +- sqrt(mu (2 + mu))`` (2 per mu, ``+`` first).

    ``lambda - 1 = mu +- sqrt(mu (2 + mu))`` is formed without the cancellation of
    ``(1 + mu) - 1`` so multipliers near +1 keep the accuracy of ``mu``.
    """
    mu = np.asarray(mu, dtype=complex).reshape(-1)
    root = np.sqrt(mu * (2.0 + mu))
    out = np.empty(2 * mu.size, dtype=complex)
    out[0::2] = 1.0 + (mu + root)
    out[1::2] = 1.0 + (mu - root)
    return out


def classify_mu(mu: ArrayLike, thresholds: ArrayLike) -> StabilityVerdict:
    """Classify a reversible orbit from the eigenvalues ``mu`` of ``P - I``.

    Unstable: real ``mu > threshold`` (real instability), real ``mu < -2 - threshold``
    (period doubling), ``|Im mu| > threshold`` (oscillatory).  Indices in the verdict
    refer to ``mu``; ``max_abs`` is that of the multipliers built from ``mu``.
    """
    mu = np.asarray(mu, dtype=complex).reshape(-1)
    thr = _thresholds(mu, thresholds)
    pairs = np.abs(multipliers_from_mu(mu)).reshape(-1, 2).max(axis=1)
    kinds: dict[int, str] = {}
    for i, value in enumerate(mu):
        if abs(value.imag) > thr[i]:
            kinds[i] = OSCILLATORY
        elif value.real > thr[i]:
            kinds[i] = REAL
        elif value.real < -2.0 - thr[i]:
            kinds[i] = PERIOD_DOUBLING
    tolerance = float(thr.max(initial=0.0))
    # Near mu = 0 a resolution of mu is one of sqrt(2 mu) on |lambda| - 1.
    return _verdict(kinds, pairs, float(pairs.max(initial=1.0)), tolerance,
                    f"|mu| <= {tolerance:.2g}; near +1 that is |lambda| - 1 <= "
                    f"{np.sqrt(2.0 * tolerance):.2g}")


def group_multipliers(multipliers: ArrayLike, thresholds: ArrayLike) -> NDArray[np.int64]:
    """Group multipliers into their symplectic sets; returns a group id per multiplier.

    A set is ``{lambda, conj lambda}`` on the circle, ``{lambda, 1/lambda}`` on the real
    axis off the circle, ``{lambda, conj, 1/lambda, 1/conj}`` for a quadruplet, and a
    pair of multipliers at +1 or at -1.  Partners are the nearest ungrouped
    multipliers to the expected values (largest modulus first);
    :func:`pairing_error` says how well they match.
    """
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    thr = _thresholds(lam, thresholds)
    group = np.full(lam.size, -1, dtype=np.int64)
    order = np.argsort(-np.abs(lam), kind="stable")
    next_id = 0
    for i in order:
        if group[i] >= 0:
            continue
        group[i] = next_id
        value = lam[i]
        on_circle = abs(abs(value) - 1.0) <= thr[i]
        real = abs(value.imag) <= thr[i] * max(1.0, abs(value))
        if on_circle and real:
            targets = [value]  # the other member of the pair at +1 or -1
        elif on_circle:
            targets = [np.conj(value)]
        elif real:
            targets = [1.0 / value]
        else:
            targets = [np.conj(value), 1.0 / value, 1.0 / np.conj(value)]
        for target in targets:
            free = np.flatnonzero(group < 0)
            if free.size == 0:
                break
            j = free[np.argmin(np.abs(lam[free] - target))]
            group[j] = next_id
        next_id += 1
    return group


def pairing_error(multipliers: ArrayLike) -> float:
    """max over multipliers of the distance from ``1/lambda`` and ``conj lambda`` to the set.

    Relative to ``max(1, |target|)``; round-off level for an accurate symplectic matrix.
    """
    lam = np.asarray(multipliers, dtype=complex).reshape(-1)
    if lam.size == 0:
        return 0.0
    worst = 0.0
    for target in (1.0 / lam, np.conj(lam)):
        distance = np.min(np.abs(target[:, None] - lam[None, :]), axis=1)
        worst = max(worst, float(np.max(distance / np.maximum(1.0, np.abs(target)))))
    return worst
