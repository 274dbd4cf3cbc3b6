"""Stability maps in a parameter plane and located events.

* :func:`draw_stability_map` - the class of every grid point (colour and marker of
  :data:`~floquet_breathers.plotting.style.STABILITY_STYLE`) with the event curves on
  top (the located events of neighbouring rows joined, styled by :data:`EVENT_STYLE`);
* :func:`plot_stability_map` - a figure of one :class:`~floquet_breathers.sweeps.
  stability_map.StabilityMap`;
* :func:`draw_events` - located events as markers along any axis pair (used on the
  panorama).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from floquet_breathers.plotting.style import OKABE_ITO, STABILITY_STYLE, styled

#: Event kind -> line colour, marker and legend text ("krein": collision and
#: restabilization; band entries and exits are not drawn as curves).
EVENT_STYLE: dict[str, dict[str, str]] = {
    "fold": {"color": OKABE_ITO["black"], "marker": "x", "label": "fold"},
    "real": {"color": OKABE_ITO["purple"], "marker": "|", "label": r"$\lambda = +1$"},
    "period-doubling": {"color": OKABE_ITO["orange"], "marker": "_",
                        "label": r"$\lambda = -1$"},
    "krein": {"color": OKABE_ITO["blue"], "marker": "*",
              "label": "Krein collision / restabilization"},
    "delocalized": {"color": "0.3", "marker": "+", "label": "delocalized"},
}
#: Event types drawn (band entries and exits coincide with collisions or are off-map).
DRAWN = ("fold", "real", "period-doubling", "krein", "delocalized")
#: Class codes of the map -> class names (index -1: not computed).
CODES = ("stable", "real instability", "period-doubling instability",
         "oscillatory instability")


def _kind(event_type: str) -> str:
    return "krein" if event_type in ("krein-collision", "restabilization") else event_type


def draw_stability_map(ax: Axes, values: np.ndarray, second_values: np.ndarray,
                       codes: np.ndarray, curves: Sequence[tuple[str, np.ndarray, np.ndarray]]
                       = (), size: float = 12.0) -> set[str]:
    """Grid markers by class and the event curves; returns the kinds drawn."""
    values = np.asarray(values, float)
    second_values = np.asarray(second_values, float)
    x, y = np.meshgrid(values, second_values)
    codes = np.asarray(codes, int)
    for i, name in enumerate(CODES):
        sel = codes == i
        if np.any(sel):
            style = STABILITY_STYLE[name]
            ax.scatter(x[sel], y[sel], s=size, marker=style["marker"], color=style["color"],
                       linewidths=0.5, gid=f"class-{name}", zorder=2)
    drawn: set[str] = set()
    for kind, p, q in curves:
        if kind not in DRAWN:
            continue
        style = EVENT_STYLE[kind]
        order = np.argsort(q)
        ax.plot(np.asarray(p)[order], np.asarray(q)[order], color=style["color"], lw=1.0,
                marker=style["marker"], markersize=4, zorder=3, gid=f"event-{kind}")
        drawn.add(kind)
    return drawn


def draw_events(ax: Axes, x: np.ndarray, y: np.ndarray, types: Sequence[str],
                size: float = 18.0) -> set[str]:
    """Located events as markers at ``(x, y)`` by kind; returns the kinds drawn."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    kinds = np.array([_kind(t) for t in types], dtype=str)
    drawn = set()
    for kind in DRAWN:
        sel = kinds == kind
        if np.any(sel):
            style = EVENT_STYLE[kind]
            ax.scatter(x[sel], y[sel], s=size, marker=style["marker"], color=style["color"],
                       linewidths=0.9, zorder=5, gid=f"event-{kind}")
            drawn.add(kind)
    return drawn


def event_handles(kinds: set[str]) -> list[Line2D]:
    """Legend handles of the event kinds drawn."""
    return [Line2D([], [], color=EVENT_STYLE[k]["color"], marker=EVENT_STYLE[k]["marker"],
                   lw=1.0, markersize=5, label=EVENT_STYLE[k]["label"])
            for k in DRAWN if k in kinds]


def class_handles(codes: np.ndarray) -> list[Line2D]:
    present = {CODES[c] for c in np.unique(np.asarray(codes, int)) if c >= 0}
    return [Line2D([], [], ls="none", marker=STABILITY_STYLE[n]["marker"],
                   color=STABILITY_STYLE[n]["color"], markersize=5,
                   label=STABILITY_STYLE[n]["label"]) for n in CODES if n in present]


AXIS_LABELS = {"wb": r"$\omega_b$", "d2": r"$d_2$", "kappa": r"$\kappa$", "d0": r"$d_0$",
               "h": "$h$", "phi": r"$\phi$", "delta": r"$\delta$", "omega0": r"$\omega_0$"}


@styled
def plot_stability_map(stability_map: Any, title: str | None = None) -> Figure:
    """The map of :class:`~floquet_breathers.sweeps.stability_map.StabilityMap` with its
    event curves."""
    from floquet_breathers.sweeps.stability_map import event_curves

    spec = stability_map.spec
    fig = Figure(figsize=(4.6, 4.0), layout="constrained")
    ax = fig.subplots()
    drawn = draw_stability_map(ax, np.asarray(spec.values), np.asarray(spec.second_values),
                               stability_map.codes, event_curves(stability_map))
    ax.set_xlabel(AXIS_LABELS.get(spec.parameter, spec.parameter))
    ax.set_ylabel(AXIS_LABELS.get(spec.second, spec.second))
    handles = class_handles(stability_map.codes) + event_handles(drawn)
    if handles:
        fig.legend(handles=handles, loc="outside lower center", ncol=2, frameon=False)
    if title:
        ax.set_title(title)
    return fig


__all__ = ["AXIS_LABELS", "DRAWN", "EVENT_STYLE", "class_handles", "draw_events",
           "draw_stability_map", "event_handles", "plot_stability_map"]
