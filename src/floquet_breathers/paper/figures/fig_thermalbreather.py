"""fig_thermalbreather: thermal equilibrium outside the core of a breather (noisy system).

Paper App. ``app:thermal``: a Sievers-Takeno breather, wb = 0.98, Omega = wb/20 = 0.049,
h = 0, of the cantilever lattice (kappa 0.0052, d0 = 2.1087, d2 = 0.6996), found by
:func:`floquet_breathers.orbits.find_breather` on N = 16 and embedded at the centre of
N = 160 sites; random velocities (mean kinetic energy 0.002 per site) outside a core of 11
sites.  Top: P(t) outside the core on a linear time axis with (N - 11)/2; bottom:
histogram outside the core against exp(-e/mu)/mu.  If the breather solver does not
converge, the anticontinuous seed is used instead and the title says so.
Full: t_therm = t_record = 3000; quick: t_therm = 500, t_record = 1000.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from floquet_breathers.orbits import BreatherProblem, anticontinuous_seed, find_breather
from floquet_breathers.paper.figures.fig_thermalspace import draw, thermal_figure_data
from floquet_breathers.paper.registry import FigureSpec
from floquet_breathers.plotting.style import styled
from floquet_breathers.thermal import ThermalSetup, noisy_breather

WB, RATIO, CORE, N_BIG, NOISE_KE = 0.98, 20, 11, 160, 0.002


def compute(quick: bool) -> dict[str, Any]:
    problem = BreatherProblem.create(WB, RATIO, family="in", mode="st", N=16)
    breather = find_breather(problem)
    if breather.converged:
        u0, p0, source = breather.u0, breather.p0, "exact breather (find_breather)"
    else:
        u0, p0 = anticontinuous_seed(problem)[:2]
        source = "anticontinuous seed (breather solver did not converge)"
    setup = (ThermalSetup(t_therm=500, t_record=1000, sample_dt=0.5, dt=0.1) if quick
             else ThermalSetup(t_therm=3000, t_record=3000, sample_dt=0.5, dt=0.1))
    run = noisy_breather(breather.params.with_(N=N_BIG), u0, p0, setup, core=CORE,
                         kinetic_energy=NOISE_KE, seed=0, source=source)
    data = thermal_figure_data(run, outside_core=True)
    e = run.local_energies()
    data["core_energy_fraction"] = float(np.mean(e[:, run.core].sum(1) / e.sum(1)))
    data["source"] = source
    data["Omega"] = breather.params.Omega
    return data


@styled
def plot(data: dict[str, Any]):
    return draw(data, log_time=False)


SPEC = FigureSpec("fig_thermalbreather",
                  "P(t) and local-energy distribution outside a breather core, N = 160, "
                  "Omega = wb/20", compute, plot)
