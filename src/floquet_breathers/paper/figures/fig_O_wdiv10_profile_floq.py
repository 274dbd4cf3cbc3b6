"""fig_O_wdiv10_profile_floq: breather with Omega = wb/10, profile, multipliers, one T_m.

Paper Sec. 6.A: the in-phase Sievers-Takeno breather wb = 0.98, Omega = wb/10
(wb/Omega = 10, T = 10 T_b = T_m), N = 16.  Top: the profile u_n(0) and the
Krein-coloured Floquet multipliers over T = T_m (the phonon arguments spread over the
circle, theta_q = omega_q T_m).  Bottom: u_n(t) of the centre and two neighbours on
each side over one modulation period, with the AC current ``cos(h n - Omega t + phi)``
(here cos(Omega t)) that drives the modulation.

The data hold the time-reversal defect ``max |u_n(T - t) - u_n(t)|`` of the sampled
period and ``H(T) - H(0)``.  A second of computing.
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
    spectrum_fields,
    trajectory_fields,
)
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import panel_letters, styled

RATIO = "10"
SAMPLES_PER_PERIOD = 2000


def compute(quick: bool) -> dict[str, Any]:
    breather = paper_breather(RATIO)
    spectrum = breather_spectrum(breather)
    one = breather.trajectory(n_periods=1, samples_per_period=SAMPLES_PER_PERIOD)
    params = breather.params
    sites = neighbour_sites(breather.problem.center_site, params.N)
    data = breather_fields(breather)
    data.update(spectrum_fields(spectrum))
    data.update(trajectory_fields(one, sites))
    h = one.hamiltonian
    data.update({
        "ac_current": np.cos(params.phi - params.Omega * one.times),
        "reversal_defect": float(np.max(np.abs(one.u[::-1] - one.u))),
        "H_period_change": float(abs(h[-1] - h[0]) / abs(h[0])),
        "H_range_relative": float(np.ptp(h) / abs(h[0]))})
    return flat(data)


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.paper.plots.breathers import (
        draw_coordinates,
        draw_profile,
        new_figure,
    )
    from floquet_breathers.plotting.floquet import draw_multipliers

    fig = new_figure((7.0, 4.6))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.1, 0.9])
    ax_profile, ax_mult = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_u = fig.add_subplot(grid[1, :])
    draw_profile(ax_profile, data["u0"], data["p0"], center=int(data["center"]))
    draw_multipliers(ax_mult, data["multipliers_re"], data["multipliers_im"], data["krein"],
                     legend_title=r"multipliers over $T = T_m$")
    t = np.asarray(data["t"])
    draw_coordinates(ax_u, t, data["u_sites"], data["sites"], center=int(data["center"]),
                     legend=False)
    ax_ac = ax_u.twinx()
    ax_ac.plot(t, data["ac_current"], color="0.4", lw=0.9, ls=":",
               label=r"AC current $\cos(\Omega t)$")
    ax_ac.set_ylabel(r"$\cos(\Omega t)$")
    ax_ac.set_ylim(-1.15, 1.15)
    handles, labels = ax_u.get_legend_handles_labels()
    more, more_labels = ax_ac.get_legend_handles_labels()
    ax_u.legend(handles + more, labels + more_labels, ncol=len(labels) + 1,
                loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False,
                handlelength=1.4, columnspacing=0.8)
    ax_u.set_xticks(float(data["period"]) * np.arange(5) / 4,
                    ["0", r"$T_m/4$", r"$T_m/2$", r"$3T_m/4$", r"$T_m$"])
    panel_letters([ax_profile, ax_mult, ax_u])
    return fig

SPEC = FigureSpec("fig_O_wdiv10_profile_floq",
                  "breather Omega = wb/10: profile, Krein-coloured multipliers, coordinates "
                  "and AC current over T_m", compute, plot)
