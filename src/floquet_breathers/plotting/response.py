"""The frequency-response figure: amplitude against drive frequency, every branch.

Stable parts (attractors) solid, unstable ones dashed, one colour per branch (uniform
response first, then the breathers); folds, branch points (a multiplier through +1),
period doubling and Neimark-Sacker points marked.  The zero state's parametric
instability tongues are shaded where a tongue function is given (``tongue``;
:func:`parametric_tongue`: the damped Hill tongues of
:func:`~floquet_breathers.spectral.damped_tongues.damped_tongues` at the lattice's depth,
mapped from ``Omega`` to ``omega_d = (wb/Omega) Omega`` by the response's ratio).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from floquet_breathers.continuation.response import RATIO
from floquet_breathers.model.params import LatticeParams, ParameterError
from floquet_breathers.orbits.ratio import FrequencyRatio
from floquet_breathers.plotting.style import CYCLE, new_figure, styled
from floquet_breathers.spectral.damped_tongues import damped_tongues

#: Marker of each event type.
EVENT_MARKERS = {"fold": ("o", "fold"), "real": ("x", "branch point (+1)"),
                 "period-doubling": ("s", "period doubling"),
                 "neimark-sacker": ("D", "Neimark-Sacker")}

#: ``tongue(params, omegas) -> bool array``: where the zero state is parametrically unstable.
Tongue = Callable[[Any, np.ndarray], np.ndarray]


def tongue_intervals(params: LatticeParams, lower: float, upper: float
                     ) -> tuple[list[tuple[float, float]], str]:
    """Ranges of ``omega_d`` in ``[lower, upper]`` where the zero state of the modulated
    lattice is parametrically unstable, and a note saying so (or why there are none).

    With ``Omega = omega_d / r`` (``r = wb/Omega`` of the response,
    :data:`~floquet_breathers.continuation.response.RATIO`) the zero state is unstable
    where ``delta_c(Omega) < |delta|`` (:meth:`DampedTongues.unstable_intervals` at the
    lattice's depth ``delta``), for every tongue order ``n`` whose centre
    ``Omega = 2 bar w / n`` can reach the range.
    """
    if not params.is_modulated:
        return [], "no parametric tongue: the lattice is not modulated"
    depth = abs(params.modulation_depth)
    if depth == 0:
        return [], "no parametric tongue: the on-site modulation depth is 0"
    scale = FrequencyRatio.parse(RATIO).value  # omega_d / Omega
    w_top = float(np.sqrt(params.linear_frequency**2 + 4 * params.kappa))
    n_max = max(1, min(8, int(2 * w_top * scale / lower) + 1))
    try:
        tongues = damped_tongues(params, range(1, n_max + 1))
    except ParameterError as exc:
        return [], f"zero-state tongue not shaded: {exc}"
    spans = [(max(lo * scale, lower), min(hi * scale, upper))
             for lo, hi in tongues.unstable_intervals(depth)]
    spans = [(lo, hi) for lo, hi in spans if lo < hi]
    if not spans:
        return [], (f"the zero state is parametrically stable for omega_d in {lower:g} .. "
                    f"{upper:g} (depth {depth:.4g} below every tongue's threshold)")
    where = ", ".join(f"{lo:.4g} .. {hi:.4g}" for lo, hi in spans)
    return spans, f"zero state parametrically unstable (shaded) for omega_d in {where}"


def parametric_tongue(params: LatticeParams, omegas: np.ndarray) -> np.ndarray:
    """The :data:`Tongue` of the damped Hill problem: ``True`` at the drive frequencies
    ``omegas`` inside a range of :func:`tongue_intervals`."""
    omegas = np.asarray(omegas, float)
    spans, _ = tongue_intervals(params, float(omegas.min()), float(omegas.max()))
    inside = np.zeros(omegas.shape, bool)
    for lo, hi in spans:
        inside |= (omegas >= lo) & (omegas <= hi)
    return inside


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
    gamma = float(np.mean(p.gamma))
    ax.set_title(title or rf"N = {p.N}, $\kappa$ = {p.kappa:g}, $\gamma$ = {gamma:g}, "
                          rf"A = {p.drive_amplitude:g}")
    return fig


__all__ = ["EVENT_MARKERS", "Tongue", "draw_response", "parametric_tongue", "plot_response",
           "tongue_intervals"]
