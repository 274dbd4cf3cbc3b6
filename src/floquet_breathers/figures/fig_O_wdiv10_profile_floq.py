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

from floquet_breathers.figures._breather_data import (
    breather_fields,
    breather_spectrum,
    flat,
    neighbour_sites,
    paper_breather,
    spectrum_fields,
    trajectory_fields,
)
from floquet_breathers.figures.registry import FigureSpec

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


def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.paper_breathers import (
        draw_coordinates,
        draw_multipliers,
        draw_profile,
        new_figure,
        verdict,
    )

    fig = new_figure((9.0, 8.0))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.0, 0.9])
    ax_profile, ax_mult = fig.add_subplot(grid[0, 0]), fig.add_subplot(grid[0, 1])
    ax_u = fig.add_subplot(grid[1, :])
    draw_profile(ax_profile, data["u0"], data["p0"], center=int(data["center"]),
                 title=f"profile at t = 0 (in phase, $p_n(0) = 0$), N = {int(data['N'])}")
    draw_multipliers(ax_mult, data["multipliers_re"], data["multipliers_im"], data["krein"],
                     title=f"Floquet multipliers over $T = T_m$:\n"
                           f"{verdict(data['stability'], data['max_abs'])}")
    t = np.asarray(data["t"])
    draw_coordinates(ax_u, t, data["u_sites"], data["sites"], center=int(data["center"]),
                     title=(f"coordinates and AC current over one modulation period "
                            f"$T_m$ = 10 $T_b$ = {float(data['period']):.4g} "
                            f"(|u(T - t) - u(t)| <= {float(data['reversal_defect']):.1e})"))
    ax_ac = ax_u.twinx()
    ax_ac.plot(t, data["ac_current"], color="k", lw=1.0, ls=":", label=r"AC current "
               r"$\cos(\Omega t)$")
    ax_ac.set_ylabel(r"AC current $\cos(\Omega t)$")
    ax_ac.set_ylim(-1.15, 1.15)
    handles, labels = ax_u.get_legend_handles_labels()
    more, more_labels = ax_ac.get_legend_handles_labels()
    ax_u.legend(handles + more, labels + more_labels, fontsize=7, ncol=len(labels) + 1,
                loc="upper center", bbox_to_anchor=(0.5, -0.13))
    fig.suptitle(f"$\\Omega = \\omega_b/10$ = {float(data['Omega']):.4g}, $\\omega_b$ = "
                 f"{float(data['wb']):g}: ST breather, kappa {float(data['kappa']):g}, "
                 f"$\\delta_1$ = {float(data['d1']):.4f}, $\\delta_2$ = "
                 f"{float(data['d2']):g}", fontsize=10)
    return fig


SPEC = FigureSpec("fig_O_wdiv10_profile_floq",
                  "breather Omega = wb/10: profile, Krein-coloured multipliers, coordinates "
                  "and AC current over T_m", compute, plot)
