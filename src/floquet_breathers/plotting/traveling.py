"""Panels of traveling-breather figures, drawn from plain arrays (saved figure data).

* :func:`draw_spacetime` - local energy density over sites and time (lab or co-moving);
* :func:`draw_resonant_xtdft` - XTDFT on ``q`` in ``[-pi, pi)`` with the resonant lines
  ``w = q V_b + m omega_F`` (breather line ``m = m_b`` marked), phonon bands and modulation
  replicas, the predicted wing crossings and the measured wing peak;
* :func:`draw_family` - one quantity along a continued family, coloured by stability;
* :func:`plot_traveling_panels` - the four-panel summary of the ``traveling`` command.

Multipliers use :func:`floquet_breathers.plotting.floquet.draw_multipliers`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import LogNorm
from matplotlib.figure import Figure

from floquet_breathers.plotting.floquet import draw_multipliers
from floquet_breathers.plotting.style import (
    BAND_GREY,
    OKABE_ITO,
    REPLICA_COLOR,
    STABILITY_STYLE,
    new_figure,
    panel_letters,
    styled,
)

if TYPE_CHECKING:
    from matplotlib.lines import Line2D

LINE_COLOR = "0.55"
BREATHER_LINE_COLOR = OKABE_ITO["vermillion"]
WING_COLOR = OKABE_ITO["sky"]
#: Stability class -> marker fill colour (the style module's classes).
STABILITY_COLORS = {name: style["color"] for name, style in STABILITY_STYLE.items()}


def centred_q(q: np.ndarray, intensity: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Wave numbers moved from ``[0, 2 pi)`` to ``[-pi, pi)`` (columns reordered)."""
    q = np.asarray(q, dtype=float)
    shifted = np.where(q >= math.pi, q - 2 * math.pi, q)
    order = np.argsort(shifted)
    return shifted[order], np.asarray(intensity)[:, order]


def draw_spacetime(ax: Axes, times: np.ndarray, values: np.ndarray, *, title: str | None = None,
                   label: str = "local energy $e_n$", periods: float | None = None,
                   colorbar: bool = True) -> None:
    """Image of ``values`` (samples x sites) with time upwards; ``periods`` (``T_F``)
    marks the fundamental times."""
    t = np.asarray(times, float)
    v = np.asarray(values, float)
    n = v.shape[1]
    image = ax.imshow(v, origin="lower", aspect="auto", cmap="magma",
                      extent=(-0.5, n - 0.5, float(t[0]), float(t[-1])), interpolation="nearest")
    if periods:
        for j in range(1, int((t[-1] - t[0]) / periods) + 1):
            ax.axhline(t[0] + j * periods, color="w", lw=0.4, alpha=0.5)
    if colorbar:
        ax.figure.colorbar(image, ax=ax, label=label, pad=0.01)
    ax.set_xlabel("site $n$")
    ax.set_ylabel("time $t$")
    if title:
        ax.set_title(title)


def draw_resonant_xtdft(ax: Axes, q: np.ndarray, w: np.ndarray, intensity: np.ndarray, *,
                        V_b: float, omega_F: float, m_b: int,  # noqa: N803 - physics names
                        w_range: tuple[float, float],
                        bands: Mapping[str, np.ndarray] | None = None,
                        band_q: np.ndarray | None = None,
                        crossings: np.ndarray | None = None,
                        wing_peak: Sequence[float] | None = None, floor: float = 1e-14,
                        title: str | None = None, colorbar: bool = True,
                        legend_loc: str | None = "lower right") -> None:
    """XTDFT intensity (log colours) with the resonant lines and bands (module docstring).

    ``bands`` maps a label to curves on ``band_q`` (rows: curves); ``crossings`` has rows
    ``(q, w)`` of line-band crossings; ``wing_peak`` is the measured ``(q, w)`` of the wing.
    ``legend_loc=None`` leaves the legend to the caller (e.g. a figure legend).

    Parameters beyond ten: keyword-only drawing options (labels, colours, limits), each
    independent and defaulted, as matplotlib's own.
    """
    qc, ic = centred_q(q, intensity)
    w = np.asarray(w, float)
    rows = (w >= w_range[0]) & (w <= w_range[1])
    dq = qc[1] - qc[0] if qc.size > 1 else 1.0
    edges_q = np.concatenate([qc - dq / 2, [qc[-1] + dq / 2]])
    ww = w[rows]
    dw = ww[1] - ww[0] if ww.size > 1 else 1.0
    edges_w = np.concatenate([ww - dw / 2, [ww[-1] + dw / 2]])
    shown = np.clip(ic[rows], floor, None)
    mesh = ax.pcolormesh(edges_q, edges_w, shown, norm=LogNorm(vmin=floor, vmax=1.0),
                         cmap="magma_r", shading="flat", rasterized=True)
    if colorbar:
        ax.figure.colorbar(mesh, ax=ax, label="normalized $|F(q, \\omega)|^2$", pad=0.01)
    grid = np.linspace(-math.pi, math.pi, 400)
    lo = math.floor((w_range[0] - math.pi * abs(V_b)) / omega_F)
    hi = math.ceil((w_range[1] + math.pi * abs(V_b)) / omega_F)
    for m in range(lo, hi + 1):
        is_b = m == m_b
        ax.plot(grid, grid * V_b + m * omega_F, color=BREATHER_LINE_COLOR if is_b else LINE_COLOR,
                lw=1.0 if is_b else 0.5, ls="--" if is_b else ":",
                label=(f"breather line $m = m_b = {m_b}$" if is_b else
                       (r"resonant lines $q V_b + m\omega_F$" if m == lo else None)))
    if bands:
        styles = ("-", "--", "-.", ":")
        for i, (name, curves) in enumerate(bands.items()):
            for j, curve in enumerate(np.atleast_2d(np.asarray(curves, float))):
                ax.plot(band_q, curve, color=BAND_GREY if i == 0 else REPLICA_COLOR,
                        lw=1.0, ls=styles[i % len(styles)], label=name if j == 0 else None)
    if crossings is not None and np.size(crossings):
        c = np.atleast_2d(np.asarray(crossings, float))
        ax.scatter(c[:, 0], c[:, 1], s=30, facecolors="none", edgecolors=WING_COLOR, lw=1.1,
                   zorder=5, label="line-band crossings")
    if wing_peak is not None and np.all(np.isfinite(wing_peak)):
        ax.plot([wing_peak[0]], [wing_peak[1]], marker="x", color=WING_COLOR, ms=7, mew=1.6,
                ls="none", zorder=6, label="measured wing peak")
    ax.set_xlim(-math.pi, math.pi)
    ax.set_ylim(*w_range)
    ax.set_xticks([-math.pi, -math.pi / 2, 0, math.pi / 2, math.pi],
                  [r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$"])
    ax.set_xlabel("wave number $q$")
    ax.set_ylabel(r"frequency $\omega$")
    if legend_loc is not None:
        ax.legend(fontsize=6, loc=legend_loc, framealpha=0.9)
    if title:
        ax.set_title(title)


def draw_family(ax: Axes, values: np.ndarray, quantity: np.ndarray, stability: Sequence[str], *,
                label: str, marker: str = "o", end: str | None = None,
                logy: bool = False, colour: str = "0.5") -> None:
    """``quantity`` along a family, in the family's order (a family that turns back at a
    fold is drawn as it turns): a line of the family's ``colour`` and ``marker``, the
    markers filled with the colour of the stability class; ``end`` (the stop code) goes
    into the legend."""
    v = np.asarray(values, float)
    y = np.asarray(quantity, float)
    ax.plot(v, y, color=colour, lw=1.0, zorder=1, marker=marker, ms=4,
            mfc="none", label=label + (f" [{end}]" if end else ""))
    stab = np.asarray(list(stability), dtype=object)
    for name, fill in STABILITY_COLORS.items():
        mask = stab == name
        if np.any(mask):
            ax.scatter(v[mask], y[mask], s=16, color=fill, marker=marker, edgecolors=colour,
                       linewidths=0.6, zorder=2)
    if logy:
        ax.set_yscale("log")


def stability_handles(present: Sequence[str]) -> list[Line2D]:
    """Proxy legend entries (filled circles) for the stability colours that appear."""
    from matplotlib.lines import Line2D

    return [Line2D([], [], marker="o", ls="none", color=STABILITY_COLORS[name], label=name)
            for name in STABILITY_COLORS if name and name in set(present)]


def stability_legend(ax: Axes, present: Sequence[str]) -> None:
    """A legend of the stability colours that appear, at the lower left of ``ax``."""
    handles = stability_handles(present)
    if handles:
        ax.add_artist(ax.legend(handles=handles, fontsize=6.5, loc="lower left",
                                title="stability", title_fontsize=6.5))


@styled
def plot_traveling_panels(data: Mapping[str, object]) -> Figure:
    """Lab and co-moving energy density (a, b), multipliers of ``S_s M`` (c) and the
    resonant-line XTDFT (d), one page-wide figure; the numbers behind them (line weight,
    wing) are in the data and the report, not in the titles."""
    fig = new_figure("page", 5.4)
    grid = fig.add_gridspec(2, 2)
    ax_lab, ax_co = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_mult, ax_xt = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    t_f = float(data["T_F"])
    draw_spacetime(ax_lab, data["times"], data["energy_lab"], periods=t_f,
                   title="lab frame (lines every $T_F$)")
    draw_spacetime(ax_co, data["times"], data["energy_comoving"], periods=t_f,
                   title="co-moving frame $n - V_b t$")
    mult = np.asarray(data["multipliers"], complex)
    if mult.size:
        draw_multipliers(ax_mult, mult.real, mult.imag, np.asarray(data["krein"], int),
                         legend_title=f"multipliers of $S_s M$: {data['stability']}")
    else:
        ax_mult.set_axis_off()
    bands = {"phonon band": data["band"]}
    if "replicas" in data and np.size(data["replicas"]):
        bands["modulation replicas"] = data["replicas"]
    draw_resonant_xtdft(ax_xt, data["xt_q"], data["xt_w"], data["xt_intensity"],
                        V_b=float(data["V_b"]), omega_F=float(data["omega_F"]),
                        m_b=int(data["m_b"]), w_range=(float(data["w_lo"]), float(data["w_hi"])),
                        bands=bands, band_q=data["band_q"], crossings=data.get("crossings"),
                        wing_peak=data.get("wing_peak"), colorbar=True, legend_loc=None)
    handles, labels = ax_xt.get_legend_handles_labels()
    fig.legend(handles, labels, loc="outside lower center", ncol=3, fontsize=6.5,
               frameon=False, title="(d)", title_fontsize=6.5)
    panel_letters([ax_lab, ax_co, ax_mult, ax_xt])
    title = str(data.get("title", ""))
    if title:
        fig.suptitle(title)
    return fig


__all__ = ["STABILITY_COLORS", "centred_q", "draw_family", "draw_resonant_xtdft",
           "draw_spacetime", "plot_traveling_panels", "stability_handles",
           "stability_legend"]
