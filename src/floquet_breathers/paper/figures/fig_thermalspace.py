"""fig_thermalspace: path to equilibrium and local-energy distribution, h = 2 pi / 3.

Paper App. ``app:thermal``: N = 120, kappa = 0.1, delta = 0.05, Omega = 0, h = 2 pi/3,
random initial velocities, coordinates at rest.  Top: P(t) on a log time axis with
N/2 (red); bottom: histogram of e_n over the record (blue, first bin discarded) against
exp(-e/mu)/mu, mu = 2 <p^2/2> (red), with the KS test of the thinned samples.
Full: t_therm = t_record = 5000; quick: t_therm = 1000, t_record = 2000.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floquet_breathers.model.params import linear_lattice
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import new_figure, panel_letters, styled
from floquet_breathers.thermal import ThermalSetup, thermalize


def compute(quick: bool) -> dict[str, Any]:
    params = linear_lattice(120, kappa=0.1, delta=0.05, Omega=0.0, h=2 * math.pi / 3)
    setup = (ThermalSetup(t_therm=1000, t_record=2000, sample_dt=0.5, dt=0.2,
                          therm_sample_dt=0.5) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2,
                               therm_sample_dt=0.5))
    run = thermalize(params, setup, init="random-velocities", amplitude=0.5, seed=0)
    return thermal_figure_data(run, outside_core=False)


def thermal_figure_data(run, outside_core: bool) -> dict[str, Any]:
    """P(t) path, histogram and KS test of a run (shared with fig_thermalbreather)."""
    t, P = run.participation_path(outside_core=outside_core)
    hist = run.energy_histogram(outside_core=outside_core)
    test = run.exponential_test(outside_core=outside_core)
    data: dict[str, Any] = {"t": t, "P": P,
                            "target": run.equilibrium_participation(outside_core),
                            "mean_P_record": float(np.mean(run.participation(outside_core))),
                            "ks_statistic": test.statistic, "ks_p_value": test.p_value,
                            "ks_samples": test.n_samples, "seed": int(run.initial.seed),
                            "t_therm": run.setup.t_therm, "t_record": run.setup.t_record}
    data.update(hist.to_dict(prefix="hist_"))
    return data


def draw(data: dict[str, Any], log_time: bool):
    """P(t) with its equilibrium value (a) and the local-energy distribution (b)."""
    from floquet_breathers.plotting.thermal import plot_energy_histogram, plot_participation

    fig = new_figure("column", 4.6)
    axes = fig.subplots(2, 1)
    plot_participation(axes[0], np.asarray(data["t"]), np.asarray(data["P"]),
                       float(data["target"]), log_time=log_time)
    plot_energy_histogram(axes[1], np.asarray(data["hist_edges"]),
                          np.asarray(data["hist_density"]), np.asarray(data["hist_theory"]),
                          float(data["hist_mu"]), discarded=int(data["hist_discarded"]))
    panel_letters(axes)
    return fig


@styled
def plot(data: dict[str, Any]):
    return draw(data, log_time=True)


SPEC = FigureSpec("fig_thermalspace",
                  "participation P(t) and local-energy distribution, space modulation "
                  "h = 2 pi/3", compute, plot)
