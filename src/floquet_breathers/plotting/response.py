"""The frequency-response figure: amplitude against drive frequency, every branch.

Stable parts (attractors) solid, unstable ones dashed, one colour per branch (uniform
response first, then the breathers); folds, branch points (a multiplier through +1),
period doubling and Neimark-Sacker points marked.  The zero state's parametric
instability tongues are shaded where a tongue function is given (``tongue``, e.g.
:func:`~floquet_breathers.spectral.response_tongues.parametric_tongue`: the damped Hill
tongues at the lattice's depth on the ``omega_d`` axis).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from floquet_breathers.plotting.style import CYCLE, new_figure, styled

#: Marker of each event type.
EVENT_MARKERS = {"fold": ("o", "fold"), "real": ("x", "branch point (+1)"),
                 "period-doubling": ("s", "period doubling"),
                 "neimark-sacker": ("D", "Neimark-Sacker")}

#: ``tongue(params, omegas) -> bool array``: where the zero state is parametrically unstable.
Tongue = Callable[[Any, np.ndarray], np.ndarray]


def _runs(stable: np.ndarray) -> list[tuple[int, int, bool]]:
    """Maximal runs ``(start, stop_inclusive, stable)``, neighbouring runs sharing their
    boundary point so that the curve stays connected."""
    out: list[tuple[int, int, bool]] = []
    start = 0
    for i in range(1, stable.size + 1):
        if i == stable.size or stable[i] != stable[start]:
            out.append((start, min(i, stable.size - 1), bool(stable[start])))
            start = i
    return out


def draw_response(ax: Axes, curve: Any, tongue: Tongue | None = None) -> None:
    """Draw a :class:`~floquet_breathers.continuation.response.ResponseCurve` on ``ax``."""
    if tongue is not None:
        grid = np.linspace(curve.lower, curve.upper, 400)
        inside = np.asarray(tongue(curve.params, grid), bool)
        ax.fill_between(grid, 0, 1, where=inside, transform=ax.get_xaxis_transform(),
                        color="0.85", lw=0, label="zero state unstable")
    handles: list[Any] = []
    for k, branch in enumerate(curve.branches):
        color = CYCLE[k % len(CYCLE)]
        for start, stop, stable in _runs(np.asarray(branch.stable, bool)):
            ax.plot(branch.values[start:stop + 1], branch.amplitude[start:stop + 1],
                    color=color, ls="-" if stable else "--", lw=1.2)
        handles.append(Line2D([], [], color=color, label=branch.label))
        for event in branch.events:
            marker, _ = EVENT_MARKERS.get(event["type"], ("+", event["type"]))
            ax.plot(event["value"], event["amplitude"], marker, color=color, ms=4.5,
                    mfc="none" if marker in "oDs" else color)
    seen = {e["type"] for b in curve.branches for e in b.events}
    handles += [Line2D([], [], color="0.3", ls="-", label="attractor"),
                Line2D([], [], color="0.3", ls="--", label="unstable")]
    handles += [Line2D([], [], color="0.3", marker=m, ls="none", mfc="none", label=label)
                for kind, (m, label) in EVENT_MARKERS.items() if kind in seen]
    ax.legend(handles=handles, fontsize=7, frameon=False)
    ax.set_xlabel(r"drive frequency $\omega_d$")
    ax.set_ylabel(r"$\max_t |u_c(t)|$")
    ax.set_xlim(curve.lower, curve.upper)


@styled
def plot_response(curve: Any, tongue: Tongue | None = None, title: str | None = None
                  ) -> Figure:
    """The frequency-response figure of a curve (module docstring)."""
    fig = new_figure("column", 2.8)
    ax = fig.subplots()
    draw_response(ax, curve, tongue)
    p = curve.params
    gamma = p.mean_gamma
    ax.set_title(title or rf"N = {p.N}, $\kappa$ = {p.kappa:g}, $\gamma$ = {gamma:g}, "
                          rf"A = {p.drive_amplitude:g}")
    return fig


__all__ = ["EVENT_MARKERS", "Tongue", "draw_response", "plot_response"]
