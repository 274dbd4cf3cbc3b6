"""Analytic phonon bands: the unmodulated chain and the first-order modulated replicas.

For ``delta = 0`` the linear chain (paper Sec. ``sec:dispersionrelation``) has

.. math::

    \\bar\\omega_q^2 = \\omega_0^2 + 2\\kappa (1 - \\cos q).

With the modulation ``delta cos(h n - Omega t)`` the Floquet-Bloch ansatz
``u_n = exp(i[q n - w t]) sum_m A_m exp(i m [h n - Omega t])`` (harmonic ``m`` has wave
number ``q + m h`` and frequency ``w + m Omega``) gives, to first order in ``delta``
(paper eqs. ``eq_phonon_timemod`` and ``eq:phonon_spmodulation``), one band per harmonic,

.. math::

    \\omega_m(q) = -m\\Omega + s \\sqrt{\\omega_0^2 + 2\\kappa(1 - \\cos(q + m h))},

with ``s = +1``.  The branch ``s = -1`` solves the same first-order equation; by the
reality of ``u`` it is the mirror image ``w_-(q) = -w_+(-q)`` (with ``m -> -m``) of the
positive branch, so it adds nothing physically new, but its replicas with ``m`` large and
negative reach positive frequencies (``-m Omega - w_q > 0``), which is where an XTDFT
map shows them when ``Omega`` is large.  The exact bands are in
:mod:`floquet_breathers.spectral.hill`.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from floquet_breathers.spectral._checks import (
    branch_sign,
    model_numbers,
    orders_list,
    wavenumbers,
)


def _band_squared(q: np.ndarray, kappa: float, omega0: float) -> np.ndarray:
    return omega0**2 + 2.0 * kappa * (1.0 - np.cos(q))


def unmodulated_band(q: ArrayLike, kappa: float, omega0: float = 1.0) -> np.ndarray:
    """Phonon band of the unmodulated chain, ``w = sqrt(omega0^2 + 2 kappa (1 - cos q))``.

    Parameters
    ----------
    q : array_like
        Wave numbers (any shape).
    kappa : float
        Coupling, >= 0.
    omega0 : float
        On-site frequency, > 0.

    Returns
    -------
    ndarray
        ``w(q)``, same shape as ``q``.
    """
    kappa, omega0, _, _ = model_numbers(kappa, omega0)
    return np.sqrt(_band_squared(wavenumbers(q), kappa, omega0))


def first_order_bands(q: ArrayLike, kappa: float, Omega: float, h: float,
                      orders: Iterable[int] = range(-3, 4), omega0: float = 1.0,
                      branch: int = 1) -> dict[int, np.ndarray]:
    """First-order Floquet-Bloch replicas ``w_m(q)``.

    ``w_m(q) = -m Omega + s sqrt(omega0^2 + 2 kappa (1 - cos(q + m h)))``,

    Paper eqs. ``eq_phonon_timemod`` (``h = 0``) and ``eq:phonon_spmodulation``.

    Parameters
    ----------
    q : array_like
        Wave numbers (any shape).
    kappa, Omega, h : float
        Coupling, modulation frequency (>= 0) and modulation wave number.
    orders : iterable of int
        Replica orders ``m`` (harmonic of the modulating wave carried by the band).
    omega0 : float
        On-site frequency.
    branch : {+1, -1}
        ``s`` above: +1 the paper's bands; -1 the negative-frequency branch (module
        docstring: the mirror image ``-w_{-m}(-q)``).

    Returns
    -------
    dict
        ``m -> w_m(q)`` (arrays shaped like ``q``), in the order of ``orders``.
    """
    kappa, omega0, Omega, h = model_numbers(kappa, omega0, Omega, h)
    q = wavenumbers(q)
    sign = branch_sign(branch)
    return {m: -m * Omega + sign * np.sqrt(_band_squared(q + m * h, kappa, omega0))
            for m in orders_list(orders)}
