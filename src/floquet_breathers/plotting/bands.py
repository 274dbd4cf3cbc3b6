"""Phonon band pictures over ``q in [0, 2 pi]``, like the paper's fig_mod_spt and fig_phononL3.

First-order replicas are thin dashed lines; exact Floquet-Bloch bands are drawn with
opacity and width set by the visibility ``|A_0|^2`` of each mode on a logarithmic scale
(``alpha = 1 + log10(|A_0|^2) / decades``, clipped to ``[0, 1]``), so the strong bands of
an XTDFT map are bold and weak replicas fade out.  Unstable stretches (growth rate > 0)
are drawn in red.  Where a band label hops across a gap between two points of the q grid
(two modes trading their weight) no line is drawn.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure

from floquet_breathers.plotting.style import OKABE_ITO, styled
from floquet_breathers.spectral.hill import FloquetBlochBands

#: Visibilities spanned by the opacity scale (1 down to 10^-decades).
DEFAULT_DECADES = 4.0


def visibility_alpha(weight: np.ndarray, decades: float = DEFAULT_DECADES) -> np.ndarray:
    """Opacity ``clip(1 + log10(weight) / decades, 0, 1)``."""
    with np.errstate(divide="ignore"):
        return np.clip(1.0 + np.log10(np.maximum(weight, 1e-300)) / decades, 0.0, 1.0)


def _segments(q: np.ndarray, w: np.ndarray) -> np.ndarray:
    points = np.stack([q, w], axis=1)
    return np.stack([points[:-1], points[1:]], axis=1)


@styled
def plot_bands(exact: FloquetBlochBands | None = None,
               first_order: Mapping[int, np.ndarray] | None = None,
               q_first_order: np.ndarray | None = None, *,
               first_order_negative: Mapping[int, np.ndarray] | None = None,
               orders: Iterable[int] | None = None,
               branches: Iterable[int] = (1,), ax=None, decades: float = DEFAULT_DECADES,
               w_limits: tuple[float, float] | None = None, split_points: np.ndarray | None = None,
               title: str | None = None):
    """Draw exact and/or first-order bands ``w(q)``; returns the matplotlib Figure.

    Parameters
    ----------
    exact : FloquetBlochBands, optional
        Exact bands; each band ``m`` (of ``orders``, default all) of each branch in
        ``branches`` is a line whose opacity and width follow ``|A_0|^2``.
    first_order : dict, optional
        ``m -> w_m(q)`` as returned by ``first_order_bands``, on ``q_first_order``
        (default ``exact.q``).
    first_order_negative : dict, optional
        The same for the negative branch (``first_order_bands(..., branch=-1)``).
    orders : iterable of int, optional
        Band labels to draw.
    branches : iterable of {+1, -1}
        Branches of the exact bands to draw (-1 adds the negative-frequency one).
    ax : matplotlib Axes, optional
        Axes to draw into (a new figure otherwise).
    decades : float
        Range of the logarithmic opacity scale.
    w_limits : (float, float), optional
        Frequency range shown (default: the range of the drawn first-order bands, or of
        the visible exact bands, with a margin).
    split_points : array, optional
        Wave numbers marked by dotted vertical lines (e.g. ``space_modulation.split_points``).
    title : str, optional

    Parameters beyond ten: keyword-only drawing options (labels, colours, limits), each
    independent and defaulted, as matplotlib's own.
    """
    if exact is None and first_order is None:
        raise ValueError("nothing to plot: pass exact bands, first-order bands or both")
    if ax is None:
        fig = Figure(figsize=(6.4, 4.4))  # no pyplot: works with any backend, headless too
        ax = fig.subplots()
    else:
        fig = ax.figure
    wanted = None if orders is None else {int(m) for m in orders}
    shown: list[np.ndarray] = []
    if first_order is not None:
        qf = np.asarray(q_first_order if q_first_order is not None else exact.q, dtype=float)
        forder = np.argsort(qf, kind="stable")
        items = list(first_order.items()) + list((first_order_negative or {}).items())
        for m, w in items:
            if wanted is not None and m not in wanted:
                continue
            ax.plot(qf[forder], np.asarray(w)[forder], ls="--", lw=0.8, color="0.5",
                    zorder=1)
            shown.append(np.asarray(w))
    if exact is not None:
        order = np.argsort(exact.q, kind="stable")
        # largest |dw/dq| of a band is about the largest group velocity kappa / w_min
        jump = 3.0 * max(exact.kappa, 1e-12) / max(exact.omega0**2 - exact.delta, 1e-12) ** 0.5
        labels = exact.harmonics if wanted is None else [m for m in exact.harmonics
                                                         if int(m) in wanted]
        for branch in branches:
            for m in labels:
                col = exact.column(int(m), branch)
                w = exact.quasi_frequencies[order, col]
                vis = exact.visibility[order, col]
                growth = exact.growth_rates[order, col]
                seg_vis = np.minimum(vis[:-1], vis[1:])
                alpha = visibility_alpha(seg_vis, decades)
                unstable = (growth[:-1] > 0) | (growth[1:] > 0)
                colors = np.zeros((alpha.size, 4))
                colors[:, :3] = np.where(unstable[:, None], [0.85, 0.1, 0.1], [0.0, 0.2, 0.7])
                colors[:, 3] = alpha
                # a band label hops across a gap where two modes trade weight: no line there
                alpha = np.where(np.abs(np.diff(w)) > jump * np.diff(exact.q[order]), 0.0,
                                 alpha)
                colors[:, 3] = alpha
                lines = LineCollection(_segments(exact.q[order], w), colors=colors,
                                       linewidths=0.4 + 1.8 * alpha, zorder=2)
                ax.add_collection(lines)
                if np.any(alpha > 0.2):
                    shown.append(w[vis >= 10.0 ** (-0.8 * decades)])
    if split_points is not None:
        for qs in np.atleast_1d(split_points):
            ax.axvline(float(qs), ls=":", lw=0.8, color=OKABE_ITO["green"], zorder=0)
    if w_limits is None and shown:
        values = np.concatenate([np.ravel(s) for s in shown])
        values = values[np.isfinite(values)]
        if values.size:
            lo, hi = float(values.min()), float(values.max())
            pad = 0.05 * max(hi - lo, 1e-3)
            w_limits = (lo - pad, hi + pad)
    if w_limits is not None:
        ax.set_ylim(*w_limits)
    ax.set_xlim(0.0, 2 * math.pi)
    ax.set_xticks([0, math.pi / 2, math.pi, 3 * math.pi / 2, 2 * math.pi],
                  ["0", r"$\pi/2$", r"$\pi$", r"$3\pi/2$", r"$2\pi$"])
    ax.set_xlabel("wave number $q$")
    ax.set_ylabel(r"frequency $\omega$")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig
