"""The multipliers of a damped orbit as the dissipative events read them.

A damped driven orbit's monodromy is conformally symplectic (docs/damped.rst): its
multipliers pair as ``lambda lambda' = exp(-gamma T)`` about the circle of radius
``exp(-gamma T / 2)``, not about the unit circle, so the census of the Hamiltonian
events (``mu = (lambda + 1/lambda)/2 - 1``) does not apply.  What changes the stability
of an attractor is a multiplier leaving the **unit** circle:

===================== ==================================== ===========================
event type            counted (changes between points)     test function
===================== ==================================== ===========================
``real``              real ``lambda > 1``                  ``lambda - 1``
``period-doubling``   real ``lambda < -1``                 ``-1 - lambda``
``neimark-sacker``    complex pairs with ``|lambda| > 1``  ``|lambda| - 1`` (Im > 0)
``attractor``         every ``|lambda| < 1`` (0 or 1)      ``1 - max |lambda|``
===================== ==================================== ===========================

(the first three: the ``k``-th largest of the values, for the crossing from ``k - 1`` to
``k`` beyond the circle).

The branch's turning point (``fold``, the end of a hysteresis loop) is the tangent's test
of :mod:`.events`, where a real multiplier passes +1 too.  Each test is continuous along
the branch (the ``k``-th largest of a set of continuous numbers), so its sign change
between two points is located by the same Brent root finder as every other kind.
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: A multiplier with ``|Im lambda| <= REAL_TOL (1 + |lambda|)`` is real.
REAL_TOL = 1e-9
#: The statistics by event type: real multipliers beyond +1 / -1, complex beyond the circle.
STATISTICS = ("real", "period-doubling", "neimark-sacker")


def is_dissipative_point(point: Any) -> bool:
    """Whether a branch point (or anything with a ``context``) is an orbit of a damped or
    driven lattice (False when it carries no lattice)."""
    context = getattr(point, "context", None)
    params = getattr(context, "params", None)
    return params is not None and not params.is_hamiltonian


def beyond(multipliers: np.ndarray, statistic: str) -> np.ndarray:
    """The distances beyond the unit circle of the multipliers a statistic follows,
    largest first (module docstring): ``lambda - 1`` of the real ones (``"real"``),
    ``-1 - lambda`` of the real ones (``"period-doubling"``), ``|lambda| - 1`` of the
    complex ones with ``Im > 0`` (``"neimark-sacker"``)."""
    lam = np.asarray(multipliers, complex).reshape(-1)
    real = np.abs(lam.imag) <= REAL_TOL * (1.0 + np.abs(lam))
    if statistic == "real":
        values = lam[real].real - 1.0
    elif statistic == "period-doubling":
        values = -1.0 - lam[real].real
    elif statistic == "neimark-sacker":
        values = np.abs(lam[~real & (lam.imag > 0)]) - 1.0
    else:
        raise ValueError(f"unknown statistic {statistic!r}; use one of {', '.join(STATISTICS)}")
    return np.sort(values)[::-1]


def count_beyond(point: Any, statistic: str, resolution: float) -> int | None:
    """How many of the statistic's multipliers are beyond the circle by more than
    ``resolution`` (None for a Hamiltonian point or one without spectrum)."""
    lam = np.asarray(getattr(point, "multipliers", ()), complex)
    if not is_dissipative_point(point) or not lam.size or not np.all(np.isfinite(lam)):
        return None
    return int(np.count_nonzero(beyond(lam, statistic) > resolution))


def attractor_count(point: Any, resolution: float) -> int | None:
    """1 for an attractor (every ``|lambda| < 1 - resolution``), else 0 (None as in
    :func:`count_beyond`)."""
    lam = np.asarray(getattr(point, "multipliers", ()), complex)
    if not is_dissipative_point(point) or not lam.size or not np.all(np.isfinite(lam)):
        return None
    return int(float(np.max(np.abs(lam))) < 1.0 - resolution)


def nearest_involved(multipliers: np.ndarray, statistic: str, distance: float) -> int:
    """Index of the multiplier a located event of ``statistic`` is about (the one whose
    distance beyond the circle is nearest ``distance``)."""
    lam = np.asarray(multipliers, complex).reshape(-1)
    if statistic == "real":
        target = complex(1.0 + distance, 0.0)
        return int(np.argmin(np.abs(lam - target)))
    if statistic == "period-doubling":
        target = complex(-1.0 - distance, 0.0)
        return int(np.argmin(np.abs(lam - target)))
    upper = np.flatnonzero(lam.imag > 0)
    if not upper.size:
        return int(np.argmax(np.abs(lam)))
    return int(upper[np.argmin(np.abs(np.abs(lam[upper]) - 1.0 - distance))])


__all__ = ["REAL_TOL", "STATISTICS", "attractor_count", "beyond", "count_beyond",
           "is_dissipative_point", "nearest_involved"]
