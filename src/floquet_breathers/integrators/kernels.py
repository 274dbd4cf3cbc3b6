"""Compiled (numba) splitting kernels for the modulated lattice and its tangent map.

The on-site model is ``V_n = a u^2/2 + (b0 + b1 cos theta_n) G(u)`` with
``theta_n = alpha_n - Omega t`` and ``alpha_n = h n + phi`` (see
:mod:`floquet_breathers.model.params`); ``cos_alpha`` and ``sin_alpha`` are
precomputed once per run so a kick costs one ``cos`` / ``sin`` of ``Omega t``.

State arrays are updated in place.  ``energy`` is the extended-phase-space momentum
``E`` (``K = H + E`` is conserved); it is a length-1 array so it can be updated in place.

Tangent vectors are stored as the columns of ``du`` (N x m), ``dp`` (N x m) and, for the
extended system, ``dt_row`` (m) and ``de_row`` (m): the variations of u, p, t and E.
Each kick and drift is applied to them with its exact Jacobian, so the propagated
matrix is the Jacobian of the numerical map and symplectic to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, inline="always")
def _onsite_terms(un, linear, d0sq, inv_d0):
    """(g, G, g') at displacement ``un``: the shape function, its potential and slope."""
    if linear:
        return un, 0.5 * un * un, 1.0
    inv_r = 1.0 / math.sqrt(un * un + d0sq)
    inv_r3 = inv_r * inv_r * inv_r
    return un * inv_r3, inv_d0 - inv_r, (d0sq - 2.0 * un * un) * inv_r3 * inv_r * inv_r


@njit(cache=True, fastmath=False)
def _kick(u, p, energy, t, w, a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha):
    """p += w F(u, t); E -= w dV/dt (one kick of size w = coefficient * dt)."""
    n_sites = u.shape[0]
    c_om = math.cos(omega * t)
    s_om = math.sin(omega * t)
    d0sq = d0 * d0
    inv_d0 = 1.0 / d0
    dvdt = 0.0
    for n in range(n_sites):
        un = u[n]
        cos_th = cos_alpha[n] * c_om + sin_alpha[n] * s_om
        sin_th = sin_alpha[n] * c_om - cos_alpha[n] * s_om
        g, big_g, _ = _onsite_terms(un, linear, d0sq, inv_d0)
        left = u[n - 1] if n > 0 else u[n_sites - 1]
        right = u[n + 1] if n + 1 < n_sites else u[0]
        f = -a * un - (b0 + b1 * cos_th) * g + kappa * (left + right - 2.0 * un)
        p[n] += w * f
        dvdt += sin_th * big_g
    energy[0] -= w * b1 * omega * dvdt


@njit(cache=True)
def _drift(u, p, w):
    for n in range(u.shape[0]):
        u[n] += w * p[n]


@njit(cache=True)
def evolve(u, p, energy, t0, dt, n_steps, kick, drift, stage_time, fsal,
           a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha):
    """Advance (u, p, E) by ``n_steps`` steps of size ``dt`` from time ``t0`` (in place).

    Stage times are computed from the step index, ``t = t0 + (k + c_i) dt``, so no
    round-off accumulates in ``t``.  With ``fsal`` the last kick of a step is merged
    with the first kick of the next one.
    """
    n_stages = kick.shape[0]
    for k in range(n_steps):
        for i in range(n_stages):
            w = kick[i]
            if fsal and i == 0 and k > 0:
                w = 0.0  # already applied, merged into the last kick of the previous step
            if fsal and i == n_stages - 1 and k < n_steps - 1:
                w += kick[0]
            if w != 0.0:
                t = t0 + (k + stage_time[i]) * dt
                _kick(u, p, energy, t, w * dt, a, b0, b1, d0, kappa, omega, linear,
                      cos_alpha, sin_alpha)
            if drift[i] != 0.0:
                _drift(u, p, drift[i] * dt)


@njit(cache=True)
def evolve_sampled(u, p, energy, t0, dt, steps_per_sample, n_samples, kick, drift, stage_time,
                   fsal, a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha,
                   u_out, p_out, e_out):
    """Like :func:`evolve`, storing the state after every ``steps_per_sample`` steps.

    Row ``j`` of ``u_out``, ``p_out``, ``e_out`` holds the state at
    ``t0 + (j + 1) * steps_per_sample * dt``.  Stops early (returning the number of rows
    written) when the state stops being finite.
    """
    for j in range(n_samples):
        t_start = t0 + j * steps_per_sample * dt
        evolve(u, p, energy, t_start, dt, steps_per_sample, kick, drift, stage_time, fsal,
               a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha)
        finite = True
        for n in range(u.shape[0]):
            u_out[j, n] = u[n]
            p_out[j, n] = p[n]
            if not (math.isfinite(u[n]) and math.isfinite(p[n])):
                finite = False
        e_out[j] = energy[0]
        if not finite:
            return j + 1
    return n_samples


@njit(cache=True)
def _kick_with_tangent(u, p, energy, du, dp, dt_row, de_row, extended, t, w, a, b0, b1, d0,
                       kappa, omega, linear, cos_alpha, sin_alpha):
    """The kick of size w on (p, E) and its exact Jacobian on the tangent columns.

    A kick leaves u unchanged, so the state and the tangent update share one pass and
    one square root per site.
    """
    n_sites = u.shape[0]
    m = du.shape[1]
    c_om = math.cos(omega * t)
    s_om = math.sin(omega * t)
    d0sq = d0 * d0
    inv_d0 = 1.0 / d0
    d2v_dt2 = 0.0
    dvdt = 0.0
    for n in range(n_sites):
        un = u[n]
        cos_th = cos_alpha[n] * c_om + sin_alpha[n] * s_om
        sin_th = sin_alpha[n] * c_om - cos_alpha[n] * s_om
        g, big_g, g_prime = _onsite_terms(un, linear, d0sq, inv_d0)
        diag = -a - (b0 + b1 * cos_th) * g_prime - 2.0 * kappa
        left = n - 1 if n > 0 else n_sites - 1
        right = n + 1 if n + 1 < n_sites else 0
        p[n] += w * (-a * un - (b0 + b1 * cos_th) * g + kappa * (u[left] + u[right] - 2.0 * un))
        dvdt += sin_th * big_g
        for j in range(m):
            dp[n, j] += w * (diag * du[n, j] + kappa * (du[left, j] + du[right, j]))
        if extended:
            # dF_n/dt = -b1 Omega sin(theta_n) g(u_n) = -d2V/(du_n dt)
            mixed = b1 * omega * sin_th * g
            for j in range(m):
                dp[n, j] -= w * mixed * dt_row[j]
                de_row[j] -= w * mixed * du[n, j]
            d2v_dt2 -= b1 * omega * omega * cos_th * big_g
    if extended:
        for j in range(m):
            de_row[j] -= w * d2v_dt2 * dt_row[j]
    energy[0] -= w * b1 * omega * dvdt


@njit(cache=True)
def _drift_tangent(du, dp, w):
    n_sites, m = du.shape
    for n in range(n_sites):
        for j in range(m):
            du[n, j] += w * dp[n, j]


@njit(cache=True)
def evolve_tangent(u, p, energy, du, dp, dt_row, de_row, extended, t0, dt, n_steps, kick, drift,
                   stage_time, fsal, a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha):
    """Advance the state and its tangent columns together (in place).

    The tangent update of every kick uses the state before that kick, and that of every
    drift the momenta after the preceding kick, so the tangent is the exact derivative
    of the numerical map of :func:`evolve`.
    """
    n_stages = kick.shape[0]
    for k in range(n_steps):
        for i in range(n_stages):
            w = kick[i]
            if fsal and i == 0 and k > 0:
                w = 0.0  # already applied, merged into the last kick of the previous step
            if fsal and i == n_stages - 1 and k < n_steps - 1:
                w += kick[0]
            if w != 0.0:
                t = t0 + (k + stage_time[i]) * dt
                _kick_with_tangent(u, p, energy, du, dp, dt_row, de_row, extended, t, w * dt,
                                   a, b0, b1, d0, kappa, omega, linear, cos_alpha, sin_alpha)
            if drift[i] != 0.0:
                _drift_tangent(du, dp, drift[i] * dt)
                _drift(u, p, drift[i] * dt)


def warm_up() -> None:
    """Compile (or load from cache) every kernel on a tiny problem."""
    u = np.zeros(3)
    p = np.zeros(3)
    e = np.zeros(1)
    ca = np.ones(3)
    sa = np.zeros(3)
    k = np.array([0.5, 0.5])
    d = np.array([1.0, 0.0])
    c = np.array([0.0, 1.0])
    evolve(u, p, e, 0.0, 0.1, 1, k, d, c, True, 1.0, 1.0, 0.5, 2.0, 0.1, 0.1, False, ca, sa)
    out = np.zeros((1, 3))
    evolve_sampled(u, p, e, 0.0, 0.1, 1, 1, k, d, c, True, 1.0, 1.0, 0.5, 2.0, 0.1, 0.1, False,
                   ca, sa, out, out.copy(), np.zeros(1))
    du = np.eye(3)
    dp = np.zeros((3, 3))
    evolve_tangent(u, p, e, du, dp, np.zeros(3), np.zeros(3), True, 0.0, 0.1, 1, k, d, c, True,
                   1.0, 1.0, 0.5, 2.0, 0.1, 0.1, False, ca, sa)
