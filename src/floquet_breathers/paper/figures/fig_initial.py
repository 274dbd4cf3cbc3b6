"""fig_initial: energy density and XTDFT of the thermalized linear lattice.

Paper Sec. ``sec:physical``: kappa = 0.0052, delta = 0.075, Omega = 0.02, h = 0.5,
N = 128, random initial positions in [-0.5, 0.5]; top: e_n(t) of the record, bottom: the
XTDFT contour map (first-order replicas drawn on top).
Full: t_therm = t_record = 5000; quick: t_therm = 500, t_record = 3200 (frequency
resolution 2 pi / t_record below Omega / 10).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.model.params import linear_lattice
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import new_figure, panel_letters, styled
from floquet_breathers.progress import Progress
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment

MAX_ROWS = 800


def compute(quick: bool, progress: Progress | None = None) -> dict[str, Any]:
    params = linear_lattice(128, kappa=0.0052, delta=0.075, Omega=0.02, h=0.5)
    setup = (ThermalSetup(t_therm=500, t_record=3200, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5, seed=0,
                               theory="first-order", progress=progress)
    stride = max(1, ex.run.times.size // MAX_ROWS)
    data = ex.figure_data()
    data["e_times"] = ex.run.times[::stride]
    data["e"] = ex.run.local_energies()[::stride]
    data.update({"t_record": setup.t_record, "t_therm": setup.t_therm, "N": params.N,
                 "kappa": params.kappa, "delta": 0.075, "Omega": params.Omega, "h": params.h})
    return data


@styled
def plot(data: dict[str, Any]):
    from floquet_breathers.plotting.dispersion import draw_dispersion_panel, q_convention_note
    from floquet_breathers.plotting.thermal import plot_energy_density

    fig = new_figure("column", 5.0)
    axes = fig.subplots(2, 1, height_ratios=[1.0, 1.1])
    plot_energy_density(axes[0], np.asarray(data["e_times"]), np.asarray(data["e"]))
    draw_dispersion_panel(axes[1], data, kappa=float(data.get("kappa", 0.0052)))
    q_convention_note(axes[1])
    panel_letters(axes)
    return fig


SPEC = FigureSpec("fig_initial",
                  "energy density and XTDFT after thermalization of the linear lattice",
                  compute, plot)
