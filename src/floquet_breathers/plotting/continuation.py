"""Plots of continuation branches and stability panoramas.

* :func:`draw_multiplier_evolution` / :func:`plot_branch_evolution` - ``|lambda_i|`` and
  ``arg lambda_i`` against the continuation parameter, Krein-coloured (blue +, red -,
  black 0; paper fig_floquetbr_evolution and fig_doubled_br_evolution);
* :func:`plot_evolution_pair` - the paper's layout: in phase (left), in quadrature (right);
* :func:`draw_panorama` / :func:`plot_panorama` - one circle per breather at
  ``(Omega, wb)`` coloured by its stability class, over the first-order phonon band
  replicas ``w = m Omega +- w_q`` (paper fig_phonon_band_breathers).

Every ``draw_*`` function takes plain arrays (so figures can be drawn from data files);
the ``plot_*`` wrappers take result objects.  No pyplot: figures are
:class:`matplotlib.figure.Figure` objects, saved headless.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from floquet_breathers.plotting.style import (
    BAND_GREY,
    KREIN_STYLE,
    REPLICA_COLOR,
    STABILITY_STYLE,
    styled,
)
from floquet_breathers.spectral.bands import first_order_bands


def draw_multiplier_evolution(ax_mod: Axes, ax_arg: Axes, values: np.ndarray,
                              multipliers: np.ndarray, krein: np.ndarray, size: float = 10.0,
                              legend: bool = True, xlabel: str = r"$\omega_b$",
                              zoom_arg: bool = False) -> None:
    """Scatter ``|lambda|`` (``ax_mod``) and ``arg lambda`` (``ax_arg``) of every
    multiplier against ``values``.

    Parameters
    ----------
    values : (k,) float
        Parameter of each point.
    multipliers : (k, d) complex
        Multipliers per point (rows of NaN are skipped).
    krein : (k, d) int
        Krein signature of each multiplier: colour and marker from
        :data:`floquet_breathers.plotting.floquet.KREIN_STYLE`.
    zoom_arg : bool
        Fit the argument axis to the data instead of ``[-pi, pi]`` (the multipliers of
        slowly rotating phonons can crowd near ``arg = 0``).
    """
    values = np.asarray(values, float)
    lam = np.asarray(multipliers, complex)
    krein = np.asarray(krein, int)
    if lam.ndim != 2 or lam.shape[0] != values.size or krein.shape != lam.shape:
        raise ValueError(f"need multipliers and krein of shape (points, d) with "
                         f"{values.size} points; got {lam.shape} and {krein.shape}")
    x = np.repeat(values[:, None], lam.shape[1], axis=1)
    ok = np.isfinite(lam)
    for sign, style in KREIN_STYLE.items():
        sel = ok & (krein == sign)
        if not np.any(sel):
            continue
        common = dict(s=size, marker=style["marker"], facecolors="none",
                      edgecolors=style["color"], linewidths=0.8, gid=f"krein{sign:+d}")
        ax_mod.scatter(x[sel], np.abs(lam[sel]), label=style["label"] if legend else None,
                       **common)
        ax_arg.scatter(x[sel], np.angle(lam[sel]), **common)
    ax_mod.axhline(1.0, color="0.6", lw=0.7, zorder=0)
    ax_mod.set_ylabel(r"$|\lambda_i|$")
    ax_arg.set_ylabel(r"arg $\lambda_i$")
    reach = float(np.max(np.abs(np.angle(lam[ok])))) if np.any(ok) else math.pi
    if zoom_arg and reach < 0.9 * math.pi:
        ax_arg.set_ylim(-1.1 * reach - 1e-3, 1.1 * reach + 1e-3)
    else:
        ax_arg.set_ylim(-1.05 * math.pi, 1.05 * math.pi)
        ax_arg.set_yticks([-math.pi, -math.pi / 2, 0, math.pi / 2, math.pi],
                          [r"$-\pi$", r"$-\pi/2$", "0", r"$\pi/2$", r"$\pi$"])
    ax_arg.set_xlabel(xlabel)
    if legend and np.any(ok):
        ax_mod.legend(loc="best", framealpha=0.8)


def draw_stability_strip(ax: Axes, values: np.ndarray, stability: Sequence[str],
                         y: float = 0.04) -> None:
    """A row of markers at axes height ``y`` (0 bottom, 1 top), shaped and coloured by the
    stability class of each point: a key to the verdict along the parameter axis (see
    :func:`stability_legend`)."""
    values = np.asarray(values, float)
    classes = np.asarray(list(stability), dtype=str)
    for name, style in STABILITY_STYLE.items():
        sel = classes == name
        if np.any(sel):
            ax.scatter(values[sel], np.full(int(sel.sum()), y), s=16, marker=style["marker"],
                       color=style["color"], transform=ax.get_xaxis_transform(),
                       gid=f"class-{name or 'none'}", zorder=4, clip_on=False)


def stability_legend(fig: Figure, classes: Sequence[str], *, loc: str = "outside lower center",
                     extra: Sequence[Any] = ()) -> None:
    """A figure legend of the stability classes present (markers as in the strip or the
    panorama), plus ``extra`` handles, outside the axes so it never covers data."""
    from matplotlib.lines import Line2D

    present = [name for name in STABILITY_STYLE if name in set(classes)]
    handles = [Line2D([], [], ls="none", marker=STABILITY_STYLE[n]["marker"],
                      color=STABILITY_STYLE[n]["color"], markersize=5,
                      label=STABILITY_STYLE[n]["label"]) for n in present]
    handles += list(extra)
    if handles:
        fig.legend(handles=handles, loc=loc, ncol=min(len(handles), 4), frameon=False,
                   handletextpad=0.3, columnspacing=1.0)


def draw_branch_events(ax_mod: Axes, ax_arg: Axes, events: Sequence[Any]) -> None:
    """Located events as dotted vertical lines (colour of their kind) with the multipliers
    involved marked on both panels."""
    from floquet_breathers.plotting.stability_map import DRAWN, EVENT_STYLE

    for event in events:
        kind = "krein" if event.type in ("krein-collision", "restabilization") else event.type
        if kind not in DRAWN:
            continue
        style = EVENT_STYLE[kind]
        for ax in (ax_mod, ax_arg):
            ax.axvline(event.value, color=style["color"], ls=":", lw=0.8, zorder=1,
                       gid=f"event-{kind}")
        lam = np.asarray(event.multipliers, complex)
        if lam.size:
            x = np.full(lam.size, event.value)
            ax_mod.scatter(x, np.abs(lam), marker=style["marker"], color=style["color"], s=30,
                           zorder=6)
            ax_arg.scatter(x, np.angle(lam), marker=style["marker"], color=style["color"],
                           s=30, zorder=6)


@styled
def plot_branch_evolution(branch: Any, axes: Sequence[Axes] | None = None,
                          title: str | None = None, zoom_arg: bool = False) -> Figure:
    """|lambda| and arg lambda along a :class:`~floquet_breathers.continuation.Branch`."""
    if axes is None:
        fig = Figure(figsize=(5.2, 5.6), layout="constrained")
        ax_mod, ax_arg = fig.subplots(2, 1, sharex=True)
    else:
        ax_mod, ax_arg = axes
        fig = ax_mod.figure
    xlabel = r"$\omega_b$" if branch.parameter == "wb" else branch.parameter
    draw_multiplier_evolution(ax_mod, ax_arg, branch.values, branch.multipliers, branch.krein,
                              xlabel=xlabel, zoom_arg=zoom_arg)
    draw_stability_strip(ax_mod, branch.values, branch.stability)
    draw_branch_events(ax_mod, ax_arg, getattr(branch, "events", ()))
    if title is None:
        pr = branch.problem
        title = (f"{pr.mode} {'in phase' if pr.family == 'in' else 'in quadrature'}, "
                 rf"$\omega_b/\Omega$ = {pr.ratio}, N = {pr.params.N}")
    ax_mod.set_title(title)
    return fig


@styled
def plot_evolution_pair(left: Any, right: Any, suptitle: str | None = None,
                        zoom_arg: bool = False) -> Figure:
    """Paper layout: two branches side by side (in phase left, in quadrature right), each
    with ``|lambda|`` on top and ``arg lambda`` below."""
    fig = Figure(figsize=(10.0, 6.0), layout="constrained")
    axes = fig.subplots(2, 2, sharex="col")
    for col, branch in enumerate((left, right)):
        plot_branch_evolution(branch, axes=(axes[0, col], axes[1, col]), zoom_arg=zoom_arg)
    if suptitle:
        fig.suptitle(suptitle)
    return fig


# -- panorama -------------------------------------------------------------------------------
def band_strips(kappa: float, omegas: np.ndarray, orders: Sequence[int], h: float = 0.0,
                omega0: float = 1.0, n_q: int = 65) -> dict[tuple[int, int], np.ndarray]:
    """Lower and upper edge of each first-order replica ``w = -m Omega + s w(q + m h)``
    over a grid of modulation frequencies: ``(m, s) -> (2, len(omegas))``."""
    q = np.linspace(0.0, 2 * math.pi, n_q)
    strips: dict[tuple[int, int], np.ndarray] = {}
    for s in (1, -1):
        edges = np.empty((len(orders), 2, len(omegas)))
        for j, om in enumerate(omegas):
            bands = first_order_bands(q, kappa, float(om), h, orders=orders, omega0=omega0,
                                      branch=s)
            for i, m in enumerate(orders):
                edges[i, 0, j] = bands[m].min()
                edges[i, 1, j] = bands[m].max()
        for i, m in enumerate(orders):
            strips[(m, s)] = edges[i]
    return strips


def draw_band_replicas(ax: Axes, kappa: float, omega_range: tuple[float, float],
                       w_range: tuple[float, float], h: float = 0.0, omega0: float = 1.0,
                       n_omega: int = 240) -> int:
    """Shade the replicas ``m Omega +- w_q`` that cross the window; returns how many.

    The unmodulated band (``m = 0``, ``s = +1``) is drawn darker.
    """
    lo, hi = omega_range
    omegas = np.linspace(max(lo, 1e-6), hi, n_omega)
    w_lo, w_hi = w_range
    w_top = math.sqrt(omega0**2 + 4 * kappa)
    reach = int(math.ceil((abs(w_hi) + w_top) / omegas[0])) + 1
    orders = list(range(-min(reach, 200), min(reach, 200) + 1))
    drawn = 0
    for (m, s), (bottom, top) in band_strips(kappa, omegas, orders, h, omega0).items():
        visible = (top >= w_lo) & (bottom <= w_hi)
        if not np.any(visible):
            continue
        main = m == 0 and s == 1
        color = BAND_GREY if main else REPLICA_COLOR
        ax.fill_between(omegas, bottom, top, where=visible, color=color,
                        alpha=0.7 if main else 0.55, lw=0.6, edgecolor=color, zorder=0,
                        gid="band" if main else "replica")
        drawn += 1
    return drawn


def band_handles() -> list[Any]:
    """Legend handles of the phonon band and its replicas (as drawn by
    :func:`draw_band_replicas`)."""
    from matplotlib.patches import Patch

    return [Patch(color=BAND_GREY, alpha=0.7, label=r"phonon band $\omega_q$"),
            Patch(color=REPLICA_COLOR, alpha=0.55, label=r"replicas $m\Omega \pm \omega_q$")]


def draw_panorama(ax: Axes, Omega: np.ndarray, wb: np.ndarray, stability: Sequence[str],
                  kappa: float, h: float = 0.0, omega0: float = 1.0, size: float = 14.0,
                  legend: bool = True, w_range: tuple[float, float] | None = None) -> None:
    """Circles at ``(Omega, wb)`` coloured by stability class over the band replicas."""
    Omega = np.asarray(Omega, float)
    wb = np.asarray(wb, float)
    classes = np.asarray(list(stability), dtype=str)
    if not (Omega.shape == wb.shape == classes.shape):
        raise ValueError(f"Omega, wb and stability must have the same length, got "
                         f"{Omega.shape}, {wb.shape}, {classes.shape}")
    if w_range is None:
        pad = 0.01
        w_range = ((float(wb.min()) - pad, max(float(wb.max()), math.sqrt(
            omega0**2 + 4 * kappa)) + pad) if wb.size else (0.9, 1.05))
    o_hi = 1.05 * float(Omega.max()) if Omega.size else 3.0
    draw_band_replicas(ax, kappa, (0.0, o_hi), w_range, h, omega0)
    for name, style in STABILITY_STYLE.items():
        sel = classes == name
        if not np.any(sel):
            continue
        ax.scatter(Omega[sel], wb[sel], s=size, marker=style["marker"], facecolors="none",
                   edgecolors=style["color"], linewidths=0.8,
                   label=style["label"] if legend else None, gid=f"class-{name or 'none'}")
    ax.set_xlim(0.0, o_hi)
    ax.set_ylim(*w_range)
    ax.set_xlabel(r"modulation frequency $\Omega$")
    ax.set_ylabel(r"$\omega_b$")
    if legend and classes.size:
        handles, _ = ax.get_legend_handles_labels()
        ax.legend(handles=handles + band_handles(), loc="upper left",
                  bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


@styled
def plot_panorama(panorama: Any, title: str | None = None) -> Figure:
    """Paper fig_phonon_band_breathers: in phase (top), in quadrature (bottom)."""
    spec = panorama.spec
    fams = list(spec.families)
    fig = Figure(figsize=(9.0, 4.0 * len(fams)), layout="constrained")
    axes = np.atleast_1d(fig.subplots(len(fams), 1, sharex=True))
    names = {"in": "in phase", "quad": "in quadrature"}
    window = None
    if len(panorama):
        window = (float(panorama.wb.min()) - 0.01,
                  max(float(panorama.wb.max()), spec.params.band_edges[1]) + 0.01)
    for ax, fam in zip(axes, fams, strict=True):
        sel = panorama.family == fam
        draw_panorama(ax, panorama.Omega[sel], panorama.wb[sel], panorama.stability[sel],
                      spec.params.kappa, spec.params.h, spec.params.omega0, w_range=window)
        ax.set_title(f"ST breathers {names[fam]}: " + rf"$\omega_b/\Omega = {spec.m_b}/m_m$, "
                     f"m_m = {min(spec.m_m)}..{max(spec.m_m)}, N = {spec.params.N}")
    if title:
        fig.suptitle(title)
    return fig


__all__ = ["STABILITY_STYLE", "band_handles", "band_strips", "draw_band_replicas",
           "draw_branch_events",
           "draw_multiplier_evolution", "draw_panorama", "draw_stability_strip",
           "plot_branch_evolution", "plot_evolution_pair", "plot_panorama", "stability_legend"]
