"""Baselines shared by the benchmark scripts (scipy's way of doing what we compile)."""

from __future__ import annotations

import numpy as np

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
