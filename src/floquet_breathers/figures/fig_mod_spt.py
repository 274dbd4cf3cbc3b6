"""fig_mod_spt: XTDFT of the thermalized linear lattice with space-time modulation.

Paper Sec. ``sec:dispersionrelation``: delta = 0.05, Omega = 0.05, kappa = 0.1, h = 0.5,
N = 120, with the first-order bands ``w_m = -m Omega + sqrt(1 + 2 kappa (1 - cos(q + m h)))``
on top.  The weight fraction near the exact Floquet-Bloch bands is computed as well.
Full: t_therm = t_record = 5000 (about 1 s); quick: t_therm = 500, t_record = 2500.
"""

from __future__ import annotations

from typing import Any

from floquet_breathers.figures.registry import FigureSpec
from floquet_breathers.model.params import linear_lattice
from floquet_breathers.spectral.xtdft import band_agreement
from floquet_breathers.thermal import ThermalSetup
from floquet_breathers.thermal.dispersion import dispersion_experiment, theory_bands

PARAMS = dict(N=120, kappa=0.1, delta=0.05, Omega=0.05, h=0.5)


def compute(quick: bool) -> dict[str, Any]:
    params = linear_lattice(**PARAMS)
    setup = (ThermalSetup(t_therm=500, t_record=2500, sample_dt=0.5, dt=0.2) if quick
             else ThermalSetup(t_therm=5000, t_record=5000, sample_dt=0.5, dt=0.2))
    ex = dispersion_experiment(params, setup, init="random-positions", amplitude=0.5, seed=0,
                               theory="first-order")
    _, exact = theory_bands(params, ex.map.q, "exact")
    data = ex.figure_data()
    data["exact_band_weight_fraction"] = band_agreement(ex.map, exact,
                                                        w_range=ex.w_range).fraction
    data["t_record"] = setup.t_record
    return data


def plot(data: dict[str, Any]):
    import matplotlib.pyplot as plt

    from floquet_breathers.plotting.dispersion import draw_dispersion_panel

    fig, ax = plt.subplots(figsize=(6.6, 4.6), constrained_layout=True)
    draw_dispersion_panel(
        ax, data, title="XTDFT, space-time modulation: delta 0.05, Omega 0.05, kappa 0.1, "
        "h 0.5, N 120\n"
        f"(exact Floquet-Bloch bands hold {100 * float(data['exact_band_weight_fraction']):.0f}"
        f" % of the weight within 2 bins; t_record = {float(data['t_record']):g})")
    return fig


SPEC = FigureSpec("fig_mod_spt",
                  "XTDFT after thermalization with space-time modulation, with first-order bands",
                  compute, plot)
