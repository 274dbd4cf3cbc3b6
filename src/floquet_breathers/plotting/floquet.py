"""Floquet multipliers in the paper's style: Krein signature as colour and marker.

Blue circles: Krein +1; red (vermillion) diamonds: -1; black squares: 0 (off the unit
circle or degenerate), as in the paper's figures (fig_floquetextended, fig_O_wdiv10_profile_floq,
fig_floquetbr_evolution).  The multipliers of a damped orbit pair about the circle of radius
``r = exp(-gamma T / 2)`` (``lambda lambda' = exp(-gamma T)``,
:mod:`floquet_breathers.stability.dissipative`), drawn dashed and labelled beside the unit
circle.  Matplotlib is imported here only; no pyplot, so the figures work headless (saved
through the Agg canvas).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from floquet_breathers.plotting.style import KREIN_STYLE, legend_above, styled
from floquet_breathers.stability.dissipative import pairing_radius
from floquet_breathers.stability.spectrum import FloquetSpectrum

#: gid of the dashed circle a damped orbit's multipliers pair about.
PAIRING_CIRCLE_GID = "pairing-circle"


def draw_circles(ax: Axes, radius: float | None = None, lw: float = 0.8,
                 points: int = 2881) -> None:
    """The unit circle and, for a damped orbit, the dashed circle of ``radius``
    ``r = exp(-gamma T / 2)`` about which its multipliers pair,
    ``lambda_i lambda_j = r^2 = exp(-gamma T)`` (labelled for the legend; not drawn when
    ``radius`` is None or 1, the Hamiltonian orbit)."""
    theta = np.linspace(0, 2 * math.pi, points)
    ax.plot(np.cos(theta), np.sin(theta), color="0.6", lw=lw, zorder=0)
    if radius is not None and radius != 1.0:
        ax.plot(radius * np.cos(theta), radius * np.sin(theta), color="0.35", lw=lw,
                ls="--", zorder=0, gid=PAIRING_CIRCLE_GID,
                label=rf"$e^{{-\gamma T/2}}$ = {radius:.4g}")


def _axes(ax: Axes | None, figsize: tuple[float, float]) -> tuple[Figure, Axes]:
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=figsize)
    return fig, fig.add_subplot(1, 1, 1)


def _scatter_by_krein(ax: Axes, x: np.ndarray, y: np.ndarray, krein: np.ndarray,
                      size: float, legend: bool) -> None:
    for sign, style in KREIN_STYLE.items():
        mask = krein == sign
        if not np.any(mask):
            continue
        ax.scatter(x[mask], y[mask], s=size, marker=style["marker"], facecolors="none",
                   edgecolors=style["color"], linewidths=1.0,
                   label=style["label"] if legend else None, gid=f"krein{sign:+d}")


@styled
def plot_multipliers(spectrum: FloquetSpectrum, ax: Axes | None = None, title: str | None = None,
                     legend: bool = True, size: float = 28.0) -> Figure:
    """Multipliers in the complex plane with the unit circle, coloured by Krein signature;
    for a damped orbit also the dashed circle ``|lambda| = exp(-gamma T / 2)`` they pair
    about (:func:`draw_circles`).

    Parameters
    ----------
    spectrum : FloquetSpectrum
    ax : matplotlib Axes, optional
        Draw into it (default: a new figure).
    title : str, optional
        Default: the stability verdict and max |lambda|.
    legend : bool
        Show the Krein legend.
    size : float
        Marker area.
    """
    fig, ax = _axes(ax, (4.2, 4.2))
    damped = spectrum.params.is_damped
    draw_circles(ax, pairing_radius(spectrum.params, spectrum.period) if damped else None,
                 points=721)
    ax.axhline(0, color="0.85", lw=0.6, zorder=0)
    ax.axvline(0, color="0.85", lw=0.6, zorder=0)
    lam = np.asarray(spectrum.multipliers)
    _scatter_by_krein(ax, lam.real, lam.imag, np.asarray(spectrum.krein), size, legend)
    reach = max(1.15, 1.05 * float(np.max(np.abs(lam))))
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_aspect("equal")
    ax.set_xlabel(r"Re $\lambda$")
    ax.set_ylabel(r"Im $\lambda$")
    if title is None:
        title = f"{spectrum.stability}, max|$\\lambda$| = {spectrum.max_abs:.6g}"
    ax.set_title(title)
    if legend:
        ax.legend(loc="upper right", framealpha=0.8)
    return fig


@styled
def plot_multiplier_evolution(spectra: Sequence[FloquetSpectrum], values: Sequence[float],
                              xlabel: str = r"$\omega_b$", axes: Sequence[Axes] | None = None,
                              title: str | None = None, size: float = 12.0) -> Figure:
    """|lambda| and arg lambda of every multiplier against a parameter (paper
    fig_floquetbr_evolution), Krein-coloured.

    Parameters
    ----------
    spectra : sequence of FloquetSpectrum
        One spectrum per parameter value (e.g. along a continuation branch).
    values : sequence of float
        The parameter value of each spectrum.
    xlabel : str
        Name of the parameter.
    axes : pair of Axes, optional
        (modulus axis, argument axis); default: a new figure with two rows.
    """
    if len(spectra) != len(values):
        raise ValueError(f"got {len(spectra)} spectra for {len(values)} parameter values")
    if axes is None:
        fig = Figure(figsize=(6.0, 5.6))
        ax_mod, ax_arg = fig.subplots(2, 1, sharex=True)
    else:
        ax_mod, ax_arg = axes
        fig = ax_mod.figure
    x = np.concatenate([np.full(s.multipliers.size, v, float)
                        for s, v in zip(spectra, values, strict=True)] or [np.zeros(0)])
    lam = np.concatenate([np.asarray(s.multipliers) for s in spectra] or [np.zeros(0, complex)])
    krein = np.concatenate([np.asarray(s.krein) for s in spectra] or [np.zeros(0, int)])
    _scatter_by_krein(ax_mod, x, np.abs(lam), krein, size, legend=True)
    _scatter_by_krein(ax_arg, x, np.angle(lam), krein, size, legend=False)
    ax_mod.axhline(1.0, color="0.6", lw=0.8, zorder=0)
    ax_mod.set_ylabel(r"$|\lambda|$")
    ax_arg.set_ylabel(r"arg $\lambda$")
    ax_arg.set_ylim(-np.pi * 1.05, np.pi * 1.05)
    ax_arg.set_xlabel(xlabel)
    if spectra:
        ax_mod.legend(loc="best")
    if title:
        ax_mod.set_title(title)
    return fig


def draw_multipliers(ax: Axes, re: np.ndarray, im: np.ndarray, krein: np.ndarray, *,
                     title: str | None = None, legend: bool = True, size: float = 14.0,
                     limits: tuple[float, float, float, float] | None = None,
                     labels: bool = True, legend_loc: str = "above",
                     legend_title: str | None = None, radius: float | None = None) -> None:
    """Multipliers in the complex plane with the unit circle, Krein-coloured; with
    ``radius`` (``exp(-gamma T / 2)`` of a damped orbit) also the circle they pair about
    (:func:`draw_circles`).

    ``limits = (x0, x1, y0, y1)`` zooms in (e.g. on +1); default: the whole circle.  The
    legend (with ``legend_title``) sits above the axes (``legend_loc="above"``), where it
    covers nothing, or at a matplotlib ``loc``.

    Parameters beyond ten: keyword-only drawing options (labels, colours, limits), each
    independent and defaulted, as matplotlib's own.
    """
    re, im = np.asarray(re, float), np.asarray(im, float)
    krein = np.asarray(krein, dtype=int)
    draw_circles(ax, radius, lw=0.6)
    ax.axhline(0, color="0.85", lw=0.5, zorder=0)
    ax.axvline(0, color="0.85", lw=0.5, zorder=0)
    for sign, style in KREIN_STYLE.items():
        mask = krein == sign
        if np.any(mask):
            ax.scatter(re[mask], im[mask], s=size, marker=style["marker"], facecolors="none",
                       edgecolors=style["color"], linewidths=0.8,
                       label=f"{style['label']} ({int(mask.sum())})" if legend else None,
                       gid=f"krein{sign:+d}")
    if limits is None:
        reach = max(1.15, 1.05 * float(np.max(np.hypot(re, im)))) if re.size else 1.15
        limits = (-reach, reach, -reach, reach)
    ax.set_xlim(limits[0], limits[1])
    ax.set_ylim(limits[2], limits[3])
    ax.set_aspect("equal", adjustable="box")
    if labels:
        ax.set_xlabel(r"Re $\lambda$")
        ax.set_ylabel(r"Im $\lambda$")
    if legend and legend_loc == "above":
        entries = len(ax.get_legend_handles_labels()[0])
        legend_above(ax, ncol=2 if entries > 2 else max(entries, 1), handletextpad=0.1,
                     columnspacing=0.6, title=legend_title)
    elif legend:
        ax.legend(loc=legend_loc, framealpha=0.9, handletextpad=0.2, borderaxespad=0.3,
                  title=legend_title)
    if title:
        ax.set_title(title)
