"""Forces, potentials, local energies and the Hamiltonian (vectorized numpy).

Notation of :mod:`floquet_breathers.model.params`:
``V_n(u, t) = (a + c cos theta_n) u^2/2 + (b0 + b1 cos theta_n) G(u)``,
``theta_n = h n - Omega t + phi``; bond ``b`` joins sites ``b`` and ``b + 1`` with stretch
``r_b = u_{b+1} - u_b`` and energy ``W_b = kappa_b r^2/2 + alpha r^3/3 + beta r^4/4``,
``kappa_b = kappa (1 + epsilon cos theta_{b+1/2})``.  The bonds are ``b = 0..N-1`` on a
ring (``u_N = u_0``), ``0..N-2`` with free ends, and ``-1..N-1`` with fixed ends
(``u_{-1} = u_N = 0``).  Local energy (paper Sec. 2)

.. math::

    e_n = \\tfrac12 p_n^2 + V_n(u_n, t) + \\tfrac12 W_{n-1} + \\tfrac12 W_n ,

the energy of a bond split half and half between its sites (a bond to a clamped end
belongs wholly to its one site), ``H = sum_n e_n`` and (paper eq. ``dHdt``)

.. math::

    \\frac{dH}{dt} = \\frac{\\partial H}{\\partial t}
        = \\Omega \\Big[\\sum_n \\sin\\theta_n \\big(\\tfrac12 c u_n^2 + b_1 G(u_n)\\big)
        + \\sum_b \\kappa \\epsilon \\sin\\theta_{b+1/2} \\tfrac12 r_b^2\\Big].

With an additive drive ``D_n(t) = A_n cos(omega_d t + psi_n)`` the lattice is the
Hamiltonian one with the drive's potential ``-D_n(t) u_n`` in ``e_n`` (so ``F`` includes
``D`` and ``dH/dt`` its ``-dD_n/dt u_n``); damping adds ``-gamma_n p_n`` to the
acceleration (:func:`acceleration`) and takes the power ``sum_n gamma_n p_n^2``
(:func:`dissipated_power`), so that ``H(t) - H(0) = int (dH/dt - sum_n gamma_n p_n^2) dt``.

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


def bond_indices(params: LatticeParams) -> Array:
    """Indices b of the bonds (module docstring): N on a ring, N - 1 free, N + 1 fixed."""
    n = params.N
    if params.boundary == "periodic":
        return np.arange(n)
    if params.boundary == "free":
        return np.arange(n - 1)
    return np.arange(-1, n)


def bond_phases(params: LatticeParams) -> Array:
    """h (b + 1/2) + phi for every bond b (the bond's midpoint)."""
    return params.h * (bond_indices(params) + 0.5) + params.phi


def reversibility_defect(params: LatticeParams, t0: float = 0.0) -> float:
    """max |sin(theta(t0))| over the modulated terms: zero iff the equations are even in t
    about t0.

    The forces contain ``cos(h x - Omega t + phi)`` at the sites (on-site modulation) and
    at the bond midpoints (stiffness modulation); they are even about ``t0`` iff
    ``sin(h x + phi - Omega t0) = 0`` at every such point.  With no modulation any ``t0``
    is a symmetry point.
    """
    if params.Omega == 0.0:
        return 0.0
    phases = []
    if params.onsite_modulated:
        phases.append(site_phases(params))
    if params.coupling_epsilon != 0.0 and params.kappa != 0.0:
        phases.append(bond_phases(params))
    if not phases:
        return 0.0
    return float(np.max(np.abs(np.sin(np.concatenate(phases) - params.Omega * t0))))


def modulation_phase(params: LatticeParams, t: ArrayLike) -> Array:
    """theta_n(t) = h n - Omega t + phi, shape ``t.shape + (N,)``."""
    t = np.asarray(t, dtype=float)
    return site_phases(params) - params.Omega * t[..., None]


def _bond_modulation_phase(params: LatticeParams, t: ArrayLike) -> Array:
    t = np.asarray(t, dtype=float)
    return bond_phases(params) - params.Omega * t[..., None]


def shape_function(params: LatticeParams, u: ArrayLike) -> Array:
    """G(u) of the lattice's on-site potential (cantilever: 1/d0 - 1/sqrt(u^2 + d0^2))."""
    return params.onsite.value(u)


def shape_derivative(params: LatticeParams, u: ArrayLike) -> Array:
    """g(u) = G'(u) (cantilever: u / (u^2 + d0^2)^(3/2))."""
    return params.onsite.slope(u)


def shape_curvature(params: LatticeParams, u: ArrayLike) -> Array:
    """g'(u) = G''(u) (cantilever: (d0^2 - 2 u^2) / (u^2 + d0^2)^(5/2))."""
    return params.onsite.curvature(u)


def static_potential(params: LatticeParams, u: ArrayLike) -> Array:
    """``a u^2/2 + b0 G(u)``: the on-site potential with the modulation averaged out."""
    a, _, b0, _ = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    return 0.5 * a * u * u + b0 * shape_function(params, u)


def bond_stretches(params: LatticeParams, u: ArrayLike) -> Array:
    """``r_b = u_{b+1} - u_b`` for every bond (last axis; clamped ends count as 0)."""
    u = np.asarray(u, dtype=float)
    if params.boundary == "periodic":
        return np.roll(u, -1, axis=-1) - u
    if params.boundary == "free":
        return np.diff(u, axis=-1)
    wall = np.zeros(u.shape[:-1] + (1,))
    return np.diff(np.concatenate([wall, u, wall], axis=-1), axis=-1)


def _bond_stiffness(params: LatticeParams, t: ArrayLike, shape: tuple[int, ...]) -> Array:
    """kappa_b(t), broadcast to ``shape`` (leading axes of t, then bonds)."""
    if params.coupling_epsilon == 0.0:
        return np.broadcast_to(params.kappa, shape)
    cos_b = np.cos(_bond_modulation_phase(params, t))
    return np.broadcast_to(params.kappa * (1.0 + params.coupling_epsilon * cos_b), shape)


def bond_energies(params: LatticeParams, u: ArrayLike, t: ArrayLike = 0.0) -> Array:
    """``W_b(r_b, t)`` for every bond."""
    r = bond_stretches(params, u)
    k = _bond_stiffness(params, t, r.shape)
    return r * r * (0.5 * k + r * (params.coupling_alpha / 3.0 + params.coupling_beta * r / 4.0))


def _bond_forces(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """``W_b'(r_b)`` for every bond."""
    r = bond_stretches(params, u)
    k = _bond_stiffness(params, t, r.shape)
    return r * (k + r * (params.coupling_alpha + params.coupling_beta * r))


def bond_curvatures(params: LatticeParams, u: ArrayLike, t: ArrayLike = 0.0) -> Array:
    """``W_b''(r_b) = kappa_b + 2 alpha r_b + 3 beta r_b^2`` for every bond: the coupling of
    the two sites of bond ``b`` in the linearized equations (``dF_n/du_{n+1}`` for the
    bond right of ``n``)."""
    r = bond_stretches(params, u)
    k = _bond_stiffness(params, t, r.shape)
    return k + r * (2.0 * params.coupling_alpha + 3.0 * params.coupling_beta * r)


def bond_sites(params: LatticeParams) -> tuple[Array, Array]:
    """``(left, right)`` site of every bond of :func:`bond_indices` (``-1`` and ``N`` for
    the walls of clamped ends)."""
    b = bond_indices(params)
    return b, np.where(b + 1 < params.N, b + 1, (b + 1) % params.N if params.is_periodic
                       else params.N)


def _to_sites(params: LatticeParams, bonds: Array, left_sign: float, right_sign: float
              ) -> Array:
    """``right_sign * X_{right bond of n} + left_sign * X_{left bond of n}`` per site."""
    n = params.N
    lead = bonds.shape[:-1]
    right = np.zeros(lead + (n,))
    left = np.zeros(lead + (n,))
    if params.boundary == "periodic":
        right = bonds
        left = np.roll(bonds, 1, axis=-1)
    elif params.boundary == "free":
        right[..., :-1] = bonds
        left[..., 1:] = bonds
    else:  # bonds -1..N-1: site n has left bond n-1 (index n) and right bond n (index n+1)
        left = bonds[..., :-1]
        right = bonds[..., 1:]
    return right_sign * right + left_sign * left


def coupling_force(params: LatticeParams, u: ArrayLike, t: ArrayLike = 0.0) -> Array:
    """``-dW/du_n = W'(r_n) - W'(r_{n-1})`` (the discrete Laplacian for harmonic bonds)."""
    return _to_sites(params, _bond_forces(params, u, t), -1.0, 1.0)


def onsite_potential(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """V_n(u_n, t) for every site."""
    a, c, b0, b1 = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    cos_theta = np.cos(modulation_phase(params, t))
    return 0.5 * (a + c * cos_theta) * u * u + (b0 + b1 * cos_theta) * shape_function(params, u)


def onsite_force(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """``-dV_n/du_n``."""
    a, c, b0, b1 = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    cos_theta = np.cos(modulation_phase(params, t))
    return -(a + c * cos_theta) * u - (b0 + b1 * cos_theta) * shape_derivative(params, u)


def force(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """``F(u, t) = -dH/du``: on-site plus bond forces, plus the drive ``D_n(t)`` of a driven
    lattice (module docstring)."""
    total = onsite_force(params, u, t) + coupling_force(params, u, t)
    if params.is_driven:
        total = total + params.drive_force(t)
    return total


def acceleration(params: LatticeParams, u: ArrayLike, p: ArrayLike, t: ArrayLike) -> Array:
    """Right-hand side of ``u'' = F(u, t) - gamma_n u'`` (``p = u'``)."""
    out = force(params, u, t)
    if params.is_damped:
        out = out - params.gamma * np.asarray(p, dtype=float)
    return out


def drive_potential(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """``-D_n(t) u_n = -A_n cos(omega_d t + psi_n) u_n`` of every site."""
    return -params.drive_force(t) * np.asarray(u, dtype=float)


def dissipated_power(params: LatticeParams, p: ArrayLike) -> Array:
    """``sum_n gamma_n p_n^2``, the power the damping takes from the lattice."""
    p = np.asarray(p, dtype=float)
    return (params.gamma * p * p).sum(axis=-1)


def force_jacobian_diagonal(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """On-site part of dF_n/du_n, ``-(a + c cos theta_n) - (b0 + b1 cos theta_n) G''(u_n)``
    (bond terms excluded)."""
    a, c, b0, b1 = params.onsite_coefficients
    cos_theta = np.cos(modulation_phase(params, t))
    return -(a + c * cos_theta) - (b0 + b1 * cos_theta) * shape_curvature(params, u)


def local_energies(params: LatticeParams, u: ArrayLike, p: ArrayLike, t: ArrayLike) -> Array:
    """e_n (module docstring)."""
    u = np.asarray(u, dtype=float)
    p = np.asarray(p, dtype=float)
    bonds = bond_energies(params, u, t)
    share = _to_sites(params, bonds, 0.5, 0.5)
    if params.boundary == "fixed":  # a clamped end's bond belongs to its one site
        share[..., 0] += 0.5 * bonds[..., 0]
        share[..., -1] += 0.5 * bonds[..., -1]
    energies = 0.5 * p * p + onsite_potential(params, u, t) + share
    if params.is_driven:
        energies = energies + drive_potential(params, u, t)
    return energies


def hamiltonian(params: LatticeParams, u: ArrayLike, p: ArrayLike, t: ArrayLike) -> Array:
    """H(u, p, t) = sum_n e_n."""
    return local_energies(params, u, p, t).sum(axis=-1)


def hamiltonian_time_derivative(params: LatticeParams, u: ArrayLike, t: ArrayLike) -> Array:
    """dH/dt = partial H / partial t (paper eq. ``dHdt``, module docstring; with a drive
    its ``-u_n dD_n/dt``)."""
    if params.is_driven:
        u = np.asarray(u, dtype=float)
        theta, omega_d = params.drive_phase_at(t)  # omega_d t, or a chirp's phase
        drive_rate = (omega_d[..., None] * params.drive_amplitudes * u * np.sin(
            theta[..., None] + params.drive_site_phases)).sum(axis=-1)
        undriven = params.with_(drive_amplitude=0.0, drive_chirp=None)
        return hamiltonian_time_derivative(undriven, u, t) + drive_rate
    _, c, _, b1 = params.onsite_coefficients
    u = np.asarray(u, dtype=float)
    sin_theta = np.sin(modulation_phase(params, t))
    onsite = (sin_theta * (0.5 * c * u * u + b1 * shape_function(params, u))).sum(axis=-1)
    if params.coupling_epsilon == 0.0 or params.kappa == 0.0:
        return params.Omega * onsite
    r = bond_stretches(params, u)
    sin_b = np.sin(_bond_modulation_phase(params, t))
    bonds = (params.kappa * params.coupling_epsilon * sin_b * 0.5 * r * r).sum(axis=-1)
    return params.Omega * (onsite + bonds)


def phonon_frequency(params: LatticeParams, q: ArrayLike) -> Array:
    """Unmodulated bulk band omega_q = sqrt(omega_lin^2 + 2 kappa (1 - cos q))."""
    q = np.asarray(q, dtype=float)
    return np.sqrt(params.linear_frequency**2 + 2 * params.kappa * (1 - np.cos(q)))
