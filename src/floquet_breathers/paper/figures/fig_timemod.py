"""fig_timemod: XTDFT of the thermalized linear lattice with time modulation only (h = 0).

Paper Sec. ``sec:dispersionrelation``: kappa = 0.1, delta = 0.075, N = 120, Omega = 0.1
(top) and 0.01 (bottom); bands ``w_m = -m Omega + w_q`` (paper eq. ``eq_phonon_timemod``).
Full: t_therm = 5000, t_record = 6400; quick: t_therm = 300, t_record = 6400 (the
frequency resolution 2 pi / t_record must stay below Omega / 10 = 0.001).
"""

from __future__ import annotations

from typing import Any

from floquet_breathers.model.params import linear_lattice
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import new_figure, panel_letters, styled
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment

OMEGAS = (0.1, 0.01)
ORDERS = {0.1: range(-3, 4), 0.01: range(-5, 6)}


def compute(quick: bool) -> dict[str, Any]:
    setup = (ThermalSetup(t_therm=300, t_record=6400, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=6400, sample_dt=0.5, dt=0.2))
    data: dict[str, Any] = {"t_record": setup.t_record, "t_therm": setup.t_therm, "N": 120,
                            "kappa": 0.1, "delta": 0.075}
    for i, omega in enumerate(OMEGAS):
        params = linear_lattice(120, kappa=0.1, delta=0.075, Omega=omega, h=0.0)
        ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5,
                                   seed=i, theory="first-order", orders=ORDERS[omega])
        data.update(ex.figure_data(prefix=f"p{i}_"))
        data[f"p{i}_Omega"] = omega
    return data


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.dispersion import draw_dispersion_panel

    fig = new_figure("column", 5.2)
    axes = fig.subplots(2, 1)
    for i, ax in enumerate(axes):
        draw_dispersion_panel(ax, data, prefix=f"p{i}_", kappa=0.1, legend=i == 0 and "above")
        ax.text(0.02, 0.97, rf"$\Omega = {float(data[f'p{i}_Omega']):g}$", transform=ax.transAxes,
                ha="left", va="top", bbox=dict(fc="white", ec="none", alpha=0.8, pad=1))
    panel_letters(axes)
    return fig


SPEC = FigureSpec("fig_timemod",
                  "XTDFT with time modulation only, Omega = 0.1 and 0.01, with replica bands",
                  compute, plot)
