"""Plots of thermalization runs: P(t) with the N/2 line, energy histograms, energy density.

Paper figures fig_thermalspace, fig_thermalbreather and fig_initial (top).  Functions
take plain arrays so figure modules can plot from saved data.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from floquet_breathers.plotting.style import OKABE_ITO, styled  # noqa: E402


def plot_participation(ax: Axes, t: np.ndarray, P: np.ndarray, target: float, *,
                       log_time: bool = True, label: str = "$P(t)$",
                       target_label: str | None = None) -> None:
    """Participation P(t) (blue) and its equilibrium value (red; ``N/2``, or the sites
    outside a breather core over 2)."""
    t = np.asarray(t, dtype=float)
    P = np.asarray(P, dtype=float)
    if log_time:
        keep = t > 0
        t, P = t[keep], P[keep]
    ax.plot(t, P, lw=0.6, color=OKABE_ITO["blue"], label=label)
    ax.axhline(target, color=OKABE_ITO["vermillion"], lw=1.0,
               label=target_label or rf"$P_{{\rm eq}} = {target:g}$")
    if log_time:
        ax.set_xscale("log")
    ax.set_xlabel("time $t$")
    ax.set_ylabel("participation $P$")
    ax.set_ylim(bottom=0)
    ax.legend(loc="lower right")


def plot_energy_histogram(ax: Axes, edges: np.ndarray, density: np.ndarray,
                          theory: np.ndarray, mu: float, *, discarded: int = 1,
                          log: bool = True, note: str = "") -> None:
    """Numerical distribution (blue) against exp(-e/mu)/mu (red); discarded bins grey."""
    edges = np.asarray(edges, dtype=float)
    density = np.asarray(density, dtype=float)
    centers = 0.5 * (edges[1:] + edges[:-1])
    kept = slice(int(discarded), None)
    ax.plot(centers[kept], density[kept], "o-", ms=3, lw=0.8, color=OKABE_ITO["blue"],
            label="numerical")
    if discarded:
        ax.plot(centers[:discarded], density[:discarded], "s", ms=4, mfc="none", color="0.5",
                label="discarded bin")
    fine = np.linspace(0, edges[-1], 200)
    ax.plot(fine, np.exp(-fine / mu) / mu, color=OKABE_ITO["vermillion"], lw=1.0,
            label=rf"$e^{{-e/\mu}}/\mu$, $\mu$ = {mu:.3g}")
    if log:
        ax.set_yscale("log")
        positive = density[density > 0]
        if positive.size:
            ax.set_ylim(max(positive.min() * 0.5, 1e-4 / mu), 2 / mu)
    ax.set_xlabel("local energy $e_n$")
    ax.set_ylabel(r"probability density $\rho(e)$")
    ax.legend(loc="upper right", title=note or None)


def plot_energy_density(ax: Axes, times: np.ndarray, e: np.ndarray, *, max_rows: int = 1500,
                        vmax_quantile: float = 0.995, sites_per_column: int = 1) -> None:
    """Energy density e_n(t) over site (x) and time (y); a column of ``e`` may be the
    mean of ``sites_per_column`` neighbouring sites (large lattices).

    The colour scale ends at the ``vmax_quantile`` of the energies of the ordinary
    sites: sites whose mean energy exceeds ten times the median site mean (a breather
    core) are left out of it and saturate, so the thermal background stays visible.
    """
    times = np.asarray(times, dtype=float)
    e = np.asarray(e, dtype=float)
    stride = max(1, times.size // max_rows)
    t, e = times[::stride], e[::stride]
    vmax = None
    if e.size:
        site_means = e.mean(axis=0)
        ordinary = site_means <= 10 * max(float(np.median(site_means)), np.finfo(float).tiny)
        vmax = float(np.quantile(e[:, ordinary] if ordinary.any() else e, vmax_quantile))
    mesh = ax.imshow(e, aspect="auto", origin="lower", cmap="inferno", vmin=0, vmax=vmax,
                     extent=(-0.5, e.shape[1] * sites_per_column - 0.5, t[0], t[-1]),
                     interpolation="nearest")
    ax.figure.colorbar(mesh, ax=ax, label="local energy $e_n$", pad=0.01, fraction=0.05)
    mesh.set_rasterized(True)
    ax.set_xlabel("site $n$")
    ax.set_ylabel("time $t$")


@styled
def plot_thermal_summary(t: np.ndarray, P: np.ndarray, target: float, hist: dict,
                         times: np.ndarray, e: np.ndarray, *, log_time: bool = True,
                         title: str = "", note: str = "", sites_per_column: int = 1) -> Figure:
    """Three panels: P(t) with N/2, histogram vs exponential, energy density e_n(t).

    ``hist`` holds ``edges, density, theory, mu, discarded`` (an ``EnergyHistogram``'s
    ``to_dict()``).
    """
    fig = plt.figure(figsize=(11, 7.5), constrained_layout=True)
    grid = fig.add_gridspec(2, 2, width_ratios=[1.0, 1.0])
    ax_p = fig.add_subplot(grid[0, 0])
    ax_h = fig.add_subplot(grid[1, 0])
    ax_e = fig.add_subplot(grid[:, 1])
    plot_participation(ax_p, t, P, target, log_time=log_time)
    plot_energy_histogram(ax_h, hist["edges"], hist["density"], hist["theory"],
                          float(hist["mu"]), discarded=int(hist["discarded"]), note=note)
    plot_energy_density(ax_e, times, e, sites_per_column=sites_per_column)
    if title:
        fig.suptitle(title)
    return fig
