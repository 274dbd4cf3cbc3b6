"""Localization of Floquet eigenvectors: internal (breather) modes against phonons.

For an eigenvector ``(xi, eta)`` restricted to the lattice sites the weight of site n
is ``w_n = (|xi_n|^2 + |eta_n|^2) / sum_m (|xi_m|^2 + |eta_m|^2)``.  Two measures:

* participation number ``P = 1 / sum_n w_n^2`` (1 for one site, ``2N/3`` for a
  standing phonon, ``N`` for a running one; :mod:`floquet_breathers.model.observables`);
* centre weight ``W_c = sum_{|n - c| <= r} w_n`` (periodic distance), the fraction of
  the weight within ``r`` sites of the breather centre ``c``.

An eigenvector is *localized* when ``P <= max(2, N/4)`` and, if a centre is known,
``W_c >= 1/2``: an internal mode of the breather rather than a phonon.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floquet_breathers.model.observables import participation


def site_weights(vectors: ArrayLike, n_sites: int) -> NDArray[np.float64]:
    """``w_n`` per column, shape ``(N, m)``; extra rows (t, E of the extended system) dropped.

    Rows are ``u_0..u_{N-1}, [t], p_0..p_{N-1}, [E]``.
    """
    v = np.asarray(vectors, dtype=complex)
    if v.ndim == 1:
        v = v[:, None]
    rows = v.shape[0]
    if rows == 2 * n_sites:
        xi, eta = v[:n_sites], v[n_sites:]
    elif rows == 2 * n_sites + 2:
        xi, eta = v[:n_sites], v[n_sites + 1:2 * n_sites + 1]
    else:
        raise ValueError(f"eigenvectors have {rows} rows; expected 2N = {2 * n_sites} or "
                         f"2N + 2 = {2 * n_sites + 2}")
    w = np.abs(xi) ** 2 + np.abs(eta) ** 2
    return w / np.maximum(w.sum(axis=0), np.finfo(float).tiny)


def participation_numbers(weights: NDArray) -> NDArray[np.float64]:
    """``P = (sum_n w_n)^2 / sum_n w_n^2`` per column, ``1 / sum_n w_n^2`` for the
    normalized weights of :func:`site_weights` (0 for a vector with no weight on the sites,
    e.g. the pure-E eigenvector of the extended system).

    :func:`floquet_breathers.model.observables.participation` over the sites (axis 0).
    """
    return participation(weights, axis=0)


def center_weights(weights: NDArray, center: int, radius: int) -> NDArray[np.float64]:
    """``W_c``: weight within ``radius`` sites (periodic) of ``center``, per column."""
    n_sites = weights.shape[0]
    offset = np.abs((np.arange(n_sites) - center + n_sites // 2) % n_sites - n_sites // 2)
    return weights[offset <= radius].sum(axis=0)


def orbit_center(u0: ArrayLike, p0: ArrayLike) -> int | None:
    """Site of largest ``u0^2 + p0^2`` (None for the trivial orbit u = p = 0)."""
    amplitude = np.asarray(u0, float) ** 2 + np.asarray(p0, float) ** 2
    if not np.any(amplitude > 0):
        return None
    return int(np.argmax(amplitude))


def localization(vectors: ArrayLike, n_sites: int, center: int | None, radius: int = 2
                 ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]]:
    """Participation numbers, centre weights and localized flags (module docstring).

    With ``center=None`` the centre weight is measured around each vector's own
    heaviest site.
    """
    w = site_weights(vectors, n_sites)
    numbers = participation_numbers(w)
    if center is None:
        centre_w = np.array([center_weights(w[:, [j]], int(np.argmax(w[:, j])), radius)[0]
                             for j in range(w.shape[1])])
    else:
        centre_w = center_weights(w, center, radius)
    localized = (numbers <= max(2.0, n_sites / 4.0)) & (centre_w >= 0.5)
    return numbers, centre_w, localized
