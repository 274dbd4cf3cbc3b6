"""Resonant lines of an exact traveling breather and where they cross the phonon bands.

An exact traveling breather ``u(n + s, t + T_F) = u(n, t)`` is a sum of resonant
harmonics (paper Sec. 4.A)

.. math::

    e^{i q (n - V_b t)} e^{-i m \\omega_F t} = e^{i (q n - \\omega t)}, \\qquad
    \\omega = q V_b + m \\omega_F ,

so its space-time spectrum lies on the straight *resonant lines* of slope ``V_b`` and
intercept ``m omega_F``.  In the XTDFT convention of :mod:`.xtdft` a wave
``exp(i[q n - w t])`` (with its conjugate) shows at ``(+q, +w)``; the breather's own
harmonic ``A(n - V_b t) cos(omega_i t)`` then sits near ``q = 0`` on the line
``m = m_b`` (``omega_i = m_b omega_F``), the *breather line*.  Since ``q`` is defined
modulo ``2 pi``, the line ``m`` at ``q + 2 pi`` is the line ``m + s`` at ``q``: every line
``m_b + j s`` is the breather line continued ``j`` Brillouin zones away (for ``s = 1``
every line is).

Where a resonant line crosses a phonon band ``w = omega_q`` (or a modulation replica
``-m' Omega + omega_{q + m' h}``), the crossing phonon is excited: the breather carries a
*wing* (paper Sec. 4.A).  :func:`line_band_crossings` lists the crossings on the unfolded
``q`` axis; on a ring of N sites the wing can only sit on a grid wave number
``2 pi k / N``, with an amplitude set by the detuning of the grid point from the line
(:func:`grid_detunings`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import brentq

from floquet_breathers.orbits.moving import WING_DISTANCE, energy_centre, ring_distance
from floquet_breathers.spectral.bands import first_order_bands
from floquet_breathers.spectral.xtdft import BandAgreement, DispersionMap, band_agreement


def resonant_lines(q: ArrayLike, V_b: float, omega_F: float,  # noqa: N803 - physics names
                   orders: Iterable[int]) -> dict[int, np.ndarray]:
    """``m -> w_m(q) = q V_b + m omega_F`` (arrays shaped like ``q``)."""
    q = np.asarray(q, dtype=float)
    return {int(m): q * V_b + m * omega_F for m in orders}


def line_orders(V_b: float, omega_F: float, w_range: tuple[float, float],  # noqa: N803
                q_range: tuple[float, float] = (0.0, 2 * math.pi)) -> range:
    """Every ``m`` whose line ``q V_b + m omega_F`` enters ``w_range`` for ``q`` in
    ``q_range``."""
    if not omega_F > 0:
        raise ValueError(f"omega_F must be > 0, got {omega_F!r}")
    ends = [q * V_b for q in q_range]
    lo = math.floor((w_range[0] - max(ends)) / omega_F)
    hi = math.ceil((w_range[1] - min(ends)) / omega_F)
    return range(lo, hi + 1)


@dataclass(frozen=True)
class LineCrossing:
    """A resonant line crossing a phonon band.

    Attributes
    ----------
    line : int
        ``m`` of the line ``w = q V_b + m omega_F``.
    replica : int
        ``m'`` of the band ``-m' Omega + omega_{q + m' h}`` (0: the unmodulated band).
    q, w : float
        Crossing on the unfolded axis, ``q`` in ``[-pi, pi)``.
    zones : int or None
        ``j`` with ``line = m_b + j s``: the crossing belongs to the breather line
        continued ``j`` zones (``None`` when the line is not a translate of it).
    grid_k : int
        Ring wave number ``2 pi k / N`` nearest the crossing.
    grid_detuning : float
        ``omega(q_k) - w_line(q_k)`` at that grid point.
    branch : int
        +1 for the band ``-m' Omega + omega``, -1 for its mirror ``-m' Omega - omega``
        (how a replica below zero frequency shows in the kept half of the XTDFT).
    """

    line: int
    replica: int
    q: float
    w: float
    zones: int | None
    grid_k: int
    grid_detuning: float
    branch: int = 1

    @property
    def on_breather_line(self) -> bool:
        return self.zones is not None

    def to_dict(self) -> dict:
        return asdict(self)


def _roots(f, lo: float, hi: float, samples: int = 2049) -> list[float]:
    grid = np.linspace(lo, hi, samples)
    values = f(grid)
    roots = []
    for a, b, fa, fb in zip(grid[:-1], grid[1:], values[:-1], values[1:], strict=True):
        if fa == 0.0:
            roots.append(float(a))
        elif fa * fb < 0:
            roots.append(float(brentq(f, a, b, xtol=1e-14)))
    return roots


def line_band_crossings(V_b: float, omega_F: float, kappa: float, *,  # noqa: N803
                        m_b: int, step: int, N: int, Omega: float = 0.0,  # noqa: N803
                        h: float = 0.0, replicas: Iterable[int] = (0,),
                        w_range: tuple[float, float] = (0.0, math.inf),
                        omega0: float = 1.0) -> list[LineCrossing]:
    """Crossings of the resonant lines with the first-order bands, ``q`` in ``[-pi, pi)``.

    Both branches ``s = +-1`` of :func:`.bands.first_order_bands` are used and only
    crossings with ``w`` in ``w_range`` (default ``w >= 0``, the kept half of the XTDFT)
    are listed, so each physical crossing appears once (the set of lines is invariant
    under ``(q, w) -> (-q, -w)``).

    Parameters beyond ten: keyword-only lattice fields and line indices of the first-
    order bands, each defaulted to the unmodulated lattice.
    """
    replicas = [int(m) for m in replicas]
    top_band = math.sqrt(omega0**2 + 4 * kappa)
    lows = [sign * (-m * Omega) + (omega0 if sign > 0 else -top_band)
            for m in replicas for sign in (1, -1)]
    highs = [sign * (-m * Omega) + (top_band if sign > 0 else -omega0)
             for m in replicas for sign in (1, -1)]
    window = (max(w_range[0], min(lows)), min(w_range[1], max(highs)))
    if window[0] > window[1]:
        return []
    out = []
    for line in line_orders(V_b, omega_F, window, (-math.pi, math.pi)):
        zones = None
        if step != 0 and (line - m_b) % step == 0:
            zones = (line - m_b) // step
        elif step == 0 and line == m_b:
            zones = 0
        for m in replicas:
            for branch in (1, -1):
                def f(q, m=m, line=line, branch=branch):
                    band = first_order_bands(np.atleast_1d(q), kappa, Omega, h, [m], omega0,
                                             branch=branch)[m]
                    value = band - (np.atleast_1d(q) * V_b + line * omega_F)
                    return value if np.ndim(q) else float(value[0])
                for q in _roots(f, -math.pi, math.pi - 1e-12):
                    w = q * V_b + line * omega_F
                    if not (w_range[0] <= w <= w_range[1]):
                        continue
                    k = int(round(q * N / (2 * math.pi)))
                    qk = 2 * math.pi * k / N
                    out.append(LineCrossing(line, m, float(q), float(w), zones, k % N,
                                            float(f(qk)), branch))
    return sorted(out, key=lambda c: (c.w, c.q))


def grid_detunings(N: int, V_b: float, omega_F: float, kappa: float,  # noqa: N803
                   omega0: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For every ring wave number ``q_k = 2 pi k / N``: the line ``m_k`` nearest the
    phonon ``omega(q_k)`` and the detuning ``omega(q_k) - q_k V_b - m_k omega_F``.

    A wing on the ring is the extended phonon of smallest detuning near a crossing (its
    forced amplitude grows like 1 / detuning).  Returns ``(q_k, m_k, detuning)``.
    """
    q = 2 * math.pi * np.arange(N) / N
    q = np.where(q >= math.pi, q - 2 * math.pi, q)
    w = first_order_bands(q, kappa, 0.0, 0.0, [0], omega0)[0]
    m = np.round((w - q * V_b) / omega_F)
    return q, m.astype(int), w - q * V_b - m * omega_F


def far_field(u: ArrayLike, energies: ArrayLike, distance: float = WING_DISTANCE
              ) -> np.ndarray:
    """``u`` with the sites closer than ``distance * N`` to the energy centre set to zero:
    what is left of a localized breather is its wing."""
    u = np.array(u, dtype=float)
    n = u.shape[-1]
    near = ring_distance(n, energy_centre(energies)) < distance * n
    u[near] = 0.0
    return u


@dataclass(frozen=True)
class WingPeak:
    """Where the far field's XTDFT is largest inside a frequency window.

    ``q`` in ``[-pi, pi)``; ``relative`` is the peak intensity over the peak of the whole
    (unmasked) field's XTDFT.
    """

    q: float
    w: float
    k: int
    relative: float


def wing_window(N: int, V_b: float, kappa: float, resolution: float,  # noqa: N803
                omega0: float = 1.0) -> float:
    """How far (in frequency) from a band a ring wing can sit: the wing is forced at the
    line frequency of the grid wave number nearest a crossing, at most half a grid step
    away, so ``(max |d omega/dq| + |V_b|) pi / N`` plus one frequency bin."""
    q = np.linspace(-math.pi, math.pi, 721)
    slope = float(np.max(np.abs(np.gradient(first_order_bands(q, kappa, 0.0, 0.0, [0],
                                                              omega0)[0], q))))
    return (slope + abs(V_b)) * math.pi / N + resolution


def wing_peak(far: DispersionMap, bands: np.ndarray, whole_peak: float,
              half_width: float) -> WingPeak:
    """The largest bin of the far-field map ``far`` within ``half_width`` (frequency) of a
    phonon band (``bands``: curves on ``far.q``, rows; the folding of
    :func:`.xtdft.band_agreement` applies): a wing is a (forced) phonon.  See
    :func:`wing_window` for the width."""
    curves = np.atleast_2d(np.asarray(bands, float))
    if curves.shape[1] != far.q.size:
        raise ValueError(f"bands need one value per q of the map ({far.q.size}), got "
                         f"{curves.shape[1]}")
    near = np.zeros(far.intensity.shape, dtype=bool)
    half = float(half_width)
    minus_q = (-np.arange(far.q.size)) % far.q.size
    for c in curves:
        for curve in (np.where(c >= 0, c, np.nan), np.where(c[minus_q] < 0, -c[minus_q], np.nan)):
            with np.errstate(invalid="ignore"):
                near |= np.abs(far.w[:, None] - curve[None, :]) <= half
    if not near.any():
        raise ValueError("no bin of the map lies near the bands")
    power = np.where(near, far.intensity * far.peak, -1.0)
    r, k = np.unravel_index(int(np.argmax(power)), power.shape)
    q = float(far.q[k])
    q = q - 2 * math.pi if q >= math.pi else q
    return WingPeak(q, float(far.w[r]), int(k),
                    float(power[r, k] / whole_peak) if whole_peak > 0 else 0.0)


def line_weight(dmap: DispersionMap, V_b: float, omega_F: float, *,  # noqa: N803
                width_bins: float = 2.0,
                w_range: tuple[float, float] | None = None) -> BandAgreement:
    """Share of the XTDFT weight within ``width_bins`` frequency bins of the resonant lines.

    :func:`.xtdft.band_agreement` with every line crossing the window as a curve; its
    ``coverage`` is the share of the (q, w) plane those bins cover (what an even spread
    of the weight would give) and the control the lines shifted by half their spacing.
    """
    top = dmap.w[-1] if w_range is None else w_range[1]
    low = 0.0 if w_range is None else w_range[0]
    orders = line_orders(V_b, omega_F, (low, top))
    curves = resonant_lines(dmap.q, V_b, omega_F, orders)
    return band_agreement(dmap, curves, width_bins=width_bins, w_range=w_range,
                          control_shift=0.5 * omega_F)


__all__ = ["LineCrossing", "WingPeak", "far_field", "grid_detunings", "line_band_crossings",
           "line_orders", "line_weight", "resonant_lines", "wing_peak", "wing_window"]
