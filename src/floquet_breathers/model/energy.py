"""Forces, potentials, local energies and the Hamiltonian (vectorized numpy).

Notation of :mod:`floquet_breathers.model.params`:
``V_n(u, t) = a u^2/2 + (b0 + b1 cos theta_n) G(u)``, ``theta_n = h n - Omega t + phi``,
coupling ``U(x) = kappa x^2 / 2`` on each bond of the ring.  Local energy (paper Sec. 2)

.. math::

    e_n = \\tfrac12 p_n^2 + V_n(u_n, t) + \\tfrac12 U(u_{n+1} - u_n) + \\tfrac12 U(u_n - u_{n-1}),

``H = sum_n e_n`` and (paper eq. ``dHdt``)

.. math::

    \\frac{dH}{dt} = \\frac{\\partial H}{\\partial t}
        = b_1 \\Omega \\sum_n \\sin\\theta_n \\, G(u_n).

Arrays ``u, p`` have sites on the last axis; ``t`` broadcasts against the leading axes.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floquet_breathers.model.params import LatticeParams

Array = NDArray[np.float64]


def site_phases(params: LatticeParams) -> Array:
    """h n + phi for n = 0..N-1."""
    return params.h * np.arange(params.N) + params.phi


def reversibility_defect(params: LatticeParams, t0: float = 0.0) -> float:
    """max_n |sin(h n + phi - Omega t0)|: zero iff the equations are even in t about t0.

    The force contains ``cos(h n - Omega t + phi)``, even about ``t0`` for every site
    iff ``sin(h n + phi - Omega t0) = 0`` for all ``n``; with no modulation any ``t0`` is
    a symmetry point.
    """
    if params.Omega == 0.0 or params.onsite_coefficients[2] == 0.0:
        return 0.0
    return float(np.max(np.abs(np.sin(site_phases(params) - params.Omega * t0))))


def modulation_phase(params: LatticeParams, t: ArrayLike) -> Array:
    """theta_n(t) = h n - Omega t + phi, shape ``t.shape + (N,)``."""
    t = np.asarray(t, dtype=float)
    return site_phases(params) - params.Omega * t[..., None]


def shape_function(params: LatticeParams, u: ArrayLike) -> Array:
    """G(u): 1/d0 - 1/sqrt(u^2 + d0^2) (cantilever) or u^2/2 (linear)."""
    u = np.asarray(u, dtype=float)
    if params.is_linear:
        return 0.5 * u * u
    return 1.0 / params.d0 - 1.0 / np.sqrt(u * u + params.d0**2)


def shape_derivative(params: LatticeParams, u: ArrayLike) -> Array:
    """g(u) = G'(u): u / (u^2 + d0^2)^(3/2) (cantilever) or u (linear)."""
    u = np.asarray(u, dtype=float)
    if params.is_linear:
        return u.copy()
    return u / (u * u + params.d0**2) ** 1.5


def shape_curvature(params: LatticeParams, u: ArrayLike) -> Array:
    """g'(u) = G''(u): (d0^2 - 2 u^2) / (u^2 + d0^2)^(5/2) (cantilever) or 1 (linear)."""
    u = np.asarray(u, dtype=float)
    if params.is_linear:
        return np.ones_like(u)
    return (params.d0**2 - 2 * u * u) / (u * u + params.d0**2) ** 2.5


def laplacian(u: ArrayLike) -> Array:
    """Discrete Laplacian u_{n+1} + u_{n-1} - 2 u_n on the periodic ring (last axis)."""
    u = np.asarray(u, dtype=float)
    return np.roll(u, -1, axis=-1) + np.roll(u, 1, axis=-1) - 2 * u


def onsite_potential(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """V_n(u_n, t) for every site."""
    a, b0, b1 = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    cos_theta = np.cos(modulation_phase(params, t))
    return 0.5 * a * u * u + (b0 + b1 * cos_theta) * shape_function(params, u)


def force(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """Right-hand side of u'' = F(u, t) (paper eqs. ``nonlinearscaled`` / ``linearscaled``)."""
    a, b0, b1 = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    cos_theta = np.cos(modulation_phase(params, t))
    return (-a * u - (b0 + b1 * cos_theta) * shape_derivative(params, u)
            + params.kappa * laplacian(u))


def force_jacobian_diagonal(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """On-site part of dF_n/du_n, i.e. -(a + (b0 + b1 cos theta_n) g'(u_n)) (coupling excluded)."""
    a, b0, b1 = params.onsite_coefficients
    cos_theta = np.cos(modulation_phase(params, t))
    return -(a + (b0 + b1 * cos_theta) * shape_curvature(params, u))


def local_energies(params: LatticeParams, u: ArrayLike, p: ArrayLike, t: ArrayLike) -> Array:
    """e_n (module docstring); the bond energy is split half and half between its sites."""
    u = np.asarray(u, dtype=float)
    p = np.asarray(p, dtype=float)
    bond = 0.5 * params.kappa * (np.roll(u, -1, axis=-1) - u) ** 2
    return 0.5 * p * p + onsite_potential(params, u, t) + 0.5 * (bond + np.roll(bond, 1, axis=-1))


def hamiltonian(params: LatticeParams, u: ArrayLike, p: ArrayLike, t: ArrayLike) -> Array:
    """H(u, p, t) = sum_n e_n."""
    return local_energies(params, u, p, t).sum(axis=-1)


def hamiltonian_time_derivative(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """dH/dt = partial H / partial t = b1 Omega sum_n sin(theta_n) G(u_n) (paper eq. ``dHdt``)."""
    _, _, b1 = params.onsite_coefficients
    sin_theta = np.sin(modulation_phase(params, t))
    return b1 * params.Omega * (sin_theta * shape_function(params, u)).sum(axis=-1)


def phonon_frequency(params: LatticeParams, q: ArrayLike) -> Array:
    """Unmodulated band omega_q = sqrt(omega0^2 + 2 kappa (1 - cos q))."""
    q = np.asarray(q, dtype=float)
    return np.sqrt(params.omega0**2 + 2 * params.kappa * (1 - np.cos(q)))
