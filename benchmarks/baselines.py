"""Baselines shared by the benchmark scripts (scipy's way of doing what we compile)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from floquet_breathers.model import LatticeParams, force
from floquet_breathers.model.energy import force_jacobian_diagonal


def variational_rhs(params: LatticeParams, columns: int):
    """x' = f(x, t) and X' = Df(x, t) X for ``columns`` tangent columns (flattened).

    State layout: ``(u, p, du (N x columns), dp (N x columns))``, for ``solve_ivp``.
    """
    n, kappa = params.N, params.kappa

    def rhs(t, y):
        u, p = y[:n], y[n:2 * n]
        du = y[2 * n:2 * n + n * columns].reshape(n, columns)
        dp = y[2 * n + n * columns:].reshape(n, columns)
        diag = force_jacobian_diagonal(params, u, t) - 2 * kappa
        ddp = diag[:, None] * du + kappa * (np.roll(du, 1, axis=0) + np.roll(du, -1, axis=0))
        return np.concatenate([p, force(params, u, t), dp.ravel(), ddp.ravel()])

    return rhs


def dop853_flow(params: LatticeParams, u0: np.ndarray, p0: np.ndarray, t_end: float,
                tangent: np.ndarray, rtol: float = 1e-12
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(u, p, tangent_end)`` at ``t_end`` from ``t = 0`` by ``solve_ivp(DOP853)`` on the
    variational system (:func:`variational_rhs`), ``atol = rtol``."""
    from scipy.integrate import solve_ivp

    n = params.N
    columns = tangent.shape[1]
    y0 = np.concatenate([u0, p0, tangent[:n].ravel(), tangent[n:].ravel()])
    sol = solve_ivp(variational_rhs(params, columns), (0.0, t_end), y0, method="DOP853",
                    rtol=rtol, atol=rtol)
    y = sol.y[:, -1]
    mat = np.vstack([y[2 * n:2 * n + n * columns].reshape(n, columns),
                     y[2 * n + n * columns:].reshape(n, columns)])
    return y[:n], y[n:2 * n], mat


def shift_rows(y: np.ndarray, step: int) -> np.ndarray:
    """``(S_s y)_n = y_{n+s}`` on the u and p halves of the rows."""
    half = y.shape[0] // 2
    return np.concatenate([np.roll(y[:half], -step, axis=0), np.roll(y[half:], -step, axis=0)])


def shifted_newton_dop853(params: LatticeParams, x0: np.ndarray, t_f: float, step: int,
                          tol: float = 1e-11, max_iter: int = 20, rcond: float = 1e-10
                          ) -> tuple[np.ndarray, float, int, np.ndarray]:
    """The traveling-breather Newton of the package with DOP853 variational equations.

    Residual ``R = S_s Phi_{T_F}(x) - x``, Jacobian ``S_s M - I`` (``M`` from the 2N
    variational columns), pseudo-inverse steps (singular values below ``rcond sigma_max``
    dropped, as :func:`floquet_breathers.orbits.newton_solve`).  Stationary breathers are
    ``step = 0``.  Returns ``(x, max |R|, iterations, multipliers of S_s M at x)``.
    """
    n = params.N
    x = np.array(x0, dtype=float)
    residual = np.inf
    iterations = 0
    operator = np.eye(2 * n)
    for iterations in range(max_iter + 1):
        u, p, mat = dop853_flow(params, x[:n], x[n:], t_f, np.eye(2 * n))
        r = shift_rows(np.concatenate([u, p]), step) - x
        operator = shift_rows(mat, step)
        residual = float(np.max(np.abs(r)))
        if residual < tol or iterations == max_iter:
            break
        dx, *_ = np.linalg.lstsq(operator - np.eye(2 * n), -r, rcond=rcond)
        x = x + dx
    return x, residual, iterations, np.linalg.eigvals(operator)


# -- the cantilever-only kernel of version 0.1 (before any Klein-Gordon lattice) ----------
# Kept here, unchanged in its arithmetic, as the baseline of "the cantilever path stays as
# fast as before the model became general" (bench_integrators).
@njit(cache=True)
def _v01_kick(u, p, energy, t, w, a, b0, b1, d0, kappa, omega, cos_alpha, sin_alpha):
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
        inv_r = 1.0 / math.sqrt(un * un + d0sq)
        g = un * inv_r * inv_r * inv_r
        big_g = inv_d0 - inv_r
        left = u[n - 1] if n > 0 else u[n_sites - 1]
        right = u[n + 1] if n + 1 < n_sites else u[0]
        p[n] += w * (-a * un - (b0 + b1 * cos_th) * g + kappa * (left + right - 2.0 * un))
        dvdt += sin_th * big_g
    energy[0] -= w * b1 * omega * dvdt


@njit(cache=True)
def v01_cantilever_evolve(u, p, energy, t0, dt, n_steps, kick, drift, stage_time, fsal, a, b0,
                          b1, d0, kappa, omega, cos_alpha, sin_alpha):
    """The 0.1 kernel's step loop (any splitting scheme, FSAL merge) for the cantilever."""
    n_stages = kick.shape[0]
    for k in range(n_steps):
        for i in range(n_stages):
            w = kick[i]
            if fsal and i == 0 and k > 0:
                w = 0.0
            if fsal and i == n_stages - 1 and k < n_steps - 1:
                w += kick[0]
            if w != 0.0:
                t = t0 + (k + stage_time[i]) * dt
                _v01_kick(u, p, energy, t, w * dt, a, b0, b1, d0, kappa, omega, cos_alpha,
                          sin_alpha)
            if drift[i] != 0.0:
                for n in range(u.shape[0]):
                    u[n] += drift[i] * dt * p[n]
def thread_scaling(run, repeat: int = 5, counts=(1, 2)) -> dict:
    """Best-of-``repeat`` (and median) wall time of ``run(threads)`` for each thread count
    (interleaved, so load from other processes hits both alike), the speedups against one
    thread, the spread of the repeats (max/min) and the load average before: on a shared
    machine a busy core caps what a second thread can give."""
    import os
    import time as _time

    load = os.getloadavg()[0]
    times: dict[int, list[float]] = {k: [] for k in counts}
    for k in counts:
        run(k)  # compile / warm up
    for _ in range(repeat):
        for k in counts:
            start = _time.perf_counter()
            run(k)
            times[k].append(_time.perf_counter() - start)
    best = {k: min(v) for k, v in times.items()}
    return {"seconds": {str(k): best[k] for k in counts},
            "median": {str(k): sorted(v)[len(v) // 2] for k, v in times.items()},
            "spread": {str(k): max(v) / min(v) for k, v in times.items()},
            "speedup": {str(k): best[counts[0]] / best[k] for k in counts},
            "load_average_before": load, "repeats": repeat}
