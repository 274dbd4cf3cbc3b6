"""Parametric tongues of the damped modulated linear lattice and their damping thresholds.

The zero state of ``u'' + gamma u' = -(omega0^2 + delta cos(Omega t + phi)) u
+ kappa Lap u`` (a modulation uniform in space, ``h = 0``) is a set of independent damped
Hill equations, one per normal mode ``k`` of the chain,

.. math::

    \\ddot u + \\gamma \\dot u + (\\bar\\omega_k^2 + \\delta_k \\cos\\Omega t)\\, u = 0,
    \\qquad \\bar\\omega_k^2 = \\omega_0^2 + 2\\kappa(1 - \\cos q_k),
    \\qquad \\delta_k = \\delta + 2\\kappa\\epsilon(1 - \\cos q_k)

(``epsilon`` the stiffness modulation of the bonds; ``q_k = 2 pi k / N`` on a ring,
``pi k / N`` with free ends, ``pi k / (N + 1)`` with fixed ends).  Its multipliers over
``T = 2 pi / Omega`` satisfy ``lambda_1 lambda_2 = exp(-gamma T)`` (Liouville); they are
a conjugate pair on the circle of radius ``exp(-gamma T/2)`` or a real pair of one sign.
A tongue of order ``n`` (near ``Omega = 2 bar w_k / n``) opens when a real multiplier
reaches ``(-1)^n``, i.e. when a solution ``u = sum_j A_j exp(-i j Omega t)`` with
``j in Z + n/2`` exists (periodic for even ``n``, antiperiodic for odd ``n``):

.. math::

    (\\bar\\omega_k^2 - j^2\\Omega^2 - i\\gamma j\\Omega) A_j
        + \\tfrac{\\delta_k}{2}(A_{j-1} + A_{j+1}) = 0 .

For given ``Omega`` this is a generalized eigenvalue problem for the depth; its smallest
real positive eigenvalue is the threshold ``delta_k(Omega)`` of that mode, and the zero
state is unstable at ``(Omega, delta)`` when ``delta`` exceeds
``delta_c(Omega) = min_k [delta_k(Omega) - 2 kappa epsilon (1 - cos q_k)]``.  The
eigenvalues are real or come in conjugate pairs (the map ``j -> -j`` conjugates the
diagonal and leaves the coupling alone), so a threshold is real to round-off.  This is
the same problem as the growth rates ``|Im w| - gamma/2`` of
:func:`floquet_breathers.spectral.hill.floquet_bloch_bands` (there through
``u = exp(-gamma t/2) v``), solved for the depth at which the rate is zero.

The damping threshold of tongue ``n`` is the minimum of ``delta_c`` over its window of
``Omega``.  To leading order in ``gamma`` the first tongue's is
``delta_c = 2 gamma bar w`` at ``Omega = 2 bar w`` (for the Mathieu form
``x'' + g x' + (a - 2 q cos 2t) x = 0``: ``q_c = g sqrt(a)``, relative correction
``O(g)``); tongue ``n`` has ``delta_c ~ gamma^(1/n)`` (its undamped growth rate is of
order ``delta^n``).

Only ``h = 0`` (mod ``2 pi``) and one damping at every site decouple like this; for a
travelling modulation use the growth rates of ``floquet_bloch_bands(..., damping=gamma)``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import minimize_scalar

from floquet_breathers._repr import Displayed, number
from floquet_breathers.model.params import LatticeParams, ParameterError, require_params
from floquet_breathers.spectral._checks import real_number, wavenumbers

#: Default truncation ``|j| <= K`` of the harmonic balance (doubled once to check it).
DEFAULT_HARMONICS = 16
#: Relative size of Im above which a depth eigenvalue is not real (no threshold there).
REAL_TOL = 1e-7
#: Relative change of a threshold under doubling K above which it is "not converged".
CONVERGENCE_TOL = 1e-9


@dataclass(frozen=True, repr=False)
class DampedTongues(Displayed):
    """Tongue boundaries ``delta_c(Omega)`` of the damped zero state (module docstring).

    Attributes
    ----------
    gamma : float
        Damping.
    orders : (n_orders,) int array
        Tongue orders ``n`` (tongue ``n`` near ``Omega = 2 bar w / n``).
    Omega : (n_orders, n_omega) array
        Modulation frequencies of each tongue's window.
    depth : (n_orders, n_omega) array
        Threshold depth ``delta_c(Omega)``: the zero state is unstable for
        ``delta_c < delta <= depth_max``; NaN where no threshold is below ``depth_max``.
    thresholds : (n_orders,) array
        Damping threshold of each tongue (minimum of ``delta_c``; NaN if none).
    threshold_Omega : (n_orders,) array
        Where it is reached.
    depth_max : float
        Largest depth searched.
    status : str
        ``"ok"`` or what is doubtful and what to try.
    """

    gamma: float
    orders: np.ndarray
    Omega: np.ndarray
    depth: np.ndarray
    thresholds: np.ndarray
    threshold_Omega: np.ndarray
    depth_max: float
    status: str = "ok"

    def _display(self) -> tuple[list[tuple[str, Any]], list[tuple[str, Any]]]:
        fields: list[tuple[str, Any]] = [("gamma", number(self.gamma)),
                                         ("orders", [int(n) for n in self.orders]),
                                         ("status", repr(self.status))]
        rows = [(f"tongue {int(n)}", f"delta_c = {number(d)} at Omega = {number(w)}")
                for n, d, w in zip(self.orders, self.thresholds, self.threshold_Omega,
                                   strict=True)]
        return fields, rows

    def _row(self, order: int) -> int:
        hits = np.flatnonzero(self.orders == int(order))
        if hits.size == 0:
            raise ParameterError(f"tongue order {order} was not computed; computed: "
                                 f"{[int(n) for n in self.orders]}")
        return int(hits[0])

    def tongue(self, order: int) -> tuple[np.ndarray, np.ndarray]:
        """``(Omega, delta_c)`` of tongue ``order``: its lower boundary in the plane."""
        row = self._row(order)
        return self.Omega[row], self.depth[row]

    def unstable_intervals(self, depth: float, order: int | None = None
                           ) -> list[tuple[float, float]]:
        """Intervals of ``Omega`` where the zero state is unstable at modulation depth
        ``depth`` (``delta_c(Omega) < depth``), ends linearly interpolated on the grid;
        one tongue or all of them (sorted)."""
        depth = real_number("depth", depth)
        rows = range(self.orders.size) if order is None else [self._row(order)]
        out: list[tuple[float, float]] = []
        for row in rows:
            om, dc = self.Omega[row], self.depth[row]
            inside = np.nan_to_num(dc, nan=np.inf) < depth
            edges = np.flatnonzero(np.diff(inside.astype(int)))
            starts = ([0] if inside[0] else []) + [int(i) + 1 for i in edges
                                                    if not inside[i]]
            for start in starts:
                stop = start
                while stop + 1 < om.size and inside[stop + 1]:
                    stop += 1
                lo = om[start] if start == 0 else _cross(om, dc, start - 1, depth)
                hi = om[stop] if stop == om.size - 1 else _cross(om, dc, stop, depth)
                out.append((float(lo), float(hi)))
        return sorted(out)


def _cross(om: np.ndarray, dc: np.ndarray, i: int, depth: float) -> float:
    """Where the segment ``i .. i+1`` of ``delta_c`` crosses ``depth`` (NaN ends: midpoint)."""
    a, b = dc[i], dc[i + 1]
    if not (np.isfinite(a) and np.isfinite(b)) or a == b:
        return 0.5 * (om[i] + om[i + 1])
    s = (depth - a) / (b - a)
    return om[i] + min(max(s, 0.0), 1.0) * (om[i + 1] - om[i])


def mode_wavenumbers(params: LatticeParams) -> np.ndarray:
    """Wave numbers ``q_k`` of the chain's normal modes for its ends (module docstring)."""
    N = params.N
    if params.boundary == "periodic":
        return 2 * math.pi * np.arange(N) / N
    if params.boundary == "free":
        return math.pi * np.arange(N) / N
    return math.pi * np.arange(1, N + 1) / (N + 1)


def mode_thresholds(Omega: np.ndarray, wbar: np.ndarray, gamma: float, order: int,
                    n_harmonics: int = DEFAULT_HARMONICS) -> np.ndarray:
    """``(n_omega, n_modes)`` smallest real positive depth ``delta_k(Omega)`` at which mode
    ``k`` (frequency ``wbar[k]``) is neutral in a tongue of the parity of ``order``
    (module docstring); NaN where the depth problem has no real eigenvalue.

    Solves ``S A = mu Dg A`` with ``Dg = diag(wbar^2 - j^2 Omega^2 - i gamma j Omega)`` and
    ``S`` the coupling ``1/2`` between neighbours ``j, j +- 1``: ``delta = 1 / |mu|``
    (the depth's sign is a shift of time by ``T/2``).
    """
    half = 0.5 * (order % 2)
    j = np.arange(-n_harmonics, n_harmonics + 1) + half
    if half:
        j = j[:-1]
    size = j.size
    om = np.asarray(Omega, float)[:, None, None]
    diag = wbar[None, :, None] ** 2 - (j * om) ** 2 - 1j * gamma * j * om
    diag = np.where(diag == 0, 1e-300, diag)  # exact resonance of the undamped problem
    coupling = 0.5 * (np.eye(size, k=1) + np.eye(size, k=-1))
    mu = np.linalg.eigvals(coupling[None, None] / diag[..., None])
    real = (np.abs(mu.imag) <= REAL_TOL * np.abs(mu)) & (np.abs(mu) > 0)
    depth = np.where(real, 1.0 / np.where(real, np.abs(mu), 1.0), np.inf)
    out = depth.min(axis=-1)
    return np.where(np.isfinite(out), out, np.nan)


def _windows(order: int, w_lo: float, w_hi: float, depth_max: float) -> tuple[float, float]:
    """``Omega`` window of tongue ``order``: its first-order centre band
    ``[2 w_lo / n, 2 w_hi / n]`` widened by ``depth_max / w_lo`` (twice the first tongue's
    half-width ``delta / (2 w)``), kept between the centres of the neighbouring tongues."""
    pad = depth_max / w_lo
    lo = max(2 * w_lo / order - pad, 2 * w_lo / (order + 0.5))
    hi = min(2 * w_hi / order + pad, 2 * w_hi / (order - 0.5))
    return lo, hi


def damped_tongues(params: LatticeParams, orders: Iterable[int] = (1, 2, 3),
                   gamma: float | None = None, q: Any = None, depth_max: float | None = None,
                   n_omega: int = 401, n_harmonics: int = DEFAULT_HARMONICS) -> DampedTongues:
    """Tongue boundaries ``delta_c(Omega)`` and damping thresholds of the zero state.

    Parameters
    ----------
    params : LatticeParams
        The lattice: its linear frequency ``omega_lin``, ``kappa``, ``coupling_epsilon``,
        ends, ``N`` and (unless ``gamma`` is given) its damping, which must be the same
        at every site.  ``h`` must be 0 (mod ``2 pi``); ``Omega`` and the depth are the
        axes of the result, so theirs are not used.
    orders : iterable of int
        Tongue orders ``n >= 1``.
    gamma : float, optional
        Damping ``0 <= gamma < 2 omega_lin`` (default: the lattice's).
    q : array_like, optional
        Mode wave numbers (default :func:`mode_wavenumbers`: the lattice's normal modes).
    depth_max : float, optional
        Largest depth searched, ``< omega_lin^2`` (default
        ``min(0.99 omega_lin^2, max(2 delta, 8 gamma omega_lin, 0.05 omega_lin^2))`` with
        ``delta`` the lattice's depth).
    n_omega : int
        Grid points per tongue window.
    n_harmonics : int
        Truncation ``K`` (``|j| <= K``); the thresholds are recomputed with ``2 K`` and a
        change above ``1e-9`` is reported in ``status``.

    Returns
    -------
    DampedTongues
    """
    params = require_params(params)
    w0 = params.linear_frequency
    if gamma is None:
        gammas = params.gamma
        if np.ptp(gammas) > 0:
            raise ParameterError("damped_tongues needs one damping at every site (a per-site "
                                 "damping does not decouple the modes); pass gamma=")
        gamma = float(gammas[0])
    gamma = real_number("gamma", gamma)
    if not 0 <= gamma < 2 * w0:
        raise ParameterError(f"gamma must be in [0, 2 omega_lin) = [0, {2 * w0:g}) "
                             f"(underdamped modes), got {gamma}")
    if abs(math.remainder(params.h, 2 * math.pi)) > 1e-12:
        raise ParameterError(
            f"h = {params.h:g}: the tongues decouple mode by mode only for a modulation "
            "uniform in space (h = 0); for a travelling modulation use the growth rates of "
            "floquet_bloch_bands(..., damping=gamma) at the (Omega, delta) of interest")
    order_list = sorted({int(n) for n in orders})
    if not order_list or order_list[0] < 1:
        raise ParameterError(f"orders must be integers >= 1, got {list(orders)!r}")
    if isinstance(n_omega, bool) or int(n_omega) < 3:
        raise ParameterError(f"n_omega must be an integer >= 3, got {n_omega!r}")
    qk = mode_wavenumbers(params) if q is None else wavenumbers(q, one_dimensional=True)
    lap = 2 * (1 - np.cos(qk))
    extra = params.kappa * params.coupling_epsilon * lap  # bond part of delta_k
    modes = np.unique(np.round(np.stack([params.kappa * lap, extra], 1), 15), axis=0)
    wbar = np.sqrt(w0**2 + modes[:, 0])
    extra = modes[:, 1]
    if depth_max is None:
        depth_max = min(0.99 * w0**2, max(2 * params.modulation_depth, 8 * gamma * w0,
                                          0.05 * w0**2))
    depth_max = real_number("depth_max", depth_max)
    if not 0 < depth_max < w0**2:
        raise ParameterError(f"depth_max must be in (0, omega_lin^2) = (0, {w0**2:g}), got "
                             f"{depth_max}")

    def curve(om: np.ndarray, order: int, harmonics: int) -> np.ndarray:
        """``delta_c(Omega)``, inf where no mode has a threshold."""
        depth = mode_thresholds(om, wbar, gamma, order, harmonics) - extra
        return np.maximum(np.where(np.isnan(depth), np.inf, depth).min(axis=1), 0.0)

    omega_rows, depth_rows, thr, thr_om, problems = [], [], [], [], []
    for n in order_list:
        lo, hi = _windows(n, float(wbar.min()), float(wbar.max()), depth_max)
        om = np.linspace(lo, hi, int(n_omega))
        dc = curve(om, n, n_harmonics)
        dc = np.where(dc <= depth_max, dc, np.nan)
        best = (math.nan, math.nan)
        if np.any(np.isfinite(dc)):
            i = int(np.nanargmin(dc))
            a, b = om[max(i - 1, 0)], om[min(i + 1, om.size - 1)]

            def at(x: float, n: int = n) -> float:
                return float(curve(np.array([x]), n, n_harmonics)[0])

            res = minimize_scalar(at, bounds=(a, b), method="bounded",
                                  options=dict(xatol=1e-12 * max(1.0, b)))
            best = (float(res.fun), float(res.x)) if res.fun < dc[i] else (dc[i], om[i])
            check = float(curve(np.array([best[1]]), n, 2 * n_harmonics)[0])
            if abs(check - best[0]) > CONVERGENCE_TOL * max(best[0], 1e-300):
                problems.append(f"tongue {n}: threshold changes by "
                                f"{abs(check - best[0]):.1e} when the truncation doubles; "
                                "pass a larger n_harmonics")
        omega_rows.append(om)
        depth_rows.append(dc)
        thr.append(best[0])
        thr_om.append(best[1])
    return DampedTongues(gamma=gamma, orders=np.array(order_list), Omega=np.array(omega_rows),
                         depth=np.array(depth_rows), thresholds=np.array(thr),
                         threshold_Omega=np.array(thr_om), depth_max=depth_max,
                         status="; ".join(problems) or "ok")
