"""fig_floquetextended: multipliers of the non-autonomous and of the extended system.

Paper Secs. 4.D-E for the breather of fig_o2wb_profile (wb = 0.98, Omega = 2 wb, in
phase, N = 16).  Top left: the 2N Floquet multipliers of the non-autonomous system;
top right: the 2N + 2 of the extended autonomous system (coordinates (u, t), momenta
(p, E), K = H + E), which are the same plus a double +1 (phase and growth modes).
Krein colours: blue circles +, red diamonds -, black squares 0.  Bottom: the most
localized eigenvector (the isolated multiplier: the breathing mode).

The data hold ``match_error``, the largest distance between the non-autonomous
multipliers and the extended ones once the two closest to +1 are removed (optimal
one-to-one assignment), and ``extended_unit_distance``, the distance of that pair from
+1.  A second of computing.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.optimize import linear_sum_assignment

from floquet_breathers.paper.figures._breather_data import (
    breather_fields,
    breather_spectrum,
    flat,
    paper_breather,
    spectrum_fields,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled

RATIO = "1/2"


def extended_match(plain: np.ndarray, extended: np.ndarray) -> tuple[float, float]:
    """(match error, distance of the +1 pair): ``extended`` minus its two multipliers
    closest to +1, assigned one-to-one to ``plain`` minimizing the total distance."""
    order = np.argsort(np.abs(extended - 1.0))
    unit, rest = extended[order[:2]], extended[order[2:]]
    cost = np.abs(plain[:, None] - rest[None, :])
    rows, cols = linear_sum_assignment(cost)
    return float(cost[rows, cols].max()), float(np.max(np.abs(unit - 1.0)))


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    plain = breather_spectrum(breather)
    ext = breather_spectrum(breather, extended=True)
    match, unit = extended_match(plain.multipliers, ext.multipliers)
    data = breather_fields(breather)
    data.update(spectrum_fields(plain))
    data.update(spectrum_fields(ext, prefix="ext_"))
    data.update({"match_error": match, "unit_pair_distance": unit})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_mode,
        multiplier_inset,
        new_figure,
        zoom_limits,
    )
    from floquet_breathers.plotting.floquet import draw_multipliers

    fig = new_figure((7.0, 5.0))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.35, 0.75])
    ax_plain, ax_ext = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_mode = fig.add_subplot(grid[1, :])
    for ax, prefix, name in ((ax_plain, "", "non-autonomous, $2N$"),
                             (ax_ext, "ext_", "extended autonomous, $2N+2$")):
        re, im = data[f"{prefix}multipliers_re"], data[f"{prefix}multipliers_im"]
        krein = data[f"{prefix}krein"]
        draw_multipliers(ax, re, im, krein, legend_title=name)
        multiplier_inset(ax, re, im, krein, bounds=(0.12, 0.08, 0.36, 0.42),
                         limits=zoom_limits(re, im), title="zoom at +1")
    if int(data["most_localized"]) >= 0:
        xi = np.asarray(data["mode_xi_re"]) + 1j * np.asarray(data["mode_xi_im"])
        eta = np.asarray(data["mode_eta_re"]) + 1j * np.asarray(data["mode_eta_im"])
        draw_mode(ax_mode, xi, eta)
    panel_letters([ax_plain, ax_ext, ax_mode])
    return fig

SPEC = FigureSpec("fig_floquetextended",
                  "Floquet multipliers Omega = 2 wb, non-autonomous vs extended system; "
                  "breathing mode", compute, plot)
