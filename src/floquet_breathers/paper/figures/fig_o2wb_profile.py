"""fig_o2wb_profile: the period-doubled breather Omega = 2 wb, profile and one period.

Paper Secs. 4.B and 5.A: the in-phase Sievers-Takeno breather wb = 0.98, Omega = 2 wb
(wb/Omega = 1/2, so T = T_b = 2 T_m) of the cantilever lattice, N = 16.
Top: the profile u_n(0) (p_n(0) = 0).  Bottom: u_n(t) of the centre and two
neighbours on each side, and H(t), over one breather period.

Since u_n(t + T_b/2) = -u_n(t) (the on-site potential is even in u and the
modulation has period T_b/2) and cos(Omega t) = 1 at t = k T_b/2, H(k T_b/2) = H(0).
The data hold the measured ``H_half_spread = max_k |H(k T_b/2) - H(0)| / |H(0)|`` over
``n_periods`` breather periods (100 quick, 1000 full, on the solver's grid) and the
antisymmetry defect ``max_n |u_n(T_b/2) + u_n(0)|``.  Seconds in either mode.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.paper.figures._breather_data import (
    breather_fields,
    breather_spectrum,
    flat,
    neighbour_sites,
    paper_breather,
    trajectory_fields,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled

RATIO = "1/2"
SAMPLES_PER_PERIOD = 260


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    n_periods = 100 if quick else 1000
    # Samples at every half breather period, on the solver's own grid.
    halves = breather.trajectory(n_periods=n_periods, samples_per_period=2)
    h = halves.hamiltonian
    one = breather.trajectory(n_periods=1, samples_per_period=SAMPLES_PER_PERIOD)
    sites = neighbour_sites(breather.problem.center_site, breather.params.N)
    data = breather_fields(breather)
    data.update(trajectory_fields(one, sites))
    data.update({
        "t_half": halves.times, "H_half": h, "n_periods": n_periods,
        "H_half_spread": float(np.max(np.abs(h - h[0])) / abs(h[0])),
        "H_range_relative": float(np.ptp(one.hamiltonian) / abs(h[0])),
        "half_period_antisymmetry": float(np.max(np.abs(halves.u[1] + halves.u[0]))),
        "stability": spectrum.stability, "max_abs": spectrum.max_abs,
        "tolerance": spectrum.tolerance})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_coordinates,
        draw_energy,
        draw_profile,
        new_figure,
    )

    fig = new_figure((3.4, 5.6))
    ax_profile, ax_u, ax_h = fig.subplots(3, 1, height_ratios=[0.9, 1.0, 0.8])
    draw_profile(ax_profile, data["u0"], data["p0"], center=int(data["center"]))
    t, tb = np.asarray(data["t"]), float(data["breather_period"])
    draw_coordinates(ax_u, t, data["u_sites"], data["sites"], center=int(data["center"]),
                     legend="above")
    t_half, h_half = np.asarray(data["t_half"]), np.asarray(data["H_half"])
    shown = t_half <= t[-1] + 1e-9
    draw_energy(ax_h, t, data["H"], marks_t=t_half[shown], marks=h_half[shown],
                mark_label=r"$H(k\,T_b/2)$")
    for ax in (ax_u, ax_h):
        ax.set_xticks(tb * np.arange(5) / 4, ["0", r"$T_b/4$", r"$T_b/2$", r"$3T_b/4$",
                                              r"$T_b$"])
    panel_letters([ax_profile, ax_u, ax_h])
    return fig

SPEC = FigureSpec("fig_o2wb_profile",
                  "period-doubled breather Omega = 2 wb: profile, coordinates and H(t) over "
                  "T_b", compute, plot)
