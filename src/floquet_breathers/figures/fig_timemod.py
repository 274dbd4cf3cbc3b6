"""fig_timemod: XTDFT of the thermalized linear lattice with time modulation only (h = 0).

Paper Sec. ``sec:dispersionrelation``: kappa = 0.1, delta = 0.075, N = 120, Omega = 0.1
(top) and 0.01 (bottom); bands ``w_m = -m Omega + w_q`` (paper eq. ``eq_phonon_timemod``).
Full: t_therm = t_record = 5000; quick: t_therm = 300, t_record = 2000 (the record must
span 3 modulation periods, 1885 for Omega = 0.01).
"""

from __future__ import annotations

from typing import Any

from floquet_breathers.figures.registry import FigureSpec
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment

OMEGAS = (0.1, 0.01)
ORDERS = {0.1: range(-3, 4), 0.01: range(-5, 6)}


def compute(quick: bool) -> dict[str, Any]:
    setup = (ThermalSetup(t_therm=300, t_record=2000, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    data: dict[str, Any] = {"t_record": setup.t_record}
    for i, omega in enumerate(OMEGAS):
        params = linear_lattice(120, kappa=0.1, delta=0.075, Omega=omega, h=0.0)
        ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5,
                                   seed=i, theory="first-order", orders=ORDERS[omega])
        data.update(ex.figure_data(prefix=f"p{i}_"))
        data[f"p{i}_Omega"] = omega
    return data


def plot(data: dict[str, Any]):
    import matplotlib.pyplot as plt

    from floquet_breathers.plotting.dispersion import draw_dispersion_panel

    fig, axes = plt.subplots(2, 1, figsize=(6.6, 8.4), constrained_layout=True)
    for i, ax in enumerate(axes):
        draw_dispersion_panel(
            ax, data, prefix=f"p{i}_",
            title=f"time modulation only: Omega = {float(data[f'p{i}_Omega']):g}, "
                  f"kappa 0.1, delta 0.075, h 0, N 120 (t_record {float(data['t_record']):g})")
    return fig


SPEC = FigureSpec("fig_timemod",
                  "XTDFT with time modulation only, Omega = 0.1 and 0.01, with replica bands",
                  compute, plot)
