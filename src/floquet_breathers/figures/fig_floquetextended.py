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

from floquet_breathers.figures._breather_data import (
    breather_fields,
    breather_spectrum,
    flat,
    paper_breather,
    spectrum_fields,
)
from floquet_breathers.figures.registry import FigureSpec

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


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.paper_breathers import (
        draw_mode,
        draw_multipliers,
        multiplier_inset,
        new_figure,
        verdict,
        zoom_limits,
    )

    fig = new_figure((9.0, 8.2))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.15, 0.85])
    ax_plain, ax_ext = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_mode = fig.add_subplot(grid[1, :])
    notes = {"": "\n\n", "ext_": (
        f"\nthe same plus a double +1 (|$\\lambda$ - 1| = "
        f"{float(data['unit_pair_distance']):.1e}),\nthe others equal to within "
        f"{float(data['match_error']):.1e})")}
    for ax, prefix, name in ((ax_plain, "", "non-autonomous system, 2N"),
                             (ax_ext, "ext_", "extended autonomous system, 2N + 2")):
        re, im = data[f"{prefix}multipliers_re"], data[f"{prefix}multipliers_im"]
        krein = data[f"{prefix}krein"]
        draw_multipliers(ax, re, im, krein, title=(
            f"{name} = {np.size(re)} multipliers\n"
            f"{verdict(data[f'{prefix}stability'], data[f'{prefix}max_abs'])}"
            f"{notes[prefix]}"))
        multiplier_inset(ax, re, im, krein, bounds=(0.03, 0.05, 0.45, 0.45),
                         limits=zoom_limits(re, im), title="zoom at +1")
    if int(data["most_localized"]) >= 0:
        lam = complex(float(data["mode_lambda_re"][0]), float(data["mode_lambda_im"][0]))
        xi = np.asarray(data["mode_xi_re"]) + 1j * np.asarray(data["mode_xi_im"])
        eta = np.asarray(data["mode_eta_re"]) + 1j * np.asarray(data["mode_eta_im"])
        sign = {1: "+", -1: "-", 0: "0"}[int(data["mode_krein"])]
        draw_mode(ax_mode, xi, eta, title=(
            f"eigenvector of the isolated multiplier $\\lambda$ = {lam.real:.5f} "
            f"{lam.imag:+.5f}i (arg {np.angle(lam):+.4f}, Krein {sign}, participation "
            f"{float(data['mode_participation']):.2f}): breathing mode"))
    fig.suptitle(f"$\\Omega = 2\\omega_b$, $\\omega_b$ = {float(data['wb']):g}, in-phase ST "
                 f"breather, N = {int(data['N'])}", fontsize=10)
    return fig


SPEC = FigureSpec("fig_floquetextended",
                  "Floquet multipliers Omega = 2 wb, non-autonomous vs extended system; "
                  "breathing mode", compute, plot)
