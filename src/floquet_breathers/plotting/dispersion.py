"""Plots of numerical dispersion relations: XTDFT contour maps with bands, site spectra.

Paper figures fig_initial (bottom), fig_timemod, fig_mod_spt, fig_phononL3 and the
spectra of fig_O_wdiv20_fft / fig_wb3Ofloq_spec.  Functions take plain arrays (so figure
modules can plot from saved data) and return or draw on matplotlib objects.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from floquet_breathers.plotting.style import OKABE_ITO, legend_above, styled  # noqa: E402

#: Default contour levels: 10 levels, logarithmic from 1e-3 to 1 of the normalized intensity
#: (weak replicas are only visible at small intensity, paper App. C.0).
DEFAULT_LEVELS = np.logspace(-3, 0, 10)


def _periodic_q(q: np.ndarray, intensity: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Append q = 2 pi (a copy of q = 0) so that the map spans the closed interval."""
    if q.size and q[0] == 0.0:
        q = np.append(q, 2 * math.pi)
        intensity = np.concatenate([intensity, intensity[:, :1]], axis=1)
    return q, intensity


def contour_dispersion(ax: Axes, q: np.ndarray, w: np.ndarray, intensity: np.ndarray, *,
                       w_range: tuple[float, float] | None = None,
                       levels: Sequence[float] | int | None = None, scale: str = "log",
                       cmap: str = "viridis", colorbar: bool = True) -> None:
    """Contour lines of the normalized XTDFT intensity over q in [0, 2 pi] and w.

    Parameters
    ----------
    q, w : 1-D arrays
        Axes of the map (``intensity`` has shape ``(w.size, q.size)``).
    w_range : (w_min, w_max), optional
        Frequencies shown.
    levels : sequence or int, optional
        Contour levels (default :data:`DEFAULT_LEVELS` for ``scale="log"``, 10 equally
        spaced levels for ``"linear"``).
    scale : {"log", "linear"}
    """
    q = np.asarray(q, dtype=float)
    w = np.asarray(w, dtype=float)
    intensity = np.asarray(intensity, dtype=float)
    if w_range is not None:
        rows = (w >= w_range[0]) & (w <= w_range[1])
        w, intensity = w[rows], intensity[rows]
    q, intensity = _periodic_q(q, intensity)
    if levels is None:
        levels = DEFAULT_LEVELS if scale == "log" else np.linspace(0.1, 1.0, 10)
    if scale == "log":
        from matplotlib.colors import LogNorm

        floor = float(np.min(levels)) if not isinstance(levels, int) else 1e-3
        shown = np.clip(intensity, floor * 0.5, None)
        cs = ax.contour(q, w, shown, levels=levels, cmap=cmap, linewidths=0.7,
                        norm=LogNorm(vmin=floor, vmax=1.0))
    else:
        cs = ax.contour(q, w, intensity, levels=levels, cmap=cmap, linewidths=0.7)
    if colorbar:
        ax.figure.colorbar(cs, ax=ax, label="intensity $|F|^2$", pad=0.01, fraction=0.05)
    ax.set_xlim(0, 2 * math.pi)
    ax.set_xticks([0, math.pi / 2, math.pi, 3 * math.pi / 2, 2 * math.pi],
                  ["0", r"$\pi/2$", r"$\pi$", r"$3\pi/2$", r"$2\pi$"])
    if w_range is not None:
        ax.set_ylim(*w_range)
    ax.set_xlabel("wave number $q$")
    ax.set_ylabel(r"frequency $\omega$")


def break_jumps(q: np.ndarray, w: np.ndarray, max_step: float) -> np.ndarray:
    """``w`` with NaN inserted where it jumps by more than ``max_step`` between
    neighbouring q (a band label hopping across a gap), so a line never bridges a gap."""
    w = np.asarray(w, dtype=float).copy()
    jumps = np.flatnonzero(np.abs(np.diff(w)) > max_step)
    w[jumps] = np.nan  # drop the point before each jump: the line stops at the gap
    return w


def overlay_bands(ax: Axes, q: np.ndarray, bands: Mapping[object, np.ndarray] | np.ndarray, *,
                  color: str = OKABE_ITO["vermillion"], linewidth: float = 0.8,
                  linestyle: str = "--", label: str | None = None,
                  max_step: float | None = None) -> None:
    """Draw theoretical curves w(q) (a mapping ``m -> w_m(q)`` or an array (n, len(q))).

    ``max_step`` breaks a curve where it jumps by more than that between neighbouring q
    (:func:`break_jumps`); default: no breaking.
    """
    q = np.asarray(q, dtype=float)
    curves = list(bands.values()) if isinstance(bands, Mapping) else list(np.atleast_2d(bands))
    for i, c in enumerate(curves):
        c = np.asarray(c, dtype=float)
        if max_step is not None:
            c = break_jumps(q, c, max_step)
        ax.plot(q, c, color=color, lw=linewidth, ls=linestyle,
                label=label if i == 0 else None)


def band_step_limit(q: np.ndarray, kappa: float) -> float:
    """Largest change of a smooth band between neighbouring q of the grid: three times
    the largest group velocity ``kappa`` (for w near 1) times the q step."""
    q = np.asarray(q, dtype=float)
    dq = float(np.max(np.diff(np.sort(q)))) if q.size > 1 else 2 * math.pi
    return 3.0 * max(kappa, 1e-12) * dq + 1e-12


def mirror_q(q: np.ndarray, *arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """The map with ``q -> 2 pi - q`` (waves drawn at -q: the other sign convention of the
    XTDFT kernel); ``arrays`` have q as their last axis and are reordered with it."""
    q = np.asarray(q, dtype=float)
    mirrored = np.mod(2 * math.pi - q, 2 * math.pi)
    order = np.argsort(mirrored, kind="stable")
    return (mirrored[order], *[np.asarray(a)[..., order] for a in arrays])


@styled
def plot_dispersion(q: np.ndarray, w: np.ndarray, intensity: np.ndarray, *,
                    w_range: tuple[float, float] | None = None,
                    bands: Mapping[object, np.ndarray] | np.ndarray | None = None,
                    band_q: np.ndarray | None = None, band_label: str | None = "theory",
                    title: str = "", scale: str = "log",
                    levels: Sequence[float] | int | None = None) -> Figure:
    """One contour map with optional bands on top (paper fig_mod_spt style)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    contour_dispersion(ax, q, w, intensity, w_range=w_range, scale=scale, levels=levels)
    if bands is not None:
        overlay_bands(ax, q if band_q is None else band_q, bands, label=band_label)
        if band_label:
            ax.legend(loc="upper left", framealpha=0.8)
    if title:
        ax.set_title(title)
    return fig


def draw_dispersion_panel(ax: Axes, data: Mapping[str, object], prefix: str = "", *,
                          bands: bool = True, title: str = "", colorbar: bool = True,
                          exact_key: str | None = None, kappa: float | None = None,
                          legend: bool | str = "above", paper_convention: bool = False
                          ) -> None:
    """A contour panel from figure data with keys ``q, w, intensity, w_lo, w_hi, bands``
    (as written by ``DispersionExperiment.figure_data(prefix)``).

    ``exact_key`` names exact bands (array (n, len(q))) drawn solid on top of the dashed
    first-order ones; curves of a ``theory == "exact"`` map are drawn solid.  With
    ``kappa`` the curves are broken where they jump across a gap.  ``paper_convention``
    mirrors q (waves at -q, see :func:`mirror_q`).
    """
    q = np.asarray(data[f"{prefix}q"])
    w_range = (float(data[f"{prefix}w_lo"]), float(data[f"{prefix}w_hi"]))
    intensity = np.asarray(data[f"{prefix}intensity"])
    curves = np.asarray(data.get(f"{prefix}bands", np.zeros((0, q.size)))).reshape(-1, q.size)
    exact = (np.asarray(data[exact_key]).reshape(-1, q.size) if exact_key and exact_key in data
             else None)
    if paper_convention:
        q_new, intensity, curves = mirror_q(q, intensity, curves)
        if exact is not None:
            exact = mirror_q(q, exact)[1]
        q = q_new
    contour_dispersion(ax, q, np.asarray(data[f"{prefix}w"]), intensity, w_range=w_range,
                       colorbar=colorbar)
    step = band_step_limit(q, kappa) if kappa is not None else None
    theory = str(data.get(f"{prefix}theory", "theory"))
    if bands and curves.size:
        solid = theory == "exact"
        overlay_bands(ax, q, curves, label="exact bands" if solid else "first-order bands",
                      linestyle="-" if solid else "--",
                      color=OKABE_ITO["vermillion"] if solid else OKABE_ITO["black"],
                      linewidth=0.7 if solid else 0.8, max_step=step)
    if exact is not None:
        overlay_bands(ax, q, exact, label="exact Floquet-Bloch bands", linestyle="-",
                      color=OKABE_ITO["vermillion"], linewidth=0.7, max_step=step)
    if legend and (curves.size or exact is not None):
        if legend == "above":
            legend_above(ax)
        else:
            ax.legend(loc=legend if isinstance(legend, str) else "upper left", framealpha=0.9)
    if title:
        ax.set_title(title)


def q_convention_note(ax: Axes, paper_convention: bool = False, *,
                      under_label: bool = False) -> None:
    """State on the panel where a travelling wave ``cos(q0 n - w0 t)`` appears.

    Inside the axes at the lower right, or with ``under_label`` as a second line of the
    q axis label (for a narrow panel, where the note would cover data or tick labels).
    """
    where = r"2\pi - q_0" if paper_convention else r"q_0"
    note = rf"$\cos(q_0 n-\omega_0 t)$ drawn at $q = {where}$"
    if under_label:
        ax.set_xlabel(f"{ax.get_xlabel()}\n{note}")
        return
    ax.text(0.99, 0.02, note, transform=ax.transAxes, ha="right", va="bottom", fontsize=7,
            bbox=dict(boxstyle="square,pad=0.15", fc="white", ec="none", alpha=0.85))
