"""Panels of the paper's breather figures drawn from plain arrays (saved figure data).

Used by the figure modules ``fig_o2wb_profile``, ``fig_floquetextended``,
``fig_wb3Ofloq_spec``, ``fig_O_wdiv10_profile_floq``, ``fig_O_wdiv20_fft``,
``fig_phonobreather`` and ``fig_bothPage_prof_floq``: each function draws one panel
into a given matplotlib Axes from numpy arrays, so a figure can be redrawn from its
HDF5 data file without recomputing anything.  Sizes, fonts and colours come from
:mod:`floquet_breathers.plotting.style`.

Krein colours follow the paper (:data:`floquet_breathers.plotting.style.KREIN_STYLE`):
blue circles +, red diamonds -, black squares 0; the multipliers themselves are drawn by
the library's :func:`floquet_breathers.plotting.floquet.draw_multipliers`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from floquet_breathers.plotting.dispersion import contour_dispersion
from floquet_breathers.plotting.floquet import draw_multipliers
from floquet_breathers.plotting.style import (
    BAND_GREY,
    OKABE_ITO,
    integer_ticks,
    legend_above,
)
from floquet_breathers.plotting.style import new_figure as _styled_figure

#: Colours of the analytic marks: breather line and replicas, phonon band and replicas.
LINE_COLOR = OKABE_ITO["green"]
BAND_COLOR = OKABE_ITO["orange"]
#: Colours of site curves by distance from the centre (0, 1, 2, ...).
SITE_COLORS = (OKABE_ITO["black"], OKABE_ITO["blue"], OKABE_ITO["vermillion"],
               OKABE_ITO["green"], OKABE_ITO["purple"])


def new_figure(figsize: tuple[float, float]) -> Figure:
    """A figure ``figsize`` inches with constrained layout, not registered with pyplot."""
    return _styled_figure(figsize[0], figsize[1])


def draw_profile(ax: Axes, u0: np.ndarray, p0: np.ndarray | None = None, *,
                 title: str | None = None, center: int | None = None,
                 legend: bool = True) -> None:
    """Stem plot of ``u_n(0)`` (and ``p_n(0)`` when it is not zero) over the sites."""
    u0 = np.asarray(u0, dtype=float)
    sites = np.arange(u0.size)
    blue, red = OKABE_ITO["blue"], OKABE_ITO["vermillion"]
    stems = ax.stem(sites, u0, linefmt="-", markerfmt="o", basefmt=" ", label=r"$u_n(0)$")
    stems.markerline.set_color(blue)
    stems.markerline.set_markersize(3.5)
    stems.stemlines.set_color(blue)
    stems.stemlines.set_linewidth(0.9)
    shown_p = p0 is not None and np.any(np.asarray(p0) != 0)
    if shown_p:
        more = ax.stem(sites + 0.25, np.asarray(p0, float), linefmt="-", markerfmt="s",
                       basefmt=" ", label=r"$p_n(0)$")
        more.markerline.set_color(red)
        more.markerline.set_markersize(3.0)
        more.stemlines.set_color(red)
        more.stemlines.set_linewidth(0.9)
    ax.axhline(0, color="0.6", lw=0.5, zorder=0)
    ax.set_xlabel("site $n$")
    ax.set_ylabel(r"$u_n(0)$" if not shown_p else r"$u_n(0)$, $p_n(0)$")
    ax.set_xlim(-0.7, u0.size - 0.3)
    integer_ticks(ax)
    if legend and shown_p:
        ax.legend(loc="upper left")
    if title:
        ax.set_title(title)


def zoom_limits(re: np.ndarray, im: np.ndarray, center: complex = 1.0, margin: float = 1.2,
                minimum: float = 0.01, radius: float = 0.6) -> tuple[float, float, float, float]:
    """Limits around ``center`` holding every multiplier within ``radius`` of it.

    The box is as tall as the spread in Im and at least a quarter as wide as tall, so an
    arc of multipliers near +1 fills it (with an equal aspect the axes box narrows).
    """
    z = np.asarray(re, float) + 1j * np.asarray(im, float)
    near = z[np.abs(z - center) < radius] - center
    if not near.size:
        return (center.real - 0.3, center.real + 0.3, center.imag - 0.3, center.imag + 0.3)
    half_y = max(minimum, margin * float(np.max(np.abs(near.imag))))
    half_x = max(0.25 * half_y, minimum, margin * float(np.max(np.abs(near.real))))
    return (center.real - half_x, center.real + half_x, center.imag - half_y,
            center.imag + half_y)


def multiplier_inset(ax: Axes, re: np.ndarray, im: np.ndarray, krein: np.ndarray, *,
                     bounds: Sequence[float] = (0.08, 0.25, 0.30, 0.50),
                     limits: tuple[float, float, float, float] | None = None,
                     title: str | None = None) -> Axes:
    """An inset of ``ax`` (axes-fraction ``bounds``) with the Krein-coloured multipliers;
    the default bounds lie inside the unit circle of a whole-circle panel, where a stable
    spectrum has no multiplier."""
    inset = ax.inset_axes(list(bounds))
    draw_multipliers(inset, re, im, krein, legend=False, size=8.0, limits=limits,
                     labels=False)
    inset.tick_params(labelsize=6.5, length=2)
    x0, x1 = inset.get_xlim()
    inset.set_xticks([0.5 * (x0 + x1)])
    if title:
        inset.set_title(title, fontsize=7, pad=1.5)
    return inset


def draw_mode(ax: Axes, xi: np.ndarray, eta: np.ndarray, *, title: str | None = None) -> None:
    """An eigenvector ``(xi_n, eta_n)`` (phase: largest ``xi`` real): bars of Re xi and
    Im eta, markers of Im xi and Re eta."""
    xi, eta = np.asarray(xi, complex), np.asarray(eta, complex)
    sites = np.arange(xi.size)
    blue, red = OKABE_ITO["blue"], OKABE_ITO["vermillion"]
    ax.bar(sites - 0.2, xi.real, width=0.4, color=blue, label=r"Re $\xi_n$")
    ax.bar(sites + 0.2, eta.imag, width=0.4, color=red, label=r"Im $\eta_n$")
    if np.max(np.abs(xi.imag)) > 1e-3 * np.max(np.abs(xi)):
        ax.plot(sites - 0.2, xi.imag, "o", ms=3, mfc="none", color=blue, label=r"Im $\xi_n$")
    if np.max(np.abs(eta.real)) > 1e-3 * max(np.max(np.abs(eta)), 1e-300):
        ax.plot(sites + 0.2, eta.real, "s", ms=3, mfc="none", color=red, label=r"Re $\eta_n$")
    ax.axhline(0, color="0.6", lw=0.5)
    ax.set_xlabel("site $n$")
    ax.set_ylabel("eigenvector")
    ax.set_xlim(-0.7, xi.size - 0.3)
    integer_ticks(ax)
    ax.legend(loc="upper right", ncol=2)
    if title:
        ax.set_title(title)


def draw_coordinates(ax: Axes, t: np.ndarray, u_sites: np.ndarray, sites: np.ndarray, *,
                     center: int | None = None, title: str | None = None,
                     legend: bool | str = True) -> None:
    """``u_n(t)`` of the given sites (the centre drawn thicker, sites left of the centre
    dashed, so symmetric neighbours stay visible)."""
    u_sites = np.asarray(u_sites, float)
    sites = np.asarray(sites, dtype=int)
    middle = len(sites) // 2
    for j, site in enumerate(sites):
        distance = abs(j - middle)
        ax.plot(t, u_sites[:, j], lw=1.3 if site == center else 0.8,
                ls="--" if j < middle else "-",
                color=SITE_COLORS[min(distance, len(SITE_COLORS) - 1)],
                label=f"$u_{{{site}}}$", gid=f"site{site}")
    ax.set_xlabel("$t$")
    ax.set_ylabel(r"$u_n(t)$")
    ax.set_xlim(float(t[0]), float(t[-1]))
    if legend == "above":
        legend_above(ax, ncol=len(sites), handlelength=1.2)
    elif legend:
        ax.legend(loc=legend if isinstance(legend, str) else "upper right", ncol=len(sites),
                  handlelength=1.2, columnspacing=0.6, handletextpad=0.3)
    if title:
        ax.set_title(title)


def draw_energy(ax: Axes, t: np.ndarray, energy: np.ndarray, *,
                marks_t: np.ndarray | None = None, marks: np.ndarray | None = None,
                mark_label: str | None = None, title: str | None = None) -> None:
    """H(t), with markers at chosen times (e.g. multiples of T_b/2)."""
    ax.plot(t, energy, color=OKABE_ITO["black"], lw=1.0, gid="energy", label="$H(t)$")
    if marks_t is not None and marks is not None:
        ax.plot(marks_t, marks, "o", color=OKABE_ITO["vermillion"], ms=4, mfc="none",
                label=mark_label)
    ax.set_xlabel("$t$")
    ax.set_ylabel("$H$")
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.legend(loc="upper right", ncol=2)
    if title:
        ax.set_title(title)


def _mark_lines(ax: Axes, lines: Mapping[str, np.ndarray] | None, vertical: bool,
                w_range: tuple[float, float] | None) -> None:
    styles = [":", "--", "-."]
    colors = [LINE_COLOR, OKABE_ITO["purple"], OKABE_ITO["sky"]]
    for i, (name, values) in enumerate((lines or {}).items()):
        values = np.atleast_1d(np.asarray(values, float))
        if w_range is not None:
            values = values[(values >= w_range[0]) & (values <= w_range[1])]
        for j, value in enumerate(values):
            kwargs = dict(color=colors[i % len(colors)], lw=0.9, ls=styles[i % len(styles)],
                          label=name if j == 0 else None)
            (ax.axvline if vertical else ax.axhline)(value, **kwargs)


def _shade_bands(ax: Axes, bands: np.ndarray | None, vertical: bool, label: str,
                 w_range: tuple[float, float] | None) -> None:
    if bands is None:
        return
    first = True
    for lo, hi in np.asarray(bands, float).reshape(-1, 2):
        if w_range is not None and (hi < w_range[0] or lo > w_range[1]):
            continue
        span = ax.axvspan if vertical else ax.axhspan
        span(lo, hi, color=BAND_COLOR, alpha=0.35, lw=0, zorder=0,
             label=label if first else None)
        first = False


def draw_spectrum(ax: Axes, w: np.ndarray, power: np.ndarray, *, label: str | None = None,
                  color: str = OKABE_ITO["blue"], w_range: tuple[float, float] | None = None,
                  lines: Mapping[str, np.ndarray] | None = None,
                  bands: np.ndarray | None = None,
                  band_label: str = "phonon band and replicas",
                  offset: float = 1.0, legend: bool | str = True, floor: float = 1e-12,
                  headroom: float = 1.0) -> None:
    """Site-summed Fourier intensity (log scale, normalized to its peak in ``w_range``,
    times ``offset``) with vertical analytic lines and shaded phonon bands; intensities
    below ``floor`` are not shown.  ``headroom`` decades above the peak leave room for a
    legend at the top.  ``legend`` may be a matplotlib ``loc`` string.

    Parameters beyond ten: keyword-only drawing options (labels, colours, limits), each
    independent and defaulted, as matplotlib's own.
    """
    w, power = np.asarray(w, float), np.asarray(power, float)
    if w_range is not None:
        keep = (w >= w_range[0]) & (w <= w_range[1])
        w, power = w[keep], power[keep]
    peak = float(power.max()) if power.size and power.max() > 0 else 1.0
    ax.semilogy(w, np.maximum(power / peak, 0.1 * floor) * offset, lw=0.8, color=color,
                label=label)
    bottom, top = ax.get_ylim()
    ax.set_ylim(max(bottom, 0.5 * floor), max(top, 3.0 * offset * 10 ** headroom))
    _shade_bands(ax, bands, True, band_label, w_range)
    _mark_lines(ax, lines, True, w_range)
    ax.set_xlabel(r"frequency $\omega$")
    ax.set_ylabel("intensity (arb. units)")
    if w_range is not None:
        ax.set_xlim(*w_range)
    if legend:
        ax.legend(loc=legend if isinstance(legend, str) else "upper right", ncol=2,
                  framealpha=0.9)


def draw_xtdft(ax: Axes, q: np.ndarray, w: np.ndarray, intensity: np.ndarray, *,
               w_range: tuple[float, float], lines: Mapping[str, np.ndarray] | None = None,
               band_curves: np.ndarray | None = None,
               band_label: str = "phonon band and replicas",
               colorbar: bool = True, title: str | None = None,
               legend: bool | str = "upper right") -> None:
    """XTDFT contour map (log levels) with horizontal analytic lines and band curves.

    Parameters beyond ten: keyword-only drawing options (labels, colours, limits), each
    independent and defaulted, as matplotlib's own.
    """
    contour_dispersion(ax, q, w, intensity, w_range=w_range, colorbar=colorbar)
    _mark_lines(ax, lines, False, w_range)
    if band_curves is not None:
        q_arr = np.asarray(q, float)
        curves = np.atleast_2d(np.asarray(band_curves, float))
        for i, curve in enumerate(curves):
            ax.plot(q_arr, curve, color=BAND_GREY, lw=0.8, ls="--",
                    label=band_label if i == 0 else None)
    ax.set_ylim(*w_range)
    if legend:
        ax.legend(loc=legend if isinstance(legend, str) else "upper right", framealpha=0.9)
    if title:
        ax.set_title(title)


def verdict(stability: str, max_abs: float) -> str:
    """E.g. ``"stable, max|lambda| = 1"`` (for the report and plain-text summaries)."""
    return f"{stability}, max|$\\lambda$| = {float(max_abs):.6g}"
