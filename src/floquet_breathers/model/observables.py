"""Observables of a distribution over the lattice sites: participation and energy centre.

Why here, in ``model/``: the moving breathers (``orbits/moving.py``), the orbit identity
checks (``orbits/identity.py``), the localization of Floquet eigenvectors
(``stability/localization.py``) and the thermalization diagnostics (``thermal/``) all
use these two formulas, and ``orbits/`` and ``stability/`` sit below ``thermal/`` in the
layer order (``docs/conventions.rst``): the one implementation lives in the lowest layer
that needs it.  ``floquet_breathers.thermal.observables`` keeps the public names of the
thermal diagnostics (with their checks of the data), ``floquet_breathers.orbits.moving``
those of the moving breathers.

Plain numpy, no validation: the callers decide what an empty or non-finite input means.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import ArrayLike, NDArray


def participation(weights: ArrayLike, axis: int = -1) -> NDArray[np.float64]:
    """Participation number of non-negative site weights ``x_n`` along ``axis``.

    .. math::

        P = \\frac{\\left(\\sum_n x_n\\right)^2}{\\sum_n x_n^2}

    1 when all weight is on one site, ``N`` when it is spread evenly.  With local energies
    ``x_n = e_n`` it is the energy participation; with squared amplitudes ``x_n = a_n^2``
    the amplitude participation ``(sum a^2)^2 / sum a^4``; with normalized weights
    (``sum_n x_n = 1``) it is ``1 / sum_n x_n^2``.

    Parameters
    ----------
    weights : array_like
        Site weights; the sites run along ``axis``.
    axis : int
        Axis of the sites (default the last).

    Returns
    -------
    ndarray
        ``P`` with ``axis`` removed; 0 where every weight is 0.
    """
    x = np.asarray(weights, dtype=float)
    square = np.sum(x * x, axis=axis)
    return np.divide(np.sum(x, axis=axis) ** 2, square, out=np.zeros_like(square),
                     where=square > 0)


def energy_centre(energies: ArrayLike, periodic: bool = True,
                  unwrap: bool = False) -> NDArray[np.float64]:
    """Energy centre of local energies ``e_n`` (last axis: sites), in site units.

    On a ring of ``N`` sites the circular mean

    .. math::

        X = \\frac{N}{2\\pi} \\arg \\sum_n e_n e^{2\\pi i n/N} \\in [0, N),

    continuous across the seam between sites ``N - 1`` and 0; on an open chain the mean
    ``X = sum_n n e_n / sum_n e_n``.

    Parameters
    ----------
    energies : array_like
        Local energies, sites on the last axis (leading axis: time for a sequence).
    periodic : bool
        Ring (circular mean) or open chain (plain mean).
    unwrap : bool
        On a ring, unwrap a sequence of samples (leading axis) by multiples of ``N``, so a
        breather crossing the seam keeps moving continuously (the first sample stays in
        ``[0, N)``).

    Returns
    -------
    ndarray
        ``X`` with the site axis removed; ``nan`` on an open chain with no energy.
    """
    e = np.asarray(energies, dtype=float)
    n_sites = e.shape[-1]
    if not periodic:
        total = np.sum(e, axis=-1)
        return np.divide(np.sum(e * np.arange(n_sites), axis=-1), total,
                         out=np.full_like(total, np.nan), where=total != 0)
    cos_q, sin_q = _ring_phases(n_sites)
    # arg of sum_n e_n exp(2 pi i n/N); plain sums, not BLAS (whose threads would fight
    # the kernels' threads in a threaded run)
    angle = np.arctan2(np.sum(e * sin_q, axis=-1), np.sum(e * cos_q, axis=-1))
    centre = np.mod(angle * n_sites / (2 * np.pi), n_sites)
    # a centre a round-off below site 0 maps to N itself: that is site 0
    centre = np.where(centre >= n_sites, 0.0, centre)
    if unwrap and centre.ndim:
        centre = np.unwrap(centre, period=n_sites, axis=0)
    return centre


@functools.lru_cache(maxsize=8)
def _ring_phases(n_sites: int) -> tuple[np.ndarray, np.ndarray]:
    """``cos(2 pi n/N)``, ``sin(2 pi n/N)`` (cached: a running observable of long runs)."""
    angle = 2 * np.pi * np.arange(n_sites) / n_sites
    return np.cos(angle), np.sin(angle)


__all__ = ["energy_centre", "participation"]
