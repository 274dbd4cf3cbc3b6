"""fig_initial: energy density and XTDFT of the thermalized linear lattice.

Paper Sec. ``sec:physical``: kappa = 0.0052, delta = 0.075, Omega = 0.02, h = 0.5,
N = 128, random initial positions in [-0.5, 0.5]; top: e_n(t) of the record, bottom: the
XTDFT contour map (first-order replicas drawn on top).
Full: t_therm = t_record = 5000; quick: t_therm = 500, t_record = 2000.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.figures.registry import FigureSpec
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment

MAX_ROWS = 800


def compute(quick: bool) -> dict[str, Any]:
    params = linear_lattice(128, kappa=0.0052, delta=0.075, Omega=0.02, h=0.5)
    setup = (ThermalSetup(t_therm=500, t_record=2000, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5, seed=0,
                               theory="first-order")
    stride = max(1, ex.run.times.size // MAX_ROWS)
    data = ex.figure_data()
    data["e_times"] = ex.run.times[::stride]
    data["e"] = ex.run.local_energies()[::stride]
    data["t_record"] = setup.t_record
    return data


def plot(data: dict[str, Any]):
    import matplotlib.pyplot as plt

    from floquet_breathers.plotting.dispersion import draw_dispersion_panel
    from floquet_breathers.plotting.thermal import plot_energy_density

    fig, axes = plt.subplots(2, 1, figsize=(6.6, 8.6), constrained_layout=True)
    plot_energy_density(axes[0], np.asarray(data["e_times"]), np.asarray(data["e"]))
    axes[0].set_title("energy density after thermalization: kappa 0.0052, delta 0.075, "
                      "Omega 0.02, h 0.5, N 128", fontsize=9)
    draw_dispersion_panel(axes[1], data, title=f"XTDFT of u_n(t) (t_record "
                                               f"{float(data['t_record']):g})")
    return fig


SPEC = FigureSpec("fig_initial",
                  "energy density and XTDFT after thermalization of the linear lattice",
                  compute, plot)
